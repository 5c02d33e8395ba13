#!/usr/bin/env bash
# bench/adaptive.sh - adaptive dual contouring (extract -m dc --adaptive TOL,
# src/extract/dc_octree.c) against uniform dc: triangles, time (best of
# BENCH_RUNS, BENCH_THREADS threads), sampled symmetric Hausdorff distance
# and mean distance to the uniform mesh, closed and Euler characteristic,
# at several tolerances. Writes its table to /tmp/isosurf-bench/adaptive.md (bench/adaptive.md
# with UPDATE=1: bench/bench_out.sh). No peer libraries needed.
# Environment: BENCH_BUILD (build/bench), BENCH_RUNS (3), BENCH_THREADS (1),
# BENCH_SAMPLES (200000 points each way), BENCH_TOLERANCES
# (1e-6,1e-5,1e-4,1e-3), BENCH_FIELDS (sphere:128 box:128 csg:128
# gyroid:128), BENCH_OUT.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${BENCH_BUILD:-$ROOT/build/bench}
. "$ROOT/bench/bench_out.sh" # UPDATE=1: bench/adaptive.md, else /tmp/isosurf-bench
OUT=${BENCH_OUT:-$(bench_out adaptive)}
cmake -S "$ROOT/bench" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null 2>&1
cmake --build "$BUILD" -j 2 --target bench_adaptive >/dev/null
# shellcheck disable=SC2086
TABLE=$("$BUILD/bench_adaptive" --runs "${BENCH_RUNS:-3}" --threads "${BENCH_THREADS:-1}" \
    --samples "${BENCH_SAMPLES:-200000}" --tolerances "${BENCH_TOLERANCES:-1e-6,1e-5,1e-4,1e-3}" \
    ${BENCH_FIELDS:-sphere:128 box:128 csg:128 gyroid:128})
{
    echo "# Adaptive dual contouring"
    echo
    echo "bench/adaptive.sh at $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?'), $(date -u +%Y-%m-%d), $(nproc) cores,"
    echo "${BENCH_THREADS:-1} thread(s), best of ${BENCH_RUNS:-3} runs (wall time; the machine may be shared)."
    echo "\`isosurf extract gen:FIELD:N -m dc [--adaptive TOL]\`: exact Hermite data for box and csg, sampled"
    echo "for sphere and gyroid. TOL is the QEF residual (sum of squared distances to the node's"
    echo "tangent planes) in world units squared; the fields span [-1, 1]^3, so h = 2 / (N - 1)."
    echo "Distances to the uniform dc mesh in world units: Hausdorff = max over ${BENCH_SAMPLES:-200000}"
    echo "area-uniform samples plus referenced vertices, both ways; mean = mean of the two one-sided means."
    echo
    echo "$TABLE"
} >"$OUT"
cat "$OUT"
