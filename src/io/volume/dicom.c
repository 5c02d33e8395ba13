/*
 * dicom.c - DICOM series: a folder of single-slice files (a CT or MR
 * series), or one file (a single slice, or a multi-frame image placed by
 * its top-level attributes). DCMTK reads each file's attributes and pixel
 * data through dicom_adapter.cpp; dicom_series.c sorts and checks the
 * slices; this file lists the folder, allocates the samples with the
 * caller's allocator, decodes each slice into its place, and keeps the
 * samples in their stored type with the bits outside BitsStored cleared
 * (sign-extended for signed data). RescaleSlope/Intercept become
 * value_scale/value_offset. Built with DCMTK (ISOSURF_HAVE_DICOM);
 * otherwise every DICOM input is UNSUPPORTED.
 *
 * In a folder: hidden files, DICOMDIR (by name or by its media storage
 * class) and subfolders are skipped; any other file must be a DICOM file of
 * the one series (a README or a second series is an error naming it: a
 * folder is read whole or not at all).
 */
#include "volume_formats.h"

#include "dicom_adapter.h"
#include "dicom_deflate.h"
#include "dicom_series.h"
#include "slice_folder.h"

#include <limits.h>
#include <string.h>

/* Compressed pixel data may decode to at most this many bytes per file byte. */
#define DICOM_MAX_RATIO 4096u

/* 1 when the file has the DICOM preamble and "DICM" at byte 128. */
int isosurf__dicom_sniff(const unsigned char *head, size_t n)
{
    return n >= 132 && memcmp(head + 128, "DICM", 4) == 0;
}

#ifndef ISOSURF_HAVE_DICOM

isosurf_status isosurf__dicom_read(const char *path, const isosurf_read_options *options,
                                  isosurf_volume_data *out, isosurf_error *err)
{
    (void)options;
    (void)out;
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                        "%s: DICOM: this build of isosurf has no DCMTK (libdcmtk-dev)", path);
}

#else

/* FORMAT naming the file unless it starts with the preamble and "DICM". */
static isosurf_status check_magic(const char *path, int in_folder, unsigned long long *size,
                                  isosurf_error *err)
{
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    *size = f.size;
    unsigned char head[132];
    size_t got = 0;
    st = isosurf__vol_file_read_at(&f, 0, head, sizeof head, &got, err);
    isosurf__vol_file_close(&f);
    if (st)
        return st;
    ISOSURF_RETURN_IF(!isosurf__dicom_sniff(head, got), err, ISOSURF_ERR_FORMAT,
                      "%s: not a DICOM file (no \"DICM\" after the 128-byte preamble%s)%s", path,
                      got < 132 ? ": the file is shorter than 132 bytes" : "",
                      in_folder ? "; a folder is read whole: move other files out of it" : "");
    return ISOSURF_OK;
}

/* Clears the bits outside BitsStored (after the shift by HighBit + 1 -
 * BitsStored) and sign-extends signed values, in place. */
static void fix_bits(void *buf, size_t count, const isosurf_dicom_geometry *g)
{
    size_t size = isosurf_dtype_size(g->dtype);
    if (g->shift == 0 && g->bits_stored == 8 * size)
        return;
    uint32_t mask = g->bits_stored >= 32 ? 0xffffffffu : (1u << g->bits_stored) - 1;
    uint32_t sign = 1u << (g->bits_stored - 1);
    unsigned char *p = buf;
    for (size_t i = 0; i < count; i++, p += size) {
        uint32_t v = 0;
        if (size == 1)
            v = p[0];
        else if (size == 2) {
            uint16_t t;
            memcpy(&t, p, 2);
            v = t;
        } else
            memcpy(&v, p, 4);
        v = (v >> g->shift) & mask;
        if (g->is_signed && (v & sign))
            v |= ~mask;
        if (size == 1)
            p[0] = (unsigned char)v;
        else if (size == 2) {
            uint16_t t = (uint16_t)v;
            memcpy(p, &t, 2);
        } else
            memcpy(p, &v, 4);
    }
}

typedef struct dicom_files {
    isosurf_slice_list list; /* the folder's files, or the one file */
    isosurf_dicom_header *headers;
    size_t *order;
} dicom_files;

static void files_free(dicom_files *f)
{
    isosurf__free(&f->list.allocator, f->headers);
    isosurf__free(&f->list.allocator, f->order);
    isosurf__slice_list_free(&f->list);
}

/* The list of files: the folder's, or `path` alone. */
static isosurf_status list_files(const char *path, const isosurf_allocator *allocator,
                                 isosurf_slice_list *l, isosurf_error *err)
{
    if (isosurf__is_directory(path))
        return isosurf__slice_folder_list(path, allocator, l, err);
    memset(l, 0, sizeof *l);
    l->allocator = isosurf__allocator_resolve(allocator);
    l->paths = isosurf__alloc(&l->allocator, sizeof *l->paths);
    size_t n = strlen(path) + 1;
    char *s = l->paths ? isosurf__alloc(&l->allocator, n) : NULL;
    if (!s) {
        isosurf__free(&l->allocator, l->paths);
        l->paths = NULL;
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    }
    memcpy(s, path, n);
    l->paths[0] = s;
    l->count = 1;
    return ISOSURF_OK;
}

/* Reads every header; drops DICOMDIR files found by their content. */
static isosurf_status read_headers(const char *path, size_t max_bytes, dicom_files *f,
                                   isosurf_error *err)
{
    int in_folder = isosurf__is_directory(path);
    isosurf_slice_list *l = &f->list;
    f->headers = isosurf__calloc(&l->allocator, l->count, sizeof *f->headers);
    f->order = isosurf__calloc(&l->allocator, l->count, sizeof *f->order);
    ISOSURF_RETURN_IF(!f->headers || !f->order, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: out of memory for %zu DICOM headers", path, l->count);
    size_t kept = 0;
    for (size_t i = 0; i < l->count; i++) {
        unsigned long long size = 0;
        isosurf_status st = check_magic(l->paths[i], in_folder, &size, err);
        if (st)
            return st;
        /* a deflated data set DCMTK would hold whole: within the limit */
        if ((st = isosurf__dicom_check_deflated(l->paths[i], max_bytes, err)) != ISOSURF_OK)
            return st;
        char msg[384];
        st = isosurf__dicom_read_header(l->paths[i], &f->headers[kept], msg, sizeof msg);
        ISOSURF_RETURN_IF(st, err, st, "%s: %s", l->paths[i], msg);
        f->headers[kept].file_size = size;
        if (f->headers[kept].is_dicomdir && l->count > 1) {
            isosurf__free(&l->allocator, l->paths[i]);
            l->paths[i] = NULL;
            continue;
        }
        ISOSURF_RETURN_IF(f->headers[kept].is_dicomdir, err, ISOSURF_ERR_FORMAT,
                          "%s: a DICOMDIR (the index of a DICOM medium), not an image: give "
                          "the folder of one series",
                          l->paths[i]);
        if (kept != i) {
            l->paths[kept] = l->paths[i];
            l->paths[i] = NULL;
        }
        kept++;
    }
    l->count = kept;
    ISOSURF_RETURN_IF(kept == 0, err, ISOSURF_ERR_FORMAT, "%s: no DICOM images in the folder",
                      path);
    return ISOSURF_OK;
}

static isosurf_status read_samples(const char *path, const isosurf_read_options *o,
                                   dicom_files *f, const isosurf_dicom_geometry *g,
                                   isosurf_volume_data *out, isosurf_error *err)
{
    size_t bytes;
    isosurf_status st = isosurf__vol_byte_count(path, "DICOM dims", g->dims, g->dtype, &bytes, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(o->max_bytes && bytes > o->max_bytes, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: dims %zu x %zu x %zu %s: the samples need %zu bytes, more than the "
                      "memory limit of %zu bytes",
                      path, g->dims[0], g->dims[1], g->dims[2], isosurf_dtype_name(g->dtype),
                      bytes, o->max_bytes);
    /* Before allocating: uncompressed frames must fit in their files, and
     * compressed ones within DICOM_MAX_RATIO (run-length and JPEG-LS codes
     * shrink flat images far, but not without bound). */
    for (size_t i = 0; i < f->list.count; i++) {
        const isosurf_dicom_header *h = &f->headers[i];
        unsigned long long need = bytes / f->list.count, room = h->file_size;
        if (h->compressed)
            room = room > ULLONG_MAX / DICOM_MAX_RATIO ? ULLONG_MAX : room * DICOM_MAX_RATIO;
        ISOSURF_RETURN_IF(need > room, err, ISOSURF_ERR_FORMAT,
                          "%s: %u x %u x %ld frame(s) of %u bits need %llu bytes, more than a "
                          "%sfile of %llu bytes can hold",
                          f->list.paths[i], h->columns, h->rows, h->frames, h->bits_allocated,
                          need, h->compressed ? "compressed " : "", h->file_size);
    }
    isosurf_allocator a = isosurf__allocator_resolve(o->allocator);
    unsigned char *buf = isosurf__alloc(&a, bytes);
    ISOSURF_RETURN_IF(!buf, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: cannot allocate %zu bytes for the samples", path, bytes);
    size_t files = f->list.count, per_file = bytes / files;
    for (size_t k = 0; k < files && !st; k++) {
        const char *name = f->list.paths[f->order[k]];
        char msg[384];
        st = isosurf__dicom_read_pixels(name, buf + k * per_file, per_file, msg, sizeof msg);
        if (st)
            st = isosurf__fail(err, st, "%s: %s", name, msg);
    }
    if (st) {
        isosurf__free(&a, buf);
        return st;
    }
    fix_bits(buf, bytes / isosurf_dtype_size(g->dtype), g);
    out->data = buf;
    out->data_size = bytes;
    out->allocator = a;
    isosurf_volume_init(&out->view, buf, g->dtype, g->dims[0], g->dims[1], g->dims[2]);
    for (int i = 0; i < 3; i++) {
        out->view.spacing[i] = g->spacing[i];
        out->view.origin[i] = g->origin[i];
        for (int j = 0; j < 3; j++)
            out->direction[i][j] = g->direction[i][j];
    }
    out->view.value_scale = g->value_scale;
    out->view.value_offset = g->value_offset;
    out->space = g->space;
    return ISOSURF_OK;
}

isosurf_status isosurf__dicom_read(const char *path, const isosurf_read_options *o,
                                  isosurf_volume_data *out, isosurf_error *err)
{
    dicom_files f;
    memset(&f, 0, sizeof f);
    isosurf_status st = list_files(path, o->allocator, &f.list, err);
    if (st)
        return st;
    isosurf_dicom_geometry g;
    st = read_headers(path, o->max_bytes, &f, err);
    if (!st)
        st = isosurf__dicom_assemble(f.headers, (const char *const *)f.list.paths, f.list.count,
                                    o->allocator, f.order, &g, err);
    if (!st)
        st = read_samples(path, o, &f, &g, out, err);
    files_free(&f);
    return st;
}

#endif /* ISOSURF_HAVE_DICOM */
