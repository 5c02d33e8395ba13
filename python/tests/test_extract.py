"""isosurf.extract, Mesh, load_volume and load_mesh: conventions, zero-copy
views, dtypes, threads and the GIL, files."""

import math
import os
import subprocess
import threading

import numpy as np
import pytest

import isosurf
from helpers import (area, cli, parse_ply, releases_the_gil, signed_volume, smooth_random,
                     sphere, torus)

REPORT_KEYS = {"vertices", "unreferenced_vertices", "triangles", "edges", "boundary_edges",
               "nonmanifold_edges", "nonmanifold_vertices", "components",
               "degenerate_triangles", "oriented", "closed", "euler", "genus", "area", "volume",
               "bbox_min", "bbox_max"}


def same_mesh(a, b):
    assert np.array_equal(a.vertices, b.vertices)
    assert np.array_equal(a.faces, b.faces)
    if a.normals is None or b.normals is None:
        assert a.normals is None and b.normals is None
    else:
        assert np.array_equal(a.normals, b.normals)


def test_mesh_arrays_share_library_buffers():
    m = isosurf.extract(sphere(32), 0.0)
    for arr, dtype in ((m.vertices, np.float32), (m.faces, np.uint32), (m.normals, np.float32)):
        assert arr.dtype == dtype and arr.ndim == 2 and arr.shape[1] == 3
        assert arr.flags.c_contiguous
        assert type(arr.base).__name__ == "PyCapsule"  # owned by the library's mesh
    assert m.faces.max() < len(m.vertices)
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1, atol=1e-5)


def test_world_coordinates_and_axis_order():
    # volume[z, y, x]; vertices (x, y, z) = origin + index * spacing.
    n = 48
    centre = (0.3, -0.2, 0.1)
    f = sphere(n, r=0.5, centre=centre)
    spacing, origin = (0.5, 2.0, 1.5), (10.0, -4.0, 3.0)
    m = isosurf.extract(f, 0.0, spacing=spacing, origin=origin)
    index_centre = (np.array(centre) + 1) * (n - 1) / 2  # x, y, z in samples
    expect = np.array(origin) + index_centre * np.array(spacing)
    assert np.abs(m.vertices.mean(axis=0) - expect).max() < 0.05 * max(spacing)
    # An ellipsoid in world units: bbox half-widths r * (n-1)/2 * s.
    r = m.check()
    half = (np.array(r["bbox_max"]) - np.array(r["bbox_min"])) / 2
    assert np.allclose(half, 0.5 * (n - 1) / 2 * np.array(spacing), rtol=0.02)
    # marching_cubes is the same surface in skimage's index order.
    mc = isosurf.marching_cubes(f, 0.0, method="lewiner")
    m1 = isosurf.extract(f, 0.0)
    assert np.array_equal(mc[0], m1.vertices[:, ::-1])


def test_sphere_and_torus_topology_and_measures():
    n = 64
    h = 2 / (n - 1)
    for f, genus, exact_area in ((sphere(n), 0, 4 * math.pi * 0.75 ** 2),
                                 (torus(n), 1, 4 * math.pi ** 2 * 0.55 * 0.25)):
        for method in ("mc33", "mc", "mt"):
            m = isosurf.extract(f, 0.0, method=method, spacing=(h, h, h), origin=(-1, -1, -1))
            r = m.check()
            assert set(r) == REPORT_KEYS
            assert r["closed"] and r["oriented"] and r["nonmanifold_vertices"] == 0
            assert r["genus"] == genus and r["euler"] == 2 - 2 * genus
            assert r["degenerate_triangles"] == 0 and r["components"] == 1
            assert abs(r["area"] / exact_area - 1) < 0.01
            assert r["volume"] > 0
            assert r["area"] == pytest.approx(area(m.vertices, m.faces), rel=1e-9)
            assert r["volume"] == pytest.approx(signed_volume(m.vertices, m.faces), rel=1e-9)


def test_normals_point_outward():
    f = sphere(40)
    m = isosurf.extract(f, 0.0)
    radial = m.vertices - (40 - 1) / 2
    assert (np.einsum("ij,ij->i", m.normals, radial) > 0).all()
    assert isosurf.extract(f, 0.0, normals=False).normals is None


def test_invert_swaps_sides():
    f = sphere(40)
    inv = isosurf.extract(-f, 0.0, invert=True)
    plain = isosurf.extract(f, 0.0)
    assert len(inv.vertices) == len(plain.vertices) and len(inv.faces) == len(plain.faces)
    assert inv.check()["volume"] == pytest.approx(plain.check()["volume"], rel=1e-6)


# The same integer field, 0..100, in every supported dtype; level 50.5 is no
# sample value.
INT_FIELD = np.round((sphere(24) + 1) * 50).astype(np.int64)


@pytest.mark.parametrize("dtype", [np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32,
                                   np.float32, np.float64])
def test_every_dtype_gives_the_same_mesh(dtype):
    ref = isosurf.extract(INT_FIELD.astype(np.float64), 50.5)
    same_mesh(isosurf.extract(INT_FIELD.astype(dtype), 50.5), ref)


def test_bool_volume_is_read_as_uint8():
    b = sphere(24) > 0
    same_mesh(isosurf.extract(b, 0.5), isosurf.extract(b.astype(np.uint8), 0.5))


VIEWS = {
    "sliced": lambda a: a[3:-2, ::2, 1:],
    "flipped": lambda a: a[::-1, :, ::-1],
    "transposed": lambda a: a.transpose(2, 0, 1),
    "fortran": lambda a: np.asfortranarray(a),
    "every_third": lambda a: a[::3, ::-3, ::3],
}


@pytest.mark.parametrize("view", sorted(VIEWS))
@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.int16])
def test_strided_views_are_read_in_place(view, dtype):
    base = (smooth_random(40, seed=3, waves=4, freq=2.0) * 1000).astype(dtype)
    v = VIEWS[view](base)
    assert isosurf._as_view(v) is v  # nothing copied on the Python side
    assert np.shares_memory(v, base) or view == "fortran"
    level = 10 if dtype == np.int16 else 10.5
    same_mesh(isosurf.extract(v, level, method="mc"),
              isosurf.extract(np.ascontiguousarray(v), level, method="mc"))


def test_broadcast_arrays_are_copied_not_misread():
    # A zero stride cannot be passed to the library (all-zero strides mean
    # "contiguous" there); such arrays are copied first.
    row = sphere(16)[8, 8]
    b = np.broadcast_to(row, (16, 16, 16))
    m = isosurf.extract(b, 0.0)
    same_mesh(m, isosurf.extract(np.ascontiguousarray(b), 0.0))


@pytest.mark.parametrize("method", ["mc33", "mc", "sn", "mt"])
def test_output_is_the_same_for_every_thread_count(method):
    f = smooth_random(48, seed=5)
    ref = isosurf.extract(f, 0.0, method=method, threads=1)
    for t in (2, 3, 0):
        same_mesh(isosurf.extract(f, 0.0, method=method, threads=t), ref)


def test_gil_is_released_while_extracting():
    # With a long switch interval (5 s, far longer than one extraction), the
    # main thread keeps the GIL unless it gives it up. A second thread
    # counts while it can run; if extract held
    # the GIL, the counter could not move during the call.
    f = smooth_random(96, seed=2)
    assert releases_the_gil(lambda: isosurf.extract(f, 0.0, threads=1))


def test_concurrent_extractions_agree():
    f = smooth_random(48, seed=7)
    ref = isosurf.extract(f, 0.0, threads=1)
    out = [None] * 4

    def work(i):
        out[i] = isosurf.extract(f, 0.0, threads=1)

    ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for m in out:
        same_mesh(m, ref)


@pytest.mark.parametrize("ascii", [False, True])
def test_ply_round_trip(tmp_path, ascii):
    m = isosurf.extract(torus(40), 0.0, spacing=(0.1, 0.2, 0.3), origin=(1, 2, 3))
    path = tmp_path / "torus.ply"
    m.save(path, ascii=ascii)
    back = isosurf.load_mesh(path)  # the project's reader
    same_mesh(back, m)
    v, f, n = parse_ply(path)  # an independent reader
    assert np.array_equal(v.astype(np.float32), m.vertices)
    assert np.array_equal(f, m.faces.astype(np.int64))
    assert np.array_equal(n.astype(np.float32), m.normals)


def test_obj_and_stl_round_trip(tmp_path):
    m = isosurf.extract(sphere(24), 0.0, normals=False)
    m.save(tmp_path / "s.obj")
    same_mesh(isosurf.load_mesh(tmp_path / "s.obj"), m)
    m.save(tmp_path / "s.stl")
    s = isosurf.load_mesh(tmp_path / "s.stl")  # a soup, welded again by position
    assert s.check()["closed"] and len(s.vertices) == len(m.vertices)
    assert s.check()["area"] == pytest.approx(m.check()["area"], rel=1e-6)


def test_mesh_from_user_arrays():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int64)
    r = isosurf.Mesh(v, f).check()
    assert r["closed"] and r["euler"] == 2 and r["volume"] == pytest.approx(1 / 6)
    with pytest.raises(ValueError, match="triangle 0 has index 9 but there are 4 vertices"):
        isosurf.Mesh(v, np.array([[0, 1, 9]])).check()
    with pytest.raises(ValueError, match="face indices"):
        isosurf.Mesh(v, np.array([[0, 1, -1]])).check()


def test_save_errors_leave_no_file(tmp_path):
    m = isosurf.extract(sphere(16), 0.0)
    with pytest.raises(ValueError) as e:
        m.save(tmp_path / "mesh.xyz")
    assert "mesh.xyz" in str(e.value)
    with pytest.raises(OSError) as e:
        m.save(tmp_path / "missing" / "mesh.ply")
    assert "missing" in str(e.value)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("order", ["C", "F"])
def test_load_npy(tmp_path, order):
    a = np.asarray(smooth_random(12, seed=4)[:, :7, :5], order=order)
    np.save(tmp_path / "v.npy", a)
    vol = isosurf.load_volume(tmp_path / "v.npy")
    # The library's reading of .npy (the CLI's too): memory order decides, x
    # is the fastest axis. So a Fortran-order file comes back transposed
    # relative to np.load, as the [z, y, x] array the CLI would extract from.
    expect = a if order == "C" else a.T
    assert vol.data.shape == expect.shape and vol.data.dtype == a.dtype
    assert vol.data.flags.c_contiguous and np.array_equal(vol.data, expect)
    assert type(vol.data.base).__name__ == "PyCapsule"
    assert vol.spacing == (1, 1, 1) and vol.origin == (0, 0, 0)


def test_load_raw(tmp_path):
    a = INT_FIELD[:, :20, :10].astype(">i2")  # big endian on disk
    (tmp_path / "v.raw").write_bytes(a.tobytes())
    vol = isosurf.load_volume(tmp_path / "v.raw", dims=(10, 20, 24), dtype="int16",
                              big_endian=True)
    assert vol.data.dtype == np.int16 and np.array_equal(vol.data, a.astype(np.int16))


def test_extract_of_a_file_matches_the_cli(tmp_path):
    # The CLI and the module read the same NRRD (spacing 2/31, origin -1) and
    # write the same mesh.
    exe = cli()
    subprocess.run([exe, "field", "torus:32", "-o", str(tmp_path / "t.nrrd")], check=True)
    subprocess.run([exe, "extract", str(tmp_path / "t.nrrd"), "-l", "0", "-o",
                    str(tmp_path / "cli.ply"), "--quiet"], check=True)
    vol = isosurf.load_volume(tmp_path / "t.nrrd")
    assert vol.data.shape == (32, 32, 32) and vol.data.dtype == np.float32
    assert vol.spacing == pytest.approx((2 / 31,) * 3) and vol.origin == (-1, -1, -1)
    m = isosurf.extract(vol, 0.0)
    same_mesh(m, isosurf.load_mesh(tmp_path / "cli.ply"))
    assert m.check()["genus"] == 1


def test_load_errors_name_the_file(tmp_path):
    with pytest.raises(OSError) as e:
        isosurf.load_volume(tmp_path / "nope.npy")
    assert "nope.npy" in str(e.value)
    (tmp_path / "bad.npy").write_bytes(b"\x93NUMPY\x01\x00garbage")
    with pytest.raises(ValueError) as e:
        isosurf.load_volume(tmp_path / "bad.npy")
    assert "bad.npy" in str(e.value)
    with pytest.raises(OSError) as e:
        isosurf.load_mesh(tmp_path / "nope.ply")
    assert "nope.ply" in str(e.value)


def test_argument_errors():
    f = sphere(8)
    with pytest.raises(ValueError, match="level"):
        isosurf.extract(f, float("nan"))
    with pytest.raises(TypeError, match="int64"):
        isosurf.extract(f.astype(np.int64), 0)
    with pytest.raises(TypeError, match="byte-swapped"):
        isosurf.extract(f.astype(">f4"), 0)
    with pytest.raises(ValueError, match="method"):
        isosurf.extract(f, 0.0, method="dc")
    with pytest.raises(ValueError, match="spacing"):
        isosurf.extract(f, 0.0, spacing=(1, -1, 1))
    with pytest.raises(ValueError, match="3-D"):
        isosurf.extract(f[0], 0.0)
    with pytest.raises(ValueError, match="threads"):
        isosurf.extract(f, 0.0, threads=-1)
    with pytest.raises(ValueError, match=r"^threads must be in 0\.\.1024 \(0: all cores\), got 65536$"):
        isosurf.extract(f, 0.0, threads=65536)


@pytest.mark.parametrize("geometry, message", [
    (dict(spacing=(1e300, 1, 1)), "spacing[0] = 1e+300 puts world coordinates at"),
    (dict(origin=(0, -1e38, 0)), "origin[1] = -1e+38 puts world coordinates at 1e+38, beyond 1e+30"),
    (dict(spacing=(1, 1, 1e-45)), "spacing[2] = 1e-45 is below 1e-18"),
    (dict(origin=(1e7, 0, 0)), "spacing[0] = 1 is too fine for coordinates as large as"),
])
def test_geometry_float32_cannot_hold_is_refused(geometry, message):
    # Infinite or collapsed vertices are never written: the call refuses.
    f = np.random.default_rng(3).random((6, 6, 6)).astype(np.float32)
    with pytest.raises(ValueError) as e:
        isosurf.extract(f, 0.5, **geometry)
    assert message in str(e.value)


def test_empty_result():
    m = isosurf.extract(np.zeros((4, 4, 4), np.float32), 1.0)
    assert m.vertices.shape == (0, 3) and m.faces.shape == (0, 3)
    assert m.check()["triangles"] == 0


def test_volume_index_gives_the_same_mesh_at_every_level():
    vol = sphere(70)
    vol[:20, :12, :12] = 0.5  # whole blocks inside at lower levels
    index = isosurf.VolumeIndex(vol)
    assert index.min == pytest.approx(float(vol.min())) and index.max == float(vol.max())
    assert index.nbytes > 0
    for level in (-0.5, 0.0, 0.25, 0.5, 2.0):
        for method in ("mc", "mc33", "sn", "mt"):
            same_mesh(isosurf.extract(vol, level, method=method),
                      isosurf.extract(vol, level, method=method, index=index))
    # a strided view keeps its own index
    view = vol[::-1, ::2, :]
    same_mesh(isosurf.extract(view, 0.1), isosurf.extract(view, 0.1, index=isosurf.VolumeIndex(view)))


def test_volume_index_of_another_array_is_refused():
    a, b = sphere(24), sphere(24)
    index = isosurf.VolumeIndex(a)
    with pytest.raises(ValueError, match="the volume index was built for another view"):
        isosurf.extract(b, 0.0, index=index)
    with pytest.raises(TypeError, match="index must be a VolumeIndex"):
        isosurf.extract(a, 0.0, index="no")


def test_extractor_gives_extracts_mesh_at_every_level():
    vol = sphere(70)
    vol[:20, :12, :12] = 0.5
    ex = isosurf.Extractor(vol, threads=2)
    assert ex.min == pytest.approx(float(vol.min())) and ex.max == float(vol.max())
    for level in (0.25, -0.5, 2.0, 0.0, 0.25):
        for method in ("mc", "mc33", "sn", "mt"):
            same_mesh(isosurf.extract(vol, level, method=method),
                      ex.extract(level, method=method))
    # a Volume's geometry, value scale and orientation are the extractor's
    v = isosurf.Volume(vol, spacing=(0.5, 1.0, 2.0), origin=(1.0, -2.0, 3.0), value_scale=2.0)
    exv = isosurf.Extractor(v)
    same_mesh(isosurf.extract(v, 0.3, normals=False), exv.extract(0.3, normals=False))
    with pytest.raises(ValueError, match="made for another volume"):
        isosurf.extract(sphere(70), 0.1, index=ex)
    with pytest.raises(ValueError, match="level is NaN"):
        ex.extract(float("nan"))


def test_cap_closes_the_gyroid():
    n = 40
    z, y, x = np.meshgrid(*(np.linspace(-1, 1, n),) * 3, indexing="ij")
    w = 2 * math.pi
    g = (np.sin(w * x) * np.cos(w * y) + np.sin(w * y) * np.cos(w * z) +
         np.sin(w * z) * np.cos(w * x)).astype(np.float32)
    spacing = (2 / (n - 1),) * 3
    open_mesh = isosurf.extract(g, 0.0, method="mc", spacing=spacing)
    capped = isosurf.extract(g, 0.0, method="mc", spacing=spacing, cap=True)
    assert not open_mesh.check()["closed"]
    report = capped.check()
    assert report["closed"] and report["oriented"] and report["nonmanifold_vertices"] == 0
    assert abs(report["volume"] - 4.0) < 0.04  # half of the [-1, 1]^3 box
    with pytest.raises(ValueError, match="capping works with mc and mc33, not sn"):
        isosurf.extract(g, 0.0, method="sn", cap=True)


def test_unaligned_arrays_are_read_like_aligned_ones():
    # np.frombuffer at an odd offset gives an unaligned view (skimage accepts
    # it); the result is the aligned array's mesh.
    f = np.random.default_rng(7).random((9, 10, 11)).astype(np.float32)
    raw = bytearray(f.nbytes + 1)
    odd = np.frombuffer(raw, dtype=np.float32, count=f.size, offset=1).reshape(f.shape)
    odd[...] = f
    assert not odd.flags.aligned
    for method in ("mc33", "mc", "sn", "mt"):
        a, b = isosurf.extract(f, 0.5, method=method), isosurf.extract(odd, 0.5, method=method)
        assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
    sk = isosurf.marching_cubes(odd, 0.5)
    assert np.array_equal(sk[1], isosurf.marching_cubes(f, 0.5)[1])


def test_mesh_with_float_faces_is_refused():
    v = np.zeros((3, 3), np.float32)
    with pytest.raises(TypeError, match="^mesh: faces must be integers, got float64$"):
        isosurf.Mesh(v, np.array([[0, 1, 2.5]]))
    m = isosurf.Mesh(v, np.array([[0, 1, 2]]))
    m.faces = np.array([[0.0, 1.0, 2.0]], np.float32)
    with pytest.raises(TypeError, match="float32"):
        m.check()


def test_cubic_interp_moves_only_vertices():
    """interp='cubic' (issue 31): the same faces, vertices closer to the sphere."""
    n = 24
    v = sphere(n).astype(np.float64)
    h = 2.0 / (n - 1)
    kw = dict(spacing=(h, h, h), origin=(-1.0, -1.0, -1.0))
    for method in ("mc33", "mc", "mt"):
        lin = isosurf.extract(v, 0.0, method=method, **kw)
        cub = isosurf.extract(v, 0.0, method=method, interp="cubic", **kw)
        assert np.array_equal(lin.faces, cub.faces)
        assert not np.array_equal(lin.vertices, cub.vertices)
        err_lin = np.abs(np.linalg.norm(lin.vertices, axis=1) - 0.75).max()
        err_cub = np.abs(np.linalg.norm(cub.vertices, axis=1) - 0.75).max()
        assert err_cub * 4 < err_lin
        assert np.allclose(np.linalg.norm(cub.normals, axis=1), 1, atol=1e-5)
    same_mesh(isosurf.extract(v, 0.0, **kw), isosurf.extract(v, 0.0, interp="linear", **kw))
    with pytest.raises(ValueError, match="interp"):
        isosurf.extract(v, 0.0, interp="quintic")


def test_namespace_holds_only_the_api():
    # numpy and os are imported privately: no `isosurf.np` beside the API.
    public = {n for n in dir(isosurf) if not n.startswith("_")}
    assert "np" not in public and "os" not in public
    assert {n for n in isosurf.__all__ if not n.startswith("_")} <= public
