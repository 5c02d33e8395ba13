#!/usr/bin/python3
"""bench/peers.py - isosurf against the Python peers people use (issue 4):
VTK's vtkFlyingEdges3D (normals on and off) and vtkMarchingCubes through
Debian's python3-vtk9, and skimage.measure.marching_cubes (lewiner and
lorensen) through python3-skimage, on the same raw volumes as bench/run.sh,
in one run. isosurf is timed by `isosurf bench` on the same bytes.

usage: bench/peers.py --build DIR [--volumes V ...] [--threads 1 2] [--runs N]
                      [--peer-runs N] [--repeat N] [--out FILE.md | --update]
  DIR is the bench build (bench/CMakeLists.txt: isosurf/isosurf and
  bench_volume). Needs Debian's /usr/bin/python3 with numpy, vtk and skimage
  (bench/setup.sh installs them). `make bench-peers` runs it.

Every (volume, peer, threads, normals) runs in --repeat fresh processes
(3), the tools taking turns: `first` is a process's first extraction (cold:
fresh pages, thread pools started), `median` the median of the following
runs (warm); each table cell is the median over the processes (one process
alone moves by up to 2x on this shared machine). VTK's threads are set with
vtkSMPTools.Initialize; vtkMarchingCubes and skimage are serial, so they run
at 1 thread only. skimage always computes normals, so it is compared with
isosurf with normals. Ratios are peer time / isosurf time (> 1: isosurf is
faster): lorensen and vtkMarchingCubes against `mc`, lewiner against `mc33`.

  --worker RAW NX,NY,NZ TYPE LEVEL PEER THREADS RUNS NORMALS
      (internal) one peer measurement in this process; prints JSON.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import bench_out

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DTYPES = {"u8": "uint8", "i16": "<i2", "f32": "<f4"}
VOLUMES = ["gyroid256", "sphere256", "metaballs256", "gyroid256-u8", "gyroid256-i16",
           "ch2-otsu2a", "ch2-otsu2b", "gyroid512"]
# Serial peers; the others take their threads from vtkSMPTools.
SERIAL = {"vtkmc", "skimage-lorensen", "skimage-lewiner"}


# --------------------------------------------------------------------------
# Worker: one peer, one process.

def load_raw(path, dims, type_name):
    import numpy as np
    nx, ny, nz = dims
    return np.fromfile(path, dtype=DTYPES[type_name]).reshape(nz, ny, nx)


def vtk_runner(arr, level, peer, threads, normals):
    import vtk
    from vtk.util import numpy_support
    vtk.vtkSMPTools.Initialize(threads)
    nz, ny, nx = arr.shape
    image = vtk.vtkImageData()
    image.SetDimensions(nx, ny, nz)
    scalars = numpy_support.numpy_to_vtk(arr.ravel(), deep=False)
    image.GetPointData().SetScalars(scalars)
    if peer == "fe":
        f = vtk.vtkFlyingEdges3D()
        f.SetComputeGradients(False)
    else:
        f = vtk.vtkMarchingCubes()
        f.SetComputeGradients(False)
    f.SetInputData(image)
    f.SetValue(0, level)
    f.SetComputeNormals(bool(normals))
    f.SetComputeScalars(False)

    def run():
        f.Modified()
        f.Update()
        return f.GetOutput().GetNumberOfPolys()
    backend = vtk.vtkSMPTools.GetBackend() if hasattr(vtk.vtkSMPTools, "GetBackend") else "?"
    return run, {"keep": (image, scalars, arr), "backend": backend}


def skimage_runner(arr, level, peer):
    from skimage import measure
    method = peer.split("-", 1)[1]

    def run():
        _, faces, _, _ = measure.marching_cubes(arr, level, method=method)
        return len(faces)
    return run, {}


def worker(raw, dims, type_name, level, peer, threads, runs, normals):
    arr = load_raw(raw, dims, type_name)
    if peer.startswith("skimage"):
        run, info = skimage_runner(arr, level, peer)
    else:
        run, info = vtk_runner(arr, level, peer, threads, normals)
    times, triangles = [], 0
    for _ in range(runs + 1):
        t0 = time.perf_counter()
        triangles = run()
        times.append(time.perf_counter() - t0)
    print(json.dumps({"peer": peer, "threads": threads, "normals": bool(normals),
                      "triangles": int(triangles), "first": times[0],
                      "median": statistics.median(times[1:]), "seconds": times,
                      "backend": str(info.get("backend", ""))}))


# --------------------------------------------------------------------------
# Driver.

def make_volume(build, data, name):
    """Writes data/NAME.raw; returns (dims, type, level)."""
    tool = os.path.join(build, "bench_volume")
    isosurf = os.path.join(build, "isosurf", "isosurf")
    raw = os.path.join(data, name + ".raw")
    if name.startswith("ch2-"):
        ch2 = subprocess.run(["sh", "-c", "dpkg -L mricron-data | grep '/ch2\\.nii\\.gz$' | head -n 1"],
                             capture_output=True, text=True).stdout.strip()
        if not ch2:
            raise SystemExit("peers: mricron-data has no ch2.nii.gz (bench/setup.sh installs it)")
        dims_s, type_name = subprocess.run([tool, "convert", ch2, raw], check=True,
                                           capture_output=True, text=True).stdout.split()
        info = json.loads(subprocess.run([isosurf, "info", ch2, "--json"], check=True,
                                         capture_output=True, text=True).stdout)
        level = info["suggested_levels"]["otsu2"][0 if name.endswith("a") else 1]
        return [int(x) for x in dims_s.split(",")], type_name, float(level), raw
    base, _, type_name = name.partition("-")
    type_name = type_name or "f32"
    field = base.rstrip("0123456789")
    n = int(base[len(field):])
    level = subprocess.run([tool, "field", field, str(n), type_name, raw], check=True,
                           capture_output=True, text=True).stdout.strip()
    return [n, n, n], type_name, float(level), raw


def run_isosurf(build, raw, dims, type_name, level, method, threads, runs, normals):
    cmd = [os.path.join(build, "isosurf", "isosurf"), "bench", raw,
           "--dims", ",".join(map(str, dims)), "--type", type_name, "-l", repr(level),
           "-m", method, "--threads", str(threads), "--runs", str(runs), "--json"]
    if not normals:
        cmd.append("--no-normals")
    r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return {"triangles": r["triangles"], "first": r["first"], "median": r["median"]}


def run_peer(raw, dims, type_name, level, peer, threads, runs, normals):
    cmd = ["/usr/bin/python3", os.path.abspath(__file__), "--worker", raw,
           ",".join(map(str, dims)), type_name, repr(level), peer, str(threads), str(runs),
           "1" if normals else "0"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def ms(x):
    return "-" if x is None else f"{x * 1e3:.1f}"


def ratio(peer, ours):
    return "-" if peer is None or ours is None else f"{peer / ours:.2f}"


def table(rows, key):
    head = ("| volume | thr | normals | isosurf mc | isosurf mc33 | FE | vtkMarchingCubes "
            "| skimage lorensen | skimage lewiner | FE/mc | FE/mc33 | vtkMC/mc "
            "| lorensen/mc | lewiner/mc33 |")
    out = [head, "|" + "---|" * 3 + "---:|" * 11]
    for (vol, thr, normals), r in rows.items():
        g = {k: (v[key] if v else None) for k, v in r.items()}
        out.append(f"| {vol} | {thr} | {'on' if normals else 'off'} | {ms(g.get('mc'))} "
                   f"| {ms(g.get('mc33'))} | {ms(g.get('fe'))} | {ms(g.get('vtkmc'))} "
                   f"| {ms(g.get('skimage-lorensen'))} | {ms(g.get('skimage-lewiner'))} "
                   f"| {ratio(g.get('fe'), g.get('mc'))} | {ratio(g.get('fe'), g.get('mc33'))} "
                   f"| {ratio(g.get('vtkmc'), g.get('mc'))} "
                   f"| {ratio(g.get('skimage-lorensen'), g.get('mc'))} "
                   f"| {ratio(g.get('skimage-lewiner'), g.get('mc33'))} |")
    return "\n".join(out)


def driver(args):
    data = os.path.join(args.build, "peers-data")
    os.makedirs(data, exist_ok=True)
    rows, triangles, volinfo = {}, [], []
    load_start = open("/proc/loadavg").read().split()[:3]
    for vol in args.volumes:
        dims, type_name, level, raw = make_volume(args.build, data, vol)
        volinfo.append(f"| {vol} | {'×'.join(map(str, dims))} | {type_name} | {level:g} |")
        print(f"peers: {vol} ({dims} {type_name}, level {level:g})", file=sys.stderr)
        for thr in args.threads:
            for normals in (False, True):
                peers = ["fe", "vtkmc"]
                if normals:  # skimage always makes normals
                    peers += ["skimage-lorensen", "skimage-lewiner"]
                peers = [p for p in peers if not (p in SERIAL and thr != 1) and
                         not (p.startswith("skimage") and vol in args.skip_skimage)]
                got = {}  # tool -> one result per process
                for _ in range(args.repeat):  # the tools take turns
                    for m in ("mc", "mc33"):
                        got.setdefault(m, []).append(run_isosurf(
                            args.build, raw, dims, type_name, level, m, thr, args.runs, normals))
                    for p in peers:
                        runs = args.peer_runs if p in SERIAL else args.runs
                        got.setdefault(p, []).append(
                            run_peer(raw, dims, type_name, level, p, thr, runs, normals))
                r = {k: dict(v[0], first=statistics.median(x["first"] for x in v),
                             median=statistics.median(x["median"] for x in v))
                     for k, v in got.items()}
                rows[(vol, thr, normals)] = r
                triangles.append(f"| {vol} | {thr} | {'on' if normals else 'off'} | "
                                 + " | ".join(str(r[k]["triangles"]) if k in r else "-" for k in
                                              ("mc", "mc33", "fe", "vtkmc", "skimage-lorensen",
                                               "skimage-lewiner")) + " |")
        os.remove(raw)
    load_end = open("/proc/loadavg").read().split()[:3]
    import numpy
    import skimage
    import vtk
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    backend = next((r["fe"]["backend"] for r in rows.values() if "fe" in r), "?")
    lines = [
        "# isosurf vs the Python peers (VTK, scikit-image)", "",
        f"Written by `make bench-peers` (bench/peers.py) on {time.strftime('%Y-%m-%d', time.gmtime())}, "
        f"commit {commit}; {os.cpu_count()} cores, load average {' '.join(load_start)} at the start, "
        f"{' '.join(load_end)} at the end. VTK {vtk.vtkVersion.GetVTKVersion()} (SMP backend {backend}), "
        f"scikit-image {skimage.__version__}, numpy {numpy.__version__}. GLIBC_TUNABLES="
        f"`{os.environ.get('GLIBC_TUNABLES', '')}`.", "",
        f"Each cell is the median over {args.repeat} fresh processes per (volume, tool, threads, "
        f"normals), the tools taking turns, of: **warm**, the median of {args.runs} extractions "
        f"after the first ({args.peer_runs} for the serial peers), and **cold**, the first. Times in ms; ratios are peer / isosurf, > 1 means isosurf is faster. "
        "VTK runs without gradients or scalars; skimage always computes normals, so it appears in "
        "the normals-on rows only; vtkMarchingCubes and skimage are serial (1 thread).", "",
        "| volume | dims | type | level |", "|---|---|---|---:|", *volinfo, "",
        "## Warm (median)", "", table(rows, "median"), "",
        "## Cold (first extraction in a fresh process)", "", table(rows, "first"), "",
        "## Triangles", "",
        "| volume | thr | normals | mc | mc33 | FE | vtkMC | lorensen | lewiner |",
        "|---|---:|---|---:|---:|---:|---:|---:|---:|", *triangles, ""]
    out = bench_out.table_path(args, "peers")
    with open(out, "w") as f:
        f.write("\n".join(lines))
    print(f"peers: wrote {out}", file=sys.stderr)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        a = sys.argv[2:]
        worker(a[0], [int(x) for x in a[1].split(",")], a[2], float(a[3]), a[4], int(a[5]),
               int(a[6]), a[7] == "1")
        return
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", required=True)
    p.add_argument("--volumes", nargs="+", default=VOLUMES)
    p.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--peer-runs", type=int, default=3)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--skip-skimage", nargs="*", default=["gyroid512"],
                   help="volumes too slow for skimage (default: gyroid512)")
    bench_out.add_arguments(p, "peers")
    driver(p.parse_args())


if __name__ == "__main__":
    main()
