/*
 * vtk_data.c - the bytes of one VTK XML binary data array (format="binary"
 * inline base64, or format="appended" raw or base64), after the VTK file
 * format documentation ("VTK File Formats", the XML binary and appended
 * sections; vtkZLibDataCompressor).
 *
 * Every array starts with a header of words (UInt32 or UInt64, the file's
 * header_type, in the file's byte_order):
 *   uncompressed: [byte count]                                then the bytes;
 *   zlib:         [blocks][block size][last block size][compressed size]*blocks
 *                                                             then the blocks,
 * each block a zlib stream inflating to the block size (the last one to the
 * last block size, or to the block size when that is 0). The header is
 * checked against the samples' size and against the bytes the file can
 * still hold before the samples are allocated.
 */
#include "byte_source.h"
#include "zlib_blocks.h"

#include <string.h>

typedef struct vtk_header {
    uint64_t blocks, block_size, last_size;
    uint64_t *compressed; /* per block (zlib only), from the allocator */
    uint64_t compressed_total;
} vtk_header;

/* Bytes the source can still produce at most, from where it has read to. */
static uint64_t source_left(const isosurf_byte_source *s)
{
    uint64_t text_pos = s->base64 ? s->pos - (s->text_n - s->text_i) : s->pos;
    uint64_t text_left = s->f->size > text_pos ? s->f->size - text_pos : 0;
    return isosurf__byte_source_capacity(s->base64, text_left) + (s->out_n - s->out_i);
}

static isosurf_status read_word(isosurf_byte_source *s, const isosurf_vol_layout *L, uint64_t *v,
                                const char *what, isosurf_error *err)
{
    unsigned char b[8];
    int n = L->vtk_header_size;
    isosurf_status st = isosurf__byte_source_read_exact(s, b, (size_t)n, what, err);
    if (st)
        return st;
    *v = 0;
    for (int i = 0; i < n; i++)
        *v |= (uint64_t)b[L->big_endian ? n - 1 - i : i] << (8 * i);
    return ISOSURF_OK;
}

/* Reads and checks the header; `with_sizes` also reads the per-block sizes. */
static isosurf_status read_header(isosurf_byte_source *s, const isosurf_vol_layout *L,
                                  size_t bytes, const isosurf_allocator *a, vtk_header *h,
                                  isosurf_error *err)
{
    const char *path = L->header_path;
    memset(h, 0, sizeof *h);
    isosurf_status st;
    if (!L->vtk_zlib) {
        uint64_t count;
        if ((st = read_word(s, L, &count, "data array header", err)))
            return st;
        ISOSURF_RETURN_IF(count != bytes, err, ISOSURF_ERR_FORMAT,
                          "%s: data array header: %llu bytes, but the extent and type need %zu",
                          path, (unsigned long long)count, bytes);
        ISOSURF_RETURN_IF(count > source_left(s), err, ISOSURF_ERR_FORMAT,
                          "%s: data array needs %llu bytes but the file holds at most %llu after "
                          "its header",
                          path, (unsigned long long)count, (unsigned long long)source_left(s));
        return ISOSURF_OK;
    }
    if ((st = read_word(s, L, &h->blocks, "zlib block header", err)) ||
        (st = read_word(s, L, &h->block_size, "zlib block header", err)) ||
        (st = read_word(s, L, &h->last_size, "zlib block header", err)))
        return st;
    ISOSURF_RETURN_IF(h->blocks == 0 || h->block_size == 0, err, ISOSURF_ERR_FORMAT,
                      "%s: zlib block header: %llu blocks of %llu bytes hold no samples", path,
                      (unsigned long long)h->blocks, (unsigned long long)h->block_size);
    ISOSURF_RETURN_IF(h->last_size > h->block_size, err, ISOSURF_ERR_FORMAT,
                      "%s: zlib block header: the last block of %llu bytes is larger than the "
                      "block size %llu",
                      path, (unsigned long long)h->last_size, (unsigned long long)h->block_size);
    uint64_t last = h->last_size ? h->last_size : h->block_size;
    ISOSURF_RETURN_IF(
        h->blocks - 1 > (UINT64_MAX - last) / h->block_size ||
            (h->blocks - 1) * h->block_size + last != bytes,
        err, ISOSURF_ERR_FORMAT,
        "%s: zlib block header: %llu blocks of %llu bytes (last %llu) do not make the %zu bytes "
        "the extent and type need",
        path, (unsigned long long)h->blocks, (unsigned long long)h->block_size,
        (unsigned long long)h->last_size, bytes);
    /* The sizes list must fit in the file before it is allocated. */
    ISOSURF_RETURN_IF(h->blocks > source_left(s) / (uint64_t)L->vtk_header_size, err,
                      ISOSURF_ERR_FORMAT,
                      "%s: zlib block header: %llu blocks, more than the file can list", path,
                      (unsigned long long)h->blocks);
    h->compressed = isosurf__alloc(a, (size_t)h->blocks * sizeof *h->compressed);
    ISOSURF_RETURN_IF(!h->compressed, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: out of memory for %llu zlib block sizes", path,
                      (unsigned long long)h->blocks);
    for (uint64_t b = 0; b < h->blocks; b++) {
        if ((st = read_word(s, L, &h->compressed[b], "zlib block header", err)))
            return st;
        uint64_t out = b + 1 == h->blocks ? last : h->block_size;
        ISOSURF_RETURN_IF(out > isosurf__zlib_max_inflated(h->compressed[b]), err,
                          ISOSURF_ERR_FORMAT,
                          "%s: zlib block %llu: %llu bytes cannot inflate from %llu compressed "
                          "bytes",
                          path, (unsigned long long)b, (unsigned long long)out,
                          (unsigned long long)h->compressed[b]);
        ISOSURF_RETURN_IF(h->compressed[b] > UINT64_MAX - h->compressed_total, err,
                          ISOSURF_ERR_FORMAT, "%s: zlib block sizes overflow", path);
        h->compressed_total += h->compressed[b];
    }
    ISOSURF_RETURN_IF(h->compressed_total > source_left(s), err, ISOSURF_ERR_FORMAT,
                      "%s: zlib blocks: %llu compressed bytes declared but the file holds at most "
                      "%llu after the header",
                      path, (unsigned long long)h->compressed_total,
                      (unsigned long long)source_left(s));
    return ISOSURF_OK;
}

/* Reads and checks the array's header; then, when buf is not NULL, the
 * samples into buf. */
static isosurf_status vtk_data(isosurf_vol_file *f, uint64_t pos, const isosurf_vol_layout *L,
                               void *buf, size_t bytes, const isosurf_allocator *allocator,
                               isosurf_error *err)
{
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    isosurf_byte_source s;
    isosurf__byte_source_init(&s, f, pos, L->vtk_base64);
    vtk_header h;
    isosurf_status st = read_header(&s, L, bytes, &a, &h, err);
    if (!st && buf && !L->vtk_zlib)
        st = isosurf__byte_source_read_exact(&s, buf, bytes, "data array", err);
    unsigned char *out = buf;
    for (uint64_t b = 0; !st && buf && L->vtk_zlib && b < h.blocks; b++) {
        size_t size = b + 1 == h.blocks && h.last_size ? (size_t)h.last_size : (size_t)h.block_size;
        char what[48];
        snprintf(what, sizeof what, "zlib block %llu", (unsigned long long)b);
        st = isosurf__zlib_inflate_exact(&s, h.compressed[b], out, size, 0, what, &a, err);
        out += size;
    }
    isosurf__free(&a, h.compressed);
    return st;
}

isosurf_status isosurf__vtk_data_check(isosurf_vol_file *f, uint64_t pos,
                                      const isosurf_vol_layout *L, size_t bytes,
                                      const isosurf_allocator *allocator, isosurf_error *err)
{
    return vtk_data(f, pos, L, NULL, bytes, allocator, err);
}

isosurf_status isosurf__vtk_data_read(isosurf_vol_file *f, uint64_t pos,
                                     const isosurf_vol_layout *L, void *buf, size_t bytes,
                                     const isosurf_allocator *allocator, isosurf_error *err)
{
    return vtk_data(f, pos, L, buf, bytes, allocator, err);
}
