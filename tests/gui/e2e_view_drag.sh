#!/bin/bash
# End-to-end: drag an object at frame 100, and frames before 100 are unchanged while later ones are
# recomputed. The real `geppetto view` in an X window under Xvfb, driven by xdotool, on a 160-frame
# scene opened at frame 100: once every frame is computed, click the can (its menu opens), close the
# menu, drag the can 150 pixels to the left, save with Ctrl+S, quit with Ctrl+Q. Checked: the
# viewer's log (the timeline staled from frame 100, not earlier, and computed everything again), the
# saved sidecar (a key of the can at frame 100 where it was dropped), the screenshot, and the
# window's own per-frame dump (--dump) against a straight `geppetto simulate` of the scene before
# the drag: frames 0-99 identical, the can at its new place from frame 100 on.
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
sed -i 's/"frames": 100/"frames": 160/' "$out/scene.json"
cp "$out/scene.json" "$out/before.json"
rm -f "$out/scene.edits.json" "$out/shot.png" "$out/scene.recovery.json" "$out/gui_dump.jsonl"
cat > "$out/drive.sh" <<'DRIVE'
#!/bin/bash
# Runs inside xvfb-run: starts the viewer, waits for its layout lines, clicks through.
set -u
bin="$1"; out="$2"; here="$3"
. "$here/lib_e2e.sh"
"$bin" view "$out/scene.json" --size 1024x640 --frames 100:159 --log-events --autosave 0 --quit-after 40 \
  --dump "$out/gui_dump.jsonl" --screenshot "$out/shot.png" > "$out/log.txt" 2>&1 &
pid=$!
wait_for "$out/log.txt" "layout: pick" || exit 1
win=$(xdotool search --sync --name "Geppetto" | head -1)
# Every frame computed before the edit, so that the frames before 100 are the cached ones.
wait_for "$out/log.txt" "computed: all 160 frames" || exit 1
grep -q "^shown: frame 100 " "$out/log.txt" || { echo "the window does not show frame 100"; exit 1; }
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
wait_for "$out/log.txt" "edit: move can at frame 100" || exit 1
wait_for "$out/log.txt" "stale: frames from" || exit 1
# Recomputed to the end again (the second "computed: all" line).
for _ in $(seq 1 200); do [ "$(grep -c 'computed: all 160 frames' "$out/log.txt")" -ge 2 ] && break; sleep 0.1; done
ctrl_key "$win" s
wait_for "$out/log.txt" "edit: saved" || exit 1
sleep 1  # a second of the recomputed frame on screen before the screenshot
# Ctrl+Q quits (writing the screenshot); the window may be gone before the keys are released.
xdotool keydown --window "$win" ctrl q; sleep 0.4; xdotool keyup --window "$win" q ctrl 2>/dev/null
wait $pid
DRIVE
e2e_drive 1024x640 "$bin" "$out" "$here" "$out/log.txt"
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; exit 1; }
stale=$(grep -m1 '^stale: frames from' "$out/log.txt" | awk '{print $4}')
[ "$stale" = 100 ] || { echo "FAIL: the drag at frame 100 staled the timeline from frame ${stale:-?}, not 100"; exit 1; }
[ "$(grep -c 'computed: all 160 frames' "$out/log.txt")" -ge 2 ] || { echo "FAIL: the frames after 100 were not recomputed"; exit 1; }
"$bin" simulate "$out/before.json" --dump "$out/before_dump.jsonl" > /dev/null || { echo "FAIL: simulate"; exit 1; }
python3 - "$out" <<'PY' || exit 1
import json, sys
out = sys.argv[1]
e = json.load(open(out + "/scene.edits.json"))["edits"]
keys = [x for x in e if x["path"] == "objects.can.position" and x["value"] is not None and x["frame"] == 100]
assert keys, "no position key of the can at frame 100 saved: %r" % e
p = keys[-1]["value"]
# Dragged to the screen's left, which is +x for a camera looking along +z.
assert p[0] > 0.8 + 0.3 and abs(p[1]) < 1e-6, "the can was not moved left along the ground: %r" % p
gui = [json.loads(l) for l in open(out + "/gui_dump.jsonl")]
base = [json.loads(l) for l in open(out + "/before_dump.jsonl")]
assert len(gui) == len(base) == 160, (len(gui), len(base))
for f in range(100):
    assert gui[f] == base[f], "frame %d changed by a drag at frame 100:\n%s\n%s" % (f, gui[f], base[f])
for f in range(100, 160):
    q = gui[f]["objects"]["can"]["position"]
    assert all(abs(a - b) < 1e-4 for a, b in zip(q, p)), "frame %d: the can is at %r, not where it was dropped %r" % (f, q, p)
    assert base[f]["objects"]["can"]["position"] == [0.8, 0, 1.5] or abs(base[f]["objects"]["can"]["position"][0] - 0.8) < 1e-6
actor = sum(gui[f]["actors"] != base[f]["actors"] for f in range(100, 160))
print("PASS: can keyed at frame 100 at %r; frames 0-99 identical to the scene before the drag; "
      "the can there in frames 100-159 (the actor's record differs in %d of them)" % (p, actor))
PY
