/*
 * stl.c - STL (stereolithography) triangle soups, binary and ASCII.
 *
 * Binary: an 80-byte header, a little-endian uint32 triangle count, then per
 * triangle 50 bytes: facet normal, three vertices (12 little-endian floats)
 * and a uint16 attribute. ASCII: "solid name", then per triangle
 * "facet normal nx ny nz / outer loop / vertex x y z (x3) / endloop /
 * endfacet", then "endsolid name".
 *
 * Writing: facet normals are computed from the triangle (unit, or zero for a
 * degenerate one); the mesh's vertex normals are not stored. Reading: a file
 * is binary when its size is exactly 84 + 50 * count (even if its header
 * starts with "solid", as many exporters write), else ASCII when it starts
 * with "solid". The soup is welded by exact position (src/core/exact_weld.c);
 * stored facet normals are ignored and the mesh has no normals.
 */
#include "mesh_formats.h"
#include "exact_weld.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#define STL_HEADER 84
#define STL_RECORD 50

/* ---- writing --------------------------------------------------------------- */

static void facet_normal(const isosurf_mesh *mesh, size_t t, float n[3])
{
    const uint32_t *tri = mesh->indices + 3 * t;
    const float *a = mesh->positions + 3 * (size_t)tri[0];
    const float *b = mesh->positions + 3 * (size_t)tri[1];
    const float *c = mesh->positions + 3 * (size_t)tri[2];
    double u[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
    double v[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
    double x = u[1] * v[2] - u[2] * v[1];
    double y = u[2] * v[0] - u[0] * v[2];
    double z = u[0] * v[1] - u[1] * v[0];
    double len = sqrt(x * x + y * y + z * z);
    if (!(len > 0.0) || !isfinite(len)) {
        n[0] = n[1] = n[2] = 0.0f;
        return;
    }
    n[0] = (float)(x / len);
    n[1] = (float)(y / len);
    n[2] = (float)(z / len);
}

static isosurf_status write_binary(isosurf_out *o, const isosurf_mesh *mesh)
{
    unsigned char *h = isosurf__out_reserve(o, STL_HEADER);
    if (!h)
        return ISOSURF_ERR_IO;
    const char *space = isosurf_mesh_space_tag(mesh);
    memset(h, 0, 80);
    snprintf((char *)h, 80, "isosurf binary STL%s%s", space ? " SPACE=" : "", space ? space : "");
    isosurf_put_u32le(h + 80, (uint32_t)mesh->triangle_count);

    for (size_t t = 0; t < mesh->triangle_count; t++) {
        unsigned char *r = isosurf__out_reserve(o, STL_RECORD);
        if (!r)
            return ISOSURF_ERR_IO;
        float n[3];
        facet_normal(mesh, t, n);
        for (int k = 0; k < 3; k++)
            isosurf_put_f32le(r + 4 * k, n[k]);
        for (int c = 0; c < 3; c++) {
            const float *p = mesh->positions + 3 * (size_t)mesh->indices[3 * t + c];
            for (int k = 0; k < 3; k++)
                isosurf_put_f32le(r + 12 + 12 * c + 4 * k, p[k]);
        }
        isosurf_put_u16le(r + 48, 0);
    }
    return ISOSURF_OK;
}

static isosurf_status write_ascii(isosurf_out *o, const isosurf_mesh *mesh)
{
    const char *space = isosurf_mesh_space_tag(mesh);
    char name[32];
    snprintf(name, sizeof name, "isosurf%s%s", space ? " SPACE=" : "", space ? space : "");
    isosurf_status st = isosurf__out_printf(o, "solid %s\n", name);
    for (size_t t = 0; t < mesh->triangle_count && st == ISOSURF_OK; t++) {
        float n[3];
        facet_normal(mesh, t, n);
        st = isosurf__out_printf(o, "  facet normal %.9g %.9g %.9g\n    outer loop\n", n[0], n[1],
                                n[2]);
        for (int c = 0; c < 3 && st == ISOSURF_OK; c++) {
            const float *p = mesh->positions + 3 * (size_t)mesh->indices[3 * t + c];
            st = isosurf__out_printf(o, "      vertex %.9g %.9g %.9g\n", p[0], p[1], p[2]);
        }
        if (st == ISOSURF_OK)
            st = isosurf__out_printf(o, "    endloop\n  endfacet\n");
    }
    return st != ISOSURF_OK ? st : isosurf__out_printf(o, "endsolid %s\n", name);
}

isosurf_status isosurf__stl_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                 int ascii)
{
    (void)path;
    return ascii ? write_ascii(o, mesh) : write_binary(o, mesh);
}

/* ---- reading: detection ----------------------------------------------------- */

static bool binary_size_matches(const unsigned char *data, size_t size)
{
    if (size < STL_HEADER)
        return false;
    uint64_t count = isosurf_get_u32le(data + 80);
    return (uint64_t)STL_HEADER + STL_RECORD * count == (uint64_t)size;
}

static bool starts_with_solid(const unsigned char *data, size_t size)
{
    size_t pos = 0;
    const char *tok;
    size_t len;
    if (!isosurf__next_token((const char *)data, size, &pos, &tok, &len))
        return false;
    return isosurf__token_is(tok, len, "solid");
}

int isosurf__stl_sniff(const unsigned char *data, size_t size)
{
    return binary_size_matches(data, size) || starts_with_solid(data, size);
}

/* ---- reading: soup to mesh ---------------------------------------------------- */

/* Welds `soup` (9 floats per triangle) into `out`: the distinct corners in
 * order of first appearance, each with the bits of its first occurrence. */
static isosurf_status weld_into_mesh(const char *name, const float *soup, size_t triangles,
                                     const isosurf_allocator *allocator, isosurf_mesh *out,
                                     isosurf_error *err)
{
    size_t corners = 3 * triangles, unique;
    out->allocator = *allocator;
    out->indices = isosurf__alloc(allocator, corners * sizeof(uint32_t));
    ISOSURF_RETURN_IF(!out->indices, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: cannot allocate %zu triangles", name, triangles);
    isosurf_status st = isosurf__weld_exact(soup, corners, 0, allocator, out->indices, &unique);
    if (st == ISOSURF_ERR_TOO_LARGE)
        st = isosurf__fail(err, st,
                          "%s: %zu triangle corners are too many to weld with 32-bit indices",
                          name, corners);
    else if (st != ISOSURF_OK && unique == 0)
        st = isosurf__fail(err, st, "%s: cannot allocate a weld table", name);
    else if (st != ISOSURF_OK)
        st = isosurf__fail(err, st, "%s: cannot grow the weld table to %zu vertices", name, unique);
    if (st == ISOSURF_OK) {
        out->positions = isosurf__alloc(allocator, unique * 3 * sizeof(float));
        if (!out->positions)
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu vertices", name,
                              unique);
    }
    if (st != ISOSURF_OK) {
        isosurf_mesh_free(out);
        return st;
    }
    /* indices[c] holds the first corner equal to c (<= c, so already
     * renumbered): first occurrences take the next vertex number. */
    uint32_t next = 0;
    for (size_t c = 0; c < corners; c++) {
        if (out->indices[c] == c) {
            memcpy(out->positions + 3 * (size_t)next, soup + 3 * c, 3 * sizeof(float));
            out->indices[c] = next++;
        } else {
            out->indices[c] = out->indices[out->indices[c]];
        }
    }
    out->vertex_count = unique;
    out->triangle_count = triangles;
    return ISOSURF_OK;
}

/* ---- reading: binary ------------------------------------------------------------ */

static isosurf_status read_binary(const char *name, const unsigned char *data, size_t size,
                                  const isosurf_allocator *allocator, isosurf_mesh *out,
                                  isosurf_error *err)
{
    size_t triangles = isosurf_get_u32le(data + 80);
    /* The size check bounds the count by the file size, so none of these
     * products overflow. */
    ISOSURF_ASSERT(STL_HEADER + STL_RECORD * (uint64_t)triangles == size);
    float *soup = isosurf__alloc(allocator, triangles * 9 * sizeof(float));
    ISOSURF_RETURN_IF(!soup, err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu triangles", name,
                      triangles);
    for (size_t t = 0; t < triangles; t++) {
        const unsigned char *r = data + STL_HEADER + STL_RECORD * t + 12;
        for (int k = 0; k < 9; k++)
            soup[9 * t + k] = isosurf_get_f32le(r + 4 * k);
    }
    isosurf_status st = weld_into_mesh(name, soup, triangles, allocator, out, err);
    isosurf__free(allocator, soup);
    return st;
}

/* ---- reading: ASCII --------------------------------------------------------------- */

typedef struct stl_text {
    const char *name;
    const char *data;
    size_t size, pos;
    isosurf_error *err;
} stl_text;

static size_t line_of(const stl_text *t, size_t pos)
{
    size_t line = 1;
    for (size_t i = 0; i < pos && i < t->size; i++)
        line += t->data[i] == '\n';
    return line;
}

static isosurf_status text_fail(const stl_text *t, size_t pos, const char *fmt, ...)
    ISOSURF_PRINTF(3, 4);

static isosurf_status text_fail(const stl_text *t, size_t pos, const char *fmt, ...)
{
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return isosurf__fail(t->err, ISOSURF_ERR_FORMAT, "%s: ASCII STL line %zu: %s", t->name,
                        line_of(t, pos), what);
}

static void skip_line(stl_text *t)
{
    while (t->pos < t->size && t->data[t->pos] != '\n')
        t->pos++;
}

static isosurf_status expect_word(stl_text *t, const char *word)
{
    const char *tok;
    size_t len;
    char q[48];
    if (!isosurf__next_token(t->data, t->size, &t->pos, &tok, &len))
        return text_fail(t, t->pos, "expected '%s', found the end of the file", word);
    if (!isosurf__token_is(tok, len, word))
        return text_fail(t, t->pos, "expected '%s', found '%s'", word,
                         isosurf__token_quote(tok, len, q));
    return ISOSURF_OK;
}

static isosurf_status read_numbers(stl_text *t, float v[3])
{
    for (int k = 0; k < 3; k++) {
        const char *tok;
        size_t len;
        char q[48];
        if (!isosurf__next_token(t->data, t->size, &t->pos, &tok, &len))
            return text_fail(t, t->pos, "expected a number, found the end of the file");
        if (!isosurf__parse_float(tok, len, &v[k]))
            return text_fail(t, t->pos, "'%s' is not a number", isosurf__token_quote(tok, len, q));
    }
    return ISOSURF_OK;
}

/* One "facet ... endfacet" block after its "facet" keyword; appends the
 * three vertices to the soup. */
static isosurf_status read_facet(stl_text *t, isosurf_growbuf *soup)
{
    float n[3], v[9];
    isosurf_status st = expect_word(t, "normal");
    if (st == ISOSURF_OK)
        st = read_numbers(t, n);
    if (st == ISOSURF_OK)
        st = expect_word(t, "outer");
    if (st == ISOSURF_OK)
        st = expect_word(t, "loop");
    for (int c = 0; c < 3 && st == ISOSURF_OK; c++) {
        st = expect_word(t, "vertex");
        if (st == ISOSURF_OK)
            st = read_numbers(t, v + 3 * c);
    }
    if (st == ISOSURF_OK)
        st = expect_word(t, "endloop");
    if (st == ISOSURF_OK)
        st = expect_word(t, "endfacet");
    if (st == ISOSURF_OK && !isosurf__growbuf_push(soup, v, sizeof v))
        st = isosurf__fail(t->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory after %zu triangles",
                          t->name, soup->len / sizeof v);
    return st;
}

/* "solid" blocks until the end of the file (several solids are allowed). */
static isosurf_status parse_ascii(stl_text *t, isosurf_growbuf *soup)
{
    isosurf_status st = expect_word(t, "solid");
    if (st != ISOSURF_OK)
        return st;
    skip_line(t); /* the solid's name */
    for (;;) {
        const char *tok;
        size_t len;
        char q[48];
        if (!isosurf__next_token(t->data, t->size, &t->pos, &tok, &len))
            return text_fail(t, t->pos, "missing 'endsolid'");
        if (isosurf__token_is(tok, len, "facet")) {
            st = read_facet(t, soup);
            if (st != ISOSURF_OK)
                return st;
        } else if (isosurf__token_is(tok, len, "endsolid")) {
            skip_line(t);
            if (!isosurf__next_token(t->data, t->size, &t->pos, &tok, &len))
                return ISOSURF_OK;
            if (!isosurf__token_is(tok, len, "solid"))
                return text_fail(t, t->pos,
                                 "expected 'solid' or the end after 'endsolid', found '%s'",
                                 isosurf__token_quote(tok, len, q));
            skip_line(t);
        } else {
            return text_fail(t, t->pos, "expected 'facet' or 'endsolid', found '%s'",
                             isosurf__token_quote(tok, len, q));
        }
    }
}

static isosurf_status read_ascii(const char *name, const unsigned char *data, size_t size,
                                 const isosurf_allocator *allocator, isosurf_mesh *out,
                                 isosurf_error *err)
{
    stl_text t = {name, (const char *)data, size, 0, err};
    isosurf_growbuf soup;
    isosurf_growbuf_init(&soup, allocator);
    isosurf_status st = parse_ascii(&t, &soup);
    if (st == ISOSURF_OK)
        st = weld_into_mesh(name, (float *)soup.data, soup.len / (9 * sizeof(float)), allocator,
                            out, err);
    isosurf__growbuf_free(&soup);
    return st;
}

/* ---- reading: dispatch ------------------------------------------------------------ */

static bool has_nul(const unsigned char *data, size_t size)
{
    return memchr(data, 0, size) != NULL;
}

static isosurf_status size_mismatch(const char *name, const unsigned char *data, size_t size,
                                    isosurf_error *err)
{
    uint32_t declared = isosurf_get_u32le(data + 80);
    size_t held = (size - STL_HEADER) / STL_RECORD, stray = (size - STL_HEADER) % STL_RECORD;
    if (stray)
        return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                            "%s: binary STL declares %u triangles but the file holds %zu "
                            "(and %zu stray bytes)",
                            name, (unsigned)declared, held, stray);
    return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                        "%s: binary STL declares %u triangles but the file holds %zu", name,
                        (unsigned)declared, held);
}

/* The convention the header names (binary: its 80 bytes; ASCII: the
 * "solid NAME" line), as the writer puts it there. */
static int header_space(const unsigned char *data, size_t size, bool binary)
{
    size_t n = binary ? STL_HEADER - 4 : 0;
    if (!binary)
        while (n < size && data[n] != '\n')
            n++;
    return isosurf__mesh_space_scan((const char *)data, n);
}

static isosurf_status read_any(const char *name, const unsigned char *data, size_t size,
                               const isosurf_allocator *allocator, isosurf_mesh *out,
                               isosurf_error *err)
{
    if (binary_size_matches(data, size))
        return read_binary(name, data, size, allocator, out, err);
    if (starts_with_solid(data, size)) {
        isosurf_status st = read_ascii(name, data, size, allocator, out, err);
        /* A binary file whose header says "solid" but whose size is wrong:
         * report the size, not the ASCII syntax. */
        if (st == ISOSURF_ERR_FORMAT && size >= STL_HEADER && has_nul(data, size))
            return size_mismatch(name, data, size, err);
        return st;
    }
    ISOSURF_RETURN_IF(size < STL_HEADER, err, ISOSURF_ERR_FORMAT,
                      "%s: %zu bytes are too short for a binary STL (84-byte header) and the file "
                      "is not ASCII STL (no 'solid')",
                      name, size);
    return size_mismatch(name, data, size, err);
}

isosurf_status isosurf__stl_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err)
{
    isosurf_status st = read_any(name, data, size, allocator, out, err);
    if (st == ISOSURF_OK)
        out->space = (isosurf_space)header_space(data, size, binary_size_matches(data, size));
    return st;
}
