/*
 * vtk_legacy.c - VTK legacy files (.vtk) holding a STRUCTURED_POINTS
 * dataset, after "VTK File Formats" (the legacy format section):
 *   # vtk DataFile Version x.y
 *   title line
 *   ASCII | BINARY
 *   DATASET STRUCTURED_POINTS
 *   DIMENSIONS nx ny nz
 *   SPACING sx sy sz        (or ASPECT_RATIO, its older name)
 *   ORIGIN x y z
 *   POINT_DATA n
 *   SCALARS name type [ncomp]
 *   LOOKUP_TABLE name       (optional here; VTK's reader requires it)
 *   samples: text numbers, or binary big endian (the spec's byte order)
 * Keywords are case-insensitive; DIMENSIONS, SPACING and ORIGIN may come in
 * any order; blank lines are skipped. Types: unsigned_char char signed_char
 * unsigned_short short unsigned_int int float double and the version 5
 * names vtktypeuint8 ... vtktypefloat64. Refused with a clear message:
 * other datasets, CELL_DATA or FIELD data before the scalars, attributes
 * other than SCALARS (VECTORS, COLOR_SCALARS, ...), more than one
 * component, bit and 64-bit types (long, whose size VTK leaves to the
 * platform, included).
 */
#include "text_values.h"

#include <ctype.h>
#include <math.h>
#include <string.h>
#include <strings.h>

#define VTK_HEADER_MAX ((size_t)1 << 20)
#define VTK_LINE_MAX 4096

static const struct {
    const char *name;
    int dtype; /* -1: known but not supported */
} vtk_types[] = {
    {"unsigned_char", ISOSURF_U8},   {"char", ISOSURF_I8},           {"signed_char", ISOSURF_I8},
    {"unsigned_short", ISOSURF_U16}, {"short", ISOSURF_I16},         {"unsigned_int", ISOSURF_U32},
    {"int", ISOSURF_I32},            {"float", ISOSURF_F32},         {"double", ISOSURF_F64},
    {"vtktypeuint8", ISOSURF_U8},    {"vtktypeint8", ISOSURF_I8},    {"vtktypeuint16", ISOSURF_U16},
    {"vtktypeint16", ISOSURF_I16},   {"vtktypeuint32", ISOSURF_U32}, {"vtktypeint32", ISOSURF_I32},
    {"vtktypefloat32", ISOSURF_F32}, {"vtktypefloat64", ISOSURF_F64}, {"long", -1},
    {"unsigned_long", -1},           {"vtktypeint64", -1},           {"vtktypeuint64", -1},
    {"vtkidtype", -1},               {"bit", -1},
};

typedef struct vtk_header {
    int binary;
    int have_dims, have_spacing, have_origin;
    int64_t dims[3];
    double spacing[3], origin[3];
} vtk_header;

/* Splits "KEYWORD rest" into the keyword and the rest (both in place). */
static char *split_keyword(char *line, char **rest)
{
    while (isspace((unsigned char)*line))
        line++;
    char *p = line;
    while (*p && !isspace((unsigned char)*p))
        p++;
    if (*p)
        *p++ = '\0';
    while (isspace((unsigned char)*p))
        p++;
    *rest = p;
    return line;
}

static isosurf_status three_reals(const char *path, const char *key, const char *v, double out[3],
                                  isosurf_error *err)
{
    int n = isosurf__text_reals(v, out, 3);
    ISOSURF_RETURN_IF(n != 3, err, ISOSURF_ERR_FORMAT, "%s: %s: '%.80s' is not 3 numbers", path,
                      key, v);
    for (int a = 0; a < 3; a++)
        ISOSURF_RETURN_IF(!isfinite(out[a]), err, ISOSURF_ERR_FORMAT,
                          "%s: %s: '%.80s' is not finite", path, key, v);
    return ISOSURF_OK;
}

static isosurf_status parse_geometry(const char *path, const char *key, const char *v,
                                     vtk_header *h, isosurf_error *err)
{
    if (isosurf__text_ieq(key, "DIMENSIONS")) {
        int n = isosurf__text_ints(v, h->dims, 3);
        ISOSURF_RETURN_IF(n == -2, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: DIMENSIONS: '%s': a size is too large", path, v);
        ISOSURF_RETURN_IF(n != 3, err, ISOSURF_ERR_FORMAT,
                          "%s: DIMENSIONS: '%.80s' is not 3 integers", path, v);
        uint64_t count = 1;
        for (int a = 0; a < 3; a++) {
            ISOSURF_RETURN_IF(h->dims[a] < 1, err, ISOSURF_ERR_FORMAT,
                              "%s: DIMENSIONS: '%s': every size must be at least 1", path, v);
            ISOSURF_RETURN_IF((uint64_t)h->dims[a] > UINT64_MAX / count ||
                                  count * (uint64_t)h->dims[a] > SIZE_MAX,
                              err, ISOSURF_ERR_TOO_LARGE,
                              "%s: DIMENSIONS: '%s': the sample count overflows", path, v);
            count *= (uint64_t)h->dims[a];
        }
        h->have_dims = 1;
        return ISOSURF_OK;
    }
    if (isosurf__text_ieq(key, "SPACING") || isosurf__text_ieq(key, "ASPECT_RATIO")) {
        isosurf_status st = three_reals(path, key, v, h->spacing, err);
        if (st)
            return st;
        for (int a = 0; a < 3; a++)
            ISOSURF_RETURN_IF(!(h->spacing[a] > 0), err,
                              h->spacing[a] < 0 ? ISOSURF_ERR_UNSUPPORTED : ISOSURF_ERR_FORMAT,
                              h->spacing[a] < 0
                                  ? "%s: %s: '%s': negative spacing (a flipped axis) is not "
                                    "supported"
                                  : "%s: %s: '%s': every spacing must be positive",
                              path, key, v);
        h->have_spacing = 1;
        return ISOSURF_OK;
    }
    h->have_origin = 1;
    return three_reals(path, key, v, h->origin, err);
}

static isosurf_status parse_scalars(const char *path, const char *v, isosurf_vol_layout *L,
                                    isosurf_error *err)
{
    char name[256], type[64];
    int ncomp = 1, used = 0;
    int n = sscanf(v, "%255s %63s %n", name, type, &used);
    ISOSURF_RETURN_IF(n < 2, err, ISOSURF_ERR_FORMAT,
                      "%s: SCALARS: '%.80s' is not 'SCALARS name type [components]'", path, v);
    if (v[used]) {
        int64_t c;
        ISOSURF_RETURN_IF(isosurf__text_ints(v + used, &c, 1) != 1 || c < 1 || c > 4, err,
                          ISOSURF_ERR_FORMAT, "%s: SCALARS: '%.80s': the component count must be "
                          "1 to 4", path, v);
        ncomp = (int)c;
    }
    int dtype = -2;
    for (size_t i = 0; i < sizeof vtk_types / sizeof vtk_types[0]; i++)
        if (isosurf__text_ieq(type, vtk_types[i].name))
            dtype = vtk_types[i].dtype;
    ISOSURF_RETURN_IF(dtype == -2, err, ISOSURF_ERR_FORMAT,
                      "%s: SCALARS %s: '%s' is not a VTK data type", path, name, type);
    ISOSURF_RETURN_IF(dtype == -1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: SCALARS %s: type '%s' is not supported (8-, 16- and 32-bit integers, "
                      "float and double are)",
                      path, name, type);
    ISOSURF_RETURN_IF(ncomp != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: SCALARS %s: %d components: only single-component scalars are read",
                      path, name, ncomp);
    L->dtype = (isosurf_dtype)dtype;
    return ISOSURF_OK;
}

/* Walks the lines after the first three; *data_start is the offset of the
 * samples. */
static isosurf_status parse_body(const char *path, const char *text, size_t n, size_t pos,
                                 char *line, vtk_header *h, isosurf_vol_layout *L,
                                 uint64_t *data_start, isosurf_error *err)
{
    int dataset = 0, point_data = 0, scalars = 0;
    int64_t points = 0;
    for (;;) {
        size_t line_start = pos;
        long len = isosurf__text_next_line(text, n, &pos, line, VTK_LINE_MAX);
        ISOSURF_RETURN_IF(len == -2, err, ISOSURF_ERR_FORMAT,
                          "%s: a header line is longer than %d bytes or holds a NUL byte", path,
                          VTK_LINE_MAX - 1);
        if (len == -1) {
            ISOSURF_RETURN_IF(!dataset, err, ISOSURF_ERR_FORMAT, "%s: missing DATASET", path);
            ISOSURF_RETURN_IF(!point_data, err, ISOSURF_ERR_FORMAT,
                              "%s: no POINT_DATA: the file holds no samples", path);
            ISOSURF_RETURN_IF(!scalars, err, ISOSURF_ERR_FORMAT,
                              "%s: POINT_DATA without SCALARS", path);
            *data_start = n; /* LOOKUP_TABLE was the last line: no samples follow */
            return ISOSURF_OK;
        }
        char *rest, *key = split_keyword(line, &rest);
        if (!*key)
            continue;
        if (scalars) {
            /* The line after SCALARS: a LOOKUP_TABLE line, or already the samples. */
            *data_start = isosurf__text_ieq(key, "LOOKUP_TABLE") ? pos : line_start;
            ISOSURF_RETURN_IF(h->binary && !isosurf__text_ieq(key, "LOOKUP_TABLE"), err,
                              ISOSURF_ERR_FORMAT,
                              "%s: binary SCALARS must be followed by a LOOKUP_TABLE line", path);
            return ISOSURF_OK;
        }
        if (isosurf__text_ieq(key, "DATASET")) {
            ISOSURF_RETURN_IF(!isosurf__text_ieq(rest, "STRUCTURED_POINTS"), err,
                              ISOSURF_ERR_UNSUPPORTED,
                              "%s: DATASET %.40s: only STRUCTURED_POINTS (an image) is a volume",
                              path, rest);
            dataset = 1;
        } else if (!dataset) {
            return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                "%s: '%.40s' before DATASET STRUCTURED_POINTS", path, key);
        } else if (isosurf__text_ieq(key, "DIMENSIONS") || isosurf__text_ieq(key, "SPACING") ||
                   isosurf__text_ieq(key, "ASPECT_RATIO") || isosurf__text_ieq(key, "ORIGIN")) {
            ISOSURF_RETURN_IF(point_data, err, ISOSURF_ERR_FORMAT, "%s: %s after POINT_DATA",
                              path, key);
            isosurf_status st = parse_geometry(path, key, rest, h, err);
            if (st)
                return st;
        } else if (isosurf__text_ieq(key, "POINT_DATA")) {
            ISOSURF_RETURN_IF(!h->have_dims, err, ISOSURF_ERR_FORMAT,
                              "%s: POINT_DATA before DIMENSIONS", path);
            int k = isosurf__text_ints(rest, &points, 1);
            ISOSURF_RETURN_IF(k != 1 || points < 1, err, ISOSURF_ERR_FORMAT,
                              "%s: POINT_DATA: '%.40s' is not a positive integer", path, rest);
            point_data = 1;
        } else if (isosurf__text_ieq(key, "CELL_DATA") || isosurf__text_ieq(key, "FIELD")) {
            return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                                "%s: %s before the point SCALARS is not supported", path, key);
        } else if (point_data && isosurf__text_ieq(key, "SCALARS")) {
            isosurf_status st = parse_scalars(path, rest, L, err);
            if (st)
                return st;
            /* POINT_DATA must count the grid's points (no overflow: see DIMENSIONS). */
            uint64_t grid = (uint64_t)h->dims[0] * (uint64_t)h->dims[1] * (uint64_t)h->dims[2];
            ISOSURF_RETURN_IF(grid != (uint64_t)points, err, ISOSURF_ERR_FORMAT,
                              "%s: POINT_DATA %lld but DIMENSIONS %lld %lld %lld make %llu points",
                              path, (long long)points, (long long)h->dims[0],
                              (long long)h->dims[1], (long long)h->dims[2],
                              (unsigned long long)grid);
            scalars = 1;
        } else if (point_data) {
            return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                                "%s: point data '%s': only SCALARS point data is read", path, key);
        } else {
            return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: unknown keyword '%.40s'", path,
                                key);
        }
    }
}

isosurf_status isosurf__vtk_layout(const char *path, const isosurf_read_options *options,
                                  isosurf_vol_layout *L, isosurf_error *err)
{
    const isosurf_allocator *allocator = options->allocator;
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    char *text, *line = NULL;
    size_t n, pos = 0;
    int whole;
    isosurf_status st = isosurf__text_read_head(path, &a, VTK_HEADER_MAX, &text, &n, &whole, err);
    if (st)
        return st;
    vtk_header h;
    memset(&h, 0, sizeof h);
    uint64_t data_start = 0;
    line = isosurf__alloc(&a, VTK_LINE_MAX);
    if (!line)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the header", path);
    long len = st ? -1 : isosurf__text_next_line(text, n, &pos, line, VTK_LINE_MAX);
    if (!st && (len < 0 || strncasecmp(line, "# vtk DataFile Version", 22) != 0))
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                          "%s: not a VTK legacy file (no '# vtk DataFile Version' first line)",
                          path);
    if (!st && isosurf__text_next_line(text, n, &pos, line, VTK_LINE_MAX) < 0)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: missing the title line", path);
    if (!st) {
        len = isosurf__text_next_line(text, n, &pos, line, VTK_LINE_MAX);
        char *rest, *key = len >= 0 ? split_keyword(line, &rest) : "";
        h.binary = isosurf__text_ieq(key, "BINARY");
        if (!h.binary && !isosurf__text_ieq(key, "ASCII"))
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                              "%s: line 3: '%.40s' is not ASCII or BINARY", path,
                              len >= 0 ? key : "");
    }
    if (!st)
        st = parse_body(path, text, n, pos, line, &h, L, &data_start, err);
    if (!st && !whole && data_start >= n)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: the header is longer than %zu bytes",
                          path, VTK_HEADER_MAX);
    isosurf__free(&a, line);
    isosurf__free(&a, text);
    if (st)
        return st;
    for (int k = 0; k < 3; k++) {
        ISOSURF_RETURN_IF((uint64_t)h.dims[k] > SIZE_MAX, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: DIMENSIONS: the sample count overflows", path);
        L->dims[k] = (size_t)h.dims[k];
        if (h.have_spacing)
            L->spacing[k] = h.spacing[k];
        L->origin[k] = h.origin[k];
    }
    size_t bytes;
    if ((st = isosurf__vol_byte_count(path, "DIMENSIONS", L->dims, L->dtype, &bytes, err)))
        return st;
    L->encoding = h.binary ? ISOSURF_VOL_ENC_RAW : ISOSURF_VOL_ENC_ASCII;
    L->big_endian = 1;
    L->data_offset = data_start;
    return ISOSURF_OK;
}
