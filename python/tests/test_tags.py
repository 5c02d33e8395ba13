"""The SPACE tag in Python (issue 33): ``Mesh.space`` from ``extract``
(the convention asked for, as the CLI's ``--world-convention``), kept by
``smooth`` and ``decimate``, written by ``save`` into every format that can
name it and read back by ``load_mesh``; the same bytes as the CLI's
``extract`` of the same file; untagged meshes write no tag."""

import subprocess

import numpy as np
import pytest

import isosurf
from helpers import cli, sphere


def tagged_volume(tmp_path, space):
    """A sphere in an NRRD with `space` and an axis-aligned direction."""
    n = 20
    data = sphere(n).astype("<f4")
    path = tmp_path / f"{space.lower()}.nrrd"
    path.write_bytes((f"NRRD0004\ntype: float\ndimension: 3\nsizes: {n} {n} {n}\n"
                      f"space: {space}\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                      "space origin: (2,3,4)\nendian: little\nencoding: raw\n\n").encode() +
                     data.tobytes())
    return path


@pytest.mark.parametrize("volume_space", ["RAS", "LPS"])
@pytest.mark.parametrize("convention", ["RAS", "LPS"])
def test_extract_names_its_space(tmp_path, volume_space, convention):
    vol = isosurf.load_volume(str(tagged_volume(tmp_path, volume_space)))
    mesh = isosurf.extract(vol, 0.0, convention=convention)
    assert mesh.space == convention
    assert mesh.smooth(iterations=2).space == convention
    assert mesh.decimate(0.5).space == convention
    assert f"space={convention}" in repr(mesh)
    # index space and plain arrays: no convention
    assert isosurf.extract(vol, 0.0, space="index").space == "unknown"
    assert isosurf.extract(vol.data, 0.0).space == "unknown"


@pytest.mark.parametrize("ext,ascii", [("stl", False), ("stl", True), ("ply", False),
                                       ("ply", True), ("obj", False), ("off", False),
                                       ("vtk", False), ("vtk", True)])
@pytest.mark.parametrize("convention", ["RAS", "LPS"])
def test_round_trip(tmp_path, ext, ascii, convention):
    vol = isosurf.load_volume(str(tagged_volume(tmp_path, "RAS")))
    mesh = isosurf.extract(vol, 0.0, convention=convention)
    path = str(tmp_path / f"m.{ext}")
    mesh.save(path, ascii=ascii)
    back = isosurf.load_mesh(path)
    assert back.space == convention
    np.testing.assert_allclose(np.sort(back.vertices, axis=0), np.sort(mesh.vertices, axis=0),
                               atol=1e-5)
    # a file saved untagged reads back untagged
    isosurf.Mesh(mesh.vertices, mesh.faces).save(path, ascii=ascii)
    assert isosurf.load_mesh(path).space == "unknown"
    assert b"SPACE" not in open(path, "rb").read()


@pytest.mark.parametrize("ext", ["stl", "ply", "obj", "vtp", "glb", "gii", "off", "vtk"])
def test_same_bytes_as_the_cli(tmp_path, ext):
    src = tagged_volume(tmp_path, "LPS")
    out = tmp_path / f"cli.{ext}"
    subprocess.run([cli(), "extract", str(src), "-l", "0", "--world-convention", "ras",
                    "-o", str(out), "--quiet"], check=True)
    mesh = isosurf.extract(isosurf.load_volume(str(src)), 0.0, convention="RAS")
    mine = tmp_path / f"py.{ext}"
    mesh.save(str(mine))
    assert mine.read_bytes() == out.read_bytes()


def test_bad_space():
    with pytest.raises(ValueError, match="space must be one of"):
        isosurf.Mesh(np.zeros((3, 3), np.float32), np.array([[0, 1, 2]]), space="XYZ")


def test_genus_none_where_undefined(tmp_path):
    """An open mesh has no genus: None in Python, null in the CLI's JSON."""
    import json
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    mesh = isosurf.Mesh(v, np.array([[0, 1, 2]], np.uint32))
    assert mesh.check()["genus"] is None
    path = str(tmp_path / "tri.ply")
    mesh.save(path)
    out = subprocess.run([cli(), "check", path, "--json"], check=True, capture_output=True)
    assert json.loads(out.stdout)["genus"] is None
    closed = isosurf.extract(sphere(16), 0.0)
    assert closed.check()["genus"] == 0
