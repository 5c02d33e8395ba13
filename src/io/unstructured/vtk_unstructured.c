/*
 * vtk_unstructured.c - legacy VTK files of DATASET UNSTRUCTURED_GRID, after
 * "VTK File Formats" (the simple legacy formats), ASCII or BINARY (big
 * endian), versions 2 to 5.1:
 *   POINTS n type
 *   CELLS n size          before 5.0: n cells, each "k id ... id" (size ints)
 *   CELLS n_off n_conn    5.x: then OFFSETS type (n_off) and CONNECTIVITY type
 *   CELL_TYPES n
 *   POINT_DATA n, CELL_DATA n, then SCALARS name type [components] (with its
 *   LOOKUP_TABLE line), VECTORS / NORMALS name type (3), TENSORS name type
 *   (9), FIELD name count with "name components tuples type" arrays;
 *   LOOKUP_TABLE name size, COLOR_SCALARS and TEXTURE_COORDINATES are read
 *   past, METADATA blocks skipped to their empty line.
 * The file is read whole (ugrid_cursor.h). A binary block starts after the
 * newline of its keyword line.
 */
#include "ugrid_cursor.h"
#include "text_tokens.h"
#include "text_values.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int isosurf__vtk_ugrid_sniff(const char *path)
{
    isosurf_allocator a = isosurf__allocator_resolve(NULL);
    char *text;
    size_t n;
    int whole;
    isosurf_error err;
    if (isosurf__text_read_head(path, &a, 1024, &text, &n, &whole, &err))
        return 0;
    int yes = strncmp(text, "# vtk DataFile", 14) == 0 && strstr(text, "UNSTRUCTURED_GRID");
    isosurf__free(&a, text);
    return yes;
}

static const struct {
    const char *name;
    ugrid_type type;
} vtk_types[] = {
    {"char", UG_I8},          {"unsigned_char", UG_U8},
    {"short", UG_I16},        {"unsigned_short", UG_U16},
    {"int", UG_I32},          {"unsigned_int", UG_U32},
    {"long", UG_I64},         {"unsigned_long", UG_U64},
    {"vtktypeint64", UG_I64}, {"vtktypeuint64", UG_U64},
    {"float", UG_F32},        {"double", UG_F64},
};

typedef struct vtk_reader {
    ugrid_cursor c;
    int binary;
    double version;
    isosurf_unstructured_data *out;
    const isosurf_allocator *a;
    size_t point_data, cell_data; /* tuples of the current attribute section */
    int section;                  /* 0 none, 1 POINT_DATA, 2 CELL_DATA */
} vtk_reader;

static isosurf_status type_of(vtk_reader *r, ugrid_type *t, isosurf_error *err)
{
    char name[64];
    isosurf_status st = isosurf__ucur_word(&r->c, name, sizeof name, "a data type", err);
    if (st)
        return st;
    for (size_t i = 0; i < sizeof vtk_types / sizeof vtk_types[0]; i++)
        if (isosurf__text_ieq(name, vtk_types[i].name)) {
            *t = vtk_types[i].type;
            return ISOSURF_OK;
        }
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED, "%s: data type '%s' is not supported",
                         r->c.path, name);
}

static isosurf_status count_of(vtk_reader *r, size_t *n, const char *what, isosurf_error *err)
{
    int64_t v;
    isosurf_status st = isosurf__ucur_int(&r->c, &v, what, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(v < 0 || (uint64_t)v > (r->c.n + 1) * 2, err, ISOSURF_ERR_FORMAT,
                      "%s: %s %lld is not a count this file can hold", r->c.path, what,
                      (long long)v);
    *n = (size_t)v;
    return ISOSURF_OK;
}

/* `count` values after the keyword line (binary) or as the next tokens. */
static isosurf_status values(vtk_reader *r, ugrid_type t, size_t count, double *out,
                             const char *what, isosurf_error *err)
{
    if (r->binary)
        isosurf__ucur_next_line(&r->c);
    return isosurf__ucur_values(&r->c, r->binary, t, count, out, what, err);
}

/* Values into a fresh double block from the allocator. */
static isosurf_status block(vtk_reader *r, ugrid_type t, size_t count, double **out,
                            const char *what, isosurf_error *err)
{
    *out = isosurf__alloc(r->a, (count ? count : 1) * sizeof(double));
    ISOSURF_RETURN_IF(!*out, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for %s", r->c.path,
                      what);
    return values(r, t, count, *out, what, err);
}

static isosurf_status to_ints(vtk_reader *r, const double *v, size_t n, int64_t *out,
                              const char *what, isosurf_error *err)
{
    for (size_t i = 0; i < n; i++) {
        ISOSURF_RETURN_IF(!(v[i] >= -9e18 && v[i] <= 9e18) || v[i] != floor(v[i]), err,
                          ISOSURF_ERR_FORMAT, "%s: %s: value %zu (%g) is not an integer", r->c.path,
                          what, i, v[i]);
        out[i] = (int64_t)v[i];
    }
    return ISOSURF_OK;
}

static isosurf_status read_cells(vtk_reader *r, isosurf_error *err)
{
    isosurf_unstructured_data *d = r->out;
    size_t a, b;
    isosurf_status st;
    if ((st = count_of(r, &a, "CELLS", err)) || (st = count_of(r, &b, "CELLS size", err)))
        return st;
    double *tmp = NULL;
    if (r->version >= 5.0) { /* OFFSETS (a) and CONNECTIVITY (b) */
        char kw[32];
        ugrid_type t;
        ISOSURF_RETURN_IF(a < 1, err, ISOSURF_ERR_FORMAT, "%s: CELLS: %zu offsets", r->c.path, a);
        d->grid.cell_count = a - 1;
        d->offsets = isosurf__alloc(r->a, a * sizeof(int64_t));
        d->connectivity = isosurf__alloc(r->a, (b ? b : 1) * sizeof(int64_t));
        ISOSURF_RETURN_IF(!d->offsets || !d->connectivity, err, ISOSURF_ERR_NO_MEMORY,
                          "%s: out of memory for the cells", r->c.path);
        for (int part = 0; part < 2; part++) {
            const char *want = part ? "CONNECTIVITY" : "OFFSETS";
            if ((st = isosurf__ucur_word(&r->c, kw, sizeof kw, want, err)))
                return st;
            ISOSURF_RETURN_IF(!isosurf__text_ieq(kw, want), err, ISOSURF_ERR_FORMAT,
                              "%s: CELLS: expected %s, found '%s'", r->c.path, want, kw);
            if ((st = type_of(r, &t, err)) || (st = block(r, t, part ? b : a, &tmp, want, err)) ||
                (st = to_ints(r, tmp, part ? b : a, part ? d->connectivity : d->offsets, want,
                              err))) {
                isosurf__free(r->a, tmp);
                return st;
            }
            isosurf__free(r->a, tmp);
            tmp = NULL;
        }
        ISOSURF_RETURN_IF(d->offsets[a - 1] != (int64_t)b, err, ISOSURF_ERR_FORMAT,
                          "%s: OFFSETS end at %lld, but CONNECTIVITY has %zu ids", r->c.path,
                          (long long)d->offsets[a - 1], b);
        for (size_t c = 0; c + 1 < a; c++)
            ISOSURF_RETURN_IF(d->offsets[c + 1] < d->offsets[c], err, ISOSURF_ERR_FORMAT,
                              "%s: OFFSETS: cell %zu ends before it starts", r->c.path, c);
        return ISOSURF_OK;
    }
    /* before 5.0: n cells, each a count and its ids (b ints in all) */
    int64_t *all = isosurf__alloc(r->a, (b ? b : 1) * sizeof(int64_t));
    ISOSURF_RETURN_IF(!all, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->c.path);
    if (!(st = block(r, UG_I32, b, &tmp, "CELLS", err)))
        st = to_ints(r, tmp, b, all, "CELLS", err);
    isosurf__free(r->a, tmp);
    d->grid.cell_count = a;
    d->offsets = isosurf__alloc(r->a, (a + 1) * sizeof(int64_t));
    d->connectivity = isosurf__alloc(r->a, (b ? b : 1) * sizeof(int64_t));
    if (!st && (!d->offsets || !d->connectivity))
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->c.path);
    size_t at = 0, k = 0;
    for (size_t c = 0; !st && c < a; c++) {
        if (at >= b || all[at] < 0 || (uint64_t)all[at] > b - at - 1) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                               "%s: CELLS: cell %zu's node count runs past the %zu ints", r->c.path,
                               c, b);
            break;
        }
        d->offsets[c] = (int64_t)k;
        for (int64_t q = 0; q < all[at]; q++)
            d->connectivity[k++] = all[at + 1 + q];
        at += 1 + (size_t)all[at];
    }
    if (!st)
        d->offsets[a] = (int64_t)k;
    isosurf__free(r->a, all);
    return st;
}

/* One attribute array of `tuples` tuples of `comps` components. */
static isosurf_status attribute(vtk_reader *r, const char *name, size_t comps, ugrid_type t,
                                isosurf_error *err)
{
    int cell = r->section == 2;
    size_t tuples = cell ? r->cell_data : r->point_data;
    ISOSURF_RETURN_IF(!r->section, err, ISOSURF_ERR_FORMAT,
                      "%s: array '%s' before POINT_DATA or CELL_DATA", r->c.path, name);
    isosurf_unstructured_array *A = isosurf__ugrid_add_array(r->out, name, comps, tuples, cell);
    ISOSURF_RETURN_IF(!A, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for '%s'", r->c.path,
                      name);
    char what[160];
    snprintf(what, sizeof what, "array '%s'", name);
    return values(r, t, tuples * comps, A->data, what, err);
}

static isosurf_status section(vtk_reader *r, const char *kw, isosurf_error *err)
{
    isosurf_unstructured_data *d = r->out;
    char name[128];
    ugrid_type t;
    size_t n, m;
    isosurf_status st;
    if (isosurf__text_ieq(kw, "POINTS")) {
        if ((st = count_of(r, &n, "POINTS", err)) || (st = type_of(r, &t, err)))
            return st;
        d->grid.point_count = n;
        return block(r, t, 3 * n, &d->points, "POINTS", err);
    }
    if (isosurf__text_ieq(kw, "CELLS"))
        return read_cells(r, err);
    if (isosurf__text_ieq(kw, "CELL_TYPES")) {
        double *tmp;
        if ((st = count_of(r, &n, "CELL_TYPES", err)))
            return st;
        ISOSURF_RETURN_IF(n != d->grid.cell_count || !d->offsets, err, ISOSURF_ERR_FORMAT,
                          "%s: CELL_TYPES %zu, but CELLS has %zu cells", r->c.path, n,
                          d->grid.cell_count);
        d->cell_types = isosurf__alloc(r->a, n + 1);
        ISOSURF_RETURN_IF(!d->cell_types, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory",
                          r->c.path);
        if ((st = block(r, UG_I32, n, &tmp, "CELL_TYPES", err)) == ISOSURF_OK)
            for (size_t c = 0; c < n; c++) {
                if (!(tmp[c] >= 0 && tmp[c] <= 255)) {
                    st =
                        isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                      "%s: CELL_TYPES: cell %zu has type %g", r->c.path, c, tmp[c]);
                    break;
                }
                d->cell_types[c] = (uint8_t)tmp[c];
            }
        isosurf__free(r->a, tmp);
        return st;
    }
    if (isosurf__text_ieq(kw, "POINT_DATA") || isosurf__text_ieq(kw, "CELL_DATA")) {
        int cell = isosurf__text_ieq(kw, "CELL_DATA");
        if ((st = count_of(r, &n, kw, err)))
            return st;
        size_t want = cell ? d->grid.cell_count : d->grid.point_count;
        ISOSURF_RETURN_IF(n != want, err, ISOSURF_ERR_FORMAT, "%s: %s %zu, but the grid has %zu",
                          r->c.path, kw, n, want);
        *(cell ? &r->cell_data : &r->point_data) = n;
        r->section = cell ? 2 : 1;
        return ISOSURF_OK;
    }
    if (isosurf__text_ieq(kw, "SCALARS")) {
        if ((st = isosurf__ucur_word(&r->c, name, sizeof name, "the SCALARS name", err)) ||
            (st = type_of(r, &t, err)))
            return st;
        /* an optional component count, then LOOKUP_TABLE name */
        size_t comps = 1, save = r->c.pos;
        const char *tok;
        size_t len;
        int64_t v;
        if (isosurf__ucur_token(&r->c, &tok, &len) && isosurf__parse_int64(tok, len, &v)) {
            ISOSURF_RETURN_IF(v < 1 || v > 4, err, ISOSURF_ERR_FORMAT,
                              "%s: SCALARS '%s': %lld components", r->c.path, name, (long long)v);
            comps = (size_t)v;
            save = r->c.pos;
            if (!isosurf__ucur_token(&r->c, &tok, &len))
                return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: the file ends after SCALARS",
                                     r->c.path);
        }
        if (isosurf__token_is(tok, len, "LOOKUP_TABLE")) {
            char table[128];
            if ((st = isosurf__ucur_word(&r->c, table, sizeof table, "LOOKUP_TABLE", err)))
                return st;
        } else {
            r->c.pos = save;
        }
        return attribute(r, name, comps, t, err);
    }
    if (isosurf__text_ieq(kw, "VECTORS") || isosurf__text_ieq(kw, "NORMALS") ||
        isosurf__text_ieq(kw, "TENSORS")) {
        if ((st = isosurf__ucur_word(&r->c, name, sizeof name, kw, err)) ||
            (st = type_of(r, &t, err)))
            return st;
        return attribute(r, name, isosurf__text_ieq(kw, "TENSORS") ? 9 : 3, t, err);
    }
    if (isosurf__text_ieq(kw, "FIELD")) {
        if ((st = isosurf__ucur_word(&r->c, name, sizeof name, "the FIELD name", err)) ||
            (st = count_of(r, &n, "FIELD arrays", err)))
            return st;
        for (size_t k = 0; k < n; k++) {
            size_t tuples;
            if ((st = isosurf__ucur_word(&r->c, name, sizeof name, "a FIELD array", err)) ||
                (st = count_of(r, &m, "FIELD components", err)) ||
                (st = count_of(r, &tuples, "FIELD tuples", err)) || (st = type_of(r, &t, err)))
                return st;
            size_t want = r->section == 2 ? r->cell_data : r->point_data;
            if (!r->section || tuples != want || m < 1) { /* field data of the data set */
                double *skip;
                if ((st = block(r, t, tuples * m, &skip, "a FIELD array", err)) == ISOSURF_OK)
                    isosurf__free(r->a, skip);
                if (st)
                    return st;
                continue;
            }
            if ((st = attribute(r, name, m, t, err)))
                return st;
        }
        return ISOSURF_OK;
    }
    if (isosurf__text_ieq(kw, "METADATA")) { /* to the next empty line */
        isosurf__ucur_next_line(&r->c);
        while (r->c.pos < r->c.n) {
            const char *line = r->c.data + r->c.pos;
            isosurf__ucur_next_line(&r->c);
            size_t len = (size_t)(r->c.data + r->c.pos - line);
            if (len <= 2 && (len == 0 || line[0] == '\n' || line[0] == '\r'))
                break;
        }
        return ISOSURF_OK;
    }
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED, "%s: section '%s' is not supported",
                         r->c.path, kw);
}

isosurf_status isosurf__vtk_ugrid_read(const char *path, isosurf_unstructured_data *out,
                                       isosurf_error *err)
{
    vtk_reader r;
    memset(&r, 0, sizeof r);
    r.out = out;
    r.a = &out->allocator;
    isosurf_status st = isosurf__ucur_open(&r.c, path, r.a, err);
    if (st)
        return st;
    r.c.big_endian = 1;
    char line[256];
    size_t pos = 0;
    long n = isosurf__text_next_line(r.c.data, r.c.n, &pos, line, sizeof line);
    if (n < 0 || strncmp(line, "# vtk DataFile Version", 22) != 0)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: not a legacy VTK file", path);
    if (!st) {
        r.version = atof(line + 22);
        n = isosurf__text_next_line(r.c.data, r.c.n, &pos, line, sizeof line); /* title */
        n = n < 0 ? n : isosurf__text_next_line(r.c.data, r.c.n, &pos, line, sizeof line);
        char mode[32];
        isosurf__text_trim_copy(mode, sizeof mode, line, n < 0 ? 0 : (size_t)n);
        r.binary = isosurf__text_ieq(mode, "BINARY");
        if (n < 0 || (!r.binary && !isosurf__text_ieq(mode, "ASCII")))
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: line 3 is '%s', not ASCII or BINARY",
                               path, mode);
        r.c.pos = pos;
    }
    char kw[64];
    if (!st && !(st = isosurf__ucur_word(&r.c, kw, sizeof kw, "DATASET", err)) &&
        !(st = isosurf__ucur_word(&r.c, line, sizeof line, "the DATASET type", err)) &&
        (!isosurf__text_ieq(kw, "DATASET") || !isosurf__text_ieq(line, "UNSTRUCTURED_GRID")))
        st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                           "%s: DATASET %s: only UNSTRUCTURED_GRID is an unstructured grid", path,
                           line);
    while (!st) {
        const char *tok;
        size_t len;
        size_t at = r.c.pos;
        if (!isosurf__ucur_token(&r.c, &tok, &len))
            break;
        r.c.pos = at;
        if ((st = isosurf__ucur_word(&r.c, kw, sizeof kw, "a section", err)))
            break;
        st = section(&r, kw, err);
    }
    if (!st && (!out->points || !out->offsets || !out->cell_types))
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: the file lacks %s", path,
                           !out->points    ? "POINTS"
                           : !out->offsets ? "CELLS"
                                           : "CELL_TYPES");
    isosurf__free(r.a, (void *)r.c.data);
    return st;
}
