#!/bin/bash
# End-to-end: the real `geppetto view` in an X window under Xvfb, driven by xdotool. Selects the
# can with a click, drags it on the ground, saves with Ctrl+S, and checks the screenshot and the
# saved sidecar (a position key of the can at the current frame, where it was dropped).
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# Usage: e2e_view_drag.sh GEPPETTO_BINARY [OUTPUT_DIR]
set -u
bin="$1"
out="${2:-$(mktemp -d)}"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib_e2e.sh"
e2e_require
mkdir -p "$out"
e2e_scene "$out/scene.json"
rm -f "$out/scene.edits.json" "$out/shot.png"
cat > "$out/drive.sh" <<'DRIVE'
#!/bin/bash
# Runs inside xvfb-run: starts the viewer, waits for its layout lines, clicks through.
set -u
bin="$1"; out="$2"; here="$3"
. "$here/lib_e2e.sh"
"$bin" view "$out/scene.json" --size 1024x640 --log-events --quit-after 18 --screenshot "$out/shot.png" > "$out/log.txt" 2>&1 &
pid=$!
wait_for "$out/log.txt" "layout: pick" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
# The can is the first object: pick id 1.
read -r x y <<<"$(grep -m1 '^layout: pick 1 ' "$out/log.txt" | awk '{print $4, $5}')"
xdotool mousemove --window "$win" "$x" "$y"; sleep 0.3; xdotool click --window "$win" 1
wait_for "$out/log.txt" "layout: flag.avoid" || exit 1
# A click beside the menu closes it (ImGui takes that click), then drag the selected can from
# just above-left of its centre (the menu opened at the centre) 150 pixels to the left.
x=$(( x - 10 )); y=$(( y - 10 ))
xdotool mousemove --window "$win" "$x" "$y"; sleep 0.3
xdotool mousedown --window "$win" 1; sleep 0.3; xdotool mouseup --window "$win" 1; sleep 0.6
xdotool mousedown --window "$win" 1; sleep 0.3
for i in 1 2 3 4 5 6; do xdotool mousemove --window "$win" $(( x - 25 * i )) "$y"; sleep 0.25; done
xdotool mouseup --window "$win" 1; sleep 0.5
wait_for "$out/log.txt" "edit: move can" || exit 1
ctrl_key "$win" s
wait_for "$out/log.txt" "edit: saved" || exit 1
wait $pid
DRIVE
e2e_drive 1024x640 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; exit 1; }
python3 - "$out/scene.edits.json" <<'PY' || exit 1
import json, sys
e = json.load(open(sys.argv[1]))["edits"]
keys = [x for x in e if x["path"] == "objects.can.position" and x["value"] is not None and x["frame"] == 0]
assert keys, "no position key of the can saved: %r" % e
p = keys[-1]["value"]
# Dragged to the screen's left, which is +x for a camera looking along +z.
assert p[0] > 0.8 + 0.3 and abs(p[1]) < 1e-6, "the can was not moved left along the ground: %r" % p
print("PASS: can keyed at frame 0 at %r" % p)
PY
