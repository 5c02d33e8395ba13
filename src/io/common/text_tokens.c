/*
 * text_tokens.c - the mesh readers' growable buffer and token parsing
 * (text_tokens.h).
 */
#include "text_tokens.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- growable buffer --------------------------------------------------------- */

bool isosurf__growbuf_reserve(isosurf_growbuf *b, size_t n)
{
    if (n <= b->cap - b->len)
        return true;
    size_t need, cap = b->cap ? b->cap : 256;
    if (!isosurf_add_size(b->len, n, &need))
        return false;
    while (cap < need) {
        if (cap > SIZE_MAX / 2)
            return false;
        cap *= 2;
    }
    unsigned char *p = isosurf__alloc(b->allocator, cap);
    if (!p)
        return false;
    if (b->len)
        memcpy(p, b->data, b->len);
    isosurf__free(b->allocator, b->data);
    b->data = p;
    b->cap = cap;
    return true;
}

bool isosurf__growbuf_push(isosurf_growbuf *b, const void *src, size_t n)
{
    if (!isosurf__growbuf_reserve(b, n))
        return false;
    memcpy(b->data + b->len, src, n);
    b->len += n;
    return true;
}

void *isosurf__growbuf_take(isosurf_growbuf *b)
{
    void *p = b->data ? b->data : isosurf__alloc(b->allocator, 1);
    b->data = NULL;
    b->len = b->cap = 0;
    return p;
}

void isosurf__growbuf_free(isosurf_growbuf *b)
{
    isosurf__free(b->allocator, b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}

/* ---- tokens and numbers -------------------------------------------------------- */

bool isosurf__next_token(const char *data, size_t end, size_t *pos, const char **tok, size_t *len)
{
    size_t p = *pos;
    while (p < end && isosurf_is_space((unsigned char)data[p]))
        p++;
    size_t start = p;
    while (p < end && !isosurf_is_space((unsigned char)data[p]))
        p++;
    *pos = p;
    *tok = data + start;
    *len = p - start;
    return p > start;
}

bool isosurf__token_is(const char *tok, size_t len, const char *word)
{
    return strlen(word) == len && strncasecmp(tok, word, len) == 0;
}

/* Copies a token into a NUL-terminated buffer for the C library; tokens too
 * long to be a sensible number are refused. */
static bool token_copy(const char *tok, size_t len, char buf[128])
{
    if (len == 0 || len >= 128 || memchr(tok, 0, len))
        return false;
    memcpy(buf, tok, len);
    buf[len] = '\0';
    return true;
}

bool isosurf__parse_float(const char *tok, size_t len, float *out)
{
    char buf[128], *end;
    if (!token_copy(tok, len, buf))
        return false;
    *out = strtof(buf, &end);
    return end == buf + len;
}

bool isosurf__parse_double(const char *tok, size_t len, double *out)
{
    char buf[128], *end;
    if (!token_copy(tok, len, buf))
        return false;
    *out = strtod(buf, &end);
    return end == buf + len;
}

bool isosurf__parse_int64(const char *tok, size_t len, int64_t *out)
{
    size_t i = 0;
    bool neg = false;
    if (i < len && (tok[i] == '+' || tok[i] == '-'))
        neg = tok[i++] == '-';
    if (i == len)
        return false;
    uint64_t v = 0, limit = neg ? (uint64_t)INT64_MAX + 1 : (uint64_t)INT64_MAX;
    for (; i < len; i++) {
        unsigned d = (unsigned)(unsigned char)tok[i] - '0';
        if (d > 9 || v > (limit - d) / 10)
            return false;
        v = v * 10 + d;
    }
    *out = neg ? (v == (uint64_t)INT64_MAX + 1 ? INT64_MIN : -(int64_t)v) : (int64_t)v;
    return true;
}

const char *isosurf__token_quote(const char *tok, size_t len, char buf[48])
{
    size_t n = len > 40 ? 40 : len;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)tok[i];
        buf[i] = c >= 0x20 && c < 0x7f ? (char)c : '?';
    }
    if (len > n) {
        memcpy(buf + n, "...", 3);
        n += 3;
    }
    buf[n] = '\0';
    return buf;
}
