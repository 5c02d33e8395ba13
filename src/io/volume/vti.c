/*
 * vti.c - VTK XML ImageData files (.vti), after "VTK File Formats" (the XML
 * formats section; vtkXMLImageDataReader's behaviour where the text is
 * silent).
 *
 * Read: <VTKFile type="ImageData"> with byte_order LittleEndian/BigEndian,
 * header_type UInt32 (the default) or UInt64, and no compressor or
 * vtkZLibDataCompressor; <ImageData WholeExtent Origin Spacing Direction>
 * (Direction, VTK 9: row major, column a the world vector of axis a, in no
 * named convention: ISOSURF_SPACE_OTHER); one
 * <Piece> covering the whole extent; from its <PointData>, the DataArray
 * named by the Scalars attribute, else the first one: type Int8 UInt8 Int16
 * UInt16 Int32 UInt32 Float32 Float64, one component, format ascii, binary
 * (inline base64) or appended (the <AppendedData> section, raw or base64,
 * after its '_' marker, at the array's offset). vtk_data.c decodes the
 * binary arrays' headers and zlib blocks; the loader does the rest.
 *
 * The XML is scanned tag by tag with bounded reads, not loaded whole: text
 * between tags (inline data) is skipped by looking for the next '<', and
 * the scan stops at the AppendedData marker, so raw appended bytes are
 * never taken for markup. Entities and CDATA are not expanded (VTK writes
 * neither in these attributes).
 */
#include "text_values.h"
#include "xml_tags.h"

#include <math.h>
#include <string.h>

typedef struct vti_info {
    int big_endian, header_size, zlib;
    int64_t extent[6];
    double origin[3], spacing[3];
    double direction[9]; /* row major; NaN when the file has none */
} vti_info;

static isosurf_status parse_vtkfile(const char *path, const isosurf_xml_tag *t, vti_info *v,
                                    isosurf_error *err)
{
    char val[128];
    int have;
    isosurf_status st = isosurf__xml_attr(path, t, "type", val, sizeof val, &have, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(have && strcmp(val, "PImageData") == 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: VTKFile type 'PImageData': parallel (.pvti) files are not read; read "
                      "one of its .vti pieces",
                      path);
    ISOSURF_RETURN_IF(!have || strcmp(val, "ImageData") != 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: VTKFile type '%s': only ImageData is a volume", path, val);
    return isosurf__xml_vtkfile_encoding(path, t, &v->big_endian, &v->header_size, &v->zlib,
                                         err);
}

static isosurf_status parse_extent(const char *path, const isosurf_xml_tag *t, const char *name,
                                   int64_t e[6], isosurf_error *err)
{
    char val[512];
    int have;
    isosurf_status st = isosurf__xml_attr(path, t, name, val, sizeof val, &have, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(!have, err, ISOSURF_ERR_FORMAT, "%s: <%s> has no %s", path, t->name, name);
    int n = isosurf__text_ints(val, e, 6);
    ISOSURF_RETURN_IF(n != 6, err, n == -2 ? ISOSURF_ERR_TOO_LARGE : ISOSURF_ERR_FORMAT,
                      "%s: %s '%.80s' is not 6 integers", path, name, val);
    for (int a = 0; a < 3; a++) {
        ISOSURF_RETURN_IF(e[2 * a] < -((int64_t)1 << 62) || e[2 * a + 1] > ((int64_t)1 << 62), err,
                          ISOSURF_ERR_TOO_LARGE, "%s: %s '%s': the extent is too large", path,
                          name, val);
        ISOSURF_RETURN_IF(e[2 * a + 1] < e[2 * a], err, ISOSURF_ERR_FORMAT,
                          "%s: %s '%s': axis %d ends before it starts", path, name, val, a);
    }
    return ISOSURF_OK;
}

static isosurf_status parse_reals_attr(const char *path, const isosurf_xml_tag *t, const char *name, int n,
                                       double *out, isosurf_error *err)
{
    char val[1024];
    int have;
    isosurf_status st = isosurf__xml_attr(path, t, name, val, sizeof val, &have, err);
    if (st || !have)
        return st;
    double tmp[9];
    int k = isosurf__text_reals(val, tmp, 9);
    ISOSURF_RETURN_IF(k != n, err, ISOSURF_ERR_FORMAT, "%s: %s '%.80s' is not %d numbers", path,
                      name, val, n);
    for (int i = 0; i < n; i++)
        ISOSURF_RETURN_IF(!isfinite(tmp[i]), err, ISOSURF_ERR_FORMAT,
                          "%s: %s '%.80s' is not finite", path, name, val);
    if (out)
        memcpy(out, tmp, (size_t)n * sizeof *out);
    return ISOSURF_OK;
}

static isosurf_status parse_imagedata(const char *path, const isosurf_xml_tag *t, vti_info *v,
                                      isosurf_error *err)
{
    isosurf_status st;
    for (int a = 0; a < 3; a++)
        v->spacing[a] = 1.0;
    for (int i = 0; i < 9; i++)
        v->direction[i] = NAN; /* parse_reals_attr keeps it when absent, never stores NaN */
    if ((st = parse_extent(path, t, "WholeExtent", v->extent, err)) ||
        (st = parse_reals_attr(path, t, "Origin", 3, v->origin, err)) ||
        (st = parse_reals_attr(path, t, "Spacing", 3, v->spacing, err)) ||
        (st = parse_reals_attr(path, t, "Direction", 9, v->direction, err)))
        return st;
    for (int a = 0; a < 3; a++)
        ISOSURF_RETURN_IF(!(v->spacing[a] > 0), err,
                          v->spacing[a] < 0 ? ISOSURF_ERR_UNSUPPORTED : ISOSURF_ERR_FORMAT,
                          v->spacing[a] < 0
                              ? "%s: Spacing: axis %d is negative (a flipped axis is not "
                                "supported)"
                              : "%s: Spacing: axis %d must be positive",
                          path, a);
    return ISOSURF_OK;
}

static const struct {
    const char *name;
    int dtype; /* -1: known but not supported */
} vti_types[] = {
    {"Int8", ISOSURF_I8},     {"UInt8", ISOSURF_U8},     {"Int16", ISOSURF_I16},
    {"UInt16", ISOSURF_U16},  {"Int32", ISOSURF_I32},    {"UInt32", ISOSURF_U32},
    {"Float32", ISOSURF_F32}, {"Float64", ISOSURF_F64},  {"Int64", -1},
    {"UInt64", -1},           {"String", -1},            {"Bit", -1},
};

/* Fills the layout from the chosen DataArray; *appended_offset is set for
 * format="appended" (the loader's offset comes later, from AppendedData). */
static isosurf_status parse_array(const char *path, const isosurf_xml_tag *t, const vti_info *v,
                                  isosurf_vol_layout *L, int *appended, uint64_t *offset,
                                  isosurf_error *err)
{
    char type[64], name[256], fmt[64], val[64];
    int have;
    isosurf_status st;
    if ((st = isosurf__xml_attr(path, t, "Name", name, sizeof name, &have, err)) ||
        (st = isosurf__xml_attr(path, t, "type", type, sizeof type, &have, err)))
        return st;
    ISOSURF_RETURN_IF(!have, err, ISOSURF_ERR_FORMAT, "%s: DataArray '%s' has no type", path,
                      name);
    int dtype = -2;
    for (size_t i = 0; i < sizeof vti_types / sizeof vti_types[0]; i++)
        if (strcmp(type, vti_types[i].name) == 0)
            dtype = vti_types[i].dtype;
    ISOSURF_RETURN_IF(dtype == -2, err, ISOSURF_ERR_FORMAT,
                      "%s: DataArray '%s': type '%s' is not a VTK XML type", path, name, type);
    ISOSURF_RETURN_IF(dtype == -1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: DataArray '%s': type '%s' is not supported (8-, 16- and 32-bit "
                      "integers, Float32 and Float64 are)",
                      path, name, type);
    L->dtype = (isosurf_dtype)dtype;
    if ((st = isosurf__xml_attr(path, t, "NumberOfComponents", val, sizeof val, &have, err)))
        return st;
    int64_t comps = 1;
    ISOSURF_RETURN_IF(have && (isosurf__text_ints(val, &comps, 1) != 1 || comps < 1), err,
                      ISOSURF_ERR_FORMAT, "%s: DataArray '%s': NumberOfComponents '%s' is not a "
                      "positive integer", path, name, val);
    ISOSURF_RETURN_IF(comps != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: DataArray '%s' has %lld components: only single-component scalars are "
                      "read",
                      path, name, (long long)comps);
    if ((st = isosurf__xml_attr(path, t, "format", fmt, sizeof fmt, &have, err)))
        return st;
    ISOSURF_RETURN_IF(!have, err, ISOSURF_ERR_FORMAT, "%s: DataArray '%s' has no format", path,
                      name);
    L->big_endian = v->big_endian;
    L->vtk_header_size = v->header_size;
    L->vtk_zlib = v->zlib;
    L->data_offset = t->end;
    *appended = 0;
    if (strcmp(fmt, "ascii") == 0) {
        L->encoding = ISOSURF_VOL_ENC_ASCII;
    } else if (strcmp(fmt, "binary") == 0) {
        L->encoding = ISOSURF_VOL_ENC_VTK;
        L->vtk_base64 = 1;
    } else if (strcmp(fmt, "appended") == 0) {
        L->encoding = ISOSURF_VOL_ENC_VTK;
        *appended = 1;
        if ((st = isosurf__xml_attr(path, t, "offset", val, sizeof val, &have, err)))
            return st;
        int64_t off;
        ISOSURF_RETURN_IF(!have || isosurf__text_ints(val, &off, 1) != 1 || off < 0, err,
                          ISOSURF_ERR_FORMAT,
                          "%s: DataArray '%s': appended data needs a non-negative offset (got "
                          "'%s')",
                          path, name, val);
        *offset = (uint64_t)off;
    } else {
        return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                            "%s: DataArray '%s': format '%s' is not ascii, binary or appended",
                            path, name, fmt);
    }
    return ISOSURF_OK;
}

/* Expects the next element to be <name ...>. */
static isosurf_status expect(isosurf_xml_scan *s, isosurf_xml_tag *t, const char *name, const char *inside,
                             isosurf_error *err)
{
    isosurf_status st = isosurf__xml_next_tag(s, t, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(t->closing || strcmp(t->name, name) != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: expected <%s> %s, found %s<%s%s>", s->f.path, name, inside,
                      t->name[0] ? "" : "the end of the file instead of ", t->closing ? "/" : "",
                      t->name);
    return ISOSURF_OK;
}

/* From inside <Piece>: finds the chosen point-data array. */
static isosurf_status find_array(isosurf_xml_scan *s, const vti_info *v, isosurf_vol_layout *L,
                                 int *appended, uint64_t *offset, isosurf_error *err)
{
    const char *path = s->f.path;
    isosurf_xml_tag t;
    char scalars[256] = "";
    int in_point = 0, have_scalars = 0;
    isosurf_status st;
    for (;;) {
        if ((st = isosurf__xml_next_tag(s, &t, err)))
            return st;
        ISOSURF_RETURN_IF(!t.name[0], err, ISOSURF_ERR_FORMAT,
                          "%s: the file ends inside <Piece>", path);
        if (!in_point && strcmp(t.name, "Piece") == 0 && t.closing)
            return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: the Piece has no PointData", path);
        if (!in_point && !t.closing && strcmp(t.name, "PointData") == 0) {
            if ((st = isosurf__xml_attr(path, &t, "Scalars", scalars, sizeof scalars, &have_scalars, err)))
                return st;
            in_point = 1;
            continue;
        }
        if (!in_point)
            continue; /* CellData and its arrays */
        if (t.closing && strcmp(t.name, "PointData") == 0)
            return have_scalars ? isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                               "%s: PointData Scalars='%s' names no DataArray",
                                               path, scalars)
                                : isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                               "%s: PointData holds no DataArray", path);
        if (t.closing || strcmp(t.name, "DataArray") != 0)
            continue;
        char name[256];
        int have_name;
        if ((st = isosurf__xml_attr(path, &t, "Name", name, sizeof name, &have_name, err)))
            return st;
        if (have_scalars && strcmp(name, scalars) != 0)
            continue;
        return parse_array(path, &t, v, L, appended, offset, err);
    }
}

/* Finds <AppendedData>'s '_' marker; *base is the offset just after it. */
static isosurf_status find_appended(isosurf_xml_scan *s, isosurf_vol_layout *L, uint64_t *base,
                                    isosurf_error *err)
{
    const char *path = s->f.path;
    isosurf_xml_tag t;
    isosurf_status st;
    do {
        if ((st = isosurf__xml_next_tag(s, &t, err)))
            return st;
        ISOSURF_RETURN_IF(!t.name[0], err, ISOSURF_ERR_FORMAT,
                          "%s: a DataArray is appended but the file has no <AppendedData>", path);
    } while (t.closing || strcmp(t.name, "AppendedData") != 0);
    return isosurf__xml_appended_start(s, &t, &L->vtk_base64, base, err);
}

static isosurf_status scan(isosurf_xml_scan *s, isosurf_vol_layout *L, vti_info *v, isosurf_error *err)
{
    const char *path = s->f.path;
    isosurf_xml_tag t;
    isosurf_status st = isosurf__xml_next_tag(s, &t, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(t.closing || strcmp(t.name, "VTKFile") != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: not a VTK XML file (the first element is not <VTKFile>)", path);
    if ((st = parse_vtkfile(path, &t, v, err)) ||
        (st = expect(s, &t, "ImageData", "inside <VTKFile>", err)) ||
        (st = parse_imagedata(path, &t, v, err)) ||
        (st = expect(s, &t, "Piece", "inside <ImageData>", err)))
        return st;
    int64_t piece[6];
    if ((st = parse_extent(path, &t, "Extent", piece, err)))
        return st;
    ISOSURF_RETURN_IF(memcmp(piece, v->extent, sizeof piece) != 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: the Piece's Extent is not the WholeExtent: files of several pieces "
                      "are not supported",
                      path);
    int appended = 0;
    uint64_t offset = 0, base = 0;
    if ((st = find_array(s, v, L, &appended, &offset, err)))
        return st;
    if (!appended)
        return ISOSURF_OK;
    if ((st = find_appended(s, L, &base, err)))
        return st;
    ISOSURF_RETURN_IF(offset > s->f.size - base, err, ISOSURF_ERR_FORMAT,
                      "%s: DataArray offset %llu is past the end of the appended data (%llu bytes)",
                      path, (unsigned long long)offset, (unsigned long long)(s->f.size - base));
    L->data_offset = base + offset;
    return ISOSURF_OK;
}

isosurf_status isosurf__vti_layout(const char *path, const isosurf_read_options *options,
                                  isosurf_vol_layout *L, isosurf_error *err)
{
    const isosurf_allocator *allocator = options->allocator;
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    isosurf_xml_scan s;
    memset(&s, 0, sizeof s);
    isosurf_status st = isosurf__vol_file_open(&s.f, path, err);
    if (st)
        return st;
    s.buf = isosurf__alloc(&a, ISOSURF_XML_TAG_MAX + 1);
    vti_info v;
    memset(&v, 0, sizeof v);
    if (!s.buf)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the XML", path);
    else
        st = scan(&s, L, &v, err);
    isosurf__free(&a, s.buf);
    isosurf__vol_file_close(&s.f);
    if (st)
        return st;
    if (!isnan(v.direction[0])) {
        double col[3][3];
        for (int k = 0; k < 3; k++)
            for (int r = 0; r < 3; r++)
                col[k][r] = v.direction[3 * r + k];
        if ((st = isosurf__vol_orient(path, "Direction", L, ISOSURF_SPACE_OTHER, col, 0, err)))
            return st;
    }
    double shift[3], world_shift[3];
    for (int k = 0; k < 3; k++) {
        uint64_t n = (uint64_t)(v.extent[2 * k + 1] - v.extent[2 * k]) + 1;
        ISOSURF_RETURN_IF(n > SIZE_MAX, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: WholeExtent: the sample count overflows", path);
        L->dims[k] = (size_t)n;
        L->spacing[k] = v.spacing[k];
        shift[k] = (double)v.extent[2 * k] * v.spacing[k];
    }
    isosurf__vol_direct(L, shift, world_shift);
    for (int k = 0; k < 3; k++)
        L->origin[k] = v.origin[k] + world_shift[k];
    size_t bytes;
    return isosurf__vol_byte_count(path, "WholeExtent", L->dims, L->dtype, &bytes, err);
}
