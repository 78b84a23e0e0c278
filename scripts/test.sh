#!/usr/bin/env bash
# Set up, build and run every test (Catch2 through ctest). README command (2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR=${PUSHVIEW_BUILD_DIR:-build}
unset DISPLAY  # every render is off-screen; prove it
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"${PUSHVIEW_JOBS:-2}"
