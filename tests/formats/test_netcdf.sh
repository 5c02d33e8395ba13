#!/usr/bin/env bash
# NetCDF-3/4 and Zarr v2 through libnetcdf (issue 26): variables written here
# by netCDF4-python and zarr-python give the same mesh as the .npy of the same
# array; CF coordinate variables give spacing and origin; _FillValue becomes
# NaN (outside); scale_factor/add_offset the value scale; --slab gives the
# same bytes; bad input fails with exit 1 and a message naming the file and
# the variable.
# Usage: bash test_netcdf.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
need_netcdf

"$PY" - "$T" "$HAVE_ZARR" <<'PY'
import sys, numpy as np, netCDF4
t, have_zarr = sys.argv[1], sys.argv[2] == '1'
z, y, x = np.mgrid[0:23, 0:19, 0:21].astype(np.float64)
r = np.sqrt((x - 10) ** 2 + (y - 9.5) ** 2 + (z - 11) ** 2)
v = (r * 4).astype(np.float32)
np.save(t + '/v.npy', v)
holed = v.copy()
holed[:6, :7, :8] = np.nan
np.save(t + '/holed.npy', holed)
packed = np.round(r * 8).astype(np.int16)  # value = packed * 0.5 + 10
np.save(t + '/unpacked.npy', (packed * 0.5 + 10).astype(np.float32))

def dims(d, names=('z', 'y', 'x')):
    for n, k in zip(names, v.shape):
        d.createDimension(n, k)

with netCDF4.Dataset(t + '/a.nc', 'w') as d:  # NetCDF-4, chunked and deflated
    dims(d)
    a = d.createVariable('temp', 'f4', ('z', 'y', 'x'), zlib=True, chunksizes=(5, 19, 21))
    a[:] = v
    for n, k, st in (('x', 21, 0.5), ('y', 19, 1.5), ('z', 23, 2.0)):
        c = d.createVariable(n, 'f8', (n,))
        c[:] = st * np.arange(k)
    b = d.createVariable('holed', 'f4', ('z', 'y', 'x'), fill_value=-999.0)
    h = v.copy()
    h[:6, :7, :8] = -999.0
    b.set_auto_mask(False)
    b[:] = h
    p = d.createVariable('packed', 'i2', ('z', 'y', 'x'))
    p.scale_factor = 0.5
    p.add_offset = 10.0
    p.set_auto_scale(False)
    p[:] = packed
    d.createVariable('flat', 'f4', ('y', 'x'))[:] = 0
    d.createDimension('n', 4)
with netCDF4.Dataset(t + '/shifted.nc', 'w') as d:  # origin from the coordinates
    dims(d)
    d.createVariable('temp', 'f4', ('z', 'y', 'x'))[:] = v
    for n, k, s0, st in (('x', 21, 10.0, 0.5), ('y', 19, -3.0, 1.5), ('z', 23, 100.0, 2.0)):
        d.createVariable(n, 'f8', (n,))[:] = s0 + st * np.arange(k)
with netCDF4.Dataset(t + '/a3.nc', 'w', format='NETCDF3_CLASSIC') as d:
    dims(d)
    d.createVariable('temp', 'f4', ('z', 'y', 'x'))[:] = v
with netCDF4.Dataset(t + '/uneven.nc', 'w') as d:
    dims(d)
    d.createVariable('temp', 'f4', ('z', 'y', 'x'))[:] = v
    c = np.arange(21.0)
    c[15] += 0.25
    d.createVariable('x', 'f8', ('x',))[:] = c
with netCDF4.Dataset(t + '/down.nc', 'w') as d:
    dims(d)
    d.createVariable('temp', 'f4', ('z', 'y', 'x'))[:] = v
    d.createVariable('y', 'f8', ('y',))[:] = 90 - np.arange(19.0)
with netCDF4.Dataset(t + '/time.nc', 'w') as d:
    d.createDimension('time', 2)
    dims(d)
    d.createVariable('temp', 'f4', ('time', 'z', 'y', 'x'))[:] = np.stack([v, v])
if have_zarr:
    import zarr, numcodecs
    g = zarr.open_group(t + '/a.zarr', mode='w')
    a = g.create_dataset('temp', data=v, chunks=(5, 19, 21), compressor=None, fill_value=None)
    a.attrs['_ARRAY_DIMENSIONS'] = ['z', 'y', 'x']
    g = zarr.open_group(t + '/zlib.zarr', mode='w')
    a = g.create_dataset('temp', data=v, chunks=(5, 19, 21), compressor=numcodecs.Zlib(level=1))
    a.attrs['_ARRAY_DIMENSIONS'] = ['z', 'y', 'x']
    zarr.save_array(t + '/root.zarr', v, compressor=None)
PY
[ -f "$T/a.nc" ] || { echo "FAIL: netCDF4 wrote no files"; exit 1; }

run extract "$T/v.npy" -l 30 -o "$T/n.ply" --quiet
run extract "$T/v.npy" -l 30 -o "$T/ns.ply" --spacing 0.5,1.5,2 --quiet
run extract "$T/a.nc" --var temp -l 30 -o "$T/a.ply" --quiet
expect_rc 0 "NetCDF-4 --var temp"
same_file "$T/a.ply" "$T/ns.ply" "NetCDF-4 chunked zlib, coordinates give the spacing"
run extract "$T/a3.nc" -l 30 -o "$T/a3.ply" --quiet
expect_rc 0 "NetCDF-3 classic, the only variable"
same_file "$T/a3.ply" "$T/n.ply" "NetCDF-3"
run info "$T/shifted.nc" --json
jcheck "origin and spacing from coordinates" 'd["format"] == "netcdf" and d["origin"] == [10, -3, 100] and d["spacing"] == [0.5, 1.5, 2] and d["dims"] == [21, 19, 23]'
run extract "$T/a.nc" --var holed -l 30 -o "$T/holed.ply" --quiet
run extract "$T/holed.npy" -l 30 -o "$T/holed-n.ply" --spacing 0.5,1.5,2 --quiet
same_file "$T/holed.ply" "$T/holed-n.ply" "_FillValue as NaN"
run info "$T/a.nc" --var holed --json
jcheck "_FillValue counted as NaN" 'd["nan_count"] == 6 * 7 * 8 and d["dtype"] == "f32"'
run info "$T/a.nc" --var packed --json
jcheck "scale_factor/add_offset" 'd["value_scale"] == 0.5 and d["value_offset"] == 10 and d["dtype"] == "i16" and abs(d["max"] - (10 + 0.5 * round(max(((x - 10) ** 2 + (y - 9.5) ** 2 + (z - 11) ** 2) ** 0.5 * 8 for x in (0, 20) for y in (0, 18) for z in (0, 22))))) < 1e-9'
for m in mc sn; do
    run extract "$T/a.nc" --var temp -l 30 -m $m -o "$T/w-$m.ply" --quiet
    run extract "$T/a.nc" --var temp -l 30 -m $m -o "$T/s-$m.ply" --slab 3 --quiet
    expect_rc 0 "--slab 3 -m $m"
    same_file "$T/w-$m.ply" "$T/s-$m.ply" "NetCDF --slab 3 -m $m"
done
if [ "$HAVE_ZARR" = 1 ]; then
    run extract "$T/a.zarr" --var temp -l 30 -o "$T/z.ply" --quiet
    expect_rc 0 "Zarr --var temp"
    same_file "$T/z.ply" "$T/n.ply" "Zarr v2 group"
    run extract "$T/a.zarr" -l 30 -o "$T/z2.ply" --slab 4 --quiet
    same_file "$T/z2.ply" "$T/n.ply" "Zarr --slab 4"
    run extract "$T/root.zarr" -l 30 -o "$T/bad.ply" --quiet
    expect_rc 1 "Zarr array at the root"
    err_is "Zarr root array" "isosurf: $T/root.zarr: no 3-D numeric variable (variables: none); a Zarr store is read as a group of arrays (as xarray and zarr.open_group write it), not as one array at its root"
    if [ -z "${HDF5_PLUGIN_PATH:-}" ]; then
        run extract "$T/zlib.zarr" --var temp -l 30 -o "$T/bad.ply" --quiet
        expect_rc 1 "compressed Zarr without NCZarr's plugins"
        err_is "compressed Zarr" "isosurf: $T/zlib.zarr: variable temp: Zarr compressor zlib: this libnetcdf decodes compressed Zarr chunks only with NCZarr's filter plugins (HDF5_PLUGIN_PATH); write the store uncompressed, or as NetCDF-4 or HDF5"
    fi
else
    echo "note: python3-zarr missing; the Zarr checks were skipped"
fi

bad "no such variable" "isosurf: $T/a.nc: no variable nope (variables: temp, x, y, z, holed, packed, flat)" "$T/a.nc" --var nope
bad "several variables" "isosurf: $T/a.nc: 3 3-D variables; name one with --var (variables: temp, x, y, z, holed, packed, flat)" "$T/a.nc"
bad "2-D variable" "isosurf: $T/a.nc: variable flat has 2 dimensions; a volume needs 3 (z, y, x), or 4 (t, z, y, x) with a time step" "$T/a.nc" --var flat
bad "4-D variable without --time" "isosurf: $T/time.nc: variable temp has 2 time steps (dims t, z, y, x); choose one with --time T (0..1) or --time all" "$T/time.nc"
bad "non-uniform coordinates" "isosurf: $T/uneven.nc: coordinate variable x is not uniform: step 1.25 between 14 and 15, 1 on average; isosurf reads regular grids only" "$T/uneven.nc"
bad "decreasing coordinates" "isosurf: $T/down.nc: coordinate variable y does not increase (90 to 72); isosurf reads increasing coordinates only" "$T/down.nc"
head -c 2000 "$T/a.nc" > "$T/cut.nc"
run extract "$T/cut.nc" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "truncated NetCDF-4"
grep_err "truncated NetCDF-4" "^isosurf: $T/cut.nc: not a readable NetCDF file or Zarr store ("
no_file "$T/bad.ply" "truncated NetCDF-4"
head -c 3000 "$T/a3.nc" > "$T/cut3.nc"
run extract "$T/cut3.nc" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "truncated NetCDF-3"
err_is "truncated NetCDF-3" "isosurf: $T/cut3.nc: variable temp needs 36708 bytes but the file has 3000 (cut short?)"
no_file "$T/bad.ply" "truncated NetCDF-3"
ISOSURF_NETCDF_LIBRARY=/nonexistent/libnetcdf.so run extract "$T/a3.nc" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "no libnetcdf"
err_is "no libnetcdf" "isosurf: $T/a3.nc: NetCDF support did not load (/nonexistent/libnetcdf.so: cannot open shared object file: No such file or directory)"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
