"""quickstart.py - isosurf from Python: a volume file to a mesh, checked,
smoothed, decimated and saved; then a strided numpy view, and the drop-in
for scikit-image's marching_cubes. README.md shows this code.

    python3 quickstart.py scan.nii.gz 300 bone.ply
"""
import sys

import numpy as np
import isosurf

scan, level, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]  # scan.nii.gz 300 bone.ply

vol = isosurf.load_volume(scan)                     # .data [z, y, x], .spacing/.origin (x, y, z)
mesh = isosurf.extract(vol, level)                  # mc33, world coordinates as the CLI writes them
print(mesh.vertices.shape, mesh.faces.shape)        # (N,3) float32, (M,3) uint32; .normals (N,3)
report = mesh.check()                               # the isosurf_mesh_report fields as a dict
print("closed:", report["closed"], "genus:", report["genus"], "area:", report["area"])
small = mesh.smooth(iterations=20).decimate(0.1)    # new Meshes; `mesh` is unchanged
small.save(out)                                     # STL / OBJ / PLY / GLB / VTP / GIfTI

f = np.asarray(vol.data)                            # any dtype the library reads, any strides
m = isosurf.extract(f[::2, :, ::-1], level, method="mc", spacing=(0.5, 0.5, 1.0), threads=0)

# a drop-in for skimage.measure.marching_cubes (same arguments, outputs, axis order, winding)
verts, faces, normals, values = isosurf.marching_cubes(f, level, method="lewiner")
print(len(small.faces), "faces in", out, "|", len(m.faces), "and", len(faces), "from the array")
