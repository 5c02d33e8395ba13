"""World coordinates against independent writers and readers: NIfTI files
written by nibabel (sform; qform only, with qfac 1 and -1; NIfTI-2), a VTK
XML ImageData written by VTK with a Direction matrix, and the CLI's VTP and
GIfTI read back by VTK and nibabel. For every file: Volume.affine equals
the writer's affine, and each world vertex is affine @ [i j k 1] of its
index-frame vertex (in RAS, and negated x and y in LPS)."""

import math
import subprocess

import numpy as np
import pytest

import isosurf
from helpers import cli

NX, NY, NZ = 36, 28, 20
SPACING = np.array([0.7, 1.1, 1.9])
ORIGIN = np.array([12.5, -7.25, 30.0])
RADIUS = 7.0


def rotation():
    a, b = math.radians(30), math.radians(20)
    rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
    return rz @ rx


def affine_of(direction, origin):
    a = np.eye(4)
    a[:3, :3] = direction * SPACING
    a[:3, 3] = origin
    return a


def sphere_samples(affine):
    """r - |p - c| at every sample, as a [z, y, x] float32 array, with c the
    world point of index (17.3, 13.6, 9.7)."""
    centre = affine @ [17.3, 13.6, 9.7, 1]
    k, j, i = np.mgrid[0:NZ, 0:NY, 0:NX]
    p = np.einsum("rc,czyx->rzyx", affine[:3, :3], np.array([i, j, k], dtype=float))
    p += affine[:3, 3, None, None, None]
    d = np.sqrt(((p - centre[:3, None, None, None]) ** 2).sum(axis=0))
    return (RADIUS - d).astype(np.float32), centre[:3]


def check_world(vol, affine, centre):
    """Index vertices mapped by the affine are the world vertices (RAS and
    LPS); the world mesh is the sphere, closed and outward."""
    assert np.allclose(vol.affine, affine, atol=1e-5)
    index = isosurf.extract(vol, 0.0, space="index")
    ras = isosurf.extract(vol, 0.0, convention="RAS")
    lps = isosurf.extract(vol, 0.0)  # world, LPS: the defaults
    ijk = (index.vertices.astype(float) - vol.origin) / vol.spacing
    expect = ijk @ affine[:3, :3].T + affine[:3, 3]
    assert np.abs(ras.vertices - expect).max() < 1e-4
    assert np.abs(lps.vertices - expect * [-1, -1, 1]).max() < 1e-4
    r = np.linalg.norm(ras.vertices - centre, axis=1)
    assert np.abs(r - RADIUS).max() < 0.1
    radial = (ras.vertices - centre) / r[:, None]
    assert (np.einsum("ij,ij->i", ras.normals, radial) > 0.95).all()
    rep = ras.check()
    ball = 4 / 3 * math.pi * RADIUS ** 3
    assert rep["closed"] and rep["oriented"] and abs(rep["volume"] - ball) < 0.03 * ball  # h up to 1.9 on r = 7
    assert rep["volume"] == pytest.approx(index.check()["volume"], rel=1e-5)
    det = np.linalg.det(affine[:3, :3])
    if det < 0:  # mirrored: every triangle's winding reversed
        assert np.array_equal(ras.faces, index.faces[:, [0, 2, 1]])
    else:
        assert np.array_equal(ras.faces, index.faces)


@pytest.mark.parametrize("kind", ["sform", "qform", "qform_qfac-1", "nifti2_sform"])
def test_nifti_against_nibabel(tmp_path, kind):
    nib = pytest.importorskip("nibabel")
    d = rotation()
    origin = ORIGIN
    if kind == "qform_qfac-1":  # mirror k: det < 0, the grid covering the same place
        d = d @ np.diag([1, 1, -1])
        origin = ORIGIN - d[:, 2] * (NZ - 1) * SPACING[2]
    affine = affine_of(d, origin)
    data, centre = sphere_samples(affine)
    arr = np.ascontiguousarray(data.transpose(2, 1, 0))  # nibabel's [i, j, k]
    img = (nib.Nifti2Image if kind.startswith("nifti2") else nib.Nifti1Image)(arr, None)
    if kind.endswith("sform"):
        img.set_sform(affine, code=1)
        img.set_qform(None, code=0)
    else:
        img.set_qform(affine, code=1)
        img.set_sform(None, code=0)
    path = tmp_path / f"{kind}.nii"
    nib.save(img, path)
    back = nib.load(path)
    if kind == "qform_qfac-1":
        assert back.header["pixdim"][0] == -1
    vol = isosurf.load_volume(path)
    assert vol.space == "RAS"
    assert np.array_equal(vol.data, data)
    check_world(vol, back.affine, centre)


def test_vti_direction_against_vtk(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import numpy_to_vtk
    d = rotation()
    affine = affine_of(d, ORIGIN)
    data, centre = sphere_samples(affine)
    img = vtk.vtkImageData()
    img.SetDimensions(NX, NY, NZ)
    img.SetSpacing(*SPACING)
    img.SetOrigin(*ORIGIN)
    if not hasattr(img, "SetDirectionMatrix"):
        pytest.skip("this VTK has no image direction (VTK < 9)")
    img.SetDirectionMatrix(*d.ravel())
    scalars = numpy_to_vtk(data.ravel(), deep=True)
    scalars.SetName("f")
    img.GetPointData().SetScalars(scalars)
    w = vtk.vtkXMLImageDataWriter()
    w.SetFileName(str(tmp_path / "o.vti"))
    w.SetInputData(img)
    w.SetDataModeToAscii()
    assert w.Write() == 1
    vol = isosurf.load_volume(tmp_path / "o.vti")
    assert vol.space == "other"
    assert np.allclose(vol.direction, d, atol=1e-9)
    # No named convention: the world is VTK's, never flipped.
    index = isosurf.extract(vol, 0.0, space="index")
    world = isosurf.extract(vol, 0.0, convention="LPS")
    ijk = (index.vertices.astype(float) - vol.origin) / vol.spacing
    assert np.abs(world.vertices - (ijk @ affine[:3, :3].T + affine[:3, 3])).max() < 1e-4
    assert np.abs(np.linalg.norm(world.vertices - centre, axis=1) - RADIUS).max() < 0.1


def test_cli_world_files_read_back(tmp_path):
    """The CLI's world VTP names SPACE=LPS in its field data (as Slicer
    writes it) and VTK reads the LPS vertices; its GIfTI is RAS scanner
    space for nibabel, with the RAS vertices."""
    nib = pytest.importorskip("nibabel")
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    exe = cli()
    affine = affine_of(rotation(), ORIGIN)
    data, centre = sphere_samples(affine)
    img = nib.Nifti1Image(np.ascontiguousarray(data.transpose(2, 1, 0)), affine)
    nib.save(img, tmp_path / "s.nii.gz")
    for ext in ("vtp", "gii"):
        subprocess.run([exe, "extract", str(tmp_path / "s.nii.gz"), "-l", "0", "-o",
                        str(tmp_path / f"s.{ext}"), "--quiet"], check=True)
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(tmp_path / "s.vtp"))
    reader.Update()
    pd = reader.GetOutput()
    space = pd.GetFieldData().GetAbstractArray("SPACE")
    assert space is not None and space.GetValue(0) == "LPS"
    v = vtk_to_numpy(pd.GetPoints().GetData())
    lps_centre = centre * [-1, -1, 1]
    assert np.abs(np.linalg.norm(v - lps_centre, axis=1) - RADIUS).max() < 0.1
    g = nib.load(tmp_path / "s.gii")
    pts = g.agg_data("NIFTI_INTENT_POINTSET")
    coordsys = g.darrays[0].coordsys
    assert coordsys.dataspace == 1 and coordsys.xformspace == 1  # NIFTI_XFORM_SCANNER_ANAT
    assert np.abs(np.linalg.norm(pts - centre, axis=1) - RADIUS).max() < 0.1
