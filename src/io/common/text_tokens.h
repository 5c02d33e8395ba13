/*
 * text_tokens.h - helpers of the mesh readers: a growable byte buffer
 * (through the caller's allocator) for readers that learn counts only while
 * parsing, and token and number parsing for the text formats. Files are read
 * whole into memory and are not NUL-terminated, so every helper takes an
 * explicit end.
 *
 * Numbers are parsed with the C library (strtof, strtod), so a program that
 * sets a locale with a decimal comma must keep LC_NUMERIC at "C".
 */
#ifndef ISOSURF_TEXT_TOKENS_H
#define ISOSURF_TEXT_TOKENS_H

#include "common.h"

typedef struct isosurf_growbuf {
    unsigned char *data;
    size_t len, cap;                    /* bytes */
    const isosurf_allocator *allocator; /* resolved */
} isosurf_growbuf;

static inline void isosurf_growbuf_init(isosurf_growbuf *b, const isosurf_allocator *allocator)
{
    b->data = NULL;
    b->len = b->cap = 0;
    b->allocator = allocator;
}

/* Makes room for n more bytes without a later copy; false when out of
 * memory or on size overflow. */
bool isosurf__growbuf_reserve(isosurf_growbuf *b, size_t n);
/* Appends n bytes; false when out of memory or on size overflow. */
bool isosurf__growbuf_push(isosurf_growbuf *b, const void *src, size_t n);
/* Gives the buffer to the caller (never NULL unless out of memory: an empty
 * buffer becomes a 1-byte allocation) and resets b. */
void *isosurf__growbuf_take(isosurf_growbuf *b);
void isosurf__growbuf_free(isosurf_growbuf *b);

/* Text helpers. Whitespace is space, tab, CR, LF, VT, FF. */
static inline bool isosurf_is_space(unsigned char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/* The next whitespace-separated token in [*pos, end): sets *tok and *len and
 * advances *pos past it. Returns false at the end of the data. */
bool isosurf__next_token(const char *data, size_t end, size_t *pos, const char **tok, size_t *len);
/* Case-insensitive comparison of a token with a NUL-terminated word. */
bool isosurf__token_is(const char *tok, size_t len, const char *word);
/* Parse a whole token as a number; false if it is not one (or has trailing
 * characters). Floats use strtof so "%.9g" output round-trips exactly. */
bool isosurf__parse_float(const char *tok, size_t len, float *out);
bool isosurf__parse_double(const char *tok, size_t len, double *out);
bool isosurf__parse_int64(const char *tok, size_t len, int64_t *out);
/* A token shortened for messages: writes at most 40 characters to buf. */
const char *isosurf__token_quote(const char *tok, size_t len, char buf[48]);

#endif /* ISOSURF_TEXT_TOKENS_H */
