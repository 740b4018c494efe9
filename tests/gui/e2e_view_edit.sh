#!/bin/bash
# End-to-end: the real `geppetto view` in an X window under Xvfb, driven by xdotool. Clicks the
# can, ticks its 'avoid' flag in the pop-up menu, saves with Ctrl+S, and checks the screenshot
# and the saved sidecar of edits.
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# Usage: e2e_view_edit.sh GEPPETTO_BINARY [OUTPUT_DIR]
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
click_pick "$win" "$out/log.txt" 1
wait_for "$out/log.txt" "layout: flag.avoid" || exit 1
click_layout "$win" "$out/log.txt" flag.avoid checkbox
wait_for "$out/log.txt" "edit: set objects.can.avoid" || exit 1
ctrl_key "$win" s
wait_for "$out/log.txt" "edit: saved" || exit 1
wait $pid
DRIVE
e2e_drive 1024x640 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; exit 1; }
python3 - "$out/scene.edits.json" <<'PY' || exit 1
import json, sys
e = json.load(open(sys.argv[1]))["edits"]
keys = [x for x in e if x["path"] == "objects.can.avoid"]
assert keys and keys[-1]["value"] is True, "the avoid flag was not saved: %r" % e
print("PASS: objects.can.avoid saved as true")
PY
