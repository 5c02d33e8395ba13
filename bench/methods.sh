#!/usr/bin/env bash
# bench/methods.sh - the per-method table (issue 5): every extraction method
# (mc, mc33, mt, sn, sn --relax 10, dc, mdc) on the synthetic fields sampled
# at METHODS_N (sphere, torus, box, csg, gyroid) and on the bench volumes of
# bench/run.sh that are not quantised copies (gyroid256, sphere256,
# metaballs256, ch2 at its two otsu2 levels): triangles, time, closed,
# non-manifold edges and vertices, and, for the fields, the distance of the
# vertices to the analytic surface (bench/methods.c says how). Writes
# /tmp/isosurf-bench/methods.md (UPDATE=1: bench/methods.md). Environment: METHODS_BUILD (build/bench), METHODS_N (128),
# METHODS_RUNS (3), METHODS_THREADS (1), METHODS_BENCH_VOLUMES (1; 0 skips the 256^3 volumes and
# ch2), METHODS_OUT.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${METHODS_BUILD:-$ROOT/build/bench}
N=${METHODS_N:-128}
. "$ROOT/bench/bench_out.sh" # UPDATE=1: bench/methods.md, else /tmp/isosurf-bench
OUT=${METHODS_OUT:-$(bench_out methods)}
export METHODS_RUNS=${METHODS_RUNS:-3} METHODS_THREADS=${METHODS_THREADS:-1}
BIG=${METHODS_BENCH_VOLUMES:-1}

cmake -S "$ROOT/bench" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null 2>&1
cmake --build "$BUILD" -j 2 --target methods isosurf_cli >/dev/null
TOOL=$BUILD/methods
ISOSURF=$BUILD/isosurf/isosurf

rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
load0=$(cut -d' ' -f1-3 /proc/loadavg)
for f in sphere torus box csg gyroid; do
    "$TOOL" "field:$f:$N" "$f$N" >>"$rows"
done
if [ "$BIG" = 1 ]; then
    for f in gyroid sphere metaballs; do
        "$TOOL" "field:$f:256" "${f}256" >>"$rows"
    done
    CH2=$(dpkg -L mricron-data 2>/dev/null | grep '/ch2\.nii\.gz$' | head -n 1 || true)
    if [ -n "$CH2" ] && [ -x "$ISOSURF" ]; then
        for k in 0 1; do
            level=$("$ISOSURF" info "$CH2" --json | python3 -c \
                'import json, sys; print(repr(json.load(sys.stdin)["suggested_levels"]["otsu2"][int(sys.argv[1])]))' "$k")
            "$TOOL" "$CH2" "ch2-otsu2$([ $k = 0 ] && echo a || echo b) ($level)" "$level" >>"$rows"
        done
    else
        echo "methods: no ch2.nii.gz (bench/setup.sh installs mricron-data); skipped" >&2
    fi
fi
load1=$(cut -d' ' -f1-3 /proc/loadavg)
commit=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git -C "$ROOT" status --porcelain 2>/dev/null | grep -q . && echo " (with local changes)" || true)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')

{
    echo "# Extraction methods compared"
    echo
    echo "Written by \`bench/methods.sh\` on $(date -u +%Y-%m-%d), commit $commit$dirty."
    echo "Machine: $cpu, $(nproc) cores; load average $load0 at the start, $load1 at the end."
    echo
    echo "Fields sampled (f32) on an N^3 grid over [-1, 1]^3, each at its natural level;"
    echo "ch2 is the MRI template of mricron-data at \`isosurf info\`'s two otsu2 levels."
    echo "**time**: the best of $METHODS_RUNS extractions in one process, $METHODS_THREADS thread(s), normals"
    echo "on, in ms. The machine is shared (2 cores, several jobs at once), so times are noisy"
    echo "(the best run is the least disturbed one): compare rows of one volume, not runs."
    echo "gyroid and ch2 reach the grid border, so their meshes are open. **closed**: no boundary and no non-manifold edge."
    echo "**nm e / nm v**: non-manifold edges (three or more triangles) and vertices (fan not"
    echo "one disk) of \`isosurf_mesh_check\`. **dist**: over the vertices, |f(v) - level| /"
    echo "|grad f(v)| with the analytic field (\`isosurf_field_eval\`), in grid spacings h:"
    echo "the exact distance to the true surface for sphere, torus and box (signed distance"
    echo "fields), for csg exact outside and a lower bound inside near the crease, for gyroid"
    echo "and metaballs the first-order estimate. dc and mdc take Hermite data from the"
    echo "samples only; sn --relax is 10 iterations."
    echo
    echo "| volume | method | triangles | time ms | closed | nm e | nm v | dist mean h | dist max h |"
    echo "|---|---|---:|---:|---|---:|---:|---:|---:|"
    cat "$rows"
} >"$OUT"
echo "methods: wrote $OUT" >&2
