#!/usr/bin/env python3
"""bench/scaling.py - how isosurf's time and memory grow with the grid
(issue 4): `isosurf bench` on grids from 64^3 up, and the exponent of
time against cells fitted by least squares on the logarithms.

usage: bench/scaling.py --build DIR [--sizes 64 96 ...] [--dense-sizes ...]
                        [--methods mc mc33] [--threads N] [--runs N] [--out FILE.md | --update]
  DIR is the bench build (bench/CMakeLists.txt). `make bench-scaling` runs it.

Two volumes: `gyroid` (bench_volume field gyroid: 4 periods across the grid,
so the surface grows as n^2 while the cells grow as n^3) and `dense-gyroid`
(a 16-sample period: the same share of cells crossed at every size, so the
output grows with the cells too). An extractor linear in the cells and in
the output shows an exponent near 1 on dense-gyroid and between 2/3 and 1
on gyroid. Memory: the growth of the resident set during the first
extraction minus the mesh's own bytes, i.e. the scratch, which should grow
as n^2 (a few planes per thread), not n^3.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import bench_out

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fit_exponent(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


def make(build, kind, n, raw):
    tool = os.path.join(build, "bench_volume")
    cmd = [tool, "dense-gyroid", str(n), raw] if kind == "dense-gyroid" else \
        [tool, "field", "gyroid", str(n), "f32", raw]
    return float(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def bench(build, raw, n, level, method, threads, runs):
    cmd = [os.path.join(build, "isosurf", "isosurf"), "bench", raw, "--dims", f"{n},{n},{n}",
           "--type", "f32", "-l", repr(level), "-m", method, "--threads", str(threads),
           "--runs", str(runs), "--no-normals", "--json"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", required=True)
    p.add_argument("--sizes", nargs="+", type=int, default=[64, 96, 128, 192, 256, 384, 512])
    p.add_argument("--dense-sizes", nargs="+", type=int, default=[64, 96, 128, 192, 256, 384])
    p.add_argument("--methods", nargs="+", default=["mc", "mc33"])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--runs", type=int, default=7)
    bench_out.add_arguments(p, "scaling")
    a = p.parse_args()
    data = os.path.join(a.build, "scaling-data")
    os.makedirs(data, exist_ok=True)
    rows, fits = [], []
    for kind, sizes in (("gyroid", a.sizes), ("dense-gyroid", a.dense_sizes)):
        series = {m: [] for m in a.methods}
        for n in sizes:
            raw = os.path.join(data, f"{kind}{n}.raw")
            level = make(a.build, kind, n, raw)
            for m in a.methods:
                r = bench(a.build, raw, n, level, m, a.threads, a.runs)
                cells = (n - 1) ** 3
                scratch = r["extract_rss_delta_mib"] - r["mesh_bytes"] / 2**20
                series[m].append((cells, r["median"]))
                rows.append(f"| {kind} | {n} | {m} | {cells} | {r['triangles']} | "
                            f"{r['median'] * 1e3:.1f} | {r['median'] / cells * 1e9:.2f} | "
                            f"{r['mesh_bytes'] / 2**20:.1f} | {scratch:.1f} |")
                print(f"scaling: {kind} {n} {m}: {r['median'] * 1e3:.1f} ms", file=sys.stderr)
            os.remove(raw)
        for m, pts in series.items():
            fits.append(f"| {kind} | {m} | {sizes[0]}..{sizes[-1]} | "
                        f"{fit_exponent([c for c, _ in pts], [t for _, t in pts]):.3f} |")
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    load = open("/proc/loadavg").read().split()[:3]
    out = ["# isosurf: time and memory against grid size", "",
           f"Written by `make bench-scaling` (bench/scaling.py) on "
           f"{time.strftime('%Y-%m-%d', time.gmtime())}, commit {commit}; {a.threads} thread(s), "
           f"no normals, median of {a.runs} warm runs; load average {' '.join(load)} at the end.",
           "Scratch = resident-set growth during the first extraction minus the mesh's bytes.", "",
           "## Fitted exponent of time against cells", "",
           "| volume | method | sizes | exponent |", "|---|---|---|---:|", *fits, "",
           "## Runs", "",
           "| volume | n | method | cells | triangles | ms | ns/cell | mesh MiB | scratch MiB |",
           "|---|---:|---|---:|---:|---:|---:|---:|---:|", *rows, ""]
    path = bench_out.table_path(a, "scaling")
    with open(path, "w") as f:
        f.write("\n".join(out))
    print(f"scaling: wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
