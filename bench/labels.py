#!/usr/bin/python3
"""bench/labels.py - label maps (issues 9, 32): `isosurf extract --labels`
at 1 and 2 threads against VTK's vtkDiscreteFlyingEdges3D (python3-vtk9)
generating every label value, at 1 and 2 threads (vtkSMPTools.Initialize),
on the 116-label AAL atlas (Debian's mricron-data) and on a synthetic map of
1,000 labels (a 10 x 10 x 10 grid of blocks with wavy walls, u16, 512^3 by
default). vtkSurfaceNets3D, VTK's multi-label surface nets, arrived in VTK
9.3; Debian's VTK 9.1 lacks it, so it is reported as missing when absent.

isosurf is timed by the CLI's own "seconds.extract" (the extraction alone,
not the load or the write), and its CPU time (user + system of the whole
process, load and write included) is given beside it: on this shared 2-core
machine the wall times are noisy, the CPU times show what threads cost in
work. VTK is timed by the wall time of Update() on an image already in
memory. Each entry is the median of RUNS runs after one warm-up run (VTK on
the synthetic map: VTK_RUNS, default 1, no warm-up: it takes minutes).

usage: bench/labels.py --isosurf PATH [--runs N] [--vtk-runs N] [--size N]
                       [--skip-synthetic] [--out bench/labels.md]
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

AAL = "/usr/share/mricron/templates/aal.nii.gz"


def synthetic(n, path):
    """1,000 labels: block (i, j, k) of a 10^3 grid is label 1 + i + 10 j +
    100 k, its walls bent by sines so no interface is a plane."""
    import numpy as np
    x = np.arange(n, dtype=np.float32)
    w = 0.04 * n  # amplitude of the walls' waves
    out = np.empty((n, n, n), dtype=np.uint16)  # [z][y][x]
    yy, xx = np.meshgrid(x, x, indexing="ij")
    for z in range(n):
        fx = xx + w * np.sin(yy * 0.05 + z * 0.03)
        fy = yy + w * np.sin(xx * 0.04 + z * 0.05)
        fz = z + w * np.sin(xx * 0.03 + yy * 0.045)
        i = np.clip((fx * 10 / n).astype(np.int32), 0, 9)
        j = np.clip((fy * 10 / n).astype(np.int32), 0, 9)
        k = np.clip((fz * 10 / n).astype(np.int32), 0, 9)
        out[z] = 1 + i + 10 * j + 100 * k
    np.save(path, out)  # C order (nz, ny, nx): isosurf reads x as the last axis
    return out


def run_isosurf(binary, inp, threads, runs, out):
    times, cpus, info = [], [], None
    for i in range(runs + 1):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        p = subprocess.run([binary, "extract", inp, "--labels", "--threads", str(threads),
                            "-o", out, "--json"], check=True, capture_output=True, text=True)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        d = json.loads(p.stdout)
        if i > 0:
            times.append(d["seconds"]["extract"])
            cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
        info = d
    return (statistics.median(times), statistics.median(cpus), info["vertices"],
            info["triangles"], info["label_count"])


def vtk_image(inp, array):
    import vtk
    if array is None:
        reader = vtk.vtkNIFTIImageReader()
        reader.SetFileName(inp)
        reader.Update()
        return reader.GetOutput()
    from vtk.util import numpy_support
    n = array.shape
    img = vtk.vtkImageData()
    img.SetDimensions(n[2], n[1], n[0])
    flat = numpy_support.numpy_to_vtk(array.reshape(-1), deep=1,
                                      array_type=vtk.VTK_UNSIGNED_SHORT)
    img.GetPointData().SetScalars(flat)
    return img


def run_vtk(image, labels, threads, runs, warm):
    import vtk
    vtk.vtkSMPTools.Initialize(threads)
    f = vtk.vtkDiscreteFlyingEdges3D()
    f.SetInputData(image)
    f.SetNumberOfContours(len(labels))
    for i, v in enumerate(labels):
        f.SetValue(i, v)
    times = []
    for i in range(runs + warm):
        f.Modified()
        t0 = time.perf_counter()
        f.Update()
        if i >= warm:
            times.append(time.perf_counter() - t0)
    out = f.GetOutput()
    return statistics.median(times), out.GetNumberOfPoints(), out.GetNumberOfCells()


def table(title, rows, version):
    lines = ["## " + title, "",
             "| extractor | threads | ms | CPU s | vertices | triangles |",
             "|---|---:|---:|---:|---:|---:|"]
    for name, threads, t, cpu, nv, nt in rows:
        lines.append("| %s | %d | %.0f | %s | %d | %d |" % (
            name, threads, 1e3 * t, "%.2f" % cpu if cpu is not None else "-", nv, nt))
    iso = {r[1]: r[2] for r in rows if r[0].startswith("isosurf")}
    vtk_t = {r[1]: r[2] for r in rows if r[0].startswith("vtk")}
    lines.append("")
    if 1 in iso and 2 in iso:
        lines.append("isosurf 2 threads / 1 thread speed-up: %.2f" % (iso[1] / iso[2]))
    for th in sorted(vtk_t):
        if th in iso:
            lines.append("vtkDiscreteFlyingEdges3D (VTK %s) / isosurf time, %d thread%s: %.1f" % (
                version, th, "s" if th > 1 else "", vtk_t[th] / iso[th]))
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--isosurf", required=True)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--vtk-runs", type=int, default=1)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--skip-synthetic", action="store_true")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    import vtk
    version = vtk.vtkVersion.GetVTKVersion()
    tmp = tempfile.mkdtemp()
    out = os.path.join(tmp, "labels.ply")
    lines = ["# Label maps: isosurf extract --labels against vtkDiscreteFlyingEdges3D", "",
             "Made by `bench/labels.py --isosurf build/isosurf --out bench/labels.md` "
             "(medians of %d runs after a warm-up; VTK on the synthetic map %d run%s). "
             "A shared, noisy 2-core machine: compare the ratios, not the times; CPU s is "
             "isosurf's whole process (load and write included). VTK does not share "
             "interfaces (each label's surface on its own, the interfaces twice); "
             "vtkSurfaceNets3D is %s." % (
                 a.runs, a.vtk_runs, "s" if a.vtk_runs > 1 else "",
                 "in this VTK" if hasattr(vtk, "vtkSurfaceNets3D") else
                 "not in VTK " + version),
             ""]
    cases = [("the AAL atlas (116 labels, 181 x 217 x 181 u8)", AAL, None, list(range(1, 117)),
              a.runs)]
    if not a.skip_synthetic:
        path = os.path.join(tmp, "blocks.npy")
        arr = synthetic(a.size, path)
        cases.append(("a synthetic map (1,000 labels, %d^3 u16)" % a.size, path, arr,
                      list(range(1, 1001)), a.vtk_runs))
    for title, inp, arr, labels, vruns in cases:
        rows = []
        for th in (1, 2):
            t, cpu, nv, nt, nl = run_isosurf(a.isosurf, inp, th, a.runs, out)
            rows.append(("isosurf extract --labels (%d labels)" % nl, th, t, cpu, nv, nt))
        image = vtk_image(inp, arr)
        for th in (1, 2):
            t, nv, nt = run_vtk(image, labels, th, vruns, 1 if arr is None else 0)
            rows.append(("vtkDiscreteFlyingEdges3D", th, t, None, nv, nt))
        lines += table(title, rows, version) + [""]
        print("\n".join(lines), flush=True)
    text = "\n".join(lines)
    if a.out:
        with open(a.out, "w") as fp:
            fp.write(text)


if __name__ == "__main__":
    sys.exit(main())
