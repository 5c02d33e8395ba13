# lib.sh - shared by tests/mpi/test_*.sh: the tools, mpirun as root on a
# small machine, and the comparison of isosurf-mpi's file with isosurf's.
# Usage of a test: bash test_X.sh ISOSURF_MPI ISOSURF MPIEXEC TMPDIR
set -u
MPI_TOOL=$(realpath "$1")
ONE_TOOL=$(realpath "$2")
MPIEXEC=${3:-mpirun}
TMP=$4
rm -rf "$TMP"
mkdir -p "$TMP"
cd "$TMP"
# Open MPI refuses root without these; --oversubscribe: more ranks than cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# In the sanitizer build, LeakSanitizer reports Open MPI's own allocations
# at exit (its components are dlopen'd and unloaded, so no suppression can
# name them) and turns every exit code into 1. The library's leaks are
# checked by the C tests; here only AddressSanitizer's errors count.
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0
fails=0
checks=0

# mpi N ARGS...: isosurf-mpi on N ranks, under a timeout so that a hang fails.
mpi() {
    local n=$1
    shift
    timeout 120 "$MPIEXEC" -n "$n" --oversubscribe "$MPI_TOOL" "$@"
}

# same "INPUT OPTIONS" "RANKS...": isosurf extract once, then isosurf-mpi
# with each rank count; cmp the files.
same() {
    local args=$1 ranks=$2
    # shellcheck disable=SC2086
    if ! "$ONE_TOOL" extract $args -o one.ply -q; then
        echo "FAIL: isosurf extract $args"
        fails=$((fails + 1))
        return
    fi
    for n in $ranks; do
        checks=$((checks + 1))
        rm -f many.ply
        # shellcheck disable=SC2086
        if ! mpi "$n" extract $args -o many.ply -q; then
            echo "FAIL: -n $n isosurf-mpi extract $args: exit $?"
            fails=$((fails + 1))
        elif ! cmp -s one.ply many.ply; then
            echo "FAIL: -n $n isosurf-mpi extract $args: differs from isosurf extract"
            cmp one.ply many.ply | head -n 1
            fails=$((fails + 1))
        fi
    done
}

finish() {
    echo "$(basename "$0"): $checks checks, $fails failed"
    [ "$fails" -eq 0 ]
}
