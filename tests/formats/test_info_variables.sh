#!/usr/bin/env bash
# `isosurf info` on NetCDF files and Zarr stores (issue 26): the variables with
# their shape, dimension names, type, chunks, compression, time steps and
# attributes, as netCDF4-python (and zarr-python, for the compressor) reads
# the same file; the human listing; a file with several volumes, or a time
# series without --time, is listed, not described.
# Usage: bash test_info_variables.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
need_netcdf

"$PY" - "$T" "$HAVE_ZARR" <<'PY'
import sys, numpy as np, netCDF4
t, have_zarr = sys.argv[1], sys.argv[2] == '1'
v = np.arange(5 * 6 * 7, dtype=np.float32).reshape(5, 6, 7)
with netCDF4.Dataset(t + '/many.nc', 'w') as d:
    d.title = 'global attributes are not listed'
    for n, k in (('time', 3), ('z', 5), ('y', 6), ('x', 7)):
        d.createDimension(n, k)
    c = d.createVariable('x', 'f8', ('x',))
    c[:] = 0.25 * np.arange(7)
    c.units = 'm'
    a = d.createVariable('temp', 'f4', ('time', 'z', 'y', 'x'), zlib=True, complevel=6,
                         shuffle=True, chunksizes=(1, 5, 3, 7))
    a[:] = np.stack([v, v + 1, v + 2])
    a.units = 'K'
    a.long_name = 'air temperature'
    a.valid_range = np.array([0.0, 500.0], dtype=np.float32)
    b = d.createVariable('rho', 'i2', ('z', 'y', 'x'), zlib=True, shuffle=False, complevel=1)
    b[:] = v.astype(np.int16)
    b.scale_factor = 0.5
    d.createVariable('mask', 'u1', ('z', 'y', 'x'))[:] = 1
    d.createVariable('label', 'S1', ('x',))
with netCDF4.Dataset(t + '/series.nc', 'w') as d:
    for n, k in (('time', 2), ('z', 5), ('y', 6), ('x', 7)):
        d.createDimension(n, k)
    d.createVariable('temp', 'f4', ('time', 'z', 'y', 'x'))[:] = np.stack([v, v])
if have_zarr:
    import zarr, numcodecs
    g = zarr.open_group(t + '/c.zarr', mode='w')
    a = g.create_dataset('temp', data=v, chunks=(2, 6, 7), compressor=numcodecs.Zlib(level=1))
    a.attrs['_ARRAY_DIMENSIONS'] = ['z', 'y', 'x']
    a.attrs['units'] = 'K'
    a = g.create_dataset('raw', data=v, chunks=(5, 3, 7), compressor=None)
    a.attrs['_ARRAY_DIMENSIONS'] = ['z', 'y', 'x']
PY
[ -f "$T/many.nc" ] || { echo "FAIL: netCDF4 wrote no files"; exit 1; }

# compare FILE: the JSON of `info FILE --json` ($T/out) against netCDF4-python
compare() {
    if "$PY" - "$1" "$T/out" <<'PY'; then pass; else fail "info --json of $1 differs from netCDF4-python"; fi
import sys, json, numpy as np, netCDF4, os
path, out = sys.argv[1], json.load(open(sys.argv[2]))
name = 'file://' + os.path.abspath(path) + '#mode=zarr,file' if path.endswith('.zarr') else path
names = {'int8': 'i8', 'int16': 'i16', 'int32': 'i32', 'float32': 'f32', 'float64': 'f64',
         'uint8': 'u8', 'uint16': 'u16', 'uint32': 'u32', 'int64': 'i64', 'uint64': 'u64',
         '|S1': 'text'}
bad = []
with netCDF4.Dataset(name) as d:
    got = {x['name']: x for x in out['variables']}
    if sorted(got) != sorted(d.variables):
        bad.append('names %s vs %s' % (sorted(got), sorted(d.variables)))
    for n, var in d.variables.items():
        x = got.get(n)
        if x is None:
            continue
        want = {'shape': list(var.shape), 'dims': list(var.dimensions),
                'dtype': names.get(str(var.dtype), str(var.dtype))}
        ch = var.chunking()
        want['chunks'] = None if ch == 'contiguous' or ch is None else list(ch)
        f = var.filters() or {}
        if path.endswith('.zarr'):
            meta = json.load(open(os.path.join(path, n, '.zarray')))
            want['compression'] = meta['compressor']['id'] if meta['compressor'] else ''
        else:
            want['compression'] = ('shuffle+' if f.get('shuffle') else '') + \
                ('zlib(%d)' % f['complevel'] if f.get('zlib') else '')
        numeric = var.dtype.kind in 'iuf'
        want['time_steps'] = var.shape[0] if numeric and var.ndim == 4 else 0
        want['volume'] = numeric and var.ndim == 3
        want['coordinate'] = var.ndim == 1 and var.dimensions[0] == n
        attrs = {}
        for a in var.ncattrs():
            val = var.getncattr(a)
            attrs[a] = val if isinstance(val, str) else [float(q) for q in np.atleast_1d(val)]
        want['attributes'] = attrs
        for k, w in want.items():
            if x[k] != w:
                bad.append('%s.%s: %r, netCDF4 %r' % (n, k, x[k], w))
if bad:
    print('\n'.join(bad), file=sys.stderr)
    sys.exit(1)
PY
}

run info "$T/many.nc" --json
expect_rc 0 "info many.nc --json"
jcheck "several volumes: listed, not described" 'd["format"] == "netcdf" and "dims" not in d and len(d["variables"]) == 5'
compare "$T/many.nc"
run info "$T/many.nc"
expect_rc 0 "info many.nc"
grep -q '^  temp  time=3 x z=5 x y=6 x x=7 f32, chunks 1 x 5 x 3 x 7, shuffle+zlib(6), time series of 3 steps$' "$T/out" && pass || fail "human listing of temp: $(cat "$T/out")"
grep -q '^      long_name = "air temperature"$' "$T/out" && pass || fail "human listing of an attribute"
grep -q '^      valid_range = 0, 500$' "$T/out" && pass || fail "human listing of a numeric attribute"
run info "$T/many.nc" --var rho --json
expect_rc 0 "info --var rho"
jcheck "a named volume is described, with the list" 'd["dims"] == [7, 6, 5] and d["dtype"] == "i16" and d["value_scale"] == 0.5 and len(d["variables"]) == 5'
run info "$T/series.nc" --json
expect_rc 0 "info series.nc"
jcheck "a time series without --time: listed" '"dims" not in d and d["variables"][0]["time_steps"] == 2'
run info "$T/series.nc" --time 1 --json
jcheck "a time series with --time: described" 'd["dims"] == [7, 6, 5] and d["max"] == 209'
if [ "$HAVE_ZARR" = 1 ]; then
    run info "$T/c.zarr" --json
    expect_rc 0 "info c.zarr --json"
    compare "$T/c.zarr"
    jcheck "a Zarr compressor named" '[x["compression"] for x in d["variables"] if x["name"] == "temp"] == ["zlib"]'
else
    echo "note: python3-zarr missing; the Zarr checks were skipped"
fi
run info "$T/nope.nc"
expect_rc 1 "info of a missing file"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
