#!/usr/bin/env bash
# isosurf-mpi on files, each rank reading only its planes: the ch2 MRI as
# uncompressed NIfTI (oriented: the world map and the SPACE comment), a
# random volume whose rank borders cut mc33 tunnels and ambiguous faces
# (.npy), NRRD and raw (little and big endian, with an offset): the bytes
# of `isosurf extract`.
. "$(dirname "$0")/lib.sh"
CH2=/usr/share/mricron/templates/ch2.nii.gz
python3 - "$CH2" <<'PY'
import gzip, shutil, sys, struct, random
if len(sys.argv) > 1:
    try:
        shutil.copyfileobj(gzip.open(sys.argv[1]), open("ch2.nii", "wb"))
    except OSError:
        pass
# Random samples in [-1, 1]: nearly every cell crossed, ambiguous faces,
# tunnels and interior vertices in most cells, so every rank border cuts
# them. A C-order .npy of shape (29, 20, 24): nz 29, ny 20, nx 24.
random.seed(5)
nz, ny, nx = 29, 20, 24
head = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, %d, %d), }" % (nz, ny, nx)
head += " " * (117 - len(head)) + "\n"
with open("tunnels.npy", "wb") as f:
    f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(head)) + head.encode())
    f.write(struct.pack("<%df" % (nx * ny * nz),
                        *[random.uniform(-1, 1) for _ in range(nx * ny * nz)]))
# The same samples big endian after a 40-byte preamble, as raw.
data = open("tunnels.npy", "rb").read()[128:]
vals = struct.unpack("<%df" % (nx * ny * nz), data)
with open("tunnels_be.raw", "wb") as f:
    f.write(b"P" * 40 + struct.pack(">%df" % (nx * ny * nz), *vals))
PY
"$ONE_TOOL" field metaballs:37 -o balls.nrrd -q
"$ONE_TOOL" field gyroid:31 -o gyroid.raw -q
for m in mc33 mc mt; do
    same "tunnels.npy -l 0 -m $m --threads 1" "1 2 3 4 7"
    same "tunnels.npy -l 0.3 -m $m --threads 2 --no-normals" "3"
done
for m in sn dc mdc; do
    same "tunnels.npy -l 0 -m $m --threads 1" "2 3 7"
done
same "balls.nrrd -l 0.5 --threads 1" "2 4"
same "gyroid.raw --dims 31,31,31 --type f32 -l 0 --threads 1 -m mt" "3"
same "tunnels_be.raw --dims 24,20,29 --type f32 --endian big --offset 40 -l 0 --threads 1" "2 7"
if [ -f ch2.nii ]; then
    same "ch2.nii -l 80 -m mc33 --threads 1" "1 2 3 4 7"
    same "ch2.nii -l 80 -m mc --threads 1" "3 7"
    same "ch2.nii -l 80 -m mt --threads 1" "2 4"
    same "ch2.nii -l 80 --threads 2" "2"
    same "ch2.nii -l 80 -m sn --threads 1" "3"
    same "ch2.nii -l 80 -m dc --threads 1" "2 7"
    same "ch2.nii -l 80 -m mdc --threads 2" "4"
    same "ch2.nii -l 80 --threads 1 --no-normals --world-convention ras" "3"
    same "ch2.nii -l 80 --threads 1 --space index" "3"
else
    echo "note: $CH2 not found (scripts/setup-deps installs mricron-data); ch2 skipped"
fi
finish
