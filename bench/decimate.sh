#!/usr/bin/env bash
# bench/decimate.sh - isosurf_mesh_decimate against meshoptimizer's
# meshopt_simplify (issue 6) on extracted meshes at the same triangle counts:
# CPU time (best of BENCH_RUNS), sampled symmetric Hausdorff distance and
# mean distance to the original, topology kept. Writes /tmp/isosurf-bench/decimate.md
# (bench/decimate.md with UPDATE=1: bench/bench_out.sh).
# Environment: BENCH_BUILD (build/bench), BENCH_RUNS (5), BENCH_SAMPLES
# (200000 points each way), BENCH_MESHES (sphere:128 torus:128
# metaballs:128 gyroid:96), BENCH_RATIOS (0.1,0.02), BENCH_THREADS (1: CPU time;
# N > 1: isosurf on N threads, every time wall-clock), BENCH_OUT.
# The big meshes of issue 32: BENCH_MESHES="gyroid:256 sphere:400" BENCH_RATIOS=0.1,
# once with BENCH_THREADS=1 and once with BENCH_THREADS=$(nproc).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${BENCH_BUILD:-$ROOT/build/bench}
. "$ROOT/bench/bench_out.sh" # UPDATE=1: bench/decimate.md, else /tmp/isosurf-bench
OUT=${BENCH_OUT:-$(bench_out decimate)}
"$ROOT/bench/setup.sh"
cmake -S "$ROOT/bench" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j 2 --target bench_decimate >/dev/null
# shellcheck disable=SC2086
TABLE=$("$BUILD/bench_decimate" --runs "${BENCH_RUNS:-5}" --samples "${BENCH_SAMPLES:-200000}" \
    --ratios "${BENCH_RATIOS:-0.1,0.02}" --threads "${BENCH_THREADS:-1}" \
    ${BENCH_MESHES:-sphere:128 torus:128 metaballs:128 gyroid:96})
{
    echo "# Decimation: isosurf vs meshoptimizer"
    echo
    echo "bench/decimate.sh at $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?'), $(date -u +%Y-%m-%d), $(nproc) cores,"
    echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end, best of ${BENCH_RUNS:-5} runs;"
    echo "meshoptimizer $(dpkg-query -W -f='${Version}' libmeshoptimizer-dev 2>/dev/null || echo '?')."
    echo "Meshes: mc33 extractions of the synthetic fields; both tools get the same input and triangle count"
    echo "(meshopt_simplify: target_error 1, LockBorder on open meshes). Distances in world units"
    echo "(the fields span [-1, 1]^3); Hausdorff = max over samples both ways."
    echo
    echo "$TABLE"
} >"$OUT"
cat "$OUT"
