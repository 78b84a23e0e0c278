#!/usr/bin/env bash
# `pushview run` on bad input: exit code 2, one line on stderr naming the
# file, and no result.json written.
set -u
PV="$1"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
cam='{"width": 64, "height": 48, "fx": 60, "fy": 60, "cx": 31.5, "cy": 23.5, "depth_scale_m": 0.001}'
python3 - "$T" <<'PY' || { echo "python3 needed"; exit 1; }
import sys, zlib, struct, os
def png(path, w, h, ch, bits, value):
    # Minimal PNG writer: colour type 0 (grey) or 2 (RGB).
    ctype = 2 if ch == 3 else 0
    bpp = ch * bits // 8
    row = bytes([0]) + (value.to_bytes(bits // 8, 'big') * ch) * w
    raw = row * h
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    data = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, bits, ctype, 0, 0, 0)) \
        + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
    open(path, 'wb').write(data)
t = sys.argv[1]
os.makedirs(t + '/base')
png(t + '/base/rgb.png', 64, 48, 3, 8, 90)
png(t + '/base/depth.png', 64, 48, 1, 16, 800)
png(t + '/depth8.png', 64, 48, 1, 8, 80)
png(t + '/depth_small.png', 32, 24, 1, 16, 800)
png(t + '/depth_zero.png', 64, 48, 1, 16, 0)
PY
mk() {  # mk NAME SCENE_JSON: a copy of the base scene with that scene.json
  mkdir -p "$T/$1"; cp "$T/base/rgb.png" "$T/base/depth.png" "$T/$1/"; printf '%s' "$2" > "$T/$1/scene.json"; }
ok_json="{\"camera\": $cam}"
mk missing_png "$ok_json"; rm "$T/missing_png/rgb.png"
mk corrupt_png "$ok_json"; echo garbage > "$T/corrupt_png/depth.png"
mk size_mismatch "$ok_json"; cp "$T/depth_small.png" "$T/size_mismatch/depth.png"
mk depth_8bit "$ok_json"; cp "$T/depth8.png" "$T/depth_8bit/depth.png"
mk camera_missing '{"camera": {"width": 64, "height": 48, "fx": 60, "fy": 60, "cx": 31.5, "depth_scale_m": 0.001}}'
mk camera_fx '{"camera": {"width": 64, "height": 48, "fx": -1, "fy": 60, "cx": 31.5, "cy": 23.5, "depth_scale_m": 0.001}}'
mk depth_zero "$ok_json"; cp "$T/depth_zero.png" "$T/depth_zero/depth.png"
mk invalid_json '{"camera": '
mk outside_path "{\"camera\": $cam, \"rgb\": \"../base/rgb.png\"}"
check() {  # check NAME EXPECTED_FILE EXPECTED_WORDS
  local out="$T/out_$1"
  "$PV" run --scene "$T/$1" --out "$out" 2>"$T/err" >/dev/null
  local rc=$?
  local lines; lines=$(wc -l < "$T/err")
  if [ "$rc" -ne 2 ]; then echo "FAIL $1: exit $rc, expected 2"; fail=1; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $1: $lines lines on stderr, expected 1"; cat "$T/err"; fail=1; fi
  if ! grep -q "$2" "$T/err" || ! grep -qi "$3" "$T/err"; then echo "FAIL $1: message lacks '$2' / '$3':"; cat "$T/err"; fail=1; fi
  if [ -e "$out/result.json" ]; then echo "FAIL $1: result.json written"; fail=1; fi
  [ "$fail" -eq 0 ] && echo "ok   $1: $(cat "$T/err")"
}
check missing_png rgb.png "not found"
check corrupt_png depth.png "corrupt"
check size_mismatch depth.png "32x24"
check depth_8bit depth.png "16-bit"
check camera_missing scene.json '"cy"'
check camera_fx scene.json "focal length"
check depth_zero depth.png "all zero"
check invalid_json scene.json "not valid JSON"
check outside_path scene.json "resolves outside the scene directory"
# A malformed --target-px names the option; a bad target_px in a config names the file.
for bad in "12" "a,b" "3,-4" "1,2,3"; do
  "$PV" run --scene "$T/base" --out "$T/out_tp" --target-px "$bad" 2>"$T/err" >/dev/null
  rc=$?
  if [ "$rc" -ne 2 ] || [ "$(wc -l < "$T/err")" -ne 1 ] || ! grep -q -- "--target-px" "$T/err" || [ -e "$T/out_tp/result.json" ]; then
    echo "FAIL --target-px $bad: exit $rc:"; cat "$T/err"; fail=1
  else echo "ok   --target-px $bad: $(cat "$T/err")"; fi
done
printf '{"target_px": [1]}' > "$T/tp.json"
"$PV" run --scene "$T/base" --out "$T/out_tpc" --config "$T/tp.json" 2>"$T/err" >/dev/null
rc=$?
if [ "$rc" -ne 2 ] || ! grep -q "tp.json" "$T/err" || ! grep -q "target_px" "$T/err"; then
  echo "FAIL config target_px: exit $rc:"; cat "$T/err"; fail=1
else echo "ok   config target_px: $(cat "$T/err")"; fi
# A pixel outside the 64x48 frame is refused too (a detection in another
# image's coordinates), not run to a silent no_fruit; the message names the
# option or the config file that gave it.
mk good "$ok_json"
printf '{"target_px": [5, 48]}' > "$T/tp_out.json"
for how in "--target-px 64,5" "--config $T/tp_out.json"; do
  # shellcheck disable=SC2086
  "$PV" run --scene "$T/good" --out "$T/out_tpo" $how 2>"$T/err" >/dev/null
  rc=$?
  origin=${how%% *}; [ "$origin" = "--config" ] && origin=tp_out.json
  if [ "$rc" -ne 2 ] || [ "$(wc -l < "$T/err")" -ne 1 ] || ! grep -q -- "$origin" "$T/err" \
     || ! grep -q "outside the 64x48 image" "$T/err" || [ -e "$T/out_tpo/result.json" ]; then
    echo "FAIL target pixel outside the image ($how): exit $rc:"; cat "$T/err"; fail=1
  else echo "ok   target pixel outside the image ($how): $(cat "$T/err")"; fi
done
# Inside the frame (the last pixel) it runs.
"$PV" run --scene "$T/good" --out "$T/out_tpi" --target-px 63,47 >/dev/null 2>"$T/err"
rc=$?
if [ "$rc" -ne 0 ] || [ ! -e "$T/out_tpi/result.json" ]; then
  echo "FAIL target pixel 63,47 in the frame: exit $rc:"; cat "$T/err"; fail=1
else echo "ok   target pixel 63,47 in the frame runs"; fi
exit $fail
