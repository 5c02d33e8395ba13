#!/usr/bin/env bash
# bench/mpi.sh [N...] - isosurf-mpi against isosurf extract (issue 25): the
# gyroid of N^3 f32 samples (default: 512 and 1024) as a .npy file, extracted
# with mc33 by one process with 2 threads, then by isosurf-mpi on 1 rank x 2
# threads and on 2 ranks x 1 thread. For each: the best wall time of RUNS
# (default 3) whole commands (mpirun's start-up included), the best of the
# processes' own time (`seconds.total` of --json: for isosurf-mpi the
# slowest rank's, from MPI_Init to the renamed file), the peak RSS of every
# process (isosurf: /usr/bin/time; isosurf-mpi: its ranks' peak_bytes), and
# a cmp of the files. Not a test: the figures go to bench/README.md. BUILD
# (default build) holds both tools; DIR the files (a 1024^3 input is 4 GiB).
# MPI_BIND (default --bind-to none): Open MPI binds each of up to 2 ranks to
# one core by default, so 1 rank x 2 threads would run its threads on one
# core; unbound, the ranks' threads move like the single process's.
set -euo pipefail
BUILD=${BUILD:-build}
ONE=$(realpath "$BUILD/isosurf")
MPI=$(realpath "$BUILD/isosurf-mpi")
RUNS=${RUNS:-3}
DIR=${DIR:-$(mktemp -d)}
mkdir -p "$DIR"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
read -r -a BIND <<<"${MPI_BIND:---bind-to none}"
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(512 1024)

# measure CMD...: RUNS runs of CMD (which prints --json); prints "wall own
# peaks": the best wall time, the best own time, the last run's peaks (MiB).
measure() {
    local best_wall="" best_own="" peaks=""
    for _ in $(seq "$RUNS"); do
        local t0 t1
        t0=$(date +%s.%N)
        "$@" >"$DIR/run.json"
        t1=$(date +%s.%N)
        read -r best_wall best_own peaks < <(python3 - "$t0" "$t1" "$DIR/run.json" \
            "${best_wall:-inf}" "${best_own:-inf}" <<'PY'
import json, sys
t0, t1, path, bw, bo = sys.argv[1:]
j = json.load(open(path))
own = max(r["seconds"] for r in j["ranks"]) if "ranks" in j else j["seconds"]["total"]
peaks = ",".join(str(r["peak_bytes"] >> 20) for r in j.get("ranks", []))
print("%.3f %.3f %s" % (min(float(t1) - float(t0), float(bw)), min(own, float(bo)),
                        peaks or "-"))
PY
        )
    done
    echo "$best_wall $best_own $peaks"
}

printf '| grid | run | wall s (best of %s) | own s (best of %s) | peak RSS per process (MiB) | same bytes |\n' \
    "$RUNS" "$RUNS"
printf '|---|---|---|---|---|---|\n'
for n in "${sizes[@]}"; do
    vol="$DIR/gyroid$n.npy"
    [ -f "$vol" ] || "$ONE" field "gyroid:$n" -o "$vol" -q
    # page cache warm for every run alike
    cat "$vol" >/dev/null
    read -r wall own _ < <(measure "$ONE" extract "$vol" -l 0 --threads 2 -o "$DIR/one.ply" \
        --json -q)
    rss=$(/usr/bin/time -f '%M' "$ONE" extract "$vol" -l 0 --threads 2 -o "$DIR/one.ply" -q \
          2>&1 >/dev/null | tail -n 1)
    printf '| %s^3 | isosurf extract, 2 threads | %s | %s | %d | - |\n' "$n" "$wall" "$own" \
        $((rss / 1024))
    for cfg in "1 2" "2 1"; do
        set -- $cfg
        ranks=$1 threads=$2
        read -r wall own peaks < <(measure mpirun -n "$ranks" --oversubscribe "${BIND[@]}" "$MPI" extract \
            "$vol" -l 0 --threads "$threads" -o "$DIR/many.ply" --json -q)
        same=$(cmp -s "$DIR/one.ply" "$DIR/many.ply" && echo yes || echo NO)
        printf '| %s^3 | isosurf-mpi, %s rank(s) x %s thread(s) | %s | %s | %s | %s |\n' "$n" \
            "$ranks" "$threads" "$wall" "$own" "${peaks//,/, }" "$same"
    done
    rm -f "$DIR/one.ply" "$DIR/many.ply"
done
