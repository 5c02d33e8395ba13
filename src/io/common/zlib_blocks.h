/*
 * zlib_blocks.h - zlib streams (RFC 1950) of known compressed size that
 * must inflate to exactly a known size: MetaImage CompressedData (one
 * stream) and VTK XML vtkZLibDataCompressor data (one stream per block).
 *
 * The inflater never writes past the caller's buffer and never reads past
 * the declared compressed bytes, so a lying size is an error, not an
 * overrun: more output than declared, less output, a stream that ends
 * before its compressed bytes do (unless the caller allows trailing bytes)
 * and corrupt data are each FORMAT with a message naming the file.
 */
#ifndef ISOSURF_ZLIB_BLOCKS_H
#define ISOSURF_ZLIB_BLOCKS_H

#include "byte_source.h"

/* Inflates one zlib stream held in the next `compressed` bytes of `src`
 * into out[0..out_size), which it must fill exactly. `what` names the
 * stream in messages ("block 3"). With `allow_trailing`, bytes after the
 * stream's end within `compressed` are ignored. Scratch memory (zlib's
 * state, a 16 KiB input buffer) comes from `allocator`. */
isosurf_status isosurf__zlib_inflate_exact(isosurf_byte_source *src, uint64_t compressed,
                                          void *out, size_t out_size, int allow_trailing,
                                          const char *what, const isosurf_allocator *allocator,
                                          isosurf_error *err);

/* Deflate's largest expansion (about 1032:1, the same bound as gzip's):
 * a header claiming more than this from `compressed` bytes is lying. */
uint64_t isosurf__zlib_max_inflated(uint64_t compressed);

#endif /* ISOSURF_ZLIB_BLOCKS_H */
