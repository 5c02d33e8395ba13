#!/usr/bin/env python3
"""isosurf vs skimage.measure.marching_cubes, called from Python.

Times whole calls (argument checks, extraction, output arrays: everything a
caller waits for), median of --runs calls after one warm-up call, on volumes
made with numpy. Not part of the tests. Usage (from the repository root,
after a build; Debian's python3 with python3-skimage):

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--runs 5]
        [--volumes gyroid128,gyroid256,sphere256] [--threads 1,0]

Rows: skimage 'lorensen' and 'lewiner'; isosurf.marching_cubes with the same
method names (same outputs as skimage, plus the per-vertex 'values'), at each
thread count; isosurf.extract('mc'/'mc33') (the plain mesh, no values).
"""
import argparse
import statistics
import time

import numpy as np
from skimage import measure

import isosurf


def coords(n):
    p = np.linspace(-1.0, 1.0, n, dtype=np.float64)
    return np.meshgrid(p, p, p, indexing="ij")  # z, y, x


def gyroid(n):
    z, y, x = (4 * np.pi * (c + 1) for c in coords(n))  # 4 periods, like gen:gyroid
    return (np.sin(x) * np.cos(y) + np.sin(y) * np.cos(z) + np.sin(z) * np.cos(x)).astype(
        np.float32)


def sphere(n):
    z, y, x = coords(n)
    return (0.75 - np.sqrt(x * x + y * y + z * z)).astype(np.float32)


VOLUMES = {
    "gyroid128": lambda: gyroid(128),
    "gyroid256": lambda: gyroid(256),
    "sphere256": lambda: sphere(256),
}


def median_ms(fn, runs):
    fn()  # warm-up: first-touch costs and lazy tables out of the way
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--volumes", default="gyroid128,gyroid256,sphere256")
    ap.add_argument("--threads", default="1,0", help="isosurf thread counts (0: all cores)")
    args = ap.parse_args()
    threads = [int(t) for t in args.threads.split(",")]

    print(f"isosurf {isosurf.__version__}, scikit-image {measure.__name__ and __import__('skimage').__version__}, "
          f"numpy {np.__version__}; median of {args.runs} calls (ms), level 0, float32")
    print()
    print("| volume | triangles | skimage lorensen | isosurf lorensen (threads) "
          "| skimage lewiner | isosurf lewiner (threads) | isosurf.extract mc / mc33 (threads) "
          "| lorensen speed-up | lewiner speed-up |")
    print("|---|---:|---:|---|---:|---|---|---|---|")
    for name in args.volumes.split(","):
        vol = VOLUMES[name]()
        row = [name]
        tri = len(isosurf.marching_cubes(vol, 0.0, method="lorensen")[1])
        row.append(str(tri))
        cols = {}
        for method in ("lorensen", "lewiner"):
            sk = median_ms(lambda: measure.marching_cubes(vol, 0.0, method=method), args.runs)
            iso = {t: median_ms(lambda: isosurf.marching_cubes(vol, 0.0, method=method,
                                                               threads=t), args.runs)
                   for t in threads}
            cols[method] = (sk, iso)
        ext = {}
        for t in threads:
            ext[t] = tuple(median_ms(lambda: isosurf.extract(vol, 0.0, method=m, threads=t),
                                     args.runs) for m in ("mc", "mc33"))

        def fmt(d):
            return ", ".join(f"{v:.1f} ({t})" for t, v in d.items())

        row += [f"{cols['lorensen'][0]:.1f}", fmt(cols["lorensen"][1]),
                f"{cols['lewiner'][0]:.1f}", fmt(cols["lewiner"][1]),
                ", ".join(f"{a:.1f} / {b:.1f} ({t})" for t, (a, b) in ext.items())]
        for method in ("lorensen", "lewiner"):
            sk, iso = cols[method]
            row.append(", ".join(f"{sk / v:.1f}x ({t})" for t, v in iso.items()))
        print("| " + " | ".join(row) + " |", flush=True)
    print()
    print("threads 0 = all cores; speed-up = skimage time / isosurf.marching_cubes time")


if __name__ == "__main__":
    main()
