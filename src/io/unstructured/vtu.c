/*
 * vtu.c - VTK XML UnstructuredGrid files (.vtu), after "VTK File Formats"
 * (the XML formats section; vtkXMLUnstructuredGridReader where the text is
 * silent).
 *
 * Read: <VTKFile type="UnstructuredGrid"> with byte_order, header_type
 * UInt32 or UInt64 and no compressor or vtkZLibDataCompressor; one <Piece
 * NumberOfPoints NumberOfCells> with <Points> (one DataArray of 3
 * components), <Cells> (DataArrays connectivity, offsets, types: offsets
 * are VTK's, the end of each cell's nodes), <PointData> and <CellData>
 * (every DataArray, any number of components); FieldData is skipped. Each
 * DataArray of type Int8 ... UInt64, Float32 or Float64, format ascii,
 * binary (inline base64) or appended (<AppendedData>, raw or base64, at the
 * array's offset after the '_' marker).
 *
 * The pieces are the ImageData reader's: the tag scan (xml_tags.h), and
 * for the bytes of one array the volume loader (isosurf__vol_load, with
 * vtk_data.c's headers and zlib blocks and its ascii parser), given a
 * layout of tuples * components samples. 64-bit integers, which the volume
 * loader has no type for, are loaded as 8-byte samples of F64: binary
 * bytes are then the integers' bits (swapped to the host's order), ascii
 * numbers parsed as doubles (exact below 2^53).
 */
#include "unstructured_formats.h"
#include "text_values.h"
#include "xml_tags.h"

#include <math.h>
#include <string.h>

enum { SEC_NONE, SEC_POINTS, SEC_CELLS, SEC_POINT_DATA, SEC_CELL_DATA };

typedef struct vtu_array {
    char name[128];
    int type; /* index into types[] */
    size_t components;
    int format;      /* 0 ascii, 1 binary, 2 appended */
    uint64_t offset; /* ascii and binary: the tag's end; appended: the attribute */
    int section;
} vtu_array;

static const struct {
    const char *name;
    isosurf_dtype load; /* the volume loader's type */
    int int64;          /* 1: signed 64-bit, 2: unsigned */
} types[] = {
    {"Int8", ISOSURF_I8, 0},     {"UInt8", ISOSURF_U8, 0},   {"Int16", ISOSURF_I16, 0},
    {"UInt16", ISOSURF_U16, 0},  {"Int32", ISOSURF_I32, 0},  {"UInt32", ISOSURF_U32, 0},
    {"Int64", ISOSURF_F64, 1},   {"UInt64", ISOSURF_F64, 2}, {"Float32", ISOSURF_F32, 0},
    {"Float64", ISOSURF_F64, 0},
};

#define VTU_MAX_ARRAYS 256

typedef struct vtu_file {
    const char *path;
    int big_endian, header_size, zlib, appended_base64;
    uint64_t appended_base; /* just after '_' */
    size_t points, cells;
    vtu_array array[VTU_MAX_ARRAYS];
    int array_count;
} vtu_file;

static isosurf_status size_attr(const char *path, const isosurf_xml_tag *t, const char *name,
                                size_t *out, isosurf_error *err)
{
    char val[64];
    int have;
    int64_t v;
    isosurf_status st = isosurf__xml_attr(path, t, name, val, sizeof val, &have, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(!have || isosurf__text_ints(val, &v, 1) != 1 || v < 0 ||
                          (uint64_t)v > (uint64_t)SIZE_MAX / 64,
                      err, ISOSURF_ERR_FORMAT, "%s: <%s> %s '%s' is not a count", path, t->name,
                      name, val);
    *out = (size_t)v;
    return ISOSURF_OK;
}

static isosurf_status parse_vtkfile(vtu_file *v, const isosurf_xml_tag *t, isosurf_error *err)
{
    const char *path = v->path;
    char val[128];
    int have;
    isosurf_status st = isosurf__xml_attr(path, t, "type", val, sizeof val, &have, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(!have || strcmp(val, "UnstructuredGrid") != 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: VTKFile type '%s': only UnstructuredGrid is an unstructured grid "
                      "(.pvtu: read one of its pieces)",
                      path, val);
    return isosurf__xml_vtkfile_encoding(path, t, &v->big_endian, &v->header_size, &v->zlib, err);
}

static isosurf_status parse_array(vtu_file *v, const isosurf_xml_tag *t, int section,
                                  isosurf_error *err)
{
    const char *path = v->path;
    ISOSURF_RETURN_IF(v->array_count == VTU_MAX_ARRAYS, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: more than %d DataArrays", path, VTU_MAX_ARRAYS);
    vtu_array *A = &v->array[v->array_count];
    memset(A, 0, sizeof *A);
    A->section = section;
    char type[64], fmt[64], val[64];
    int have;
    isosurf_status st;
    if ((st = isosurf__xml_attr(path, t, "Name", A->name, sizeof A->name, &have, err)) ||
        (st = isosurf__xml_attr(path, t, "type", type, sizeof type, &have, err)))
        return st;
    if (!A->name[0]) /* a DataArray without a Name: called after its section */
        snprintf(A->name, sizeof A->name, "%s",
                 section == SEC_POINTS  ? "Points"
                 : section == SEC_CELLS ? "Cells"
                                        : "unnamed");
    ISOSURF_RETURN_IF(!have, err, ISOSURF_ERR_FORMAT, "%s: DataArray '%s' has no type", path,
                      A->name);
    A->type = -1;
    for (int i = 0; i < (int)(sizeof types / sizeof types[0]); i++)
        if (strcmp(type, types[i].name) == 0)
            A->type = i;
    ISOSURF_RETURN_IF(A->type < 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: DataArray '%s': type '%s' is not supported (integers and Float32, "
                      "Float64 are)",
                      path, A->name, type);
    if ((st = isosurf__xml_attr(path, t, "NumberOfComponents", val, sizeof val, &have, err)))
        return st;
    int64_t comps = 1;
    ISOSURF_RETURN_IF(have &&
                          (isosurf__text_ints(val, &comps, 1) != 1 || comps < 1 || comps > 1024),
                      err, ISOSURF_ERR_FORMAT,
                      "%s: DataArray '%s': NumberOfComponents '%s' is not a count from 1 to 1024",
                      path, A->name, val);
    A->components = (size_t)comps;
    if ((st = isosurf__xml_attr(path, t, "format", fmt, sizeof fmt, &have, err)))
        return st;
    A->offset = t->end;
    if (have && strcmp(fmt, "ascii") == 0) {
        A->format = 0;
    } else if (have && strcmp(fmt, "binary") == 0) {
        A->format = 1;
    } else if (have && strcmp(fmt, "appended") == 0) {
        A->format = 2;
        int64_t off;
        if ((st = isosurf__xml_attr(path, t, "offset", val, sizeof val, &have, err)))
            return st;
        ISOSURF_RETURN_IF(!have || isosurf__text_ints(val, &off, 1) != 1 || off < 0, err,
                          ISOSURF_ERR_FORMAT,
                          "%s: DataArray '%s': appended data needs a non-negative offset (got "
                          "'%s')",
                          path, A->name, val);
        A->offset = (uint64_t)off;
    } else {
        return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                             "%s: DataArray '%s': format '%s' is not ascii, binary or appended",
                             path, A->name, have ? fmt : "");
    }
    v->array_count++;
    return ISOSURF_OK;
}

static isosurf_status scan(vtu_file *v, isosurf_xml_scan *s, isosurf_error *err)
{
    const char *path = v->path;
    isosurf_xml_tag t;
    isosurf_status st = isosurf__xml_next_tag(s, &t, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(t.closing || strcmp(t.name, "VTKFile") != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: not a VTK XML file (the first element is not <VTKFile>)", path);
    if ((st = parse_vtkfile(v, &t, err)))
        return st;
    int section = SEC_NONE, pieces = 0;
    for (;;) {
        if ((st = isosurf__xml_next_tag(s, &t, err)))
            return st;
        if (!t.name[0])
            break;
        if (strcmp(t.name, "AppendedData") == 0 && !t.closing)
            return isosurf__xml_appended_start(s, &t, &v->appended_base64, &v->appended_base, err);
        if (strcmp(t.name, "Piece") == 0 && !t.closing) {
            ISOSURF_RETURN_IF(++pieces > 1, err, ISOSURF_ERR_UNSUPPORTED,
                              "%s: more than one Piece: files of several pieces are not "
                              "supported",
                              path);
            if ((st = size_attr(path, &t, "NumberOfPoints", &v->points, err)) ||
                (st = size_attr(path, &t, "NumberOfCells", &v->cells, err)))
                return st;
            continue;
        }
        static const struct {
            const char *name;
            int section;
        } sections[] = {{"Points", SEC_POINTS},
                        {"Cells", SEC_CELLS},
                        {"PointData", SEC_POINT_DATA},
                        {"CellData", SEC_CELL_DATA}};
        int known = 0;
        for (int i = 0; i < 4; i++)
            if (strcmp(t.name, sections[i].name) == 0) {
                section = t.closing ? SEC_NONE : sections[i].section;
                known = 1;
            }
        if (known || t.closing || strcmp(t.name, "DataArray") != 0 || section == SEC_NONE)
            continue;
        if ((st = parse_array(v, &t, section, err)))
            return st;
    }
    ISOSURF_RETURN_IF(!pieces, err, ISOSURF_ERR_FORMAT, "%s: the file has no <Piece>", path);
    return ISOSURF_OK;
}

/* Loads array A's tuples * components numbers as doubles (out) or, for the
 * cell arrays, as int64 (iout). */
static isosurf_status load(const vtu_file *v, const vtu_array *A, size_t tuples, double *out,
                           int64_t *iout, const isosurf_allocator *a, isosurf_error *err)
{
    const char *path = v->path;
    size_t count = tuples * A->components;
    if (!count)
        return ISOSURF_OK;
    ISOSURF_RETURN_IF(A->format == 2 && !v->appended_base, err, ISOSURF_ERR_FORMAT,
                      "%s: DataArray '%s' is appended but the file has no <AppendedData>", path,
                      A->name);
    isosurf_vol_layout L;
    isosurf__vol_layout_init(&L, path);
    L.dtype = types[A->type].load;
    L.dims[0] = count;
    L.dims[1] = L.dims[2] = 1;
    L.big_endian = v->big_endian;
    L.encoding = A->format == 0 ? ISOSURF_VOL_ENC_ASCII : ISOSURF_VOL_ENC_VTK;
    L.vtk_base64 = A->format == 1 || (A->format == 2 && v->appended_base64);
    L.vtk_header_size = v->header_size;
    L.vtk_zlib = v->zlib;
    L.data_offset = A->format == 2 ? v->appended_base + A->offset : A->offset;
    isosurf_volume_data d;
    memset(&d, 0, sizeof d);
    isosurf_error inner = {0};
    isosurf_status st = isosurf__vol_load(&L, a, 0, 0, &d, &inner);
    if (st) {
        /* the loader names the file; say which array it was */
        const char *msg = inner.message;
        size_t n = strlen(path);
        if (strncmp(msg, path, n) == 0 && msg[n] == ':')
            msg += n + 2;
        return isosurf__fail(err, st, "%s: DataArray '%s': %s", path, A->name, msg);
    }
    int int64 = types[A->type].int64, ascii = A->format == 0;
    for (size_t i = 0; i < count; i++) {
        double x;
        if (int64 && !ascii) {
            uint64_t bits;
            memcpy(&bits, (const char *)d.data + 8 * i, 8);
            x = int64 == 1 ? (double)(int64_t)bits : (double)bits;
        } else {
            x = isosurf_volume_sample(&d.view, i, 0, 0);
        }
        if (out)
            out[i] = x;
        if (iout) {
            if (!(x >= -9.0e18 && x <= 9.0e18) || x != floor(x)) {
                isosurf_volume_data_free(&d);
                return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                     "%s: DataArray '%s': value %zu (%g) is not an integer", path,
                                     A->name, i, x);
            }
            iout[i] = (int64_t)x;
        }
    }
    isosurf_volume_data_free(&d);
    return ISOSURF_OK;
}

static const vtu_array *find(const vtu_file *v, int section, const char *name)
{
    for (int i = 0; i < v->array_count; i++)
        if (v->array[i].section == section && (!name || strcmp(v->array[i].name, name) == 0))
            return &v->array[i];
    return NULL;
}

static isosurf_status read_grid(vtu_file *v, isosurf_unstructured_data *out, isosurf_error *err)
{
    const char *path = v->path;
    const isosurf_allocator *a = &out->allocator;
    const vtu_array *pts = find(v, SEC_POINTS, NULL), *conn = find(v, SEC_CELLS, "connectivity"),
                    *offs = find(v, SEC_CELLS, "offsets"), *typ = find(v, SEC_CELLS, "types");
    ISOSURF_RETURN_IF(!pts && v->points, err, ISOSURF_ERR_FORMAT, "%s: <Points> has no DataArray",
                      path);
    ISOSURF_RETURN_IF(pts && pts->components != 3, err, ISOSURF_ERR_FORMAT,
                      "%s: Points: DataArray '%s' has %zu components, not 3", path, pts->name,
                      pts->components);
    ISOSURF_RETURN_IF(v->cells && (!conn || !offs || !typ), err, ISOSURF_ERR_FORMAT,
                      "%s: <Cells> lacks the DataArray '%s'", path,
                      !conn   ? "connectivity"
                      : !offs ? "offsets"
                              : "types");
    out->grid.point_count = v->points;
    out->grid.cell_count = v->cells;
    out->points = isosurf__alloc(a, (3 * v->points + 1) * sizeof(double));
    out->offsets = isosurf__alloc(a, (v->cells + 1) * sizeof(int64_t));
    out->cell_types = isosurf__alloc(a, v->cells + 1);
    int64_t *types64 = isosurf__alloc(a, (v->cells + 1) * sizeof(int64_t));
    isosurf_status st = ISOSURF_OK;
    if (!out->points || !out->offsets || !out->cell_types || !types64)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the grid", path);
    if (!st && pts)
        st = load(v, pts, v->points, out->points, NULL, a, err);
    out->offsets[0] = 0;
    if (!st && v->cells)
        st = load(v, offs, v->cells, NULL, out->offsets + 1, a, err);
    if (!st && v->cells)
        st = load(v, typ, v->cells, NULL, types64, a, err);
    for (size_t c = 0; !st && c < v->cells; c++) {
        if (types64[c] < 0 || types64[c] > 255)
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: types: cell %zu has type %lld", path,
                               c, (long long)types64[c]);
        else if (out->offsets[c + 1] < out->offsets[c])
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                               "%s: offsets: cell %zu ends before it starts", path, c);
        else
            out->cell_types[c] = (uint8_t)types64[c];
    }
    isosurf__free(a, types64);
    if (st)
        return st;
    size_t nconn = (size_t)out->offsets[v->cells];
    ISOSURF_RETURN_IF((uint64_t)out->offsets[v->cells] > (uint64_t)SIZE_MAX / 64, err,
                      ISOSURF_ERR_TOO_LARGE, "%s: offsets: %lld nodes is too many", path,
                      (long long)out->offsets[v->cells]);
    out->connectivity = isosurf__alloc(a, (nconn + 1) * sizeof(int64_t));
    ISOSURF_RETURN_IF(!out->connectivity, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: out of memory for the connectivity", path);
    if (nconn)
        st = load(v, conn, nconn, NULL, out->connectivity, a, err);
    return st;
}

isosurf_status isosurf__vtu_read(const char *path, isosurf_unstructured_data *out,
                                 isosurf_error *err)
{
    const isosurf_allocator *a = &out->allocator;
    vtu_file *v = isosurf__calloc(a, 1, sizeof *v);
    ISOSURF_RETURN_IF(!v, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    v->path = path;
    isosurf_xml_scan s;
    memset(&s, 0, sizeof s);
    isosurf_status st = isosurf__vol_file_open(&s.f, path, err);
    if (!st) {
        s.buf = isosurf__alloc(a, ISOSURF_XML_TAG_MAX + 1);
        st = s.buf
                 ? scan(v, &s, err)
                 : isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the XML", path);
        isosurf__free(a, s.buf);
        isosurf__vol_file_close(&s.f);
    }
    if (!st)
        st = read_grid(v, out, err);
    for (int i = 0; !st && i < v->array_count; i++) {
        const vtu_array *A = &v->array[i];
        if (A->section != SEC_POINT_DATA && A->section != SEC_CELL_DATA)
            continue;
        int cell = A->section == SEC_CELL_DATA;
        size_t tuples = cell ? v->cells : v->points;
        isosurf_unstructured_array *R =
            isosurf__ugrid_add_array(out, A->name, A->components, tuples, cell);
        st = R ? load(v, A, tuples, R->data, NULL, a, err)
               : isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for '%s'", path,
                               A->name);
    }
    /* point arrays first (the reader's promise), in file order */
    if (!st && out->array_count > 1) {
        isosurf_unstructured_array *sorted = isosurf__alloc(a, out->array_count * sizeof *sorted);
        if (!sorted) {
            isosurf__free(a, v);
            return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
        }
        size_t n = 0;
        for (int cell = 0; cell < 2; cell++)
            for (size_t k = 0; k < out->array_count; k++)
                if (out->arrays[k].cell_data == cell)
                    sorted[n++] = out->arrays[k];
        isosurf__free(a, out->arrays);
        out->arrays = sorted;
    }
    isosurf__free(a, v);
    return st;
}
