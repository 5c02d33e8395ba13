#!/usr/bin/env bash
# SEG-Y through segyio (issue 26): post-stack cubes written here by segyio
# (segyio.tools.from_array and segyio.create, inline- and crossline-sorted;
# IEEE and IBM floats) and by hand (32-, 16- and 8-bit integers) give the same mesh as the .npy
# of the same inline x crossline x sample array, with the spacing the trace
# headers give (sample interval, CDP positions with their scalar); --slab
# gives the same bytes; bad input fails with exit 1 and a message naming the
# file and the problem.
# Usage: bash test_segy.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
need_python segyio

"$PY" - "$T" <<'PY' >/dev/null
import sys, math, numpy as np, segyio
from segyio import TraceField as F
t = sys.argv[1]
il, xl, ns = 9, 11, 13
z, y, x = np.mgrid[0:il, 0:xl, 0:ns].astype(np.float64)
r = np.sqrt((x - 6) ** 2 + (y - 5) ** 2 + (z - 4.5) ** 2)
v = np.round(r * 4).astype(np.float32)  # integers: exact in IBM floats too
np.save(t + '/v.npy', v)
np.save(t + '/v16.npy', v.astype(np.int16))
np.save(t + '/v8.npy', v.astype(np.int8))
segyio.tools.from_array(t + '/ieee.sgy', v, format=5, dt=2000)
segyio.tools.from_array(t + '/ibm.segy', v, format=1, dt=2000)
np.save(t + '/v32.npy', v.astype(np.int32))

def by_hand(path, data, code, dt=2000):
    # integer samples, written here byte by byte (segyio 1.8.3's own writer
    # sizes 1- and 2-byte traces wrongly): SEG-Y rev 1, big endian
    import struct
    n_il, n_xl, n = data.shape
    with open(path, 'wb') as f:
        f.write(b'\x40' * 3200)
        b = bytearray(400)
        struct.pack_into('>hhh', b, 3216 - 3200, dt, 0, n)  # interval, orig, samples
        struct.pack_into('>h', b, 3224 - 3200, code)
        f.write(b)
        k = 0
        for i in range(n_il):
            for j in range(n_xl):
                h = bytearray(240)
                struct.pack_into('>i', h, 188, 10 + i)
                struct.pack_into('>i', h, 192, 20 + j)
                struct.pack_into('>hh', h, 114, n, dt)
                f.write(h)
                f.write(data[i, j].astype('>' + data.dtype.str[1:]).tobytes())
                k += 1
by_hand(t + '/i16.sgy', v.astype(np.int16), 3)
by_hand(t + '/i8.sgy', v.astype(np.int8), 8)
by_hand(t + '/i32.sgy', v.astype(np.int32), 2)

def cube(path, sorting, ilines, xlines, order=None, dt=4000, delrt=0, cdp=None, data=v,
         skip=None, tweak=None):
    """A cube by segyio.create; cdp(i, j) -> (x, y) in centimetres (scalar -100)."""
    spec = segyio.spec()
    spec.format = 5
    spec.samples = list(range(data.shape[2]))
    pos = [(i, j) for i in range(len(ilines)) for j in range(len(xlines))]
    if sorting == 'xline':
        pos = [(i, j) for j in range(len(xlines)) for i in range(len(ilines))]
    if skip is not None:
        pos = [p for k, p in enumerate(pos) if k != skip]
    spec.tracecount = len(pos)
    with segyio.create(path, spec) as f:
        f.bin.update({segyio.BinField.Interval: dt})
        for k, (i, j) in enumerate(pos):
            h = {F.INLINE_3D: ilines[i], F.CROSSLINE_3D: xlines[j], F.offset: 1,
                 F.TRACE_SAMPLE_INTERVAL: dt, F.DelayRecordingTime: delrt}
            if cdp:
                cx, cy = cdp(i, j)
                h.update({F.CDP_X: int(round(cx)), F.CDP_Y: int(round(cy)),
                          F.SourceGroupScalar: -100})
            if tweak and k == tweak[0]:
                h.update(tweak[1])
            f.header[k] = h
            f.trace[k] = data[i, j].astype(np.float32)

# a survey rotated by 30 degrees: inlines 25 m apart, crosslines 12.5 m
c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
def rotated(i, j):
    return (100 * (500000 + 25 * i * c - 12.5 * j * s), 100 * (6000000 + 25 * i * s + 12.5 * j * c))
ils, xls = list(range(100, 100 + 2 * il, 2)), list(range(1, xl + 1))
cube(t + '/xsorted.sgy', 'xline', ils, xls, cdp=rotated)
cube(t + '/isorted.sgy', 'iline', ils, xls, cdp=rotated)
cube(t + '/delay.sgy', 'iline', ils, xls, dt=500, delrt=100)
cube(t + '/missing.sgy', 'iline', ils, xls, skip=30)
cube(t + '/broken.sgy', 'iline', ils, xls, tweak=(40, {F.CROSSLINE_3D: 77}))
cube(t + '/unsorted.sgy', 'iline', ils, xls, tweak=(1, {F.INLINE_3D: 500, F.CROSSLINE_3D: 500}))
segyio.tools.from_array(t + '/prestack.sgy', np.stack([v, v], axis=2), format=5)
PY
[ -f "$T/ieee.sgy" ] || { echo "FAIL: segyio wrote no files"; exit 1; }

run extract "$T/v.npy" -l 30 -o "$T/n2.ply" --spacing 2,1,1 --quiet
run extract "$T/ieee.sgy" -l 30 -o "$T/ieee.ply" --quiet
expect_rc 0 "SEG-Y IEEE floats"
same_file "$T/ieee.ply" "$T/n2.ply" "from_array IEEE float: the .npy's mesh, x spacing dt/1000"
run extract "$T/ibm.segy" -l 30 -o "$T/ibm.ply" --quiet
same_file "$T/ibm.ply" "$T/n2.ply" "IBM floats"
run extract "$T/v16.npy" -l 30 -o "$T/n16.ply" --spacing 2,1,1 --quiet
run extract "$T/i16.sgy" -l 30 -o "$T/i16.ply" --quiet
same_file "$T/i16.ply" "$T/n16.ply" "16-bit integers"
run extract "$T/v8.npy" -l 30 -o "$T/n8.ply" --spacing 2,1,1 --quiet
run extract "$T/i8.sgy" -l 30 -o "$T/i8.ply" --quiet
same_file "$T/i8.ply" "$T/n8.ply" "8-bit integers"
run extract "$T/v32.npy" -l 30 -o "$T/n32.ply" --spacing 2,1,1 --quiet
run extract "$T/i32.sgy" -l 30 -o "$T/i32.ply" --quiet
same_file "$T/i32.ply" "$T/n32.ply" "32-bit integers"
run info "$T/ieee.sgy" --json
jcheck "from_array geometry" 'd["format"] == "segy" and d["dims"] == [13, 11, 9] and d["spacing"] == [2, 1, 1] and d["origin"] == [0, 0, 0] and d["dtype"] == "f32"'
run info "$T/i16.sgy" --json
jcheck "16-bit type" 'd["dtype"] == "i16" and d["dims"] == [13, 11, 9] and d["spacing"] == [2, 1, 1]'
run info "$T/i8.sgy" --json
jcheck "8-bit type" 'd["dtype"] == "i8"'

run info "$T/xsorted.sgy" --json
jcheck "spacing from CDP positions and the scalar" 'd["dims"] == [13, 11, 9] and d["spacing"][0] == 4 and abs(d["spacing"][1] - 12.5) < 1e-3 and abs(d["spacing"][2] - 25) < 1e-3'
run info "$T/delay.sgy" --json
jcheck "sample interval and delay" 'd["spacing"] == [0.5, 1, 1] and d["origin"] == [100, 0, 0]'
run extract "$T/v.npy" -l 30 -o "$T/nr.ply" --spacing 4,12.5,25 --quiet
run extract "$T/isorted.sgy" -l 30 -o "$T/is.ply" --spacing 4,12.5,25 --quiet
same_file "$T/is.ply" "$T/nr.ply" "inline-sorted segyio.create cube"
run extract "$T/xsorted.sgy" -l 30 -o "$T/xs.ply" --spacing 4,12.5,25 --quiet
same_file "$T/xs.ply" "$T/nr.ply" "crossline-sorted: still inline x crossline x sample"
for f in isorted xsorted; do
    for m in mc sn; do
        run extract "$T/$f.sgy" -l 30 -m $m -o "$T/w-$f-$m.ply" --quiet
        run extract "$T/$f.sgy" -l 30 -m $m -o "$T/s-$f-$m.ply" --slab 3 --quiet
        expect_rc 0 "--slab 3 $f -m $m"
        same_file "$T/w-$f-$m.ply" "$T/s-$f-$m.ply" "SEG-Y --slab 3 $f -m $m"
    done
done

bad "a trace missing" "isosurf: $T/missing.sgy: inconsistent trace counts: 98 traces, but the first inline holds 11, so not a cube of whole lines" "$T/missing.sgy"
bad "a trace off the grid" "isosurf: $T/broken.sgy: trace 40 (inline 106, crossline 77) breaks the grid of 9 inlines x 11 crosslines (inline 106, crossline 8 expected)" "$T/broken.sgy"
bad "unsorted traces" "isosurf: $T/unsorted.sgy: the traces are not sorted by inline or crossline (header bytes 189, 193): not a post-stack cube" "$T/unsorted.sgy"
bad "pre-stack" "isosurf: $T/prestack.sgy: 2 offsets per position (header byte 37): pre-stack data; isosurf reads post-stack cubes" "$T/prestack.sgy"
size=$(stat -c %s "$T/ieee.sgy")
head -c $((size - 100)) "$T/ieee.sgy" > "$T/cut.sgy"
bad "cut inside a trace" "isosurf: $T/cut.sgy: $((size - 100 - 3600)) bytes after the headers are not a whole number of 292-byte traces (13 samples; cut short?)" "$T/cut.sgy"
head -c 2000 "$T/ieee.sgy" > "$T/short.sgy"
bad "no binary header" "isosurf: $T/short.sgy: not a SEG-Y file: no binary header (2000 bytes; the textual and binary headers take 3600)" "$T/short.sgy"
"$PY" -c "
import sys
b = bytearray(open(sys.argv[1], 'rb').read())
b[3224:3226] = (4).to_bytes(2, 'big')
open(sys.argv[2], 'wb').write(b)" "$T/ieee.sgy" "$T/fixed.sgy"
bad "sample format 4" "isosurf: $T/fixed.sgy: sample format code 4 (binary header byte 3225) is not one isosurf reads (1 IBM float, 2, 3, 8 integers, 5 IEEE float; big endian)" "$T/fixed.sgy"
ISOSURF_SEGYIO_LIBRARY=/nonexistent/libsegyio.so run extract "$T/ieee.sgy" -l 30 -o "$T/bad.ply" --quiet
expect_rc 1 "no libsegyio"
err_is "no libsegyio" "isosurf: $T/ieee.sgy: SEG-Y support did not load (/nonexistent/libsegyio.so: cannot open shared object file: No such file or directory)"
no_file "$T/bad.ply" "no libsegyio"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
