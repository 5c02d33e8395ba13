# test_unstructured_cli.sh - `isosurf extract` and `info` on unstructured
# grids (docs/unstructured.md), on meshes made here by gmsh and written by
# meshio (.vtu, legacy .vtk) and by gmsh itself (.msh 4.1), and compared with
# VTK's vtkContourGrid:
#   - a sphere level set in a tetrahedralised box: closed, genus 0, one
#     component, its area converging to 4 pi r^2 as the mesh is refined;
#   - the vertex count is vtkContourGrid's after vtkCleanPolyData;
#   - every encoding of the same grid (.vtu ascii, binary, appended raw and
#     base64, zlib; legacy ASCII and BINARY; .msh ascii and binary) gives the
#     same PLY bytes, and so does every thread count;
#   - a hexahedral .vtu that is a regular grid gives mc33's mesh of the grid;
#   - bad input: exit 1, the file and the problem named, exact messages.
# Needs python3 with gmsh, meshio, numpy (and vtk for the comparison):
# skipped with a message where they are missing (scripts/setup-deps
# installs python3-gmsh, python3-meshio, python3-vtk9).
. "$(dirname "${BASH_SOURCE[0]}")/../cli/lib.sh"

. "$(dirname "${BASH_SOURCE[0]}")/python.sh"

# ---- the meshes -------------------------------------------------------------
"$PY" - "$T" <<'PY' || { echo "FAIL: making the meshes"; exit 1; }
import sys, gmsh, meshio, numpy as np
T = sys.argv[1]
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.option.setNumber("PostProcessing.SaveMesh", 0)
for name, h in (("s1", 0.2), ("s2", 0.1), ("s3", 0.06)):
    gmsh.model.add(name)
    gmsh.model.occ.addBox(-1, -1, -1, 2, 2, 2)
    gmsh.model.occ.synchronize()
    gmsh.option.setNumber("Mesh.MeshSizeMax", h)
    gmsh.model.mesh.generate(3)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    pts = coords.reshape(-1, 3)
    index = {t: i for i, t in enumerate(tags)}
    _, _, conn = gmsh.model.mesh.getElements(3)
    tets = np.array([index[t] for t in conn[0]]).reshape(-1, 4)
    dist = 0.6 - np.linalg.norm(pts, axis=1)
    m = meshio.Mesh(pts, [("tetra", tets)],
                    point_data={"dist": dist, "x": pts[:, 0], "v": pts},
                    cell_data={"cid": [np.arange(len(tets), dtype=float)]})
    m.write(f"{T}/{name}.vtu", compression="zlib")
    if name == "s2":
        m.write(f"{T}/{name}_ascii.vtu", binary=False)
        m.write(f"{T}/{name}_raw.vtu", compression=None)
        m.write(f"{T}/{name}_a.vtk", binary=False)
        m.write(f"{T}/{name}_b.vtk", binary=True)
        v = gmsh.view.add("dist")
        gmsh.view.addModelData(v, 0, name, "NodeData", tags, dist.reshape(-1, 1))
        for binary, suffix in ((0, "ascii"), (1, "bin")):
            gmsh.option.setNumber("Mesh.Binary", binary)
            gmsh.write(f"{T}/{name}_{suffix}.msh")
            gmsh.view.write(v, f"{T}/{name}_{suffix}.msh", append=True)
    gmsh.model.remove()
gmsh.finalize()

# a hexahedral grid that is a regular grid, and the same samples as .npy
rng = np.random.default_rng(7)
n = 12
vol = rng.integers(-2, 3, size=(n, n, n)).astype(np.float64)  # [z, y, x]
np.save(f"{T}/grid.npy", vol)
i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
pts = np.stack([k.ravel(), j.ravel(), i.ravel()], axis=1).astype(float)  # x fastest
pid = lambda x, y, z: x + n * (y + n * z)
hexes = []
for z in range(n - 1):
    for y in range(n - 1):
        for x in range(n - 1):
            hexes.append([pid(x, y, z), pid(x + 1, y, z), pid(x + 1, y + 1, z), pid(x, y + 1, z),
                          pid(x, y, z + 1), pid(x + 1, y, z + 1), pid(x + 1, y + 1, z + 1),
                          pid(x, y + 1, z + 1)])
meshio.Mesh(pts, [("hexahedron", np.array(hexes))], point_data={"f": vol.ravel()}).write(
    f"{T}/grid.vtu")
PY

# ---- the sphere: closed, genus 0, area converging ---------------------------
prev=1
for s in s1 s2 s3; do
    run extract "$T/$s.vtu" -l 0 -o "$T/$s.ply" --check --json
    expect_rc 0 "extract $s.vtu"
    jcheck "$s closed genus 0" 'd["check"]["closed"] and d["check"]["genus"] == 0 and d["check"]["components"] == 1 and d["check"]["degenerate_triangles"] == 0'
    jcheck "$s array and format" 'd["array"] == "dist" and d["input_format"] == "vtu"'
    err=$(python3 -c 'import json, math, sys; d = json.load(open(sys.argv[1])); print(abs(d["check"]["area"] - 4 * math.pi * 0.36) / (4 * math.pi * 0.36))' "$T/out")
    if python3 -c "import sys; sys.exit(not ($err < $prev))"; then pass; else fail "$s: area error $err not below $prev"; fi
    prev=$err
done
if python3 -c "import sys; sys.exit(not ($prev < 0.01))"; then pass; else fail "finest area error $prev"; fi

# the default array is said on stderr
run extract "$T/s1.vtu" -l 0 -o "$T/d.ply"
expect_rc 0 "default array"
grep_err "default array named" "contouring point array 'dist' (--var picks another)"

# ---- vtkContourGrid's vertex count -----------------------------------------
if [ "$HAVE_VTK" = 1 ]; then
    for spec in "dist 0" "dist -0.2" "x 0.1"; do
        set -- $spec
        want=$("$PY" - "$T/s2.vtu" "$1" "$2" <<'PY'
import sys, vtk
r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()
g = r.GetOutput(); g.GetPointData().SetActiveScalars(sys.argv[2])
c = vtk.vtkContourGrid(); c.SetInputData(g); c.SetValue(0, float(sys.argv[3]))
cl = vtk.vtkCleanPolyData(); cl.SetInputConnection(c.GetOutputPort()); cl.Update()
print(cl.GetOutput().GetNumberOfPoints())
PY
)
        run extract "$T/s2.vtu" --var "$1" -l "$2" -o "$T/v.ply" --json
        jcheck "vertices = vtkContourGrid's ($spec: $want)" "d['vertices'] == $want"
    done
else
    echo "note: python3 has no vtk; the vtkContourGrid comparison is skipped"
fi

# ---- every encoding, every thread count: the same bytes ---------------------
run extract "$T/s2.vtu" --var dist -l 0 -o "$T/ref.ply" --threads 1
expect_rc 0 "reference"
for f in s2_ascii.vtu s2_raw.vtu s2_a.vtk s2_b.vtk s2_ascii.msh s2_bin.msh; do
    run extract "$T/$f" --var dist -l 0 -o "$T/e.ply"
    expect_rc 0 "extract $f"
    if cmp -s "$T/ref.ply" "$T/e.ply"; then pass; else fail "$f: a different mesh than s2.vtu"; fi
done
for n in 2 3 4; do
    run extract "$T/s3.vtu" -l 0 -o "$T/t$n.ply" --threads $n
    run extract "$T/s3.vtu" -l 0 -o "$T/t1.ply" --threads 1
    if cmp -s "$T/t1.ply" "$T/t$n.ply"; then pass; else fail "--threads $n differs from 1"; fi
done
run info "$T/s2_bin.msh"
expect_rc 0 "info msh"
if grep -q "point array 'dist': 1 component" "$T/out"; then pass; else fail "info: $(cat "$T/out")"; fi
run info "$T/s2.vtu" --json
jcheck "info json arrays" '[a["name"] for a in d["arrays"]] == ["dist", "x", "v", "cid"] and d["arrays"][3]["association"] == "cell" and d["cell_types"]["tetra"] == d["cells"]'

# cell data only with --cell-to-point
run extract "$T/s1.vtu" --var cid -l 100 -o "$T/c.ply"
expect_rc 1 "cell data refused"
grep_err "cell data message" "isosurf: $T/s1.vtu: array 'cid' is cell data; --cell-to-point averages it to the points"
no_file "$T/c.ply" "refused cell data"
run extract "$T/s1.vtu" --var cid --cell-to-point -l 100 -o "$T/c.ply"
expect_rc 0 "--cell-to-point"
run extract "$T/s1.vtu" --var nope -l 0 -o "$T/c2.ply"
expect_rc 1 "--var unknown"
grep_err "unknown array" "isosurf: $T/s1.vtu: --var: no array 'nope' (the file has 'dist', 'x', 'v', 'cid')"

# ---- hexahedra of a regular grid: mc33's mesh ------------------------------
run extract "$T/grid.vtu" -l 0 -o "$T/hex.ply" --ascii
expect_rc 0 "hex grid"
run extract "$T/grid.npy" -m mc33 -l 0 -o "$T/grid.ply" --ascii
expect_rc 0 "grid mc33"
if "$PY" - "$T/hex.ply" "$T/grid.ply" <<'PY'
import sys
def load(path):
    lines = open(path).read().split("\n")
    nv = nf = 0
    i = 0
    while lines[i] != "end_header":
        w = lines[i].split()
        if w[:2] == ["element", "vertex"]: nv = int(w[2])
        if w[:2] == ["element", "face"]: nf = int(w[2])
        i += 1
    v = [tuple(map(float, l.split()[:3])) for l in lines[i + 1:i + 1 + nv]]
    f = [tuple(v[int(x)] for x in l.split()[1:4]) for l in lines[i + 1 + nv:i + 1 + nv + nf]]
    return nv, f
na, fa = load(sys.argv[1]); nb, fb = load(sys.argv[2])
assert na == nb and len(fa) == len(fb) and len(fa) > 100, (na, nb, len(fa), len(fb))
for s, t in zip(fa, fb):
    for p, q in zip(s, t):
        assert max(abs(a - b) for a, b in zip(p, q)) < 1e-5, (s, t)
PY
then pass; else fail "the hexahedral grid's mesh is not mc33's"; fi

# ---- bad input: exit 1, exact messages, no output --------------------------
"$PY" - "$T" <<'PY'
import sys, zlib, struct, base64
T = sys.argv[1]
def vtu(points, conn, offsets, types, extra=""):
    return f'''<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">
<UnstructuredGrid><Piece NumberOfPoints="{len(points)//3}" NumberOfCells="{len(types)}">
<PointData><DataArray type="Float64" Name="f" format="ascii">{" ".join(str(i) for i in range(len(points)//3))}</DataArray></PointData>
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">{" ".join(points)}</DataArray></Points>
<Cells><DataArray type="Int64" Name="connectivity" format="ascii">{" ".join(map(str, conn))}</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">{" ".join(map(str, offsets))}</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">{" ".join(map(str, types))}</DataArray></Cells>
</Piece></UnstructuredGrid>{extra}</VTKFile>
'''
P = "0 0 0 1 0 0 0 1 0 0 0 1 1 1 1".split()
open(f"{T}/bad_index.vtu", "w").write(vtu(P, [0, 1, 2, 9], [4], [10]))
open(f"{T}/bad_type.vtu", "w").write(vtu(P, [0, 1, 2, 3], [4], [42]))
open(f"{T}/bad_degenerate.vtu", "w").write(vtu(P, [0, 1, 2, 1], [4], [10]))
open(f"{T}/bad_inverted.vtu", "w").write(vtu(P, [0, 2, 1, 3], [4], [10]))
Q = list(P); Q[4] = "nan"
open(f"{T}/bad_nan.vtu", "w").write(vtu(Q, [0, 1, 2, 3], [4], [10]))
# appended raw points, cut short
pts = struct.pack("<15d", *map(float, P))
head = f'''<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt32">
<UnstructuredGrid><Piece NumberOfPoints="5" NumberOfCells="1">
<Points><DataArray type="Float64" NumberOfComponents="3" format="appended" offset="0"/></Points>
<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>
</Piece></UnstructuredGrid>
<AppendedData encoding="raw">_'''.encode()
open(f"{T}/bad_truncated.vtu", "wb").write(head + struct.pack("<I", len(pts)) + pts[:50])
# a zlib block that inflates to fewer bytes than its header says
z = zlib.compress(pts[:96])
hz = head.replace(b'header_type="UInt32"', b'header_type="UInt32" compressor="vtkZLibDataCompressor"')
open(f"{T}/bad_zlib.vtu", "wb").write(hz + struct.pack("<4I", 1, len(pts), 0, len(z)) + z +
                                       b"\n</AppendedData></VTKFile>\n")
PY
bad() { # FILE MESSAGE
    run extract "$T/$1" -l 0.5 -o "$T/bad.ply"
    expect_rc 1 "$1"
    if [ "$(cat "$T/err")" = "isosurf: $T/$1: $2" ]; then pass; else fail "$1: got '$(cat "$T/err")', want '$2'"; fi
    no_file "$T/bad.ply" "$1"
}
bad bad_index.vtu "cell 0 (tetra): node 3 is point 9, out of range (5 points)"
bad bad_type.vtu "cell 0 has type 42: only tetra (10), hexahedron (12), wedge (13) and pyramid (14) are read"
bad bad_degenerate.vtu "cell 0 (tetra) is degenerate: volume 0"
bad bad_inverted.vtu "cell 0 (tetra) is inverted: volume -0.166667"
bad bad_nan.vtu "point 1 has a coordinate that is not finite (nan)"
bad bad_truncated.vtu "DataArray 'Points': data array needs 120 bytes but the file holds at most 50 after its header"
bad bad_zlib.vtu "DataArray 'Points': zlib block 0: zlib data inflates to 96 bytes, less than the declared 120"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
