"""isosurf.marching_cubes against Debian's scikit-image 0.19 on the same arrays."""

import numpy as np
import pytest
from skimage import measure

import isosurf
from helpers import (area, as_set, match_vertices, rotate_min_first, signed_volume, smooth_random,
                     sphere, torus)

# The random field is finer than the others: where a quad or hexagon of edge
# vertices is not planar, the two libraries may split it along different
# diagonals (both tables give the same vertices and the same polygons, see
# test_case_table_matches_skimage_classic), which changes the area by O(h^2).
# At 64^3 this field's areas differ by 9e-5, at 96^3 by 3e-5.
FIELDS = {
    "sphere": lambda: sphere(64),
    "torus": lambda: torus(64),
    "random": lambda: smooth_random(96),
}


@pytest.fixture(scope="module", params=sorted(FIELDS))
def field(request):
    f = FIELDS[request.param]()
    # Samples exactly at the level are inside for isosurf, outside for
    # skimage; these fields have none, so both see the same cells.
    assert not (f == 0).any()
    return request.param, f


def cells_with_ambiguous_face(inside):
    """Cells with a face whose diagonal corners are inside and the other two
    outside (either way round)."""
    count = np.zeros(tuple(n - 1 for n in inside.shape), dtype=bool)
    for axis in range(3):
        for side in (0, 1):
            face = np.take(inside, range(side, inside.shape[axis] - 1 + side), axis=axis)
            other = [a for a in range(3) if a != axis]

            def corner(du, dv):
                sl = [slice(None)] * 3
                sl[other[0]] = slice(du, face.shape[other[0]] - 1 + du)
                sl[other[1]] = slice(dv, face.shape[other[1]] - 1 + dv)
                return face[tuple(sl)]

            a, b, c, d = corner(0, 0), corner(1, 1), corner(1, 0), corner(0, 1)
            count |= (a == b) & (c == d) & (a != c)
    return count


def compare(sk, iso, shape):
    """Asserts what holds between a skimage and an isosurf result of the same
    array and level: the same crossed edges (vertex counts), the same vertex
    positions up to the library's 1/1024 edge margin, identical values,
    the same face count, the same winding and area within 1e-4."""
    vs, fs, ns, vals = sk
    vi, fi, ni, vali = iso
    assert vi.shape == vs.shape and fi.shape == fs.shape
    m = match_vertices(vs, vi, shape)
    # isosurf keeps vertices 1/1024 of an edge away from samples.
    assert np.abs(vs[m] - vi).max() <= 1.0 / 1024 + 1e-5
    # values: the largest corner range of the cells around each vertex.
    assert np.array_equal(vals[m], vali)
    # Normals: both point to lower values; isosurf's are gradient normals,
    # skimage's per-cell differences, so they agree closely but not exactly.
    dots = np.einsum("ij,ij->i", ns[m], ni)
    assert (dots > 0).all() and (dots > 0.9).mean() > 0.999
    # Orientation: every triangle both meshes have (as a vertex set) winds the
    # same way in both, and the signed volumes agree in sign.
    fi_in_s = m[fi]
    common_unordered = as_set(np.sort(fs, axis=1)) & as_set(np.sort(fi_in_s, axis=1))
    common_ordered = as_set(rotate_min_first(fs)) & as_set(rotate_min_first(fi_in_s))
    assert len(common_unordered) > len(fs) // 3
    assert len(common_ordered) == len(common_unordered)
    s_sk, s_iso = signed_volume(vs, fs), signed_volume(vi, fi)
    assert np.sign(s_sk) == np.sign(s_iso) != 0
    a_sk, a_iso = area(vs, fs), area(vi, fi)
    assert abs(a_iso / a_sk - 1) < 1e-4


def test_lorensen_matches_skimage(field):
    name, f = field
    sk = measure.marching_cubes(f, 0.0, method="lorensen")
    iso = isosurf.marching_cubes(f, 0.0, method="lorensen")
    compare(sk, iso, f.shape)
    if name == "random":
        # The comparison covered ambiguous cells.
        assert cells_with_ambiguous_face(f >= 0).sum() > 20


def test_lewiner_matches_skimage(field):
    # mc33 and Lewiner's MC33 agree on these fields: same edges, faces and
    # winding. (They need not agree everywhere: mc33 follows the trilinear
    # interpolant in every cell and adds interior vertices where a piece
    # needs them.)
    name, f = field
    sk = measure.marching_cubes(f, 0.0, method="lewiner")
    iso = isosurf.marching_cubes(f, 0.0, method="lewiner")
    compare(sk, iso, f.shape)


def cube_case(case):
    v = np.empty((2, 2, 2), dtype=np.float32)
    for bit in range(8):
        v[bit >> 2, (bit >> 1) & 1, bit & 1] = 1.0 if (case >> bit) & 1 else -1.0
    return v


def components(faces, nverts):
    parent = list(range(nverts))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b, c in faces.tolist():
        parent[find(a)] = find(b)
        parent[find(b)] = find(c)
    return len({find(a) for a in range(nverts)})


def directed_boundary(faces):
    edges = as_set(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]))
    return {e for e in edges if (e[1], e[0]) not in edges}


def test_case_table_matches_skimage_classic():
    # All 256 corner sign patterns of one cell, ambiguous ones included: the
    # library's face-rule table and skimage's classic table give the same
    # vertices, the same number of triangles, the same pieces and the
    # same polygon outlines, wound the same way. This is
    # why the face counts match on every field, not only on smooth ones.
    for case in range(1, 255):
        v = cube_case(case)
        vs, fs, _, _ = measure.marching_cubes(v, 0.0, method="lorensen")
        vi, fi, _, _ = isosurf.marching_cubes(v, 0.0, method="lorensen")
        assert len(vi) == len(vs) and len(fi) == len(fs), case
        assert components(fi, len(vi)) == components(fs, len(vs)), case
        # The directed boundary of a cell's patch is its polygons' outline on
        # the cube faces: the same polygons, wound the same way, whatever
        # diagonals split them.
        m = match_vertices(vs, vi, (2, 2, 2))
        assert directed_boundary(m[fi]) == directed_boundary(fs), case


@pytest.mark.parametrize("allow_degenerate", [True, False])
@pytest.mark.parametrize("spacing", [(1, 1, 1), (0.5, 1.0, 2.0)])
@pytest.mark.parametrize("step_size", [1, 2])
def test_dtypes_shapes_and_scaling_match(allow_degenerate, spacing, step_size):
    f = sphere(40, centre=(0.1, -0.05, 0.02))
    kw = dict(spacing=spacing, step_size=step_size, allow_degenerate=allow_degenerate,
              method="lorensen")
    sk = measure.marching_cubes(f, 0.0, **kw)
    iso = isosurf.marching_cubes(f, 0.0, **kw)
    for a, b in zip(sk, iso):
        assert a.dtype == b.dtype and a.shape == b.shape
    # Vertices in index order (axis 0 first), scaled by step and spacing.
    unit = np.asarray(spacing) * step_size
    shape = [len(range(0, n, step_size)) for n in f.shape]
    m = match_vertices(sk[0] / unit, iso[0] / unit, shape)
    assert np.abs(sk[0][m] - iso[0]).max() <= unit.max() / 1024 + 1e-5
    assert np.array_equal(sk[3][m], iso[3])
    assert abs(area(iso[0], iso[1]) / area(sk[0], sk[1]) - 1) < 1e-4


def test_axis_order_is_skimage_index_order():
    # An off-centre sphere: the vertex mean is its centre in (axis 0, 1, 2)
    # = (z, y, x) order, for both.
    f = sphere(48, r=0.5, centre=(0.3, -0.2, 0.1))  # x, y, z
    centre_index = (np.array([0.1, -0.2, 0.3]) + 1) * 47 / 2  # z, y, x
    for mc in (measure.marching_cubes, isosurf.marching_cubes):
        v = mc(f, 0.0)[0]
        assert np.abs(v.mean(axis=0) - centre_index).max() < 0.05


def test_default_level_and_integer_volume():
    # uint8 0..255: the default level (min + max) / 2 = 127.5 is no sample
    # value, so both libraries see the same cells.
    f = sphere(40)
    u8 = np.round((f - f.min()) / (f.max() - f.min()) * 255).astype(np.uint8)
    sk = measure.marching_cubes(u8, method="lorensen")
    iso = isosurf.marching_cubes(u8, method="lorensen")
    assert len(sk[0]) == len(iso[0]) and len(sk[1]) == len(iso[1])
    assert abs(area(*iso[:2]) / area(*sk[:2]) - 1) < 1e-4


def test_ascent_reverses_winding():
    f = torus(40)
    for method in ("lorensen", "lewiner"):
        d = isosurf.marching_cubes(f, 0.0, method=method)
        a = isosurf.marching_cubes(f, 0.0, method=method, gradient_direction="ascent")
        ska = measure.marching_cubes(f, 0.0, method=method, gradient_direction="ascent")
        assert np.array_equal(a[1], d[1][:, ::-1])
        assert np.sign(signed_volume(a[0], a[1])) == np.sign(signed_volume(ska[0], ska[1])) > 0
        assert np.array_equal(a[2], d[2])  # skimage leaves normals alone too


@pytest.mark.parametrize("step_size", [1, 2])
def test_mask_matches_skimage(step_size):
    f = sphere(40)
    assert not (f == 0).any()
    mask = np.zeros(f.shape, dtype=bool)
    mask[:, :, 20:] = True  # the half x >= 20 (x is axis 2)
    mask[5:12] = False
    kw = dict(method="lorensen", mask=mask, step_size=step_size)
    sk = measure.marching_cubes(f, 0.0, **kw)
    iso = isosurf.marching_cubes(f, 0.0, **kw)
    full = isosurf.marching_cubes(f, 0.0, method="lorensen", step_size=step_size)
    assert len(iso[1]) < len(full[1])
    shape = [len(range(0, n, step_size)) for n in f.shape]
    m = match_vertices(sk[0] / step_size, iso[0] / step_size, shape)
    assert len(sk[1]) == len(iso[1])
    assert np.array_equal(sk[3][m], iso[3])
    assert abs(area(*iso[:2]) / area(*sk[:2]) - 1) < 1e-4


def error_of(fn, *args, **kw):
    with pytest.raises(Exception) as e:
        fn(*args, **kw)
    return type(e.value), str(e.value)


@pytest.mark.parametrize("args,kw", [
    ((np.zeros((4, 4), np.float32), 0.0), {}),
    ((np.zeros((1, 4, 4), np.float32), 0.0), {}),
    ((sphere(8), 5.0), {}),
    ((sphere(8), 0.0), {"spacing": (1, 1)}),
    ((sphere(8), 0.0), {"step_size": 0}),
    ((sphere(8), 0.0), {"mask": np.ones((8, 8, 7), bool)}),
    ((sphere(8), 0.0), {"gradient_direction": "up"}),
    ((np.where(sphere(8) > 0, 1.0, 0.0).astype(np.float32) * 0, 0.0), {}),
])
def test_errors_match_skimage(args, kw):
    assert error_of(isosurf.marching_cubes, *args, **kw) == \
        error_of(measure.marching_cubes, *args, **kw)


def test_unknown_method():
    with pytest.raises(ValueError, match="method should be one of"):
        isosurf.marching_cubes(sphere(8), 0.0, method="_lorensen")


def test_same_output_for_every_thread_count():
    # Above 65536 triangles the values pass runs in parallel chunks.
    f = smooth_random(96)
    mask = np.ones(f.shape, dtype=bool)
    mask[::7] = False
    for method in ("lorensen", "lewiner"):
        for m in (None, mask):
            ref = isosurf.marching_cubes(f, 0.0, method=method, mask=m, threads=1)
            assert len(ref[1]) > 65536
            for t in (2, 3, 0):
                out = isosurf.marching_cubes(f, 0.0, method=method, mask=m, threads=t)
                for a, b in zip(ref, out):
                    assert np.array_equal(a, b)
