#!/usr/bin/env bash
# Time steps (issue 26): 4-D NetCDF-4, Zarr and HDF5 variables (t, z, y, x)
# and 4-D NIfTI (.nii, .nii.gz; dim[4] steps), written here by netCDF4-python,
# zarr-python, h5py and nibabel. `--time T` gives the mesh of the .npy of
# step T alone; `--time all` writes OUT-tNNN.EXT for every step from one
# open, each the mesh of that step's .npy, also read slab by slab (--slab);
# a 4-D input without --time, a step past the last and --time on a 3-D input
# fail with exit 1 and a message naming the file.
# Usage: bash test_time.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
need_netcdf
HAVE=$("$PY" - <<'PY'
have = []
for m in ('h5py', 'zarr', 'nibabel'):
    try:
        __import__(m)
        have.append(m)
    except ImportError:
        pass
print(' '.join(have))
PY
)

"$PY" - "$T" "$HAVE" <<'PY'
import sys, numpy as np, netCDF4
t, have = sys.argv[1], sys.argv[2].split()
z, y, x = np.mgrid[0:13, 0:11, 0:12].astype(np.float64)
steps = []
for k in range(4):  # a sphere that moves and grows
    r = np.sqrt((x - 5 - 0.5 * k) ** 2 + (y - 5) ** 2 + (z - 6) ** 2)
    steps.append((r * 4 - 2 * k).astype(np.float32))
    np.save(t + '/s%d.npy' % k, steps[k])
series = np.stack(steps)  # (t, z, y, x)
with netCDF4.Dataset(t + '/ts.nc', 'w') as d:
    for n, k in zip(('time', 'z', 'y', 'x'), series.shape):
        d.createDimension(n, k)
    d.createVariable('time', 'f8', ('time',))[:] = [0, 6, 12, 18]
    d.createVariable('x', 'f8', ('x',))[:] = 0.5 * np.arange(12)
    a = d.createVariable('temp', 'f4', ('time', 'z', 'y', 'x'), zlib=True,
                         chunksizes=(1, 4, 11, 12))
    a[:] = series
    d.createVariable('flat', 'f4', ('z', 'y', 'x'))[:] = steps[0]
if 'h5py' in have:
    import h5py
    with h5py.File(t + '/ts.h5', 'w') as f:
        f.create_dataset('series', data=series, chunks=(1, 5, 11, 12), compression='gzip')
if 'zarr' in have:
    import zarr
    g = zarr.open_group(t + '/ts.zarr', mode='w')
    a = g.create_dataset('temp', data=series, chunks=(1, 5, 11, 12), compressor=None)
    a.attrs['_ARRAY_DIMENSIONS'] = ['time', 'z', 'y', 'x']
if 'nibabel' in have:
    import nibabel as nib
    img = nib.Nifti1Image(series.transpose(3, 2, 1, 0).copy(), np.eye(4))  # x, y, z, t
    nib.save(img, t + '/ts.nii')
    nib.save(img, t + '/ts.nii.gz')
    for k in range(4):  # each step alone, as a 3-D image of the same header
        nib.save(nib.Nifti1Image(series[k].transpose(2, 1, 0).copy(), np.eye(4)),
                 t + '/s%d.nii' % k)
PY
[ -f "$T/ts.nc" ] || { echo "FAIL: netCDF4 wrote no files"; exit 1; }

# expect_steps DESC PREFIX EXT SPACING: PREFIX-tNNN.ply are the meshes of
# each step alone, $T/sN.EXT, with --spacing SPACING
expect_steps() {
    local desc=$1 prefix=$2 ext=$3 spacing=$4
    for k in 0 1 2 3; do
        run extract "$T/s$k.$ext" -l 30 -o "$T/n$k-$ext.ply" --spacing "$spacing" --quiet
        same_file "$prefix-t00$k.ply" "$T/n$k-$ext.ply" "$desc: step $k"
    done
    no_file "$prefix-t004.ply" "$desc: no fifth step"
}

run extract "$T/ts.nc" --var temp --time all -l 30 -o "$T/nc.ply" --quiet
expect_rc 0 "NetCDF --time all"
expect_steps "NetCDF --time all" "$T/nc" npy 0.5,1,1
run extract "$T/ts.nc" --var temp --time all -l 30 -o "$T/ncs.ply" --slab 3 --quiet
expect_rc 0 "NetCDF --time all --slab 3"
expect_steps "NetCDF --time all --slab 3" "$T/ncs" npy 0.5,1,1
run extract "$T/ts.nc" --var temp --time 2 -l 30 -o "$T/nc2.ply" --quiet
expect_rc 0 "NetCDF --time 2"
same_file "$T/nc2.ply" "$T/n2-npy.ply" "NetCDF --time 2"
run extract "$T/ts.nc" --var temp --time 3 -l 30 -o "$T/nc3.ply" --slab 4 --quiet
same_file "$T/nc3.ply" "$T/n3-npy.ply" "NetCDF --time 3 --slab 4"
run extract "$T/ts.nc" --var temp --time all -l 30 -o "$T/ncj.ply" --json
expect_rc 0 "NetCDF --time all --json"
jcheck "--json lists the steps' files" 'd["dims"] == [12, 11, 13] and [l["output"] for l in d["levels"]] == ["'"$T"'/ncj-t%03d.ply" % k for k in range(4)]'

if [[ " $HAVE " == *" h5py "* ]]; then
    run extract "$T/ts.h5:/series" --time all -l 30 -o "$T/h5.ply" --quiet
    expect_rc 0 "HDF5 --time all"
    expect_steps "HDF5 --time all" "$T/h5" npy 1,1,1
    run extract "$T/ts.h5" --dataset /series --time 1 -l 30 -o "$T/h51.ply" --slab 2 --quiet
    same_file "$T/h51.ply" "$T/n1-npy.ply" "HDF5 --time 1 --slab 2"
    run extract "$T/ts.h5:/series" -l 30 -o "$T/bad.ply" --quiet
    expect_rc 1 "HDF5 4-D without --time"
    err_is "HDF5 4-D without --time" "isosurf: $T/ts.h5:/series: dataset /series has 4 time steps (dims t, z, y, x); choose one with --time T (0..3) or --time all"
else
    echo "note: python3-h5py missing; the HDF5 checks were skipped"
fi
if [[ " $HAVE " == *" zarr "* ]]; then
    run extract "$T/ts.zarr" --var temp --time all -l 30 -o "$T/z.ply" --quiet
    expect_rc 0 "Zarr --time all"
    expect_steps "Zarr --time all" "$T/z" npy 1,1,1
else
    echo "note: python3-zarr missing; the Zarr checks were skipped"
fi
if [[ " $HAVE " == *" nibabel "* ]]; then
    for f in ts.nii ts.nii.gz; do
        run extract "$T/$f" --time all -l 30 -o "$T/$f.ply" --quiet
        expect_rc 0 "NIfTI $f --time all"
        expect_steps "NIfTI $f --time all" "$T/$f" nii 1,1,1
        run extract "$T/$f" --time all -l 30 -o "$T/$f-s.ply" --slab 3 --quiet
        expect_steps "NIfTI $f --time all --slab 3" "$T/$f-s" nii 1,1,1
        run extract "$T/$f" --time 2 -l 30 -o "$T/$f-2.ply" --quiet
        same_file "$T/$f-2.ply" "$T/n2-nii.ply" "NIfTI $f --time 2"
    done
    run extract "$T/ts.nii.gz" -l 30 -o "$T/bad.ply" --quiet
    expect_rc 1 "NIfTI 4-D without --time"
    err_is "NIfTI 4-D without --time" "isosurf: $T/ts.nii.gz: 4-D volume with 4 time points (dim[4]); choose one with --time T (0..3) or --time all"
else
    echo "note: python3-nibabel missing; the NIfTI checks were skipped"
fi

bad "4-D without --time" "isosurf: $T/ts.nc: variable temp has 4 time steps (dims t, z, y, x); choose one with --time T (0..3) or --time all" "$T/ts.nc" --var temp
bad "a step past the last" "isosurf: $T/ts.nc: variable temp: time step 4 is past its 4 steps (0..3)" "$T/ts.nc" --var temp --time 4
bad "--time on a 3-D variable" "isosurf: $T/ts.nc: variable flat has no time axis (3-D); a time step needs 4 dimensions (t, z, y, x)" "$T/ts.nc" --var flat --time 0
bad "--time all on a 3-D variable" "isosurf: $T/ts.nc: variable flat has no time axis (3-D); a time step needs 4 dimensions (t, z, y, x)" "$T/ts.nc" --var flat --time all
bad "--time on a .npy" "isosurf: $T/s0.npy: a time step was asked for, but npy files have no time axis (NetCDF, Zarr, HDF5 and NIfTI inputs do)" "$T/s0.npy" --time 1
run extract "$T/ts.nc" --var temp --time soon -l 30 -o "$T/bad.ply"
expect_rc 2 "--time soon"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
