#!/usr/bin/env bash
# bench/cubic_cost.sh - ISOSURF_INTERP_CUBIC against linear (issue 31):
# extraction time, normals on, at 1 and 2 threads, median of CUBIC_COST_RUNS
# (5) alternating runs in one process (bench/cubic_cost.c), on the bench
# volumes of bench/run.sh that are not quantised copies (gyroid256,
# sphere256, metaballs256) and ch2 at its first otsu2 level, for
# CUBIC_COST_METHODS (mc33,mc,mt,sn,dc). Prints a markdown table.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${CUBIC_COST_BUILD:-$ROOT/build/bench}
METHODS=${CUBIC_COST_METHODS:-mc33,mc,mt,sn,dc}
cmake -S "$ROOT/bench" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null 2>&1
cmake --build "$BUILD" -j 2 --target cubic_cost isosurf_cli >/dev/null
specs=(gen:gyroid:256 gen:sphere:256 gen:metaballs:256)
CH2=$(dpkg -L mricron-data 2>/dev/null | grep '/ch2\.nii\.gz$' | head -n 1 || true)
if [ -n "$CH2" ]; then
    level=$("$BUILD/isosurf/isosurf" info "$CH2" --json | python3 -c \
        'import json, sys; print(repr(json.load(sys.stdin)["suggested_levels"]["otsu2"][0]))')
    specs+=("$CH2@$level")
fi
echo "Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
"$BUILD/cubic_cost" "$METHODS" "${specs[@]}"
