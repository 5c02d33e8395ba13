#!/usr/bin/env bash
# The optional libraries load on first use: a run that reads neither DICOM
# nor TIFF loads neither DCMTK (the module libisosurf_dicom.so) nor libtiff
# (glibc's LD_DEBUG=files lists every object loaded, dlopen included);
# reading a TIFF loads libtiff, and DICOM is test_dicom.sh's. Builds without
# libtiff skip the TIFF case.
# Usage: bash test_lazy_libraries.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
CORPUS=$(cd "$(dirname "${BASH_SOURCE[0]}")/../bad_input" && pwd)

# loads PATTERN ARGS...: 0 when the run of ARGS loads an object matching PATTERN.
loads() {
    local pattern=$1
    shift
    LD_DEBUG=files "$BIN" "$@" 2>&1 >/dev/null | grep -q "file=[^ ]*$pattern"
}

for cmd in "info gen:sphere:8" "extract gen:torus:24 -o $T/torus.ply --quiet" "--version"; do
    # shellcheck disable=SC2086
    if loads libtiff $cmd; then fail "'$cmd' loaded libtiff"; else pass; fi
    # shellcheck disable=SC2086
    if loads 'libisosurf_dicom\|libdcmdata' $cmd; then fail "'$cmd' loaded DCMTK"; else pass; fi
done

run info "$CORPUS/sphere.tif"
if grep -q "has no libtiff" "$T/err"; then
    echo "note: this isosurf has no libtiff; the TIFF case is skipped"
else
    expect_rc 0 "info sphere.tif"
    if loads libtiff info "$CORPUS/sphere.tif"; then pass
    else fail "reading a TIFF did not load libtiff"; fi
    if loads 'libisosurf_dicom\|libdcmdata' info "$CORPUS/sphere.tif"; then
        fail "reading a TIFF loaded DCMTK"
    else pass; fi
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
