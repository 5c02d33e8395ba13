/*
 * xml_tags.c - the tag-by-tag XML scan of the VTK XML readers (vti.c,
 * vtu.c): xml_tags.h.
 */
#include "xml_tags.h"

#include <string.h>

/* Short reads come from the scan's window: a read of ISOSURF_XML_TAG_MAX
 * per tag went to the kernel every time, and a file of millions of tags
 * took minutes (issue 34). A tag longer than the first read is read again
 * whole. */
#define XML_SMALL_READ ((size_t)1024)

/* Up to n bytes at `at` into dst (fewer only at the end of the file). */
static isosurf_status scan_read(isosurf_xml_scan *s, uint64_t at, char *dst, size_t n, size_t *got,
                                isosurf_error *err)
{
    if (n > sizeof s->window)
        return isosurf__vol_file_read_at(&s->f, at, dst, n, got, err);
    uint64_t end = s->window_at + s->window_len;
    int at_eof = s->window_len < sizeof s->window; /* the window holds the file's end */
    if (at < s->window_at || at > end || (at + n > end && !at_eof) || s->window_len == 0) {
        isosurf_status st =
            isosurf__vol_file_read_at(&s->f, at, s->window, sizeof s->window, &s->window_len, err);
        if (st) {
            s->window_len = 0;
            return st;
        }
        s->window_at = at;
        end = at + s->window_len;
    }
    size_t have = (size_t)(end - at);
    *got = n < have ? n : have;
    memcpy(dst, s->window + (at - s->window_at), *got);
    return ISOSURF_OK;
}

/* Offset of the next `c` at or after *pos, or the file size if none. */
static isosurf_status find_char(isosurf_xml_scan *s, char c, uint64_t *at, isosurf_error *err)
{
    uint64_t p = s->pos;
    for (;;) {
        size_t got;
        isosurf_status st = scan_read(s, p, s->buf, XML_SMALL_READ, &got, err);
        if (st)
            return st;
        if (got == 0) {
            *at = s->f.size;
            return ISOSURF_OK;
        }
        const char *hit = memchr(s->buf, c, got);
        if (hit) {
            *at = p + (uint64_t)(hit - s->buf);
            return ISOSURF_OK;
        }
        p += got;
    }
}

/* The next element tag from s->pos (declarations and comments skipped);
 * t->name is empty at the end of the file. */
isosurf_status isosurf__xml_next_tag(isosurf_xml_scan *s, isosurf_xml_tag *t, isosurf_error *err)
{
    const char *path = s->f.path;
    for (;;) {
        memset(t, 0, sizeof *t);
        uint64_t at;
        isosurf_status st = find_char(s, '<', &at, err);
        if (st)
            return st;
        if (at >= s->f.size)
            return ISOSURF_OK;
        size_t got, want = XML_SMALL_READ;
        const char *close_seq, *gt;
        for (;;) {
            if ((st = scan_read(s, at, s->buf, want, &got, err)))
                return st;
            s->buf[got] = '\0';
            close_seq = strncmp(s->buf, "<!--", 4) == 0        ? "-->"
                        : s->buf[1] == '?' || s->buf[1] == '!' ? ">"
                                                               : NULL;
            gt = close_seq ? strstr(s->buf + 2, close_seq) : memchr(s->buf, '>', got);
            if (gt || got < want || want == ISOSURF_XML_TAG_MAX)
                break;
            want = ISOSURF_XML_TAG_MAX; /* a long tag: read it whole */
        }
        ISOSURF_RETURN_IF(!gt || memchr(s->buf, '\0', (size_t)(gt - s->buf)), err,
                          ISOSURF_ERR_FORMAT,
                          "%s: XML: the tag at byte %llu has no '>' within %zu bytes", path,
                          (unsigned long long)at, ISOSURF_XML_TAG_MAX);
        if (close_seq) {
            s->pos = at + (uint64_t)(gt - s->buf) + strlen(close_seq);
            continue;
        }
        s->pos = at + (uint64_t)(gt - s->buf) + 1;
        t->end = s->pos;
        char *p = s->buf + 1;
        *(char *)gt = '\0';
        if (gt > p && gt[-1] == '/')
            ((char *)gt)[-1] = '\0'; /* <name ... /> */
        if (*p == '/') {
            t->closing = 1;
            p++;
        }
        size_t n = strcspn(p, " \t\r\n");
        ISOSURF_RETURN_IF(n == 0 || n >= sizeof t->name, err, ISOSURF_ERR_FORMAT,
                          "%s: XML: bad tag name at byte %llu", path, (unsigned long long)at);
        memcpy(t->name, p, n);
        t->attrs = p + n;
        return ISOSURF_OK;
    }
}

/* Copies attribute `name`'s value into out; returns 1 if present, 0 if
 * not, -1 when the attribute list is malformed or the value too long. */
int isosurf__xml_get_attr(const char *attrs, const char *name, char *out, size_t cap)
{
    const char *p = attrs;
    size_t want = strlen(name);
    for (;;) {
        p += strspn(p, " \t\r\n");
        if (!*p)
            return 0;
        size_t n = strcspn(p, "= \t\r\n");
        const char *q = p + n;
        q += strspn(q, " \t\r\n");
        if (*q != '=')
            return -1;
        q++;
        q += strspn(q, " \t\r\n");
        if (*q != '"' && *q != '\'')
            return -1;
        const char *end = strchr(q + 1, *q);
        if (!end)
            return -1;
        if (n == want && strncmp(p, name, n) == 0) {
            size_t len = (size_t)(end - q - 1);
            if (len >= cap)
                return -1;
            memcpy(out, q + 1, len);
            out[len] = '\0';
            return 1;
        }
        p = end + 1;
    }
}

/* An attribute that must be well formed when present. */
isosurf_status isosurf__xml_attr(const char *path, const isosurf_xml_tag *t, const char *name,
                                 char *out, size_t cap, int *present, isosurf_error *err)
{
    int r = isosurf__xml_get_attr(t->attrs, name, out, cap);
    ISOSURF_RETURN_IF(r < 0, err, ISOSURF_ERR_FORMAT,
                      "%s: <%s>: the attributes are malformed or %s is too long", path, t->name,
                      name);
    *present = r;
    if (!r)
        out[0] = '\0';
    return ISOSURF_OK;
}

isosurf_status isosurf__xml_vtkfile_encoding(const char *path, const isosurf_xml_tag *t,
                                             int *big_endian, int *header_size, int *zlib,
                                             isosurf_error *err)
{
    char val[128];
    int have;
    isosurf_status st;
    if ((st = isosurf__xml_attr(path, t, "byte_order", val, sizeof val, &have, err)))
        return st;
    *big_endian = have && strcmp(val, "BigEndian") == 0;
    ISOSURF_RETURN_IF(have && !*big_endian && strcmp(val, "LittleEndian") != 0, err,
                      ISOSURF_ERR_FORMAT, "%s: byte_order '%s' is not LittleEndian or BigEndian",
                      path, val);
    if ((st = isosurf__xml_attr(path, t, "header_type", val, sizeof val, &have, err)))
        return st;
    *header_size = have && strcmp(val, "UInt64") == 0 ? 8 : 4;
    ISOSURF_RETURN_IF(have && *header_size == 4 && strcmp(val, "UInt32") != 0, err,
                      ISOSURF_ERR_FORMAT, "%s: header_type '%s' is not UInt32 or UInt64", path,
                      val);
    if ((st = isosurf__xml_attr(path, t, "compressor", val, sizeof val, &have, err)))
        return st;
    *zlib = have && val[0];
    ISOSURF_RETURN_IF(*zlib && strcmp(val, "vtkZLibDataCompressor") != 0, err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: compressor '%s' is not supported (vtkZLibDataCompressor is)", path, val);
    return ISOSURF_OK;
}

isosurf_status isosurf__xml_appended_start(isosurf_xml_scan *s, const isosurf_xml_tag *t,
                                           int *base64, uint64_t *base, isosurf_error *err)
{
    const char *path = s->f.path;
    char enc[64];
    int have;
    isosurf_status st = isosurf__xml_attr(path, t, "encoding", enc, sizeof enc, &have, err);
    if (st)
        return st;
    *base64 = have && strcmp(enc, "base64") == 0;
    ISOSURF_RETURN_IF(have && !*base64 && strcmp(enc, "raw") != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: AppendedData encoding '%s' is not raw or base64", path, enc);
    unsigned char c[64];
    size_t got;
    if ((st = isosurf__vol_file_read_at(&s->f, t->end, c, sizeof c, &got, err)))
        return st;
    size_t i = 0;
    while (i < got && (c[i] == ' ' || c[i] == '\t' || c[i] == '\r' || c[i] == '\n'))
        i++;
    ISOSURF_RETURN_IF(i == got || c[i] != '_', err, ISOSURF_ERR_FORMAT,
                      "%s: <AppendedData> is not followed by its '_' marker", path);
    *base = t->end + i + 1;
    return ISOSURF_OK;
}
