/*
 * test_volume_hostile.c - corrupt and hostile volume files. A table of
 * inputs, each with the status it must give and a piece of the message it
 * must print (the file name and the field); then every prefix of valid
 * NRRD, NIfTI (1, 2, gzip) and npy files, which must all fail cleanly; then
 * seeded random byte corruption of the same files, which must never crash
 * or read out of bounds (run under valgrind or ISOSURF_SANITIZE).
 */
#include "test_bytes.h"
#include "test_util.h"

#include <stdint.h>
#include <sys/types.h>
#include <unistd.h>

/* Deterministic pseudo-random bytes (xorshift). */
static uint64_t rng_next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* ---- valid files to start from -------------------------------------------- */

static bytes valid_nrrd(const char *encoding_line, const bytes *data)
{
    bytes b = {0};
    b_str(&b, "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 4 3 2\nendian: little\n");
    b_str(&b, encoding_line);
    b_str(&b, "spacings: 1 1 1\n\n");
    b_put(&b, data->p, data->n);
    return b;
}

static bytes ascii_nrrd(void)
{
    bytes b = {0};
    b_str(&b, "NRRD0005\ntype: double\ndimension: 2\nsizes: 3 2\nencoding: ascii\n"
              "space directions: (1,0) (0,2)\nspace origin: (3,4)\n\n1.5 -2 3e3\n4 nan 6");
    return b;
}

static bytes ushort_data(size_t n)
{
    bytes d = {0};
    for (size_t i = 0; i < n; i++) {
        unsigned char t[2] = {(unsigned char)(i * 37), (unsigned char)(i * 11)};
        b_put(&d, t, 2);
    }
    return d;
}

/* NIfTI-1, little endian, int16 4x3x2, vox_offset 352, then `extra` samples. */
static bytes valid_nifti1(long extra)
{
    const int dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
    const float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    bytes b = b_nifti1_header(0, 4, 16, dim, pixdim, 352.0f);
    bytes d = ushort_data((size_t)(24 + extra));
    b_put(&b, d.p, d.n);
    free(d.p);
    return b;
}

static bytes valid_nifti2(void)
{
    const int64_t dim[8] = {3, 2, 2, 2, 1, 1, 1, 1};
    const double pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    bytes b = b_nifti2_header(0, 16, 32, dim, pixdim);
    for (int i = 0; i < 8; i++) {
        unsigned char t[4] = {0, 0, (unsigned char)(i * 16), 0x3f};
        b_put(&b, t, 4);
    }
    return b;
}

static bytes npy_of(int major, const char *dict, size_t data_bytes)
{
    bytes b = {0};
    b_put(&b, "\x93NUMPY", 6);
    unsigned char v[2] = {(unsigned char)major, 0};
    b_put(&b, v, 2);
    size_t pre = major == 1 ? 10 : 12, len = strlen(dict) + 1;
    while ((pre + len) % 64)
        len++;
    unsigned char l[4] = {(unsigned char)len, (unsigned char)(len >> 8), 0, 0};
    b_put(&b, l, major == 1 ? 2 : 4);
    b_str(&b, dict);
    b_fill(&b, ' ', len - strlen(dict) - 1);
    b_str(&b, "\n");
    b_fill(&b, 0x41, data_bytes);
    return b;
}

/* ---- the table ------------------------------------------------------------ */

typedef struct hostile_case {
    const char *name; /* file name in the scratch folder */
    void (*build)(bytes *b, const char *name);
    isosurf_status status;
    const char *message; /* must appear in the error message */
    int raw;             /* read with raw options */
} hostile_case;

/* NRRD header text with sizes/type/encoding lines swapped in. */
static void nrrd_text(bytes *b, const char *type, const char *sizes, const char *rest)
{
    b_str(b, "NRRD0004\n");
    if (type)
        b_str(b, type);
    b_str(b, "dimension: 3\n");
    if (sizes)
        b_str(b, sizes);
    b_str(b, rest);
}

#define NRRD_CASE(fn, type, sizes, rest, data_bytes)                                               \
    static void fn(bytes *b, const char *name)                                                     \
    {                                                                                              \
        (void)name;                                                                                \
        nrrd_text(b, type, sizes, rest);                                                           \
        b_fill(b, 7, data_bytes);                                                                  \
    }

NRRD_CASE(nrrd_zero, "type: uchar\n", "sizes: 0 4 4\n", "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_neg, "type: uchar\n", "sizes: 4 -3 4\n", "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_overflow, "type: uchar\n", "sizes: 4294967296 4294967296 4294967296\n",
          "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_huge, "type: float\n", "sizes: 1000 1000 1000\n",
          "endian: little\nencoding: raw\n\n", 10)
NRRD_CASE(nrrd_trunc, "type: uchar\n", "sizes: 4 4 4\n", "encoding: raw\n\n", 63)
NRRD_CASE(nrrd_type, "type: quaternion\n", "sizes: 4 4 4\n", "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_int64, "type: int64\n", "sizes: 4 4 4\n", "encoding: raw\n\n", 512)
NRRD_CASE(nrrd_no_type, NULL, "sizes: 4 4 4\n", "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_no_sizes, "type: uchar\n", NULL, "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_no_encoding, "type: uchar\n", "sizes: 4 4 4\n", "\n", 64)
NRRD_CASE(nrrd_no_endian, "type: short\n", "sizes: 4 4 4\n", "encoding: raw\n\n", 128)
NRRD_CASE(nrrd_bzip2, "type: uchar\n", "sizes: 4 4 4\n", "encoding: bzip2\n\n", 64)
NRRD_CASE(nrrd_bad_encoding, "type: uchar\n", "sizes: 4 4 4\n", "encoding: zip\n\n", 64)
NRRD_CASE(nrrd_count, "type: uchar\n", "sizes: 4 4\n", "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_no_blank, "type: uchar\n", "sizes: 4 4 4\n", "encoding: raw\n", 0)
NRRD_CASE(nrrd_byte_skip, "type: uchar\n", "sizes: 4 4 4\n", "encoding: raw\nbyte skip: -5\n\n", 64)
NRRD_CASE(nrrd_dup, "type: uchar\ntype: uchar\n", "sizes: 4 4 4\n", "encoding: raw\n\n", 64)
NRRD_CASE(nrrd_dirs, "type: uchar\n", "sizes: 4 4 4\n",
          "space dimension: 3\nspace directions: (1,0,0) (0,1,0) (0,0,1\nencoding: raw\n\n", 64)
NRRD_CASE(nrrd_origin, "type: uchar\n", "sizes: 4 4 4\n",
          "space origin: (1,nan,0)\nencoding: raw\n\n", 64)
NRRD_CASE(nrrd_list, "type: uchar\n", "sizes: 4 4 4\n", "encoding: raw\ndata file: LIST\n", 0)
NRRD_CASE(nrrd_big_skip, "type: uchar\n", "sizes: 4 4 4\n", "encoding: raw\nbyte skip: 100000\n\n",
          64)

static void nrrd_magic(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRX0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\n\nx");
}

static void nrrd_version(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0009\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\n\nx");
}

static void nrrd_dim5(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 5\nsizes: 2 2 2 2 2\nencoding: raw\n\n");
    b_fill(b, 1, 32);
}

static void nrrd_dim0(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 0\nsizes: 2\nencoding: raw\n\n");
}

static void nrrd_detached_missing(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
             "data file: missing_data.raw\n");
}

static void nrrd_line_skip(bytes *b, const char *name)
{
    (void)name;
    test_write_file(test_path("one_line.raw"), "12345678\n", 9);
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
             "line skip: 10\ndata file: one_line.raw\n");
}

/* gzip-encoded NRRD, 4x4x4 uchar (64 bytes), holding `n` inflated bytes. */
static void nrrd_gz(bytes *b, size_t n, size_t keep_compressed)
{
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n");
    unsigned char raw[4096];
    uint64_t s = 12345;
    for (size_t i = 0; i < n; i++)
        raw[i] = (unsigned char)rng_next(&s); /* incompressible */
    bytes z = gzip_of(raw, n);
    b_put(b, z.p, keep_compressed && keep_compressed < z.n ? keep_compressed : z.n);
    free(z.p);
}

static void nrrd_gz_past(bytes *b, const char *name)
{
    (void)name, nrrd_gz(b, 100, 0);
}
static void nrrd_gz_short(bytes *b, const char *name)
{
    (void)name, nrrd_gz(b, 40, 0);
}
static void nrrd_gz_trunc(bytes *b, const char *name)
{
    (void)name, nrrd_gz(b, 64, 40);
}
static void nrrd_gz_no_trailer(bytes *b, const char *name)
{
    (void)name;
    bytes z = gzip_of("0123456789012345678901234567890123456789012345678901234567890123", 64);
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n");
    b_put(b, z.p, z.n - 8); /* CRC32 and ISIZE missing */
    free(z.p);
}

static void nrrd_gz_corrupt(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n");
    b_put(b, "\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", 10);
    b_fill(b, 0xff, 50);
}

static void nrrd_gz_bomb(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1000 1000 1000\nencoding: gzip\n\n");
    bytes z = gzip_of("tiny", 4);
    b_put(b, z.p, z.n);
    free(z.p);
}

static void nrrd_ascii_short(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n"
             "1     2     3      \n");
}

static void nrrd_ascii_room(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100 100 100\nencoding: ascii\n\n1 2\n");
}

static void nrrd_ascii_range(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n7 300\n");
}

static void nrrd_ascii_junk(bytes *b, const char *name)
{
    (void)name;
    b_str(b, "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n7 abc\n");
}

/* NIfTI-1 variants. */
static void nii_set16(bytes *b, size_t at, int v, long extra)
{
    *b = valid_nifti1(extra);
    b_set_uint(b, at, (uint64_t)(int64_t)v, 2, 0);
}

static void nii_dim_neg(bytes *b, const char *n)
{
    (void)n, nii_set16(b, 44, -3, 0);
}
static void nii_dim_zero(bytes *b, const char *n)
{
    (void)n, nii_set16(b, 42, 0, 0);
}
static void nii_dim0(bytes *b, const char *n)
{
    (void)n, nii_set16(b, 40, 9, 0);
}
static void nii_dtype_i64(bytes *b, const char *n)
{
    (void)n, nii_set16(b, 70, 1024, 0);
}
static void nii_dtype_odd(bytes *b, const char *n)
{
    (void)n, nii_set16(b, 70, 3, 0);
}
static void nii_trunc(bytes *b, const char *n)
{
    (void)n, *b = valid_nifti1(-1);
}

static void nii_time(bytes *b, const char *n)
{
    (void)n;
    nii_set16(b, 40, 4, 0);
    b_set_uint(b, 48, 5, 2, 0);
}

static void nii_vox_past(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    b_set_f32(b, 108, 100000.0f, 0);
}

static void nii_vox_small(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    b_set_f32(b, 108, 100.0f, 0);
}

static void nii_magic(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    memcpy(b->p + 344, "xyz", 4);
}

static void nii_sizeof(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    b_set_uint(b, 0, 349, 4, 0);
}

static void nii_pixdim(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    b_set_f32(b, 80, NAN, 0);
}

static void nii_short_header(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    b->n = 200;
}

static void nii_ni1(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti1(0);
    memcpy(b->p + 344, "ni1", 4);
}

static void nii2_overflow(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti2();
    for (int i = 1; i <= 3; i++)
        b_set_uint(b, 16 + 8 * (size_t)i, (uint64_t)1 << 40, 8, 0);
}

static void nii2_huge(bytes *b, const char *n)
{
    (void)n;
    *b = valid_nifti2();
    for (int i = 1; i <= 3; i++)
        b_set_uint(b, 16 + 8 * (size_t)i, 100000, 8, 0);
}

static void nii_gz_with(bytes *b, long extra)
{
    bytes plain = valid_nifti1(extra);
    *b = gzip_of(plain.p, plain.n);
    free(plain.p);
}

static void nii_gz_past(bytes *b, const char *n)
{
    (void)n, nii_gz_with(b, 5);
}
static void nii_gz_short(bytes *b, const char *n)
{
    (void)n, nii_gz_with(b, -5);
}

static void nii_gz_bomb(bytes *b, const char *n)
{
    (void)n;
    bytes plain = valid_nifti1(0);
    b_set_uint(&plain, 42, 30000, 2, 0);
    b_set_uint(&plain, 44, 30000, 2, 0);
    b_set_uint(&plain, 46, 30000, 2, 0);
    *b = gzip_of(plain.p, plain.n);
    free(plain.p);
}

/* npy variants. */
static void npy_hdrlen(bytes *b, const char *n)
{
    (void)n;
    b_put(b, "\x93NUMPY\x01\x00\x60\xea", 10); /* header_len 60000 */
    b_str(b, "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }\n");
}

static void npy_hdrlen_v2(bytes *b, const char *n)
{
    (void)n;
    b_put(b, "\x93NUMPY\x02\x00\xff\xff\xff\xff", 12);
    b_str(b, "{}");
}

#define NPY_CASE(fn, dict, data_bytes)                                                             \
    static void fn(bytes *b, const char *name)                                                     \
    {                                                                                              \
        (void)name;                                                                                \
        *b = npy_of(1, dict, data_bytes);                                                          \
    }

NPY_CASE(npy_trunc, "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 4, 4), }", 100)
NPY_CASE(npy_zero, "{'descr': '<f4', 'fortran_order': False, 'shape': (0, 4, 4), }", 0)
NPY_CASE(npy_overflow,
         "{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296, "
         "4294967296), }",
         16)
NPY_CASE(npy_bigdim, "{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999,), }",
         16)
NPY_CASE(npy_c16, "{'descr': '<c16', 'fortran_order': False, 'shape': (2,), }", 32)
NPY_CASE(npy_i8, "{'descr': '<i8', 'fortran_order': False, 'shape': (2,), }", 16)
NPY_CASE(npy_4d, "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 2, 2, 2), }", 16)
NPY_CASE(npy_no_shape, "{'descr': '|u1', 'fortran_order': False, }", 16)
NPY_CASE(npy_struct, "{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (2,), }", 16)
NPY_CASE(npy_neg, "{'descr': '|u1', 'fortran_order': False, 'shape': (-1, 4), }", 16)
NPY_CASE(npy_bool_word, "{'descr': '|u1', 'fortran_order': Maybe, 'shape': (2,), }", 16)
NPY_CASE(npy_extra_key, "{'descr': '|u1', 'fortran_order': False, 'shape': (2,), 'x': 1}", 16)
NPY_CASE(npy_unterminated, "{'descr': '|u1, 'fortran_order': False, 'shape': (2,)", 16)

static void npy_magic(bytes *b, const char *n)
{
    (void)n;
    *b = npy_of(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (2,), }", 2);
    b->p[5] = 'Z';
}

static void npy_version(bytes *b, const char *n)
{
    (void)n;
    *b = npy_of(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (2,), }", 2);
    b->p[6] = 4;
}

/* raw: 4x4x4 u16 wants 128 bytes. */
static void raw_short(bytes *b, const char *n)
{
    (void)n, b_fill(b, 1, 100);
}
static void raw_offset(bytes *b, const char *n)
{
    (void)n, b_fill(b, 1, 200);
}
static void junk_file(bytes *b, const char *n)
{
    (void)n, b_str(b, "hello, world\n");
}
static void empty_file(bytes *b, const char *n)
{
    (void)n;
}

static const hostile_case cases[] = {
    {"zero.nrrd", nrrd_zero, ISOSURF_ERR_FORMAT,
     "zero.nrrd: sizes: '0 4 4': every size must be at least 1", 0},
    {"neg.nrrd", nrrd_neg, ISOSURF_ERR_FORMAT, "neg.nrrd: sizes: '4 -3 4': every size", 0},
    {"overflow.nrrd", nrrd_overflow, ISOSURF_ERR_TOO_LARGE,
     "sizes: '4294967296 4294967296 4294967296'", 0},
    {"huge.nrrd", nrrd_huge, ISOSURF_ERR_FORMAT, "huge.nrrd: data needs 4000000000 bytes", 0},
    {"trunc.nrrd", nrrd_trunc, ISOSURF_ERR_FORMAT, "trunc.nrrd: data needs 64 bytes", 0},
    {"type.nrrd", nrrd_type, ISOSURF_ERR_FORMAT, "type.nrrd: type: 'quaternion'", 0},
    {"int64.nrrd", nrrd_int64, ISOSURF_ERR_UNSUPPORTED, "int64.nrrd: type: 'int64': 64-bit", 0},
    {"no_type.nrrd", nrrd_no_type, ISOSURF_ERR_FORMAT,
     "no_type.nrrd: missing required field 'type'", 0},
    {"no_sizes.nrrd", nrrd_no_sizes, ISOSURF_ERR_FORMAT, "missing required field 'sizes'", 0},
    {"no_enc.nrrd", nrrd_no_encoding, ISOSURF_ERR_FORMAT, "missing required field 'encoding'", 0},
    {"no_endian.nrrd", nrrd_no_endian, ISOSURF_ERR_FORMAT, "no_endian.nrrd: missing field 'endian'",
     0},
    {"bzip2.nrrd", nrrd_bzip2, ISOSURF_ERR_UNSUPPORTED, "encoding: 'bzip2'", 0},
    {"zip.nrrd", nrrd_bad_encoding, ISOSURF_ERR_FORMAT, "encoding: 'zip' is not a NRRD encoding",
     0},
    {"count.nrrd", nrrd_count, ISOSURF_ERR_FORMAT, "sizes: '4 4' has 2 values but dimension is 3",
     0},
    {"no_blank.nrrd", nrrd_no_blank, ISOSURF_ERR_FORMAT,
     "no_blank.nrrd: the header has no 'data file'", 0},
    {"byte_skip.nrrd", nrrd_byte_skip, ISOSURF_ERR_FORMAT, "byte skip: '-5'", 0},
    {"big_skip.nrrd", nrrd_big_skip, ISOSURF_ERR_FORMAT, "big_skip.nrrd: data needs 64 bytes", 0},
    {"dup.nrrd", nrrd_dup, ISOSURF_ERR_FORMAT, "field 'type' appears twice", 0},
    {"dirs.nrrd", nrrd_dirs, ISOSURF_ERR_FORMAT, "dirs.nrrd: space directions:", 0},
    {"origin.nrrd", nrrd_origin, ISOSURF_ERR_FORMAT, "origin.nrrd: space origin: '(1,nan,0)'", 0},
    {"list.nhdr", nrrd_list, ISOSURF_ERR_UNSUPPORTED, "list.nhdr: data file: 'LIST'", 0},
    {"magic.nrrd", nrrd_magic, ISOSURF_ERR_FORMAT, "magic.nrrd: not a NRRD file", 0},
    {"version.nrrd", nrrd_version, ISOSURF_ERR_UNSUPPORTED, "magic 'NRRD0009'", 0},
    {"dim5.nrrd", nrrd_dim5, ISOSURF_ERR_UNSUPPORTED,
     "dim5.nrrd: dimension 5 with sizes '2 2 2 2 2'", 0},
    {"dim0.nrrd", nrrd_dim0, ISOSURF_ERR_FORMAT, "dim0.nrrd: dimension: '0'", 0},
    {"detached.nhdr", nrrd_detached_missing, ISOSURF_ERR_IO, "detached.nhdr: data file: ", 0},
    {"line_skip.nhdr", nrrd_line_skip, ISOSURF_ERR_FORMAT, "one_line.raw: line skip: 10 lines", 0},
    {"gz_past.nrrd", nrrd_gz_past, ISOSURF_ERR_FORMAT,
     "gz_past.nrrd: gzip data inflates past the declared 64 bytes", 0},
    {"gz_short.nrrd", nrrd_gz_short, ISOSURF_ERR_FORMAT,
     "gz_short.nrrd: gzip data ends after 40 of 64 bytes", 0},
    {"gz_trunc.nrrd", nrrd_gz_trunc, ISOSURF_ERR_FORMAT, "gz_trunc.nrrd: gzip data ends after", 0},
    {"gz_no_trailer.nrrd", nrrd_gz_no_trailer, ISOSURF_ERR_FORMAT,
     "gz_no_trailer.nrrd: gzip data is truncated", 0},
    {"gz_corrupt.nrrd", nrrd_gz_corrupt, ISOSURF_ERR_FORMAT,
     "gz_corrupt.nrrd: gzip data is corrupt", 0},
    {"gz_bomb.nrrd", nrrd_gz_bomb, ISOSURF_ERR_FORMAT,
     "gz_bomb.nrrd: the header declares 1000000000 bytes", 0},
    {"ascii_short.nrrd", nrrd_ascii_short, ISOSURF_ERR_FORMAT,
     "ascii data ends after 3 of 8 samples", 0},
    {"ascii_room.nrrd", nrrd_ascii_room, ISOSURF_ERR_FORMAT, "cannot hold 1000000 samples", 0},
    {"ascii_range.nrrd", nrrd_ascii_range, ISOSURF_ERR_FORMAT,
     "ascii sample 1: '300' is not a u8 value", 0},
    {"ascii_junk.nrrd", nrrd_ascii_junk, ISOSURF_ERR_FORMAT, "ascii sample 1: cannot parse 'abc",
     0},

    {"dim_neg.nii", nii_dim_neg, ISOSURF_ERR_FORMAT, "dim_neg.nii: dim[2] = -3 is not positive", 0},
    {"dim_zero.nii", nii_dim_zero, ISOSURF_ERR_FORMAT, "dim_zero.nii: dim[1] = 0 is not positive",
     0},
    {"dim0.nii", nii_dim0, ISOSURF_ERR_FORMAT, "dim0.nii: dim[0] = 9", 0},
    {"time.nii", nii_time, ISOSURF_ERR_UNSUPPORTED, "time.nii: 4-D volume with 5 time points", 0},
    {"i64.nii", nii_dtype_i64, ISOSURF_ERR_UNSUPPORTED, "i64.nii: datatype 1024 (int64)", 0},
    {"odd.nii", nii_dtype_odd, ISOSURF_ERR_UNSUPPORTED, "odd.nii: datatype 3", 0},
    {"trunc.nii", nii_trunc, ISOSURF_ERR_FORMAT, "trunc.nii: data needs 48 bytes at vox_offset 352",
     0},
    {"vox_past.nii", nii_vox_past, ISOSURF_ERR_FORMAT,
     "vox_past.nii: data needs 48 bytes at vox_offset 100000", 0},
    {"vox_small.nii", nii_vox_small, ISOSURF_ERR_FORMAT, "vox_small.nii: vox_offset = 100", 0},
    {"magic.nii", nii_magic, ISOSURF_ERR_FORMAT, "magic.nii: magic:", 0},
    {"sizeof.nii", nii_sizeof, ISOSURF_ERR_FORMAT,
     "sizeof.nii: not a NIfTI file: sizeof_hdr is 349", 0},
    {"pixdim.nii", nii_pixdim, ISOSURF_ERR_FORMAT, "pixdim.nii: pixdim[1] = nan", 0},
    {"short_hdr.nii", nii_short_header, ISOSURF_ERR_FORMAT,
     "short_hdr.nii: header ends after 200 of 348 bytes", 0},
    {"ni1.nii", nii_ni1, ISOSURF_ERR_UNSUPPORTED, "ni1.nii: magic \"ni1\"", 0},
    {"n2_overflow.nii", nii2_overflow, ISOSURF_ERR_TOO_LARGE, "n2_overflow.nii: dim", 0},
    {"n2_huge.nii", nii2_huge, ISOSURF_ERR_FORMAT, "n2_huge.nii: data needs 4000000000000000 bytes",
     0},
    {"gz_past.nii.gz", nii_gz_past, ISOSURF_ERR_FORMAT,
     "gz_past.nii.gz: gzip data inflates past the declared 400 bytes", 0},
    {"gz_short.nii.gz", nii_gz_short, ISOSURF_ERR_FORMAT,
     "gz_short.nii.gz: gzip data ends after 390 of 400 bytes", 0},
    {"gz_bomb.nii.gz", nii_gz_bomb, ISOSURF_ERR_FORMAT, "gz_bomb.nii.gz: the header declares", 0},

    {"hdrlen.npy", npy_hdrlen, ISOSURF_ERR_FORMAT, "hdrlen.npy: header_len 60000 runs past the end",
     0},
    {"hdrlen2.npy", npy_hdrlen_v2, ISOSURF_ERR_FORMAT, "hdrlen2.npy: header_len 4294967295", 0},
    {"trunc.npy", npy_trunc, ISOSURF_ERR_FORMAT,
     "trunc.npy: data needs 256 bytes but the file has 100 after the header", 0},
    {"zero.npy", npy_zero, ISOSURF_ERR_FORMAT,
     "zero.npy: shape (0, 4, 4): every size must be at least 1", 0},
    {"overflow.npy", npy_overflow, ISOSURF_ERR_TOO_LARGE,
     "overflow.npy: shape (4294967296, 4294967296, 4294967296)", 0},
    {"bigdim.npy", npy_bigdim, ISOSURF_ERR_TOO_LARGE, "bigdim.npy: shape:", 0},
    {"c16.npy", npy_c16, ISOSURF_ERR_UNSUPPORTED, "c16.npy: descr: '<c16'", 0},
    {"i8.npy", npy_i8, ISOSURF_ERR_UNSUPPORTED, "i8.npy: descr: '<i8'", 0},
    {"4d.npy", npy_4d, ISOSURF_ERR_UNSUPPORTED, "4d.npy: shape (2, 2, 2, 2): 4-D", 0},
    {"no_shape.npy", npy_no_shape, ISOSURF_ERR_FORMAT, "no_shape.npy: header: missing 'shape'", 0},
    {"struct.npy", npy_struct, ISOSURF_ERR_UNSUPPORTED, "struct.npy: descr: structured", 0},
    {"neg.npy", npy_neg, ISOSURF_ERR_FORMAT, "neg.npy: shape: negative", 0},
    {"maybe.npy", npy_bool_word, ISOSURF_ERR_FORMAT, "maybe.npy: fortran_order:", 0},
    {"extra_key.npy", npy_extra_key, ISOSURF_ERR_FORMAT,
     "extra_key.npy: header: unexpected key 'x'", 0},
    {"unterminated.npy", npy_unterminated, ISOSURF_ERR_FORMAT, "unterminated.npy: ", 0},
    {"magic.npy", npy_magic, ISOSURF_ERR_FORMAT, "magic.npy: not a .npy file", 0},
    {"version.npy", npy_version, ISOSURF_ERR_UNSUPPORTED, "version.npy: format version 4.0", 0},

    {"short.raw", raw_short, ISOSURF_ERR_FORMAT, "short.raw: raw data needs 128 bytes", 1},
    {"offset.raw", raw_offset, ISOSURF_ERR_FORMAT,
     "offset.raw: raw data needs 128 bytes (4 x 4 x 4 u16) at offset 100", 2},
    {"overflow.raw", raw_short, ISOSURF_ERR_TOO_LARGE, "overflow.raw: raw dims", 3},
    {"nodims.raw", raw_short, ISOSURF_ERR_INVALID_ARGUMENT,
     "nodims.raw: raw samples need their dims", 0},
    {"junk.xyz", junk_file, ISOSURF_ERR_FORMAT, "junk.xyz: unknown volume format", 0},
    {"empty.nii", empty_file, ISOSURF_ERR_FORMAT, "empty.nii: header ends after 0 bytes", 0},
    {"empty.nrrd", empty_file, ISOSURF_ERR_FORMAT, "empty.nrrd: empty file", 0},
    {"empty.npy", empty_file, ISOSURF_ERR_FORMAT, "empty.npy: not a .npy file", 0},
};

static void run_case(const hostile_case *c)
{
    bytes b = {0};
    c->build(&b, c->name);
    const char *path = test_path(c->name);
    test_write_file(path, b.p, b.n);
    free(b.p);
    isosurf_read_options o = {0};
    if (c->raw) {
        size_t n = c->raw == 3 ? (size_t)1 << 32 : 4;
        o.raw_dims[0] = o.raw_dims[1] = o.raw_dims[2] = n;
        o.raw_dtype = ISOSURF_U16;
        o.raw_offset = c->raw == 2 ? 100 : 0;
    }
    isosurf_volume_data d;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(path, &o, &d, &err);
    CHECK_MSG(st == c->status, "%s: expected %s, got %s: %s", c->name,
              isosurf_status_name(c->status), isosurf_status_name(st), err.message);
    CHECK_MSG(st == ISOSURF_OK || strstr(err.message, c->message) != NULL,
              "%s: message '%s' lacks '%s'", c->name, err.message, c->message);
    CHECK(st != ISOSURF_OK || d.data != NULL);
    CHECK(st == ISOSURF_OK || d.data == NULL);
    isosurf_volume_data_free(&d);
}

/* Files that are not regular files fail with IO; a FIFO must not block. */
static void test_special_files(void)
{
    isosurf_volume_data d;
    isosurf_error err;
    CHECK(isosurf_read_volume(test_path("does_not_exist.nrrd"), NULL, &d, &err) == ISOSURF_ERR_IO);
    CHECK(strstr(err.message, "does_not_exist.nrrd: cannot open") != NULL);
    mkdir(test_path("a_dir.nrrd"), 0755);
    CHECK(isosurf_read_volume(test_path("a_dir.nrrd"), NULL, &d, &err) == ISOSURF_ERR_IO);
    CHECK(strstr(err.message, "not a regular file") != NULL);
    const char *fifo = test_path("a_fifo.npy");
    unlink(fifo);
    if (mkfifo(fifo, 0644) == 0) {
        CHECK(isosurf_read_volume(fifo, NULL, &d, &err) == ISOSURF_ERR_IO);
        unlink(fifo);
    }
    CHECK(isosurf_read_volume(test_path("a_fifo_guess"), NULL, &d, &err) == ISOSURF_ERR_IO);
}

/* ---- every prefix, and random corruption ---------------------------------- */

typedef struct sample_file {
    const char *name;
    bytes b;
} sample_file;

static void expect_ok(const char *path)
{
    isosurf_volume_data d;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(path, NULL, &d, &err);
    CHECK_MSG(st == ISOSURF_OK, "%s: the valid file fails: %s", path, err.message);
    isosurf_volume_data_free(&d);
}

static void test_prefixes(const sample_file *f)
{
    const char *path = test_path(f->name);
    test_write_file(path, f->b.p, f->b.n);
    expect_ok(path);
    const char *base = strrchr(path, '/') + 1;
    size_t failures = 0;
    for (size_t n = 0; n < f->b.n; n++) {
        test_write_file(path, f->b.p, n);
        isosurf_volume_data d;
        isosurf_error err;
        isosurf_status st = isosurf_read_volume(path, NULL, &d, &err);
        if (st == ISOSURF_OK || d.data != NULL || strstr(err.message, base) == NULL) {
            failures++;
            fprintf(stderr, "%s: prefix of %zu bytes: %s: %s\n", f->name, n,
                    isosurf_status_name(st), err.message);
        }
        isosurf_volume_data_free(&d);
    }
    CHECK_MSG(failures == 0, "%s: %zu prefixes did not fail cleanly", f->name, failures);
}

static void test_corruption(const sample_file *f, uint64_t seed, int rounds)
{
    const char *path = test_path(f->name);
    unsigned char *m = malloc(f->b.n);
    int ok = 0;
    for (int r = 0; r < rounds; r++) {
        memcpy(m, f->b.p, f->b.n);
        int flips = 1 + (int)(rng_next(&seed) % 4);
        for (int i = 0; i < flips; i++) {
            size_t at = (size_t)(rng_next(&seed) % f->b.n);
            uint64_t how = rng_next(&seed);
            m[at] = how & 1 ? (unsigned char)(how >> 8)
                            : (unsigned char)(m[at] ^ (1u << (how >> 8) % 8));
        }
        test_write_file(path, m, f->b.n);
        isosurf_volume_data d;
        isosurf_error err;
        isosurf_status st = isosurf_read_volume(path, NULL, &d, &err);
        if (st == ISOSURF_OK) {
            ok++;
            size_t want =
                isosurf_dtype_size(d.view.dtype) * d.view.dims[0] * d.view.dims[1] * d.view.dims[2];
            CHECK(d.data && d.data_size == want);
        } else {
            CHECK(d.data == NULL && err.message[0] != '\0');
        }
        isosurf_volume_data_free(&d);
    }
    free(m);
    (void)ok;
}

int main(void)
{
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        run_case(&cases[i]);
    test_special_files();

    bytes data = ushort_data(24);
    bytes gz = gzip_of(data.p, data.n);
    bytes n1 = valid_nifti1(0);
    sample_file files[] = {
        {"valid.nrrd", valid_nrrd("encoding: raw\n", &data)},
        {"valid_gz.nrrd", valid_nrrd("encoding: gzip\n", &gz)},
        {"valid.nii", valid_nifti1(0)},
        {"valid2.nii", valid_nifti2()},
        {"valid.nii.gz", gzip_of(n1.p, n1.n)},
        {"valid.npy",
         npy_of(1, "{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4), }", 48)},
        {"valid2.npy", npy_of(2, "{'descr': '>f4', 'fortran_order': True, 'shape': (3, 4), }", 48)},
        {"valid_ascii.nrrd", ascii_nrrd()},
    };
    size_t nfiles = sizeof files / sizeof files[0];
    for (size_t i = 0; i < nfiles; i++)
        test_prefixes(&files[i]);
    /* ISOSURF_HOSTILE_ROUNDS raises the corruption rounds for a longer soak. */
    const char *env = getenv("ISOSURF_HOSTILE_ROUNDS");
    int rounds = env && atoi(env) > 0 ? atoi(env) : 400;
    for (size_t i = 0; i < nfiles; i++)
        test_corruption(&files[i], 0x9e3779b97f4a7c15ull + i, rounds);
    for (size_t i = 0; i < nfiles; i++)
        free(files[i].b.p);
    free(data.p), free(gz.p), free(n1.p);
    return test_finish("test_volume_hostile");
}
