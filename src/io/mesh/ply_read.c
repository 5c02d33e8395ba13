/*
 * ply_read.c - PLY (Stanford polygon file format, Turk 1994) input, ASCII and
 * binary; the writer is ply_write.c.
 *
 * A text header ("ply", "format ascii|binary_little_endian|binary_big_endian
 * 1.0", "element NAME COUNT" each followed by its "property TYPE NAME" or
 * "property list COUNT_TYPE ITEM_TYPE NAME" lines, "end_header") and then the
 * elements' items in header order.
 *
 * Reading: the vertex element's x y z (any scalar type, any position; nx ny
 * nz when all three are present) and the face element's vertex_indices or
 * vertex_index list (any integer count and index type), polygons
 * fan-triangulated (0, i, i+1), and, for isosurf__ply_read_labeled, the face
 * element's scalar label_front and label_back (a label mesh's pairs, given
 * to every triangle of the face). Vertex colours (scalar red green blue and
 * optionally alpha, any type) become the mesh attribute "color" (3 or 4
 * components in [0, 1]: integer channels divided by 255, ushort by 65535). Every other property and element is walked
 * past: by size in binary files (lists by their counts), by tokens in ASCII.
 * Each element's count is checked against the bytes left before anything is
 * allocated for it, each list's length before it is read.
 */
#include "mesh_formats.h"

#include <stdarg.h>
#include <stdio.h>

/* ---- header -------------------------------------------------------------- */

typedef enum ply_type {
    PLY_NONE = 0, /* a scalar property's count type */
    PLY_I8,
    PLY_U8,
    PLY_I16,
    PLY_U16,
    PLY_I32,
    PLY_U32,
    PLY_F32,
    PLY_F64
} ply_type;

typedef enum ply_encoding { PLY_ASCII, PLY_LITTLE, PLY_BIG } ply_encoding;

/* What a property means to the reader. */
enum {
    ROLE_OTHER,
    ROLE_X,
    ROLE_Y,
    ROLE_Z,
    ROLE_NX,
    ROLE_NY,
    ROLE_NZ,
    ROLE_INDICES,
    ROLE_LABEL_FRONT,
    ROLE_LABEL_BACK,
    ROLE_RED, /* vertex colours: red green blue [alpha] */
    ROLE_GREEN,
    ROLE_BLUE,
    ROLE_ALPHA,
    ROLE_COUNT
};
enum { KIND_OTHER, KIND_VERTEX, KIND_FACE };

typedef struct ply_property {
    ply_type type;       /* scalar type, or a list's item type */
    ply_type count_type; /* PLY_NONE for a scalar */
    int role;
} ply_property;

typedef struct ply_element {
    char name[48];
    size_t count;
    size_t first_prop, prop_count; /* into the property array */
    int kind;
} ply_element;

typedef struct ply_reader {
    const char *name;
    const unsigned char *data;
    size_t size;
    size_t pos; /* into data: header line, then body */
    size_t line;
    ply_encoding encoding;
    bool has_format;
    int space; /* the header's SPACE= comment (isosurf_space) */
    isosurf_error *err;
    const isosurf_allocator *allocator;
    isosurf_growbuf elements, properties;
    size_t vertex_elem, face_elem; /* SIZE_MAX when absent */
    bool with_normals;
    float *positions, *normals;
    isosurf_growbuf indices;
    unsigned color_components; /* 3 (red green blue) or 4 (and alpha); 0: none */
    double color_scale[4];     /* to [0, 1]: 1/255 for uchar channels, ... */
    float *colors;
    bool with_labels;       /* asked for, and both label properties present */
    isosurf_growbuf labels;        /* int32 pairs, one per triangle */
} ply_reader;

static const struct {
    const char *name;
    ply_type type;
} type_names[] = {
    {"char", PLY_I8},   {"int8", PLY_I8},     {"uchar", PLY_U8},   {"uint8", PLY_U8},
    {"short", PLY_I16}, {"int16", PLY_I16},   {"ushort", PLY_U16}, {"uint16", PLY_U16},
    {"int", PLY_I32},   {"int32", PLY_I32},   {"uint", PLY_U32},   {"uint32", PLY_U32},
    {"float", PLY_F32}, {"float32", PLY_F32}, {"double", PLY_F64}, {"float64", PLY_F64},
};

static size_t type_size(ply_type t)
{
    static const size_t sizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[t];
}

static const char *type_name(ply_type t)
{
    static const char *names[] = {"?",   "char", "uchar", "short", "ushort",
                                  "int", "uint", "float", "double"};
    return names[t];
}

/* A colour channel of type t to [0, 1]: integers by their largest value
 * (uchar 255, ushort 65535, other integers as uchar), floats as they are. */
static double color_scale(ply_type t)
{
    return t == PLY_F32 || t == PLY_F64 ? 1.0 : t == PLY_U16 ? 1.0 / 65535 : 1.0 / 255;
}

static bool type_is_integer(ply_type t)
{
    return t >= PLY_I8 && t <= PLY_U32;
}

static isosurf_status header_fail(const ply_reader *r, isosurf_status status, const char *fmt, ...)
    ISOSURF_PRINTF(3, 4);

static isosurf_status header_fail(const ply_reader *r, isosurf_status status, const char *fmt, ...)
{
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return isosurf__fail(r->err, status, "%s: PLY header line %zu: %s", r->name, r->line, what);
}

static isosurf_status parse_type(const ply_reader *r, const char *tok, size_t len, ply_type *out)
{
    char q[48];
    for (size_t i = 0; i < sizeof type_names / sizeof type_names[0]; i++)
        if (isosurf__token_is(tok, len, type_names[i].name)) {
            *out = type_names[i].type;
            return ISOSURF_OK;
        }
    if (isosurf__token_is(tok, len, "int64") || isosurf__token_is(tok, len, "uint64"))
        return header_fail(r, ISOSURF_ERR_UNSUPPORTED, "property type %s is not supported",
                           isosurf__token_quote(tok, len, q));
    return header_fail(r, ISOSURF_ERR_FORMAT, "unknown property type '%s'",
                       isosurf__token_quote(tok, len, q));
}

static ply_element *element_at(const ply_reader *r, size_t i)
{
    return (ply_element *)r->elements.data + i;
}

static ply_property *property_at(const ply_reader *r, size_t i)
{
    return (ply_property *)r->properties.data + i;
}

static size_t element_count(const ply_reader *r)
{
    return r->elements.len / sizeof(ply_element);
}

/* "format ENCODING VERSION" */
static isosurf_status parse_format(ply_reader *r, const char *line, size_t end, size_t *pos)
{
    const char *enc, *ver;
    size_t elen, vlen;
    char q[48];
    if (!isosurf__next_token(line, end, pos, &enc, &elen) ||
        !isosurf__next_token(line, end, pos, &ver, &vlen))
        return header_fail(r, ISOSURF_ERR_FORMAT, "format line needs an encoding and a version");
    if (isosurf__token_is(enc, elen, "ascii"))
        r->encoding = PLY_ASCII;
    else if (isosurf__token_is(enc, elen, "binary_little_endian"))
        r->encoding = PLY_LITTLE;
    else if (isosurf__token_is(enc, elen, "binary_big_endian"))
        r->encoding = PLY_BIG;
    else
        return header_fail(r, ISOSURF_ERR_UNSUPPORTED, "unknown PLY format '%s'",
                           isosurf__token_quote(enc, elen, q));
    if (!isosurf__token_is(ver, vlen, "1.0") && !isosurf__token_is(ver, vlen, "1"))
        return header_fail(r, ISOSURF_ERR_UNSUPPORTED, "PLY version %s is not supported",
                           isosurf__token_quote(ver, vlen, q));
    r->has_format = true;
    return ISOSURF_OK;
}

/* "element NAME COUNT" */
static isosurf_status parse_element(ply_reader *r, const char *line, size_t end, size_t *pos)
{
    const char *name, *count;
    size_t nlen, clen;
    int64_t n;
    char q[48];
    if (!isosurf__next_token(line, end, pos, &name, &nlen) ||
        !isosurf__next_token(line, end, pos, &count, &clen))
        return header_fail(r, ISOSURF_ERR_FORMAT, "element line needs a name and a count");
    if (!isosurf__parse_int64(count, clen, &n) || n < 0)
        return header_fail(r, ISOSURF_ERR_FORMAT, "element count '%s' is not a count",
                           isosurf__token_quote(count, clen, q));
    if ((uint64_t)n > SIZE_MAX)
        return header_fail(r, ISOSURF_ERR_TOO_LARGE, "element count %lld is too large",
                           (long long)n);
    ply_element e;
    memset(&e, 0, sizeof e);
    snprintf(e.name, sizeof e.name, "%s", isosurf__token_quote(name, nlen, q));
    e.count = (size_t)n;
    e.first_prop = r->properties.len / sizeof(ply_property);
    e.kind = isosurf__token_is(name, nlen, "vertex") ? KIND_VERTEX
             : isosurf__token_is(name, nlen, "face") ? KIND_FACE
                                                    : KIND_OTHER;
    size_t index = element_count(r);
    size_t *slot = e.kind == KIND_VERTEX ? &r->vertex_elem
                   : e.kind == KIND_FACE ? &r->face_elem
                                         : NULL;
    if (slot && *slot != SIZE_MAX)
        return header_fail(r, ISOSURF_ERR_FORMAT, "a second %s element", e.name);
    if (slot)
        *slot = index;
    if (!isosurf__growbuf_push(&r->elements, &e, sizeof e))
        return header_fail(r, ISOSURF_ERR_NO_MEMORY, "out of memory");
    return ISOSURF_OK;
}

static int property_role(int kind, const char *name, size_t len)
{
    static const char *vertex_names[] = {"x", "y", "z", "nx", "ny", "nz"};
    static const char *color_names[] = {"red", "green", "blue", "alpha"};
    if (kind == KIND_VERTEX)
        for (int i = 0; i < 6; i++)
            if (isosurf__token_is(name, len, vertex_names[i]))
                return ROLE_X + i;
    if (kind == KIND_VERTEX)
        for (int i = 0; i < 4; i++)
            if (isosurf__token_is(name, len, color_names[i]))
                return ROLE_RED + i;
    if (kind == KIND_FACE && (isosurf__token_is(name, len, "vertex_indices") ||
                              isosurf__token_is(name, len, "vertex_index")))
        return ROLE_INDICES;
    if (kind == KIND_FACE && isosurf__token_is(name, len, "label_front"))
        return ROLE_LABEL_FRONT;
    if (kind == KIND_FACE && isosurf__token_is(name, len, "label_back"))
        return ROLE_LABEL_BACK;
    return ROLE_OTHER;
}

/* "property TYPE NAME" or "property list COUNT_TYPE ITEM_TYPE NAME" */
static isosurf_status parse_property(ply_reader *r, const char *line, size_t end, size_t *pos)
{
    ISOSURF_RETURN_IF(element_count(r) == 0, r->err, ISOSURF_ERR_FORMAT,
                      "%s: PLY header line %zu: property before any element", r->name, r->line);
    ply_element *e = element_at(r, element_count(r) - 1);
    ply_property p = {PLY_NONE, PLY_NONE, ROLE_OTHER};
    const char *tok, *name;
    size_t len, nlen;
    isosurf_status st = ISOSURF_OK;
    if (!isosurf__next_token(line, end, pos, &tok, &len))
        return header_fail(r, ISOSURF_ERR_FORMAT, "property line needs a type and a name");
    if (isosurf__token_is(tok, len, "list")) {
        if (!isosurf__next_token(line, end, pos, &tok, &len))
            return header_fail(r, ISOSURF_ERR_FORMAT, "list property needs a count type");
        st = parse_type(r, tok, len, &p.count_type);
        if (st == ISOSURF_OK && !type_is_integer(p.count_type))
            return header_fail(r, ISOSURF_ERR_FORMAT, "list count type %s is not an integer",
                               type_name(p.count_type));
        if (st == ISOSURF_OK && !isosurf__next_token(line, end, pos, &tok, &len))
            return header_fail(r, ISOSURF_ERR_FORMAT, "list property needs an item type");
    }
    if (st == ISOSURF_OK)
        st = parse_type(r, tok, len, &p.type);
    if (st != ISOSURF_OK)
        return st;
    if (!isosurf__next_token(line, end, pos, &name, &nlen))
        return header_fail(r, ISOSURF_ERR_FORMAT, "property line needs a name");
    char q[48];
    isosurf__token_quote(name, nlen, q);
    p.role = property_role(e->kind, name, nlen);
    if (p.role == ROLE_INDICES && (p.count_type == PLY_NONE || !type_is_integer(p.type)))
        return header_fail(r, ISOSURF_ERR_FORMAT, "face property %s must be a list of integers", q);
    if ((p.role == ROLE_LABEL_FRONT || p.role == ROLE_LABEL_BACK) &&
        (p.count_type != PLY_NONE || !type_is_integer(p.type)))
        p.role = ROLE_OTHER; /* not a label mesh's: walked past like any other */
    if (p.role >= ROLE_RED && p.count_type != PLY_NONE)
        p.role = ROLE_OTHER; /* a list is no colour channel */
    if (p.role != ROLE_OTHER && p.role != ROLE_INDICES && p.count_type != PLY_NONE)
        return header_fail(r, ISOSURF_ERR_FORMAT, "vertex property %s is a list", q);
    for (size_t i = 0; p.role != ROLE_OTHER && i < e->prop_count; i++)
        if (property_at(r, e->first_prop + i)->role == p.role)
            return header_fail(r, ISOSURF_ERR_FORMAT, "%s property %s appears twice", e->name, q);
    if (!isosurf__growbuf_push(&r->properties, &p, sizeof p))
        return header_fail(r, ISOSURF_ERR_NO_MEMORY, "out of memory");
    e->prop_count++; /* e lives in the element array, which did not move */
    return ISOSURF_OK;
}

/* One header line [start, end). Sets *done on "end_header". */
static isosurf_status parse_header_line(ply_reader *r, size_t start, size_t end, bool *done)
{
    const char *line = (const char *)r->data;
    size_t pos = start;
    const char *kw;
    size_t len;
    char q[48];
    if (!isosurf__next_token(line, end, &pos, &kw, &len))
        return ISOSURF_OK; /* blank line */
    if (isosurf__token_is(kw, len, "comment") || isosurf__token_is(kw, len, "obj_info")) {
        if (!r->space) /* "comment SPACE=RAS", as Slicer and ply_write.c write it */
            r->space = isosurf__mesh_space_scan(line + pos, end - pos);
        return ISOSURF_OK;
    }
    if (isosurf__token_is(kw, len, "format"))
        return parse_format(r, line, end, &pos);
    if (isosurf__token_is(kw, len, "element"))
        return parse_element(r, line, end, &pos);
    if (isosurf__token_is(kw, len, "property"))
        return parse_property(r, line, end, &pos);
    if (isosurf__token_is(kw, len, "end_header")) {
        *done = true;
        return ISOSURF_OK;
    }
    return header_fail(r, ISOSURF_ERR_FORMAT, "unknown header keyword '%s'",
                       isosurf__token_quote(kw, len, q));
}

static isosurf_status parse_header(ply_reader *r)
{
    const char *text = (const char *)r->data;
    bool done = false;
    for (r->line = 1; !done; r->line++) {
        const char *nl = memchr(text + r->pos, '\n', r->size - r->pos);
        ISOSURF_RETURN_IF(!nl, r->err, ISOSURF_ERR_FORMAT, "%s: PLY header has no end_header line",
                          r->name);
        size_t end = (size_t)(nl - text), pos = r->pos;
        if (r->line == 1) {
            const char *tok;
            size_t len;
            ISOSURF_RETURN_IF(!isosurf__next_token(text, end, &pos, &tok, &len) ||
                                  !isosurf__token_is(tok, len, "ply") ||
                                  isosurf__next_token(text, end, &pos, &tok, &len),
                              r->err, ISOSURF_ERR_FORMAT,
                              "%s: not a PLY file (the first line is not 'ply')", r->name);
        } else {
            isosurf_status st = parse_header_line(r, r->pos, end, &done);
            if (st != ISOSURF_OK)
                return st;
        }
        r->pos = end + 1;
    }
    ISOSURF_RETURN_IF(!r->has_format, r->err, ISOSURF_ERR_FORMAT,
                      "%s: PLY header has no format line", r->name);
    return ISOSURF_OK;
}

/* The roles the reader needs: x y z in the vertex element, a list of
 * indices in the face element (when there is one). */
static isosurf_status check_roles(ply_reader *r)
{
    ISOSURF_RETURN_IF(r->vertex_elem == SIZE_MAX, r->err, ISOSURF_ERR_FORMAT,
                      "%s: PLY header has no vertex element", r->name);
    bool seen[ROLE_COUNT] = {false};
    for (size_t e = 0; e < element_count(r); e++) {
        const ply_element *el = element_at(r, e);
        for (size_t i = 0; i < el->prop_count; i++)
            seen[property_at(r, el->first_prop + i)->role] = true;
    }
    ISOSURF_RETURN_IF(!seen[ROLE_X] || !seen[ROLE_Y] || !seen[ROLE_Z], r->err, ISOSURF_ERR_FORMAT,
                      "%s: the vertex element lacks an x, y or z property", r->name);
    ISOSURF_RETURN_IF(r->face_elem != SIZE_MAX && !seen[ROLE_INDICES], r->err, ISOSURF_ERR_FORMAT,
                      "%s: the face element has no vertex_indices list", r->name);
    r->with_normals = seen[ROLE_NX] && seen[ROLE_NY] && seen[ROLE_NZ];
    if (seen[ROLE_RED] && seen[ROLE_GREEN] && seen[ROLE_BLUE])
        r->color_components = seen[ROLE_ALPHA] ? 4 : 3;
    return ISOSURF_OK;
}

/* The fewest bytes one item of an element can take: binary, the scalars and
 * list counts; ASCII, one character per value. */
static size_t min_item_bytes(const ply_reader *r, const ply_element *e)
{
    size_t bytes = 0;
    for (size_t i = 0; i < e->prop_count; i++) {
        const ply_property *p = property_at(r, e->first_prop + i);
        if (r->encoding == PLY_ASCII)
            bytes += 1;
        else
            bytes += type_size(p->count_type != PLY_NONE ? p->count_type : p->type);
    }
    return bytes;
}

/* Every element's declared count against the bytes after the header, before
 * any allocation. */
static isosurf_status check_counts(const ply_reader *r)
{
    size_t left = r->size - r->pos;
    for (size_t e = 0; e < element_count(r); e++) {
        const ply_element *el = element_at(r, e);
        size_t min = min_item_bytes(r, el), need;
        if (min == 0)
            continue;
        ISOSURF_RETURN_IF(!isosurf_mul_size(el->count, min, &need) || need > left, r->err,
                          ISOSURF_ERR_FORMAT,
                          "%s: element %s declares %zu items but the %zu bytes left after the "
                          "header hold at most %zu",
                          r->name, el->name, el->count, r->size - r->pos, left / min);
        left -= need;
    }
    return ISOSURF_OK;
}

/* ---- values -------------------------------------------------------------- */

/* Where a value is read, for messages. */
typedef struct ply_where {
    const ply_element *element;
    size_t item;
} ply_where;

static isosurf_status body_fail(const ply_reader *r, const ply_where *w, const char *fmt, ...)
    ISOSURF_PRINTF(3, 4);

static isosurf_status body_fail(const ply_reader *r, const ply_where *w, const char *fmt, ...)
{
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return isosurf__fail(r->err, ISOSURF_ERR_FORMAT, "%s: %s %zu: %s", r->name, w->element->name,
                        w->item, what);
}

static double decode_binary(const unsigned char *p, ply_type t, bool big)
{
    size_t n = type_size(t);
    uint64_t u = 0;
    for (size_t i = 0; i < n; i++)
        u |= (uint64_t)p[big ? n - 1 - i : i] << (8 * i);
    switch (t) {
    case PLY_I8:
        return (double)(int8_t)(uint8_t)u;
    case PLY_U8:
        return (double)(uint8_t)u;
    case PLY_I16:
        return (double)(int16_t)(uint16_t)u;
    case PLY_U16:
        return (double)(uint16_t)u;
    case PLY_I32:
        return (double)(int32_t)(uint32_t)u;
    case PLY_U32:
        return (double)(uint32_t)u;
    case PLY_F32: {
        uint32_t w = (uint32_t)u;
        float f;
        memcpy(&f, &w, sizeof f);
        return (double)f;
    }
    default: {
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    }
}

static bool integer_in_range(int64_t v, ply_type t)
{
    static const int64_t lo[] = {0, INT8_MIN, 0, INT16_MIN, 0, INT32_MIN, 0};
    static const int64_t hi[] = {0,          INT8_MAX,  UINT8_MAX, INT16_MAX,
                                 UINT16_MAX, INT32_MAX, UINT32_MAX};
    return v >= lo[t] && v <= hi[t];
}

static isosurf_status read_ascii_value(ply_reader *r, const ply_where *w, ply_type t, double *out)
{
    const char *tok;
    size_t len;
    char q[48];
    if (!isosurf__next_token((const char *)r->data, r->size, &r->pos, &tok, &len))
        return body_fail(r, w, "unexpected end of the file");
    bool ok;
    if (t == PLY_F32) {
        float f = 0.0f;
        ok = isosurf__parse_float(tok, len, &f);
        *out = f;
    } else if (t == PLY_F64) {
        ok = isosurf__parse_double(tok, len, out);
    } else {
        int64_t v = 0;
        ok = isosurf__parse_int64(tok, len, &v) && integer_in_range(v, t);
        *out = (double)v;
    }
    if (!ok)
        return body_fail(r, w, "'%s' is not a valid %s", isosurf__token_quote(tok, len, q),
                         type_name(t));
    return ISOSURF_OK;
}

static isosurf_status read_value(ply_reader *r, const ply_where *w, ply_type t, double *out)
{
    if (r->encoding == PLY_ASCII)
        return read_ascii_value(r, w, t, out);
    size_t n = type_size(t);
    if (r->size - r->pos < n)
        return body_fail(r, w, "unexpected end of the file");
    *out = decode_binary(r->data + r->pos, t, r->encoding == PLY_BIG);
    r->pos += n;
    return ISOSURF_OK;
}

/* A list's length, checked against the bytes left so that reading its
 * items cannot run past the end or loop for long. */
static isosurf_status read_list_count(ply_reader *r, const ply_where *w, const ply_property *p,
                                      size_t *count)
{
    double c;
    isosurf_status st = read_value(r, w, p->count_type, &c);
    if (st != ISOSURF_OK)
        return st;
    if (c < 0)
        return body_fail(r, w, "list length %.0f is negative", c);
    size_t n = (size_t)c, need;
    size_t per = r->encoding == PLY_ASCII ? 1 : type_size(p->type);
    if (!isosurf_mul_size(n, per, &need) || need > r->size - r->pos)
        return body_fail(r, w, "list of %zu values but only %zu bytes remain", n, r->size - r->pos);
    *count = n;
    return ISOSURF_OK;
}

static isosurf_status skip_values(ply_reader *r, const ply_where *w, ply_type t, size_t n)
{
    if (r->encoding != PLY_ASCII) {
        size_t bytes;
        if (!isosurf_mul_size(n, type_size(t), &bytes) || bytes > r->size - r->pos)
            return body_fail(r, w, "unexpected end of the file");
        r->pos += bytes;
        return ISOSURF_OK;
    }
    for (size_t i = 0; i < n; i++) {
        double ignored;
        isosurf_status st = read_ascii_value(r, w, t, &ignored);
        if (st != ISOSURF_OK)
            return st;
    }
    return ISOSURF_OK;
}

/* ---- elements ------------------------------------------------------------ */

/* One polygon of the face element: indices checked against the vertex count
 * and fanned into triangles. */
static isosurf_status read_polygon(ply_reader *r, const ply_where *w, const ply_property *p)
{
    size_t n;
    isosurf_status st = read_list_count(r, w, p, &n);
    if (st != ISOSURF_OK)
        return st;
    if (n < 3)
        return body_fail(r, w, "polygon has %zu vertices, at least 3 needed", n);
    size_t nv = element_at(r, r->vertex_elem)->count;
    uint32_t first = 0, prev = 0;
    for (size_t i = 0; i < n; i++) {
        double v;
        if ((st = read_value(r, w, p->type, &v)) != ISOSURF_OK)
            return st;
        if (!(v >= 0 && v < (double)nv))
            return isosurf__fail(r->err, ISOSURF_ERR_FORMAT,
                                "%s: %s %zu has index %.0f but there are %zu vertices", r->name,
                                w->element->name, w->item, v, nv);
        uint32_t cur = (uint32_t)v;
        if (i == 0)
            first = cur;
        if (i >= 2) {
            uint32_t tri[3] = {first, prev, cur};
            if (!isosurf__growbuf_push(&r->indices, tri, sizeof tri))
                return isosurf__fail(r->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->name);
        }
        prev = cur;
    }
    return ISOSURF_OK;
}

/* One item of any element: the values with a role are stored, the rest
 * walked past. */
static isosurf_status read_item(ply_reader *r, const ply_where *w)
{
    const ply_element *e = w->element;
    double value[ROLE_COUNT] = {0};
    size_t triangles_before = r->indices.len / (3 * sizeof(uint32_t));
    for (size_t i = 0; i < e->prop_count; i++) {
        const ply_property *p = property_at(r, e->first_prop + i);
        isosurf_status st;
        size_t n;
        if (p->role == ROLE_INDICES)
            st = read_polygon(r, w, p);
        else if (p->count_type != PLY_NONE) {
            st = read_list_count(r, w, p, &n);
            if (st == ISOSURF_OK)
                st = skip_values(r, w, p->type, n);
        } else if (p->role != ROLE_OTHER)
            st = read_value(r, w, p->type, &value[p->role]);
        else
            st = skip_values(r, w, p->type, 1);
        if (st != ISOSURF_OK)
            return st;
    }
    if (e->kind == KIND_VERTEX) {
        for (int k = 0; k < 3; k++)
            r->positions[3 * w->item + k] = (float)value[ROLE_X + k];
        for (int k = 0; r->normals && k < 3; k++)
            r->normals[3 * w->item + k] = (float)value[ROLE_NX + k];
        for (unsigned k = 0; r->colors && k < r->color_components; k++)
            r->colors[r->color_components * w->item + k] =
                (float)(value[ROLE_RED + k] * r->color_scale[k]);
    }
    if (e->kind == KIND_FACE && r->with_labels) {
        int32_t pair[2];
        for (int k = 0; k < 2; k++) {
            double v = value[ROLE_LABEL_FRONT + k];
            if (!(v >= INT32_MIN && v <= INT32_MAX))
                return body_fail(r, w, "label %.0f does not fit in 32 bits", v);
            pair[k] = (int32_t)v;
        }
        for (size_t t = triangles_before; t < r->indices.len / (3 * sizeof(uint32_t)); t++)
            if (!isosurf__growbuf_push(&r->labels, pair, sizeof pair))
                return isosurf__fail(r->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->name);
    }
    return ISOSURF_OK;
}

static isosurf_status read_body(ply_reader *r)
{
    for (size_t e = 0; e < element_count(r); e++) {
        ply_where w = {element_at(r, e), 0};
        if (w.element->prop_count == 0)
            continue; /* items without properties take no bytes */
        for (w.item = 0; w.item < w.element->count; w.item++) {
            isosurf_status st = read_item(r, &w);
            if (st != ISOSURF_OK)
                return st;
        }
    }
    return ISOSURF_OK;
}

static isosurf_status alloc_vertices(ply_reader *r)
{
    size_t nv = element_at(r, r->vertex_elem)->count, bytes;
    ISOSURF_RETURN_IF(nv > UINT32_MAX || !isosurf_mul_size(nv, 3 * sizeof(float), &bytes), r->err,
                      ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu vertices exceed the 2^32-1 that 32-bit indices address", r->name,
                      nv);
    r->positions = isosurf__alloc(r->allocator, bytes);
    if (r->positions && r->with_normals)
        r->normals = isosurf__alloc(r->allocator, bytes);
    if (r->positions && r->color_components)
        r->colors = isosurf__alloc(r->allocator, (nv ? nv : 1) * r->color_components * sizeof(float));
    ISOSURF_RETURN_IF(!r->positions || (r->with_normals && !r->normals) ||
                          (r->color_components && !r->colors),
                      r->err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu vertices", r->name,
                      nv);
    const ply_element *ve = element_at(r, r->vertex_elem);
    for (size_t i = 0; r->color_components && i < ve->prop_count; i++) {
        const ply_property *p = property_at(r, ve->first_prop + i);
        if (p->role >= ROLE_RED)
            r->color_scale[p->role - ROLE_RED] = color_scale(p->type);
    }
    /* Room for one triangle per face, the common case, so the index buffer
     * is not copied as it grows. A face takes at least 4 bytes in any
     * encoding, which bounds the reservation by the file size. */
    if (r->face_elem != SIZE_MAX) {
        size_t faces = element_at(r, r->face_elem)->count, cap = (r->size - r->pos) / 4;
        ISOSURF_RETURN_IF(!isosurf__growbuf_reserve(&r->indices, (faces < cap ? faces : cap) * 3 *
                                                                    sizeof(uint32_t)),
                          r->err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu faces", r->name,
                          faces);
    }
    return ISOSURF_OK;
}

/* The vertex colours as the mesh attribute "color" (isosurf.h). */
static isosurf_status attach_colors(ply_reader *r, isosurf_mesh *out)
{
    if (!r->color_components)
        return ISOSURF_OK;
    out->attributes = isosurf__alloc(r->allocator, sizeof *out->attributes);
    ISOSURF_RETURN_IF(!out->attributes, r->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory",
                      r->name);
    memset(out->attributes, 0, sizeof *out->attributes);
    memcpy(out->attributes->name, "color", 6);
    out->attributes->components = r->color_components;
    out->attributes->values = r->colors;
    out->attribute_count = 1;
    r->colors = NULL;
    return ISOSURF_OK;
}

static isosurf_status build_mesh(ply_reader *r, isosurf_mesh *out)
{
    size_t triangles = r->indices.len / (3 * sizeof(uint32_t));
    out->indices = isosurf__growbuf_take(&r->indices);
    ISOSURF_RETURN_IF(!out->indices, r->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->name);
    out->allocator = *r->allocator;
    out->positions = r->positions;
    out->normals = r->normals;
    r->positions = r->normals = NULL;
    out->vertex_count = element_at(r, r->vertex_elem)->count;
    out->triangle_count = triangles;
    out->space = (isosurf_space)r->space;
    isosurf_status st = attach_colors(r, out);
    if (st != ISOSURF_OK)
        isosurf_mesh_free(out);
    return st;
}

/* Whether the face element has both label properties. */
static bool has_labels(const ply_reader *r)
{
    if (r->face_elem == SIZE_MAX)
        return false;
    const ply_element *e = element_at(r, r->face_elem);
    int seen = 0;
    for (size_t i = 0; i < e->prop_count; i++) {
        int role = property_at(r, e->first_prop + i)->role;
        seen |= (role == ROLE_LABEL_FRONT) | (role == ROLE_LABEL_BACK) << 1;
    }
    return seen == 3;
}

isosurf_status isosurf__ply_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err)
{
    return isosurf__ply_read_labeled(name, data, size, allocator, out, NULL, err);
}

isosurf_status isosurf__ply_read_labeled(const char *name, const unsigned char *data, size_t size,
                                        const isosurf_allocator *allocator, isosurf_mesh *out,
                                        int32_t **labels, isosurf_error *err)
{
    ply_reader r;
    memset(&r, 0, sizeof r);
    r.name = name;
    r.data = data;
    r.size = size;
    r.err = err;
    r.allocator = allocator;
    r.vertex_elem = r.face_elem = SIZE_MAX;
    isosurf_growbuf_init(&r.elements, allocator);
    isosurf_growbuf_init(&r.properties, allocator);
    isosurf_growbuf_init(&r.indices, allocator);
    isosurf_growbuf_init(&r.labels, allocator);
    if (labels)
        *labels = NULL;
    isosurf_status st = parse_header(&r);
    if (st == ISOSURF_OK)
        st = check_roles(&r);
    r.with_labels = labels && st == ISOSURF_OK && has_labels(&r);
    if (st == ISOSURF_OK)
        st = check_counts(&r);
    if (st == ISOSURF_OK)
        st = alloc_vertices(&r);
    if (st == ISOSURF_OK)
        st = read_body(&r);
    if (st == ISOSURF_OK)
        st = build_mesh(&r, out);
    if (st == ISOSURF_OK && r.with_labels) {
        *labels = isosurf__growbuf_take(&r.labels);
        if (!*labels) {
            isosurf_mesh_free(out);
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", name);
        }
    }
    isosurf__growbuf_free(&r.labels);
    isosurf__free(allocator, r.positions);
    isosurf__free(allocator, r.normals);
    isosurf__free(allocator, r.colors);
    isosurf__growbuf_free(&r.elements);
    isosurf__growbuf_free(&r.properties);
    isosurf__growbuf_free(&r.indices);
    return st;
}

int isosurf__ply_sniff(const unsigned char *data, size_t size)
{
    return size >= 4 && memcmp(data, "ply", 3) == 0 && (data[3] == '\n' || data[3] == '\r');
}
