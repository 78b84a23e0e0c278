#!/usr/bin/env bash
# The project and its tests under AddressSanitizer + UndefinedBehaviorSanitizer
# (GCC; -fsanitize=float-cast-overflow added, since GCC's `undefined` leaves
# it out), in build-asan/, then ctest and one bench of benchmarks/scenes.
# Any report stops the offending process (-fno-sanitize-recover=all) and
# fails the script. Kept cheap for CI: -O1, no Google benchmarks, and
# without LibTorch: its Debian build is a prebuilt, uninstrumented library
# whose U-Net is exercised by the normal build's tests (src/learn), and
# compiling its headers under ASan would double this script's time. The
# bench therefore runs the ellipse completion, and its summary must equal
# the normal build's on the same config exactly (when that build exists).
#   scripts/sanitize.sh            (PUSHVIEW_ASAN_BUILD_DIR, PUSHVIEW_BUILD_DIR, PUSHVIEW_JOBS to override)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${PUSHVIEW_ASAN_BUILD_DIR:-build-asan}
REF=${PUSHVIEW_BUILD_DIR:-build}
JOBS=${PUSHVIEW_JOBS:-2}
SAN="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# Eigen stops trusting glibc's 16-byte malloc alignment under ASan
# (__SANITIZE_ADDRESS__) and switches to its own aligned malloc, which keeps
# the real pointer before the block; Debian's PCL is built without ASan and
# uses glibc's malloc for the same Eigen-aligned types, so a point cloud made
# by one and freed by the other reads 8 bytes before the block. Keep Eigen's
# normal choice so that both sides agree.
SAN_DEFS="-DEIGEN_MALLOC_ALREADY_ALIGNED=1"
source scripts/ccache_env.sh  # sets `launcher`
werror=()
[ -n "${PUSHVIEW_WERROR:-}" ] && werror=(-DPUSHVIEW_WERROR="$PUSHVIEW_WERROR")
cmake -S . -B "$BUILD" -G Ninja "${launcher[@]}" "${werror[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="$SAN $SAN_DEFS" -DCMAKE_C_FLAGS="$SAN" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" \
  -DPUSHVIEW_WITH_TORCH=OFF -DPUSHVIEW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS"

# Leak checking stays on; tests/sanitize/lsan.supp lists the third-party
# leaks that are not ours, each with its reason.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
unset DISPLAY
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS"

cfg="$BUILD/sanitize-config.json"
echo '{"completion": "ellipse"}' > "$cfg"
"$BUILD/pushview" bench --scenes benchmarks/scenes --out "$BUILD/asan-bench" --config "$cfg" --no-report --quiet
if [ -x "$REF/pushview" ]; then
  env -u ASAN_OPTIONS -u LSAN_OPTIONS -u UBSAN_OPTIONS "$REF/pushview" bench --scenes benchmarks/scenes \
    --out "$BUILD/ref-bench" --config "$cfg" --no-report --quiet --summary-out "$BUILD/ref-summary.json"
  "$BUILD/pushview" gate --baseline "$BUILD/ref-summary.json" --current "$BUILD/asan-bench/metrics.json" --tolerance 0
fi
echo "sanitize: ctest and the bench ran clean under ASan + UBSan"
