#!/usr/bin/env bash
# CLI tests of several levels in one call (`isosurf extract -l L1,L2,...`):
# one file per level named OUT-LEVEL.ext, each the same bytes as a one-level
# call (the shared volume index changes nothing), the JSON "levels" array,
# the sphere's area shrinking with the level, and bad level lists.
# Usage: bash test_levels.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

run extract gen:sphere:48 -l -0.2,0,0.3 -o "$T/s.ply" --check --json --threads 2
expect_rc 0 "three levels"
jcheck "levels array" '[l["level"] for l in d["levels"]] == [-0.2, 0, 0.3]'
jcheck "level outputs" '[l["output"].rsplit("/", 1)[-1] for l in d["levels"]] == ["s-m0.2.ply", "s-0.ply", "s-0.3.ply"]'
jcheck "levels closed" 'all(l["check"]["closed"] and l["check"]["euler"] == 2 for l in d["levels"])'
# f = 0.75 - r: the sphere at level L has radius 0.75 - L.
jcheck "levels areas" 'all(abs(l["check"]["area"] - 4 * math.pi * (0.75 - l["level"]) ** 2) < 0.03 * 4 * math.pi * (0.75 - l["level"]) ** 2 for l in d["levels"])'
jcheck "index timed" 'd["seconds"]["index"] >= 0 and d["method"] == "mc33" and "level" not in d'
for level in -0.2 0 0.3; do
    name=s-${level/#-/m} # a negative level's minus is an m: s-m0.2.ply
    if [ -s "$T/$name.ply" ]; then pass; else fail "$name.ply not written"; fi
    run extract gen:sphere:48 -l "$level" -o "$T/one.ply" --quiet --threads 1
    expect_rc 0 "level $level alone"
    if cmp -s "$T/one.ply" "$T/$name.ply"; then pass; else fail "level $level: differs from a one-level call"; fi
done

# Every method, with processing steps, and the human report (one line per level).
for m in mc mt sn dc mdc; do
    run extract gen:torus:40 -m "$m" -l 0,0.05 -o "$T/t_$m.obj"
    expect_rc 0 "torus -m $m"
    if [ "$(grep -c "vertices" "$T/err")" -eq 2 ]; then pass; else fail "-m $m: want two report lines: $(cat "$T/err")"; fi
    if [ -s "$T/t_$m-0.obj" ] && [ -s "$T/t_$m-0.05.obj" ]; then pass; else fail "-m $m: outputs missing"; fi
done
run extract gen:sphere:40 -l 0,0.2 -o "$T/p.stl" --smooth taubin:5 --decimate 0.5 --json
expect_rc 0 "levels with processing"
jcheck "processing per level" 'all(l["process"]["triangles"] == l["triangles"] for l in d["levels"])'

# Bad lists: usage errors, no file written.
run extract gen:sphere:24 -l 0,x -o "$T/bad.ply"
expect_rc 2 "bad number"
grep_err "bad number" "expected a finite number or a comma-separated list"
run extract gen:sphere:24 -l 0.1,0.1 -o "$T/bad.ply"
expect_rc 2 "repeated level"
grep_err "repeated level" "level 0.1 is given twice"
run extract gen:sphere:24 -l 0.1,0.1000000001 -o "$T/bad.ply"
expect_rc 2 "same file name"
grep_err "same file name" "would both be written to"
run extract gen:sphere:24 -l 0, -o "$T/bad.ply"
expect_rc 2 "empty item"
no_file "$T/bad.ply" "bad lists"
no_file "$T/bad-0.ply" "bad lists"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
