"""Shared test helpers: fields made with numpy, mesh measures, vertex matching
and a small independent PLY parser."""

import struct

import numpy as np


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
    out = {}
    if fmt == "ascii":
        tokens = data[end:].split()
        pos = 0
        for el in elements:
            rows = []
            for _ in range(el["count"]):
                row = []
                for p in el["props"]:
                    if p[0] == "list":
                        k = int(tokens[pos]); pos += 1
                        row.append([int(t) for t in tokens[pos:pos + k]]); pos += k
                    else:
                        row.append(float(tokens[pos])); pos += 1
                rows.append(row)
            out[el["name"]] = (el["props"], rows)
    else:
        assert fmt == "binary_little_endian", fmt
        pos = end
        for el in elements:
            rows = []
            for _ in range(el["count"]):
                row = []
                for p in el["props"]:
                    if p[0] == "list":
                        (k,) = struct.unpack_from("<" + codes[p[1]], data, pos)
                        pos += struct.calcsize(codes[p[1]])
                        c = codes[p[2]]
                        row.append(list(struct.unpack_from("<%d%s" % (k, c), data, pos)))
                        pos += k * struct.calcsize(c)
                    else:
                        (x,) = struct.unpack_from("<" + codes[p[0]], data, pos)
                        pos += struct.calcsize(codes[p[0]])
                        row.append(x)
                rows.append(row)
            out[el["name"]] = (el["props"], rows)
        assert pos == len(data), "trailing bytes after the last element"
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
