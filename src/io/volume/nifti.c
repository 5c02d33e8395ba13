/*
 * nifti.c - NIfTI-1 and NIfTI-2 single-file images (.nii, .nii.gz), after the
 * NIfTI-1 header nifti1.h (DFWG, 2004) and nifti2.h (2011).
 *
 * Read: the byte order is the one in which sizeof_hdr reads 348 (NIfTI-1) or
 * 540 (NIfTI-2); magic "n+1" or "n+2" (single file), or "ni1" for a .hdr
 * whose samples are in the .img beside it. A gzip file (by magic, whatever
 * its name) is inflated as a stream: the header first, then the samples at
 * vox_offset, never past vox_offset + the sample bytes. Dims: dim[0] 1-7;
 * axes above 3 must have size 1 ("4-D volume with N time points" is
 * UNSUPPORTED). Datatypes u8 i8 u16 i16 u32 i32 f32 f64. Spacing |pixdim[1..3]|
 * (0 means 1). value_scale/value_offset from scl_slope/scl_inter, where a
 * slope of 0 or a non-finite slope means no scaling (the standard's rule).
 * Origin: the sform translation (srow_x/y/z[3]) when sform_code > 0, else
 * the qform offsets when qform_code > 0, else 0. Orientation (RAS): the
 * sform's 3x3 part when sform_code > 0 (spacing its column norms, direction
 * its normalised columns), else the qform's rotation (NIfTI-1 header
 * comments, method 2: a = sqrt(1 - b^2 - c^2 - d^2), the third column
 * times qfac = pixdim[0], -1 or else 1), else none (space UNKNOWN).
 *
 * Write: NIfTI-1 (vox_offset 352, little endian, qform and sform code 1 with
 * an axis-aligned transform holding spacing and origin, scl_slope/scl_inter
 * from value_scale/value_offset); NIfTI-2 (vox_offset 544) when a dim exceeds
 * 32767 or a value does not fit a float. gzip-compressed with the flag or a
 * .gz name.
 */
#include "volume_formats.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define NIFTI1_SIZE 348
#define NIFTI2_SIZE 540
#define NIFTI1_VOX_OFFSET 352
#define NIFTI2_VOX_OFFSET 544

/* The fields this reader uses, in native form, for both versions. */
typedef struct nifti_header {
    int version;    /* 1 or 2 */
    int big_endian; /* byte order of the file */
    int detached;   /* magic "ni1": samples in a separate .img */
    int64_t dim[8];
    int datatype;
    double pixdim[8];
    double vox_offset;
    double scl_slope, scl_inter;
    int qform_code, sform_code;
    double quatern[3]; /* b, c, d */
    double qoffset[3];
    double srow[3][4];
} nifti_header;

/* ---- byte access ---------------------------------------------------------- */

static uint64_t get_uint(const unsigned char *p, int n, int be)
{
    uint64_t v = 0;
    for (int i = 0; i < n; i++)
        v = (v << 8) | p[be ? i : n - 1 - i];
    return v;
}

static int64_t get_i16(const unsigned char *p, int be)
{
    return (int16_t)get_uint(p, 2, be);
}
static int64_t get_i32(const unsigned char *p, int be)
{
    return (int32_t)get_uint(p, 4, be);
}
static int64_t get_i64(const unsigned char *p, int be)
{
    return (int64_t)get_uint(p, 8, be);
}

static double get_f32(const unsigned char *p, int be)
{
    uint32_t u = (uint32_t)get_uint(p, 4, be);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static double get_f64(const unsigned char *p, int be)
{
    uint64_t u = get_uint(p, 8, be);
    double d;
    memcpy(&d, &u, 8);
    return d;
}

static void put_uint(unsigned char *p, uint64_t v, int n)
{
    for (int i = 0; i < n; i++, v >>= 8)
        p[i] = (unsigned char)v;
}

static void put_f32(unsigned char *p, double v)
{
    float f = (float)v;
    uint32_t u;
    memcpy(&u, &f, 4);
    put_uint(p, u, 4);
}

static void put_f64(unsigned char *p, double v)
{
    uint64_t u;
    memcpy(&u, &v, 8);
    put_uint(p, u, 8);
}

int isosurf__nifti_sniff(const unsigned char *head, size_t n)
{
    if (n < 4)
        return 0;
    int64_t le = get_i32(head, 0), be = get_i32(head, 1);
    return le == NIFTI1_SIZE || le == NIFTI2_SIZE || be == NIFTI1_SIZE || be == NIFTI2_SIZE;
}

/* ---- header decoding ------------------------------------------------------ */

static void decode_v1(const unsigned char *h, int be, nifti_header *x)
{
    for (int i = 0; i < 8; i++) {
        x->dim[i] = get_i16(h + 40 + 2 * i, be);
        x->pixdim[i] = get_f32(h + 76 + 4 * i, be);
    }
    x->datatype = (int)get_i16(h + 70, be);
    x->vox_offset = get_f32(h + 108, be);
    x->scl_slope = get_f32(h + 112, be);
    x->scl_inter = get_f32(h + 116, be);
    x->qform_code = (int)get_i16(h + 252, be);
    x->sform_code = (int)get_i16(h + 254, be);
    for (int c = 0; c < 3; c++) {
        x->quatern[c] = get_f32(h + 256 + 4 * c, be);
        x->qoffset[c] = get_f32(h + 268 + 4 * c, be);
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            x->srow[r][c] = get_f32(h + 280 + 16 * r + 4 * c, be);
}

static void decode_v2(const unsigned char *h, int be, nifti_header *x)
{
    for (int i = 0; i < 8; i++) {
        x->dim[i] = get_i64(h + 16 + 8 * i, be);
        x->pixdim[i] = get_f64(h + 104 + 8 * i, be);
    }
    x->datatype = (int)get_i16(h + 12, be);
    x->vox_offset = (double)get_i64(h + 168, be);
    x->scl_slope = get_f64(h + 176, be);
    x->scl_inter = get_f64(h + 184, be);
    x->qform_code = (int)get_i32(h + 344, be);
    x->sform_code = (int)get_i32(h + 348, be);
    for (int c = 0; c < 3; c++) {
        x->quatern[c] = get_f64(h + 352 + 8 * c, be);
        x->qoffset[c] = get_f64(h + 376 + 8 * c, be);
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            x->srow[r][c] = get_f64(h + 400 + 32 * r + 8 * c, be);
}

/* Recognises version and byte order from h[0..n), checks magic, decodes. */
static isosurf_status decode(const char *path, const unsigned char *h, size_t n, nifti_header *x,
                             isosurf_error *err)
{
    memset(x, 0, sizeof *x);
    ISOSURF_RETURN_IF(n < 4, err, ISOSURF_ERR_FORMAT,
                      "%s: header ends after %zu bytes (NIfTI needs 348 or 540)", path, n);
    int64_t le = get_i32(h, 0), be = get_i32(h, 1);
    x->big_endian = !(le == NIFTI1_SIZE || le == NIFTI2_SIZE);
    int64_t size = x->big_endian ? be : le;
    ISOSURF_RETURN_IF(size != NIFTI1_SIZE && size != NIFTI2_SIZE, err, ISOSURF_ERR_FORMAT,
                      "%s: not a NIfTI file: sizeof_hdr is %lld (expected 348 or 540)", path,
                      (long long)le);
    x->version = size == NIFTI1_SIZE ? 1 : 2;
    ISOSURF_RETURN_IF(n < (size_t)size, err, ISOSURF_ERR_FORMAT,
                      "%s: header ends after %zu of %lld bytes", path, n, (long long)size);
    if (x->version == 1) {
        const unsigned char *m = h + 344;
        ISOSURF_RETURN_IF(memcmp(m, "n+1", 4) != 0 && memcmp(m, "ni1", 4) != 0, err,
                          ISOSURF_ERR_FORMAT,
                          "%s: magic: bytes %02x %02x %02x %02x are not \"n+1\" or \"ni1\"", path,
                          m[0], m[1], m[2], m[3]);
        x->detached = m[1] == 'i';
        decode_v1(h, x->big_endian, x);
    } else {
        ISOSURF_RETURN_IF(memcmp(h + 4, "n+2", 4) != 0, err, ISOSURF_ERR_FORMAT,
                          "%s: magic: bytes %02x %02x %02x %02x are not \"n+2\"", path, h[4], h[5],
                          h[6], h[7]);
        decode_v2(h, x->big_endian, x);
    }
    return ISOSURF_OK;
}

/* ---- field checks --------------------------------------------------------- */

static isosurf_status map_datatype(const char *path, int code, isosurf_dtype *dtype,
                                   isosurf_error *err)
{
    static const struct {
        int code;
        int dtype; /* -1: known, unsupported */
        const char *name;
    } codes[] = {
        {2, ISOSURF_U8, "uint8"},     {4, ISOSURF_I16, "int16"},    {8, ISOSURF_I32, "int32"},
        {16, ISOSURF_F32, "float32"}, {64, ISOSURF_F64, "float64"}, {256, ISOSURF_I8, "int8"},
        {512, ISOSURF_U16, "uint16"}, {768, ISOSURF_U32, "uint32"}, {1, -1, "binary"},
        {32, -1, "complex64"},        {128, -1, "rgb24"},           {1024, -1, "int64"},
        {1280, -1, "uint64"},         {1536, -1, "float128"},       {1792, -1, "complex128"},
        {2048, -1, "complex256"},     {2304, -1, "rgba32"},
    };
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        if (codes[i].code != code)
            continue;
        ISOSURF_RETURN_IF(codes[i].dtype < 0, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: datatype %d (%s) is not supported", path, code, codes[i].name);
        *dtype = (isosurf_dtype)codes[i].dtype;
        return ISOSURF_OK;
    }
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED, "%s: datatype %d is not a supported code",
                        path, code);
}

static isosurf_status check_dims(const char *path, const nifti_header *x,
                                 const isosurf_read_options *o, isosurf_vol_layout *L,
                                 isosurf_error *err)
{
    int64_t nd = x->dim[0];
    ISOSURF_RETURN_IF(nd < 1 || nd > 7, err, ISOSURF_ERR_FORMAT,
                      "%s: dim[0] = %lld is not between 1 and 7", path, (long long)nd);
    for (int i = 1; i <= nd; i++)
        ISOSURF_RETURN_IF(x->dim[i] < 1, err, ISOSURF_ERR_FORMAT,
                          "%s: dim[%d] = %lld is not positive", path, i, (long long)x->dim[i]);
    ISOSURF_RETURN_IF(nd >= 4 && x->dim[4] > 1 && !(o->flags & ISOSURF_READ_TIME), err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: 4-D volume with %lld time points (dim[4]); choose one with --time T "
                      "(0..%lld) or --time all",
                      path, (long long)x->dim[4], (long long)x->dim[4] - 1);
    L->time_steps = nd >= 4 ? (size_t)x->dim[4] : 0;
    isosurf_status st = isosurf__vol_time_check(path, "the image", nd >= 4, L->time_steps, o, err);
    if (st)
        return st;
    for (int i = 5; i <= nd; i++)
        ISOSURF_RETURN_IF(x->dim[i] > 1, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: %lld-D volume with dim[%d] = %lld; only 3-D volumes are read", path,
                          (long long)nd, i, (long long)x->dim[i]);
    for (int a = 0; a < 3; a++) {
        int64_t n = a < nd ? x->dim[a + 1] : 1;
        ISOSURF_RETURN_IF((uint64_t)n > SIZE_MAX, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: dim[%d] = %lld is too large", path, a + 1, (long long)n);
        L->dims[a] = (size_t)n;
    }
    return ISOSURF_OK;
}

/* The rotation of a unit quaternion (a, b, c, d), column by column. */
static void quaternion_columns(double a, double b, double c, double d, double col[3][3])
{
    double r[3][3] = {
        {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
        {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
        {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b},
    };
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++)
            col[k][i] = r[i][k];
}

/* Space and direction from the sform, else the qform (see the top comment). */
static isosurf_status orient(const char *path, const nifti_header *x, isosurf_vol_layout *L,
                             isosurf_error *err)
{
    double col[3][3];
    if (x->sform_code > 0) {
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < 3; i++)
                col[k][i] = x->srow[i][k];
        return isosurf__vol_orient(path, "sform (srow_x/y/z)", L, ISOSURF_SPACE_RAS, col, 1, err);
    }
    if (x->qform_code <= 0)
        return ISOSURF_OK;
    double b = x->quatern[0], c = x->quatern[1], d = x->quatern[2];
    double s = b * b + c * c + d * d;
    ISOSURF_RETURN_IF(!isfinite(s), err, ISOSURF_ERR_FORMAT,
                      "%s: qform: quatern_b/c/d = %g %g %g are not finite", path, b, c, d);
    ISOSURF_RETURN_IF(s > 1 + 1e-5, err, ISOSURF_ERR_FORMAT,
                      "%s: qform: quatern_b/c/d = %g %g %g: b^2 + c^2 + d^2 = %g exceeds 1", path,
                      b, c, d, s);
    double a = s < 1 ? sqrt(1 - s) : 0.0;
    if (s > 1) { /* within rounding of 1: a 180-degree rotation */
        double n = sqrt(s);
        b /= n, c /= n, d /= n;
    }
    quaternion_columns(a, b, c, d, col);
    double qfac = x->pixdim[0] < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; i++)
        col[2][i] *= qfac;
    return isosurf__vol_orient(path, "qform (quatern_b/c/d)", L, ISOSURF_SPACE_RAS, col, 0, err);
}

static isosurf_status check_geometry(const char *path, const nifti_header *x, isosurf_vol_layout *L,
                                     isosurf_error *err)
{
    for (int a = 0; a < 3; a++) {
        double s = x->pixdim[a + 1];
        ISOSURF_RETURN_IF(!isfinite(s), err, ISOSURF_ERR_FORMAT,
                          "%s: pixdim[%d] = %g is not finite", path, a + 1, s);
        L->spacing[a] = s == 0 ? 1.0 : fabs(s);
    }
    static const char *srow_names[3] = {"srow_x", "srow_y", "srow_z"};
    static const char *q_names[3] = {"qoffset_x", "qoffset_y", "qoffset_z"};
    for (int a = 0; a < 3; a++) {
        double o = 0;
        const char *name = NULL;
        if (x->sform_code > 0) {
            o = x->srow[a][3];
            name = srow_names[a];
        } else if (x->qform_code > 0) {
            o = x->qoffset[a];
            name = q_names[a];
        }
        ISOSURF_RETURN_IF(!isfinite(o), err, ISOSURF_ERR_FORMAT, "%s: %s%s = %g is not finite",
                          path, name, x->sform_code > 0 ? "[3]" : "", o);
        L->origin[a] = o;
    }
    isosurf_status st = orient(path, x, L, err);
    if (st)
        return st;
    if (x->scl_slope != 0 && isfinite(x->scl_slope)) {
        L->value_scale = x->scl_slope;
        L->value_offset = isfinite(x->scl_inter) ? x->scl_inter : 0.0;
    }
    return ISOSURF_OK;
}

/* The .img beside a .hdr (magic "ni1"). */
static isosurf_status detached_path(const char *path, isosurf_vol_layout *L, isosurf_error *err)
{
    size_t n = strlen(path);
    ISOSURF_RETURN_IF(!isosurf__vol_ends_with(path, ".hdr"), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: magic \"ni1\" (samples in a separate .img) is only read from a .hdr "
                      "file",
                      path);
    snprintf(L->data_path, sizeof L->data_path, "%.*s%s", (int)(n - 4), path,
             path[n - 3] == 'H' ? ".IMG" : ".img");
    return ISOSURF_OK;
}

static isosurf_status check_offset(const char *path, const nifti_header *x, int gz,
                                   uint64_t file_size, size_t bytes, isosurf_vol_layout *L,
                                   isosurf_error *err)
{
    double off = x->vox_offset;
    double min = x->detached ? 0 : x->version == 1 ? NIFTI1_SIZE : NIFTI2_SIZE;
    ISOSURF_RETURN_IF(!(off >= min) || off != floor(off) || off > 9.0e18, err, ISOSURF_ERR_FORMAT,
                      "%s: vox_offset = %g must be a whole number of at least %g", path, off, min);
    uint64_t v = (uint64_t)off;
    if (gz) {
        L->encoding = ISOSURF_VOL_ENC_GZIP;
        L->data_offset = 0;
        L->skip_after_decode = v;
        return ISOSURF_OK;
    }
    L->data_offset = v;
    if (x->detached)
        return ISOSURF_OK; /* the loader checks the .img */
    ISOSURF_RETURN_IF(v > file_size || file_size - v < bytes, err, ISOSURF_ERR_FORMAT,
                      "%s: data needs %zu bytes at vox_offset %llu but the file has %llu bytes",
                      path, bytes, (unsigned long long)v, (unsigned long long)file_size);
    return ISOSURF_OK;
}

/* Reads the first bytes of the header, inflating when the file is gzip. */
static isosurf_status read_head(isosurf_vol_file *f, const isosurf_allocator *allocator,
                                unsigned char *h, size_t *n, int *gz, isosurf_error *err)
{
    isosurf_status st = isosurf__vol_file_read_at(f, 0, h, NIFTI2_SIZE, n, err);
    *gz = st == ISOSURF_OK && isosurf__gzip_magic(h, *n);
    if (st || !*gz)
        return st;
    isosurf_gzip_reader r;
    st = isosurf__gzip_reader_open(&r, f->fp, 0, f->path, allocator, err);
    if (!st)
        st = isosurf__gzip_read(&r, h, NIFTI2_SIZE, n, err);
    isosurf__gzip_reader_close(&r);
    return st;
}

isosurf_status isosurf__nifti_layout(const char *path, const isosurf_read_options *options,
                                    isosurf_vol_layout *L, isosurf_error *err)
{
    const isosurf_allocator *allocator = options->allocator;
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    unsigned char h[NIFTI2_SIZE];
    size_t n = 0, bytes = 0;
    int gz = 0;
    st = read_head(&f, allocator, h, &n, &gz, err);
    uint64_t file_size = f.size;
    isosurf__vol_file_close(&f);
    if (st)
        return st;
    nifti_header x;
    if ((st = decode(path, h, n, &x, err)) || (st = check_dims(path, &x, options, L, err)) ||
        (st = map_datatype(path, x.datatype, &L->dtype, err)) ||
        (st = isosurf__vol_byte_count(path, "dim", L->dims, L->dtype, &bytes, err)) ||
        (st = check_geometry(path, &x, L, err)))
        return st;
    ISOSURF_RETURN_IF(gz && x.detached, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: a gzip-compressed \"ni1\" header is not supported", path);
    if (x.detached && (st = detached_path(path, L, err)) != ISOSURF_OK)
        return st;
    L->big_endian = x.big_endian;
    /* a time step: the steps before it lie ahead of its samples */
    size_t t = L->time_steps && (options->flags & ISOSURF_READ_TIME) ? options->time : 0;
    uint64_t before = (uint64_t)t * bytes;
    ISOSURF_RETURN_IF(t && before / t != bytes, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: time step %zu lies past 2^64 bytes", path, t);
    L->step_bytes = bytes;
    if ((st = check_offset(path, &x, gz, file_size, bytes, L, err)) != ISOSURF_OK)
        return st;
    if (gz) {
        L->skip_after_decode += before;
        L->after_samples = L->time_steps > t + 1 ? (uint64_t)(L->time_steps - t - 1) * bytes : 0;
        return ISOSURF_OK;
    }
    L->data_offset += before;
    ISOSURF_RETURN_IF(!x.detached && (L->data_offset > file_size ||
                                      file_size - L->data_offset < bytes),
                      err, ISOSURF_ERR_FORMAT,
                      "%s: time step %zu needs %zu bytes at byte %llu but the file has %llu "
                      "bytes",
                      path, t, bytes, (unsigned long long)L->data_offset,
                      (unsigned long long)file_size);
    return ISOSURF_OK;
}

/* ---- writing -------------------------------------------------------------- */

static int nifti_code(isosurf_dtype dtype)
{
    static const int codes[ISOSURF_DTYPE_COUNT] = {2, 256, 512, 4, 768, 8, 16, 64};
    return codes[dtype];
}

static int fits_float(double v)
{
    return fabs(v) <= FLT_MAX;
}

/* NIfTI-1 can hold the view: dims up to 32767, values within float range. */
static int fits_v1(const isosurf_volume *v, const double s[3], double scale)
{
    int ok = fits_float(scale) && fits_float(v->value_offset);
    for (int a = 0; a < 3; a++)
        ok = ok && v->dims[a] <= 32767 && fits_float(s[a]) && fits_float(v->origin[a]);
    return ok;
}

static void build_v1(unsigned char *h, const isosurf_volume *v, const double s[3], double scale)
{
    size_t size = isosurf_dtype_size(v->dtype);
    put_uint(h + 0, NIFTI1_SIZE, 4);
    for (int i = 0; i < 8; i++)
        put_uint(h + 40 + 2 * i, i == 0 ? 3 : i <= 3 ? v->dims[i - 1] : 1, 2);
    put_uint(h + 70, (uint64_t)nifti_code(v->dtype), 2);
    put_uint(h + 72, 8 * size, 2);
    put_f32(h + 76, 1.0); /* qfac */
    for (int a = 0; a < 3; a++)
        put_f32(h + 80 + 4 * a, s[a]);
    put_f32(h + 108, NIFTI1_VOX_OFFSET);
    put_f32(h + 112, scale);
    put_f32(h + 116, v->value_offset);
    snprintf((char *)h + 148, 80, "isosurf %s", ISOSURF_VERSION_STRING);
    put_uint(h + 252, 1, 2); /* qform_code: scanner anatomical */
    put_uint(h + 254, 1, 2); /* sform_code */
    for (int a = 0; a < 3; a++) {
        put_f32(h + 268 + 4 * a, v->origin[a]);
        put_f32(h + 280 + 16 * a + 4 * a, s[a]);
        put_f32(h + 280 + 16 * a + 12, v->origin[a]);
    }
    memcpy(h + 344, "n+1", 4);
}

static void build_v2(unsigned char *h, const isosurf_volume *v, const double s[3], double scale)
{
    size_t size = isosurf_dtype_size(v->dtype);
    put_uint(h + 0, NIFTI2_SIZE, 4);
    memcpy(h + 4, "n+2\0\r\n\032\n", 8);
    put_uint(h + 12, (uint64_t)nifti_code(v->dtype), 2);
    put_uint(h + 14, 8 * size, 2);
    for (int i = 0; i < 8; i++)
        put_uint(h + 16 + 8 * i, i == 0 ? 3 : i <= 3 ? v->dims[i - 1] : 1, 8);
    put_f64(h + 104, 1.0);
    for (int a = 0; a < 3; a++)
        put_f64(h + 112 + 8 * a, s[a]);
    put_uint(h + 168, NIFTI2_VOX_OFFSET, 8);
    put_f64(h + 176, scale);
    put_f64(h + 184, v->value_offset);
    snprintf((char *)h + 240, 80, "isosurf %s", ISOSURF_VERSION_STRING);
    put_uint(h + 344, 1, 4);
    put_uint(h + 348, 1, 4);
    for (int a = 0; a < 3; a++) {
        put_f64(h + 376 + 8 * a, v->origin[a]);
        put_f64(h + 400 + 32 * a + 8 * a, s[a]);
        put_f64(h + 400 + 32 * a + 24, v->origin[a]);
    }
}

isosurf_status isosurf__nifti_write(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                   isosurf_error *err)
{
    unsigned char h[NIFTI2_VOX_OFFSET] = {0}; /* header + 4 zero extension bytes */
    double s[3], scale = v->value_scale == 0 ? 1.0 : v->value_scale;
    for (int a = 0; a < 3; a++)
        s[a] = v->spacing[a] == 0 ? 1.0 : v->spacing[a];
    size_t header_size = NIFTI1_VOX_OFFSET;
    if (fits_v1(v, s, scale)) {
        build_v1(h, v, s, scale);
    } else {
        build_v2(h, v, s, scale);
        header_size = NIFTI2_VOX_OFFSET;
    }
    if (flags & ISOSURF_WRITE_GZIP)
        return isosurf__vol_write_gzip(f, h, header_size, v, err);
    isosurf_status st = isosurf__atomic_write(f, h, header_size, err);
    return st ? st : isosurf__vol_write_samples(f, NULL, v, err);
}
