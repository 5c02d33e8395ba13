"""isosurf.extract_unstructured and isosurf.load_unstructured (docs/unstructured.md):
meshio-style cell blocks in (wedges in meshio's node order), a closed surface
out; files written by meshio read back with the same points, cells and arrays."""
import math

import numpy as np
import pytest

import isosurf

meshio = pytest.importorskip("meshio")


def column_grid(n=9):
    """Points of an n^3 grid on [-1, 1]^3 and its cubes as hexahedra in the
    outer half of x, and as two wedges each (meshio's order) in the inner half:
    the wedges' columns share only quadrilateral faces with the hexahedra."""
    t = np.linspace(-1, 1, n)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")
    pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    pid = lambda i, j, k: i + n * (j + n * k)
    hexes, wedges = [], []
    for k in range(n - 1):
        for j in range(n - 1):
            for i in range(n - 1):
                c = [pid(i + (q & 1), j + (q >> 1 & 1), k + (q >> 2)) for q in range(8)]
                if i < (n - 1) // 2:
                    hexes.append([c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6]])
                else:  # meshio (Gmsh) prisms: (0, 1, 2) counter-clockwise from the top
                    wedges.append([c[0], c[1], c[3], c[4], c[5], c[7]])
                    wedges.append([c[0], c[3], c[2], c[4], c[7], c[6]])
    return pts, [("hexahedron", np.array(hexes)), ("wedge", np.array(wedges))]


def test_sphere_on_mixed_cells():
    pts, cells = column_grid()
    values = 0.7 - np.linalg.norm(pts, axis=1)
    m = isosurf.extract_unstructured(pts, cells, values, 0.0)
    r = m.check()
    assert r["closed"] and r["oriented"] and r["genus"] == 0 and r["components"] == 1
    assert r["degenerate_triangles"] == 0 and r["volume"] > 0
    assert abs(r["area"] - 4 * math.pi * 0.49) / (4 * math.pi * 0.49) < 0.1
    # the same bytes for any thread count
    m1 = isosurf.extract_unstructured(pts, cells, values, 0.0, threads=1)
    m3 = isosurf.extract_unstructured(pts, cells, values, 0.0, threads=3)
    assert np.array_equal(m1.vertices, m3.vertices) and np.array_equal(m1.faces, m3.faces)
    # a dict of blocks, and inverted sides
    inv = isosurf.extract_unstructured(pts, dict(cells), -values, 0.0, invert=True)
    assert inv.check()["closed"] and inv.check()["volume"] > 0


def test_load_round_trip(tmp_path):
    pts, cells = column_grid(5)
    f = pts[:, 0] + 2 * pts[:, 1]
    mesh = meshio.Mesh(pts, cells, point_data={"f": f, "v": pts},
                       cell_data={"c": [np.arange(len(cells[0][1]), dtype=float),
                                        np.arange(len(cells[1][1]), dtype=float)]})
    for name, kw in (("a.vtu", {}), ("b.vtu", {"binary": False}), ("c.vtk", {})):
        path = tmp_path / name
        mesh.write(path, **kw)
        g = isosurf.load_unstructured(path)
        assert np.array_equal(g.points, pts)
        assert [k for k, _ in g.cells] == ["hexahedron", "wedge"]
        for (_, got), (_, want) in zip(g.cells, cells):
            assert np.array_equal(got, want)
        assert np.array_equal(g.point_data["f"], f) and g.point_data["v"].shape == (len(pts), 3)
        assert g.cell_data["c"].shape == (sum(len(b) for _, b in cells),)
        a = g.extract(0.3)
        b = isosurf.extract_unstructured(mesh.points, mesh.cells, f, 0.3)
        assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)


def test_errors(tmp_path):
    pts, cells = column_grid(3)
    with pytest.raises(ValueError, match="cell type 'tetra10' is not supported"):
        isosurf.extract_unstructured(pts, [("tetra10", np.zeros((1, 10), int))], pts[:, 0], 0)
    bad = [("hexahedron", cells[0][1].copy())]
    bad[0][1][0, 0] = 10**6
    with pytest.raises(ValueError, match=r"cell 0 \(hexahedron\): node 0 is point 1000000"):
        isosurf.extract_unstructured(pts, bad, pts[:, 0], 0)
    with pytest.raises(OSError):
        isosurf.load_unstructured(tmp_path / "missing.vtu")
