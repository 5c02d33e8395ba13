# test_unstructured_attributes.sh - `isosurf extract --attribute` on an
# unstructured grid (docs/unstructured.md): point arrays interpolated onto
# the surface and written by .ply (binary and ASCII), .vtp and .glb, read
# back here (meshio for PLY, VTK's reader for VTP, the GLB parsed by hand):
#   - the names (NAME, NAME_0.. in PLY, one array per attribute in VTP,
#     "_NAME" in glTF) and a linear field reproduced at every vertex to float
#     rounding, a vector's three components and NAME:magnitude its length;
#   - the values are vtkContourGrid's interpolated point data at the same
#     vertices (after vtkCleanPolyData);
#   - formats without attributes say they drop them; bad names exit 1.
# Needs python3 with gmsh, meshio, numpy (and vtk): skipped where missing.
. "$(dirname "${BASH_SOURCE[0]}")/../cli/lib.sh"

. "$(dirname "${BASH_SOURCE[0]}")/python.sh"

"$PY" - "$T" <<'PY' || { echo "FAIL: making the mesh"; exit 1; }
import sys, gmsh, meshio, numpy as np
T = sys.argv[1]
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("b")
gmsh.model.occ.addBox(-1, -1, -1, 2, 2, 2)
gmsh.model.occ.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMax", 0.12)
gmsh.model.mesh.generate(3)
tags, coords, _ = gmsh.model.mesh.getNodes()
pts = coords.reshape(-1, 3)
index = {t: i for i, t in enumerate(tags)}
_, _, conn = gmsh.model.mesh.getElements(3)
tets = np.array([index[t] for t in conn[0]]).reshape(-1, 4)
gmsh.finalize()
x, y, z = pts[:, 0], pts[:, 1], pts[:, 2]
# the level set reaches the box (a plane cut) and closes inside (a sphere)
m = meshio.Mesh(pts, [("tetra", tets)],
                point_data={"dist": 0.6 - np.linalg.norm(pts, axis=1), "plane": x + 0.3 * y,
                            "lin": 2 * x - 3 * y + 0.5 * z + 1,
                            "vel": np.stack([x, y + z, -4 * z], axis=1),
                            "t9": np.zeros((len(pts), 9))},
                cell_data={"cid": [np.arange(len(tets), dtype=float)]})
m.write(f"{T}/g.vtu", compression="zlib")
PY

A=lin,vel,vel:magnitude
for f in a.ply a.vtp a.glb; do
    run extract "$T/g.vtu" --var dist -l 0 --attribute "$A" -o "$T/$f" --json
    expect_rc 0 "--attribute -> $f"
    jcheck "$f: attributes listed" "d['attributes'] == ['lin', 'vel', 'vel_magnitude']"
done
run extract "$T/g.vtu" --var dist -l 0 --attribute "$A" -o "$T/ascii.ply" --ascii
expect_rc 0 "--attribute --ascii"
run extract "$T/g.vtu" --var dist -l 0 -o "$T/plain.ply"
expect_rc 0 "no --attribute"
run extract "$T/g.vtu" --var plane -l 0.1 --attribute lin,vel -o "$T/p.vtp" --threads 1
expect_rc 0 "plane cut reaching the boundary"
run extract "$T/g.vtu" --var plane -l 0.1 --attribute lin,vel -o "$T/p3.vtp" --threads 3
if cmp -s "$T/p.vtp" "$T/p3.vtp"; then pass; else fail "--attribute: 1 and 3 threads differ"; fi

# every file read back: names, the linear field, the vector, its length
"$PY" - "$T" "$HAVE_VTK" <<'PY' 2>"$T/py" && pass || fail "read back: $(tail -c 600 "$T/py")"
import sys, json, struct, numpy as np, meshio
T, have_vtk = sys.argv[1], sys.argv[2] == "1"
eps = np.finfo(np.float32).eps
def lin(p): return 2 * p[:, 0] - 3 * p[:, 1] + 0.5 * p[:, 2] + 1
def vel(p): return np.stack([p[:, 0], p[:, 1] + p[:, 2], -4 * p[:, 2]], axis=1)
def check(where, p, a_lin, a_vel, a_mag):
    p = p.astype(np.float64)
    scale = 2 * abs(p[:, 0]) + 3 * abs(p[:, 1]) + 0.5 * abs(p[:, 2]) + 1
    err = np.abs(a_lin - lin(p)) / (scale * eps)
    assert err.max() <= 4, f"{where}: lin off by {err.max()} float epsilons"
    vscale = np.abs(vel(p)) + np.abs(p).sum(axis=1)[:, None] * 4
    verr = np.abs(a_vel - vel(p)) / (vscale * eps)
    assert verr.max() <= 4, f"{where}: vel off by {verr.max()} float epsilons"
    mag = np.linalg.norm(a_vel.astype(np.float64), axis=1)
    assert np.allclose(a_mag, mag, rtol=4 * eps, atol=4 * eps), f"{where}: magnitude"
    assert len(p) > 1000, f"{where}: {len(p)} vertices"
ply = meshio.read(f"{T}/a.ply")
pd = ply.point_data
want = {"lin", "vel_0", "vel_1", "vel_2", "vel_magnitude"}
assert want <= set(pd), f"PLY properties {sorted(pd)}"
check("a.ply", ply.points, pd["lin"], np.stack([pd["vel_0"], pd["vel_1"], pd["vel_2"]], 1),
      pd["vel_magnitude"])
asc = meshio.read(f"{T}/ascii.ply")
for k in want:
    assert np.array_equal(asc.point_data[k], pd[k]), f"ascii PLY {k} differs from binary"
plain = meshio.read(f"{T}/plain.ply")
assert np.array_equal(plain.points, ply.points), "positions change with --attribute"
# GLB: JSON chunk, BIN chunk, custom attributes _NAME
b = open(f"{T}/a.glb", "rb").read()
jlen = struct.unpack_from("<I", b, 12)[0]
js = json.loads(b[20:20 + jlen])
binoff = 20 + jlen + 8
attrs = js["meshes"][0]["primitives"][0]["attributes"]
assert set(attrs) == {"POSITION", "NORMAL", "_lin", "_vel", "_vel_magnitude"}, attrs
def acc(name):
    a = js["accessors"][attrs[name]]
    v = js["bufferViews"][a["bufferView"]]
    n = {"SCALAR": 1, "VEC3": 3}[a["type"]]
    arr = np.frombuffer(b, np.float32, a["count"] * n, binoff + v["byteOffset"])
    assert v["byteLength"] == 4 * a["count"] * n
    return arr.reshape(-1, n) if n > 1 else arr
assert js["buffers"][0]["byteLength"] == len(b) - binoff
check("a.glb", acc("POSITION"), acc("_lin"), acc("_vel"), acc("_vel_magnitude"))
if have_vtk:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy as v2n
    r = vtk.vtkXMLPolyDataReader(); r.SetFileName(f"{T}/a.vtp"); r.Update()
    o = r.GetOutput(); q = o.GetPointData()
    names = [q.GetArrayName(i) for i in range(q.GetNumberOfArrays())]
    assert names == ["Normals", "lin", "vel", "vel_magnitude"], names
    assert q.GetScalars().GetName() == "lin"
    P = v2n(o.GetPoints().GetData())
    check("a.vtp", P, v2n(q.GetArray("lin")), v2n(q.GetArray("vel")),
          v2n(q.GetArray("vel_magnitude")))
    # vtkContourGrid interpolates every point array at the same edge crossings
    for vtp, var, level in (("a.vtp", "dist", 0.0), ("p.vtp", "plane", 0.1)):
        g = vtk.vtkXMLUnstructuredGridReader(); g.SetFileName(f"{T}/g.vtu"); g.Update()
        ug = g.GetOutput(); ug.GetPointData().SetActiveScalars(var)
        c = vtk.vtkContourGrid(); c.SetInputData(ug); c.SetValue(0, level)
        c.ComputeScalarsOn()
        cl = vtk.vtkCleanPolyData(); cl.SetInputConnection(c.GetOutputPort()); cl.Update()
        ref = cl.GetOutput()
        r = vtk.vtkXMLPolyDataReader(); r.SetFileName(f"{T}/{vtp}"); r.Update()
        ours = r.GetOutput()
        assert ours.GetNumberOfPoints() == ref.GetNumberOfPoints(), \
            f"{vtp}: {ours.GetNumberOfPoints()} vertices, vtkContourGrid {ref.GetNumberOfPoints()}"
        loc = vtk.vtkPointLocator(); loc.SetDataSet(ref); loc.BuildLocator()
        P = v2n(ours.GetPoints().GetData()).astype(np.float64)
        ids = np.array([loc.FindClosestPoint(p) for p in P])
        RP = v2n(ref.GetPoints().GetData())[ids]
        assert np.abs(RP - P).max() < 1e-5, f"{vtp}: positions differ by {np.abs(RP - P).max()}"
        for name in ("lin", "vel"):
            mine = v2n(ours.GetPointData().GetArray(name)).astype(np.float64)
            theirs = v2n(ref.GetPointData().GetArray(name))[ids].astype(np.float64)
            d = np.abs(mine - theirs).max()
            assert d < 1e-5, f"{vtp}: {name} differs from vtkContourGrid's by {d}"
else:
    print("note: python3 has no vtk; the VTP and vtkContourGrid checks are skipped")
PY
grep -h "^note" "$T/py" || true

# a preview coloured by an attribute, with its colour bar
run extract "$T/g.vtu" --var dist -l 0 --attribute vel -o "$T/c.ply" --preview "$T/c.png" --color attribute:vel
expect_rc 0 "--preview --color attribute:vel"
if [ -s "$T/c.png" ]; then pass; else fail "no preview written"; fi
run extract "$T/g.vtu" --var dist -l 0 --attribute vel -o "$T/c.ply" --preview "$T/c2.png" --color attribute:lin
expect_rc 1 "--color attribute: of another name"
grep_err "names the attributes" "render: colour by attribute 'lin': the mesh has 'vel'"

# formats without attributes, and bad requests
run extract "$T/g.vtu" --var dist -l 0 --attribute lin -o "$T/s.stl"
expect_rc 0 "--attribute with .stl"
grep_err ".stl drops them" "this format keeps no attributes (.ply, .vtp and .glb do); --attribute dropped"
run extract "$T/g.vtu" --var dist -l 0 --attribute lin --decimate 0.5 -o "$T/dec.ply"
expect_rc 0 "--attribute with --decimate"
grep_err "decimate drops them" "the attributes are dropped"
bad() { # SPEC MESSAGE
    run extract "$T/g.vtu" --var dist -l 0 --attribute "$1" -o "$T/bad.ply"
    expect_rc 1 "--attribute $1"
    if [ "$(cat "$T/err")" = "isosurf: $T/g.vtu: --attribute: $2" ]; then pass; else fail "--attribute $1: got '$(cat "$T/err")', want '$2'"; fi
    no_file "$T/bad.ply" "--attribute $1"
}
bad nosuch "no array 'nosuch'"
bad cid "array 'cid' is cell data; only point arrays are interpolated onto the surface"
bad t9 "array 't9' has 9 components; 1 to 4 are carried"
bad lin:magnitude "'lin:magnitude': array 'lin' has one component"
run extract gen:sphere:16 -l 0 --attribute lin -o "$T/bad.ply"
expect_rc 2 "--attribute on a volume"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
