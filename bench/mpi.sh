#!/usr/bin/env bash
# bench/mpi.sh [N...] - isosurf-mpi against isosurf extract (issue 25): the
# gyroid of N^3 f32 samples (default 512) as a .npy file, extracted with mc33
# by one process with 2 threads, then by isosurf-mpi on 1 rank x 2 threads
# and on 2 ranks x 1 thread; the best wall time of RUNS (default 3) and the
# peak RSS of every process (isosurf: /usr/bin/time; isosurf-mpi: its --json
# ranks' peak_bytes), and a cmp of the files. Not a test: the figures go to
# bench/README.md. BUILD (default build) holds both tools; DIR the files.
set -euo pipefail
BUILD=${BUILD:-build}
ONE=$(realpath "$BUILD/isosurf")
MPI=$(realpath "$BUILD/isosurf-mpi")
RUNS=${RUNS:-3}
DIR=${DIR:-$(mktemp -d)}
mkdir -p "$DIR"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(512)

# best_of CMD...: the shortest wall time of RUNS runs, in seconds.
best_of() {
    local best=""
    for _ in $(seq "$RUNS"); do
        local t0 t1
        t0=$(date +%s.%N)
        "$@" >/dev/null
        t1=$(date +%s.%N)
        best=$(python3 -c "import sys; a=float(sys.argv[1]); b=sys.argv[2]; \
print(a if not b or a < float(b) else float(b))" "$(echo "$t1 - $t0" | bc)" "$best")
    done
    echo "$best"
}

printf '| grid | run | seconds (best of %s) | peak RSS per process (MiB) | same bytes |\n' "$RUNS"
printf '|---|---|---|---|---|\n'
for n in "${sizes[@]}"; do
    vol="$DIR/gyroid$n.npy"
    [ -f "$vol" ] || "$ONE" field "gyroid:$n" -o "$vol" -q
    # page cache warm for every run alike
    cat "$vol" >/dev/null
    t=$(best_of "$ONE" extract "$vol" -l 0 --threads 2 -o "$DIR/one.ply" -q)
    rss=$(/usr/bin/time -f '%M' "$ONE" extract "$vol" -l 0 --threads 2 -o "$DIR/one.ply" -q \
          2>&1 >/dev/null | tail -n 1)
    printf '| %s^3 | isosurf extract, 2 threads | %.3f | %d | - |\n' "$n" "$t" $((rss / 1024))
    for cfg in "1 2" "2 1"; do
        set -- $cfg
        ranks=$1 threads=$2
        t=$(best_of mpirun -n "$ranks" --oversubscribe "$MPI" extract "$vol" -l 0 \
            --threads "$threads" -o "$DIR/many.ply" -q)
        mpirun -n "$ranks" --oversubscribe "$MPI" extract "$vol" -l 0 --threads "$threads" \
            -o "$DIR/many.ply" --json >"$DIR/run.json"
        peaks=$(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); \
print(', '.join(str(r['peak_bytes'] >> 20) for r in j['ranks']))" "$DIR/run.json")
        same=$(cmp -s "$DIR/one.ply" "$DIR/many.ply" && echo yes || echo NO)
        printf '| %s^3 | isosurf-mpi, %s ranks x %s thread(s) | %.3f | %s | %s |\n' "$n" \
            "$ranks" "$threads" "$t" "$peaks" "$same"
    done
done
