"""bench/unstructured.py - isosurf extract on an unstructured grid against
VTK's vtkContourGrid (ParaView's Contour on such data), side by side in one
run: a ~5 M-tetrahedron grid (every cube of an n^3 lattice split into six
Freudenthal tetrahedra, the points jittered), a smooth field (a gyroid) at
level 0, written once by VTK as an appended raw .vtu.

Reports the medians of REPEAT runs, in seconds, of: VTK's reading
(vtkXMLUnstructuredGridReader) and its contour (vtkContourGrid, serial),
isosurf's extraction alone (the --json "extract" seconds: reading excluded)
and isosurf's whole command (read + extract + write of a binary PLY:
reading included), at 1 and 2 threads, and the ratios.

    python3 bench/unstructured.py build/isosurf [N=95] [REPEAT=3]
"""
import json, os, subprocess, sys, tempfile, time

import numpy as np
import vtk
from vtk.util import numpy_support

BIN = sys.argv[1]
N = int(sys.argv[2]) if len(sys.argv) > 2 else 95
REPEAT = int(sys.argv[3]) if len(sys.argv) > 3 else 3
tmp = tempfile.mkdtemp(prefix="isosurf-ubench-")
path = os.path.join(tmp, "grid.vtu")

rng = np.random.default_rng(1)
t = np.linspace(0, 1, N)
z, y, x = np.meshgrid(t, t, t, indexing="ij")
pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
pts += (rng.random(pts.shape) - 0.5) * (0.2 / (N - 1))
w = 4 * np.pi * pts
f = (np.sin(w[:, 0]) * np.cos(w[:, 1]) + np.sin(w[:, 1]) * np.cos(w[:, 2]) +
     np.sin(w[:, 2]) * np.cos(w[:, 0]))
i, j, k = np.meshgrid(np.arange(N - 1), np.arange(N - 1), np.arange(N - 1), indexing="ij")
base = (k + N * (j + N * i)).ravel()  # i is z, k is x
corner = [0, 1, N, N + 1, N * N, N * N + 1, N * N + N, N * N + N + 1]  # x + 2y + 4z
kuhn = [(0, 1, 3, 7), (0, 3, 2, 7), (0, 2, 6, 7), (0, 6, 4, 7), (0, 4, 5, 7), (0, 5, 1, 7)]
tets = np.concatenate([np.stack([base + corner[q] for q in tet], axis=1) for tet in kuhn])
cells = tets.shape[0]

grid = vtk.vtkUnstructuredGrid()
vp = vtk.vtkPoints()
vp.SetData(numpy_support.numpy_to_vtk(pts, deep=True))
grid.SetPoints(vp)
conn = np.hstack([np.full((cells, 1), 4, dtype=np.int64), tets.astype(np.int64)]).ravel()
ca = vtk.vtkCellArray()
ca.SetCells(cells, numpy_support.numpy_to_vtkIdTypeArray(conn, deep=True))
grid.SetCells(vtk.VTK_TETRA, ca)
fa = numpy_support.numpy_to_vtk(f, deep=True)
fa.SetName("f")
grid.GetPointData().AddArray(fa)
writer = vtk.vtkXMLUnstructuredGridWriter()
writer.SetInputData(grid)
writer.SetFileName(path)
writer.SetDataModeToAppended()
writer.EncodeAppendedDataOff()
writer.SetCompressorTypeToNone()
writer.Write()


def vtk_run():
    t0 = time.perf_counter()
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    t1 = time.perf_counter()
    c = vtk.vtkContourGrid()
    c.SetInputData(r.GetOutput())
    c.SetInputArrayToProcess(0, 0, 0, 0, "f")
    c.SetValue(0, 0.0)
    c.Update()
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, c.GetOutput().GetNumberOfCells()


def isosurf_run(threads):
    t0 = time.perf_counter()
    out = subprocess.run([BIN, "extract", path, "-l", "0", "--var", "f", "-o",
                          os.path.join(tmp, "out.ply"), "--threads", str(threads), "--json",
                          "--no-sync"], check=True, capture_output=True, text=True).stdout
    total = time.perf_counter() - t0
    d = json.loads(out)
    return d["seconds"]["extract"], total, d["triangles"]


med = lambda xs: sorted(xs)[len(xs) // 2]
vr, vc, vtri = zip(*[vtk_run() for _ in range(REPEAT)])
print(f"grid: {cells} tetrahedra, {pts.shape[0]} points; VTK {vtk.vtkVersion.GetVTKVersion()}; "
      f"medians of {REPEAT}")
print(f"vtkContourGrid: read {med(vr):.3f} s, contour {med(vc):.3f} s, {vtri[0]} triangles")
for threads in (1, 2):
    e, tot, tri = zip(*[isosurf_run(threads) for _ in range(REPEAT)])
    print(f"isosurf --threads {threads}: extract {med(e):.3f} s ({med(vc) / med(e):.1f}x the "
          f"contour), whole command {med(tot):.3f} s ({(med(vr) + med(vc)) / med(tot):.1f}x "
          f"read + contour), {tri[0]} triangles")
