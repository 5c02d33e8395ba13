#!/usr/bin/env bash
# CLI tests of `isosurf extract`: formats, topology of known shapes, area,
# determinism across thread counts, default and out-of-range levels, options.
# Usage: bash test_extract.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

SPHERE_AREA='4 * math.pi * 0.75 ** 2'
for ext in ply stl obj; do
    run extract gen:sphere:48 -o "$T/sphere.$ext" --check --json
    expect_rc 0 "sphere .$ext"
    jcheck "sphere .$ext dims" 'd["dims"] == [48, 48, 48] and d["dtype"] == "f32"'
    jcheck "sphere .$ext closed" 'd["check"]["closed"] is True and d["check"]["oriented"] is True'
    jcheck "sphere .$ext euler" 'd["check"]["euler"] == 2 and d["check"]["genus"] == 0'
    jcheck "sphere .$ext area" "abs(d['check']['area'] - $SPHERE_AREA) < 0.03 * $SPHERE_AREA"
    jcheck "sphere .$ext counts" 'd["triangles"] > 0 and d["check"]["triangles"] == d["triangles"]'
    jcheck "sphere .$ext fields" 'd["input"] == "gen:sphere:48" and d["method"] == "mc33" and d["level"] == 0'
    jcheck "sphere .$ext output" 'd["output"].endswith("sphere.'$ext'") and d["threads"] >= 1'
    jcheck "sphere .$ext seconds" 'all(d["seconds"][k] >= 0 for k in ("load", "extract", "write", "total"))'
    jcheck "sphere .$ext check keys" 'all(k in d["check"] for k in ("boundary_edges", "nonmanifold_edges", "nonmanifold_vertices", "components", "degenerate_triangles", "volume", "unreferenced_vertices", "edges"))'
    jcheck "sphere .$ext bbox" 'all(abs(d["check"]["bbox"]["max"][i] - 0.75) < 0.03 and abs(d["check"]["bbox"]["min"][i] + 0.75) < 0.03 for i in range(3))'
    if [ -s "$T/sphere.$ext" ]; then pass; else fail "sphere.$ext not written"; fi
done

run extract gen:torus:64 -o "$T/torus.ply" --check --json
expect_rc 0 "torus"
jcheck "torus topology" 'd["check"]["closed"] and d["check"]["euler"] == 0 and d["check"]["genus"] == 1'
jcheck "torus components" 'd["check"]["components"] == 1 and d["check"]["boundary_edges"] == 0'

# Determinism: the same bytes for every thread count.
for ext in ply obj stl; do
    run extract gen:torus:40 -o "$T/t1.$ext" --threads 1 --quiet
    expect_rc 0 "threads 1 .$ext"
    run extract gen:torus:40 -o "$T/t2.$ext" --threads 2 --quiet
    expect_rc 0 "threads 2 .$ext"
    if cmp -s "$T/t1.$ext" "$T/t2.$ext"; then pass; else fail "--threads 1 and 2 differ (.$ext)"; fi
done
run extract gen:gyroid:40 -o "$T/g1.ply" --threads 1 --quiet
run extract gen:gyroid:40 -o "$T/g3.ply" --threads 3 --quiet
if cmp -s "$T/g1.ply" "$T/g3.ply"; then pass; else fail "gyroid --threads 1 and 3 differ"; fi
# --no-sync writes the same bytes (streamed .ply, whole-mesh .stl, several levels;
# tests/test_write_sync.c checks what it leaves to the disk.
for ext in ply stl; do
    run extract gen:torus:40 -o "$T/ns.$ext" --threads 2 --no-sync --quiet
    expect_rc 0 "--no-sync .$ext"
    if cmp -s "$T/t2.$ext" "$T/ns.$ext"; then pass; else fail "--no-sync differs (.$ext)"; fi
done
run extract gen:torus:40 -o "$T/ns-levels.ply" -l 0.2,0.4 --no-sync --quiet
expect_rc 0 "--no-sync with several levels"
run extract gen:torus:40 -o "$T/s-levels.ply" -l 0.2,0.4 --quiet
for l in 0.2 0.4; do
    if cmp -s "$T/s-levels-$l.ply" "$T/ns-levels-$l.ply"; then pass; else fail "--no-sync differs (level $l)"; fi
done
run extract gen:sphere:24 -o "$T/th.ply" --threads 3 --json
jcheck "threads reported" 'd["threads"] in (1, 3)'

# Level outside the data: exit 0, empty mesh written, warning.
run extract gen:sphere:32 -o "$T/empty.ply" -l 5 --json
expect_rc 0 "level outside the range"
jcheck "empty mesh" 'd["triangles"] == 0 and d["vertices"] == 0 and d["level"] == 5'
grep_err "out-of-range warning" "warning: level 5 is outside the data range"
if [ -f "$T/empty.ply" ]; then pass; else fail "empty mesh file not written"; fi
run extract gen:sphere:32 -o "$T/empty.stl" -l -7 --quiet
expect_rc 0 "negative level outside the range"
grep_err "warning despite --quiet" "outside the data range"

# Default level: the field's natural level for gen: inputs, Otsu for files.
run extract gen:sphere:24 -o "$T/d.ply"
expect_rc 0 "default level (gen)"
grep_err "default level note" "level not given"
# (a .nii: a .nrrd from `field` stores the field's level, test_manners.sh)
run field sphere:24 -o "$T/s24.nii" --quiet
expect_rc 0 "field for Otsu"
run extract "$T/s24.nii" -o "$T/otsu.ply" --json
expect_rc 0 "default level (file)"
grep_err "Otsu note" "level not given; using Otsu level"
jcheck "Otsu level in range" 'd["level_source"] == "otsu" and -1 < d["level"] < 0.75 and d["triangles"] > 0'
run extract "$T/s24.nii" -o "$T/otsu2.ply" --quiet
if [ -s "$T/err" ]; then fail "--quiet still printed: $(head -c 200 "$T/err")"; else pass; fi

# --json: one object on stdout, nothing else; human summary goes to stderr.
run extract gen:sphere:24 -o "$T/j.ply" -l 0 --json --quiet
jcheck "json alone" 'True'
if [ -s "$T/err" ]; then fail "--json --quiet wrote to stderr"; else pass; fi
run extract gen:sphere:24 -o "$T/h.ply" -l 0
expect_rc 0 "human run"
if [ -s "$T/out" ]; then fail "human run wrote to stdout"; else pass; fi
grep_err "human summary" "triangles"
if grep -q $'\r' "$T/err"; then fail "progress bar drawn on a non-terminal"; else pass; fi
run extract gen:sphere:24 -o "$T/h.ply" -l 0 --check --quiet
if grep -q "closed" "$T/out"; then pass; else fail "--check line missing: $(cat "$T/out")"; fi

# Options.
run extract gen:sphere:24 -o "$T/n.ply" -l 0
cp "$T/n.ply" "$T/with_normals.ply"
run extract gen:sphere:24 -o "$T/nn.ply" -l 0 --no-normals
expect_rc 0 "--no-normals"
if [ "$(stat -c %s "$T/nn.ply")" -lt "$(stat -c %s "$T/with_normals.ply")" ]; then pass
else fail "--no-normals did not shrink the PLY"; fi
run extract gen:sphere:24 -o "$T/inv.ply" -l 0 --invert --check --json
expect_rc 0 "--invert"
jcheck "inverted volume negative" 'd["check"]["volume"] < 0 and d["check"]["closed"] and d["invert"] is True'
run extract gen:sphere:24 -o "$T/a.stl" -l 0 --ascii
expect_rc 0 "--ascii stl"
if head -c 5 "$T/a.stl" | grep -q solid; then pass; else fail "--ascii STL does not start with solid"; fi
run extract gen:sphere:24 -o "$T/a.ply" --level=0 --ascii --method=mc
expect_rc 0 "--opt=value forms"
if grep -a -q "format ascii" "$T/a.ply"; then pass; else fail "--ascii PLY is not ascii"; fi
run extract gen:sphere:48 -o "$T/sp.ply" -l 0 --spacing 2,2,2 --check --json
expect_rc 0 "--spacing"
jcheck "--spacing scales" 'abs((d["check"]["bbox"]["max"][0] - d["check"]["bbox"]["min"][0]) - 1.5 * 47) < 0.03 * 1.5 * 47 and d["spacing"] == [2, 2, 2]'

# --relax: surface nets relaxation; same topology, reported in the JSON.
run extract gen:sphere:32 -m sn --relax 5 -o "$T/relax.ply" --check --json
expect_rc 0 "--relax 5"
jcheck "--relax closed" 'd["check"]["closed"] and d["check"]["euler"] == 2 and d["method"] == "sn" and d["relax"] == 5'
jcheck "--relax area" "abs(d['check']['area'] - $SPHERE_AREA) < 0.03 * $SPHERE_AREA"
relax_tris=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["triangles"])' "$T/out" 2>/dev/null)
run extract gen:sphere:32 -m sn -o "$T/norelax.ply" --json
jcheck "--relax keeps the triangles" "d['triangles'] == ${relax_tris:-0} and d['relax'] == 0"
if cmp -s "$T/relax.ply" "$T/norelax.ply"; then fail "--relax 5 changed nothing"; else pass; fi
run extract gen:sphere:32 -m sn --relax 0 -o "$T/relax0.ply" --quiet
if cmp -s "$T/relax0.ply" "$T/norelax.ply"; then pass; else fail "--relax 0 differs from no --relax"; fi
run extract gen:torus:40 -m sn --relax 3 -o "$T/r1.ply" --threads 1 --quiet
run extract gen:torus:40 -m sn --relax 3 -o "$T/r3.ply" --threads 3 --quiet
if cmp -s "$T/r1.ply" "$T/r3.ply"; then pass; else fail "--relax: --threads 1 and 3 differ"; fi
for bad in -1 abc 1.5 ""; do
    run extract gen:sphere:16 -m sn --relax "$bad" -o "$T/bad.ply"
    expect_rc 2 "--relax '$bad'"
done
grep_err "--relax usage message" "relax"
no_file "$T/bad.ply" "bad --relax"

# Raw input matches the generated field.
run field sphere:20 -o "$T/s20.raw" --quiet
expect_rc 0 "field .raw"
run extract "$T/s20.raw" --dims 20,20,20 --type f32 --endian little -l 0 -o "$T/raw.ply" --json
expect_rc 0 "raw input"
jcheck "raw dims" 'd["dims"] == [20, 20, 20]'
raw_tris=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["triangles"])' "$T/out" 2>/dev/null)
run extract gen:sphere:20 -l 0 -o "$T/gen20.ply" --json
jcheck "raw and gen agree" "d['triangles'] == ${raw_tris:-0}"
run extract "$T/s20.raw" --dims 20,20,20 --type f32 --offset 4 -l 0 -o "$T/raw_short.ply"
expect_rc 1 "raw with an offset past the data"

# JSON strings are escaped: quotes, backslashes, control characters.
odd=$'q"b\\s\tt.ply'
run extract gen:sphere:8 -l 0 -o "$T/$odd" --json
expect_rc 0 "odd output name"
jcheck "escaped output name" 'd["output"].endswith("q" + chr(34) + "b" + chr(92) + "s" + chr(9) + "t.ply")'

# A constant volume: Otsu gives the value itself, the mesh is empty.
head -c 32 /dev/zero >"$T/zero.raw"
run extract "$T/zero.raw" --dims 2,2,2 --type f32 -o "$T/zero.ply" --json
expect_rc 0 "constant volume"
jcheck "constant volume level" 'd["level"] == 0 and d["triangles"] == 0'
grep_err "constant volume warning" "empty"
# Only NaN samples: no level can be suggested, but an explicit one works.
for i in 1 2 3 4 5 6 7 8; do printf '\x00\x00\xc0\x7f'; done >"$T/nan.raw"
run extract "$T/nan.raw" --dims 2,2,2 --type f32 -o "$T/nan.ply"
expect_rc 1 "all-NaN volume without -l"
grep_err "all-NaN message" "give one with -l"
run extract "$T/nan.raw" --dims 2,2,2 --type f32 -o "$T/nan.ply" -l 0
expect_rc 0 "all-NaN volume with -l"

# --interp cubic (issue 31): the same triangles, reported in the JSON; a bad value is a usage error.
run extract gen:torus:20 -o "$T/lin.ply" --json
tl=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["triangles"])' "$T/out")
run extract gen:torus:20 -o "$T/cub.ply" --interp cubic --json --check
expect_rc 0 "--interp cubic"
jcheck "--interp cubic JSON" "d['interp'] == 'cubic' and d['triangles'] == $tl"
run extract gen:torus:20 -o "$T/lin.ply" --interp linear --json
jcheck "--interp linear JSON" "'interp' not in d and d['triangles'] == $tl"
run extract gen:torus:20 -o "$T/bad.ply" --interp quintic
expect_rc 2 "--interp quintic"
grep_err "--interp message" "expected linear or cubic"
no_file "$T/bad.ply" "--interp quintic"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
