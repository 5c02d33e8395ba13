#!/usr/bin/env bash
# Regenerates the seed corpora in fuzz/corpus/<target>/ with the project's
# own writers (isosurf field / extract) and a few hand-made headers. The
# seeds are committed; run this only to refresh them.
# Usage: fuzz/make-corpus.sh [PATH_TO_ISOSURF]   (default build/isosurf)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/isosurf}
C=fuzz/corpus
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
rm -rf "$C"
mkdir -p "$C"/{raw,nrrd,nifti,npy,metaimage,vtk,vti,tiff,dicom,dicom_series,ply,obj,stl,off,vtk_poly,extract}

# prefix FILE BYTE...: writes the given bytes (printf escapes), then FILE.
prefix() { local out=$1 file=$2; shift 2; { printf "$@"; cat "$file"; } >"$out"; }

# Volumes from the writers: a 4^3 sphere and a 3^3 torus, f32.
"$BIN" field sphere:4 -o "$T/s.nrrd" --quiet
"$BIN" field sphere:4 -o "$T/sg.nrrd" --gzip --quiet
"$BIN" field torus:3 -o "$T/t.nii" --quiet
"$BIN" field torus:3 -o "$T/t.nii.gz" --quiet
"$BIN" field sphere:4 -o "$T/s.npy" --quiet
"$BIN" field sphere:4 -o "$T/s.raw" --quiet
"$BIN" field sphere:4 -o "$T/s.mha" --quiet

# nrrd: mode byte 0 attached, 1 detached header, 2 header + samples to gzip.
prefix "$C/nrrd/attached_raw" "$T/s.nrrd" '\0'
prefix "$C/nrrd/attached_gzip" "$T/sg.nrrd" '\0'
printf '\1NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: data.raw\n\n' \
    >"$C/nrrd/detached_raw"
printf '\1NRRD0004\ntype: short\ndimension: 3\nsizes: 16 16 8\nendian: big\nencoding: gzip\ndata file: data.raw.gz\nspace directions: (1,0,0) (0,2,0) (0,0,0.5)\nspace origin: (1,2,3)\n\n' \
    >"$C/nrrd/detached_gzip"
printf '\1NRRD0005\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\nbyte skip: -1\ndata file: ./data.raw\n\n' \
    >"$C/nrrd/detached_at_end"
printf '\2NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 3 3\nendian: little\nencoding: gzip\nspacings: 1 1 2\n\n' \
    >"$C/nrrd/gzip_payload"
python3 - "$C/nrrd/gzip_payload" <<'PY'
import sys
with open(sys.argv[1], 'ab') as f:
    f.write(bytes((i * 37) & 0xff for i in range(54)))
PY
printf '\0NRRD0004\ntype: double\ndimension: 2\nsizes: 3 2\nencoding: ascii\n\n1 2 3\n4 nan 6\n' \
    >"$C/nrrd/attached_ascii"

# nifti: mode byte 0 plain .nii, 1 gzipped by the target, 2 .nii.gz as is, 3 no extension.
prefix "$C/nifti/nifti1" "$T/t.nii" '\0'
prefix "$C/nifti/nifti1_gzip_payload" "$T/t.nii" '\1'
prefix "$C/nifti/nifti1_gzip" "$T/t.nii.gz" '\2'
prefix "$C/nifti/nifti1_sniffed" "$T/t.nii" '\3'
# A NIfTI-2 header (540 bytes, vox_offset 544), int16 2x2x2, big endian.
python3 - "$C/nifti/nifti2_big" <<'PY'
import struct, sys
h = bytearray(544)
struct.pack_into('>i', h, 0, 540)
h[4:12] = b'n+2\0\r\n\x1a\n'
struct.pack_into('>hh', h, 12, 4, 16)          # datatype int16, bitpix
struct.pack_into('>8q', h, 16, 3, 2, 2, 2, 1, 1, 1, 1)
struct.pack_into('>8d', h, 104, 1, 1.5, 2, 0.5, 1, 1, 1, 1)
struct.pack_into('>q', h, 168, 544)            # vox_offset
struct.pack_into('>dd', h, 176, 2.0, -1.0)     # scl_slope, scl_inter
data = struct.pack('>8h', -3, 1, 4, 1, -5, 9, 2, 6)
open(sys.argv[1], 'wb').write(b'\0' + bytes(h) + data)
PY

cp "$T/s.npy" "$C/npy/f32_c_order"
python3 - "$C/npy" <<'PY'
import struct, sys
def npy(path, descr, fortran, shape, data):
    d = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (descr, fortran, shape)
    pad = (64 - (10 + len(d) + 1) % 64) % 64
    head = (d + ' ' * pad + '\n').encode()
    open(path, 'wb').write(b'\x93NUMPY\x01\x00' + struct.pack('<H', len(head)) + head + data)
npy(sys.argv[1] + '/i16_big_fortran', '>i2', 'True', '(2, 3, 2)', struct.pack('>12h', *range(-6, 6)))
npy(sys.argv[1] + '/u8_2d', '|u1', 'False', '(3, 4)', bytes(range(12)))
npy(sys.argv[1] + '/f64_1d', '<f8', 'False', '(3,)', struct.pack('<3d', 0.5, float('nan'), 2))
PY

# raw: 24 bytes of options (dims u32 x3, type, endian, 2 unused, offset u64), then the file.
prefix "$C/raw/f32_4x4x4" "$T/s.raw" '\4\0\0\0\4\0\0\0\4\0\0\0\6\0\0\0\0\0\0\0\0\0\0\0'
printf '\3\0\0\0\2\0\0\0\2\0\0\0\3\1\0\0\4\0\0\0\0\0\0\0HEAD\0\1\0\2\0\3\0\4\0\5\0\6\0\7\0\10\0\11\0\12\0\13\0\14' \
    >"$C/raw/i16_big_offset"

# metaimage: mode byte 0 .mha, 1 detached .mhd, 2 header + samples to zlib, 3 no extension.
prefix "$C/metaimage/mha_raw" "$T/s.mha" '\0'
prefix "$C/metaimage/mha_sniffed" "$T/s.mha" '\3'
printf '\1NDims = 3\nDimSize = 4 4 4\nElementType = MET_USHORT\nBinaryData = True\nBinaryDataByteOrderMSB = True\nElementSpacing = 1 2 0.5\nOffset = 1 2 3\nHeaderSize = 16\nElementDataFile = data.raw\n' \
    >"$C/metaimage/mhd_raw"
printf '\1ObjectType = Image\nNDims = 3\nDimSize = 16 16 16\nElementType = MET_UCHAR\nBinaryData = True\nCompressedData = True\nTransformMatrix = 0 1 0 1 0 0 0 0 1\nElementDataFile = data.zraw\n' \
    >"$C/metaimage/mhd_zlib"
printf '\2ObjectType = Image\nNDims = 2\nDimSize = 3 3\nElementType = MET_SHORT\nBinaryData = True\nCompressedData = True\nElementDataFile = LOCAL\n' \
    >"$C/metaimage/zlib_payload"
python3 - "$C/metaimage/zlib_payload" <<'PY'
import sys
with open(sys.argv[1], 'ab') as f:
    f.write(bytes((i * 41) & 0xff for i in range(18)))
PY
printf '\0NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n1 2 3 4\n5 6 7 8.5\n' \
    >"$C/metaimage/ascii"

# vtk: mode byte 0 .vtk, 1 no extension.
python3 - "$C/vtk" <<'PY'
import struct, sys
head = ('# vtk DataFile Version 3.0\nseed\n%s\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\n'
        'SPACING 1 1 2\nORIGIN 0 1 2\nPOINT_DATA 12\nSCALARS v %s\nLOOKUP_TABLE default\n')
open(sys.argv[1] + '/binary_short', 'wb').write(
    b'\0' + (head % ('BINARY', 'short 1')).encode() + struct.pack('>12h', *range(-6, 6)))
open(sys.argv[1] + '/binary_float_sniffed', 'wb').write(
    b'\1' + (head % ('BINARY', 'float')).encode() + struct.pack('>12f', *[i * 0.5 for i in range(12)]))
open(sys.argv[1] + '/ascii_uchar', 'wb').write(
    b'\0' + (head % ('ASCII', 'unsigned_char')).encode() + b' '.join(b'%d' % i for i in range(12)))
PY

# vti: mode byte 0 as is, 1 XML + samples to zlib-block, 2 XML + samples to base64.
python3 - "$C/vti" <<'PY'
import base64, struct, sys, zlib
def xml(fmt, dtype='Float32', extent='0 2 0 1 0 1', attrs='', appended=None, text=''):
    s = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian"'
         ' header_type="UInt32"%s>\n<ImageData WholeExtent="%s" Origin="0 0 0" Spacing="1 1 1">\n'
         '<Piece Extent="%s">\n<PointData Scalars="v">\n<DataArray type="%s" Name="v" format="%s"'
         % (attrs, extent, extent, dtype, fmt))
    if fmt == 'appended':
        s += ' offset="0"/>\n</PointData>\n</Piece>\n</ImageData>\n<AppendedData encoding="%s">\n_' % appended
    else:
        s += '>\n%s\n</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n' % text
    return s.encode()
vals = struct.pack('<12f', *[i * 0.25 - 1 for i in range(12)])
d = sys.argv[1]
open(d + '/ascii', 'wb').write(b'\0' + xml('ascii', text=' '.join(str(i) for i in range(12))))
open(d + '/base64', 'wb').write(b'\0' + xml('binary', text=base64.b64encode(struct.pack('<I', 48) + vals).decode()))
z = zlib.compress(vals)
h = struct.pack('<4I', 1, 48, 0, len(z))
open(d + '/base64_zlib', 'wb').write(b'\0' + xml('binary', attrs=' compressor="vtkZLibDataCompressor"',
    text=base64.b64encode(h).decode() + base64.b64encode(z).decode()))
open(d + '/appended_raw', 'wb').write(b'\0' + xml('appended', appended='raw') + struct.pack('<I', 48) + vals
                                      + b'\n</AppendedData>\n</VTKFile>\n')
open(d + '/zlib_payload', 'wb').write(b'\1' + xml('appended', dtype='Int16', appended='raw',
                                      attrs=' compressor="vtkZLibDataCompressor"') + bytes(range(24)))
open(d + '/base64_payload', 'wb').write(b'\2' + xml('appended', dtype='UInt8', appended='base64') + bytes(range(12)))
PY

# tiff: mode byte 0 .tif, 1 no extension. Stacks from tests/bad_input (made by hand
# there: one strip per page, uncompressed) and two pages of 16-bit deflate strips
# and float tiles written by tiffcp when it is installed (libtiff-tools).
prefix "$C/tiff/f32_pages" tests/bad_input/sphere.tif '\0'
prefix "$C/tiff/sniffed" tests/bad_input/sphere.tif '\1'
prefix "$C/tiff/mixed_pages" tests/bad_input/mixed_pages.tif '\0'
if command -v tiffcp >/dev/null; then
    tiffcp -c zip -r 2 tests/bad_input/sphere.tif "$T/z.tif"
    prefix "$C/tiff/f32_deflate" "$T/z.tif" '\0'
    tiffcp -c lzw -t -w 16 -l 16 tests/bad_input/sphere.tif "$T/t.tif"
    prefix "$C/tiff/f32_lzw_tiles" "$T/t.tif" '\0'
fi

# meshes from the writers: a small extracted sphere in every format.
"$BIN" extract gen:sphere:6 -l 0 -o "$T/m.ply" --quiet
"$BIN" extract gen:sphere:6 -l 0 -o "$T/ma.ply" --ascii --quiet
"$BIN" extract gen:sphere:5 -l 0 -o "$T/m.obj" --quiet
"$BIN" extract gen:sphere:6 -l 0 -o "$T/m.stl" --quiet
"$BIN" extract gen:sphere:5 -l 0 -o "$T/ma.stl" --ascii --quiet
cp "$T/m.ply" "$C/ply/binary_le"
cp "$T/ma.ply" "$C/ply/ascii"
# a label mesh (extract --labels): one voxel of label 7, with label_front/label_back
printf '\0\0\0\0\0\0\0\0\0\0\0\0\0\7\0\0\0\0\0\0\0\0\0\0\0\0\0' >"$T/vox.raw"
"$BIN" extract "$T/vox.raw" --dims 3,3,3 --type u8 --labels -o "$T/l.ply" --quiet
"$BIN" extract "$T/vox.raw" --dims 3,3,3 --type u8 --labels -o "$T/la.ply" --ascii --quiet
cp "$T/l.ply" "$C/ply/labels_le"
cp "$T/la.ply" "$C/ply/labels_ascii"
printf 'ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n' \
    >"$C/ply/binary_be"
python3 - "$C/ply/binary_be" <<'PY'
import struct, sys
with open(sys.argv[1], 'ab') as f:
    f.write(struct.pack('>9f', 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack('>B3i', 3, 0, 1, 2))
PY
cp "$T/m.obj" "$C/obj/with_normals"
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\nf -1 -2 -3\n' >"$C/obj/quad_negative"
cp "$T/m.stl" "$C/stl/binary"
cp "$T/ma.stl" "$C/stl/ascii"
# OFF (issue 33): the writer's, tagged; a NOFF quad with a face colour;
# counts on the keyword line; no keyword at all.
"$BIN" extract gen:sphere:5 -l 0 -o "$T/m.off" --quiet
cp "$T/m.off" "$C/off/writer"
printf 'OFF\n# SPACE=RAS\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$C/off/tetra_tagged"
printf 'NOFF\n# c\n4 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n4 0 1 2 3 255 0 0\n' >"$C/off/noff_quad_colour"
printf 'OFF 3 1 0\n0 0 0 # c\n1 0 0\n0 1 0\n5 0 1 2 1 0\n' >"$C/off/counts_on_keyword_line"
printf '3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$C/off/no_keyword"
# legacy VTK PolyData (issue 33): the writer's, binary and ASCII; vtk51_*
# (VTK 9.1's vtkPolyDataWriter: OFFSETS/CONNECTIVITY, strips) are kept as committed.
"$BIN" extract gen:sphere:5 -l 0 -o "$T/m.vtk" --quiet
"$BIN" extract gen:sphere:4 -l 0 -o "$T/ma.vtk" --ascii --quiet
cp "$T/m.vtk" "$C/vtk_poly/writer_binary"
cp "$T/ma.vtk" "$C/vtk_poly/writer_ascii"
printf '# vtk DataFile Version 2.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 4 double\n0 0 0 1 0 0 1 1 0 0 1 0\nPOLYGONS 1 5\n4 0 1 2 3\nLINES 1 3\n2 0 1\n' >"$C/vtk_poly/classic_quad_lines"

# extract: 8 parameter bytes, then samples (see fuzz_extract.c).
printf '\2\2\2\0\0\0\0\0\0\200\0\377\200\0\377\200' >"$C/extract/u8_ambiguous"
printf '\3\3\3\6\2\4\0\1' >"$C/extract/f32_inverted"
head -c 108 "$T/s.raw" >>"$C/extract/f32_inverted"
printf '\3\2\3\3\20\1\5\3\1\0\377\377\7\0\0\200\1\1' >"$C/extract/i16_flipped"
printf '\6\6\6\7\51\0\0\0' >"$C/extract/f64_scaled"
python3 - "$C/extract/f64_scaled" <<'PY'
import math, struct, sys
with open(sys.argv[1], 'ab') as f:
    for k in range(7):
        for j in range(7):
            for i in range(7):
                f.write(struct.pack('<d', math.sin(i) * math.cos(j) + math.sin(k)))
PY
# dicom: mode byte 0 .dcm, 1 no extension. Slices from tests/bad_input (made
# by hand in make.py) and from tests/dicom/make_series.py (pydicom, dcmtk):
# JPEG lossless (.70, .57), JPEG-LS, signed 12-bit.
prefix "$C/dicom/explicit_le" tests/bad_input/dicom_ok/s1.dcm '\0'
prefix "$C/dicom/sniffed" tests/bad_input/dicom_ok/s2.dcm '\1'
PY3=python3
[ -x /usr/bin/python3 ] && PY3=/usr/bin/python3
"$PY3" tests/dicom/make_series.py "$T/dicom" >/dev/null
prefix "$C/dicom/jpeg_lossless_sv1" "$T/dicom/ct_jpeg70/img0.dcm" '\0'
prefix "$C/dicom/jpeg_lossless" "$T/dicom/ct_jpeg57/img0.dcm" '\0'
prefix "$C/dicom/jpeg_ls" "$T/dicom/ct_jpegls/img0.dcm" '\0'
prefix "$C/dicom/signed_12bit" "$T/dicom/i12/s1.dcm" '\0'
# dicom_series: a count byte, then per header the fields fuzz_dicom_series.c
# reads (positions and cosines as small integers around 64).
python3 - "$C/dicom_series" <<'PY'
import os, sys
def header(z, orient=(96, 64, 64, 64, 96, 64), pos=None):
    return bytes([0, 3, 3, 1, 12, 11, 1, 1, 0] + list(pos or (64, 64, 64 + 2 * z)) +
                 list(orient) + [68, 66, 64, 64])
def put(name, hs):
    open(os.path.join(sys.argv[1], name), 'wb').write(bytes([len(hs) - 1]) + b''.join(hs))
put('axial', [header(z) for z in (2, 0, 3, 1)])
put('oblique', [header(z, (96, 64, 64, 64, 64, 32), (64, 64 + 2 * z, 64)) for z in (1, 0, 2)])
put('not_unit', [header(z, (83, 91, 64, 64, 64, 32)) for z in (1, 0, 2)])
put('missing', [header(z) for z in (0, 1, 3)])
put('duplicate', [header(z) for z in (0, 1, 1)])
put('single', [header(0)])
PY
echo "corpus: $(find "$C" -type f | wc -l) files, $(du -sk "$C" | cut -f1) KiB"
