#!/bin/bash
# End-to-end: the real `geppetto view` in an X window under Xvfb, driven by xdotool. Clicks the
# can, chooses "Glance at it" in its pop-up menu, plays (the window shows the actor's focus
# becoming the can), saves with Ctrl+S, and checks the screenshot
# and the saved sidecar of edits.
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# Usage: e2e_view_glance.sh GEPPETTO_BINARY [OUTPUT_DIR]
set -u
bin="$1"
out="${2:-$(mktemp -d)}"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib_e2e.sh"
e2e_require
mkdir -p "$out"
e2e_scene "$out/scene.json"
# Undirected attention always looks ahead here, so a focus on the can can only come from the glance.
python3 - "$out/scene.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["actors"][0]["attention"] = {"look_forward": 1.0}
json.dump(s, open(sys.argv[1], "w"))
PY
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
wait_for "$out/log.txt" "shown: frame 0 focus anna=-" || exit 1  # looking ahead before the glance
# The can is the first object: pick id 1.
click_pick "$win" "$out/log.txt" 1
wait_for "$out/log.txt" "layout: action.Glance at it" || exit 1
click_layout "$win" "$out/log.txt" "action.Glance at it"
wait_for "$out/log.txt" "edit: Glance at it" || exit 1
# Play: the window shows frames on from the current one, and the actor's focus becomes the can.
xdotool key --window "$win" space
wait_for "$out/log.txt" "shown: frame [1-9][0-9]* focus anna=can" || exit 1
ctrl_key "$win" s
wait_for "$out/log.txt" "edit: saved" || exit 1
wait $pid
DRIVE
e2e_drive 1024x640 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; exit 1; }
python3 - "$out/scene.json" <<'PY' || exit 1
import json, sys
reqs = json.load(open(sys.argv[1]))["actors"][0]["requests"]
assert any(r.get("object") == "can" and r.get("glance") in (1, True, "glance") for r in reqs), "no glance request saved: %r" % reqs
print("PASS: anna's glance at the can saved: %r" % reqs)
PY
