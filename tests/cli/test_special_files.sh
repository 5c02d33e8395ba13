#!/usr/bin/env bash
# FIFOs and devices (issue 34): a mesh written to a FIFO is opened once and
# arrives whole, with the bytes a regular file gets (binary PLY, which is
# otherwise streamed while extracting, ASCII PLY and STL); a FIFO or a
# device inside a DICOM or TIFF slice folder is refused, naming the entry,
# and never opened (opening a FIFO with no writer would block).
# Usage: bash test_special_files.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")/../bad_input" && pwd)

for out in mesh.ply mesh.stl; do
    for ascii in "" --ascii; do
        [ "$out" = mesh.stl ] && [ -n "$ascii" ] && continue
        what="$out $ascii to a FIFO"
        run extract gen:torus:24 -l 0 -o "$T/regular_$out" $ascii -q
        expect_rc 0 "$what: the regular file"
        rm -f "$T/fifo_$out" && mkfifo "$T/fifo_$out"
        timeout 30 cat "$T/fifo_$out" >"$T/read_$out" &
        reader=$!
        timeout 30 "$BIN" extract gen:torus:24 -l 0 -o "$T/fifo_$out" $ascii -q >"$T/out" 2>"$T/err"
        rc=$?
        wait "$reader"
        expect_rc 0 "$what"
        if cmp -s "$T/regular_$out" "$T/read_$out"; then pass
        else fail "$what: the reader got $(stat -c %s "$T/read_$out") bytes, not the file's $(stat -c %s "$T/regular_$out")"; fi
        rm -f "$T/fifo_$out"
    done
done

# Slice folders: a FIFO (DICOM) and a link to /dev/zero (TIFF) are refused.
mkdir -p "$T/dicom" && cp "$DIR"/dicom_ok/*.dcm "$T/dicom/" && mkfifo "$T/dicom/s9.dcm"
run extract "$T/dicom" -l 50 -o "$T/d.ply"
if [ "$rc" -eq 1 ] || grep -q "has no DCMTK" "$T/err"; then pass; else fail "FIFO in a DICOM folder: exit $rc"; fi
grep -q "has no DCMTK" "$T/err" ||
    grep_err "FIFO in a DICOM folder" "isosurf: $T/dicom/s9.dcm: not a regular file (a FIFO): a slice folder holds only files"
no_file "$T/d.ply" "FIFO in a DICOM folder"
mkdir -p "$T/tiff" && cp "$DIR/sphere.tif" "$T/tiff/a.tif" && cp "$DIR/sphere.tif" "$T/tiff/b.tif" &&
    ln -s /dev/zero "$T/tiff/c.tif"
run info "$T/tiff"
expect_rc 1 "/dev/zero in a TIFF folder"
grep_err "/dev/zero in a TIFF folder" "isosurf: $T/tiff/c.tif: not a regular file (a character device): a slice folder holds only files"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
