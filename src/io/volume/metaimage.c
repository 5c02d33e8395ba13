/*
 * metaimage.c - MetaImage files (ITK's MetaIO: "Key = Value" header lines,
 * https://itk.org/Wiki/ITK/MetaIO/Documentation).
 *
 * Read: .mha (ElementDataFile = LOCAL: the samples follow the header line
 * that names it, which must be the last one) and .mhd (ElementDataFile =
 * a file beside the header, or LOCAL); binary raw data (BinaryData = True),
 * zlib-compressed data (CompressedData = True, with or without
 * CompressedDataSize) and text data (BinaryData = False, the MetaIO
 * default); byte order from BinaryDataByteOrderMSB or ElementByteOrderMSB;
 * HeaderSize bytes skipped in the data file (-1: the samples are its last
 * bytes); NDims 1 to 3; ElementType MET_UCHAR MET_CHAR MET_USHORT MET_SHORT
 * MET_UINT MET_INT MET_ULONG MET_LONG (32-bit in MetaIO) MET_FLOAT
 * MET_DOUBLE, one channel. Spacing: ElementSpacing, else ElementSize;
 * origin: Offset (aliases Origin, Position). Orientation: ITK's LPS world,
 * TransformMatrix (aliases Rotation, Orientation: NDims x NDims numbers)
 * listing axis 0's world vector first, then axis 1's, ... (ITK's
 * MetaImageIO reads and writes it so: the transpose of the direction matrix
 * read row by row); the identity without one. AnatomicalOrientation only
 * names the axes ITK derived from that matrix and is not read. Unknown keys
 * are skipped.
 * Not read: ElementDataFile = LIST or a %d file pattern (one file per
 * slice), 64-bit integers, vector (multi-channel) elements.
 */
#include "text_values.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define MHA_HEADER_MAX ((size_t)1 << 20)
#define MHA_LINE_MAX 8192

typedef struct mha_header {
    int ndims;
    int64_t dims[3];
    int have_dims, have_type, have_data_file, have_spacing, have_origin;
    double spacing[3], size[3], origin[3];
    int have_size;
    int binary, msb, compressed;
    int64_t compressed_size, header_size;
    int have_compressed_size, have_header_size;
    int channels;
    double transform[9]; /* NDims x NDims, as written */
    int have_transform;
} mha_header;

static const struct {
    const char *name;
    int dtype; /* -1: recognised but not supported */
} mha_types[] = {
    {"MET_UCHAR", ISOSURF_U8},        {"MET_CHAR", ISOSURF_I8},
    {"MET_USHORT", ISOSURF_U16},      {"MET_SHORT", ISOSURF_I16},
    {"MET_UINT", ISOSURF_U32},        {"MET_INT", ISOSURF_I32},
    {"MET_ULONG", ISOSURF_U32},       {"MET_LONG", ISOSURF_I32},
    {"MET_FLOAT", ISOSURF_F32},       {"MET_DOUBLE", ISOSURF_F64},
    {"MET_LONG_LONG", -1},            {"MET_ULONG_LONG", -1},
};

static isosurf_status parse_bool(const char *path, const char *key, const char *v, int *out,
                                 isosurf_error *err)
{
    if (isosurf__text_ieq(v, "True") || strcmp(v, "1") == 0)
        *out = 1;
    else if (isosurf__text_ieq(v, "False") || strcmp(v, "0") == 0)
        *out = 0;
    else
        return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: %s: '%s' is not True or False", path,
                            key, v);
    return ISOSURF_OK;
}

/* NDims reals (ndims must be known). */
static isosurf_status parse_reals(const char *path, const char *key, const char *v, int want,
                                  int ndims, double *out, int *seen, isosurf_error *err)
{
    double tmp[16];
    int n = isosurf__text_reals(v, tmp, 16);
    ISOSURF_RETURN_IF(n != want, err, ISOSURF_ERR_FORMAT,
                      "%s: %s: '%.80s' is not %d numbers (NDims = %d)", path, key, v, want, ndims);
    for (int i = 0; i < n; i++)
        ISOSURF_RETURN_IF(!isfinite(tmp[i]), err, ISOSURF_ERR_FORMAT,
                          "%s: %s: '%.80s' is not finite", path, key, v);
    if (out)
        memcpy(out, tmp, (size_t)n * sizeof *out);
    if (seen)
        *seen = 1;
    return ISOSURF_OK;
}

static isosurf_status parse_type(const char *path, const char *v, isosurf_vol_layout *L,
                                 isosurf_error *err)
{
    for (size_t i = 0; i < sizeof mha_types / sizeof mha_types[0]; i++) {
        if (!isosurf__text_ieq(v, mha_types[i].name))
            continue;
        ISOSURF_RETURN_IF(mha_types[i].dtype < 0, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: ElementType: '%s': 64-bit integer samples are not supported", path,
                          v);
        L->dtype = (isosurf_dtype)mha_types[i].dtype;
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(strncasecmp(v, "MET_", 4) == 0 && strstr(v, "_ARRAY"), err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: ElementType: '%s': vector elements are not supported (one channel "
                      "only)",
                      path, v);
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: ElementType: '%s' is not a MetaImage type",
                        path, v);
}

static isosurf_status parse_int_value(const char *path, const char *key, const char *v,
                                      int64_t *out, isosurf_error *err)
{
    int n = isosurf__text_ints(v, out, 1);
    ISOSURF_RETURN_IF(n != 1, err, ISOSURF_ERR_FORMAT, "%s: %s: '%.80s' is not an integer", path,
                      key, v);
    return ISOSURF_OK;
}

/* Resolves ElementDataFile against the header's folder. */
static isosurf_status parse_data_file(const char *path, const char *v, isosurf_vol_layout *L,
                                      isosurf_error *err)
{
    ISOSURF_RETURN_IF(!*v, err, ISOSURF_ERR_FORMAT, "%s: ElementDataFile: empty value", path);
    ISOSURF_RETURN_IF(strncasecmp(v, "LIST", 4) == 0 && (v[4] == '\0' || v[4] == ' '), err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: ElementDataFile: 'LIST': data split over several files is not "
                      "supported",
                      path);
    ISOSURF_RETURN_IF(strchr(v, '%') != NULL, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: ElementDataFile: '%s': a file pattern (one file per slice) is not "
                      "supported",
                      path, v);
    const char *slash = strrchr(path, '/');
    int dir_len = v[0] == '/' || !slash ? 0 : (int)(slash - path) + 1;
    int n = snprintf(L->data_path, sizeof L->data_path, "%.*s%s", dir_len, path, v);
    ISOSURF_RETURN_IF(n < 0 || (size_t)n >= sizeof L->data_path, err, ISOSURF_ERR_FORMAT,
                      "%s: ElementDataFile: path too long", path);
    return ISOSURF_OK;
}

/* Handles one "Key = Value" line. NDims must come before the per-axis keys,
 * as MetaIO writes it. */
static isosurf_status parse_line(const char *path, size_t line_no, char *line, mha_header *h,
                                 isosurf_vol_layout *L, isosurf_error *err)
{
    char *eq = strchr(line, '=');
    ISOSURF_RETURN_IF(!eq, err, ISOSURF_ERR_FORMAT,
                      "%s: header line %zu: '%.60s' is not 'Key = Value'", path, line_no, line);
    char key[128], v[MHA_LINE_MAX];
    isosurf__text_trim_copy(key, sizeof key, line, (size_t)(eq - line));
    isosurf__text_trim_copy(v, sizeof v, eq + 1, strlen(eq + 1));
    int per_axis = isosurf__text_ieq(key, "DimSize") || isosurf__text_ieq(key, "ElementSpacing") ||
                   isosurf__text_ieq(key, "ElementSize") || isosurf__text_ieq(key, "Offset") ||
                   isosurf__text_ieq(key, "Origin") || isosurf__text_ieq(key, "Position") ||
                   isosurf__text_ieq(key, "TransformMatrix") ||
                   isosurf__text_ieq(key, "Rotation") || isosurf__text_ieq(key, "Orientation");
    ISOSURF_RETURN_IF(per_axis && h->ndims == 0, err, ISOSURF_ERR_FORMAT,
                      "%s: header line %zu: %s before NDims", path, line_no, key);
    isosurf_status st = ISOSURF_OK;
    int64_t x;
    if (isosurf__text_ieq(key, "ObjectType")) {
        ISOSURF_RETURN_IF(!isosurf__text_ieq(v, "Image"), err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: ObjectType: '%s': only Image objects are volumes", path, v);
    } else if (isosurf__text_ieq(key, "NDims")) {
        ISOSURF_RETURN_IF(h->ndims != 0, err, ISOSURF_ERR_FORMAT, "%s: NDims appears twice", path);
        if ((st = parse_int_value(path, key, v, &x, err)))
            return st;
        ISOSURF_RETURN_IF(x < 1 || x > 3, err, x > 3 ? ISOSURF_ERR_UNSUPPORTED : ISOSURF_ERR_FORMAT,
                          "%s: NDims: %s: only 1 to 3 dimensions are read", path, v);
        h->ndims = (int)x;
    } else if (isosurf__text_ieq(key, "DimSize")) {
        int64_t d[4];
        int n = isosurf__text_ints(v, d, 4);
        ISOSURF_RETURN_IF(n == -2, err, ISOSURF_ERR_TOO_LARGE, "%s: DimSize: '%s': a size is too large",
                          path, v);
        ISOSURF_RETURN_IF(n != h->ndims, err, ISOSURF_ERR_FORMAT,
                          "%s: DimSize: '%.80s' is not %d integers (NDims = %d)", path, v,
                          h->ndims, h->ndims);
        for (int a = 0; a < n; a++) {
            ISOSURF_RETURN_IF(d[a] < 1, err, ISOSURF_ERR_FORMAT,
                              "%s: DimSize: '%s': every size must be at least 1", path, v);
            h->dims[a] = d[a];
        }
        h->have_dims = 1;
    } else if (isosurf__text_ieq(key, "ElementType")) {
        if ((st = parse_type(path, v, L, err)))
            return st;
        h->have_type = 1;
    } else if (isosurf__text_ieq(key, "ElementNumberOfChannels")) {
        if ((st = parse_int_value(path, key, v, &x, err)))
            return st;
        ISOSURF_RETURN_IF(x != 1, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: ElementNumberOfChannels: %s: only one channel is supported", path,
                          v);
    } else if (isosurf__text_ieq(key, "ElementSpacing")) {
        st = parse_reals(path, key, v, h->ndims, h->ndims, h->spacing, &h->have_spacing, err);
    } else if (isosurf__text_ieq(key, "ElementSize")) {
        st = parse_reals(path, key, v, h->ndims, h->ndims, h->size, &h->have_size, err);
    } else if (isosurf__text_ieq(key, "Offset") || isosurf__text_ieq(key, "Origin") ||
               isosurf__text_ieq(key, "Position")) {
        st = parse_reals(path, key, v, h->ndims, h->ndims, h->origin, &h->have_origin, err);
    } else if (isosurf__text_ieq(key, "TransformMatrix") || isosurf__text_ieq(key, "Rotation") ||
               isosurf__text_ieq(key, "Orientation")) {
        st = parse_reals(path, key, v, h->ndims * h->ndims, h->ndims, h->transform,
                         &h->have_transform, err);
    } else if (isosurf__text_ieq(key, "BinaryData")) {
        st = parse_bool(path, key, v, &h->binary, err);
    } else if (isosurf__text_ieq(key, "BinaryDataByteOrderMSB") ||
               isosurf__text_ieq(key, "ElementByteOrderMSB")) {
        st = parse_bool(path, key, v, &h->msb, err);
    } else if (isosurf__text_ieq(key, "CompressedData")) {
        st = parse_bool(path, key, v, &h->compressed, err);
    } else if (isosurf__text_ieq(key, "CompressedDataSize")) {
        if ((st = parse_int_value(path, key, v, &h->compressed_size, err)))
            return st;
        ISOSURF_RETURN_IF(h->compressed_size < 1, err, ISOSURF_ERR_FORMAT,
                          "%s: CompressedDataSize: %s must be positive", path, v);
        h->have_compressed_size = 1;
    } else if (isosurf__text_ieq(key, "HeaderSize")) {
        if ((st = parse_int_value(path, key, v, &h->header_size, err)))
            return st;
        ISOSURF_RETURN_IF(h->header_size < -1, err, ISOSURF_ERR_FORMAT,
                          "%s: HeaderSize: %s must be -1 or at least 0", path, v);
        h->have_header_size = 1;
    } else if (isosurf__text_ieq(key, "ElementDataFile")) {
        h->have_data_file = 1;
        if (!isosurf__text_ieq(v, "LOCAL"))
            st = parse_data_file(path, v, L, err);
    }
    return st;
}

/* Turns the parsed header into the layout; data_start is the offset after
 * the ElementDataFile line. */
static isosurf_status interpret(const char *path, const mha_header *h, int local,
                                uint64_t data_start, isosurf_vol_layout *L, isosurf_error *err)
{
    ISOSURF_RETURN_IF(h->ndims == 0, err, ISOSURF_ERR_FORMAT, "%s: missing NDims", path);
    ISOSURF_RETURN_IF(!h->have_dims, err, ISOSURF_ERR_FORMAT, "%s: missing DimSize", path);
    ISOSURF_RETURN_IF(!h->have_type, err, ISOSURF_ERR_FORMAT, "%s: missing ElementType", path);
    ISOSURF_RETURN_IF(!h->have_data_file, err, ISOSURF_ERR_FORMAT,
                      "%s: missing ElementDataFile (the last header line)", path);
    size_t count = 1;
    for (int a = 0; a < h->ndims; a++) {
        ISOSURF_RETURN_IF((uint64_t)h->dims[a] > SIZE_MAX ||
                              !isosurf_mul_size(count, (size_t)h->dims[a], &count),
                          err, ISOSURF_ERR_TOO_LARGE,
                          "%s: DimSize %lld %lld %lld: the sample count overflows", path,
                          (long long)h->dims[0], (long long)h->dims[1], (long long)h->dims[2]);
        L->dims[a] = (size_t)h->dims[a];
        const double *s = h->have_spacing ? h->spacing : h->have_size ? h->size : NULL;
        if (s) {
            ISOSURF_RETURN_IF(!(s[a] > 0), err, ISOSURF_ERR_FORMAT,
                              "%s: %s: axis %d spacing %g must be positive", path,
                              h->have_spacing ? "ElementSpacing" : "ElementSize", a, s[a]);
            L->spacing[a] = s[a];
        }
        L->origin[a] = h->origin[a];
    }
    size_t bytes;
    isosurf_status st = isosurf__vol_byte_count(path, "DimSize", L->dims, L->dtype, &bytes, err);
    if (st)
        return st;
    double col[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < h->ndims && h->have_transform; a++)
        for (int c = 0; c < h->ndims; c++)
            col[a][c] = h->transform[a * h->ndims + c];
    if ((st = isosurf__vol_orient(path, "TransformMatrix", L, ISOSURF_SPACE_LPS, col, 0, err)))
        return st;
    L->big_endian = h->msb;
    L->encoding = !h->binary       ? ISOSURF_VOL_ENC_ASCII
                  : h->compressed ? ISOSURF_VOL_ENC_ZLIB
                                   : ISOSURF_VOL_ENC_RAW;
    ISOSURF_RETURN_IF(!h->binary && h->compressed, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: CompressedData = True with BinaryData = False is not supported", path);
    L->data_offset = local ? data_start : 0;
    if (h->compressed && h->have_compressed_size)
        L->compressed_size = (uint64_t)h->compressed_size;
    if (h->have_header_size && h->header_size == -1) {
        ISOSURF_RETURN_IF(L->encoding != ISOSURF_VOL_ENC_RAW, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: HeaderSize = -1 is only supported with raw binary data", path);
        L->data_at_end = 1;
    } else if (h->have_header_size) {
        L->byte_skip = (uint64_t)h->header_size;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__mha_layout(const char *path, const isosurf_read_options *options,
                                  isosurf_vol_layout *L, isosurf_error *err)
{
    const isosurf_allocator *allocator = options->allocator;
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    char *text;
    size_t n;
    int whole;
    isosurf_status st = isosurf__text_read_head(path, &a, MHA_HEADER_MAX, &text, &n, &whole, err);
    if (st)
        return st;
    char *line = isosurf__alloc(&a, MHA_LINE_MAX);
    mha_header h;
    memset(&h, 0, sizeof h);
    if (!line)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the header", path);
    size_t pos = 0, line_no = 0;
    int local = 0;
    while (!st) {
        long len = isosurf__text_next_line(text, n, &pos, line, MHA_LINE_MAX);
        line_no++;
        if (len == -1) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                              whole ? "%s: missing ElementDataFile (the last header line)"
                                    : "%s: no ElementDataFile line in the first %zu bytes",
                              path, MHA_HEADER_MAX);
            break;
        }
        if (len == -2) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                              "%s: header line %zu is longer than %d bytes or holds a NUL byte",
                              path, line_no, MHA_LINE_MAX - 1);
            break;
        }
        const char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '\0' || *p == '#')
            continue;
        if ((st = parse_line(path, line_no, line, &h, L, err)))
            break;
        if (h.have_data_file) {
            local = strcmp(L->data_path, path) == 0;
            if (local && !whole && pos >= n)
                st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: the header is longer than %zu bytes",
                                  path, MHA_HEADER_MAX);
            break;
        }
    }
    if (!st)
        st = interpret(path, &h, local, pos, L, err);
    isosurf__free(&a, line);
    isosurf__free(&a, text);
    return st;
}

/* ---- writing -------------------------------------------------------------- */

static const char *mha_type_name(isosurf_dtype t)
{
    static const char *names[ISOSURF_DTYPE_COUNT] = {"MET_UCHAR", "MET_CHAR",  "MET_USHORT",
                                                     "MET_SHORT", "MET_UINT",  "MET_INT",
                                                     "MET_FLOAT", "MET_DOUBLE"};
    return names[t];
}

isosurf_status isosurf__mha_write(isosurf_atomic_file *f, const isosurf_volume *v,
                                 isosurf_error *err)
{
    double s[3];
    for (int a = 0; a < 3; a++)
        s[a] = v->spacing[a] == 0 ? 1.0 : v->spacing[a];
    isosurf_status st = isosurf__atomic_printf(
        f, err,
        "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
        "CompressedData = False\nTransformMatrix = 1 0 0 0 1 0 0 0 1\n"
        "Offset = %.17g %.17g %.17g\nElementSpacing = %.17g %.17g %.17g\n"
        "DimSize = %zu %zu %zu\nElementType = %s\nElementDataFile = LOCAL\n",
        v->origin[0], v->origin[1], v->origin[2], s[0], s[1], s[2], v->dims[0], v->dims[1],
        v->dims[2], mha_type_name(v->dtype));
    return st ? st : isosurf__vol_write_samples(f, NULL, v, err);
}
