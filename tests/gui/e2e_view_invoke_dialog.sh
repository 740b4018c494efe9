#!/bin/bash
# End-to-end: the invoke dialog (thesis Figure 5.8a, 5.7's sliders). The real `geppetto view` under
# Xvfb with the drinking competence and its invoke dialog open: the contact `friend` is given
# numeric coordinates (typed), "Invoke" is clicked, then the monitor_interval slider of the can in
# the period `reach` is given 25 s by Ctrl+click and typing (beyond the designer's maximum of 10 s),
# and the scene saved with Ctrl+S. Checked: the saved invocation has the can as `can`, the typed
# position for `friend`, and 10 (clamped) for that slider only; and a screenshot.
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# Usage: e2e_view_invoke_dialog.sh GEPPETTO_BINARY [OUTPUT_DIR]
set -u
bin="$1"
out="${2:-$(mktemp -d)}"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib_e2e.sh"
e2e_require
mkdir -p "$out"
e2e_scene "$out/scene.json"
rm -f "$out/scene.edits.json" "$out/shot.png" "$out/scene.recovery.json"
cat > "$out/drive.sh" <<'DRIVE'
#!/bin/bash
set -u
bin="$1"; out="$2"; here="$3"
. "$here/lib_e2e.sh"
"$bin" view "$out/scene.json" --size 1024x760 --log-events --autosave 0 --competence motions/competences/drink.json \
  --invoke-dialog --quit-after 30 --screenshot "$out/shot.png" > "$out/log.txt" 2>&1 &
pid=$!
wait_for "$out/log.txt" "layout: invoke.contact.friend.position" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
click_layout "$win" "$out/log.txt" invoke.contact.friend.position checkbox
wait_for "$out/log.txt" "layout: invoke.contact.friend.z" || exit 1
sleep 0.5
# Keys are held across a UI frame (ImGui samples them once per frame); typed characters are queued.
hold() { xdotool keydown --window "$win" "$1"; sleep 0.15; xdotool keyup --window "$win" "$1"; sleep 0.15; }
for axis in x:-1.5 y:0 z:2.25; do
  click_layout "$win" "$out/log.txt" "invoke.contact.friend.${axis%%:*}"
  hold ctrl+a; xdotool type --window "$win" --delay 40 -- "${axis#*:}"; hold Return
done
sleep 0.3
click_layout "$win" "$out/log.txt" invoke.invoke
wait_for "$out/log.txt" "edit: invoke dialog: invoke motions/competences/drink.json for anna at frame 0" || exit 1
wait_for "$out/log.txt" "layout: invoke.param.reach.monitor_interval.can " || exit 1
sleep 0.5
# Ctrl+click turns the slider into a text field; 25 is typed (the slider's own range stops at 10).
read -r x0 y0 x1 y1 <<<"$(grep '^layout: invoke.param.reach.monitor_interval.can ' "$out/log.txt" | tail -1 | awk '{print $(NF-3), $(NF-2), $(NF-1), $NF}')"
xdotool mousemove --window "$win" $(( x0 + 60 )) $(( (y0 + y1) / 2 )); sleep 0.3
xdotool keydown --window "$win" ctrl; sleep 0.2
xdotool mousedown --window "$win" 1; sleep 0.2; xdotool mouseup --window "$win" 1; sleep 0.2
xdotool keyup --window "$win" ctrl; sleep 0.3
hold ctrl+a; xdotool type --window "$win" --delay 40 "25"; hold Return
xdotool mousemove --window "$win" 200 300  # no tooltip over the screenshot
wait_for "$out/log.txt" "edit: invoke dialog: set monitor_interval (can) in reach" || exit 1
sleep 0.3  # Enter ended the text field: Ctrl+S reaches the window
ctrl_key "$win" s
wait_for "$out/log.txt" "edit: saved" || exit 1
sleep 0.5
# Ctrl+Q quits (writing the screenshot); the window may be gone before the keys are released.
xdotool keydown --window "$win" ctrl q; sleep 0.4; xdotool keyup --window "$win" q ctrl 2>/dev/null
wait $pid
DRIVE
e2e_drive 1024x760 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; exit 1; }
python3 - "$out/scene.json" <<'PY' || exit 1
import json, sys
inv = json.load(open(sys.argv[1]))["actors"][0].get("competences", [])
assert len(inv) == 1 and inv[0]["file"] == "motions/competences/drink.json", "no invocation saved: %r" % inv
i = inv[0]
assert i["contacts"].get("can") == "can", i
f = i["contacts"].get("friend")
assert isinstance(f, list) and all(abs(a - b) < 1e-4 for a, b in zip(f, [-1.5, 0, 2.25])), "friend's typed position: %r" % f
assert i.get("contact_params") == {"reach": {"can": {"monitor_interval": 10}}}, "slider value: %r" % i.get("contact_params")
assert not i.get("params"), i
print("PASS: invoked with the can and friend at %r; monitor_interval (can, reach) typed 25, stored 10" % f)
PY
