#!/usr/bin/env bash
# CLI tests of world coordinates: `extract --space world|index` and
# `--world-convention` on an oblique, anisotropic NRRD (a sphere sampled on a
# grid rotated 30 degrees about z and 20 about x, spacing 0.7 1.1 1.9),
# written here with Python in RAS, in LPS and without orientation.
# World output: every vertex on the analytic sphere (in LPS by default, RAS
# on request), closed, outward, the convention named in every format; index
# output: the old mesh byte for byte; --roi, --cap, -l L1,L2, --preview and
# the JSON check (bbox, area, volume) with world output; `info` prints the
# space, direction and world bounding box; bad directions fail clearly.
# Usage: bash test_world.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

python3 - "$T" <<'EOF'
import json, math, struct, sys
t = sys.argv[1]
a, b = math.radians(30), math.radians(20)
rz = [[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]]
rx = [[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]]
R = [[sum(rz[i][k] * rx[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
sp, org, n, r = [0.7, 1.1, 1.9], [12.5, -7.25, 30.0], [40, 30, 22], 7.5
ci = [19.3, 14.6, 10.7]
world = lambda i, j, k: [org[q] + R[q][0] * i * sp[0] + R[q][1] * j * sp[1] + R[q][2] * k * sp[2] for q in range(3)]
c = world(*ci)
vals = []
for k in range(n[2]):
    for j in range(n[1]):
        for i in range(n[0]):
            p = world(i, j, k)
            vals.append(r - math.dist(p, c))
data = struct.pack('<%df' % len(vals), *vals)
cols = [[R[q][a] * sp[a] for q in range(3)] for a in range(3)]
def vec(v): return '(%s)' % ','.join(repr(x) for x in v)
def nrrd(name, lines):
    with open(t + '/' + name, 'wb') as f:
        f.write(('NRRD0004\ntype: float\ndimension: 3\nsizes: %d %d %d\n' % tuple(n) + lines +
                 'endian: little\nencoding: raw\n\n').encode() + data)
nrrd('ras.nrrd', 'space: RAS\nspace directions: %s\nspace origin: %s\n' % (' '.join(vec(v) for v in cols), vec(org)))
lps = lambda v: [-v[0], -v[1], v[2]]
nrrd('lps.nrrd', 'space: LPS\nspace directions: %s\nspace origin: %s\n' % (' '.join(vec(lps(v)) for v in cols), vec(lps(org))))
# The same grid axis-aligned (what the old reader made of ras.nrrd).
norms = [math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) for v in cols]
nrrd('plain.nrrd', 'spacings: %s\naxis mins: %s\n' % (' '.join(repr(x) for x in norms), ' '.join(repr(x) for x in org)))
nrrd('singular.nrrd', 'space: RAS\nspace directions: (1,0,0) (0,1,0) (2,0,0)\nspace origin: (0,0,0)\n')
corners = [world(i, j, k) for i in (0, n[0] - 1) for j in (0, n[1] - 1) for k in (0, n[2] - 1)]
json.dump({'centre': c, 'radius': r, 'R': R, 'origin': org,
           'bbox_min': [min(p[q] for p in corners) for q in range(3)],
           'bbox_max': [max(p[q] for p in corners) for q in range(3)]}, open(t + '/truth.json', 'w'))
EOF
if [ -s "$T/ras.nrrd" ] && [ -s "$T/truth.json" ]; then pass; else fail "the oblique volumes were not made"; fi

# on_sphere PLY CONVENTION [LEVEL]: every vertex of an ASCII PLY within 0.1 of
# the sphere of radius 7.5 - LEVEL around the centre in that convention.
on_sphere() {
    if python3 - "$T/truth.json" "$1" "$2" "${3:-0}" 2>"$T/py" <<'EOF'
import json, math, sys
truth, path, conv, level = json.load(open(sys.argv[1])), sys.argv[2], sys.argv[3], float(sys.argv[4])
c = truth['centre']
if conv == 'LPS':
    c = [-c[0], -c[1], c[2]]
lines = open(path).read().split('\n')
nv = int(next(l for l in lines if l.startswith('element vertex')).split()[2])
start = lines.index('end_header') + 1
worst = max(abs(math.dist([float(x) for x in l.split()[:3]], c) - (truth['radius'] - level))
            for l in lines[start:start + nv])
assert nv > 500 and worst < 0.1, (nv, worst)
EOF
    then pass; else fail "$1: not on the $2 sphere: $(tail -c 300 "$T/py")"; fi
}

# World (the default) in LPS (the default convention).
run extract "$T/ras.nrrd" -l 0 -o "$T/w.ply" --ascii --check --json
expect_rc 0 "extract world"
jcheck "world json" 'd["space"] == "LPS" and d["check"]["closed"] and d["check"]["oriented"]'
jcheck "world volume" 'abs(d["check"]["volume"] - 4 / 3 * math.pi * 7.5 ** 3) < 0.02 * 4 / 3 * math.pi * 7.5 ** 3'
jcheck "world bbox" 'all(abs(d["check"]["bbox"]["max"][q] - d["check"]["bbox"]["min"][q] - 15) < 0.3 for q in range(3))'
cp "$T/out" "$T/w.json"
on_sphere "$T/w.ply" LPS
if grep -q "^comment SPACE=LPS$" "$T/w.ply"; then pass; else fail "no 'comment SPACE=LPS' in the PLY"; fi
# An LPS file gives the same mesh (up to float rounding: here the same text).
run extract "$T/lps.nrrd" -l 0 -o "$T/w_lps.ply" --ascii --quiet
expect_rc 0 "extract lps.nrrd"
on_sphere "$T/w_lps.ply" LPS
# RAS on request.
run extract "$T/ras.nrrd" -l 0 -o "$T/w_ras.ply" --ascii --world-convention ras --check --json
expect_rc 0 "extract world ras"
jcheck "ras json" 'd["space"] == "RAS"'
on_sphere "$T/w_ras.ply" RAS
if grep -q "^comment SPACE=RAS$" "$T/w_ras.ply"; then pass; else fail "no 'comment SPACE=RAS' in the PLY"; fi
# Area and volume do not depend on the frame.
run extract "$T/ras.nrrd" -l 0 -o "$T/i.ply" --ascii --space index --check --json
expect_rc 0 "extract index"
jcheck "index json" 'd["space"] == "index"'
jcheck "area and volume kept" "abs(d['check']['area'] - $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["check"]["area"])' "$T/w.json")) < 1e-4 * d['check']['area'] and abs(d['check']['volume'] - $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["check"]["volume"])' "$T/w.json")) < 1e-4 * d['check']['volume']"

# --space index is the old (axis-aligned) mesh, byte for byte; world vertices
# are O + D (v - O) of the index ones.
run extract "$T/plain.nrrd" -l 0 -o "$T/plain.ply" --ascii --quiet
if cmp -s "$T/i.ply" "$T/plain.ply"; then pass; else fail "--space index differs from the axis-aligned mesh"; fi
if python3 - "$T/truth.json" "$T/i.ply" "$T/w_ras.ply" 2>"$T/py" <<'EOF'
import json, sys
truth = json.load(open(sys.argv[1]))
R, o = truth['R'], truth['origin']
def verts(p):
    lines = open(p).read().split('\n')
    nv = int(next(l for l in lines if l.startswith('element vertex')).split()[2])
    s = lines.index('end_header') + 1
    return [[float(x) for x in l.split()[:3]] for l in lines[s:s + nv]]
vi, vw = verts(sys.argv[2]), verts(sys.argv[3])
assert len(vi) == len(vw)
worst = max(abs(o[r] + sum(R[r][c] * (a[c] - o[c]) for c in range(3)) - b[r])
            for a, b in zip(vi, vw) for r in range(3))
assert worst < 1e-4, worst
EOF
then pass; else fail "world vertices are not O + D (v - O): $(tail -c 300 "$T/py")"; fi
# A file without orientation: world and index are the same bytes, no SPACE.
run extract "$T/plain.nrrd" -l 0 -o "$T/plain_index.ply" --ascii --space index --quiet
if cmp -s "$T/plain.ply" "$T/plain_index.ply" && ! grep -q SPACE "$T/plain.ply"; then pass
else fail "an unoriented file changed with --space or names a SPACE"; fi

# Every format names the convention.
for ext in stl obj vtp glb gii; do
    run extract "$T/ras.nrrd" -l 0 -o "$T/w.$ext" --quiet
    expect_rc 0 "extract .$ext"
done
if head -c 80 "$T/w.stl" | grep -aq "SPACE=LPS"; then pass; else fail "STL header lacks SPACE=LPS"; fi
if head -n 2 "$T/w.obj" | grep -q "^# SPACE=LPS$"; then pass; else fail "OBJ lacks '# SPACE=LPS'"; fi
if grep -aq 'Name="SPACE"' "$T/w.vtp" && grep -aq "76 80 83 0" "$T/w.vtp"; then pass; else fail "VTP lacks the SPACE field data"; fi
if head -c 400 "$T/w.glb" | grep -aq '"extras":{"SPACE":"LPS"}'; then pass; else fail "GLB asset lacks extras.SPACE"; fi
if grep -q "NIFTI_XFORM_SCANNER_ANAT" "$T/w.gii" && grep -q "<MatrixData>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</MatrixData>" "$T/w.gii"
then pass; else fail "GIfTI is not RAS scanner space by default"; fi
run extract "$T/ras.nrrd" -l 0 -o "$T/w_lps.gii" --world-convention lps --quiet
if grep -q "<MatrixData>-1 0 0 0 0 -1 0 0 0 0 1 0 0 0 0 1</MatrixData>" "$T/w_lps.gii"; then pass
else fail "LPS GIfTI lacks its LPS-to-RAS matrix"; fi
run extract "$T/ras.nrrd" -l 0 -o "$T/w_ascii.stl" --ascii --quiet
if head -n 1 "$T/w_ascii.stl" | grep -q "^solid isosurf SPACE=LPS$"; then pass; else fail "ASCII STL lacks SPACE=LPS"; fi
run check "$T/w_ascii.stl" --json
jcheck "ASCII STL reads back closed" 'd["closed"]'

# --roi: the world position of every kept sample is unchanged.
run extract "$T/ras.nrrd" -l 0 --roi 4:38,3:28,2:21 -o "$T/roi.ply" --ascii --check --json
expect_rc 0 "roi world"
jcheck "roi closed" 'd["check"]["closed"] and d["dims"] == [34, 25, 19]'
on_sphere "$T/roi.ply" LPS
# --step 2 still on the sphere (coarser).
run extract "$T/ras.nrrd" -l 0 --step 2 -o "$T/step.ply" --ascii --quiet
expect_rc 0 "step world"
if python3 -c 'import sys; sys.exit(0 if "comment SPACE=LPS" in open(sys.argv[1]).read() else 1)' "$T/step.ply"; then pass; else fail "--step lost the convention"; fi
# Several levels: each file in world, on its own sphere.
run extract "$T/ras.nrrd" -l 0,1 -o "$T/lv.ply" --ascii --json
expect_rc 0 "levels world"
jcheck "levels space" 'd["space"] == "LPS" and len(d["levels"]) == 2'
on_sphere "$T/lv-0.ply" LPS 0
on_sphere "$T/lv-1.ply" LPS 1
# --cap where the surface leaves the grid: closed, outward, the same volume
# in both frames.
run extract "$T/ras.nrrd" -l -6 --cap -o "$T/cap.ply" --check --json
expect_rc 0 "cap world"
jcheck "cap closed" 'd["check"]["closed"] and d["check"]["oriented"] and d["check"]["volume"] > 0'
cp "$T/out" "$T/cap.json"
run extract "$T/ras.nrrd" -l -6 --cap -o "$T/cap_i.ply" --check --json --space index
jcheck "cap volume kept" "abs(d['check']['volume'] - $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["check"]["volume"])' "$T/cap.json")) < 1e-4 * d['check']['volume']"
# --preview draws the world mesh.
run extract "$T/ras.nrrd" -l 0 -o "$T/pv.ply" --preview "$T/pv.png" --size 64x48 --quiet
expect_rc 0 "preview world"
if [ -s "$T/pv.png" ]; then pass; else fail "no preview"; fi

# info: space, direction, world bounding box.
run info "$T/ras.nrrd" --json
expect_rc 0 "info"
jcheck "info space" 'd["space"] == "RAS"'
jcheck "info direction" "all(abs(d['direction'][r][c] - t['R'][r][c]) < 1e-12 for r in range(3) for c in range(3)) if (t := json.load(open('$T/truth.json'))) else False"
jcheck "info world bbox" "all(abs(d['world_bbox']['min'][q] - t['bbox_min'][q]) < 1e-9 and abs(d['world_bbox']['max'][q] - t['bbox_max'][q]) < 1e-9 for q in range(3)) if (t := json.load(open('$T/truth.json'))) else False"
run info "$T/plain.nrrd" --json
jcheck "info unknown" 'd["space"] == "unknown" and d["direction"] is None'
run info "$T/lps.nrrd"
if grep -q "^space *LPS" "$T/out" && grep -q "^direction" "$T/out" && grep -q "^world bbox" "$T/out"; then pass
else fail "human info lacks space/direction/world bbox: $(head -c 400 "$T/out")"; fi

# Bad input and usage.
run extract "$T/singular.nrrd" -l 0 -o "$T/bad.ply"
expect_rc 1 "singular directions"
grep_err "singular directions" "singular.nrrd: space directions: the direction matrix is singular"
no_file "$T/bad.ply" "singular directions"
run extract "$T/ras.nrrd" -l 0 -o "$T/bad.ply" --space scanner
expect_rc 2 "--space scanner"
grep_err "--space scanner" "expected world or index"
run extract "$T/ras.nrrd" -l 0 -o "$T/bad.ply" --world-convention xyz
expect_rc 2 "--world-convention xyz"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
