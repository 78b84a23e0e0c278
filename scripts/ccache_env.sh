#!/usr/bin/env bash
# Sourced by scripts/build.sh, fuzz.sh and sanitize.sh. Sets `launcher` to
# the CMake options that compile through ccache, when it is installed (it only
# speeds up rebuilds; the build does not need it). The base directory is this
# checkout, so that two clones of the same commit (CI clones afresh each run)
# share cache entries: ccache then hashes and compiles paths relative to the
# build directory, and without the working directory in the hash of -g builds.
# A user's own CCACHE_BASEDIR / CCACHE_NOHASHDIR win.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
  export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
fi
