#!/bin/bash
# End-to-end: build a small competence in the designer and save it, and the file loads. The real
# `geppetto view --designer` under Xvfb: load motions/drink.bvh, add a period, a contact `can` at
# the place-holder and a left-hand contact point, type a file name, save; then a scene invoking the
# saved file on a can simulates and the actor runs it.
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# On the way, the contact's sphere is dragged in the main view (which shows the clip), and the saved
# contact position is checked to have moved.
# Usage: e2e_view_designer.sh GEPPETTO_BINARY [OUTPUT_DIR]
set -u
bin="$1"
out="${2:-$(mktemp -d)}"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib_e2e.sh"
e2e_require
mkdir -p "$out"
e2e_scene "$out/scene.json"
rm -f "$out/mine.json" "$out/shot.png" "$out/scene.recovery.json"
cat > "$out/drive.sh" <<'DRIVE'
#!/bin/bash
set -u
bin="$1"; out="$2"; here="$3"
. "$here/lib_e2e.sh"
"$bin" view "$out/scene.json" --size 1024x700 --log-events --autosave 0 --designer --quit-after 25 \
  --screenshot "$out/shot.png" > "$out/log.txt" 2>&1 &
pid=$!
wait_for "$out/log.txt" "layout: designer.load_motion" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
click_layout "$win" "$out/log.txt" designer.load_motion
wait_for "$out/log.txt" "edit: designer: loaded" || exit 1
sleep 0.5  # the widgets below move; their new layout lines come next frame
wait_for "$out/log.txt" "layout: designer.add_period" || exit 1
click_layout "$win" "$out/log.txt" designer.add_period
wait_for "$out/log.txt" "edit: designer: period reach" || exit 1
sleep 0.5  # the widgets below move; their new layout lines come next frame
click_layout "$win" "$out/log.txt" designer.add_contact
wait_for "$out/log.txt" "edit: designer: contact can" || exit 1
sleep 0.5  # the widgets below move; their new layout lines come next frame
# The main view shows the clip with the place-holder (pick 1) and the contact can (pick 2) as
# spheres: drag the contact's sphere 120 pixels to the right (+x from the designer's camera).
# Its place is logged again after the contact was added (the first "pick 2" was the scene's actor).
after=$(grep -n "edit: designer: contact can" "$out/log.txt" | head -1 | cut -d: -f1)
for _ in $(seq 1 100); do tail -n +"$after" "$out/log.txt" | grep -q '^layout: pick 2 ' && break; sleep 0.1; done
read -r x y <<<"$(tail -n +"$after" "$out/log.txt" | grep '^layout: pick 2 ' | tail -1 | awk '{print $4, $5}')"
[ -n "$x" ] || { echo "no sphere for the contact can"; exit 1; }
xdotool mousemove --window "$win" "$x" "$y"; sleep 0.3
xdotool mousedown --window "$win" 1; sleep 0.3
for i in 1 2 3 4 5 6; do xdotool mousemove --window "$win" $(( x + 20 * i )) "$y"; sleep 0.2; done
xdotool mouseup --window "$win" 1; sleep 0.5
wait_for "$out/log.txt" "edit: designer: moved contact can to" || exit 1
click_layout "$win" "$out/log.txt" designer.add_point
wait_for "$out/log.txt" "edit: designer: contact point left_hand on can" || exit 1
sleep 0.5  # the widgets below move; their new layout lines come next frame
# The file name, typed into the empty field.
click_layout "$win" "$out/log.txt" designer.file
xdotool type --window "$win" --delay 30 "$out/mine.json"; sleep 0.3
click_layout "$win" "$out/log.txt" designer.save
wait_for "$out/log.txt" "edit: designer: saved competence" || exit 1
wait $pid
DRIVE
e2e_drive 1024x700 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/mine.json" ] || { echo "FAIL: the competence was not saved"; exit 1; }
python3 - "$out" <<'PY' || exit 1
import json, sys
out = sys.argv[1]
c = json.load(open(out + "/mine.json"))
# The contact was added at the place-holder (0.3, 0.9, 0.4) and its sphere dragged to the right at
# its height: the saved position moved along +x, not up or down.
p = c["contacts"][0]["position"]
assert c["contacts"][0]["name"] == "can" and p[0] > 0.3 + 0.1 and abs(p[1] - 0.9) < 1e-3, "the contact did not move: %r" % p
print("PASS: the dragged contact saved at %r" % p)
s = json.load(open(out + "/scene.json"))
s["frames"] = 150
s["actors"][0]["competences"] = [{"time": 0.2, "file": out + "/mine.json", "contacts": {"can": "can"}}]
json.dump(s, open(out + "/invoke.json", "w"))
print("saved competence:", json.dumps(c)[:300])
PY
"$bin" simulate "$out/invoke.json" --dump "$out/dump.jsonl" > /dev/null || { echo "FAIL: a scene invoking the saved competence does not load"; exit 1; }
python3 - "$out/dump.jsonl" <<'PY' || exit 1
import json, sys
phases = set()
for line in open(sys.argv[1]):
    c = json.loads(line)["actors"]["anna"].get("competence")
    if c: phases.add(c.get("phase"))
assert phases & {"walking", "running"}, "the saved competence never ran: %r" % phases
print("PASS: the designed competence loads and runs: %r" % sorted(phases))
PY
