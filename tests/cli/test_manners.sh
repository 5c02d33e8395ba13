#!/usr/bin/env bash
# The CLI's manners (issue 33), with the exact messages: a mistyped option or
# command gets a suggestion, -l50 is -l 50, method names ignore case, the help
# pages name every input kind, one memory limit in the messages, render's
# --color lists label, `field` stores its level for extract, negative levels
# in file names, JSON numbers in full, an empty mesh is not "closed".
# Usage: bash test_manners.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# exact_err DESC TEXT: stderr of the last run is exactly TEXT.
exact_err() {
    if [ "$(cat "$T/err")" = "$2" ]; then pass; else fail "$1: stderr is '$(cat "$T/err")', want '$2'"; fi
}

run extract gen:sphere:24 --threds 2 -o "$T/x.ply"
expect_rc 2 "--threds"
exact_err "--threds" "isosurf: extract: unknown option '--threds'; did you mean --threads?
Try 'isosurf help extract'."
run process "$T/x.ply" --smoth taubin -o "$T/y.ply"
expect_rc 2 "--smoth"
exact_err "--smoth" "isosurf: process: unknown option '--smoth'; did you mean --smooth?
Try 'isosurf help process'."
run extract gen:sphere:24 --zzzzzz -o "$T/x.ply"
expect_rc 2 "--zzzzzz"
exact_err "--zzzzzz" "isosurf: extract: unknown option '--zzzzzz'
Try 'isosurf help extract'."
run extrct gen:sphere:24 -o "$T/x.ply"
expect_rc 2 "extrct"
exact_err "extrct" "isosurf: unknown command 'extrct'; did you mean extract?
Try 'isosurf help'."
run -q
expect_rc 2 "-q alone"

# -l50 is -l 50; -m MC33 is -m mc33; -ofile is -o file.
run extract gen:sphere:32 -l 0.2 -m mc33 -o "$T/a.ply" --quiet
expect_rc 0 "-l 0.2"
run extract gen:sphere:32 -l0.2 -m MC33 -o"$T/b.ply" --quiet
expect_rc 0 "-l0.2 -m MC33 -oFILE"
if cmp -s "$T/a.ply" "$T/b.ply"; then pass; else fail "-l0.2 -m MC33 gave another mesh"; fi
run extract gen:sphere:32 -l-0.2 -o "$T/c.ply" --json
expect_rc 0 "-l-0.2"
jcheck "-l-0.2" 'd["level"] == -0.2'
run extract gen:sphere:32 -qx -o "$T/c.ply"
expect_rc 2 "-qx"
exact_err "-qx" "isosurf: extract: unknown option '-qx'
Try 'isosurf help extract'."

# help extract / help info: every input kind.
for cmd in extract info; do
    run help "$cmd"
    expect_rc 0 "help $cmd"
    for kind in "a folder of DICOM slices or" "of TIFF slices" ".dcm" ".h5" ".nc" ".zarr folder" ".vtu" "gen:NAME"; do
        if grep -q -- "$kind" "$T/out"; then pass; else fail "help $cmd lacks '$kind'"; fi
    done
done
# render --color lists label.
run help render
if grep -q -- "--color C            plain (default), normal (the world normal as RGB) or label" "$T/out"; then pass
else fail "help render: --color lacks label"; fi

# --max-memory: one limit in the messages.
run extract gen:gyroid:128 -l 0 -o "$T/m.ply" --max-memory 10M
expect_rc 1 "--max-memory 10M"
exact_err "--max-memory 10M" "isosurf: gen:gyroid:128: extract: the working memory alone needs 2.0 MiB; with the volume's samples (8.0 MiB) that is more than the memory limit
isosurf: the memory limit is 10.0 MiB (--max-memory), of which the volume's samples take 8.0 MiB; set it with --max-memory SIZE (e.g. 16G)"
no_file "$T/m.ply" "--max-memory 10M output"

# field stores its level; extract uses it rather than Otsu.
run field torus:48 -o "$T/torus.nrrd"
expect_rc 0 "field torus"
if grep -aq '^isosurf level:=0$' "$T/torus.nrrd"; then pass; else fail "torus.nrrd stores no level"; fi
# The header stays a multiple of 8 bytes (the samples can be mapped).
if [ $(( $(grep -abm1 '^$' "$T/torus.nrrd" | cut -d: -f1) % 8 )) -eq 7 ]; then pass; else fail "torus.nrrd: header not padded"; fi
run extract "$T/torus.nrrd" -o "$T/torus.ply"
expect_rc 0 "extract torus.nrrd"
exact_err "extract torus.nrrd" "isosurf: level not given; using the level 0 stored in $T/torus.nrrd
$(sed -n 2p "$T/err")"
grep_err "level from the file" "(level 0, mc33"
run extract gen:torus:48 -o "$T/gen-torus.ply" --quiet
if cmp -s "$T/torus.ply" "$T/gen-torus.ply"; then pass; else fail "torus.nrrd at its stored level differs from gen:torus:48"; fi
run extract "$T/torus.nrrd" -o "$T/torus.ply" --json
jcheck "level_source file" 'd["level_source"] == "file" and d["level"] == 0'
run field sphere:24 -o "$T/sphere.nii"
run extract "$T/sphere.nii" -o "$T/sphere.ply" --json
jcheck "NIfTI: Otsu" 'd["level_source"] == "otsu"'

# Negative levels in file names; JSON numbers in full.
run extract gen:sphere:24 -l -0.5,0.25 -o "$T/multi.ply" --json
expect_rc 0 "-l -0.5,0.25"
for f in multi-m0.5.ply multi-0.25.ply; do
    if [ -s "$T/$f" ]; then pass; else fail "no $f: $(ls "$T")"; fi
done
no_file "$T/multi--0.5.ply" "the old name"
run extract gen:sphere:24 -l -300 -o "$T/e.ply" --json --check
expect_rc 0 "-l -300"
if grep -q '"level": -300,' "$T/out"; then pass; else fail "JSON level not -300: $(grep level "$T/out")"; fi
run extract gen:sphere:24 -l 0.0001 -o "$T/e.ply" --json
if grep -q '"level": 0.0001,' "$T/out"; then pass; else fail "JSON level not 0.0001: $(grep level "$T/out")"; fi
run extract gen:sphere:24 -l -300 -o "$T/e.ply" --json --check

# An empty mesh is not "closed, manifold, oriented".
jcheck "empty JSON" 'd["check"]["closed"] is False and d["check"]["oriented"] is False and d["check"]["genus"] is None'
run extract gen:sphere:24 -l -300 -o "$T/e.ply" --check
if grep -q '^check: empty mesh (no triangles, 0 vertices)$' "$T/out"; then pass; else fail "empty check line: $(cat "$T/out")"; fi
run check "$T/e.ply"
if grep -q '^closed  *no (empty)$' "$T/out"; then pass; else fail "check table of an empty mesh: $(cat "$T/out")"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
