#!/bin/bash
# End-to-end: invoke the drinking competence on a can by clicking. The real `geppetto view` under
# Xvfb with the drinking competence active: click the can, open "Invoke competence", choose "as
# can", save, and check the saved scene invokes motions/competences/drink.json with the can as its
# `can` contact at the current frame, and that the simulated actor then drinks (the dump).
# Exits 77 (skipped) when Xvfb or xdotool is missing.
# Usage: e2e_view_invoke.sh GEPPETTO_BINARY [OUTPUT_DIR]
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
"$bin" view "$out/scene.json" --size 1024x640 --log-events --autosave 0 --competence motions/competences/drink.json \
  --quit-after 20 --screenshot "$out/shot.png" > "$out/log.txt" 2>&1 &
pid=$!
wait_for "$out/log.txt" "layout: pick" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
click_pick "$win" "$out/log.txt" 1
wait_for "$out/log.txt" "layout: action.Invoke competence" || exit 1
# Hovering opens the submenu; its items are logged when first drawn.
read -r x0 y0 x1 y1 <<<"$(grep -m1 '^layout: action.Invoke competence ' "$out/log.txt" | awk '{print $(NF-3), $(NF-2), $(NF-1), $NF}')"
xdotool mousemove --window "$win" $(( (x0 + x1) / 2 )) $(( (y0 + y1) / 2 )); sleep 0.6
wait_for "$out/log.txt" "layout: competence.can" || exit 1
# Along the row to the submenu, then down to the item (ImGui keeps the submenu open on the way).
read -r cx0 cy0 cx1 cy1 <<<"$(grep -m1 '^layout: competence.can ' "$out/log.txt" | awk '{print $(NF-3), $(NF-2), $(NF-1), $NF}')"
xdotool mousemove --window "$win" $(( cx0 + 10 )) $(( (y0 + y1) / 2 )); sleep 0.3
click "$win" $(( (cx0 + cx1) / 2 )) $(( (cy0 + cy1) / 2 ))
wait_for "$out/log.txt" "edit: invoke on can as can" || exit 1
ctrl_key "$win" s
wait_for "$out/log.txt" "edit: saved" || exit 1
wait $pid
DRIVE
e2e_drive 1024x640 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; exit 1; }
python3 - "$out/scene.json" <<'PY' || exit 1
import json, sys
inv = json.load(open(sys.argv[1]))["actors"][0].get("competences", [])
assert inv and inv[0]["file"] == "motions/competences/drink.json" and inv[0]["contacts"].get("can") == "can", "no invocation saved: %r" % inv
print("PASS: drink invoked on the can: %r" % inv)
PY
"$bin" simulate "$out/scene.json" --dump "$out/dump.jsonl" > /dev/null || { echo "FAIL: the saved scene does not simulate"; exit 1; }
python3 - "$out/dump.jsonl" <<'PY' || exit 1
import json, sys
phases = set()
for line in open(sys.argv[1]):
    c = json.loads(line)["actors"]["anna"].get("competence")
    if c: phases.add(c.get("phase"))
assert phases & {"walking", "running"}, "the actor never started the competence: %r" % phases
print("PASS: the competence runs: phases %r" % sorted(p for p in phases if p))
PY
