#!/usr/bin/env python3
"""Writes the DICOM test series that tests/test_dicom_read.c and
tests/cli/test_dicom.sh read, into the folder given (made at test time, not
committed):

  ct/            a CT-like sphere, 40 columns x 36 rows x 30 slices, uint16
                 samples (BitsStored 12) with RescaleIntercept -1024, so the
                 values are Hounsfield units: +1000 at the centre, 0 on the
                 sphere of radius 9 mm, 100 HU per mm across it. Oblique
                 orientation, PixelSpacing 0.8 (rows) \\ 0.6 (columns), slices
                 1.5 mm apart, file names and write order shuffled.
  ct.npy         the stored samples, shape (slices, rows, columns)
  ct.txt         dims, spacing, origin, direction (columns: row cosines,
                 column cosines, normal), rescale, sphere radius
  ct_jpeg70/     ct/ through `dcmcjpeg +e1` (JPEG lossless SV1, .4.70)
  ct_jpeg57/     ct/ through `dcmcjpeg +el` (JPEG lossless, .4.57)
  ct_jpegls/     ct/ through `dcmcjpls` (JPEG-LS lossless, .4.80)
  i12/           signed 12-bit samples (BitsStored 12, HighBit 11,
                 PixelRepresentation 1) in 16-bit words whose top 4 bits hold
                 junk, axis-aligned, 4 slices; i12.npy the values sign-extended
  ct_implicit/   ct/ through `dcmconv +ti` (implicit VR little endian)
  ct_big/        ct/ through `dcmconv +tb` (explicit VR big endian)
  one.dcm        one slice of ct/ on its own
  frames.dcm     the i12 samples as one multi-frame file (NumberOfFrames 4,
                 SpacingBetweenSlices 2, its position and orientation at the
                 top level)

Needs python3-pydicom and numpy; dcmtk's dcmcjpeg and dcmcjpls for the
compressed copies.
"""
import math
import os
import random
import subprocess
import sys

import numpy as np
import pydicom
from pydicom.dataset import FileDataset, FileMetaDataset
from pydicom.uid import ExplicitVRLittleEndian, generate_uid

CT_STORAGE = "1.2.840.10008.5.1.4.1.1.2"


def ds_str(v):
    """A decimal string of at most 16 characters, and the value it reads back as."""
    s = "%.9g" % v
    assert len(s) <= 16
    return s, float(s)


def write_slice(path, pixels, position, orientation, spacing, series_uid, instance, bits_stored,
                signed, intercept):
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = CT_STORAGE
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = FileDataset(path, {}, file_meta=meta, preamble=b"\0" * 128)
    ds.is_little_endian = True
    ds.is_implicit_VR = False
    ds.SOPClassUID = CT_STORAGE
    ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
    ds.Modality = "CT"
    ds.StudyInstanceUID = "1.2.826.0.1.3680043.8.498.1"
    ds.SeriesInstanceUID = series_uid
    ds.InstanceNumber = instance
    ds.ImagePositionPatient = [p for p in position]
    ds.ImageOrientationPatient = [o for o in orientation]
    ds.PixelSpacing = [s for s in spacing]
    ds.SliceThickness = "1.5"
    ds.Rows, ds.Columns = pixels.shape
    ds.SamplesPerPixel = 1
    ds.PhotometricInterpretation = "MONOCHROME2"
    ds.BitsAllocated = 16
    ds.BitsStored = bits_stored
    ds.HighBit = bits_stored - 1
    ds.PixelRepresentation = 1 if signed else 0
    ds.RescaleIntercept = intercept
    ds.RescaleSlope = "1"
    ds.PixelData = pixels.astype("<u2").tobytes()
    ds.save_as(path, write_like_original=False)


def rotation(ax, ay, az):
    cx, sx, cy, sy, cz, sz = (math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay),
                              math.cos(az), math.sin(az))
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def make_ct(out):
    nx, ny, nz = 40, 36, 30
    sx, sy, sz = 0.6, 0.8, 1.5
    radius = 9.0
    rot = rotation(0.3, -0.2, 0.45)
    r_str, c_str = [ds_str(v) for v in rot[:, 0]], [ds_str(v) for v in rot[:, 1]]
    r = np.array([v for _, v in r_str])
    c = np.array([v for _, v in c_str])
    n = np.cross(r, c)
    n /= np.linalg.norm(n)
    origin = np.array([-20.5, 13.25, 101.0])
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    centre = ((nx - 1) / 2 * sx, (ny - 1) / 2 * sy, (nz - 1) / 2 * sz)
    dist = np.sqrt((i * sx - centre[0]) ** 2 + (j * sy - centre[1]) ** 2 + (k * sz - centre[2]) ** 2)
    hu = np.clip(np.round(100 * (radius - dist)), -1000, 1000)
    stored = (hu + 1024).astype(np.uint16)
    os.makedirs(os.path.join(out, "ct"), exist_ok=True)
    names = list(range(nz))
    random.Random(7).shuffle(names)  # file name i holds slice names[i]
    uid = "1.2.826.0.1.3680043.8.498.2"
    positions = []
    for f in random.Random(8).sample(range(nz), nz):
        slice_k = names[f]
        pos = [ds_str(v) for v in origin + slice_k * sz * n]
        positions.append((slice_k, [v for _, v in pos]))
        write_slice(os.path.join(out, "ct", "img%d.dcm" % f), stored[slice_k],
                    [s for s, _ in pos], [s for s, _ in r_str] + [s for s, _ in c_str],
                    ["%g" % sy, "%g" % sx], uid, slice_k + 1, 12, False, "-1024")
    first = dict(positions)[0]
    np.save(os.path.join(out, "ct.npy"), stored)
    with open(os.path.join(out, "ct.txt"), "w") as fp:
        fp.write("dims %d %d %d\n" % (nx, ny, nz))
        fp.write("spacing %.17g %.17g %.17g\n" % (sx, sy, sz))
        fp.write("origin %.17g %.17g %.17g\n" % tuple(first))
        for row in range(3):
            fp.write("direction %.17g %.17g %.17g\n" % (r[row], c[row], n[row]))
        fp.write("rescale 1 -1024\n")
        fp.write("radius %g\n" % radius)
    write_slice(os.path.join(out, "one.dcm"), stored[3], ["1", "2", "3"],
                ["1", "0", "0", "0", "1", "0"], ["%g" % sy, "%g" % sx], uid, 4, 12, False,
                "-1024")


def make_i12(out):
    nx, ny, nz = 7, 5, 4
    rng = np.random.default_rng(3)
    values = rng.integers(-2048, 2048, size=(nz, ny, nx)).astype(np.int16)
    values[0, 0, :4] = [-2048, -1, 0, 2047]
    words = (values.astype(np.int32) & 0x0FFF) | (rng.integers(0, 16, size=values.shape) << 12)
    os.makedirs(os.path.join(out, "i12"), exist_ok=True)
    for k in range(nz):
        write_slice(os.path.join(out, "i12", "s%d.dcm" % k), words[k].astype(np.uint16),
                    ["0", "0", "%g" % (2.0 * k)], ["1", "0", "0", "0", "1", "0"], ["1", "1"],
                    "1.2.826.0.1.3680043.8.498.3", k + 1, 12, True, "0")
    np.save(os.path.join(out, "i12.npy"), values)
    path = os.path.join(out, "frames.dcm")
    write_slice(path, words[0].astype(np.uint16), ["0", "0", "0"], ["1", "0", "0", "0", "1", "0"],
                ["1", "1"], "1.2.826.0.1.3680043.8.498.4", 1, 12, True, "0")
    ds = pydicom.dcmread(path)
    ds.NumberOfFrames = nz
    ds.SpacingBetweenSlices = "2"
    ds.PixelData = words.astype("<u2").tobytes()
    ds.save_as(path, write_like_original=False)


def compress(out, name, tool, *flags):
    src, dst = os.path.join(out, "ct"), os.path.join(out, name)
    os.makedirs(dst, exist_ok=True)
    for f in sorted(os.listdir(src)):
        subprocess.run([tool, *flags, os.path.join(src, f), os.path.join(dst, f)], check=True)


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    make_ct(out)
    make_i12(out)
    compress(out, "ct_jpeg70", "dcmcjpeg", "+e1")
    compress(out, "ct_jpeg57", "dcmcjpeg", "+el")
    compress(out, "ct_jpegls", "dcmcjpls")
    compress(out, "ct_implicit", "dcmconv", "+ti")
    compress(out, "ct_big", "dcmconv", "+tb")


if __name__ == "__main__":
    main()
