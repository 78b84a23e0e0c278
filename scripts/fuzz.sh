#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan, in
# build-fuzz/, a project of its own: core, pipeline and dataset only) and runs
# each for SECONDS (default 60) on a copy of its committed seed corpus
# (fuzz/corpus/<target>). A crash, leak or sanitizer report stops that
# target, leaves the input as build-fuzz/findings/<target>/crash-* and makes
# the script exit 1 after the other targets ran.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 10 image
set -uo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
shift || true
BUILD=${PUSHVIEW_FUZZ_BUILD_DIR:-build-fuzz}
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(scene_json result_json config_json camera_json image)

source scripts/ccache_env.sh  # sets `launcher`
CC=clang CXX=clang++ cmake -S fuzz -B "$BUILD" -G Ninja "${launcher[@]}" >/dev/null || exit 2
cmake --build "$BUILD" -j"${PUSHVIEW_JOBS:-2}" --target "${TARGETS[@]/#/fuzz_}" || exit 2

status=0
for t in "${TARGETS[@]}"; do
  corpus="$BUILD/corpus/$t"; findings="$BUILD/findings/$t"
  mkdir -p "$corpus" "$findings"
  cp -n fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null
  echo "fuzz: $t for ${SECONDS_EACH}s"
  # -rss_limit_mb: an input that makes a loader take gigabytes is a finding too.
  if ! (cd "$findings" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "../../fuzz_$t" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -timeout=10 \
        -print_final_stats=1 "../../corpus/$t" > ../"$t".log 2>&1); then
    echo "fuzz: $t FOUND A PROBLEM (see $BUILD/findings/$t.log and $findings/)"
    tail -n 40 "$BUILD/findings/$t.log"
    status=1
  else
    grep -E "^stat::number_of_executed_units|^Done" "$BUILD/findings/$t.log" | tr '\n' ' '; echo
  fi
done
exit $status
