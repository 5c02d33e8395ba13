#!/usr/bin/env bash
# extract --presmooth SIGMA and --fill-holes (issue 33): the blur gives the
# same bytes for any thread count and smooths (fewer triangles on noise);
# --fill-holes closes a cavity (two shells become one) and reports the
# samples it filled; both are reported in --json and the summary; bad
# combinations are usage errors. Without them the output is unchanged
# (bench/same_output.sh).
# Usage: bash test_preprocess.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3 # numpy

for t in 1 2 3; do
    run extract gen:noise:48 -l 0 --presmooth 1.5 --threads $t -o "$T/p$t.ply" --quiet
    expect_rc 0 "--presmooth --threads $t"
done
for t in 2 3; do
    if cmp -s "$T/p1.ply" "$T/p$t.ply"; then pass; else fail "--presmooth: --threads 1 and $t differ"; fi
done
run extract gen:noise:48 -l 0 -o "$T/raw.ply" --json
jcheck "no presmooth keys" '"presmooth" not in d and "filled_samples" not in d and "presmooth" not in d["seconds"]'
run extract gen:noise:48 -l 0 -o "$T/raw.ply" --check --json
area=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["check"]["area"])' "$T/out")
# The blur smooths the surface: less area at the same level.
run extract gen:noise:48 -l 0 --presmooth 1.5 -o "$T/p.ply" --check --json
jcheck "presmooth reported" "d['presmooth'] == 1.5 and d['seconds']['presmooth'] >= 0 and d['check']['area'] < 0.95 * $area"
run extract gen:noise:48 -l 0 --presmooth 1.5 -o "$T/p.ply"
grep_err "presmooth in the summary" "(load [0-9.]*, presmooth [0-9.]*, extract"

# A ball with a hollow inside: two shells, one after --fill-holes.
$PY -c 'import numpy as np, sys
n = 40
z, y, x = np.mgrid[:n, :n, :n] - (n - 1) / 2
r = np.sqrt(x * x + y * y + z * z)
np.save(sys.argv[1], np.where((r < 15) & (r > 6), 100, 0).astype(np.int16))' "$T/hollow.npy"
run extract "$T/hollow.npy" -l 50 -o "$T/h.ply" --check --json
jcheck "hollow: two shells" 'd["check"]["components"] == 2'
run extract "$T/hollow.npy" -l 50 --fill-holes -o "$T/f.ply" --check --json
expect_rc 0 "--fill-holes"
jcheck "filled: one shell" 'd["check"]["components"] == 1 and d["check"]["closed"] and d["filled_samples"] > 800'
run extract "$T/hollow.npy" -l 50 --fill-holes -o "$T/f.ply"
grep_err "fill holes in the summary" "fill holes [0-9.]* ([0-9]* samples), extract"
run extract "$T/hollow.npy" -l 50 --fill-holes --invert -o "$T/fi.ply" --check --json
# With --invert the shell is the outside, and no path of it reaches the border.
jcheck "--invert: the shell is the cavity" 'd["filled_samples"] > 13000 and d["triangles"] == 0'

# Usage errors.
run extract gen:sphere:24 --presmooth 0 -o "$T/x.ply"
expect_rc 2 "--presmooth 0"
grep_err "--presmooth 0" "expected a sigma in (0, 64] voxels, got '0'"
run extract gen:sphere:24 -l 0,0.2 --fill-holes -o "$T/x.ply"
expect_rc 2 "--fill-holes with two levels"
grep_err "--fill-holes with two levels" "fills the cavities of one level"
run extract gen:sphere:24 --labels --presmooth 1 -o "$T/x.ply"
expect_rc 2 "--labels --presmooth"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
