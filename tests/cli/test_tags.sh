#!/usr/bin/env bash
# CLI tests of what a mesh carries besides its geometry (issue 33): the
# SPACE tag (RAS/LPS) read back from every readable format and kept by
# `process` into every format that names one; a label mesh's
# label_front/label_back and a PLY's vertex colours carried by `process`
# through welding, degenerate removal, the component filter, orientation
# and smoothing (checked triangle by triangle against the input), and
# dropped with a note on stderr and in --json by decimation and by formats
# that cannot hold them. Untagged inputs give the same bytes as before.
# Usage: bash test_tags.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

python3 - "$T" <<'PY'
import math, struct, sys
t, n = sys.argv[1], 14
vals = [5.2 - math.dist((i, j, k), (6.3, 6.6, 6.9)) for k in range(n) for j in range(n) for i in range(n)]
data = struct.pack('<%df' % len(vals), *vals)
for space in ('RAS', 'LPS'):
    open('%s/%s.nrrd' % (t, space.lower()), 'wb').write((
        'NRRD0004\ntype: float\ndimension: 3\nsizes: %d %d %d\nspace: %s\n'
        'space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (2,3,4)\n'
        'endian: little\nencoding: raw\n\n' % (n, n, n, space)).encode() + data)
PY

for sp in RAS LPS; do
    lo=$(echo $sp | tr A-Z a-z)
    run extract "$T/$lo.nrrd" -l 0 --world-convention $lo -o "$T/$lo.ply" --quiet
    expect_rc 0 "extract $sp"
    # through each readable format and back: the tag survives the read
    for f in ply stl obj off vtk; do
        for a in "" --ascii; do
            { [ "$f" = obj ] || [ "$f" = off ]; } && [ -n "$a" ] && continue
            run process "$T/$lo.ply" -o "$T/$lo-mid.$f" $a --quiet
            expect_rc 0 "process $sp to $f $a"
            run process "$T/$lo-mid.$f" -o "$T/$lo-back.ply" --json --quiet
            expect_rc 0 "process $sp $f $a back"
            jcheck "$sp through $f $a: json" "d.get('space') == '$sp'"
            if grep -a -q "^comment SPACE=$sp" "$T/$lo-back.ply"; then pass; else fail "$sp through $f $a: the PLY is not tagged"; fi
        done
    done
    # process with steps writes the tag into every format that names one
    for f in ply stl obj vtp glb off vtk; do
        run process "$T/$lo.ply" -o "$T/$lo-steps.$f" --weld 0 --orient --smooth taubin:3 --quiet
        expect_rc 0 "process $sp steps to $f"
        want="SPACE.\{0,60\}$sp"
        [ $f = vtp ] && want=$(printf '%d %d %d 0' "'${sp:0:1}" "'${sp:1:1}" "'${sp:2:1}")
        if LC_ALL=C grep -a -q "$want" "$T/$lo-steps.$f"; then pass; else fail "$sp: process to $f wrote no tag ($want)"; fi
    done
    run process "$T/$lo.ply" -o "$T/$lo-steps.gii" --quiet
    if [ $sp = RAS ]; then want=NIFTI_XFORM_SCANNER_ANAT; else want=NIFTI_XFORM_UNKNOWN; fi
    if grep -q "$want" "$T/$lo-steps.gii"; then pass; else fail "$sp: gii lacks $want"; fi
done

# Untagged: no tag appears, and the bytes are those of an untagged read.
run extract gen:sphere:20 -o "$T/plain.ply" --quiet
run process "$T/plain.ply" -o "$T/plain.stl" --quiet
if LC_ALL=C grep -a -q SPACE "$T/plain.stl"; then fail "an untagged mesh got a tag"; else pass; fi
run process "$T/plain.ply" -o "$T/plain2.ply" --json --quiet
jcheck "untagged json" "'space' not in d and 'labels' not in d and 'vertex_colors' not in d and 'dropped' not in d"
if cmp -s "$T/plain.ply" "$T/plain2.ply"; then pass; else fail "process of a plain PLY changed its bytes"; fi
# A tag-like word that is not one.
printf 'solid x SPACE=RASTER\nendsolid x\n' > "$T/raster.stl"
run process "$T/raster.stl" -o "$T/raster.ply" --json --quiet
jcheck "SPACE=RASTER is no tag" "'space' not in d"

# A label mesh with vertex colours: a speck (tetrahedron) first, then a cube
# with its corners duplicated once (welding merges them), one triangle
# wound the other way (orient flips it), one degenerate triangle.
python3 - "$T" <<'PY'
import struct, sys
t = sys.argv[1]
V = [(3, 0, 0), (4, 0, 0), (3, 1, 0), (3, 0, 1)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
cube = [(0,0,0),(1,0,0),(1,1,0),(0,1,0),(0,0,1),(1,0,1),(1,1,1),(0,1,1)]
b = len(V); V += cube; d = len(V); V += cube   # the second copy: welded away
T = [(0,2,1),(0,3,2),(4,6,5),(4,7,6),(0,1,5),(0,5,4),(1,2,6),(1,6,5),(2,3,7),(2,7,6),(3,0,4),(3,4,7)]
for k, tri in enumerate(T):
    o = b if k % 2 else d
    F.append(tuple(o + i for i in tri))
F[4 + 2] = (F[6][0], F[6][2], F[6][1])         # wound inward
F.append((b, b, b + 1))                         # degenerate
C = [((7 * i) % 256, (53 * i) % 256, (101 * i) % 256, 255 - i) for i in range(len(V))]
C[d:] = C[b:d]                                  # copies share their corner's colour
L = [(0, 10 + k % 4) for k in range(len(F))]
hdr = ('ply\nformat %s 1.0\ncomment SPACE=LPS\nelement vertex %d\nproperty float x\nproperty float y\n'
       'property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n'
       'element face %d\nproperty list uchar int vertex_indices\nproperty int label_front\n'
       'property int label_back\nend_header\n')
with open(t + '/lab.ply', 'w') as f:
    f.write(hdr % ('ascii', len(V), len(F)))
    for v, c in zip(V, C): f.write('%g %g %g %d %d %d %d\n' % (v + c))
    for tri, l in zip(F, L): f.write('3 %d %d %d %d %d\n' % (tri + l))
with open(t + '/labbin.ply', 'wb') as f:
    f.write((hdr % ('binary_little_endian', len(V), len(F))).encode())
    for v, c in zip(V, C): f.write(struct.pack('<3f4B', *v, *c))
    for tri, l in zip(F, L): f.write(struct.pack('<B3i2i', 3, *tri, *l))
PY

# carried IN OUT: every output triangle's labels are those of the input
# triangle on the same corner positions (swapped when it is wound the other
# way), every output vertex has the colour of the input vertices there.
carried() {
    if python3 - "$1" "$2" 2>"$T/py" <<'PY'
import struct, sys
def read(path):
    data = open(path, 'rb').read()
    head, body = data.split(b'end_header\n', 1)
    lines = head.decode().split('\n')
    binary = 'binary' in lines[1]
    nv = nf = 0; vprops = []; fprops = []; cur = None
    for l in lines:
        w = l.split()
        if w[:1] == ['element']:
            cur = w[1]; n = int(w[2])
            if cur == 'vertex': nv = n
            else: nf = n
        elif w[:1] == ['property']:
            (vprops if cur == 'vertex' else fprops).append(w)
    V, C, F, L = [], [], [], []
    if not binary:
        rows = body.decode().split('\n')
        for r in rows[:nv]:
            x = r.split(); V.append(tuple(float(a) for a in x[:3])); C.append(tuple(int(a) for a in x[3:] if a))
        for r in rows[nv:nv + nf]:
            x = [int(a) for a in r.split()]; F.append(tuple(x[1:4])); L.append(tuple(x[4:6]))
    else:
        cc = sum(1 for p in vprops if p[2] in ('red', 'green', 'blue', 'alpha'))
        idx = 'int' if fprops[0][3] == 'int' else 'I'
        off = 0
        for i in range(nv):
            V.append(struct.unpack_from('<3f', body, off)); off += 12
            C.append(struct.unpack_from('<%dB' % cc, body, off)); off += cc
        for i in range(nf):
            x = struct.unpack_from('<B3i2i' if len(fprops) > 1 else '<B3i', body, off); off += 1 + 4 * (len(x) - 1)
            F.append(x[1:4]); L.append(x[4:6])
    return V, C, F, L
V0, C0, F0, L0 = read(sys.argv[1])
V1, C1, F1, L1 = read(sys.argv[2])
col = {}
for v, c in zip(V0, C0): col.setdefault(v, c)
for v, c in zip(V1, C1):
    assert col[v] == c, ('colour', v, c, col[v])
tri = {}
for f, l in zip(F0, L0):
    p = tuple(V0[i] for i in f)
    if len(set(p)) == 3:
        tri.setdefault(p, l)
for f, l in zip(F1, L1):
    p = tuple(V1[i] for i in f)
    if len(set(p)) < 3:
        continue  # a degenerate triangle (kept without --weld): no position identifies it
    rot = [p, p[1:] + p[:1], p[2:] + p[:2]]
    same = [tri[q] for q in rot if q in tri]
    rev = [tri[q[::-1]] for q in rot if q[::-1] in tri]
    assert same and same[0] == l or rev and rev[0] == l[::-1], ('labels', p, l, same, rev)
assert len(F1) > 0 and all(len(l) == 2 for l in L1)
PY
    then pass; else fail "$3: $(tail -c 400 "$T/py")"; fi
}

for in in lab labbin; do
    for a in "" --ascii; do
        run process "$T/$in.ply" -o "$T/$in-out.ply" $a --weld 0 --largest-component --orient --json --quiet
        expect_rc 0 "process $in $a"
        jcheck "$in $a: kept" "d['labels'] is True and d['vertex_colors'] is True and 'dropped' not in d and d['space'] == 'LPS'"
        jcheck "$in $a: steps ran" "d['process']['welded_vertices'] == 8 and d['process']['removed_components'] == 1 and d['process']['flipped_triangles'] == 1 and d['process']['degenerate_triangles'] == 1 and d['triangles'] == 12"
        carried "$T/$in.ply" "$T/$in-out.ply" "$in $a: labels and colours follow"
        if head -c 400 "$T/$in-out.ply" | grep -a -q "property uchar alpha"; then pass; else fail "$in $a: alpha lost"; fi
    done
done
# smoothing moves vertices, not triangles: the same faces, labels and colours
run process "$T/lab.ply" -o "$T/lab-s0.ply" --ascii --weld 0 --largest-component --orient --quiet
run process "$T/lab.ply" -o "$T/lab-s2.ply" --ascii --weld 0 --largest-component --orient --smooth taubin:2 --quiet
expect_rc 0 "smooth"
if [ "$(grep '^3 ' "$T/lab-s0.ply")" = "$(grep '^3 ' "$T/lab-s2.ply")" ] &&
   [ "$(awk 'NF==7{print $4,$5,$6,$7}' "$T/lab-s0.ply")" = "$(awk 'NF==7{print $4,$5,$6,$7}' "$T/lab-s2.ply")" ] &&
   ! cmp -s "$T/lab-s0.ply" "$T/lab-s2.ply"; then pass; else fail "smoothing changed the faces, labels or colours"; fi
run process "$T/lab.ply" -o "$T/lab-plain.ply" --ascii --quiet
carried "$T/lab.ply" "$T/lab-plain.ply" "no steps: the same labels and colours"
# VTP keeps the labels, not the colours; STL neither: said on stderr and in --json
run process "$T/lab.ply" -o "$T/lab.vtp" --json
jcheck "vtp" "d['labels'] is True and d['vertex_colors'] is False and 'labels' not in d['dropped'] and 'PLY' in d['dropped']['vertex_colors']"
grep_err "vtp note" "dropped the input's vertex colours"
if grep -q 'Name="label_front"' "$T/lab.vtp"; then pass; else fail "vtp lacks label_front"; fi
run process "$T/lab.ply" -o "$T/lab.stl" --json
jcheck "stl" "d['labels'] is False and d['vertex_colors'] is False and set(d['dropped']) == {'labels', 'vertex_colors'}"
grep_err "stl note" "dropped the input's label_front/label_back: stl files"
run process "$T/lab.ply" -o "$T/lab.stl" --quiet
if [ -s "$T/err" ]; then fail "--quiet still notes: $(head -c 200 "$T/err")"; else pass; fi
# decimation drops both, and says so
run process "$T/lab.ply" -o "$T/lab-dec.ply" --decimate 0.5 --json
expect_rc 0 "decimate"
jcheck "decimate drops" "d['dropped'] == {'labels': 'decimation does not carry them', 'vertex_colors': 'decimation does not carry them'}"
grep_err "decimate note" "dropped the input's vertex colours: decimation"
if grep -a -q "label_front\|property uchar red" "$T/lab-dec.ply"; then fail "decimated PLY still has labels or colours"; else pass; fi

# OFF: the geometry round trips exactly; files by meshio read, ours read by
# meshio; bad files fail naming the file and the line.
run process "$T/plain.ply" -o "$T/plain.off" --quiet
run process "$T/plain.off" -o "$T/plain-back.ply" --quiet
run process "$T/plain.ply" -o "$T/plain-nn.ply" --no-normals --quiet
if cmp -s "$T/plain-nn.ply" "$T/plain-back.ply"; then pass; else fail "OFF round trip changed the mesh"; fi
if /usr/bin/python3 -c 'import meshio' 2>/dev/null; then
    if /usr/bin/python3 - "$T/plain.off" "$T/mio.off" <<'PY' 2>"$T/py"
import sys, meshio
m = meshio.read(sys.argv[1])
assert m.points.shape[0] > 100 and m.cells[0].data.shape[1] == 3
meshio.write(sys.argv[2], meshio.Mesh(m.points, [("triangle", m.cells[0].data)]))
PY
    then pass; else fail "meshio and our OFF: $(tail -c 300 "$T/py")"; fi
    run process "$T/mio.off" -o "$T/mio.ply" --quiet
    expect_rc 0 "meshio's OFF"
    run check "$T/mio.off" --json
    jcheck "meshio's OFF is the sphere" "d['closed'] and d['genus'] == 0 and d['triangles'] > 100"
else
    echo "SKIP: meshio checks (no python3-meshio)"
fi
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n' > "$T/bad.off"
run process "$T/bad.off" -o "$T/bad-out.ply"
expect_rc 1 "bad OFF"
grep_err "bad OFF message" "bad.off: OFF line 6: face 0: vertex index 9 is out of range"
no_file "$T/bad-out.ply" "bad OFF output"
printf 'OFF\n1000000 1 0\n' > "$T/big.off"
run check "$T/big.off"
expect_rc 1 "OFF counts past the file"
grep_err "OFF counts message" "big.off: OFF line 2: 1000000 vertices and 1 faces do not fit"

# Legacy VTK PolyData: our binary and ASCII files round trip exactly (with
# normals); VTK reads them with the same counts; VTK's own files (version
# 5.1 OFFSETS/CONNECTIVITY, binary and ASCII, triangle strips) read as the
# same closed sphere; a volume .vtk fails naming what it is.
for a in "" --ascii; do
    run process "$T/plain.ply" -o "$T/plain$a.vtk" $a --quiet
    run process "$T/plain$a.vtk" -o "$T/plain-vtk.ply" --quiet
    if cmp -s "$T/plain.ply" "$T/plain-vtk.ply"; then pass; else fail "VTK $a round trip changed the mesh"; fi
done
if /usr/bin/python3 -c 'import vtk' 2>/dev/null; then
    if /usr/bin/python3 - "$T" <<'PY' 2>"$T/py"
import sys, vtk
t = sys.argv[1]
for f in ('plain.vtk', 'plain--ascii.vtk'):
    r = vtk.vtkPolyDataReader(); r.SetFileName(t + '/' + f); r.Update(); o = r.GetOutput()
    assert o.GetNumberOfPolys() > 100 and o.GetPointData().GetNormals() is not None, f
    data = o
w = vtk.vtkPolyDataWriter(); w.SetInputData(data); w.SetFileName(t + '/vtk-asc.vtk'); w.Write()
w = vtk.vtkPolyDataWriter(); w.SetInputData(data); w.SetFileName(t + '/vtk-bin.vtk'); w.SetFileTypeToBinary(); w.Write()
s = vtk.vtkStripper(); s.SetInputData(data); s.Update()
assert s.GetOutput().GetNumberOfStrips() > 0
w = vtk.vtkPolyDataWriter(); w.SetInputData(s.GetOutput()); w.SetFileName(t + '/vtk-strips.vtk'); w.SetFileTypeToBinary(); w.Write()

PY
    then pass; else fail "VTK and our .vtk: $(tail -c 300 "$T/py")"; fi
    run check "$T/plain.ply" --json
    TRI=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["triangles"])' "$T/out")
    for f in vtk-asc vtk-bin vtk-strips; do
        run check "$T/$f.vtk" --json
        expect_rc 0 "VTK's $f"
        jcheck "VTK's $f is the sphere" "d['closed'] and d['oriented'] and d['genus'] == 0 and ('$f' == 'vtk-strips' or d['triangles'] == $TRI)"
    done
    run process "$T/vtk-bin.vtk" -o "$T/vtk-bin.ply" --quiet
    run process "$T/plain.ply" -o "$T/plain-nn2.ply" --quiet
    if cmp -s "$T/vtk-bin.ply" "$T/plain-nn2.ply"; then pass; else fail "VTK's binary file is not our mesh"; fi
else
    echo "SKIP: VTK checks (no python3-vtk)"
fi
printf '# vtk DataFile Version 3.0\nv\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n' > "$T/vol.vtk"
run check "$T/vol.vtk"
expect_rc 1 "a volume .vtk"
grep_err "a volume .vtk message" "vol.vtk: legacy VTK DATASET STRUCTURED_POINTS is not POLYDATA (a mesh): it is a volume"
printf '# vtk DataFile Version 3.0\nv\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 5\n' > "$T/badid.vtk"
run check "$T/badid.vtk"
expect_rc 1 "a bad point id"
grep_err "bad point id message" "badid.vtk: legacy VTK point id 5 is out of range (3 points)"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
