# Shared pieces of the end-to-end GUI scripts (sourced, not a test itself: the test glob is e2e_*).
# The viewer prints "layout: NAME x0 y0 x1 y1" for its widgets and "edit: ..." for each edit when
# run with --log-events; these helpers wait for those lines and click where they say.

# Skips (exit 77) when the X tools are missing.
e2e_require() {
  command -v xvfb-run >/dev/null && command -v xdotool >/dev/null || { echo "SKIP: xvfb-run or xdotool missing"; exit 77; }
}

# The small scene every script edits: one can in front of one actor, one camera.
e2e_scene() {
  cat > "$1" <<'JSON'
{"format": "geppetto-scene/1", "fps": 25, "frames": 100,
 "objects": [{"id": "can", "shape": {"box": [0.6, 0.8, 0.6]}, "position": [0.8, 0, 1.5],
              "features": {"interest": 0.2}, "colour": [0.85, 0.15, 0.1]}],
 "actors": [{"id": "anna", "position": [-0.8, 0, 0]}],
 "cameras": [{"name": "main", "position": [0, 2.2, -4.5], "target": [0, 0.6, 0.8], "fov_deg": 50}]}
JSON
}

# wait_for LOG PATTERN: up to 20 s for a line matching PATTERN.
wait_for() { for _ in $(seq 1 200); do grep -q "$2" "$1" && return 0; sleep 0.1; done; echo "timeout waiting for $2"; return 1; }

# click WINDOW X Y: a press and release long enough for ImGui to see (it samples once per frame).
click() { xdotool mousemove --window "$1" "$2" "$3"; sleep 0.3; xdotool mousedown --window "$1" 1; sleep 0.2; xdotool mouseup --window "$1" 1; sleep 0.5; }

# click_layout WINDOW LOG NAME [checkbox]: clicks the centre of widget NAME (its box for a checkbox),
# where its latest layout line puts it.
click_layout() {
  local line x0 y0 x1 y1
  line=$(grep "^layout: $3 " "$2" | tail -1)
  [ -n "$line" ] || { echo "no layout line for $3"; return 1; }
  read -r x0 y0 x1 y1 <<<"$(echo "$line" | awk '{print $(NF-3), $(NF-2), $(NF-1), $NF}')"
  if [ "${4:-}" = checkbox ]; then click "$1" $(( x0 + 8 )) $(( (y0 + y1) / 2 )); else click "$1" $(( (x0 + x1) / 2 )) $(( (y0 + y1) / 2 )); fi
}

# click_pick WINDOW LOG ID: clicks the screen point the viewer reported for pick id ID.
click_pick() {
  local x y
  read -r x y <<<"$(grep -m1 "^layout: pick $3 " "$2" | awk '{print $4, $5}')"
  xdotool mousemove --window "$1" "$x" "$y"; sleep 0.3; xdotool click --window "$1" 1
}

# ctrl_key WINDOW KEY: held long enough to span a UI frame.
ctrl_key() { xdotool keydown --window "$1" ctrl "$2"; sleep 0.6; xdotool keyup --window "$1" "$2" ctrl; }

# e2e_drive SCREEN BIN OUT HERE LOG...: runs OUT/drive.sh under Xvfb at SCREEN (WxH), prints the
# viewer's logs, and exits 1 if the drive script failed.
e2e_drive() {
  local screen="$1" bin="$2" out="$3" here="$4" rc
  shift 4
  chmod +x "$out/drive.sh"
  xvfb-run -a -s "-screen 0 ${screen}x24" "$out/drive.sh" "$bin" "$out" "$here"
  rc=$?
  cat "$@" 2>/dev/null
  [ $rc -eq 0 ] || { echo "FAIL: the drive script failed ($rc)"; exit 1; }
}
