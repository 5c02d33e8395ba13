#!/usr/bin/env bash
# CLI tests of the mesh processing options (extract --smooth ..., isosurf
# process) and of check --self-intersections: volumes after smoothing, the
# bound, determinism across thread counts, component filtering, orientation,
# welding an STL, crossing triangles and interpenetrating spheres, errors.
# Usage: bash test_process.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# Smoothing a sphere: Taubin keeps the volume, Laplacian shrinks it.
run extract gen:sphere:48 -o "$T/sphere.ply" --check --json --quiet
expect_rc 0 "sphere"
V0=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["check"]["volume"])' "$T/out")
run extract gen:sphere:48 -o "$T/taubin.ply" --smooth taubin:50 --check --json --quiet
expect_rc 0 "sphere taubin"
jcheck "taubin volume" "abs(d['check']['volume'] - $V0) < 0.01 * $V0"
jcheck "taubin closed" 'd["check"]["closed"] and d["check"]["oriented"] and d["check"]["genus"] == 0'
jcheck "taubin process" 'd["process"]["smooth"] == {"method": "taubin", "iterations": 50, "bound": 0} and d["process"]["triangles"] == d["triangles"]'
run extract gen:sphere:48 -o "$T/lap.ply" --smooth laplacian:50 --check --json --quiet
expect_rc 0 "sphere laplacian"
jcheck "laplacian shrinks" "d['check']['volume'] < 0.97 * $V0"
run extract gen:sphere:48 -o "$T/bound.ply" --smooth laplacian:50 --smooth-bound 0.25vox --check --json --quiet
expect_rc 0 "sphere bounded"
jcheck "bound in voxels" 'abs(d["process"]["smooth"]["bound"] - 0.25 * 2 / 47) < 1e-12'
jcheck "bounded shrinks less" "$V0 > d['check']['volume'] > 0.97 * $V0"
run extract gen:sphere:48 -o "$T/plain.ply" --smooth taubin --json --quiet
jcheck "default iterations" 'd["process"]["smooth"]["iterations"] == 10'

# Same bytes for every thread count.
run extract gen:torus:48 -o "$T/t1.ply" --smooth taubin:20 --threads 1 --quiet
run extract gen:torus:48 -o "$T/t3.ply" --smooth taubin:20 --threads 3 --quiet
if cmp -s "$T/t1.ply" "$T/t3.ply"; then pass; else fail "smoothed torus differs across threads"; fi

# Noise specks: a sphere with two small tetrahedra beside it.
run extract gen:sphere:24 -o "$T/s24.obj" --quiet --no-normals
python3 - "$T/s24.obj" "$T/specks.obj" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
v = sum(1 for l in lines if l.startswith("v "))
out = [l for l in lines if l]
for k, dx in enumerate((3.0, 5.0)):
    b = v + 4 * k
    out += ["v %g 0 0" % dx, "v %g 0 0" % (dx + 1), "v %g 1 0" % dx, "v %g 0 1" % dx]
    out += ["f %d %d %d" % (b + 1, b + 3, b + 2), "f %d %d %d" % (b + 1, b + 2, b + 4),
            "f %d %d %d" % (b + 1, b + 4, b + 3), "f %d %d %d" % (b + 2, b + 3, b + 4)]
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
run check "$T/specks.obj" --json
jcheck "specks input" 'd["components"] == 3'
run process "$T/specks.obj" -o "$T/clean.ply" --min-component-triangles 5 --check --json --quiet
expect_rc 0 "process specks"
jcheck "specks removed" 'd["check"]["components"] == 1 and d["process"]["removed_components"] == 2 and d["process"]["removed_triangles"] == 8'
jcheck "specks vertices" 'd["check"]["unreferenced_vertices"] == 0 and d["process"]["vertices_before"] == d["vertices"] + 8'
run process "$T/specks.obj" -o "$T/largest.ply" --largest-component --check --json --quiet
jcheck "largest component" 'd["check"]["components"] == 1 and d["check"]["closed"]'
run extract gen:sphere:24 -o "$T/x.ply" --min-component-triangles 1000000 --json --quiet
jcheck "extract min-component drops all" 'd["triangles"] == 0 and d["process"]["removed_components"] == 1'

# A tetrahedron with one face wound the wrong way.
cat >"$T/tet.obj" <<'OBJ'
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 1 3 4
f 2 3 4
OBJ
run process "$T/tet.obj" -o "$T/tet_fixed.obj" --orient --check --json --quiet
expect_rc 0 "orient tet"
jcheck "tet oriented" 'd["check"]["oriented"] and d["process"]["flipped_triangles"] == 1 and abs(d["check"]["volume"] - 1 / 6) < 1e-6'

# An STL torus: weld, orient, smooth, normals.
run extract gen:torus:40 -o "$T/torus.stl" --quiet
run process "$T/torus.stl" -o "$T/torus_p.ply" --weld 0 --orient --smooth taubin:10 --normals --check --json --quiet
expect_rc 0 "process torus"
jcheck "torus processed" 'd["check"]["closed"] and d["check"]["genus"] == 1 and d["normals"] and d["process"]["flipped_triangles"] == 0'
run process "$T/torus.stl" -o "$T/torus_ns.ply" --weld 0 --orient --smooth taubin:10 --normals --no-sync --quiet
expect_rc 0 "process --no-sync"
if cmp -s "$T/torus_p.ply" "$T/torus_ns.ply"; then pass; else fail "process --no-sync differs"; fi
run process "$T/torus_p.ply" -o "$T/torus_p.obj" --no-normals --json --quiet
jcheck "no normals" 'd["normals"] is False'
if grep -q '^vn' "$T/torus_p.obj"; then fail "normals written with --no-normals"; else pass; fi

# Decimation: a torus to 10%, still closed with genus 1, area kept; process too.
run extract gen:torus:64 -o "$T/torus_full.ply" --check --json --quiet
A0=$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["check"]["area"], d["triangles"])' "$T/out")
run extract gen:torus:64 -o "$T/torus_dec.ply" --decimate 0.1 --check --json --quiet
expect_rc 0 "extract --decimate"
jcheck "decimated torus" 'd["check"]["closed"] and d["check"]["genus"] == 1 and d["check"]["nonmanifold_vertices"] == 0'
jcheck "decimated count" "d['triangles'] <= math.ceil(0.1 * ${A0#* }) and d['triangles'] >= math.ceil(0.1 * ${A0#* }) - 2"
jcheck "decimated area" "abs(d['check']['area'] - ${A0% *}) < 0.03 * ${A0% *}"
jcheck "decimate json" 'd["process"]["decimate"] == {"ratio": 0.1, "max_error": 0, "boundary": False, "target": math.ceil(0.1 * d["process"]["triangles_before"]), "reached": d["triangles"], "stopped": "target"}'
# Short of the target (issue 33): the gyroid's handles stop it; --json and stderr say so.
run extract gen:gyroid:32 -o "$T/gyr_dec.ply" --decimate 0.001 --json
expect_rc 0 "extract --decimate 0.001"
jcheck "decimate short json" 'd["process"]["decimate"]["stopped"] == "no allowed collapse" and d["process"]["decimate"]["reached"] == d["triangles"] > d["process"]["decimate"]["target"] > 0'
grep_err "decimate short note" "short of the target"
run extract gen:gyroid:32 -o "$T/gyr_dec.ply" --decimate 0.01 --decimate-error 0.0001 --json --quiet
jcheck "decimate max error json" 'd["process"]["decimate"]["stopped"] == "max error"'
if grep -q "short of the target" "$T/err"; then fail "--quiet printed the note"; else pass; fi
run process "$T/torus_full.ply" -o "$T/torus_dec2.ply" --decimate 0.1 --json --quiet
expect_rc 0 "process --decimate"
if cmp -s "$T/torus_dec.ply" "$T/torus_dec2.ply"; then pass; else fail "process and extract --decimate differ"; fi
run check "$T/torus_dec.ply" --self-intersections --json
jcheck "decimated torus clean" 'd["self_intersections"] == 0'
run extract gen:torus:32 -o "$T/e.ply" --decimate 0
expect_rc 2 "decimate 0"
grep_err "decimate 0" "--decimate: expected a ratio in (0, 1], got '0'"
# --decimate-boundary: the saddle's one boundary loop loses vertices but stays one
# loop (same Euler characteristic), the mesh stays manifold.
run extract gen:saddle:32 -o "$T/saddle.ply" --decimate 0.1 --check --json --quiet
expect_rc 0 "extract saddle --decimate"
B0=$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["check"]["boundary_edges"], d["check"]["euler"])' "$T/out")
run extract gen:saddle:32 -o "$T/saddle_b.ply" --decimate 0.1 --decimate-boundary --check --json --quiet
expect_rc 0 "extract --decimate-boundary"
jcheck "decimate-boundary json" 'd["process"]["decimate"]["boundary"] is True'
jcheck "decimate-boundary fewer boundary edges" "d['check']['boundary_edges'] < ${B0% *} and d['check']['euler'] == ${B0#* } and d['check']['nonmanifold_edges'] == 0 and d['check']['nonmanifold_vertices'] == 0"
run extract gen:saddle:32 -o "$T/e.ply" --decimate-boundary
expect_rc 2 "decimate-boundary alone"
grep_err "decimate-boundary alone" "--decimate-boundary needs --decimate or --decimate-error"

# Usage errors and bad input.
run extract gen:sphere:16 -o "$T/e.ply" --smooth cubic
expect_rc 2 "bad smooth method"
grep_err "bad smooth method" "--smooth: expected taubin\[:N\] or laplacian\[:N\], got 'cubic'"
run extract gen:sphere:16 -o "$T/e.ply" --smooth taubin:0
expect_rc 2 "zero iterations"
run extract gen:sphere:16 -o "$T/e.ply" --smooth-bound 1
expect_rc 2 "bound without smooth"
grep_err "bound without smooth" "--smooth-bound needs --smooth"
run process "$T/tet.obj" -o "$T/e.ply" --smooth taubin --smooth-bound 1vox
expect_rc 2 "vox bound in process"
run process "$T/missing.obj" -o "$T/e.ply"
expect_rc 1 "missing input"
no_file "$T/e.ply" "missing input"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' >"$T/bad.obj"
run process "$T/bad.obj" -o "$T/e.ply" --smooth taubin
expect_rc 1 "bad index"
no_file "$T/e.ply" "bad index"
no_temp_files "$T"
run process "$T/tet.obj" -o "$T/e.xyz"
expect_rc 2 "unknown output format"

# Self-intersections: crossing triangles, interpenetrating spheres, clean meshes.
cat >"$T/cross.obj" <<'OBJ'
v 0 0 0
v 2 0 0
v 0 2 0
v 0.5 0.5 -1
v 0.5 0.5 1
v 1.5 0.2 0
f 1 2 3
f 4 5 6
OBJ
run check "$T/cross.obj" --self-intersections --json
expect_rc 0 "check cross"
jcheck "cross count" 'd["self_intersections"] == 1 and d["self_intersection_examples"] == [[0, 1]]'
run check "$T/cross.obj" --self-intersections
grep -q "self-intersections *1" "$T/out" && pass || fail "human self-intersections line: $(cat "$T/out")"
grep -q "triangles 0 and 1" "$T/out" && pass || fail "human example line: $(cat "$T/out")"
run check "$T/cross.obj" --json
jcheck "no key without the flag" '"self_intersections" not in d'
python3 - "$T/s24.obj" "$T/two.obj" <<'PY'
import sys
lines = [l for l in open(sys.argv[1]).read().split("\n") if l]
vs = [l for l in lines if l.startswith("v ")]
fs = [l for l in lines if l.startswith("f ")]
n = len(vs)
moved = ["v %s %s %s" % (float(l.split()[1]) + 0.5, l.split()[2], l.split()[3]) for l in vs]
shift = ["f " + " ".join(str(int(x) + n) for x in l.split()[1:]) for l in fs]
open(sys.argv[2], "w").write("\n".join(vs + moved + fs + shift) + "\n")
PY
run check "$T/two.obj" --self-intersections --json
expect_rc 0 "check two spheres"
jcheck "spheres intersect" 'd["self_intersections"] > 0 and len(d["self_intersection_examples"]) == 8'
run check "$T/torus.stl" --self-intersections --json
jcheck "torus clean" 'd["self_intersections"] == 0 and d["self_intersection_examples"] == []'
run check "$T/taubin.ply" --self-intersections --json
jcheck "smoothed sphere clean" 'd["self_intersections"] == 0'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
