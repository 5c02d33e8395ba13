#!/usr/bin/env python3
"""Issue 26's speed target: extraction from a chunked-gzip HDF5 dataset at
most 1.3x (the extraction of the same array from .npy + h5py's own read of
that array), measured side by side in one run, medians of N runs each.

Usage: /usr/bin/python3 bench/hdf5_speed.py [ISOSURF [N_SIDE [RUNS]]]
(a python3 with h5py: Debian's python3-h5py)."""
import os, statistics, subprocess, sys, tempfile, time
import numpy as np, h5py

isosurf = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "build", "isosurf")
n = int(sys.argv[2]) if len(sys.argv) > 2 else 384
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
tmp = tempfile.mkdtemp(prefix="isosurf-h5speed-")
z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32) / n
vol = (np.sin(9 * x) * np.cos(7 * y) + np.sin(8 * z)).astype(np.float32)  # gyroid-like, busy mesh
h5, npy = os.path.join(tmp, "v.h5"), os.path.join(tmp, "v.npy")
with h5py.File(h5, "w") as f:
    f.create_dataset("vol", data=vol, chunks=(64, 64, 64), compression="gzip", compression_opts=4)
np.save(npy, vol)
del vol

def extract(path):
    t = time.perf_counter()
    subprocess.run([isosurf, "extract", path, "-l", "0.1", "-o", os.path.join(tmp, "m.ply"),
                    "--quiet", "--no-sync"], check=True)
    return time.perf_counter() - t

def h5py_read():
    t = time.perf_counter()
    with h5py.File(h5, "r") as f:
        f["vol"][:]
    return time.perf_counter() - t

t_h5, t_npy, t_read = [], [], []
for _ in range(runs):  # interleaved, so load changes hit all three alike
    t_h5.append(extract(h5))
    t_npy.append(extract(npy))
    t_read.append(h5py_read())
m_h5, m_npy, m_read = (statistics.median(v) for v in (t_h5, t_npy, t_read))
print(f"{n}^3 f32, chunks 64^3 gzip 4, medians of {runs}:")
print(f"  isosurf extract v.h5        {m_h5:.3f} s")
print(f"  isosurf extract v.npy       {m_npy:.3f} s")
print(f"  h5py read of the array      {m_read:.3f} s")
print(f"  ratio h5 / (npy + h5py read) = {m_h5 / (m_npy + m_read):.2f} (target <= 1.3)")
for p in (h5, npy, os.path.join(tmp, "m.ply")):
    if os.path.exists(p):
        os.remove(p)
os.rmdir(tmp)
