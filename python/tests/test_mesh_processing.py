"""Mesh.smooth, Mesh.decimate and Mesh.self_intersections over the library's
mesh processing (src/mesh): volumes, topology, targets, the library's error
messages, thread-count independence, and that the original Mesh is kept."""

import math

import numpy as np
import pytest

import isosurf
from helpers import releases_the_gil, signed_volume, sphere, torus


@pytest.fixture(scope="module")
def sphere_mesh():
    return isosurf.extract(sphere(48), 0.0, spacing=(2 / 47,) * 3, origin=(-1, -1, -1))


@pytest.fixture(scope="module")
def torus_mesh():
    return isosurf.extract(torus(64), 0.0, spacing=(2 / 63,) * 3, origin=(-1, -1, -1))


def snapshot(m):
    return m.vertices.copy(), m.faces.copy(), m.normals.copy()


def assert_unchanged(m, snap):
    assert np.array_equal(m.vertices, snap[0])
    assert np.array_equal(m.faces, snap[1])
    assert np.array_equal(m.normals, snap[2])


def assert_same(a, b):
    assert np.array_equal(a.vertices, b.vertices)
    assert np.array_equal(a.faces, b.faces)
    assert np.array_equal(a.normals, b.normals)


def assert_normals_recomputed(m):
    """Unit area-weighted normals, pointing outward, of the mesh as it is."""
    assert m.normals is not None and m.normals.shape == m.vertices.shape
    assert m.normals.dtype == np.float32
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1, atol=1e-5)
    v = m.vertices.astype(np.float64)
    a, b, c = v[m.faces[:, 0]], v[m.faces[:, 1]], v[m.faces[:, 2]]
    acc = np.zeros_like(v)
    cr = np.cross(b - a, c - a)
    for k in range(3):
        np.add.at(acc, m.faces[:, k], cr)
    acc /= np.linalg.norm(acc, axis=1)[:, None]
    assert np.abs(acc - m.normals).max() < 1e-4


def test_taubin_keeps_volume_laplacian_shrinks(sphere_mesh):
    snap = snapshot(sphere_mesh)
    v0 = sphere_mesh.check()["volume"]
    assert v0 == pytest.approx(4 / 3 * np.pi * 0.75 ** 3, rel=0.02)
    taubin = sphere_mesh.smooth(iterations=50)
    lap = sphere_mesh.smooth(method="laplacian", iterations=50)
    vt, vl = taubin.check()["volume"], lap.check()["volume"]
    assert abs(vt - v0) / v0 < 0.01
    assert (v0 - vl) / v0 > 0.05  # clearly more: a uniform Laplacian shrinks a sphere
    assert abs(vl - v0) > 5 * abs(vt - v0)
    for m in (taubin, lap):
        assert np.array_equal(m.faces, sphere_mesh.faces)  # only positions move
        assert not np.array_equal(m.vertices, sphere_mesh.vertices)
        assert m.check()["volume"] == pytest.approx(signed_volume(m.vertices, m.faces), rel=1e-6)
        assert_normals_recomputed(m)
    assert_unchanged(sphere_mesh, snap)


def test_smooth_max_move_bounds_every_vertex(sphere_mesh):
    free = sphere_mesh.smooth(method="laplacian", iterations=30)
    moved = np.linalg.norm(free.vertices - sphere_mesh.vertices, axis=1).max()
    bound = 0.25 * moved
    m = sphere_mesh.smooth(method="laplacian", iterations=30, max_move=bound)
    d = np.linalg.norm(m.vertices.astype(np.float64) - sphere_mesh.vertices, axis=1)
    assert d.max() <= bound * (1 + 1e-5)
    assert d.max() > 0.9 * bound


def test_smooth_defaults_are_the_libraries(sphere_mesh):
    # The C defaults: Taubin, 10 iterations, lambda 0.5, mu -0.53.
    assert_same(sphere_mesh.smooth(),
                sphere_mesh.smooth("taubin", iterations=10, lam=0.5, mu=-0.53))
    assert not np.array_equal(sphere_mesh.smooth(lam=0.4).vertices,
                              sphere_mesh.smooth().vertices)


@pytest.mark.parametrize("field", ["sphere_mesh", "torus_mesh"])
def test_decimate_keeps_topology_and_reaches_target(field, request):
    m = request.getfixturevalue(field)
    snap = snapshot(m)
    r0 = m.check()
    assert r0["closed"] and r0["nonmanifold_edges"] == 0 and r0["nonmanifold_vertices"] == 0
    d = m.decimate(0.1)
    r = d.check()
    target = int(np.ceil(0.1 * len(m.faces)))
    assert target <= len(d.faces) <= 1.05 * target
    assert r["closed"] and r["oriented"]
    assert r["nonmanifold_edges"] == 0 and r["nonmanifold_vertices"] == 0
    assert r["euler"] == r0["euler"] and r["genus"] == r0["genus"]
    assert r["genus"] == (0 if field == "sphere_mesh" else 1)
    assert r["unreferenced_vertices"] == 0 and r["degenerate_triangles"] == 0
    assert r["volume"] == pytest.approx(r0["volume"], rel=0.03)
    assert_normals_recomputed(d)
    assert_unchanged(m, snap)


def test_decimate_other_targets(sphere_mesh):
    d = sphere_mesh.decimate(triangles=500)
    assert 500 <= len(d.faces) <= 525
    # The first target reached stops: the larger triangle count wins.
    both = sphere_mesh.decimate(0.1, triangles=2000)
    assert 2000 <= len(both.faces) < 0.2 * len(sphere_mesh.faces)
    # max_error only: a tight bound keeps more triangles than a loose one.
    tight = sphere_mesh.decimate(max_error=1e-4)
    loose = sphere_mesh.decimate(max_error=1e-2)
    assert len(loose.faces) < len(tight.faces) <= len(sphere_mesh.faces)
    assert loose.check()["closed"]


def test_decimate_boundary(sphere_mesh):
    """An open mesh (the sphere cut by the box): boundary edges kept by
    default, collapsed along the boundary with boundary=True, never closing
    or splitting a boundary loop (same Euler characteristic and loops)."""
    vol = sphere(48)[:, :, :30]  # x is the last axis: cut at x = 29
    m = isosurf.extract(vol, 0.0, spacing=(2 / 47,) * 3, origin=(-1, -1, -1))
    r0 = m.check()
    assert r0["boundary_edges"] > 0
    kept = m.decimate(0.1)
    freed = m.decimate(0.1, boundary=True)
    rk, rf = kept.check(), freed.check()
    assert rk["boundary_edges"] == r0["boundary_edges"]
    assert 0 < rf["boundary_edges"] < r0["boundary_edges"]
    for r in (rk, rf):
        assert r["euler"] == r0["euler"] and r["components"] == r0["components"]
        assert r["nonmanifold_edges"] == 0 and r["nonmanifold_vertices"] == 0
    # Both reach the target (the first count at or under ceil(0.1 n)): an
    # interior collapse removes two triangles, a boundary collapse one, so
    # either may end one under the other.
    target = math.ceil(0.1 * len(m.faces))  # as isosurf_mesh_decimate rounds
    assert len(kept.faces) <= target and len(freed.faces) <= target
    assert len(freed.faces) >= target - 1 and len(kept.faces) >= target - 1
    # The outline is kept approximately (heavily weighted planes): the
    # boundary stays within 1% of a voxel of the cut plane x = -1 + 29 h.
    h = 2 / 47
    e = boundary_vertices(freed)
    assert np.abs(freed.vertices[e, 0] - (-1 + 29 * h)).max() < 0.01 * h
    assert np.abs(kept.vertices[boundary_vertices(kept), 0] - (-1 + 29 * h)).max() < 1e-6


def boundary_vertices(m):
    """Vertices on edges used by one triangle."""
    f = m.faces.astype(np.int64)
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(edges, axis=0, return_counts=True)
    return np.unique(uniq[count == 1])


def test_results_are_the_same_for_every_thread_count(sphere_mesh, torus_mesh):
    for m in (sphere_mesh, torus_mesh):
        assert_same(m.smooth(iterations=20, threads=1), m.smooth(iterations=20, threads=2))
        assert_same(m.smooth("laplacian", iterations=5, max_move=0.01, threads=1),
                    m.smooth("laplacian", iterations=5, max_move=0.01, threads=2))
        assert_same(m.decimate(0.2, threads=1), m.decimate(0.2, threads=2))
        assert m.self_intersections(threads=1)[0] == m.self_intersections(threads=2)[0]


@pytest.mark.parametrize("call, message", [
    (lambda m: m.smooth(lam=1.5), "smooth: lambda 1.5 is not in (0, 1]"),
    (lambda m: m.smooth(lam=0), "smooth: lambda 0 is not in (0, 1]"),
    (lambda m: m.smooth(mu=-0.4), "smooth: mu -0.4 is not in [-1, -lambda) = [-1, -0.5)"),
    (lambda m: m.smooth(mu=-1.5), "smooth: mu -1.5 is not in [-1, -lambda) = [-1, -0.5)"),
    (lambda m: m.smooth(max_move=-1), "smooth: max_displacement -1 is not a finite distance >= 0"),
    (lambda m: m.smooth(max_move=float("inf")),
     "smooth: max_displacement inf is not a finite distance >= 0"),
    (lambda m: m.smooth(max_move=0), "smooth: max_move must be a distance > 0, or None"),
    (lambda m: m.smooth(iterations=0), "smooth: iterations 0 is not >= 1"),
    (lambda m: m.smooth(method="gauss"),
     "smooth: method must be 'taubin' or 'laplacian'; got 'gauss'"),
    (lambda m: m.smooth(threads=-1), "threads must be in 0..1024 (0: all cores), got -1"),
    (lambda m: m.smooth(threads=65536), "threads must be in 0..1024 (0: all cores), got 65536"),
    (lambda m: m.self_intersections(threads=2**31 - 1),
     "threads must be in 0..1024 (0: all cores), got 2147483647"),
    (lambda m: m.decimate(), "decimate: no target (target_ratio, target_triangles or max_error)"),
    (lambda m: m.decimate(1.5), "decimate: target_ratio 1.5 is not in (0, 1]"),
    (lambda m: m.decimate(-0.1), "decimate: target_ratio -0.1 is not in (0, 1]"),
    (lambda m: m.decimate(0), "decimate: target_ratio 0 is not in (0, 1]"),
    (lambda m: m.decimate(0, triangles=10), "decimate: target_ratio 0 is not in (0, 1]"),
    (lambda m: m.decimate(max_error=-1), "decimate: max_error -1 is not a finite distance >= 0"),
    (lambda m: m.decimate(max_error=float("nan")),
     "decimate: max_error nan is not a finite distance >= 0"),
    (lambda m: m.decimate(triangles=0), "decimate: target_triangles 0 is not >= 1"),
    (lambda m: m.decimate(0.5, threads=-2), "threads must be in 0..1024 (0: all cores), got -2"),
    (lambda m: m.decimate(0.5, threads=65536),
     "threads must be in 0..1024 (0: all cores), got 65536"),
])
def test_bad_options_raise_with_the_librarys_message(sphere_mesh, call, message):
    snap = snapshot(sphere_mesh)
    with pytest.raises(ValueError) as e:
        call(sphere_mesh)
    assert str(e.value) == message
    assert_unchanged(sphere_mesh, snap)


def test_bad_index_raises_the_librarys_message():
    v = np.zeros((3, 3), np.float32)
    v[1, 0] = v[2, 1] = 1
    bad = isosurf.Mesh(v, np.array([[0, 1, 5]], np.uint32))
    msg = "mesh: triangle 0 has index 5 but there are 3 vertices"
    for call in (lambda: bad.smooth(), lambda: bad.decimate(0.5),
                 lambda: bad.self_intersections()):
        with pytest.raises(ValueError, match="^" + msg.replace("(", r"\(") + "$"):
            call()


def test_processing_accepts_plain_arrays_and_keeps_them():
    # A Mesh built from float64 vertices and int64 faces (not library buffers).
    m0 = isosurf.extract(sphere(24), 0.0)
    m = isosurf.Mesh(m0.vertices.astype(np.float64), m0.faces.astype(np.int64))
    v, f = m.vertices.copy(), m.faces.copy()
    s = m.smooth(iterations=3)
    assert s.vertices.dtype == np.float32 and s.faces.dtype == np.uint32
    assert_same(s, m0.smooth(iterations=3))
    assert np.array_equal(m.vertices, v) and np.array_equal(m.faces, f)
    assert m.normals is None and s.normals is not None


def test_self_intersections():
    a = isosurf.extract(sphere(32), 0.0)
    assert a.self_intersections()[0] == 0
    n, ex = a.self_intersections()
    assert ex.shape == (0, 2) and ex.dtype == np.uint32
    # Two copies of the sphere, the second shifted by a third of its
    # diameter: their surfaces cross along a circle.
    shift = 0.33 * (a.vertices[:, 0].max() - a.vertices[:, 0].min())
    v = np.vstack([a.vertices, a.vertices + np.float32([shift, 0, 0])])
    f = np.vstack([a.faces, a.faces + np.uint32(len(a.vertices))])
    both = isosurf.Mesh(v, f)
    count, ex = both.self_intersections()
    assert count > 20
    assert ex.shape == (8, 2)
    t = len(a.faces)
    assert (ex[:, 0] < ex[:, 1]).all()
    assert (ex[:, 0] < t).all() and (ex[:, 1] >= t).all()  # one from each copy
    assert [tuple(p) for p in ex] == sorted(tuple(p) for p in ex)
    assert both.self_intersections(threads=1)[0] == both.self_intersections(threads=2)[0]
    assert np.array_equal(both.self_intersections(threads=1)[1],
                          both.self_intersections(threads=2)[1])


def test_empty_mesh():
    e = isosurf.Mesh(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32))
    s = e.smooth()
    assert s.vertices.shape == (0, 3) and s.faces.shape == (0, 3)
    d = e.decimate(0.5)
    assert d.vertices.shape == (0, 3) and d.faces.shape == (0, 3)
    assert e.self_intersections()[0] == 0


@pytest.mark.parametrize("op", ["smooth", "decimate"])
def test_gil_is_released_while_processing(sphere_mesh, op):
    # As in test_extract: with a 5 s switch interval the counting thread only
    # runs when the main thread gives up the GIL, which the call must do.
    work = {"smooth": lambda: sphere_mesh.smooth(iterations=50, threads=1),
            "decimate": lambda: sphere_mesh.decimate(0.1, threads=1)}[op]
    assert releases_the_gil(work)
