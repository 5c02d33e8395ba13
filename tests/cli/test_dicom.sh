#!/usr/bin/env bash
# CLI tests of DICOM series (issue 9), on the series tests/dicom/make_series.py
# writes (pydicom, dcmtk): `isosurf extract FOLDER -l 0` on the oblique CT
# sphere in Hounsfield units gives one closed, manifold surface with the
# sphere's area; the JPEG-lossless and JPEG-LS copies give the same mesh file,
# byte for byte; `info` reads the folder's dims, spacing and rescale and
# suggests the CT levels; a file of the series alone reads as one slice.
# Skipped (passing) in builds without DCMTK.
# Usage: bash test_dicom.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3

mkdir -p "$T/probe" && printf '%0128d' 0 | tr 0 '\0' >"$T/probe/a.dcm" && printf 'DICM' >>"$T/probe/a.dcm"
run info "$T/probe"
if grep -q "has no DCMTK" "$T/err"; then
    echo "note: this isosurf has no DCMTK; DICOM is not tested"
    echo "0 passed, 0 failed"
    exit 0
fi

if "$PY" "$HERE/../dicom/make_series.py" "$T/series" >"$T/gen.log" 2>&1; then pass
else fail "make_series.py failed (needs python3-pydicom, numpy, dcmtk): $(tail -c 400 "$T/gen.log")"; fi

run extract "$T/series/ct" -l 0 -o "$T/ct.ply" --check --json
expect_rc 0 "extract ct"
jcheck "ct closed" 'd["check"]["closed"] and d["check"]["nonmanifold_edges"] == 0 and d["check"]["components"] == 1 and d["check"]["genus"] == 0'
jcheck "ct area" 'abs(d["check"]["area"] - 4 * math.pi * 81) < 0.02 * 4 * math.pi * 81'
jcheck "ct dims" 'd["dims"] == [40, 36, 30]'
for c in ct_jpeg70 ct_jpeg57 ct_jpegls; do
    run extract "$T/series/$c" -l 0 -o "$T/$c.ply" --quiet
    expect_rc 0 "extract $c"
    if cmp -s "$T/ct.ply" "$T/$c.ply"; then pass; else fail "$c: the mesh differs from the uncompressed series'"; fi
done

run info "$T/series/ct" --json
expect_rc 0 "info ct"
jcheck "info spacing" 'abs(d["spacing"][0] - 0.6) < 1e-9 and abs(d["spacing"][1] - 0.8) < 1e-9 and abs(d["spacing"][2] - 1.5) < 1e-6'
jcheck "info HU" 'd["min"] == -1000 and d["max"] > 700'
jcheck "info format" 'd["format"] == "dicom"'
run info "$T/series/ct"
if grep -q "(dicom)" "$T/out"; then pass; else fail "info names no format: $(head -c 300 "$T/out")"; fi
run info "$T/series/ct"
if grep -qi "bone" "$T/out"; then pass; else fail "info suggests no CT levels: $(head -c 600 "$T/out")"; fi

run info "$T/series/ct/img0.dcm" --json
expect_rc 0 "info one slice"
jcheck "one slice" 'd["dims"] == [40, 36, 1]'

# DCMTK is a module loaded on the first DICOM read (test_lazy_libraries.sh:
# not before); a module that cannot be loaded is an error naming the reason.
if LD_DEBUG=files "$BIN" info "$T/series/one.dcm" 2>&1 | grep -q 'file=.*libdcmdata'; then pass
else fail "reading DICOM did not load DCMTK"; fi
ISOSURF_DICOM_MODULE="$T/no-such-module.so" run extract "$T/series/ct" -l 0 -o "$T/nomodule.ply"
expect_rc 1 "no DICOM module"
grep_err "no module named" "DICOM support did not load ($T/no-such-module.so: cannot open shared object file"
no_file "$T/nomodule.ply" "no DICOM module"

# A folder with the series and a README is refused, naming the README.
cp -r "$T/series/ct" "$T/ct_readme" && echo "notes" >"$T/ct_readme/README"
run extract "$T/ct_readme" -l 0 -o "$T/readme.ply"
expect_rc 1 "folder with a README"
grep_err "README named" "ct_readme/README: not a DICOM file"
no_file "$T/readme.ply" "folder with a README"
# A DICOMDIR beside the slices is skipped.
rm "$T/ct_readme/README" && cp "$T/series/one.dcm" "$T/ct_readme/DICOMDIR"
run extract "$T/ct_readme" -l 0 -o "$T/dicomdir.ply" --quiet
expect_rc 0 "folder with a DICOMDIR"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
