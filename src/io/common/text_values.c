/*
 * text_values.c - strict number lists for the text header parsers (see
 * text_values.h).
 */
#include "text_values.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *skip_space(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    return s;
}

int isosurf__text_reals(const char *s, double *v, int max)
{
    int n = 0;
    for (s = skip_space(s); *s; s = skip_space(s)) {
        char tok[64];
        size_t len = 0;
        while (s[len] && !isspace((unsigned char)s[len]))
            len++;
        if (n == max || len >= sizeof tok)
            return -1;
        memcpy(tok, s, len);
        tok[len] = '\0';
        char *end;
        v[n] = strtod(tok, &end);
        if (end == tok || *end != '\0')
            return -1;
        n++;
        s += len;
    }
    return n;
}

int isosurf__text_ints(const char *s, int64_t *v, int max)
{
    int n = 0;
    for (s = skip_space(s); *s; s = skip_space(s)) {
        int neg = *s == '-';
        if (*s == '-' || *s == '+')
            s++;
        if (!isdigit((unsigned char)*s) || n == max)
            return -1;
        uint64_t x = 0;
        int big = 0;
        for (; isdigit((unsigned char)*s); s++) {
            unsigned d = (unsigned)(*s - '0');
            if (x > ((uint64_t)INT64_MAX - d) / 10)
                big = 1;
            else
                x = x * 10 + d;
        }
        if (*s && !isspace((unsigned char)*s))
            return -1;
        if (big)
            return -2;
        v[n++] = neg ? -(int64_t)x : (int64_t)x;
    }
    return n;
}

void isosurf__text_trim_copy(char *out, size_t cap, const char *s, size_t n)
{
    while (n > 0 && isspace((unsigned char)*s))
        s++, n--;
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        n--;
    if (n >= cap)
        n = cap - 1;
    memcpy(out, s, n);
    out[n] = '\0';
}

int isosurf__text_ieq(const char *a, const char *b)
{
    return strcasecmp(a, b) == 0;
}

long isosurf__text_next_line(const char *text, size_t n, size_t *pos, char *line, size_t cap)
{
    if (*pos >= n)
        return -1;
    const char *start = text + *pos;
    const char *nl = memchr(start, '\n', n - *pos);
    size_t len = nl ? (size_t)(nl - start) : n - *pos;
    *pos += len + (nl ? 1 : 0);
    if (len && start[len - 1] == '\r')
        len--;
    if (len >= cap || memchr(start, '\0', len))
        return -2;
    memcpy(line, start, len);
    line[len] = '\0';
    return (long)len;
}

isosurf_status isosurf__text_read_head(const char *path, const isosurf_allocator *allocator,
                                      size_t max, char **text, size_t *n, int *whole,
                                      isosurf_error *err)
{
    *text = NULL;
    *n = 0;
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    size_t want = f.size < max ? (size_t)f.size : max;
    *whole = f.size <= max;
    *text = isosurf__alloc(allocator, want + 1);
    if (!*text)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the header", path);
    else
        st = isosurf__vol_file_read_at(&f, 0, *text, want, n, err);
    isosurf__vol_file_close(&f);
    if (st) {
        isosurf__free(allocator, *text);
        *text = NULL;
        return st;
    }
    (*text)[*n] = '\0';
    return ISOSURF_OK;
}
