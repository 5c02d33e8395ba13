"""load_volume for HDF5, NetCDF, Zarr and SEG-Y (issue 26): the arrays h5py,
netCDF4, zarr and segyio wrote come back as they wrote them, with the geometry
the CLI reads, and extract() gives the mesh the CLI writes; time=T picks a 4-D
input's step."""

import numpy as np
import pytest

import isosurf


def field():
    z, y, x = np.mgrid[0:13, 0:11, 0:9].astype(np.float64)
    return (np.sqrt((x - 4) ** 2 + (y - 5.5) ** 2 + (z - 6) ** 2) * 3).astype(np.float32)


def test_hdf5_dataset(tmp_path):
    h5py = pytest.importorskip("h5py")
    v = field()
    with h5py.File(tmp_path / "a.h5", "w") as f:
        d = f.create_dataset("g/vol", data=v, chunks=(4, 11, 9), compression="gzip")
        d.attrs["element_size_um"] = [2.0, 1.0, 0.5]
        f.create_dataset("other", data=v.astype(np.int16))
    vol = isosurf.load_volume(tmp_path / "a.h5", dataset="/g/vol")
    assert np.array_equal(vol.data, v) and vol.spacing == (0.5, 1.0, 2.0)
    same = isosurf.load_volume(str(tmp_path / "a.h5") + ":/g/vol")
    assert np.array_equal(same.data, v)
    ints = isosurf.load_volume(tmp_path / "a.h5", dataset="other")
    assert ints.data.dtype == np.int16 and np.array_equal(ints.data, v.astype(np.int16))
    with pytest.raises(ValueError) as e:
        isosurf.load_volume(tmp_path / "a.h5", dataset="/nope")
    assert "a.h5" in str(e.value) and "no dataset /nope" in str(e.value)


def test_netcdf_variable(tmp_path):
    netCDF4 = pytest.importorskip("netCDF4")
    v = field()
    with netCDF4.Dataset(tmp_path / "a.nc", "w") as d:
        for n, k in zip("zyx", v.shape):
            d.createDimension(n, k)
        d.createVariable("t", "f4", ("z", "y", "x"), zlib=True)[:] = v
        d.createVariable("x", "f8", ("x",))[:] = 5 + 0.25 * np.arange(9)
    vol = isosurf.load_volume(tmp_path / "a.nc", dataset="t")
    assert np.array_equal(vol.data, v)
    assert vol.spacing == (0.25, 1.0, 1.0) and vol.origin == (5.0, 0.0, 0.0)
    m = isosurf.extract(vol, 10.0)
    assert m.check()["closed"]


def test_zarr_array(tmp_path):
    zarr = pytest.importorskip("zarr")
    v = field()
    g = zarr.open_group(str(tmp_path / "s.zarr"), mode="w")
    a = g.create_dataset("t", data=v, chunks=(4, 11, 9), compressor=None, fill_value=None)
    a.attrs["_ARRAY_DIMENSIONS"] = ["z", "y", "x"]
    vol = isosurf.load_volume(tmp_path / "s.zarr", dataset="t")
    assert np.array_equal(vol.data, v)


def test_netcdf_time_steps(tmp_path):
    netCDF4 = pytest.importorskip("netCDF4")
    v = field()
    series = np.stack([v, v + 1, v + 2])
    with netCDF4.Dataset(tmp_path / "ts.nc", "w") as d:
        for n, k in zip(("time", "z", "y", "x"), series.shape):
            d.createDimension(n, k)
        d.createVariable("t", "f4", ("time", "z", "y", "x"))[:] = series
    for k in range(3):
        vol = isosurf.load_volume(tmp_path / "ts.nc", variable="t", time=k)
        assert np.array_equal(vol.data, series[k])
    with pytest.raises(ValueError) as e:
        isosurf.load_volume(tmp_path / "ts.nc", variable="t")
    assert "3 time steps" in str(e.value) and "ts.nc" in str(e.value)
    with pytest.raises(ValueError) as e:
        isosurf.load_volume(tmp_path / "ts.nc", variable="t", time=3)
    assert "time step 3 is past its 3 steps" in str(e.value)
    with pytest.raises(ValueError):
        isosurf.load_volume(tmp_path / "ts.nc", variable="t", time=-1)


def test_segy_cube(tmp_path):
    segyio = pytest.importorskip("segyio")
    v = np.round(field()).astype(np.float32)  # (inline, crossline, sample)
    segyio.tools.from_array(str(tmp_path / "c.sgy"), v, format=5, dt=4000)
    vol = isosurf.load_volume(tmp_path / "c.sgy")
    assert np.array_equal(vol.data, v) and vol.spacing == (4.0, 1.0, 1.0)
