# bench/bench_out.sh - sourced by the bench scripts: `bench_out NAME` prints
# the path their table NAME.md goes to. The tracked bench/NAME.md only when
# asked (UPDATE=1, e.g. `make bench UPDATE=1`); otherwise
# ${BENCH_OUT_DIR:-/tmp/isosurf-bench}/NAME.md (made if missing), so a run
# leaves the checkout as it was. A script's own BENCH_OUT still wins.
bench_out() {
    if [ "${UPDATE:-0}" = 1 ]; then
        echo "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$1.md"
    else
        mkdir -p "${BENCH_OUT_DIR:-/tmp/isosurf-bench}"
        echo "${BENCH_OUT_DIR:-/tmp/isosurf-bench}/$1.md"
    fi
}
