/*
 * byte_source.c - raw or base64 byte runs in a file (see byte_source.h).
 * The base64 decoder keeps one group of four characters in flight, so it
 * reads any amount of text through a fixed 4 KiB buffer.
 */
#include "byte_source.h"

#include <string.h>

/* The 6-bit value of a base64 character; 64 for '=', 65 for whitespace,
 * 66 for the end of the text ('<'), 67 for anything else. */
static unsigned b64_value(int c)
{
    if (c >= 'A' && c <= 'Z')
        return (unsigned)(c - 'A');
    if (c >= 'a' && c <= 'z')
        return (unsigned)(c - 'a' + 26);
    if (c >= '0' && c <= '9')
        return (unsigned)(c - '0' + 52);
    switch (c) {
    case '+':
        return 62;
    case '/':
        return 63;
    case '=':
        return 64;
    case ' ':
    case '\t':
    case '\n':
    case '\r':
    case '\f':
    case '\v':
        return 65;
    case '<':
        return 66;
    default:
        return 67;
    }
}

/* Decodes one group: v[0..n) sextets (n is 2, 3 or 4) into out; returns the
 * byte count (1, 2 or 3). */
static unsigned b64_group(const unsigned v[4], unsigned n, unsigned char out[3])
{
    uint32_t w = (v[0] << 18) | (v[1] << 12) | (n > 2 ? v[2] << 6 : 0) | (n > 3 ? v[3] : 0);
    out[0] = (unsigned char)(w >> 16);
    out[1] = (unsigned char)(w >> 8);
    out[2] = (unsigned char)w;
    return n - 1;
}

void isosurf__byte_source_init(isosurf_byte_source *s, isosurf_vol_file *f, uint64_t pos,
                              int base64)
{
    memset(s, 0, sizeof *s);
    s->f = f;
    s->pos = pos;
    s->base64 = base64;
}

uint64_t isosurf__byte_source_capacity(int base64, uint64_t text_bytes)
{
    return base64 ? text_bytes / 4 * 3 + 2 : text_bytes;
}

/* The next text character, or -1 at the end of the file. */
static isosurf_status next_char(isosurf_byte_source *s, int *c, uint64_t *at, isosurf_error *err)
{
    if (s->text_i == s->text_n) {
        size_t got;
        isosurf_status st = isosurf__vol_file_read_at(s->f, s->pos, s->text, sizeof s->text, &got,
                                                     err);
        if (st)
            return st;
        s->pos += got;
        s->text_n = got;
        s->text_i = 0;
        if (got == 0) {
            *c = -1;
            *at = s->pos;
            return ISOSURF_OK;
        }
    }
    *at = s->pos - (s->text_n - s->text_i);
    *c = s->text[s->text_i++];
    return ISOSURF_OK;
}

/* Decodes the next group into s->out; leaves out_n 0 at the end of the text. */
static isosurf_status decode_group(isosurf_byte_source *s, isosurf_error *err)
{
    unsigned v[4], n = 0, pad = 0;
    s->out_n = s->out_i = 0;
    while (n + pad < 4) {
        int c;
        uint64_t at;
        isosurf_status st = next_char(s, &c, &at, err);
        if (st)
            return st;
        unsigned x = c < 0 ? 66 : b64_value(c);
        if (x == 65)
            continue;
        if (x == 66) {
            s->ended = 1;
            break;
        }
        ISOSURF_RETURN_IF(x == 67, err, ISOSURF_ERR_FORMAT,
                          "%s: base64 data: byte %llu (0x%02x) is not a base64 character",
                          s->f->path, (unsigned long long)at, (unsigned)c);
        if (x == 64) {
            ISOSURF_RETURN_IF(n < 2, err, ISOSURF_ERR_FORMAT,
                              "%s: base64 data: misplaced '=' at byte %llu", s->f->path,
                              (unsigned long long)at);
            pad++;
            continue;
        }
        ISOSURF_RETURN_IF(pad > 0, err, ISOSURF_ERR_FORMAT,
                          "%s: base64 data: a character after '=' padding at byte %llu",
                          s->f->path, (unsigned long long)at);
        v[n++] = x;
    }
    if (n == 0)
        return ISOSURF_OK;
    ISOSURF_RETURN_IF(n == 1, err, ISOSURF_ERR_FORMAT,
                      "%s: base64 data ends inside a group (one character left over)",
                      s->f->path);
    s->out_n = b64_group(v, n, s->out);
    return ISOSURF_OK;
}

isosurf_status isosurf__byte_source_read(isosurf_byte_source *s, void *dst, size_t n, size_t *got,
                                        isosurf_error *err)
{
    *got = 0;
    if (!s->base64) {
        isosurf_status st = isosurf__vol_file_read_at(s->f, s->pos, dst, n, got, err);
        s->pos += *got;
        s->produced += *got;
        return st;
    }
    unsigned char *d = dst;
    while (*got < n) {
        if (s->out_i == s->out_n) {
            if (s->ended)
                break;
            isosurf_status st = decode_group(s, err);
            if (st)
                return st;
            if (s->out_n == 0)
                break;
        }
        size_t k = s->out_n - s->out_i;
        if (k > n - *got)
            k = n - *got;
        memcpy(d + *got, s->out + s->out_i, k);
        s->out_i += (unsigned)k;
        *got += k;
    }
    s->produced += *got;
    return ISOSURF_OK;
}

isosurf_status isosurf__byte_source_read_exact(isosurf_byte_source *s, void *dst, size_t n,
                                              const char *what, isosurf_error *err)
{
    size_t got;
    isosurf_status st = isosurf__byte_source_read(s, dst, n, &got, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(got != n, err, ISOSURF_ERR_FORMAT,
                      "%s: %s: the data ends after %zu of %zu bytes", s->f->path, what, got, n);
    return ISOSURF_OK;
}

int isosurf__base64_decode(const char *in, size_t n_in, unsigned char *out, size_t cap,
                          size_t *n_out)
{
    unsigned v[4], n = 0, pad = 0;
    size_t k = 0;
    *n_out = 0;
    for (size_t i = 0; i <= n_in; i++) {
        unsigned x = i == n_in ? 66 : b64_value((unsigned char)in[i]);
        if (x == 65)
            continue;
        if (x == 67 || (x == 64 && n < 2) || (x < 64 && pad > 0))
            return -1;
        if (x == 64) {
            pad++;
        } else if (x < 64) {
            v[n++] = x;
        }
        if (n + pad == 4 || (x == 66 && n > 0)) {
            if (n == 1)
                return -1;
            unsigned char g[3];
            unsigned m = b64_group(v, n, g);
            if (cap - k < m)
                return -1;
            memcpy(out + k, g, m);
            k += m;
            n = pad = 0;
        }
        if (x == 66)
            break;
    }
    *n_out = k;
    return 0;
}
