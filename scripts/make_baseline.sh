#!/usr/bin/env bash
# Regenerates reports/baseline.json (the summary `pushview gate` compares
# against) by running the bench on benchmarks/scenes. The full bench output
# (report.html, metrics.json, per-scene results) goes to $OUT.
# Usage: scripts/make_baseline.sh [path/to/pushview]
#   env: OUT (default build/bench-baseline), JOBS (default: all threads),
#        CONFIG (optional run config JSON), ALSO (e.g. "unet": extra estimators).
set -euo pipefail
cd "$(dirname "$0")/.."
PUSHVIEW=${1:-${PUSHVIEW:-build/pushview}}
OUT=${OUT:-build/bench-baseline}
args=(bench --scenes benchmarks/scenes --out "$OUT" --summary-out reports/baseline.json)
[[ -n "${JOBS:-}" ]] && args+=(--jobs "$JOBS")
[[ -n "${CONFIG:-}" ]] && args+=(--config "$CONFIG")
[[ -n "${ALSO:-}" ]] && args+=(--also-completion $ALSO)
if [[ ! -x "$PUSHVIEW" ]]; then
  echo "make_baseline.sh: $PUSHVIEW not found; build it first (cmake --build build --target pushview)" >&2
  exit 2
fi
"$PUSHVIEW" "${args[@]}"
echo "make_baseline.sh: reports/baseline.json updated (report: $OUT/report.html)"
