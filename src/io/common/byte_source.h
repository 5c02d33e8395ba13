/*
 * byte_source.h - a run of bytes in a file, read as they are or decoded
 * from base64 text (RFC 4648 alphabet, for VTK XML binary data), for the
 * decoding steps that do not fit the loader's one contiguous raw/gzip/ascii
 * run (zlib blocks, VTK data-array headers).
 *
 * Base64 reading: whitespace is skipped; '=' padding ends a group and a new
 * group may follow (VTK encodes a compressed array's header and its blocks
 * separately, so the text is several padded runs back to back: decoding
 * them in sequence gives the bytes of each run in order); '<' or the end of
 * the file ends the text; any other character is an error.
 */
#ifndef ISOSURF_BYTE_SOURCE_H
#define ISOSURF_BYTE_SOURCE_H

#include "volume_formats.h"

typedef struct isosurf_byte_source {
    isosurf_vol_file *f;
    uint64_t pos; /* next byte of the file to look at */
    int base64;
    /* base64 only: the file text buffered, and decoded bytes not yet handed out */
    unsigned char text[4096];
    size_t text_n, text_i;
    unsigned char out[3];
    unsigned out_n, out_i;
    int ended;         /* base64: '<' or the end of the file was reached */
    uint64_t produced; /* bytes handed out so far */
} isosurf_byte_source;

/* Reads from byte `pos` of an open file; as base64 text when `base64`. */
void isosurf__byte_source_init(isosurf_byte_source *s, isosurf_vol_file *f, uint64_t pos,
                              int base64);

/* Reads up to n bytes; *got < n only at the end of the data. Bad base64 is
 * FORMAT naming the file, the character and its offset. */
isosurf_status isosurf__byte_source_read(isosurf_byte_source *s, void *dst, size_t n, size_t *got,
                                        isosurf_error *err);

/* Reads exactly n bytes, or fails with FORMAT "<path>: <what>: the data ends
 * after G of N bytes". */
isosurf_status isosurf__byte_source_read_exact(isosurf_byte_source *s, void *dst, size_t n,
                                              const char *what, isosurf_error *err);

/* The most bytes `text_bytes` of file can hold in this source's encoding
 * (base64: 3 bytes per 4 characters). */
uint64_t isosurf__byte_source_capacity(int base64, uint64_t text_bytes);

/* Decodes base64 text in memory (same rules as the source; the end of `in`
 * ends the text) into out (cap bytes); *n_out is the decoded length. Returns
 * 0, or -1 on a bad character, a lone final character or a full `out`. */
int isosurf__base64_decode(const char *in, size_t n_in, unsigned char *out, size_t cap,
                          size_t *n_out);

#endif /* ISOSURF_BYTE_SOURCE_H */
