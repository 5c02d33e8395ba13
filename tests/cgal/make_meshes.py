#!/usr/bin/env python3
"""make_meshes.py DIR - meshes made to intersect themselves, for
test_cgal_self_intersections.sh: ASCII PLY files whose coordinates are
floats (so isosurf and CGAL read the same numbers), each a consistently
oriented manifold (CGAL builds a Surface_mesh from it).

two_spheres.ply  two interpenetrating UV spheres (disjoint pairs cross)
folded_strip.ply a strip folded back onto itself in its own plane
                 (coplanar overlaps; the turning triangles fold over their
                 common edge), and a second strip that weaves through it
crumpled.ply     a 24 x 24 grid whose vertices jump on a coarse integer
                 lattice: exact coplanarities, collinear and degenerate
                 triangles, neighbours through a vertex or an edge that
                 cross or fold
"""
import math
import random
import struct
import sys


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def write_ply(path, verts, tris):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(verts))
        f.write("property float x\nproperty float y\nproperty float z\n")
        f.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(tris))
        for v in verts:
            f.write("%r %r %r\n" % tuple(f32(c) for c in v))
        for t in tris:
            f.write("3 %d %d %d\n" % tuple(t))


def uv_sphere(c, r, nlat, nlon, verts, tris):
    base = len(verts)
    verts.append((c[0], c[1], c[2] + r))
    for i in range(1, nlat):
        th = math.pi * i / nlat
        for j in range(nlon):
            ph = 2 * math.pi * j / nlon
            verts.append((c[0] + r * math.sin(th) * math.cos(ph),
                          c[1] + r * math.sin(th) * math.sin(ph), c[2] + r * math.cos(th)))
    verts.append((c[0], c[1], c[2] - r))
    south = len(verts) - 1
    ring = lambda i, j: base + 1 + (i - 1) * nlon + j % nlon
    for j in range(nlon):
        tris.append((base, ring(1, j), ring(1, j + 1)))
        tris.append((south, ring(nlat - 1, j + 1), ring(nlat - 1, j)))
    for i in range(1, nlat - 1):
        for j in range(nlon):
            a, b, c2, d = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
            tris.append((a, c2, d))
            tris.append((a, d, b))


def strip(xs, ys, zs, verts, tris):
    """A strip of quads (x[i], y0..y1) split into two triangles each."""
    base = len(verts)
    for x, z in zip(xs, zs):
        verts.append((x, ys[0], z))
        verts.append((x, ys[1], z))
    for i in range(len(xs) - 1):
        a, b, c, d = base + 2 * i, base + 2 * i + 1, base + 2 * i + 2, base + 2 * i + 3
        tris.append((a, c, d))
        tris.append((a, d, b))


def main():
    out = sys.argv[1]
    v, t = [], []
    uv_sphere((0, 0, 0), 1.0, 24, 48, v, t)
    uv_sphere((1.2, 0.3, 0.1), 0.9, 20, 40, v, t)
    write_ply(out + "/two_spheres.ply", v, t)

    v, t = [], []
    # Out along x at z = 0 and back over itself: x = 0, 1, ..., 8, 7.5, ..., 0.5.
    xs = [float(i) for i in range(9)] + [8 - 0.5 - i for i in range(8)]
    strip(xs, (0.0, 1.0), [0.0] * len(xs), v, t)
    # Across it, weaving up and down through its plane.
    n = 12
    base = len(v)
    for i in range(n + 1):
        z = 0.5 if i % 2 else -0.5
        v.append((0.25 + 0.5 * i, -0.5, z))
        v.append((0.25 + 0.5 * i, 1.5, -z))
    for i in range(n):
        a, b, c, d = base + 2 * i, base + 2 * i + 1, base + 2 * i + 2, base + 2 * i + 3
        t.append((a, c, d))
        t.append((a, d, b))
    write_ply(out + "/folded_strip.ply", v, t)

    rnd = random.Random(28)
    n = 24
    v = [(i + rnd.choice((-2, -1, 0, 0, 1, 2)), j + rnd.choice((-1, 0, 0, 1)),
          rnd.choice((0, 0, 1, 2))) for j in range(n + 1) for i in range(n + 1)]
    t = []
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = a + n + 1, b + n + 1
            if (i + j) % 2:
                t += [(a, b, d), (a, d, c)]
            else:
                t += [(a, b, c), (b, d, c)]
    write_ply(out + "/crumpled.ply", v, t)


main()
