/*
 * base64.h - base64 (RFC 4648, with padding) of 32-bit words as
 * little-endian bytes, streamed into an atomic file: how the browser viewer
 * embeds Float32 and Uint32 arrays in its page (html_view.c), and bytes.
 */
#ifndef ISOSURF_VIEW_BASE64_H
#define ISOSURF_VIEW_BASE64_H

#include "../io/common/file_io.h"

/* The encoded length of `count` words: 4 characters per 3 bytes, padded. */
size_t isosurf__base64_length(size_t count);

/* Writes the base64 of `count` 32-bit words at `words` (floats or
 * uint32_t), each as 4 little-endian bytes whatever the host's byte order,
 * into `f`. */
isosurf_status isosurf__base64_write_words(isosurf_atomic_file *f, const void *words,
                                          size_t count, isosurf_error *err);

/* Writes the base64 of `size` bytes (the page of a volume: its compressed
 * samples, volume_view.c) into `f`. */
isosurf_status isosurf__base64_write_bytes(isosurf_atomic_file *f, const void *bytes, size_t size,
                                          isosurf_error *err);

#endif /* ISOSURF_VIEW_BASE64_H */
