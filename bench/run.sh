#!/usr/bin/env bash
# bench/run.sh - `make bench` (issue 4): isosurf mc and mc33 against VTK's
# vtkFlyingEdges3D on the same raw volumes, no normals, at 1 and 2 threads.
# Each (volume, tool, threads) runs in BENCH_REPEAT fresh processes, each
# timing its first extraction and the median of BENCH_RUNS more; the table
# shows the median over the processes. Both tools run with the same
# GLIBC_TUNABLES, which keep freed memory in the heap, so the repeated runs
# are warm and the first ones pay for fresh pages. Writes /tmp/isosurf-bench/results.md
# (bench/results.md with UPDATE=1, e.g. `make bench UPDATE=1`: bench/bench_out.sh).
# Environment: BENCH_BUILD (build/bench), BENCH_RUNS (5), BENCH_REPEAT (3),
# BENCH_THREADS ("1 2"), BENCH_VOLUMES (all: see VOLUMES), BENCH_OUT.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${BENCH_BUILD:-$ROOT/build/bench}
RUNS=${BENCH_RUNS:-5}
REPEAT=${BENCH_REPEAT:-3}
THREADS=${BENCH_THREADS:-1 2}
. "$ROOT/bench/bench_out.sh" # UPDATE=1: bench/results.md, else /tmp/isosurf-bench
OUT=${BENCH_OUT:-$(bench_out results)}
DATA=$BUILD/data
export GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736

"$ROOT/bench/setup.sh"
cmake -S "$ROOT/bench" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j "$(nproc)" >/dev/null
ISOSURF=$BUILD/isosurf/isosurf
FE=$BUILD/vtk_flying_edges
[ -x "$FE" ] || echo "bench: VTK not built; only isosurf is measured" >&2
mkdir -p "$DATA"

CH2=$(dpkg -L mricron-data 2>/dev/null | grep '/ch2\.nii\.gz$' | head -n 1 || true)
# name|source: "field NAME N TYPE" or "ch2 K" (K: 0 or 1, the otsu2 level)
VOLUMES=${BENCH_VOLUMES:-gyroid256 gyroid512 sphere256 metaballs256 gyroid256-u8 gyroid256-i16 ch2-otsu2a ch2-otsu2b}

# make_volume NAME: writes $DATA/NAME.raw, sets DIMS, TYPE and LEVEL.
make_volume() {
    local name=$1 field n type=f32
    case $name in
    ch2-otsu2a | ch2-otsu2b)
        [ -n "$CH2" ] || { echo "bench: mricron-data has no ch2.nii.gz" >&2; return 1; }
        read -r DIMS TYPE < <("$BUILD/bench_volume" convert "$CH2" "$DATA/$name.raw")
        local k=0; [ "$name" = ch2-otsu2b ] && k=1
        LEVEL=$("$ISOSURF" info "$CH2" --json | python3 -c \
            'import json, sys; print(repr(json.load(sys.stdin)["suggested_levels"]["otsu2"][int(sys.argv[1])]))' "$k")
        return 0 ;;
    *-u8) type=u8 ;;
    *-i16) type=i16 ;;
    esac
    field=${name%%-*}
    n=${field##*[a-z]}
    field=${field%"$n"}
    LEVEL=$("$BUILD/bench_volume" field "$field" "$n" "$type" "$DATA/$name.raw")
    DIMS=$n,$n,$n
    TYPE=$type
}

JSONL=$DATA/results.jsonl
: >"$JSONL"
# record VOLUME TOOL THREADS REP FILE: one line of $JSONL.
record() {
    python3 -c 'import json, sys
a = sys.argv
print(json.dumps({"volume": a[1], "tool": a[2], "threads": int(a[3]), "rep": int(a[4]),
                  "r": json.load(open(a[5]))}))' "$@" >>"$JSONL"
}

VOLINFO=""
LOAD_START=$(cut -d' ' -f1-3 /proc/loadavg)
for vol in $VOLUMES; do
    make_volume "$vol"
    echo "bench: $vol ($DIMS $TYPE, level $LEVEL)" >&2
    VOLINFO+="| $vol | ${DIMS//,/×} | $TYPE | $LEVEL |"$'\n'
    raw=$DATA/$vol.raw
    for rep in $(seq 1 "$REPEAT"); do
        for t in $THREADS; do
            for m in mc mc33; do
                "$ISOSURF" bench "$raw" --dims "$DIMS" --type "$TYPE" -l "$LEVEL" -m "$m" \
                    --no-normals --threads "$t" --runs "$RUNS" --json >"$DATA/run.json"
                record "$vol" "$m" "$t" "$rep" "$DATA/run.json"
            done
            if [ -x "$FE" ]; then
                "$FE" "$raw" "$DIMS" "$TYPE" "$LEVEL" --threads "$t" --runs "$RUNS" >"$DATA/run.json"
                record "$vol" fe "$t" "$rep" "$DATA/run.json"
            fi
        done
    done
    rm -f "$raw"
done
LOAD_END=$(cut -d' ' -f1-3 /proc/loadavg)

HEADER=$DATA/header.md
{
    echo "# isosurf vs VTK Flying Edges"
    echo
    echo "Written by \`make bench\` (bench/run.sh) on $(date -u +%Y-%m-%d), commit"
    echo "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT" diff --quiet 2>/dev/null || echo ' (with local changes)')."
    echo "Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores;"
    echo "load average $LOAD_START at the start, $LOAD_END at the end."
    if [ -x "$FE" ]; then
        echo "VTK $(dpkg-query -W -f='${Version}' libvtk9-dev 2>/dev/null), SMP backend" \
             "$(grep -m1 -o '"backend": "[A-Za-z]*"' "$JSONL" | cut -d'"' -f4)."
    fi
    echo
    echo "No normals, no scalars/gradients on the VTK side. Each cell is the median over"
    echo "$REPEAT fresh processes of: **first** (the first extraction in the process) and"
    echo "**median** (of $RUNS more in the same process). Both tools run with"
    echo "\`GLIBC_TUNABLES=$GLIBC_TUNABLES\`,"
    echo "so repeated runs reuse warm memory. FE/x > 1: isosurf is faster. The floor (from"
    echo "\`isosurf bench\`, same process and threads): one parallel read of every sample"
    echo "plus one write of a mesh-sized buffer; cold = first read + fresh pages, warm ="
    echo "median of $RUNS. gyroid u8/i16 are the f32 gyroid quantised so that their levels"
    echo "(127.5, -0.5) split the samples exactly as level 0 does; ch2 levels are"
    echo "\`isosurf info\`'s two otsu2 levels."
    echo
    echo "| volume | dims | type | level |"
    echo "|---|---|---|---:|"
    printf '%s' "$VOLINFO"
} >"$HEADER"
python3 "$ROOT/bench/table.py" "$JSONL" "$OUT" "$HEADER"
echo "bench: wrote $OUT" >&2
