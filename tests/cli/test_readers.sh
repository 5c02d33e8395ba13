#!/usr/bin/env bash
# CLI tests of the MetaImage, VTK legacy and VTK XML readers (issue 9): a
# field written as .nrrd and as .mha (the writer), and as .vtk and .vti
# (built here from the .nrrd's samples with Python's struct, zlib and base64):
# `info --json` names the format and gives the .nrrd's dims, spacing, origin
# and statistics; `extract` gives a PLY byte-identical to the .nrrd's.
# Usage: bash test_readers.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

run field torus:20 -o "$T/t.nrrd" --quiet
expect_rc 0 "field .nrrd"
run field torus:20 -o "$T/t.mha" --quiet
expect_rc 0 "field .mha"
# The .nrrd's samples (attached raw, little endian f32) into .vtk and .vti.
python3 - "$T" <<'PY'
import base64, re, struct, sys, zlib
t = sys.argv[1]
raw = open(t + '/t.nrrd', 'rb').read()
head, data = raw.split(b'\n\n', 1)
h = head.decode()
n = [int(x) for x in re.search(r'sizes: (\d+) (\d+) (\d+)', h).groups()]
sp = re.search(r'space directions: \(([^,]+),0,0\)', h).group(1)
org = re.search(r'space origin: \(([^)]*)\)', h).group(1).split(',')
count = n[0] * n[1] * n[2]
vals = struct.unpack('<%df' % count, data)
with open(t + '/t.vtk', 'wb') as f:
    f.write(('# vtk DataFile Version 3.0\ntorus\nBINARY\nDATASET STRUCTURED_POINTS\n'
             'DIMENSIONS %d %d %d\nSPACING %s %s %s\nORIGIN %s %s %s\nPOINT_DATA %d\n'
             'SCALARS f float 1\nLOOKUP_TABLE default\n'
             % (n[0], n[1], n[2], sp, sp, sp, org[0], org[1], org[2], count)).encode())
    f.write(struct.pack('>%df' % count, *vals))
blocks = [data[i:i + 8192] for i in range(0, len(data), 8192)]
comp = [zlib.compress(b) for b in blocks]
hdr = struct.pack('<%dI' % (3 + len(comp)), len(blocks), 8192, len(blocks[-1]) % 8192,
                  *[len(c) for c in comp])
ext = '0 %d 0 %d 0 %d' % (n[0] - 1, n[1] - 1, n[2] - 1)
with open(t + '/t.vti', 'wb') as f:
    f.write(('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" '
             'byte_order="LittleEndian" header_type="UInt32" compressor="vtkZLibDataCompressor">\n'
             '<ImageData WholeExtent="%s" Origin="%s %s %s" Spacing="%s %s %s">\n'
             '<Piece Extent="%s">\n<PointData Scalars="f">\n'
             '<DataArray type="Float32" Name="f" format="binary">\n'
             % (ext, org[0], org[1], org[2], sp, sp, sp, ext)).encode())
    f.write(base64.b64encode(hdr) + base64.b64encode(b''.join(comp)))
    f.write(b'\n</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n')
PY
if [ -s "$T/t.vtk" ] && [ -s "$T/t.vti" ]; then pass; else fail "the .vtk and .vti were not made"; fi

run info "$T/t.nrrd" --json
expect_rc 0 "info .nrrd"
cp "$T/out" "$T/ref.json"
for f in t.mha t.vtk t.vti; do
    case $f in *.mha) fmt=metaimage ;; *.vtk) fmt=vtk ;; *) fmt=vti ;; esac
    run info "$T/$f" --json
    expect_rc 0 "info $f"
    jcheck "$f format" "d['format'] == '$fmt'"
    jcheck "$f dims, dtype, spacing, origin and statistics as in the .nrrd" \
        "all(d[k] == json.load(open('$T/ref.json'))[k] for k in ('dims', 'dtype', 'spacing', 'origin', 'count', 'min', 'max', 'mean', 'histogram'))"
done

run extract "$T/t.nrrd" -l 0 -o "$T/ref.ply" --quiet
expect_rc 0 "extract .nrrd"
for f in t.mha t.vtk t.vti; do
    run extract "$T/$f" -l 0 -o "$T/$f.ply" --quiet
    expect_rc 0 "extract $f"
    [ "$f" = t.mha ] && continue # named LPS: checked below
    if cmp -s "$T/ref.ply" "$T/$f.ply"; then pass; else fail "$f: the mesh differs from the .nrrd's"; fi
done
if [ "$(stat -c %s "$T/ref.ply")" -gt 10000 ]; then pass; else fail "the reference mesh is nearly empty"; fi
# A MetaImage is LPS (ITK's world): the world mesh of the (identity) .mha is
# the .nrrd's with the convention named; --space index drops the name.
run extract "$T/t.mha" -l 0 -o "$T/t.mha.index.ply" --quiet --space index
if cmp -s "$T/ref.ply" "$T/t.mha.index.ply"; then pass; else fail "t.mha --space index differs from the .nrrd's mesh"; fi
if python3 -c 'import sys; w, r = (open(f, "rb").read() for f in sys.argv[1:]); tag = b"comment SPACE=LPS\n"; sys.exit(not (tag in w and w.replace(tag, b"", 1) == r))' "$T/t.mha.ply" "$T/ref.ply"
then pass; else fail "t.mha's world mesh is not the .nrrd's plus 'comment SPACE=LPS'"; fi

# Without an extension the readers sniff the first bytes.
for f in t.mha t.vtk t.vti; do
    cp "$T/$f" "$T/noext"
    run info "$T/noext" --json
    expect_rc 0 "info $f without its extension"
    jcheck "$f sniffed" "d['dims'] == json.load(open('$T/ref.json'))['dims']"
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
