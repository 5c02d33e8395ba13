#!/usr/bin/env bash
# Larger than memory (issue 26): an N^3 uint8 chunked-gzip HDF5 dataset (and
# the same samples as a .nii.gz) extracted inside a memory cgroup of LIMIT
# MiB, less than the samples need, gives the same bytes as the unlimited run
# (which reads the volume whole). Skipped (77) where no memory cgroup can be
# made (not root, no cgroup v2 memory controller or v1 memory hierarchy) or
# h5py is missing.
# Usage: bash test_slab_memory.sh PATH_TO_ISOSURF TMPDIR [N [LIMIT_MIB]]
#   ctest: N 512 (128 MiB of samples) in 96 MiB; bench/slab_memory.sh: 1024 in 256.
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
need_python h5py
if sanitized; then
    echo "SKIP: an AddressSanitizer build: its shadow memory does not fit the cgroup"
    exit 77
fi
N=${3:-512}
LIMIT=${4:-96}

# A fresh memory cgroup; its folder in $CG and the file that caps it in $CG_MAX.
CG=
if [ "$(id -u)" = 0 ] && grep -qw memory /sys/fs/cgroup/cgroup.controllers 2>/dev/null; then
    grep -qw memory /sys/fs/cgroup/cgroup.subtree_control 2>/dev/null ||
        echo +memory > /sys/fs/cgroup/cgroup.subtree_control 2>/dev/null
    CG=/sys/fs/cgroup/isosurf-slab-$$
    CG_MAX=memory.max
    CG_SWAP=memory.swap.max
elif [ "$(id -u)" = 0 ] && [ -d /sys/fs/cgroup/memory ]; then
    CG=/sys/fs/cgroup/memory/isosurf-slab-$$
    CG_MAX=memory.limit_in_bytes
    CG_SWAP=memory.memsw.limit_in_bytes
fi
if [ -z "$CG" ] || ! mkdir "$CG" 2>/dev/null || ! echo $((LIMIT << 20)) > "$CG/$CG_MAX" 2>/dev/null; then
    [ -n "$CG" ] && rmdir "$CG" 2>/dev/null
    echo "SKIP: cannot make a memory cgroup here (needs root and a cgroup memory controller)"
    exit 77
fi
echo $((LIMIT << 20)) > "$CG/$CG_SWAP" 2>/dev/null # no swapping out of the limit
trap 'rmdir "$CG" 2>/dev/null' EXIT

"$PY" - "$T" "$N" <<'PY'
import gzip, struct, sys, numpy as np, h5py
t, n = sys.argv[1], int(sys.argv[2])
y, x = np.mgrid[0:n, 0:n].astype(np.float32)
c = n / 2.0
hdr = bytearray(352)  # NIfTI-1, uint8, n^3, spacing 1, no orientation
struct.pack_into('<i', hdr, 0, 348)
struct.pack_into('<8h', hdr, 40, 3, n, n, n, 1, 1, 1, 1)
struct.pack_into('<hh', hdr, 70, 2, 8)  # datatype DT_UINT8, bitpix
struct.pack_into('<8f', hdr, 76, 1, 1, 1, 1, 1, 1, 1, 1)
struct.pack_into('<f', hdr, 108, 352)  # vox_offset
struct.pack_into('<f', hdr, 112, 1)    # scl_slope
hdr[344:348] = b'n+1\0'
with h5py.File(t + '/big.h5', 'w') as f, gzip.open(t + '/big.nii.gz', 'wb', compresslevel=1) as g:
    g.write(bytes(hdr))
    d = f.create_dataset('vol', shape=(n, n, n), dtype='uint8', chunks=(64, 64, 64),
                         compression='gzip', compression_opts=1)
    for z0 in range(0, n, 64):
        z = np.arange(z0, min(z0 + 64, n), dtype=np.float32)[:, None, None]
        r = np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2) + 8 * np.sin(x / 23.0) * np.cos(z / 17.0)
        s = np.clip(r * (255.0 / n), 0, 255).astype(np.uint8)
        d[z0:z0 + len(z)] = s
        g.write(s.tobytes())
PY
[ -f "$T/big.h5" ] || { echo "FAIL: h5py wrote nothing"; exit 1; }

TIME=
[ -x /usr/bin/time ] && TIME="/usr/bin/time -f %M"
for f in big.h5 big.nii.gz; do
    run extract "$T/$f" -l 100 -o "$T/whole.ply" --quiet --no-sync
    expect_rc 0 "$f unlimited"
    # In the cgroup; the limit told to isosurf too (MemAvailable ignores cgroups).
    ( echo $BASHPID > "$CG/cgroup.procs" &&
      exec $TIME "$BIN" extract "$T/$f" -l 100 -o "$T/slab.ply" --max-memory ${LIMIT}M --no-sync ) \
        >"$T/out" 2>"$T/err"
    rc=$?
    expect_rc 0 "$f in a $LIMIT MiB cgroup"
    same_file "$T/whole.ply" "$T/slab.ply" "$f: slab by slab in $LIMIT MiB vs whole"
    echo "$f: ${N}^3 u8 ($(( N * N * N >> 20 )) MiB of samples) in a $LIMIT MiB cgroup:" \
         "exit $rc, peak RSS $(( $(tail -1 "$T/err" 2>/dev/null | grep -o '^[0-9]*$' || echo 0) >> 10 )) MiB," \
         "$(grep -o '[0-9]* vertices, [0-9]* triangles' "$T/err")"
    rm -f "$T/whole.ply" "$T/slab.ply"
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
