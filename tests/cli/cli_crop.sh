#!/usr/bin/env bash
# `pushview crop`: a dataset cut to windows around each target. A bad scene
# is skipped with one line naming its file (exit 1, the rest written); a bad
# --size or an output that is the input: one line, exit 2, nothing written.
# The crops are valid scenes the pipeline runs on.
set -u
PV="$1"; ROOT="$2"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
unset DISPLAY
fail=0
say() { echo "$1"; if [ "${1:0:4}" = "FAIL" ]; then fail=1; fi; return 0; }
mkdir -p "$T/in"
cp -r "$ROOT/benchmarks/scenes/apple_dusk_01" "$T/in/a"
cp -r "$ROOT/benchmarks/scenes/lemon_shade_02" "$T/in/b"
mkdir -p "$T/in/broken"; echo '{"format": "pushview-scene/1", "camera": 5}' > "$T/in/broken/scene.json"

"$PV" crop --scenes "$T/in" --out "$T/out" --size 160x120 >"$T/stdout" 2>"$T/err"; rc=$?
[ "$rc" -eq 1 ] && say "ok   bad scene: exit 1" || say "FAIL bad scene: exit $rc, expected 1"
[ "$(wc -l < "$T/err")" -eq 1 ] && grep -q "broken/scene.json" "$T/err" && say "ok   bad scene: $(cat "$T/err")" \
  || { say "FAIL bad scene: stderr is not one line naming broken/scene.json:"; cat "$T/err"; }
grep -q "crop: 2 of 3 scenes cut to 160x120" "$T/stdout" && say "ok   two of three written" || { say "FAIL summary line:"; cat "$T/stdout"; }
[ ! -e "$T/out/broken" ] && say "ok   nothing written for the bad scene" || say "FAIL out/broken exists"
"$PV" validate "$T/out" > "$T/val" 2>&1 && say "ok   the crops are valid scenes" || { say "FAIL validate:"; cat "$T/val"; }
w=$(jq '.camera.width' "$T/out/a/scene.json"); h=$(jq '.camera.height' "$T/out/a/scene.json")
[ "$w" = 160 ] && [ "$h" = 120 ] && say "ok   camera 160x120" || say "FAIL camera ${w}x${h}"
"$PV" run --scene "$T/out/a" --out "$T/run" > /dev/null 2>&1 && [ -f "$T/run/result.json" ] \
  && say "ok   the pipeline runs on a crop" || say "FAIL pushview run on the crop"

check2() {  # check2 NAME WORD ARGS...: exit 2, one stderr line holding WORD, nothing in $T/out2
  local name="$1" word="$2"; shift 2
  rm -rf "$T/out2"
  "$PV" crop "$@" 2>"$T/err" >/dev/null; local rc=$?
  if [ "$rc" -eq 2 ] && [ "$(wc -l < "$T/err")" -eq 1 ] && grep -q -- "$word" "$T/err" && [ -z "$(ls -A "$T/out2" 2>/dev/null)" ]; then
    say "ok   $name: $(cat "$T/err")"
  else
    say "FAIL $name: exit $rc, stderr:"; cat "$T/err"
  fi
}
check2 size_word "not a size" --scenes "$T/in" --out "$T/out2" --size big
check2 size_tail "not a size" --scenes "$T/in" --out "$T/out2" --size 120x
check2 size_tiny "at least 16" --scenes "$T/in" --out "$T/out2" --size 8
check2 same_dir "would overwrite" --scenes "$T/in" --out "$T/in"
check2 no_dataset "not a directory" --scenes "$T/missing" --out "$T/out2"
check2 around_word "neither target nor each" --scenes "$T/in" --out "$T/out2" --around all
check2 min_visible "at least 1" --scenes "$T/in" --out "$T/out2" --around each --min-visible-px 0

# One window per fruit: each its own target, ids <scene>_f<fruit id>, valid scenes.
"$PV" crop --scenes "$T/in" --out "$T/each" --size 160 --around each >"$T/stdout" 2>/dev/null; rc=$?
n=$(sed -n 's/.*: \([0-9]*\) windows into.*/\1/p' "$T/stdout")
dirs=$(ls "$T/each" | wc -l)
[ "$rc" -eq 1 ] && [ -n "$n" ] && [ "$n" -gt 2 ] && [ "$n" -eq "$dirs" ] && say "ok   --around each: $n windows from 2 scenes" \
  || { say "FAIL --around each: exit $rc, '$n' windows, $dirs directories"; cat "$T/stdout"; }
bad=0
for d in "$T/each"/*/; do
  id=$(basename "$d"); t=$(jq '[.fruits[]|select(.target)]|length' "$d/scene.json"); tid=$(jq '.fruits[]|select(.target)|.id' "$d/scene.json")
  [ "$t" = 1 ] && [[ "$id" == *_f"$tid" ]] || { say "FAIL $id: $t targets, target id $tid"; bad=1; }
done
[ "$bad" -eq 0 ] && say "ok   --around each: one target per window, named by it"
"$PV" validate "$T/each" > "$T/val" 2>&1 && say "ok   --around each: valid scenes" || { say "FAIL validate each:"; tail -3 "$T/val"; }

rm -rf "$T/out3"
"$PV" crop --scenes "$T/in" --out "$T/out3" --size 2000 >/dev/null 2>"$T/err"; rc=$?
[ "$rc" -eq 1 ] && [ "$(grep -c 'does not fit' "$T/err")" -eq 2 ] && [ -z "$(ls -A "$T/out3" 2>/dev/null)" ] \
  && say "ok   a window larger than the frames: each scene skipped, nothing written" \
  || { say "FAIL window larger than the frames: exit $rc"; cat "$T/err"; }
exit $fail
