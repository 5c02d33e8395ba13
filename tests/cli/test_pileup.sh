#!/usr/bin/env bash
# Triangles piled up in one plane (issue 34: an STL of many overlapping
# coplanar triangles kept `check --self-intersections` busy past 60 s; the
# exact count is quadratic in the pile). The scan of a grid cell stops at
# ISOSURF_SELF_INTERSECTION_CELL_HITS pairs: the report says "at least N",
# the JSON `self_intersections_capped`, and N and the examples are the same
# for any thread count. A mesh below the cap is counted exactly (no flag).
# Usage: bash test_pileup.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
pile() { # pile N PATH: N random triangles in z = 0 inside [-1, 1]^2
    /usr/bin/python3 - "$1" "$2" <<'PY'
import random, struct, sys
n, path = int(sys.argv[1]), sys.argv[2]
rng = random.Random(7)
with open(path, "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", n))
    for _ in range(n):
        f.write(struct.pack("<3f", 0, 0, 1))
        for _ in range(3):
            f.write(struct.pack("<3f", rng.uniform(-1, 1), rng.uniform(-1, 1), 0))
        f.write(b"\0\0")
PY
}
pile 4000 "$T/pile.stl"
# One core visible (taskset): the library's default thread count is 1.
taskset -c 0 "$BIN" check "$T/pile.stl" --self-intersections --json >"$T/out" 2>"$T/err"
rc=$?
expect_rc 0 "pile, 1 thread"
jcheck "pile capped" "d['self_intersections'] >= 1000000 and d['self_intersections_capped'] is True"
cp "$T/out" "$T/one.json"
run check "$T/pile.stl" --self-intersections --json
expect_rc 0 "pile, all cores"
jcheck "pile, same count and examples on all cores" "(d['self_intersections'], d['self_intersection_examples']) == (lambda o: (o['self_intersections'], o['self_intersection_examples']))(json.load(open('$T/one.json')))"
run check "$T/pile.stl" --self-intersections
expect_rc 0 "pile, table"
if grep -q "^self-intersections     at least [0-9]" "$T/out"; then pass; else fail "table lacks 'at least': $(grep self-inter "$T/out")"; fi
pile 40 "$T/small.stl"
run check "$T/small.stl" --self-intersections --json
expect_rc 0 "small pile"
jcheck "small pile exact" "d['self_intersections'] > 0 and 'self_intersections_capped' not in d"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
