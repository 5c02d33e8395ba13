#!/usr/bin/env bash
# The HDF5 reader (issue 26): datasets written here by h5py give the same
# mesh as the .npy of the same array, for every numeric type, layout and
# filter; element_size_um gives the spacing; FILE.h5:/PATH and --dataset name
# the same dataset; `info` lists the datasets; slab-by-slab reading (--slab)
# gives the same bytes as the whole read; bad input fails with exit 1 and a
# message naming the file and the field, leaving no output.
# Usage: bash test_hdf5.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
need_python h5py

"$PY" - "$T" <<'PY'
import sys, numpy as np, h5py
t = sys.argv[1]
z, y, x = np.mgrid[0:23, 0:19, 0:21].astype(np.float64)
r = np.sqrt((x - 10) ** 2 + (y - 9.5) ** 2 + (z - 11) ** 2)  # shape (nz, ny, nx)
v = (r * 4).astype(np.float32)
np.save(t + '/f32.npy', v)
np.save(t + '/f64.npy', v.astype(np.float64))
ints = {'u8': np.uint8, 'i8': np.int8, 'u16': np.uint16, 'i16': np.int16, 'u32': np.uint32,
        'i32': np.int32}
for k, d in ints.items():
    np.save(t + '/%s.npy' % k, np.clip(r * 4, 0, 120).astype(d))
np.save(t + '/i64.npy', np.clip(r * 4, 0, 120).astype(np.int64).astype(np.float64))
np.save(t + '/f16.npy', v.astype(np.float16).astype(np.float32))
with h5py.File(t + '/a.h5', 'w') as f:
    g = f.create_group('grp')
    d = g.create_dataset('vol', data=v, chunks=(5, 8, 7), compression='gzip', shuffle=True)
    d.attrs['element_size_um'] = np.array([2.0, 1.5, 0.5])
    f.create_dataset('contiguous', data=v)
    f.create_dataset('fletcher', data=v, chunks=(8, 19, 21), fletcher32=True,
                     compression='gzip', compression_opts=9)
    f.create_dataset('scaleoffset', data=np.clip(r * 4, 0, 120).astype(np.int32), chunks=True,
                     scaleoffset=0)
    for k, dt in ints.items():
        f.create_dataset('types/' + k, data=np.clip(r * 4, 0, 120).astype(dt), chunks=(4, 19, 21),
                         compression='gzip')
    f.create_dataset('types/i64', data=np.clip(r * 4, 0, 120).astype(np.int64))
    f.create_dataset('types/f16', data=v.astype(np.float16))
    f.create_dataset('types/f64', data=v.astype(np.float64), chunks=(23, 1, 21))
    f.create_dataset('flat', data=np.zeros((4, 5)))
    f.create_dataset('five', data=np.zeros((2, 2, 2, 2, 2)))
    f.create_dataset('names', data=np.array([b'ab', b'cd']))
    f.create_dataset('pairs', data=np.zeros((3, 3, 3), dtype=[('a', 'f4'), ('b', 'i4')]))
    f.create_dataset('lzf', data=v, chunks=(8, 8, 8), compression='lzf')
with h5py.File(t + '/one.h5', 'w') as f:
    f.create_dataset('only', data=v, chunks=(6, 6, 6), compression='gzip')
    f.create_dataset('flat', data=np.zeros((4, 5)))
with h5py.File(t + '/corrupt.h5', 'w') as f:
    f.create_dataset('vol', data=v, chunks=(23, 19, 21), compression='gzip')
with h5py.File(t + '/corrupt.h5', 'r') as f:
    info = f['vol'].id.get_chunk_info(0)
with open(t + '/corrupt.h5', 'r+b') as f:  # the chunk's deflate data, garbled
    f.seek(info.byte_offset + info.size // 2)
    f.write(b'\xff' * 64)
PY
[ -f "$T/a.h5" ] || { echo "FAIL: h5py wrote no files"; exit 1; }

# Same mesh as the .npy of the same array (spacing for element_size_um).
run extract "$T/a.h5:/grp/vol" -l 30 -o "$T/h.ply" --quiet
expect_rc 0 "extract FILE:/grp/vol"
run extract "$T/f32.npy" -l 30 -o "$T/n.ply" --spacing 0.5,1.5,2 --quiet
expect_rc 0 "extract npy"
same_file "$T/h.ply" "$T/n.ply" "chunked shuffle+gzip f32 with element_size_um"
run extract "$T/a.h5" --dataset grp/vol -l 30 -o "$T/d.ply" --quiet
same_file "$T/h.ply" "$T/d.ply" "--dataset grp/vol"
run extract "$T/f32.npy" -l 30 -o "$T/n1.ply" --quiet
for ds in contiguous fletcher; do
    run extract "$T/a.h5:/$ds" -l 30 -o "$T/$ds.ply" --quiet
    expect_rc 0 "extract /$ds"
    same_file "$T/$ds.ply" "$T/n1.ply" "/$ds"
done
for k in u8 i8 u16 i16 u32 i32 i64 f16 f64; do
    run extract "$T/a.h5:/types/$k" -l 30 -m mc -o "$T/t-$k.ply" --quiet
    expect_rc 0 "extract /types/$k"
    run extract "$T/$k.npy" -l 30 -m mc -o "$T/n-$k.ply" --quiet
    same_file "$T/t-$k.ply" "$T/n-$k.ply" "type $k"
done
run extract "$T/a.h5:/scaleoffset" -l 30 -m mc -o "$T/so.ply" --quiet
same_file "$T/so.ply" "$T/n-i32.ply" "scaleoffset filter"
# The only 3-D dataset is taken without a name.
run extract "$T/one.h5" -l 30 -o "$T/one.ply" --quiet
expect_rc 0 "the only volume"
same_file "$T/one.ply" "$T/n1.ply" "the only volume"

# Slab by slab: the same bytes, every method, PLY streamed and STL.
for m in mc mc33 mt sn dc mdc; do
    run extract "$T/a.h5:/grp/vol" -l 30 -m $m -o "$T/w-$m.ply" --quiet
    run extract "$T/a.h5:/grp/vol" -l 30 -m $m -o "$T/s-$m.ply" --slab 4 --quiet
    expect_rc 0 "--slab 4 -m $m"
    same_file "$T/w-$m.ply" "$T/s-$m.ply" "--slab 4 -m $m"
done
run extract "$T/a.h5:/types/u8" -l 30 -o "$T/w.stl" --quiet
run extract "$T/a.h5:/types/u8" -l 30 -o "$T/s.stl" --slab 3 --quiet
same_file "$T/w.stl" "$T/s.stl" "--slab 3, STL"
# gzip NIfTI and NRRD, .npy: the same source.
run field gyroid:30 -o "$T/g.nii.gz" --quiet
run field gyroid:30 -o "$T/g.nrrd" --gzip --quiet
for f in g.nii.gz g.nrrd f32.npy; do
    run extract "$T/$f" -l 0.5 -o "$T/w-$f.ply" --quiet
    run extract "$T/$f" -l 0.5 -o "$T/s-$f.ply" --slab 5 --quiet
    expect_rc 0 "--slab 5 $f"
    same_file "$T/w-$f.ply" "$T/s-$f.ply" "--slab 5 $f"
done
run extract "$T/a.h5:/grp/vol" -o "$T/x.ply" --slab 4
expect_rc 1 "--slab without -l"
err_is "--slab without -l" "isosurf: $T/a.h5:/grp/vol: read slab by slab (--slab, or larger than half the memory limit): give one level with -l (the Otsu level needs the whole volume)"

# info lists the datasets.
run info "$T/a.h5" --json
expect_rc 0 "info --json"
jcheck "info names hdf5" 'd["format"] == "hdf5" and "dims" not in d'
jcheck "info lists /grp/vol" '[x for x in d["datasets"] if x["path"] == "/grp/vol" and x["shape"] == [23, 19, 21] and x["dtype"] == "f32" and x["chunks"] == [5, 8, 7] and x["compression"] == "shuffle+gzip" and x["volume"] and x["element_size_um"] == [2, 1.5, 0.5]]'
jcheck "info: /flat is no volume" '[x for x in d["datasets"] if x["path"] == "/flat" and x["shape"] == [4, 5] and not x["volume"] and x["chunks"] is None]'
jcheck "info: types" 'sorted(x["dtype"] for x in d["datasets"] if x["path"].startswith("/types/")) == sorted(["u8", "i8", "u16", "i16", "u32", "i32", "i64", "f16", "f64"])'
jcheck "info: string, compound" '{x["path"]: x["dtype"] for x in d["datasets"]}["/names"] == "string" and {x["path"]: x["dtype"] for x in d["datasets"]}["/pairs"] == "compound"'
run info "$T/a.h5:/grp/vol" --json
jcheck "info FILE:/grp/vol describes it" 'd["dims"] == [21, 19, 23] and d["spacing"] == [0.5, 1.5, 2] and d["dtype"] == "f32" and len(d["datasets"]) > 10'
run info "$T/a.h5"
expect_rc 0 "info human"
if grep -q '^  /grp/vol  23 x 19 x 21 f32, chunks 5 x 8 x 7, shuffle+gzip$' "$T/out"; then pass; else fail "info human listing: $(head -c 400 "$T/out")"; fi

# Bad input: exit 1, the file and the field named, no output left.
A=$T/a.h5
LIST="/compact, /contiguous, /fletcher, /five, /flat, /grp/vol, /lzf, /names, /pairs, ..."
LIST=$("$PY" -c "
import h5py, sys
n = []
h5py.File(sys.argv[1], 'r').visititems(lambda k, o: n.append('/' + k) if isinstance(o, h5py.Dataset) else None)
print(', '.join(n[:8]) + (', ...' if len(n) > 8 else ''))" "$A")
bad "no such dataset" "isosurf: $A:/nope: no dataset /nope (datasets: $LIST)" "$A:/nope"
bad "no such dataset (--dataset)" "isosurf: $A: no dataset /grp/nope (datasets: $LIST)" "$A" --dataset /grp/nope
bad "a group" "isosurf: $A:/grp: /grp is a group, not a dataset" "$A:/grp"
bad "2-D" "isosurf: $A:/flat: dataset /flat has 2 dimensions; a volume needs 3 (z, y, x), or 4 (t, z, y, x) with a time step" "$A:/flat"
bad "5-D" "isosurf: $A:/five: dataset /five has 5 dimensions; a volume needs 3 (z, y, x), or 4 (t, z, y, x) with a time step" "$A:/five"
bad "string" "isosurf: $A:/names: dataset /names: its type is string, not numbers" "$A:/names"
bad "compound" "isosurf: $A:/pairs: dataset /pairs: its type is compound, not numbers" "$A:/pairs"
bad "several volumes" "isosurf: $A: 14 3-D datasets; name one as $A:/PATH or with --dataset (datasets: $LIST)" "$A"
run extract "$A:/lzf" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "a filter libhdf5 lacks (lzf)"
err_is "lzf" "isosurf: $A:/lzf: dataset /lzf: cannot read planes 0..7 (data pipeline read failed: required filter 'lzf' is not registered)"
no_file "$T/bad.ply" "lzf"
run extract "$T/corrupt.h5" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "a garbled chunk"
err_is "garbled chunk" "isosurf: $T/corrupt.h5: dataset /vol: cannot read planes 0..22 (filter returned failure during read: inflate() failed)"
no_file "$T/bad.ply" "garbled chunk"
run extract "$T/corrupt.h5" -l 30 -o "$T/bad.ply" --slab 4 --quiet
expect_rc 1 "a garbled chunk, slab by slab"
err_is "garbled chunk, slab" "isosurf: $T/corrupt.h5: dataset /vol: cannot read planes 0..6 (filter returned failure during read: inflate() failed)"
no_file "$T/bad.ply" "garbled chunk, slab"
head -c 3000 "$A" > "$T/cut.h5"
run extract "$T/cut.h5:/grp/vol" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "truncated file"
grep_err "truncated file" "^isosurf: $T/cut.h5:/grp/vol: $T/cut.h5: not a readable HDF5 file (unable to read superblock: truncated file: eof = 3000, sblock->base_addr = 0, stored_eof = [0-9]*)$"
no_file "$T/bad.ply" "truncated"
printf 'not hdf5 at all' > "$T/junk.h5"
bad "not HDF5" "isosurf: $T/junk.h5: not a readable HDF5 file (unable to read superblock: file signature not found)" "$T/junk.h5"
# Without libhdf5: UNSUPPORTED, with the reason.
ISOSURF_HDF5_LIBRARY=/nonexistent/libhdf5.so run extract "$A:/grp/vol" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "no libhdf5"
err_is "no libhdf5" "isosurf: $A:/grp/vol: HDF5 support did not load (/nonexistent/libhdf5.so: cannot open shared object file: No such file or directory)"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
