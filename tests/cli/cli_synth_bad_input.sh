#!/usr/bin/env bash
# `pushview synth` on bad options and seeds files: exit code 2, one line on
# stderr naming the option or the file and the problem, no scene written.
set -u
PV="$1"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
printf 'a apple sunny mid 5 colour=green\n' > "$T/badkey.txt"
printf 'a apple sunny mid 5 cluster=9\n' > "$T/badcluster.txt"
printf 'a apple sunny mid 5 variety=unripe\n' > "$T/badvariety.txt"
printf 'a apple sunny mid 5 mixed=2\n' > "$T/badmixed.txt"
printf 'a apple sunny mid 5 holes=moonlight\n' > "$T/badholes.txt"
check() {  # check NAME EXPECTED_WORD1 EXPECTED_WORD2 ARGS...
  local name="$1" w1="$2" w2="$3"; shift 3
  local out="$T/out_$name"
  unset DISPLAY
  "$PV" synth --out "$out" "$@" 2>"$T/err" >/dev/null
  local rc=$?
  local lines; lines=$(wc -l < "$T/err")
  local bad=0
  if [ "$rc" -ne 2 ]; then echo "FAIL $name: exit $rc, expected 2"; bad=1; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $name: $lines lines on stderr, expected 1"; cat "$T/err"; bad=1; fi
  if ! grep -q -- "$w1" "$T/err" || ! grep -qi -- "$w2" "$T/err"; then echo "FAIL $name: message lacks '$w1' / '$w2':"; cat "$T/err"; bad=1; fi
  if [ -n "$(ls -A "$out" 2>/dev/null)" ]; then echo "FAIL $name: something written into $out"; bad=1; fi
  [ "$bad" -eq 0 ] && echo "ok   $name: $(cat "$T/err")"
  [ "$bad" -eq 0 ] || fail=1
}
check cast_two --cast "three gains" --cast 1,2
check camera --camera "unknown camera" --camera kinect9
check variety "synth options" "unknown variety" --fruit apple --variety purple
check exposure "synth options" "exposure" --exposure 7
check fattening "synth options" "fattening" --depth-fattening 12
check mixed "synth options" "mixed-pixel" --depth-mixed 1.5
check dark_holes "synth options" "unknown dark holes 'moonlight'" --dark-holes moonlight
check seeds_key badkey.txt "unknown key 'colour'" --seeds "$T/badkey.txt"
check seeds_cluster badcluster.txt "cluster must be 1-5" --seeds "$T/badcluster.txt"
check seeds_variety badvariety.txt "unknown variety" --seeds "$T/badvariety.txt"
check seeds_mixed badmixed.txt "mixed-pixel share must be 0-1" --seeds "$T/badmixed.txt"
check seeds_holes badholes.txt "bad value 'moonlight' for holes" --seeds "$T/badholes.txt"
check seeds_missing missing.txt "cannot open" --seeds "$T/missing.txt"
exit $fail
