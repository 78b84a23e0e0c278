#!/usr/bin/env bash
# `pushview` on hostile input files (docs/format.md, "Bad input"): numbers
# beyond a double, invalid UTF-8, NUL bytes and fractions in fields, cameras
# outside their bounds, oversized or corrupt PNG headers, a FIFO, symlink
# loops and escapes, over-long names, a push_model with bad parent indices.
# Each must give exit 2, exactly one stderr line naming the file, no
# result.json, and return promptly (a FIFO must not hang).
# RGBA and 16-bit colour images are converted, so those runs succeed.
set -u
PV="$1"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
/usr/bin/python3 - "$T" <<'PY' || { echo "python3 needed"; exit 1; }
import sys, zlib, struct, os, json
t = sys.argv[1]
def chunk(k, d): return struct.pack('>I', len(d)) + k + d + struct.pack('>I', zlib.crc32(k + d) & 0xffffffff)
def png(path, w, h, ctype, bits, pixel, rows=None):
    row = b'\0' + pixel * w
    data = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, bits, ctype, 0, 0, 0))
            + chunk(b'IDAT', zlib.compress(row * (h if rows is None else rows))) + chunk(b'IEND', b''))
    open(path, 'wb').write(data)
    return data
os.makedirs(t + '/base')
png(t + '/base/rgb.png', 64, 48, 2, 8, bytes([60, 90, 200]))
png(t + '/base/depth.png', 64, 48, 0, 16, struct.pack('>H', 800))
png(t + '/rgba.png', 64, 48, 6, 8, bytes([60, 90, 200, 255]))
png(t + '/rgb16.png', 64, 48, 2, 16, struct.pack('>HHH', 15000, 23000, 51000))
png(t + '/grey.png', 64, 48, 0, 8, bytes([90]))
png(t + '/one.png', 1, 1, 2, 8, bytes([1, 2, 3]))
# Headers announcing huge images, with only one row of data behind them.
png(t + '/huge65535.png', 65535, 65535, 2, 8, bytes([0, 0, 0]), rows=0)
png(t + '/huge30000.png', 30000, 30000, 2, 8, bytes([0, 0, 0]), rows=0)
# A corrupt IDAT CRC: libpng's "IDAT: CRC error".
good = open(t + '/base/depth.png', 'rb').read()
i = good.index(b'IDAT') + 4
n = struct.unpack('>I', good[i - 8:i - 4])[0]
bad = bytearray(good); bad[i + n] ^= 0xFF
open(t + '/crc.png', 'wb').write(bytes(bad))
cam = {"width": 64, "height": 48, "fx": 60, "fy": 60, "cx": 31.5, "cy": 23.5, "depth_scale_m": 0.001}
json.dump(cam, open(t + '/cam.json', 'w'))
def scene(name, text=None, **over):
    d = t + '/' + name
    os.makedirs(d, exist_ok=True)
    for f in ('rgb.png', 'depth.png'):
        if not os.path.lexists(d + '/' + f): os.link(t + '/base/' + f, d + '/' + f)
    if text is None:
        c = dict(cam); c.update(over.pop('camera', {}))
        j = {"camera": c}; j.update(over)
        text = json.dumps(j)
    open(d + '/scene.json', 'wb').write(text.encode('utf-8', 'surrogateescape') if isinstance(text, str) else text)
base = json.dumps({"camera": cam})
scene('num_1e400', base.replace('"fx": 60', '"fx": 1e400'))
scene('bad_utf8', base[:-1].encode() + b', "lighting": "sunny\xff\xfe"}')
scene('width_frac', camera={"width": 64.7})
scene('fx_1e308', camera={"fx": 1e308})
scene('fx_1e5', camera={"fx": 1e5})
scene('cx_far', camera={"cx": 1e9})
scene('nul_name', rgb="rgb.png\u0000.txt")
scene('long_name', rgb="a" * 300 + ".png")
scene('loop'); os.remove(t + '/loop/rgb.png'); os.symlink('rgb.png', t + '/loop/rgb.png')
scene('escape'); os.remove(t + '/escape/rgb.png'); os.symlink('../base/rgb.png', t + '/escape/rgb.png')
scene('fifo'); os.remove(t + '/fifo/rgb.png'); os.mkfifo(t + '/fifo/rgb.png')
scene('crc'); os.remove(t + '/crc/depth.png'); os.link(t + '/crc.png', t + '/crc/depth.png')
scene('huge65535'); os.remove(t + '/huge65535/rgb.png'); os.link(t + '/huge65535.png', t + '/huge65535/rgb.png')
scene('huge30000'); os.remove(t + '/huge30000/rgb.png'); os.link(t + '/huge30000.png', t + '/huge30000/rgb.png')
scene('one_px', camera={"width": 1, "height": 1, "cx": 0, "cy": 0})
scene('grey_rgb'); os.remove(t + '/grey_rgb/rgb.png'); os.link(t + '/grey.png', t + '/grey_rgb/rgb.png')
scene('rgba'); os.remove(t + '/rgba/rgb.png'); os.link(t + '/rgba.png', t + '/rgba/rgb.png')
scene('rgb16'); os.remove(t + '/rgb16/rgb.png'); os.link(t + '/rgb16.png', t + '/rgb16/rgb.png')
scene('deep', '{"camera": %s, "push_model": %s1%s}' % (json.dumps(cam), '[' * 100000, ']' * 100000))
# A full scene with a push_model whose leaf / fruit parent is out of range.
def full(name, leaf_parent, fruit_parent):
    d = t + '/' + name
    os.makedirs(d)
    for f in ('rgb.png', 'depth.png'): os.link(t + '/base/' + f, d + '/' + f)
    png(d + '/m.png', 64, 48, 0, 8, bytes([0]))
    br = {"id": 1, "parent": -1, "p0": [-0.2, 0, 1], "p1": [0.2, 0, 1], "radius": 0.01, "rgb": [0.3, 0.2, 0.1], "tex_v0": 0}
    pm = {"generator": "pushview-sim", "version": 1, "seed": 7,
          "params": {"fruit": "apple", "lighting": "sunny", "level": "mid", "attempt": 0}, "camera": cam,
          "sensor_seed": 1, "bark_seed": 2, "sun_dir": [0, 0, 0], "exposure_jitter": 1.0, "branches": [br],
          "leaves": [{"parent": leaf_parent, "base": [0, 0, 1], "axis": [1, 0, 0], "normal": [0, 0, 1], "length": 0.07,
                      "width": 0.03, "fold": 0.2, "curl": 0.1, "rgb": [0.2, 0.4, 0.1]}],
          "fruits": [{"id": 1, "type": "apple", "target": True, "parent": fruit_parent, "center": [0, 0.05, 1],
                      "radii": [0.04, 0.04, 0.04], "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1], "stem_top": [0, 0.01, 1],
                      "rgb": [0.8, 0.1, 0.1], "rgb2": [0.6, 0.5, 0.1], "tex_seed": 3}],
          "background": {"blobs": [], "ground_y": 1.4, "sky_z": 30, "ground_rgb": [0.3, 0.3, 0.2], "tex_seed": 4}}
    s = {"format": "pushview-scene/1", "camera": cam, "rgb": "rgb.png", "depth": "depth.png", "lighting": "sunny",
         "fruits": [{"id": 1, "type": "apple", "target": True, "center_m": [0, 0.05, 1], "radii_m": [0.04, 0.04, 0.04],
                     "mask_full": "m.png", "mask_visible": "m.png", "visible_fraction": 0}],
         "branches": [], "push_model": pm}
    json.dump(s, open(d + '/scene.json', 'w'))
full('leaf_parent', 5, 0)
full('fruit_parent', 0, -7)
open(t + '/config_int.json', 'w').write('{"hough3d": {"threshold": 99999999999}}')
open(t + '/config_1e400.json', 'w').write('{"hough3d": {"cell_m": 1e400}}')
PY

# expect NAME EXPECTED_FILE EXPECTED_WORDS -- pushview ARGS...
expect() {
  local name=$1 file=$2 words=$3; shift 4
  local out="$T/out_$name"
  timeout 20 "$PV" "$@" --out "$out" 2>"$T/err" >/dev/null
  local rc=$? lines; lines=$(wc -l < "$T/err")
  local bad=0
  if [ "$rc" -ne 2 ]; then echo "FAIL $name: exit $rc, expected 2"; bad=1; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $name: $lines lines on stderr, expected 1"; bad=1; fi
  if ! grep -qF -- "$file" "$T/err" || ! grep -qiE -- "$words" "$T/err"; then
    echo "FAIL $name: message lacks '$file' / '$words'"; bad=1; fi
  if [ -e "$out/result.json" ]; then echo "FAIL $name: result.json written"; bad=1; fi
  if [ "$bad" -ne 0 ]; then cat "$T/err"; fail=1; else echo "ok   $name: $(cat "$T/err")"; fi
}
run_scene() { expect "$1" "$2" "$3" -- run --scene "$T/$1"; }
run_scene num_1e400 scene.json "number overflow"
run_scene bad_utf8 scene.json "UTF-8"
run_scene width_frac scene.json "not a whole number"
run_scene fx_1e308 scene.json "implausible"
run_scene fx_1e5 scene.json "implausible"
run_scene cx_far scene.json "principal point"
run_scene nul_name scene.json "NUL"
run_scene long_name scene.json "too long"
run_scene loop rgb.png "symbolic links|symlink loop"
run_scene escape scene.json "resolves outside the scene directory"
run_scene fifo rgb.png "FIFO"
run_scene crc depth.png "CRC"
run_scene huge65535 rgb.png "65535x65535.*PUSHVIEW_MAX_IMAGE_PIXELS"
run_scene huge30000 rgb.png "30000x30000"
run_scene one_px scene.json "outside 16"
run_scene grey_rgb rgb.png "RGB or RGBA"
run_scene deep scene.json "nested deeper"
expect raw_huge huge65535.png "limit" -- run --rgb "$T/huge65535.png" --depth "$T/base/depth.png" --camera "$T/cam.json"
expect config_int config_int.json "out of range" -- run --scene "$T/rgba" --config "$T/config_int.json"
expect config_1e400 config_1e400.json "number overflow" -- run --scene "$T/rgba" --config "$T/config_1e400.json"
for name in leaf_parent fruit_parent; do
  expect "$name" scene.json "parent out of range" -- push-sim --scene "$T/$name" --point 0,0,1 --direction 0,1,0 --distance 0.05
done
# A newline in a file name is escaped: the error stays one line.
expect newline_name 'no\nsuch.png' "not found" -- run --rgb "$T/no
such.png" --depth "$T/base/depth.png" --camera "$T/cam.json"
# A too-small cap set by the user is honoured (the base frame is 64 x 48).
PUSHVIEW_MAX_IMAGE_PIXELS=1000 expect env_cap scene.json "limit of 1000 pixels" -- run --scene "$T/rgba"
# Converted, not refused: RGBA and 16-bit colour.
for name in rgba rgb16; do
  if timeout 60 "$PV" run --scene "$T/$name" --out "$T/out_$name" >/dev/null 2>"$T/err" && [ -s "$T/out_$name/result.json" ]; then
    echo "ok   $name: converted and run"
  else
    echo "FAIL $name: not run ($(cat "$T/err"))"; fail=1
  fi
done
exit $fail
