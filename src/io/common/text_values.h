/*
 * text_values.h - numbers in text headers (MetaImage, VTK legacy, VTK XML):
 * whitespace-separated lists of integers or reals, parsed strictly (every
 * token must be a whole number; nothing else may follow), in the "C"
 * locale's number format.
 */
#ifndef ISOSURF_TEXT_VALUES_H
#define ISOSURF_TEXT_VALUES_H

#include "volume_formats.h"

#include <stddef.h>
#include <stdint.h>

/* Parses up to `max` whitespace-separated reals from s. Returns how many
 * there were, or -1 when a token is not a number or there are more than max. */
int isosurf__text_reals(const char *s, double *v, int max);

/* The same for decimal integers (optional sign). Returns -1 on a bad token
 * or too many; -2 when a value does not fit in int64_t. */
int isosurf__text_ints(const char *s, int64_t *v, int max);

/* Copies s into out (cap bytes) without leading and trailing whitespace;
 * truncates when too long. */
void isosurf__text_trim_copy(char *out, size_t cap, const char *s, size_t n);

/* 1 if a equals b ignoring ASCII case. */
int isosurf__text_ieq(const char *a, const char *b);

/* The next line of text[*pos..n) into line[0..cap) without its "\n" or
 * "\r\n"; *pos moves past it. Returns the line's length, -1 at the end of
 * the text, -2 when the line is cap bytes or longer or holds a NUL byte. */
long isosurf__text_next_line(const char *text, size_t n, size_t *pos, char *line, size_t cap);

/* Reads the first min(file size, max) bytes of `path` into a NUL-terminated
 * buffer from `allocator` (free with isosurf__free); *whole says whether
 * that is the whole file. */
isosurf_status isosurf__text_read_head(const char *path, const isosurf_allocator *allocator,
                                      size_t max, char **text, size_t *n, int *whole,
                                      isosurf_error *err);

#endif /* ISOSURF_TEXT_VALUES_H */
