#!/bin/bash
# End-to-end: work is never lost. The real `geppetto view` under Xvfb: tick the can's 'avoid'
# flag, wait for the autosave, kill the process (-9, as a crash would), check the scene file is
# untouched and a recovery copy exists; start again, answer "Restore" in the dialog, save, and
# check the saved edits hold the flag and the recovery copy is gone.
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# Usage: e2e_view_recover.sh GEPPETTO_BINARY [OUTPUT_DIR]
set -u
bin="$1"
out="${2:-$(mktemp -d)}"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib_e2e.sh"
e2e_require
mkdir -p "$out"
e2e_scene "$out/scene.json"
rm -f "$out/scene.edits.json" "$out/scene.recovery.json" "$out/scene.recovery.edits.json" "$out/shot.png"
cp "$out/scene.json" "$out/scene.orig.json"
cat > "$out/drive.sh" <<'DRIVE'
#!/bin/bash
set -u
bin="$1"; out="$2"; here="$3"
. "$here/lib_e2e.sh"
# Session 1: an edit, an autosave, then a crash.
"$bin" view "$out/scene.json" --size 1024x640 --log-events --autosave 1 --quit-after 40 > "$out/log1.txt" 2>&1 &
pid=$!
wait_for "$out/log1.txt" "layout: pick" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
click_pick "$win" "$out/log1.txt" 1
wait_for "$out/log1.txt" "layout: flag.avoid" || exit 1
click_layout "$win" "$out/log1.txt" flag.avoid checkbox
wait_for "$out/log1.txt" "edit: set objects.can.avoid" || exit 1
wait_for "$out/log1.txt" "edit: autosaved" || exit 1
kill -9 $pid; wait $pid 2>/dev/null
[ -s "$out/scene.recovery.json" ] || { echo "FAIL: no recovery copy after the autosave"; exit 1; }
cmp -s "$out/scene.json" "$out/scene.orig.json" || { echo "FAIL: autosave touched the scene file"; exit 1; }
# Session 2: the dialog offers the copy; restore it and save.
"$bin" view "$out/scene.json" --size 1024x640 --log-events --quit-after 12 --screenshot "$out/shot.png" > "$out/log2.txt" 2>&1 &
pid=$!
wait_for "$out/log2.txt" "layout: recovery_restore" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
click_layout "$win" "$out/log2.txt" recovery_restore
wait_for "$out/log2.txt" "edit: restored" || exit 1
ctrl_key "$win" s
wait_for "$out/log2.txt" "edit: saved" || exit 1
wait $pid
DRIVE
e2e_drive 1024x640 "$bin" "$out" "$here" "$out/log1.txt" "$out/log2.txt"
[ ! -e "$out/scene.recovery.json" ] || { echo "FAIL: the recovery copy is still there after saving"; exit 1; }
python3 - "$out/scene.edits.json" <<'PY' || exit 1
import json, sys
e = json.load(open(sys.argv[1]))["edits"]
keys = [x for x in e if x["path"] == "objects.can.avoid"]
assert keys and keys[-1]["value"] is True, "the restored edit was not saved: %r" % e
print("PASS: the edit made before the crash was restored and saved")
PY
