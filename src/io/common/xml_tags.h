/*
 * xml_tags.h - the VTK XML readers' scan of a file tag by tag (vti.c for
 * ImageData, src/io/unstructured/vtu.c for UnstructuredGrid), with bounded
 * reads: text between tags (inline data) is skipped by looking for the
 * next '<', declarations and comments are skipped, and the caller stops at
 * the AppendedData marker, so raw appended bytes are never taken for
 * markup. Entities and CDATA are not expanded (VTK writes neither in the
 * attributes these readers use).
 */
#ifndef ISOSURF_XML_TAGS_H
#define ISOSURF_XML_TAGS_H

#include "volume_formats.h"

#define ISOSURF_XML_TAG_MAX ((size_t)1 << 16)

typedef struct isosurf_xml_tag {
    char name[64];
    const char *attrs; /* inside the tag buffer, NUL-terminated */
    int closing;       /* </name> */
    uint64_t end;      /* file offset just after '>' */
} isosurf_xml_tag;

typedef struct isosurf_xml_scan {
    isosurf_vol_file f;
    char *buf; /* ISOSURF_XML_TAG_MAX + 1 bytes */
    uint64_t pos;
    /* The bytes [window_at, window_at + window_len) of the file: short reads
     * are served from here (zeroed with the struct: empty). */
    char window[16384];
    uint64_t window_at;
    size_t window_len;
} isosurf_xml_scan;

/* The next element tag from s->pos (declarations and comments skipped);
 * t->name is empty at the end of the file. */
isosurf_status isosurf__xml_next_tag(isosurf_xml_scan *s, isosurf_xml_tag *t, isosurf_error *err);

/* Copies attribute `name`'s value into out; returns 1 if present, 0 if
 * not, -1 when the attribute list is malformed or the value too long. */
int isosurf__xml_get_attr(const char *attrs, const char *name, char *out, size_t cap);

/* An attribute that must be well formed when present (FORMAT otherwise,
 * naming `path` and the tag); *present says whether it is. */
isosurf_status isosurf__xml_attr(const char *path, const isosurf_xml_tag *t, const char *name,
                                 char *out, size_t cap, int *present, isosurf_error *err);

/* <VTKFile>'s byte_order (LittleEndian by default), header_type (UInt32
 * or UInt64: *header_size 4 or 8) and compressor (none, or
 * vtkZLibDataCompressor: *zlib 1); FORMAT or UNSUPPORTED naming `path`. */
isosurf_status isosurf__xml_vtkfile_encoding(const char *path, const isosurf_xml_tag *t,
                                             int *big_endian, int *header_size, int *zlib,
                                             isosurf_error *err);

/* For the tag <AppendedData> just read: its encoding (raw, or base64:
 * *base64 1) and the file offset just after its '_' marker. */
isosurf_status isosurf__xml_appended_start(isosurf_xml_scan *s, const isosurf_xml_tag *t,
                                           int *base64, uint64_t *base, isosurf_error *err);

#endif /* ISOSURF_XML_TAGS_H */
