/*
 * ugrid_cursor.c - the cursor of the legacy VTK and Gmsh readers
 * (ugrid_cursor.h).
 */
#include "ugrid_cursor.h"
#include "text_tokens.h"
#include "text_values.h"

#include <stdlib.h>
#include <string.h>

isosurf_status isosurf__ucur_open(ugrid_cursor *c, const char *path, const isosurf_allocator *a,
                                  isosurf_error *err)
{
    memset(c, 0, sizeof *c);
    c->path = path;
    char *text;
    size_t n;
    int whole;
    isosurf_status st = isosurf__text_read_head(path, a, SIZE_MAX - 1, &text, &n, &whole, err);
    if (st)
        return st;
    c->data = text;
    c->n = n;
    return ISOSURF_OK;
}

int isosurf__ucur_token(ugrid_cursor *c, const char **tok, size_t *len)
{
    return isosurf__next_token(c->data, c->n, &c->pos, tok, len);
}

/* The next token, or FORMAT "the file ends before <what>". */
static isosurf_status next_or_end(ugrid_cursor *c, const char **tok, size_t *len, const char *what,
                                  isosurf_error *err)
{
    ISOSURF_RETURN_IF(!isosurf__ucur_token(c, tok, len), err, ISOSURF_ERR_FORMAT,
                      "%s: the file ends before %s", c->path, what);
    return ISOSURF_OK;
}

isosurf_status isosurf__ucur_word(ugrid_cursor *c, char *buf, size_t cap, const char *what,
                                  isosurf_error *err)
{
    const char *tok;
    size_t len;
    isosurf_status st = next_or_end(c, &tok, &len, what, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(len >= cap, err, ISOSURF_ERR_FORMAT, "%s: %s: '%.40s' is too long", c->path,
                      what, tok);
    memcpy(buf, tok, len);
    buf[len] = '\0';
    return ISOSURF_OK;
}

/* The next token as an integer (iv) or a number (dv): one of them NULL. */
static isosurf_status next_number(ugrid_cursor *c, int64_t *iv, double *dv, const char *what,
                                  isosurf_error *err)
{
    const char *tok;
    size_t len;
    char q[48];
    isosurf_status st = next_or_end(c, &tok, &len, what, err);
    if (st)
        return st;
    int ok = iv ? isosurf__parse_int64(tok, len, iv) : isosurf__parse_double(tok, len, dv);
    ISOSURF_RETURN_IF(!ok, err, ISOSURF_ERR_FORMAT, "%s: %s: '%s' is not %s", c->path, what,
                      isosurf__token_quote(tok, len, q), iv ? "an integer" : "a number");
    return ISOSURF_OK;
}

isosurf_status isosurf__ucur_int(ugrid_cursor *c, int64_t *v, const char *what, isosurf_error *err)
{
    return next_number(c, v, NULL, what, err);
}

isosurf_status isosurf__ucur_real(ugrid_cursor *c, double *v, const char *what, isosurf_error *err)
{
    return next_number(c, NULL, v, what, err);
}

void isosurf__ucur_next_line(ugrid_cursor *c)
{
    const char *nl = memchr(c->data + c->pos, '\n', c->n - c->pos);
    c->pos = nl ? (size_t)(nl - c->data) + 1 : c->n;
}

size_t isosurf__ucur_type_size(ugrid_type t)
{
    static const size_t size[] = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
    return size[t];
}

static double binary_value(const unsigned char *p, ugrid_type t, int big_endian)
{
    unsigned char b[8];
    size_t n = isosurf__ucur_type_size(t);
    for (size_t i = 0; i < n; i++)
        b[i] = p[big_endian ? n - 1 - i : i];
    uint64_t u = 0;
    for (size_t i = 0; i < n; i++)
        u |= (uint64_t)b[i] << (8 * i);
    switch (t) {
    case UG_I8:
        return (double)(int8_t)u;
    case UG_U8:
        return (double)(uint8_t)u;
    case UG_I16:
        return (double)(int16_t)u;
    case UG_U16:
        return (double)(uint16_t)u;
    case UG_I32:
        return (double)(int32_t)u;
    case UG_U32:
        return (double)(uint32_t)u;
    case UG_I64:
        return (double)(int64_t)u;
    case UG_U64:
        return (double)u;
    case UG_F32: {
        uint32_t w = (uint32_t)u;
        float f;
        memcpy(&f, &w, 4);
        return f;
    }
    default: {
        double d;
        memcpy(&d, &u, 8);
        return d;
    }
    }
}

isosurf_status isosurf__ucur_values(ugrid_cursor *c, int binary, ugrid_type t, size_t count,
                                    double *out, const char *what, isosurf_error *err)
{
    if (!binary) {
        for (size_t i = 0; i < count; i++) {
            isosurf_status st = isosurf__ucur_real(c, &out[i], what, err);
            if (st)
                return st;
        }
        return ISOSURF_OK;
    }
    size_t size = isosurf__ucur_type_size(t);
    ISOSURF_RETURN_IF(count > (c->n - c->pos) / size, err, ISOSURF_ERR_FORMAT,
                      "%s: %s: %zu values of %zu bytes, but the file has %zu bytes left", c->path,
                      what, count, size, c->n - c->pos);
    const unsigned char *p = (const unsigned char *)c->data + c->pos;
    for (size_t i = 0; i < count; i++)
        out[i] = binary_value(p + i * size, t, c->big_endian);
    c->pos += count * size;
    return ISOSURF_OK;
}
