/*
 * npy.c - NumPy .npy files, after the NPY format description (numpy
 * doc/neps/nep-0001-npy-format, numpy.lib.format), versions 1.0, 2.0, 3.0.
 *
 * Layout: "\x93NUMPY", major, minor, header_len (2 bytes little endian in
 * 1.0, 4 bytes in 2.0 and 3.0), then a Python dict literal with exactly the
 * keys 'descr', 'fortran_order' and 'shape', padded with spaces and ended by
 * '\n', then the array bytes.
 *
 * Axis mapping (x always varies fastest in memory, so no transposition):
 *   C order       shape (a, b, c) -> nz = a, ny = b, nx = c  (last axis is x)
 *                 shape (a, b)    -> ny = a, nx = b, nz = 1
 *   Fortran order shape (a, b, c) -> nx = a, ny = b, nz = c  (first axis is x)
 *                 shape (a, b)    -> nx = a, ny = b, nz = 1
 *   shape (a,) -> nx = a; shape () -> a single sample; 4-D and more are
 *   UNSUPPORTED.
 * Types: descr u1 i1 u2 i2 u4 i4 f4 f8 in either byte order ('<', '>', '|',
 * '='); bool ('|b1', '?') is read as u8; anything else is UNSUPPORTED.
 *
 * Write: version 1.0, C order, shape (nz, ny, nx), little endian, the header
 * padded so the data starts at a multiple of 64 bytes, as numpy writes it.
 * An .npy has no spacing or origin; they are not stored.
 */
#include "volume_formats.h"

#include <ctype.h>
#include <string.h>

#define NPY_HEADER_MAX ((size_t)1 << 20)
#define NPY_NDIM_MAX 32

typedef struct npy_dict {
    char descr[32];
    int fortran;
    uint64_t shape[NPY_NDIM_MAX];
    int ndim;
    int have_descr, have_fortran, have_shape;
} npy_dict;

/* A cursor over the header text. */
typedef struct npy_cursor {
    const char *p, *start, *end;
    const char *path;
} npy_cursor;

static void skip_ws(npy_cursor *c)
{
    while (c->p < c->end && isspace((unsigned char)*c->p))
        c->p++;
}

static int peek(npy_cursor *c)
{
    skip_ws(c);
    return c->p < c->end ? (unsigned char)*c->p : -1;
}

static isosurf_status expect(npy_cursor *c, char ch, isosurf_error *err)
{
    ISOSURF_RETURN_IF(peek(c) != ch, err, ISOSURF_ERR_FORMAT,
                      "%s: header: expected '%c' at byte %zu of the dict", c->path, ch,
                      (size_t)(c->p - c->start));
    c->p++;
    return ISOSURF_OK;
}

/* A quoted string without escapes into out[0..cap). */
static isosurf_status parse_string(npy_cursor *c, char *out, size_t cap, isosurf_error *err)
{
    int q = peek(c);
    ISOSURF_RETURN_IF(q != '\'' && q != '"', err, ISOSURF_ERR_FORMAT,
                      "%s: header: expected a quoted string", c->path);
    const char *s = ++c->p;
    while (c->p < c->end && *c->p != q && *c->p != '\\')
        c->p++;
    ISOSURF_RETURN_IF(c->p >= c->end || *c->p != q, err, ISOSURF_ERR_FORMAT,
                      "%s: header: unterminated or escaped string", c->path);
    size_t n = (size_t)(c->p - s);
    ISOSURF_RETURN_IF(n >= cap, err, ISOSURF_ERR_FORMAT, "%s: header: string '%.40s' is too long",
                      c->path, s);
    memcpy(out, s, n);
    out[n] = '\0';
    c->p++;
    return ISOSURF_OK;
}

static isosurf_status parse_bool(npy_cursor *c, int *out, isosurf_error *err)
{
    skip_ws(c);
    size_t left = (size_t)(c->end - c->p);
    if (left >= 4 && memcmp(c->p, "True", 4) == 0) {
        *out = 1;
        c->p += 4;
    } else if (left >= 5 && memcmp(c->p, "False", 5) == 0) {
        *out = 0;
        c->p += 5;
    } else {
        return isosurf__fail(err, ISOSURF_ERR_FORMAT,
                            "%s: fortran_order: '%.10s' is not True or False", c->path, c->p);
    }
    return ISOSURF_OK;
}

static isosurf_status parse_dim(npy_cursor *c, uint64_t *out, isosurf_error *err)
{
    skip_ws(c);
    ISOSURF_RETURN_IF(c->p < c->end && *c->p == '-', err, ISOSURF_ERR_FORMAT,
                      "%s: shape: negative size '%.20s'", c->path, c->p);
    ISOSURF_RETURN_IF(c->p >= c->end || !isdigit((unsigned char)*c->p), err, ISOSURF_ERR_FORMAT,
                      "%s: shape: expected a size at '%.20s'", c->path, c->p);
    uint64_t v = 0;
    while (c->p < c->end && isdigit((unsigned char)*c->p)) {
        unsigned d = (unsigned)(*c->p++ - '0');
        ISOSURF_RETURN_IF(v > (UINT64_MAX - d) / 10, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: shape: a size does not fit in 64 bits", c->path);
        v = v * 10 + d;
    }
    if (c->p < c->end && (*c->p == 'L' || *c->p == 'l'))
        c->p++; /* Python 2 long */
    *out = v;
    return ISOSURF_OK;
}

static isosurf_status parse_shape(npy_cursor *c, npy_dict *d, isosurf_error *err)
{
    isosurf_status st = expect(c, '(', err);
    while (!st && peek(c) != ')') {
        uint64_t v = 0;
        if ((st = parse_dim(c, &v, err)) != ISOSURF_OK)
            return st;
        ISOSURF_RETURN_IF(d->ndim == NPY_NDIM_MAX, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: shape: more than %d axes", c->path, NPY_NDIM_MAX);
        d->shape[d->ndim++] = v;
        if (peek(c) == ',')
            c->p++;
        else if (peek(c) != ')')
            return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: shape: expected ',' or ')'", c->path);
    }
    return st ? st : expect(c, ')', err);
}

static isosurf_status parse_entry(npy_cursor *c, npy_dict *d, isosurf_error *err)
{
    char key[32];
    isosurf_status st = parse_string(c, key, sizeof key, err);
    if (!st)
        st = expect(c, ':', err);
    if (st)
        return st;
    int twice = (strcmp(key, "descr") == 0 && d->have_descr) ||
                (strcmp(key, "fortran_order") == 0 && d->have_fortran) ||
                (strcmp(key, "shape") == 0 && d->have_shape);
    ISOSURF_RETURN_IF(twice, err, ISOSURF_ERR_FORMAT, "%s: header: the key '%s' appears twice",
                      c->path, key);
    if (strcmp(key, "descr") == 0) {
        ISOSURF_RETURN_IF(peek(c) == '[', err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: descr: structured dtypes are not supported", c->path);
        d->have_descr = 1;
        return parse_string(c, d->descr, sizeof d->descr, err);
    }
    if (strcmp(key, "fortran_order") == 0) {
        d->have_fortran = 1;
        return parse_bool(c, &d->fortran, err);
    }
    if (strcmp(key, "shape") == 0) {
        d->have_shape = 1;
        return parse_shape(c, d, err);
    }
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: header: unexpected key '%s'", c->path, key);
}

static isosurf_status parse_dict(const char *path, const char *text, size_t n, npy_dict *d,
                                 isosurf_error *err)
{
    npy_cursor c = {text, text, text + n, path};
    memset(d, 0, sizeof *d);
    isosurf_status st = expect(&c, '{', err);
    while (!st && peek(&c) != '}') {
        if ((st = parse_entry(&c, d, err)) != ISOSURF_OK)
            return st;
        if (peek(&c) == ',')
            c.p++;
        else if (peek(&c) != '}')
            return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: header: expected ',' or '}'", path);
    }
    if (st || (st = expect(&c, '}', err)))
        return st;
    ISOSURF_RETURN_IF(!d->have_descr, err, ISOSURF_ERR_FORMAT, "%s: header: missing 'descr'", path);
    ISOSURF_RETURN_IF(!d->have_fortran, err, ISOSURF_ERR_FORMAT,
                      "%s: header: missing 'fortran_order'", path);
    ISOSURF_RETURN_IF(!d->have_shape, err, ISOSURF_ERR_FORMAT, "%s: header: missing 'shape'", path);
    return ISOSURF_OK;
}

/* ---- dict interpretation -------------------------------------------------- */

static isosurf_status parse_descr(const char *path, const char *descr, isosurf_dtype *dtype,
                                  int *big_endian, isosurf_error *err)
{
    const char *p = descr;
    *big_endian = 0;
    if (*p == '<' || *p == '>' || *p == '|' || *p == '=') {
        *big_endian = *p == '>' || (*p == '=' && isosurf__vol_host_big_endian());
        p++;
    }
    if (strcmp(p, "?") == 0 || strcmp(p, "b1") == 0) {
        *dtype = ISOSURF_U8;
        return ISOSURF_OK;
    }
    static const struct {
        const char *code;
        isosurf_dtype dtype;
    } codes[] = {{"u1", ISOSURF_U8},  {"i1", ISOSURF_I8},  {"u2", ISOSURF_U16},
                 {"i2", ISOSURF_I16}, {"u4", ISOSURF_U32}, {"i4", ISOSURF_I32},
                 {"f4", ISOSURF_F32}, {"f8", ISOSURF_F64}};
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        if (strcmp(p, codes[i].code) == 0) {
            *dtype = codes[i].dtype;
            return ISOSURF_OK;
        }
    }
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                        "%s: descr: '%s' is not supported (u1 i1 u2 i2 u4 i4 f4 f8 and b1 are)",
                        path, descr);
}

/* "(a, b, c)" for messages. */
static void shape_text(const npy_dict *d, char *buf, size_t cap)
{
    size_t n = (size_t)snprintf(buf, cap, "(");
    for (int i = 0; i < d->ndim && n < cap; i++)
        n += (size_t)snprintf(buf + n, cap - n, "%s%llu", i ? ", " : "",
                              (unsigned long long)d->shape[i]);
    if (n < cap)
        snprintf(buf + n, cap - n, d->ndim == 1 ? ",)" : ")");
}

static isosurf_status map_shape(const char *path, const npy_dict *d, isosurf_vol_layout *L,
                                isosurf_error *err)
{
    char text[160];
    shape_text(d, text, sizeof text);
    ISOSURF_RETURN_IF(d->ndim > 3, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: shape %s: %d-D arrays are not supported (at most 3 axes)", path, text,
                      d->ndim);
    size_t count = 1;
    for (int i = 0; i < d->ndim; i++) {
        ISOSURF_RETURN_IF(d->shape[i] == 0, err, ISOSURF_ERR_FORMAT,
                          "%s: shape %s: every size must be at least 1", path, text);
        ISOSURF_RETURN_IF(
            d->shape[i] > SIZE_MAX || !isosurf_mul_size(count, (size_t)d->shape[i], &count), err,
            ISOSURF_ERR_TOO_LARGE, "%s: shape %s: the sample count overflows", path, text);
        /* C order: the last axis is x; Fortran order: the first axis is x. */
        int axis = d->fortran ? i : d->ndim - 1 - i;
        L->dims[axis] = (size_t)d->shape[i];
    }
    return ISOSURF_OK;
}

/* Reads the preamble and returns the header text (allocated) and data start. */
static isosurf_status read_preamble(isosurf_vol_file *f, const isosurf_allocator *a, char **text,
                                    size_t *text_len, uint64_t *data_start, isosurf_error *err)
{
    unsigned char pre[12];
    size_t got = 0;
    isosurf_status st = isosurf__vol_file_read_at(f, 0, pre, sizeof pre, &got, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(got < 6 || memcmp(pre, "\x93NUMPY", 6) != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: not a .npy file (no \\x93NUMPY magic)", f->path);
    ISOSURF_RETURN_IF(got < 8, err, ISOSURF_ERR_FORMAT, "%s: header ends after %zu bytes", f->path,
                      got);
    ISOSURF_RETURN_IF(pre[6] < 1 || pre[6] > 3, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: format version %d.%d is not supported (1.0, 2.0, 3.0 are)", f->path,
                      pre[6], pre[7]);
    size_t len_bytes = pre[6] == 1 ? 2 : 4, prefix = 8 + len_bytes;
    ISOSURF_RETURN_IF(got < prefix, err, ISOSURF_ERR_FORMAT, "%s: header ends after %zu bytes",
                      f->path, got);
    uint64_t len = pre[8] | (uint64_t)pre[9] << 8;
    if (len_bytes == 4)
        len |= (uint64_t)pre[10] << 16 | (uint64_t)pre[11] << 24;
    ISOSURF_RETURN_IF(len > f->size - prefix, err, ISOSURF_ERR_FORMAT,
                      "%s: header_len %llu runs past the end of the file (%llu bytes)", f->path,
                      (unsigned long long)len, (unsigned long long)f->size);
    ISOSURF_RETURN_IF(len > NPY_HEADER_MAX, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: header_len %llu is larger than %zu bytes", f->path,
                      (unsigned long long)len, NPY_HEADER_MAX);
    *text = isosurf__alloc(a, (size_t)len + 1);
    ISOSURF_RETURN_IF(!*text, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the header",
                      f->path);
    st = isosurf__vol_file_read_at(f, prefix, *text, (size_t)len, &got, err);
    ISOSURF_RETURN_IF(!st && got != len, err, ISOSURF_ERR_IO, "%s: header read failed", f->path);
    (*text)[len] = '\0'; /* message snippets stop here */
    *text_len = (size_t)len;
    *data_start = prefix + len;
    return st;
}

isosurf_status isosurf__npy_layout(const char *path, const isosurf_read_options *options,
                                  isosurf_vol_layout *L, isosurf_error *err)
{
    const isosurf_allocator *allocator = options->allocator;
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    char *text = NULL;
    size_t text_len = 0, bytes = 0;
    uint64_t start = 0, size = f.size;
    st = read_preamble(&f, &a, &text, &text_len, &start, err);
    isosurf__vol_file_close(&f);
    npy_dict d = {0};
    if (!st)
        st = parse_dict(path, text, text_len, &d, err);
    isosurf__free(&a, text);
    if (st || (st = parse_descr(path, d.descr, &L->dtype, &L->big_endian, err)) ||
        (st = map_shape(path, &d, L, err)) ||
        (st = isosurf__vol_byte_count(path, "shape", L->dims, L->dtype, &bytes, err)))
        return st;
    ISOSURF_RETURN_IF(size - start < bytes, err, ISOSURF_ERR_FORMAT,
                      "%s: data needs %zu bytes but the file has %llu after the header", path,
                      bytes, (unsigned long long)(size - start));
    L->data_offset = start;
    return ISOSURF_OK;
}

/* ---- writing -------------------------------------------------------------- */

isosurf_status isosurf__npy_write(isosurf_atomic_file *f, const isosurf_volume *v,
                                 isosurf_error *err)
{
    static const char *descr[ISOSURF_DTYPE_COUNT] = {"|u1", "|i1", "<u2", "<i2",
                                                     "<u4", "<i4", "<f4", "<f8"};
    char header[512];
    int n = snprintf(header, sizeof header,
                     "{'descr': '%s', 'fortran_order': False, 'shape': (%zu, %zu, %zu), }",
                     descr[v->dtype], v->dims[2], v->dims[1], v->dims[0]);
    ISOSURF_RETURN_IF(n < 0 || (size_t)n + 64 >= sizeof header, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: npy header too long", f->final_path);
    size_t len = (size_t)n;
    while ((10 + len + 1) % 64 != 0)
        header[len++] = ' ';
    header[len++] = '\n';
    unsigned char pre[10] = {0x93,
                             'N',
                             'U',
                             'M',
                             'P',
                             'Y',
                             1,
                             0,
                             (unsigned char)(len & 0xff),
                             (unsigned char)(len >> 8)};
    isosurf_status st = isosurf__atomic_write(f, pre, sizeof pre, err);
    if (!st)
        st = isosurf__atomic_write(f, header, len, err);
    return st ? st : isosurf__vol_write_samples(f, NULL, v, err);
}
