#!/usr/bin/env bash
# The bad-input corpus (tests/bad_input/, made by make.py): every case in
# expected.txt through `isosurf extract` / `info` / `check`, with its exit
# code and a piece of its message (the file and the field); no crash (exit
# >= 128), no hang (timeout), and a failed extract leaves no output and no
# temporary file. Then a sparse file whose header (here: --dims) claims 8 GiB
# of samples, refused by the memory limit before anything is read.
# Usage: bash test_bad_input.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")/../bad_input" && pwd)
case "$BIN" in /*) ;; *) BIN=$PWD/$BIN ;; esac # the cases run from $DIR

# A build without libtiff answers every TIFF with UNSUPPORTED: skip those cases.
no_tiff=0
if (cd "$DIR" && "$BIN" info sphere.tif 2>&1 | grep -q "has no libtiff"); then
    no_tiff=1
    echo "note: this isosurf has no libtiff; the .tif cases are skipped"
fi
# A build without DCMTK answers every DICOM input with UNSUPPORTED: skip those.
no_dicom=0
if (cd "$DIR" && "$BIN" info dicom_ok 2>&1 | grep -q "has no DCMTK"); then
    no_dicom=1
    echo "note: this isosurf has no DCMTK; the DICOM cases are skipped"
fi
cases=0
while IFS='|' read -r file cmd want msg; do
    file=$(echo "$file" | xargs)
    case "$file" in '' | '#'*) continue ;; esac
    case "$file" in *.tif) [ "$no_tiff" -eq 1 ] && continue ;; esac
    case "$file" in *.dcm | dicom_*) [ "$no_dicom" -eq 1 ] && continue ;; esac
    cmd=$(echo "$cmd" | xargs)
    want=$(echo "$want" | xargs)
    msg=$(echo "$msg" | sed 's/^ *//; s/ *$//')
    cases=$((cases + 1))
    out="$T/out_$cases.ply"
    # shellcheck disable=SC2086
    set -- $cmd
    verb=$1
    shift
    # Run from the corpus folder so that messages carry the bare file name.
    if [ "$verb" = extract ]; then
        (cd "$DIR" && timeout 60 "$BIN" extract "$file" -o "$out" "$@" >"$T/out" 2>"$T/err")
    else
        (cd "$DIR" && timeout 60 "$BIN" "$verb" "$file" "$@" >"$T/out" 2>"$T/err")
    fi
    rc=$?
    what="$file ($cmd)"
    if [ "$rc" -ge 124 ]; then fail "$what: crashed or hung (exit $rc)"; continue; fi
    expect_rc "$want" "$what"
    if [ "$msg" != "-" ]; then
        if grep -qF -- "$msg" "$T/err"; then pass; else fail "$what: stderr lacks '$msg': $(head -c 400 "$T/err")"; fi
    fi
    if [ "$want" -ne 0 ]; then
        grep_err "$what prefix" "^isosurf: "
        # A usage error (exit 2) names the option; a failure names the file.
        if [ "$want" -eq 2 ] || grep -qF -- "$file" "$T/err"; then pass
        else fail "$what: message does not name the file"; fi
        [ "$verb" = extract ] && no_file "$out" "$what"
    elif [ "$verb" = extract ]; then
        if [ -s "$out" ]; then pass; else fail "$what: no output file"; fi
    fi
    if [ "$cmd" = "extract -l 0.5 --check" ]; then
        # NaN and Inf samples are outside: the mesh is closed and manifold.
        if grep -q "closed" "$T/out" && ! grep -q "not closed\|open" "$T/out"; then pass
        else fail "$what: $(cat "$T/out")"; fi
    fi
done <"$DIR/expected.txt"
if [ "$cases" -ge 30 ]; then pass; else fail "only $cases cases read from expected.txt"; fi
no_temp_files "$T"

# view of a mesh it cannot frame names the input, not the page, and writes
# no page (issue 34).
for c in "nan_coordinate.ply|nan_coordinate.ply: vertex 1 has a non-finite coordinate (y = nan): the page cannot show it" \
         "huge_coordinates.ply|huge_coordinates.ply: the x coordinates span -3e+38 to 3e+38, wider than float32 holds: the page cannot show them"; do
    f=${c%%|*}
    (cd "$DIR" && timeout 60 "$BIN" view "$f" -o "$T/page.html" >"$T/out" 2>"$T/err")
    rc=$?
    expect_rc 1 "view $f"
    if [ "$(cat "$T/err")" = "isosurf: ${c#*|}" ]; then pass; else fail "view $f: $(cat "$T/err")"; fi
    no_file "$T/page.html" "view $f"
done

# A sparse file of 8 GiB of (zero) samples: the limit refuses it before any
# read or allocation, with the sizes in the message.
if truncate -s 8G "$T/huge.raw" 2>/dev/null; then
    run extract "$T/huge.raw" --dims 2048,2048,2048 --type u8 -l 1 -o "$T/huge.ply" --max-memory 1G
    expect_rc 1 "8 GiB sparse raw"
    grep_err "8 GiB message" "huge.raw: dims 2048 x 2048 x 2048 u8: the samples need 8589934592 bytes, more than the memory limit of 1073741824 bytes"
    grep_err "8 GiB hint" "the memory limit is 1.0 GiB (--max-memory)"
    no_file "$T/huge.ply" "8 GiB sparse raw"
    rm -f "$T/huge.raw"
fi
# The mesh limit: the count pass runs, the mesh is never allocated.
run extract gen:gyroid:64 -l 0 -o "$T/g.ply" --max-memory 2500K
expect_rc 1 "mesh over the limit"
grep_err "mesh over the limit" "gen:gyroid:64: extract: the mesh of [0-9]* vertices and [0-9]* triangles needs"
grep_err "mesh limit hint" "of which the volume's samples take 1.0 MiB"
no_file "$T/g.ply" "mesh over the limit"
for bad in 0 -1 1x "" 1.5Q abc; do
    run extract gen:sphere:16 -o "$T/u.ply" --max-memory "$bad"
    expect_rc 2 "--max-memory '$bad'"
done
run extract gen:sphere:16 -o "$T/ok.ply" --max-memory 64M -q
expect_rc 0 "--max-memory 64M"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
