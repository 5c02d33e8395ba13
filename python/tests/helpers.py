"""Shared test helpers: fields made with numpy, mesh measures, vertex matching,
a small independent PLY parser, the CLI's path and a GIL-release probe."""

import os
import struct
import sys
import threading
import time

import numpy as np
import pytest


def grid(n):
    """Coordinates of an n^3 grid over [-1, 1]^3, indexed [z, y, x]."""
    return np.mgrid[-1:1:n * 1j, -1:1:n * 1j, -1:1:n * 1j]


def sphere(n, r=0.75, centre=(0.0, 0.0, 0.0)):
    """r - |p - centre|, object = high values; centre as (x, y, z)."""
    z, y, x = grid(n)
    cx, cy, cz = centre
    return (r - np.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2)).astype(np.float32)


def torus(n, big=0.55, small=0.25):
    z, y, x = grid(n)
    return (small - np.sqrt((np.sqrt(x ** 2 + y ** 2) - big) ** 2 + z ** 2)).astype(np.float32)


def smooth_random(n, seed=1, waves=8, freq=4.0):
    """A sum of random plane waves: smooth, many components, open at the border,
    saddles everywhere (so ambiguous cells occur)."""
    z, y, x = grid(n)
    rng = np.random.default_rng(seed)
    f = np.zeros_like(x)
    for _ in range(waves):
        k = rng.normal(size=3) * freq
        f += np.sin(k[0] * x + k[1] * y + k[2] * z + rng.uniform(0, 2 * np.pi))
    return f.astype(np.float32)


def corners(v, f):
    v = np.asarray(v, dtype=np.float64)
    return v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]


def area(v, f):
    a, b, c = corners(v, f)
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()


def signed_volume(v, f):
    """Divergence theorem; positive when triangles wind counter-clockwise seen
    from outside in a right-handed frame."""
    a, b, c = corners(v, f)
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def edge_keys(v, shape):
    """One integer per vertex naming the grid edge it lies on, for vertices in
    index units (any axis order, `shape` in the same order): both marching
    cubes put exactly one vertex on each crossed edge, at a fractional
    position along one axis and integer positions along the others."""
    v = np.asarray(v, dtype=np.float64)
    r = np.rint(v)
    # Grid coordinates are exact in float32 in both libraries.
    on_grid = v == r
    assert (on_grid.sum(axis=1) == 2).all(), "a vertex is not on a grid edge"
    axis = np.argmin(on_grid, axis=1)
    low = np.where(on_grid, r, np.floor(v)).astype(np.int64)
    s = np.asarray(shape, dtype=np.int64)
    return ((low[:, 0] * s[1] + low[:, 1]) * s[2] + low[:, 2]) * 3 + axis


def match_vertices(va, vb, shape):
    """Index array m with vb[i] on the same grid edge as va[m[i]]; asserts that
    both meshes have exactly the same set of edges."""
    ka, kb = edge_keys(va, shape), edge_keys(vb, shape)
    assert len(np.unique(ka)) == len(ka) and len(np.unique(kb)) == len(kb)
    oa, ob = np.argsort(ka), np.argsort(kb)
    assert np.array_equal(ka[oa], kb[ob]), "the meshes cross different grid edges"
    m = np.empty(len(kb), dtype=np.int64)
    m[ob] = oa
    return m


def rotate_min_first(f):
    """Each triangle rotated (winding kept) so that its smallest index is first."""
    f = np.asarray(f, dtype=np.int64)
    r = np.argmin(f, axis=1)
    idx = (r[:, None] + np.arange(3)[None, :]) % 3
    return np.take_along_axis(f, idx, axis=1)


def as_set(rows):
    return set(map(tuple, np.asarray(rows).tolist()))


def parse_ply(path):
    """A small PLY reader written for the test, independent of the library:
    ascii and binary_little_endian; vertex x y z [nx ny nz] as floats, face
    vertex_indices as a list. Returns (vertices, faces, normals or None)."""
    with open(path, "rb") as fh:
        data = fh.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[0] == "ply"
    fmt = header[1].split()[1]
    elements, current = [], None
    for line in header[2:]:
        w = line.split()
        if w[0] == "element":
            current = {"name": w[1], "count": int(w[2]), "props": []}
            elements.append(current)
        elif w[0] == "property":
            current["props"].append(w[1:])
    codes = {"char": "b", "uchar": "B", "int8": "b", "uint8": "B", "short": "h", "ushort": "H",
             "int16": "h", "uint16": "H", "int": "i", "uint": "I", "int32": "i", "uint32": "I",
             "float": "f", "float32": "f", "double": "d", "float64": "d"}
    if fmt == "ascii":
        tokens = data[end:].split()
        pos = [0]

        def scalar(code, integer):
            t = tokens[pos[0]]
            pos[0] += 1
            return int(t) if integer else float(t)
    else:
        assert fmt == "binary_little_endian", fmt
        pos = [end]

        def scalar(code, integer):
            (x,) = struct.unpack_from("<" + code, data, pos[0])
            pos[0] += struct.calcsize(code)
            return x
    out = {}
    for el in elements:
        rows = []
        for _ in range(el["count"]):
            row = []
            for p in el["props"]:
                if p[0] == "list":
                    k = scalar(codes[p[1]], True)
                    row.append([scalar(codes[p[2]], True) for _ in range(k)])
                else:
                    row.append(scalar(codes[p[0]], False))
            rows.append(row)
        out[el["name"]] = (el["props"], rows)
    if fmt != "ascii":
        assert pos[0] == len(data), "trailing bytes after the last element"
    vprops, vrows = out["vertex"]
    names = [p[-1] for p in vprops]
    varr = np.array(vrows, dtype=np.float64).reshape(-1, len(names))
    verts = varr[:, [names.index(c) for c in ("x", "y", "z")]]
    normals = None
    if "nx" in names:
        normals = varr[:, [names.index(c) for c in ("nx", "ny", "nz")]]
    _, frows = out["face"]
    assert all(len(r[0]) == 3 for r in frows)
    faces = np.array([r[0] for r in frows], dtype=np.int64).reshape(-1, 3)
    return verts, faces, normals


def cli():
    """The isosurf CLI of the build under test; skips the test without it."""
    path = os.path.join(os.environ.get("ISOSURF_BUILD_DIR", ""), "isosurf")
    if not os.access(path, os.X_OK):
        pytest.skip("the isosurf CLI is not built (ISOSURF_BUILD_DIR)")
    return path


def releases_the_gil(work):
    """True when `work()` gives up the GIL: with a 5 s switch interval (far
    longer than one call) a counting thread only runs while the main thread
    lets it, so the count moves during a call only if the call releases the
    GIL. Tries up to 20 calls."""
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1
            time.sleep(1e-6)  # releases the GIL: the main thread takes it back

    old = sys.getswitchinterval()
    sys.setswitchinterval(5.0)
    t = threading.Thread(target=counter)
    t.start()
    try:
        for _ in range(20):
            before = count[0]
            work()
            if count[0] > before:
                return True
        return False
    finally:
        stop.set()
        t.join()
        sys.setswitchinterval(old)
