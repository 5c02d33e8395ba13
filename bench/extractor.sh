#!/usr/bin/env bash
# extractor.sh - isosurf_extractor's second extraction at another level
# against its first (issue 30's target: >= 5x on a sparse volume), one
# thread, medians of RUNS in one process (bench_extractor.c).
#   bash bench/extractor.sh [BUILD_DIR]   (default build; needs its libisosurf.a)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
runs=${RUNS:-9}
exe=$build/bench_extractor
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -I"$here/../include" "$here/bench_extractor.c" \
   "$build/libisosurf.a" -lz -lpng -lm -lpthread -fopenmp -o "$exe"
# sparse: a small sphere (level 0.5 of gen:sphere, radius 0.25 of the grid)
# after the sphere at 0; metaballs; the ch2 MRI at its two Otsu levels (dense).
"$exe" gen:sphere:256 0 0.5 "$runs"
"$exe" gen:sphere:256 0.5 0.45 "$runs"
"$exe" gen:metaballs:256 0.4 0.5 "$runs"
ch2=/usr/share/mricron/templates/ch2.nii.gz
[ -f "$ch2" ] && "$exe" "$ch2" 49.6 100 "$runs"
exit 0
