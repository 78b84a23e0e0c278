#!/usr/bin/env bash
# Set up (Debian packages) and build PushView in build/ (Release, Ninja, -j2).
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR=${PUSHVIEW_BUILD_DIR:-build}
JOBS=${PUSHVIEW_JOBS:-2}
source scripts/ccache_env.sh  # sets `launcher`
# PUSHVIEW_WERROR=ON (CI sets it) turns every compiler warning into an error.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPUSHVIEW_WERROR="${PUSHVIEW_WERROR:-OFF}" \
  "${launcher[@]}" "$@" >/dev/null
echo "build: compiling with -j$JOBS in $BUILD_DIR (first build takes several minutes)"
cmake --build "$BUILD_DIR" -j"$JOBS"
