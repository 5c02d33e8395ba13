#!/usr/bin/env python3
"""Writes the bad-input corpus in this folder (tests/bad_input/): small
hostile volume and mesh files, each named for what is wrong with it. The
files are committed; expected.txt says what `isosurf` must answer for each,
and tests/cli/test_bad_input.sh replays them. Run this only to refresh them.
"""
import base64
import gzip
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def put(name, data):
    with open(os.path.join(HERE, name), 'wb') as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def nrrd(fields, data=b''):
    return ('NRRD0004\n' + ''.join('%s: %s\n' % kv for kv in fields) + '\n').encode() + data


def nifti1(dims, datatype=16, bitpix=32, vox_offset=352, data=b'', pixdim=(1, 1, 1)):
    h = bytearray(348)
    struct.pack_into('<i', h, 0, 348)
    d = [len(dims)] + list(dims) + [1] * (7 - len(dims))
    struct.pack_into('<8h', h, 40, *d)
    struct.pack_into('<hh', h, 70, datatype, bitpix)
    struct.pack_into('<8f', h, 76, 1, *pixdim, 1, 1, 1, 1)
    struct.pack_into('<f', h, 108, vox_offset)
    struct.pack_into('<f', h, 112, 1.0)  # scl_slope
    h[344:348] = b'n+1\0'
    return bytes(h) + b'\0' * (vox_offset - 348) + data


def npy(descr, shape, data=b'', fortran=False):
    d = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (descr, fortran, shape)
    pad = (64 - (10 + len(d) + 1) % 64) % 64
    head = (d + ' ' * pad + '\n').encode()
    return b'\x93NUMPY\x01\x00' + struct.pack('<H', len(head)) + head + data


def f32(values):
    return struct.pack('<%df' % len(values), *values)


ramp = bytes(range(64))
sphere = []
for k in range(4):
    for j in range(4):
        for i in range(4):
            sphere.append(1.5 - ((i - 1.5) ** 2 + (j - 1.5) ** 2 + (k - 1.5) ** 2) ** 0.5)

base = [('type', 'uchar'), ('dimension', 3), ('encoding', 'raw')]
put('truncated.nrrd', nrrd(base + [('sizes', '4 4 4')], ramp[:10]))
put('truncated.nii', nifti1((4, 4, 4), data=f32(sphere)[:100]))
put('truncated.npy', npy('<f4', '(4, 4, 4)', f32(sphere)[:200]))
put('zero_dims.nrrd', nrrd(base + [('sizes', '0 4 4')]))
put('negative_dims.nrrd', nrrd(base + [('sizes', '-3 4 4')], ramp))
put('negative_dims.nii', nifti1((-2, 4, 4), data=f32(sphere)))
put('zero_dims.npy', npy('<f4', '(4, 0, 4)'))
put('overflow_dims.nrrd', nrrd(base + [('sizes', '4294967296 4294967296 4294967296')], ramp))
put('overflow_dims.npy', npy('<f8', '(3037000500, 3037000500, 3037000500)', ramp))
put('claims_too_much.nii', nifti1((1000, 1000, 1000), data=f32(sphere)))
put('claims_too_much.npy', npy('<f4', '(1000, 1000, 1000)', f32(sphere)))
put('claims_too_much.nrrd', nrrd(base + [('sizes', '1000 1000 1000')], ramp))
# gzip: 64 bytes declared, 4096 inflated; and 8 GB declared from 60 bytes.
put('gzip_inflates_past_size.nrrd',
    nrrd(base + [('sizes', '4 4 4')], b'').replace(b'encoding: raw', b'encoding: gzip')
    + gzip.compress(bytes(4096), mtime=0))
put('gzip_claims_too_much.nrrd',
    nrrd(base + [('sizes', '2000 2000 2000')], b'').replace(b'encoding: raw', b'encoding: gzip')
    + gzip.compress(bytes(64), mtime=0))
put('gzip_inflates_past_size.nii.gz',
    gzip.compress(nifti1((4, 4, 4), data=f32(sphere) * 3), mtime=0))
put('gzip_corrupt.nii.gz',
    gzip.compress(nifti1((4, 4, 4), data=f32(sphere)), mtime=0)[:60] + b'\x00' * 40)
put('unknown_type.nrrd', nrrd([('type', 'quaternion'), ('dimension', 3), ('sizes', '4 4 4'),
                                ('encoding', 'raw')], ramp))
put('unknown_type.nii', nifti1((4, 4, 4), datatype=1536, bitpix=128, data=bytes(1024)))
put('unknown_type.npy', npy('<c8', '(4, 4, 4)', bytes(512)))
# NaN and infinite samples: outside, never in the mesh; a valid extraction.
nan_inf = list(sphere)
nan_inf[21] = float('nan')
nan_inf[22] = float('inf')
nan_inf[41] = float('-inf')
put('nan_inf_samples.nrrd', nrrd([('type', 'float'), ('dimension', 3), ('sizes', '4 4 4'),
                                   ('endian', 'little'), ('encoding', 'raw')], f32(nan_inf)))
put('all_nan.nrrd', nrrd([('type', 'float'), ('dimension', 3), ('sizes', '3 3 3'),
                           ('endian', 'little'), ('encoding', 'raw')], f32([float('nan')] * 27)))
put('one_voxel.nrrd', nrrd(base + [('sizes', '1 1 1')], b'\x07'))
put('one_slice.nrrd', nrrd(base + [('sizes', '1 5 5')], bytes(range(25))))
put('sphere.nrrd', nrrd([('type', 'float'), ('dimension', 3), ('sizes', '4 4 4'),
                         ('endian', 'little'), ('encoding', 'raw')], f32(sphere)))
put('bad_spacing.nii', nifti1((4, 4, 4), data=f32(sphere), pixdim=(1, float('nan'), 1)))
put('not_a_volume.dat', b'hello, this is not a volume\n')


# MetaImage (issue 9).
def mha(fields, data=b''):
    return ('ObjectType = Image\nNDims = 3\n' + ''.join('%s = %s\n' % kv for kv in fields)
            + 'ElementDataFile = LOCAL\n').encode() + data


put('truncated.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_FLOAT'),
                          ('BinaryData', 'True')], f32(sphere)[:100]))
put('overflow_dims.mha', mha([('DimSize', '4294967296 4294967296 4294967296'),
                              ('ElementType', 'MET_UCHAR'), ('BinaryData', 'True')], ramp))
put('claims_too_much.mha', mha([('DimSize', '1000 1000 1000'), ('ElementType', 'MET_FLOAT'),
                                ('BinaryData', 'True')], f32(sphere)))
put('unknown_type.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_COMPLEX'),
                             ('BinaryData', 'True')], ramp))
put('vector_elements.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_FLOAT'),
                                ('ElementNumberOfChannels', 3), ('BinaryData', 'True')],
                               f32(sphere) * 3))
zs = zlib.compress(f32(sphere))
put('zlib_corrupt.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_FLOAT'),
                             ('BinaryData', 'True'), ('CompressedData', 'True'),
                             ('CompressedDataSize', len(zs))], zs[:20] + bytes(len(zs) - 20)))
z4096 = zlib.compress(bytes(4096))
put('zlib_inflates_past_size.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_UCHAR'),
                                        ('BinaryData', 'True'), ('CompressedData', 'True'),
                                        ('CompressedDataSize', len(z4096))], z4096))
z64 = zlib.compress(bytes(64))
put('zlib_claims_too_much.mha', mha([('DimSize', '2000 2000 2000'), ('ElementType', 'MET_UCHAR'),
                                     ('BinaryData', 'True'), ('CompressedData', 'True')], z64))
put('sphere.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_FLOAT'), ('BinaryData', 'True'),
                       ('ElementSpacing', '0.5 0.5 0.5')], f32(sphere)))


# VTK legacy STRUCTURED_POINTS (big endian binary).
def vtk(dims, scalars, data=b'', points=None, mode='BINARY'):
    n = points if points is not None else dims[0] * dims[1] * dims[2]
    return ('# vtk DataFile Version 3.0\nbad input\n%s\nDATASET STRUCTURED_POINTS\n'
            'DIMENSIONS %d %d %d\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA %d\nSCALARS %s\n'
            'LOOKUP_TABLE default\n' % ((mode,) + tuple(dims) + (n, scalars))).encode() + data


def f32be(values):
    return struct.pack('>%df' % len(values), *values)


put('truncated.vtk', vtk((4, 4, 4), 'v float', f32be(sphere)[:100]))
put('overflow_dims.vtk', vtk((3037000500, 3037000500, 3037000500), 'v double', ramp, points=8))
put('claims_too_much.vtk', vtk((1000, 1000, 1000), 'v float', f32be(sphere)))
put('unknown_type.vtk', vtk((4, 4, 4), 'v quaternion', bytes(1024)))
put('vectors.vtk', vtk((4, 4, 4), 'v float 3', f32be(sphere) * 3))
put('sphere.vtk', vtk((4, 4, 4), 'v float', f32be(sphere)))


# VTK XML ImageData.
def vti(extent, arrays, appended=None, attrs=''):
    e = ' '.join(str(x) for x in extent)
    s = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" '
         'byte_order="LittleEndian" header_type="UInt32"%s>\n'
         '  <ImageData WholeExtent="%s" Origin="0 0 0" Spacing="1 1 1">\n'
         '    <Piece Extent="%s">\n      <PointData>\n%s      </PointData>\n'
         '    </Piece>\n  </ImageData>\n' % (attrs, e, e, arrays)).encode()
    if appended is not None:
        s += b'  <AppendedData encoding="raw">\n   _' + appended + b'\n  </AppendedData>\n'
    return s + b'</VTKFile>\n'


def array(type_, fmt, text='', extra=''):
    tail = '/>\n' if fmt == 'appended' else '>\n%s\n        </DataArray>\n' % text
    return '        <DataArray type="%s" Name="v" format="%s"%s%s' % (type_, fmt, extra, tail)


def b64(data):
    return base64.b64encode(data).decode()


sphere_bytes = f32(sphere)
put('truncated.vti', vti((0, 3, 0, 3, 0, 3), array(
    'Float32', 'binary', b64(struct.pack('<I', 256) + sphere_bytes[:100]))))
put('bad_base64.vti', vti((0, 3, 0, 3, 0, 3), array(
    'Float32', 'binary', b64(struct.pack('<I', 256) + sphere_bytes)[:40] + '$'
    + b64(struct.pack('<I', 256) + sphere_bytes)[41:])))
put('overflow_dims.vti', vti((0, 4294967295, 0, 4294967295, 0, 4294967295),
                             array('UInt8', 'binary', b64(bytes(8)))))
put('claims_too_much.vti', vti((0, 999, 0, 999, 0, 999), array(
    'Float32', 'appended', extra=' offset="0"'), struct.pack('<I', 4000000000) + sphere_bytes))
put('unknown_type.vti', vti((0, 3, 0, 3, 0, 3), array('Quaternion', 'binary', b64(bytes(8)))))
put('vectors.vti', vti((0, 3, 0, 3, 0, 3), array('Float32', 'ascii', ' '.join(['0'] * 192),
                                                  extra=' NumberOfComponents="3"')))
zc = zlib.compress(sphere_bytes)
zlib_attrs = ' compressor="vtkZLibDataCompressor"'
put('zlib_corrupt.vti', vti((0, 3, 0, 3, 0, 3), array('Float32', 'appended', extra=' offset="0"'),
                            struct.pack('<4I', 1, 256, 0, len(zc)) + zc[:10] + bytes(len(zc) - 10),
                            attrs=zlib_attrs))
# One block that claims 2000000 bytes from 10 compressed bytes.
put('zlib_bomb.vti', vti((0, 199, 0, 99, 0, 99), array('UInt8', 'appended', extra=' offset="0"'),
                         struct.pack('<4I', 1, 2000000, 0, 10) + zlib.compress(bytes(1))[:10],
                         attrs=zlib_attrs))
put('sphere.vti', vti((0, 3, 0, 3, 0, 3), array(
    'Float32', 'appended', extra=' offset="0"'), struct.pack('<4I', 1, 256, 0, len(zc)) + zc,
    attrs=zlib_attrs))

# World geometry float32 cannot hold (issue 34): coordinates beyond 1e30, or
# steps too small for distinct vertices. Each is a FORMAT error naming the file.
fbase = [('type', 'float'), ('dimension', 3), ('sizes', '4 4 4'), ('endian', 'little'),
         ('encoding', 'raw')]
put('huge_spacing.nrrd', nrrd(fbase + [('spacings', '1e39 1 1')], f32(sphere)))
put('huge_direction.nrrd', nrrd(fbase + [('space', 'RAS'),
                                         ('space directions', '(1e150,0,0) (0,1,0) (0,0,1)')],
                                f32(sphere)))
put('tiny_spacing.nrrd', nrrd(fbase + [('spacings', '1e-45 1 1')], f32(sphere)))
put('far_origin.nrrd', nrrd(fbase + [('space', 'RAS'), ('space origin', '(1e7,0,0)'),
                                     ('space directions', '(1,0,0) (0,1,0) (0,0,1)')],
                            f32(sphere)))
put('huge_pixdim.nii', nifti1((4, 4, 4), data=f32(sphere), pixdim=(3e38, 1, 1)))
sform = bytearray(nifti1((4, 4, 4), data=f32(sphere)))
struct.pack_into('<h', sform, 254, 1)  # sform_code: scanner
struct.pack_into('<12f', sform, 280, 3e37, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)
put('huge_sform.nii', bytes(sform))

# TIFF stacks, built by hand (one strip per page, uncompressed, little endian).
def tiff(pages, strip_bytes=None, strip_offset=None):
    """pages: list of (width, height, bits, sample_format, samples_per_pixel, data)."""
    out = bytearray(b'II*\0\0\0\0\0')
    ifd_offsets = []
    layout = []
    for (w, h, bits, fmt, spp, data) in pages:
        layout.append(len(out))
        out += data
        if len(out) % 2:
            out += b'\0'
    for n, (w, h, bits, fmt, spp, data) in enumerate(pages):
        count = strip_bytes if strip_bytes is not None else len(data)
        entries = [(256, 4, w), (257, 4, h), (258, 3, bits), (259, 3, 1), (262, 3, 1),
                   (273, 4, layout[n] if strip_offset is None else strip_offset), (277, 3, spp), (278, 4, h), (279, 4, count),
                   (339, 3, fmt)]
        ifd_offsets.append(len(out))
        out += struct.pack('<H', len(entries))
        for tag, typ, val in entries:
            out += struct.pack('<HHI', tag, typ, 1)
            out += struct.pack('<HH', val, 0) if typ == 3 else struct.pack('<I', val)
        out += b'\0\0\0\0'  # next IFD, patched below
    struct.pack_into('<I', out, 4, ifd_offsets[0])
    for a, b in zip(ifd_offsets, ifd_offsets[1:]):
        struct.pack_into('<I', out, a + 2 + 10 * 12, b)
    return bytes(out)


sphere_pages = [(4, 4, 32, 3, 1, f32(sphere[16 * k:16 * k + 16])) for k in range(4)]
put('sphere.tif', tiff(sphere_pages))
# The strip's 64 bytes start 10 bytes before the end of the file.
short_page = [(4, 4, 32, 3, 1, f32(sphere[:16])[:40])]
put('truncated.tif', tiff(short_page, strip_bytes=64,
                          strip_offset=len(tiff(short_page, strip_bytes=64)) - 10))
put('claims_too_much.tif', tiff([(100000, 100000, 8, 1, 1, bytes(16))]))
put('rgb.tif', tiff([(4, 4, 8, 1, 3, bytes(48))]))
put('mixed_pages.tif', tiff([(4, 4, 8, 1, 1, bytes(16)), (2, 4, 8, 1, 1, bytes(8))]))
put('unknown_type.tif', tiff([(4, 4, 12, 1, 1, bytes(24))]))

# Meshes.
put('truncated.stl', b'\0' * 80 + struct.pack('<I', 1000) + b'\0' * 100)
put('index_out_of_range.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n')
put('claims_too_much.ply', 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n'
    'property float x\nproperty float y\nproperty float z\nend_header\n' + '\0' * 24)

# DICOM series (folders of slices; DCMTK). A hand-made writer: preamble,
# "DICM", the file meta group, then the data set, explicit VR little endian.
def dicom_element(group, elem, vr, value):
    if isinstance(value, str):
        value = value.encode()
        value += (b'\0' if vr == 'UI' else b' ') * (len(value) % 2)
    if vr in ('OB', 'OW', 'SQ', 'UN', 'UT'):
        return struct.pack('<HH2sHI', group, elem, vr.encode(), 0, len(value)) + value
    return struct.pack('<HH2sH', group, elem, vr.encode(), len(value)) + value


def dicom_slice(z, rows=4, cols=4, series='1.2.826.0.1.3680043.8.498.9', pixels=None,
                cut=0, xfer='1.2.840.10008.1.2.1'):
    us = lambda v: struct.pack('<H', v)
    meta = (dicom_element(2, 1, 'OB', b'\0\1') +
            dicom_element(2, 2, 'UI', '1.2.840.10008.5.1.4.1.1.2') +
            dicom_element(2, 3, 'UI', '1.2.3.%d' % int(z * 10)) +
            dicom_element(2, 0x10, 'UI', xfer))
    if pixels is None:  # a ball of value 100 in 0, its centre at z = 1.5
        pixels = [100 if (i - 1.5) ** 2 + (j - 1.5) ** 2 + (z - 1.5) ** 2 < 2.5 else 0
                  for j in range(rows) for i in range(cols)]
    data = (dicom_element(8, 0x16, 'UI', '1.2.840.10008.5.1.4.1.1.2') +
            dicom_element(8, 0x18, 'UI', '1.2.3.%d' % int(z * 10)) +
            dicom_element(0x20, 0xE, 'UI', series) +
            dicom_element(0x20, 0x32, 'DS', '0\\0\\%g' % z) +
            dicom_element(0x20, 0x37, 'DS', '1\\0\\0\\0\\1\\0') +
            dicom_element(0x28, 2, 'US', us(1)) +
            dicom_element(0x28, 4, 'CS', 'MONOCHROME2') +
            dicom_element(0x28, 0x10, 'US', us(rows)) +
            dicom_element(0x28, 0x11, 'US', us(cols)) +
            dicom_element(0x28, 0x30, 'DS', '1\\1') +
            dicom_element(0x28, 0x100, 'US', us(16)) +
            dicom_element(0x28, 0x101, 'US', us(16)) +
            dicom_element(0x28, 0x102, 'US', us(15)) +
            dicom_element(0x28, 0x103, 'US', us(1)) +
            dicom_element(0x7FE0, 0x10, 'OW', struct.pack('<%dh' % len(pixels), *pixels)))
    out = (b'\0' * 128 + b'DICM' + dicom_element(2, 0, 'UL', struct.pack('<I', len(meta))) +
           meta + data)
    return out[:len(out) - cut] if cut else out


def dicom_folder(name, slices):
    folder = os.path.join(HERE, name)
    os.makedirs(folder, exist_ok=True)
    for f in os.listdir(folder):
        os.remove(os.path.join(folder, f))
    for file_name, data in slices:
        put(os.path.join(name, file_name), data)


dicom_folder('dicom_ok', [('s%d.dcm' % k, dicom_slice(k)) for k in (3, 0, 2, 1)])
dicom_folder('dicom_other_size', [('s0.dcm', dicom_slice(0)), ('s1.dcm', dicom_slice(1)),
                                  ('s2.dcm', dicom_slice(2, cols=5))])
dicom_folder('dicom_duplicate', [('s0.dcm', dicom_slice(0)), ('s1.dcm', dicom_slice(1)),
                                 ('s1_copy.dcm', dicom_slice(1)), ('s2.dcm', dicom_slice(2))])
dicom_folder('dicom_missing', [('s%d.dcm' % k, dicom_slice(k)) for k in (0, 1, 3, 4)])
dicom_folder('dicom_truncated', [('s0.dcm', dicom_slice(0)), ('s1.dcm', dicom_slice(1, cut=9)),
                                 ('s2.dcm', dicom_slice(2))])
dicom_folder('dicom_not_dicom', [('s0.dcm', dicom_slice(0)), ('s1.dcm', dicom_slice(1)),
                                 ('README.txt', 'slices of a test ball\n')])
dicom_folder('dicom_two_series', [('a0.dcm', dicom_slice(0)), ('a1.dcm', dicom_slice(1)),
                                  ('b0.dcm', dicom_slice(0, series='1.2.826.0.1.3680043.8.498.10'))])
dicom_folder('dicom_empty', [('.keep', '')])  # git keeps the folder; hidden files are skipped
put('truncated.dcm', dicom_slice(0, cut=9))
put('not_dicom.dcm', 'DICOM? no: a text file with a .dcm name\n')


# World geometry, continued (MetaImage, legacy VTK, VTK XML, DICOM).
put('huge_spacing.mha', mha([('DimSize', '4 4 4'), ('ElementType', 'MET_FLOAT'),
                             ('BinaryData', 'True'), ('ElementSpacing', '1e300 1 1')],
                            f32(sphere)))
put('huge_spacing.vtk', vtk((4, 4, 4), 'v float', f32be(sphere)).replace(
    b'SPACING 1 1 1', b'SPACING 1 1e300 1'))
put('huge_spacing.vti', vti((0, 3, 0, 3, 0, 3), array(
    'Float32', 'appended', extra=' offset="0"'), struct.pack('<4I', 1, 256, 0, len(zc)) + zc,
    attrs=zlib_attrs).replace(b'Spacing="1 1 1"', b'Spacing="1 1 1e300"'))
dicom_folder('dicom_huge_positions', [('s%d.dcm' % k, dicom_slice(k * 1e30, pixels=[100] * 16))
                                      for k in range(3)])

# A .npy header with a key twice: which shape would be meant? (issue 34)
d = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2, 2), 'shape': (4, 4, 4), }"
pad = (64 - (10 + len(d) + 1) % 64) % 64
head = (d + ' ' * pad + '\n').encode()
put('duplicate_key.npy', b'\x93NUMPY\x01\x00' + struct.pack('<H', len(head)) + head + f32(sphere))
# Meshes `view` cannot frame (issue 34: its message named the page, not the input).
ply3 = ('ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n'
        'property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n')
put('nan_coordinate.ply', ply3 + '0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n')
put('huge_coordinates.ply', ply3 + '-3e38 0 0\n3e38 0 0\n0 1 0\n3 0 1 2\n')
# A deflated data set (1.2.840.10008.1.2.1.99) of a 4 x 4 slice plus 32 MiB of a
# private value: a deflate bomb of 33 KiB, which DCMTK inflates whole (issue 34).
def dicom_deflated(extra):
    import zlib
    plain = dicom_slice(0, xfer='1.2.840.10008.1.2.1.99')
    head = 144 + struct.unpack('<I', plain[140:144])[0]
    data = plain[head:]
    at = data.index(struct.pack('<HH', 0x20, 0xE))
    data = data[:at] + dicom_element(9, 0x1010, 'OB', bytes(extra)) + data[at:]
    z = zlib.compressobj(9, zlib.DEFLATED, -15)
    return plain[:head] + z.compress(data) + z.flush()


put('dicom_deflate_bomb.dcm', dicom_deflated(32 << 20))
