# lib.sh - the preamble of tests/formats/test_*.sh: tests/cli/lib.sh's checks,
# and need_python MODULE, which sets $PY to a python3 that has MODULE (h5py,
# netCDF4, zarr, segyio: the Debian packages scripts/setup-deps installs) or
# skips the test (exit 77, SKIP_RETURN_CODE in CMake).
# Usage, as tests/cli: bash test_X.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/../cli/lib.sh"
need_python() {
    PY=
    for p in python3 /usr/bin/python3; do
        if command -v "$p" >/dev/null && "$p" -c "import numpy, $1" 2>/dev/null; then PY=$p; break; fi
    done
    if [ -z "$PY" ]; then
        echo "SKIP: no python3 with $1 (apt-get install python3-$(echo "$1" | tr 'A-Z' 'a-z'))"
        exit 77
    fi
}
# same_file A B DESC: the two files are byte-identical.
same_file() { if cmp -s "$1" "$2"; then pass; else fail "$3: $1 and $2 differ"; fi; }
# err_is DESC TEXT: stderr of the last run is exactly TEXT (one line).
err_is() {
    local got
    got=$(cat "$T/err")
    if [ "$got" = "$2" ]; then pass; else fail "$1: stderr '$got', want '$2'"; fi
}
# bad DESC EXPECTED_STDERR ARGS...: `extract ARGS -l 30 -o $T/bad.ply` exits 1
# with exactly that message, writing neither bad.ply nor a --time all step of it.
bad() {
    local desc=$1 want=$2
    shift 2
    run extract "$@" -l 30 -o "$T/bad.ply" --quiet
    expect_rc 1 "$desc"
    err_is "$desc" "$want"
    no_file "$T/bad.ply" "$desc"
    no_file "$T/bad-t000.ply" "$desc"
}
# need_netcdf: need_python netCDF4; in the sanitizer build libnetcdf's own
# leaks are not isosurf's (lsan.supp); HAVE_ZARR 1 when zarr-python is there.
need_netcdf() {
    need_python netCDF4
    LSAN_OPTIONS=${LSAN_OPTIONS:+$LSAN_OPTIONS:}print_suppressions=0:suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lsan.supp
    export LSAN_OPTIONS
    HAVE_ZARR=1
    "$PY" -c "import zarr, numcodecs" 2>/dev/null || HAVE_ZARR=0
}
