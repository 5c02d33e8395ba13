/*
 * vtk_poly.c - legacy VTK PolyData (.vtk), the mesh format of VTK's
 * vtkPolyDataReader/Writer and of Slicer and nii2mesh users.
 *
 * Writing: "# vtk DataFile Version 3.0", the title "isosurf" (with
 * " SPACE=RAS" or " SPACE=LPS" for a mesh in a named convention, as Slicer
 * puts it there), BINARY (big-endian, as the format wants) or ASCII,
 * DATASET POLYDATA, POINTS float, POLYGONS with "3 a b c" per triangle and,
 * with normals, POINT_DATA NORMALS float.
 *
 * Reading: ASCII and BINARY; POINTS float or double; POLYGONS and
 * TRIANGLE_STRIPS (polygons fan-triangulated, strips alternated), in the
 * classic layout (count, then the indices, per cell) or version 5's
 * OFFSETS/CONNECTIVITY arrays (vtktypeint64 or int32 ... any integer
 * type); VERTICES and LINES are walked past; POINT_DATA NORMALS float or
 * double are read; the reader stops at the first other attribute (the
 * geometry is complete by then). Other datasets (STRUCTURED_POINTS, the
 * volumes isosurf extract reads, UNSTRUCTURED_GRID) fail with a message.
 * Every count is checked against the bytes left before anything is
 * allocated.
 */
#include "mesh_formats.h"

#include <stdarg.h>
#include <stdio.h>

/* ---- writing --------------------------------------------------------------- */

static void put_u32be(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

static isosurf_status write_floats(isosurf_out *o, const float *v, size_t n, int ascii)
{
    if (ascii) {
        isosurf_status st = ISOSURF_OK;
        for (size_t i = 0; i < n && st == ISOSURF_OK; i += 3)
            st = isosurf__out_printf(o, "%.9g %.9g %.9g\n", v[i], v[i + 1], v[i + 2]);
        return st;
    }
    for (size_t i = 0, k; i < n; i += k) {
        unsigned char *p = isosurf_out_records(o, n - i, 4, &k);
        if (!p)
            return ISOSURF_ERR_IO;
        for (size_t j = 0; j < k; j++) {
            uint32_t u;
            memcpy(&u, v + i + j, 4);
            put_u32be(p + 4 * j, u);
        }
    }
    return isosurf__out_write(o, "\n", 1);
}

isosurf_status isosurf__vtk_poly_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                      int ascii)
{
    ISOSURF_RETURN_IF(mesh->vertex_count > INT32_MAX || mesh->triangle_count > INT32_MAX / 4,
                      o->err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu vertices, %zu triangles exceed the 32-bit counts of legacy VTK",
                      path, mesh->vertex_count, mesh->triangle_count);
    const char *space = isosurf_mesh_space_tag(mesh);
    size_t nv = mesh->vertex_count, nt = mesh->triangle_count;
    isosurf_status st = isosurf__out_printf(
        o, "# vtk DataFile Version 3.0\nisosurf%s%s\n%s\nDATASET POLYDATA\nPOINTS %zu float\n",
        space ? " SPACE=" : "", space ? space : "", ascii ? "ASCII" : "BINARY", nv);
    if (st == ISOSURF_OK)
        st = write_floats(o, mesh->positions, 3 * nv, ascii);
    if (st == ISOSURF_OK)
        st = isosurf__out_printf(o, "POLYGONS %zu %zu\n", nt, 4 * nt);
    for (size_t t = 0, k; st == ISOSURF_OK && t < nt; t += k) {
        const uint32_t *v = mesh->indices + 3 * t;
        if (ascii) {
            k = 1;
            st = isosurf__out_printf(o, "3 %u %u %u\n", (unsigned)v[0], (unsigned)v[1],
                                    (unsigned)v[2]);
            continue;
        }
        unsigned char *p = isosurf_out_records(o, nt - t, 16, &k);
        if (!p)
            return ISOSURF_ERR_IO;
        for (size_t j = 0; j < k; j++, p += 16, v += 3) {
            put_u32be(p, 3);
            for (int c = 0; c < 3; c++)
                put_u32be(p + 4 + 4 * c, v[c]);
        }
    }
    if (st == ISOSURF_OK && !ascii)
        st = isosurf__out_write(o, "\n", 1);
    if (st == ISOSURF_OK && mesh->normals) {
        st = isosurf__out_printf(o, "POINT_DATA %zu\nNORMALS Normals float\n", nv);
        if (st == ISOSURF_OK)
            st = write_floats(o, mesh->normals, 3 * nv, ascii);
    }
    return st;
}

/* ---- reading ----------------------------------------------------------------- */

typedef struct vtk_reader {
    const char *name;
    const unsigned char *data;
    size_t size, pos;
    bool binary;
    isosurf_error *err;
    const isosurf_allocator *allocator;
} vtk_reader;

static isosurf_status fail(const vtk_reader *r, const char *fmt, ...) ISOSURF_PRINTF(2, 3);

static isosurf_status fail(const vtk_reader *r, const char *fmt, ...)
{
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    size_t line = 1;
    for (size_t i = 0; i < r->pos && i < r->size; i++)
        line += r->data[i] == '\n';
    return isosurf__fail(r->err, ISOSURF_ERR_FORMAT, "%s: legacy VTK %s (near line %zu)", r->name,
                        what, line);
}

static bool token(vtk_reader *r, const char **tok, size_t *len)
{
    return isosurf__next_token((const char *)r->data, r->size, &r->pos, tok, len);
}

static isosurf_status expect_count(vtk_reader *r, const char *what, uint64_t *out)
{
    const char *tok;
    size_t len;
    int64_t v;
    char q[48];
    if (!token(r, &tok, &len))
        return fail(r, "ends before the %s", what);
    if (!isosurf__parse_int64(tok, len, &v) || v < 0)
        return fail(r, "%s '%s' is not a count", what, isosurf__token_quote(tok, len, q));
    *out = (uint64_t)v;
    return ISOSURF_OK;
}

/* Binary data starts after the line of its keyword. */
static void to_next_line(vtk_reader *r)
{
    const unsigned char *nl = memchr(r->data + r->pos, '\n', r->size - r->pos);
    r->pos = nl ? (size_t)(nl - r->data) + 1 : r->size;
}

typedef enum { T_F32, T_F64, T_I32, T_I64, T_U32, T_U64, T_I16, T_U16, T_I8, T_U8 } vtk_type;

static isosurf_status parse_type(vtk_reader *r, vtk_type *t, bool want_float)
{
    static const struct {
        const char *name;
        vtk_type type;
    } names[] = {{"float", T_F32},          {"double", T_F64},         {"int", T_I32},
                 {"vtktypeint32", T_I32},   {"long", T_I64},           {"vtktypeint64", T_I64},
                 {"vtkidtype", T_I64},      {"unsigned_int", T_U32},   {"vtktypeuint32", T_U32},
                 {"unsigned_long", T_U64},  {"vtktypeuint64", T_U64},  {"short", T_I16},
                 {"unsigned_short", T_U16}, {"char", T_I8},            {"unsigned_char", T_U8}};
    const char *tok;
    size_t len;
    char q[48];
    if (!token(r, &tok, &len))
        return fail(r, "ends before a data type");
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (isosurf__token_is(tok, len, names[i].name)) {
            *t = names[i].type;
            if (want_float && *t != T_F32 && *t != T_F64)
                break;
            return ISOSURF_OK;
        }
    return fail(r, "data type '%s' is not supported here", isosurf__token_quote(tok, len, q));
}

static size_t type_size(vtk_type t)
{
    static const size_t s[] = {4, 8, 4, 8, 4, 8, 2, 2, 1, 1};
    return s[t];
}

/* n values of type t as doubles into out (n checked against the bytes left). */
static isosurf_status read_values(vtk_reader *r, vtk_type t, size_t n, double *out)
{
    if (r->binary) {
        size_t w = type_size(t);
        to_next_line(r);
        if (n > (r->size - r->pos) / w)
            return fail(r, "%zu values of %zu bytes do not fit in the %zu bytes left", n, w,
                        r->size - r->pos);
        for (size_t i = 0; i < n; i++) {
            const unsigned char *p = r->data + r->pos + w * i;
            uint64_t u = 0;
            for (size_t b = 0; b < w; b++)
                u = u << 8 | p[b];
            double v;
            switch (t) {
            case T_F32: {
                uint32_t u32 = (uint32_t)u;
                float f;
                memcpy(&f, &u32, 4);
                v = f;
                break;
            }
            case T_F64: memcpy(&v, &u, 8); break;
            case T_I32: v = (double)(int32_t)(uint32_t)u; break;
            case T_I64: v = (double)(int64_t)u; break;
            case T_I16: v = (double)(int16_t)(uint16_t)u; break;
            case T_I8: v = (double)(int8_t)(uint8_t)u; break;
            default: v = (double)u; break;
            }
            out[i] = v;
        }
        r->pos += w * n;
        return ISOSURF_OK;
    }
    for (size_t i = 0; i < n; i++) {
        const char *tok;
        size_t len;
        char q[48];
        if (!token(r, &tok, &len))
            return fail(r, "ends after %zu of %zu values", i, n);
        if (!isosurf__parse_double(tok, len, &out[i]))
            return fail(r, "'%s' is not a number", isosurf__token_quote(tok, len, q));
    }
    return ISOSURF_OK;
}

/* n values read into a new array from the allocator (n bounded first). */
static isosurf_status read_array(vtk_reader *r, vtk_type t, size_t n, double **out)
{
    /* a value takes at least 2 bytes in ASCII ("0 "), its width in binary */
    size_t least = r->binary ? type_size(t) : 2;
    *out = NULL;
    if (n > (r->size - r->pos) / least + 1)
        return fail(r, "%zu values do not fit in the %zu bytes left", n, r->size - r->pos);
    *out = isosurf__alloc(r->allocator, (n ? n : 1) * sizeof **out);
    ISOSURF_RETURN_IF(!*out, r->err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu values",
                      r->name, n);
    isosurf_status st = read_values(r, t, n, *out);
    if (st != ISOSURF_OK) {
        isosurf__free(r->allocator, *out);
        *out = NULL;
    }
    return st;
}

typedef struct vtk_mesh {
    size_t nv;
    float *positions, *normals;
    isosurf_growbuf tris;
} vtk_mesh;

/* One cell (its n point ids at ids) into triangles: a polygon fanned, a
 * strip alternated so every triangle keeps the strip's winding. */
static isosurf_status add_cell(vtk_reader *r, vtk_mesh *m, const double *ids, size_t n, bool strip)
{
    uint32_t v[3];
    for (size_t i = 0; i < n; i++)
        if (!(ids[i] >= 0 && ids[i] < (double)m->nv))
            return fail(r, "point id %.0f is out of range (%zu points)", ids[i], m->nv);
    for (size_t i = 2; i < n; i++) {
        if (strip) {
            v[0] = (uint32_t)ids[i - 2];
            v[1] = (uint32_t)ids[(i & 1) ? i : i - 1];
            v[2] = (uint32_t)ids[(i & 1) ? i - 1 : i];
        } else {
            v[0] = (uint32_t)ids[0];
            v[1] = (uint32_t)ids[i - 1];
            v[2] = (uint32_t)ids[i];
        }
        if (!isosurf__growbuf_push(&m->tris, v, sizeof v))
            return isosurf__fail(r->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->name);
    }
    return ISOSURF_OK;
}

/* "POLYGONS n size" etc.: the classic layout, or version 5's OFFSETS and
 * CONNECTIVITY. `keep` 0 walks past (VERTICES, LINES), 1 polygons, 2 strips. */
static isosurf_status read_cells(vtk_reader *r, vtk_mesh *m, int keep)
{
    uint64_t n, size;
    isosurf_status st = expect_count(r, "cell count", &n);
    if (st == ISOSURF_OK)
        st = expect_count(r, "cell array size", &size);
    if (st != ISOSURF_OK)
        return st;
    size_t save = r->pos;
    const char *tok;
    size_t len;
    double *a = NULL, *b = NULL;
    if (token(r, &tok, &len) && isosurf__token_is(tok, len, "OFFSETS")) {
        vtk_type to, tc;
        if ((st = parse_type(r, &to, false)) != ISOSURF_OK ||
            (st = read_array(r, to, (size_t)n, &a)) != ISOSURF_OK)
            return st;
        if (!token(r, &tok, &len) || !isosurf__token_is(tok, len, "CONNECTIVITY")) {
            st = fail(r, "OFFSETS without CONNECTIVITY");
        } else if ((st = parse_type(r, &tc, false)) == ISOSURF_OK &&
                   (st = read_array(r, tc, (size_t)size, &b)) == ISOSURF_OK) {
            for (size_t c = 0; st == ISOSURF_OK && c + 1 < n; c++) {
                if (!(a[c] >= 0 && a[c] <= a[c + 1] && a[c + 1] <= (double)size))
                    st = fail(r, "cell offsets %.0f, %.0f are not in order within %llu", a[c],
                              a[c + 1], (unsigned long long)size);
                else if (keep)
                    st = add_cell(r, m, b + (size_t)a[c], (size_t)(a[c + 1] - a[c]), keep == 2);
            }
        }
    } else {
        r->pos = save;
        if ((st = read_array(r, T_I32, (size_t)size, &a)) != ISOSURF_OK)
            return st;
        for (size_t c = 0, at = 0; st == ISOSURF_OK && c < n; c++) {
            if (at >= size || !(a[at] >= 0 && a[at] <= (double)(size - at - 1)))
                st = fail(r, "cell %zu runs past the cell array of %llu values", c,
                          (unsigned long long)size);
            else {
                size_t k = (size_t)a[at];
                if (keep)
                    st = add_cell(r, m, a + at + 1, k, keep == 2);
                at += k + 1;
            }
        }
    }
    isosurf__free(r->allocator, a);
    isosurf__free(r->allocator, b);
    return st;
}

/* n * 3 values of the file's type into floats. */
static isosurf_status read_vectors(vtk_reader *r, size_t n, float **out)
{
    vtk_type t;
    isosurf_status st = parse_type(r, &t, true);
    double *d = NULL;
    if (st == ISOSURF_OK && n > SIZE_MAX / 3)
        st = fail(r, "%zu points overflow", n);
    if (st == ISOSURF_OK)
        st = read_array(r, t, 3 * n, &d);
    if (st != ISOSURF_OK)
        return st;
    *out = isosurf__alloc(r->allocator, (n ? n : 1) * 3 * sizeof(float));
    if (*out)
        for (size_t i = 0; i < 3 * n; i++)
            (*out)[i] = (float)d[i];
    isosurf__free(r->allocator, d);
    ISOSURF_RETURN_IF(!*out, r->err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu points",
                      r->name, n);
    return ISOSURF_OK;
}

static isosurf_status read_header(vtk_reader *r, int *space)
{
    const char *text = (const char *)r->data;
    static const char magic[] = "# vtk DataFile Version";
    ISOSURF_RETURN_IF(r->size < sizeof magic - 1 || memcmp(text, magic, sizeof magic - 1) != 0,
                      r->err, ISOSURF_ERR_FORMAT,
                      "%s: not a legacy VTK file (no '# vtk DataFile Version' line)", r->name);
    to_next_line(r);
    size_t title = r->pos;
    to_next_line(r);
    *space = isosurf__mesh_space_scan(text + title, r->pos - title);
    const char *tok;
    size_t len;
    char q[48];
    if (!token(r, &tok, &len) ||
        !(isosurf__token_is(tok, len, "ASCII") || isosurf__token_is(tok, len, "BINARY")))
        return fail(r, "the third line is not ASCII or BINARY");
    r->binary = isosurf__token_is(tok, len, "BINARY");
    if (!token(r, &tok, &len) || !isosurf__token_is(tok, len, "DATASET"))
        return fail(r, "has no DATASET line");
    if (!token(r, &tok, &len))
        return fail(r, "ends after DATASET");
    if (!isosurf__token_is(tok, len, "POLYDATA"))
        return fail(r, "DATASET %s is not POLYDATA (a mesh)%s", isosurf__token_quote(tok, len, q),
                    isosurf__token_is(tok, len, "STRUCTURED_POINTS")
                        ? ": it is a volume, which `isosurf extract` reads"
                        : "");
    return ISOSURF_OK;
}

static isosurf_status read_body(vtk_reader *r, vtk_mesh *m)
{
    const char *tok;
    size_t len;
    char q[48];
    isosurf_status st = ISOSURF_OK;
    bool have_points = false;
    while (st == ISOSURF_OK && token(r, &tok, &len)) {
        if (isosurf__token_is(tok, len, "POINTS")) {
            uint64_t n;
            if (have_points)
                return fail(r, "has two POINTS sections");
            if ((st = expect_count(r, "point count", &n)) != ISOSURF_OK)
                return st;
            if (n > UINT32_MAX)
                return fail(r, "%llu points exceed 2^32-1", (unsigned long long)n);
            m->nv = (size_t)n;
            st = read_vectors(r, m->nv, &m->positions);
            have_points = true;
        } else if (isosurf__token_is(tok, len, "POLYGONS") ||
                   isosurf__token_is(tok, len, "TRIANGLE_STRIPS") ||
                   isosurf__token_is(tok, len, "VERTICES") || isosurf__token_is(tok, len, "LINES")) {
            int keep = isosurf__token_is(tok, len, "POLYGONS")          ? 1
                       : isosurf__token_is(tok, len, "TRIANGLE_STRIPS") ? 2
                                                                        : 0;
            if (!have_points)
                return fail(r, "cells before POINTS");
            st = read_cells(r, m, keep);
        } else if (isosurf__token_is(tok, len, "METADATA")) {
            /* version 5: INFORMATION blocks up to a blank line */
            const unsigned char *blank = NULL;
            for (size_t i = r->pos; i + 1 < r->size && !blank; i++)
                if (r->data[i] == '\n' && (r->data[i + 1] == '\n' ||
                                           (r->data[i + 1] == '\r' && i + 2 < r->size &&
                                            r->data[i + 2] == '\n')))
                    blank = r->data + i + 1;
            r->pos = blank ? (size_t)(blank - r->data) : r->size;
        } else if (isosurf__token_is(tok, len, "POINT_DATA")) {
            uint64_t n;
            if ((st = expect_count(r, "point data count", &n)) != ISOSURF_OK)
                return st;
            if (!token(r, &tok, &len) || !isosurf__token_is(tok, len, "NORMALS") ||
                n != m->nv || !have_points)
                return ISOSURF_OK; /* other attributes: the mesh is complete */
            if (!token(r, &tok, &len))
                return fail(r, "NORMALS without a name");
            st = read_vectors(r, m->nv, &m->normals);
            return st;
        } else if (isosurf__token_is(tok, len, "CELL_DATA") ||
                   isosurf__token_is(tok, len, "FIELD")) {
            return ISOSURF_OK;
        } else {
            return fail(r, "unknown section '%s'", isosurf__token_quote(tok, len, q));
        }
    }
    if (st == ISOSURF_OK && !have_points)
        return fail(r, "has no POINTS");
    return st;
}

isosurf_status isosurf__vtk_poly_read(const char *name, const unsigned char *data, size_t size,
                                     const isosurf_allocator *allocator, isosurf_mesh *out,
                                     isosurf_error *err)
{
    vtk_reader r = {name, data, size, 0, false, err, allocator};
    vtk_mesh m;
    memset(&m, 0, sizeof m);
    isosurf_growbuf_init(&m.tris, allocator);
    int space = 0;
    isosurf_status st = read_header(&r, &space);
    if (st == ISOSURF_OK)
        st = read_body(&r, &m);
    size_t nt = m.tris.len / (3 * sizeof(uint32_t));
    if (st == ISOSURF_OK) {
        out->indices = isosurf__growbuf_take(&m.tris);
        if (!out->indices) {
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", name);
        } else {
            out->allocator = *allocator;
            out->positions = m.positions;
            out->normals = m.normals;
            m.positions = m.normals = NULL;
            out->vertex_count = m.nv;
            out->triangle_count = nt;
            out->space = (isosurf_space)space;
        }
    }
    isosurf__free(allocator, m.positions);
    isosurf__free(allocator, m.normals);
    isosurf__growbuf_free(&m.tris);
    return st;
}

int isosurf__vtk_poly_sniff(const unsigned char *data, size_t size)
{
    static const char magic[] = "# vtk DataFile Version";
    if (size < sizeof magic - 1 || memcmp(data, magic, sizeof magic - 1) != 0)
        return 0;
    /* the DATASET line comes within the first few hundred bytes */
    size_t n = size < 1024 ? size : 1024;
    static const char key[] = "POLYDATA";
    for (size_t i = 0; i + sizeof key - 1 <= n; i++)
        if (memcmp(data + i, key, sizeof key - 1) == 0)
            return 1;
    return 0;
}
