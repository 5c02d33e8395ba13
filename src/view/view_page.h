/*
 * view_page.h - what the two pages of the browser viewer share (html_view.c
 * writes a mesh's, volume_view.c a volume's): a template whose @NAME@ fields
 * are filled as the page is written, and text escaped for HTML and JSON.
 */
#ifndef ISOSURF_VIEW_PAGE_H
#define ISOSURF_VIEW_PAGE_H

#include "../io/common/file_io.h"

/* Writes the value of field `name` (`len` characters, the text between two
 * '@') into `f`; sets *known to 0 (and writes nothing) for a name that is
 * not a field, which is then copied as it is. */
typedef isosurf_status (*isosurf__view_field_fn)(isosurf_atomic_file *f, const char *name,
                                                 size_t len, void *user, int *known,
                                                 isosurf_error *err);

/* Writes `page_template` (`size` bytes) to `path` through an atomic file,
 * each @NAME@ (capitals and '_') replaced by `field`: a failure leaves
 * nothing behind. */
isosurf_status isosurf__view_write_page(const char *path, const unsigned char *page_template,
                                        size_t size, isosurf__view_field_fn field, void *user,
                                        isosurf_error *err);

/* Text for an HTML element or attribute. */
isosurf_status isosurf__view_html_text(isosurf_atomic_file *f, const char *s, isosurf_error *err);

/* A JSON string that is also safe inside <script>: '<' as \u003c, so no
 * "</script>" can end the element. */
isosurf_status isosurf__view_json_string(isosurf_atomic_file *f, const char *s,
                                         isosurf_error *err);

#endif /* ISOSURF_VIEW_PAGE_H */
