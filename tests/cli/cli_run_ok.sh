#!/usr/bin/env bash
# `pushview run` on a good frame exits 0 and writes a contract-shaped result.
set -eu
PV="$1"
ROOT="${2:-}"  # the project, for a committed scene with several fruit
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
python3 - "$T" <<'PY'
import sys, zlib, struct, json, math
t = sys.argv[1]
W, H, f = 320, 240, 300.0
def chunk(k, d): return struct.pack('>I', len(d)) + k + d + struct.pack('>I', zlib.crc32(k + d) & 0xffffffff)
def png(path, rows, bits, ctype):
    raw = b''.join(b'\x00' + r for r in rows)
    open(path, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', W, H, bits, ctype, 0, 0, 0))
                           + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
rgb, dep = [], []
for v in range(H):
    r, d = bytearray(), bytearray()
    for u in range(W):
        r2 = (u - 160) ** 2 + (v - 120) ** 2
        inside = r2 < 18 ** 2
        bar = 124 <= v < 132
        if bar: r += bytes([96, 78, 62]); z = 550
        # an orange's front: a sphere of 36 mm (18 px at 0.6 m, 2 mm per px), nearest at 600 mm
        elif inside: r += bytes([240, 130, 20]); z = round(636 - math.sqrt(max(0.0, 36 ** 2 - 4 * r2)))
        else: r += bytes([70, 110, 60]); z = 1500
        d += z.to_bytes(2, 'big')
    rgb.append(bytes(r)); dep.append(bytes(d))
png(t + '/rgb.png', rgb, 8, 2); png(t + '/depth.png', dep, 16, 0)
cam = {"width": W, "height": H, "fx": f, "fy": f, "cx": 159.5, "cy": 119.5, "depth_scale_m": 0.001}
json.dump(cam, open(t + '/camera.json', 'w'))
import os; os.makedirs(t + '/scene_a')
for n in ('rgb.png', 'depth.png'): open(t + '/scene_a/' + n, 'wb').write(open(t + '/' + n, 'rb').read())
json.dump({"format": "pushview-scene/1", "camera": cam, "rgb": "rgb.png", "depth": "depth.png"}, open(t + '/scene_a/scene.json', 'w'))
PY
"$PV" run --rgb "$T/rgb.png" --depth "$T/depth.png" --camera "$T/camera.json" --out "$T/out_raw"
"$PV" run --scene "$T/scene_a" --out "$T/out_scene" --fruit orange
# A named target: on the fruit (and just beside it) it is found; far from any fruit, no_fruit.
"$PV" run --scene "$T/scene_a" --out "$T/out_req_on" --target-px 160,112
"$PV" run --scene "$T/scene_a" --out "$T/out_req_near" --target-px 182,112
"$PV" run --scene "$T/scene_a" --out "$T/out_req_far" --target-px 20,20
python3 - "$T" <<'PY'
import json, sys
for d in ('out_raw', 'out_scene'):
    j = json.load(open(sys.argv[1] + '/' + d + '/result.json'))
    assert j['format'] == 'pushview-result/1', j
    assert j['status'] in ('ok', 'no_fruit', 'not_occluded', 'no_branch'), j['status']
    assert j['fruit'] is not None and j['fruit']['type'] == 'orange', j['fruit']
    assert 'total' in j['timings_ms']
    print(d, j['status'], j['fruit']['occlusion_ratio'])
assert json.load(open(sys.argv[1] + '/out_scene/result.json'))['scene'] == 'scene_a'
assert json.load(open(sys.argv[1] + '/out_scene/result.json'))['target_source'] == 'auto'
for d in ('out_req_on', 'out_req_near'):
    j = json.load(open(sys.argv[1] + '/' + d + '/result.json'))
    assert j['target_source'] == 'request' and j['fruit'] is not None, (d, j['status'])
far = json.load(open(sys.argv[1] + '/out_req_far/result.json'))
assert far['target_source'] == 'request' and far['status'] == 'no_fruit' and far['fruit'] is None, far['status']
PY
# --explain: the automatic choice's candidates, one starred; a single
# candidate or a named pixel say there was no ranking.
"$PV" run --scene "$T/scene_a" --out "$T/out_explain1" --fruit orange --explain > "$T/explain1"
grep -q "one fruit candidate: no ranking" "$T/explain1"
"$PV" run --scene "$T/scene_a" --out "$T/out_explain2" --target-px 160,112 --explain > "$T/explain2"
grep -q "target named by pixel: no ranking" "$T/explain2"
if [ -n "$ROOT" ]; then
  "$PV" run --scene "$ROOT/benchmarks/scenes/apple_overcast_01" --out "$T/out_explain3" --explain > "$T/explain3"
  grep -q "score = completed area x centrality x weights" "$T/explain3"
  rows=$(grep -cE '^[* ]  (apple|lemon|orange)' "$T/explain3")
  starred=$(grep -cE '^\*  ' "$T/explain3")
  [ "$rows" -ge 2 ] && [ "$starred" -eq 1 ] || { echo "FAIL --explain: $rows rows, $starred starred"; cat "$T/explain3"; exit 1; }
  echo "ok   --explain: $rows candidates, one chosen"
  # ... and the 3D lines: one row per kept line, at most one pushed, and the
  # lines the two checks dropped, each with why.
  lines_explained() {  # FILE: the kept and dropped counts of the header match the rows
    local kept dropped
    kept=$(sed -n 's/^3D lines (docs\/method.md, stages 9-10): \([0-9]*\) kept, \([0-9]*\) dropped.*/\1/p' "$1")
    dropped=$(sed -n 's/^3D lines (docs\/method.md, stages 9-10): \([0-9]*\) kept, \([0-9]*\) dropped.*/\2/p' "$1")
    [ -n "$kept" ] && [ "$(grep -c '^  line ' "$1")" -eq "$kept" ] && [ "$(grep -c '^  dropped ' "$1")" -eq "$dropped" ] &&
      [ "$(grep -c -- '<- pushed' "$1")" -le 1 ] || { echo "FAIL --explain lines: $1"; cat "$1"; exit 1; }
  }
  lines_explained "$T/explain3"
  "$PV" run --scene "$ROOT/benchmarks/scenes-stress/orange_backlit_hard_mid" --out "$T/out_explain4" --explain > "$T/explain4"
  lines_explained "$T/explain4"
  grep -qE '^  dropped .*crosses line [0-9]+ \(' "$T/explain4" || { echo "FAIL: no crossing line reported"; cat "$T/explain4"; exit 1; }
  grep -qE '^  dropped .*stands out on [0-9]+% of its samples' "$T/explain4" || { echo "FAIL: no depth-check drop reported"; cat "$T/explain4"; exit 1; }
  echo "ok   --explain: kept and dropped lines listed"
fi
