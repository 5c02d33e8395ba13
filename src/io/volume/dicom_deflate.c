/*
 * dicom_deflate.c - the deflated transfer syntax (1.2.840.10008.1.2.1.99)
 * against the memory limit. DCMTK cannot leave the values of a deflated data
 * set in the file (the stream does not seek), so it inflates and holds all of
 * it while it parses the header: a file of a few hundred KiB that inflates to
 * gigabytes (a deflate bomb) costs that much before any size is known (issue
 * 34: 321 MB for a 4 x 4 x 1 image). With a limit, the data set is inflated
 * here first into a small buffer, only counting, and a file that inflates to
 * more than the limit is refused before DCMTK reads it.
 */
#ifdef ISOSURF_HAVE_DICOM

#include "dicom_deflate.h"

#include <string.h>
#include <zlib.h>

#define DEFLATED_UID "1.2.840.10008.1.2.1.99"
#define META_MAX 65536 /* bytes of the file read for its meta header */
#define CHUNK 65536

static unsigned u16le(const unsigned char *p)
{
    return (unsigned)p[0] | (unsigned)p[1] << 8;
}

static uint32_t u32le(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* Walks the meta header (group 0002, explicit VR little endian) in head[0, n)
 * from byte 132: 1 with *data_set at the first element after it when the
 * transfer syntax is the deflated one, else 0 (also where the meta header is
 * not what this walk expects: DCMTK then reads it and says so). */
static int deflated_data_set(const unsigned char *head, size_t n, uint64_t *data_set)
{
    size_t at = 132;
    int deflated = 0;
    while (at + 8 <= n && u16le(head + at) == 0x0002) {
        unsigned element = u16le(head + at + 2);
        const unsigned char *vr = head + at + 4;
        size_t len, value;
        int long_form = (vr[0] == 'O' && (vr[1] == 'B' || vr[1] == 'W' || vr[1] == 'F')) ||
                        (vr[0] == 'S' && vr[1] == 'Q') || (vr[0] == 'U' && vr[1] == 'T') ||
                        (vr[0] == 'U' && vr[1] == 'N');
        if (long_form) {
            if (at + 12 > n)
                return 0;
            len = u32le(head + at + 8);
            value = at + 12;
        } else {
            len = u16le(head + at + 6);
            value = at + 8;
        }
        if (len > n - value)
            return 0;
        if (element == 0x0010) {
            size_t l = len;
            while (l > 0 && (head[value + l - 1] == 0 || head[value + l - 1] == ' '))
                l--;
            deflated = l == strlen(DEFLATED_UID) && memcmp(head + value, DEFLATED_UID, l) == 0;
        }
        at = value + len;
    }
    *data_set = at;
    return deflated;
}

isosurf_status isosurf__dicom_check_deflated(const char *path, size_t limit, isosurf_error *err)
{
    if (!limit)
        return ISOSURF_OK;
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    static const isosurf_allocator none = {0};
    isosurf_allocator a = isosurf__allocator_resolve(&none);
    unsigned char *in = isosurf__alloc(&a, META_MAX), *out = isosurf__alloc(&a, CHUNK);
    z_stream z;
    memset(&z, 0, sizeof z);
    int z_open = 0;
    size_t got = 0;
    uint64_t pos = 0;
    if (!in || !out) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
        goto done;
    }
    st = isosurf__vol_file_read_at(&f, 0, in, META_MAX, &got, err);
    if (st || !deflated_data_set(in, got, &pos))
        goto done; /* not deflated: DCMTK holds only the header */
    if (inflateInit2(&z, -MAX_WBITS) != Z_OK) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot start zlib", path);
        goto done;
    }
    z_open = 1;
    uint64_t total = 0;
    for (;;) {
        st = isosurf__vol_file_read_at(&f, pos, in, META_MAX, &got, err);
        if (st || got == 0)
            break; /* the end (or a truncated stream: DCMTK's message) */
        pos += got;
        z.next_in = in;
        z.avail_in = (uInt)got;
        int r = Z_OK;
        while (z.avail_in > 0 && r == Z_OK) {
            z.next_out = out;
            z.avail_out = CHUNK;
            r = inflate(&z, Z_NO_FLUSH);
            total += CHUNK - z.avail_out;
            if (total > limit) {
                char b[32];
                st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                                   "%s: the deflated data set inflates to more than the memory "
                                   "limit of %s (a file of %llu bytes; DCMTK would hold all of it)",
                                   path, isosurf_format_bytes(limit, b),
                                   (unsigned long long)f.size);
                goto done;
            }
        }
        if (r != Z_OK)
            break; /* the stream's end, or corrupt: DCMTK reads it and says so */
    }
done:
    if (z_open)
        inflateEnd(&z);
    isosurf__free(&a, in);
    isosurf__free(&a, out);
    isosurf__vol_file_close(&f);
    return st;
}

#endif /* ISOSURF_HAVE_DICOM */
