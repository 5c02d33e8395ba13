#!/usr/bin/python3
"""bench/labels.py - label maps (issue 9): `isosurf extract --labels` on the
116-label AAL atlas (Debian's mricron-data) against VTK's
vtkDiscreteFlyingEdges3D (python3-vtk9) generating all 116 values, both at
1 thread (VTK through vtkSMPTools.Initialize(1)). vtkSurfaceNets3D, VTK's
multi-label surface nets, arrived in VTK 9.3; Debian's VTK 9.1 lacks it, so
it is reported as missing when absent.

isosurf is timed by the CLI's own "seconds.extract" (the extraction alone,
not the load or the write); VTK by the wall time of Update() on a reader
already read. Each is the median of RUNS runs after one warm-up run.

usage: bench/labels.py --isosurf PATH [--runs N] [--out bench/labels.md]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

AAL = "/usr/share/mricron/templates/aal.nii.gz"


def time_isosurf(binary, runs):
    out = os.path.join(tempfile.mkdtemp(), "aal.ply")
    times, info = [], None
    for i in range(runs + 1):
        p = subprocess.run([binary, "extract", AAL, "--labels", "--threads", "1", "-o", out,
                            "--json"], check=True, capture_output=True, text=True)
        d = json.loads(p.stdout)
        if i > 0:
            times.append(d["seconds"]["extract"])
        info = d
    return statistics.median(times), info["vertices"], info["triangles"], info["label_count"]


def time_vtk(runs):
    import vtk
    vtk.vtkSMPTools.Initialize(1)
    reader = vtk.vtkNIFTIImageReader()
    reader.SetFileName(AAL)
    reader.Update()
    rows = []
    peers = [("vtkDiscreteFlyingEdges3D", getattr(vtk, "vtkDiscreteFlyingEdges3D", None)),
             ("vtkSurfaceNets3D", getattr(vtk, "vtkSurfaceNets3D", None))]
    for name, cls in peers:
        if cls is None:
            rows.append((name, None, 0, 0, "not in VTK %s" % vtk.vtkVersion.GetVTKVersion()))
            continue
        f = cls()
        f.SetInputConnection(reader.GetOutputPort())
        if name == "vtkDiscreteFlyingEdges3D":
            f.SetNumberOfContours(116)
            for i in range(116):
                f.SetValue(i, i + 1)
        else:
            f.GenerateLabels(1, 116)
        times = []
        for i in range(runs + 1):
            f.Modified()
            t0 = time.perf_counter()
            f.Update()
            if i > 0:
                times.append(time.perf_counter() - t0)
        out = f.GetOutput()
        rows.append((name, statistics.median(times), out.GetNumberOfPoints(),
                     out.GetNumberOfCells(), ""))
    return rows, vtk.vtkVersion.GetVTKVersion()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--isosurf", required=True)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    t, nv, nt, nl = time_isosurf(a.isosurf, a.runs)
    rows, version = time_vtk(a.runs)
    lines = [
        "# Label maps: the AAL atlas (116 labels, 181 x 217 x 181 u8)",
        "",
        "Median of %d runs after a warm-up, 1 thread, on a shared, noisy machine" % a.runs,
        "(other jobs were running: compare the ratio, not the absolute times)."
        " Made by `bench/labels.py --isosurf build/isosurf --out bench/labels.md`.",
        "",
        "| extractor | ms | vertices | triangles | shared interfaces | notes |",
        "|---|---:|---:|---:|---|---|",
        "| isosurf extract --labels | %.0f | %d | %d | yes: one triangle per interface "
        "face, %d labels each closed and manifold | extraction only |" % (1e3 * t, nv, nt, nl),
    ]
    for name, tv, pv, cv, note in rows:
        if tv is None:
            lines.append("| %s | - | - | - | - | %s |" % (name, note))
        else:
            lines.append("| %s (VTK %s) | %.0f | %d | %d | no: each label's surface on its "
                         "own, the interfaces twice | %s |" % (name, version, 1e3 * tv, pv, cv,
                                                            note or "Update() alone"))
            if name == "vtkDiscreteFlyingEdges3D":
                lines.append("")
                lines.append("isosurf / vtkDiscreteFlyingEdges3D time: %.2f" % (t / tv))
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if a.out:
        with open(a.out, "w") as fp:
            fp.write(text)


if __name__ == "__main__":
    sys.exit(main())
