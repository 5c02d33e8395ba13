/*
 * view_page.h - what `view` and `extract --view-html` share: the checks on
 * the page's name and options, and writing the page (isosurf_write_html_view)
 * from the render options --view and --color.
 */
#ifndef ISOSURF_CLI_VIEW_PAGE_H
#define ISOSURF_CLI_VIEW_PAGE_H

#include <isosurf.h>

/* A usage error (CLI_USAGE, after the message) when `page`, given with
 * option `opt` of command `cmd`, is not named .html/.htm or the view is
 * `all`; else 0. */
int cli_check_view_html_name(const char *cmd, const char *opt, const char *page,
                             const isosurf_render_options *o);

/* Writes the page for `mesh`, titled with the file name of `mesh_path`;
 * 0 or CLI_FAIL after printing. */
int cli_write_view_html(const isosurf_mesh *mesh, const char *mesh_path,
                        const isosurf_render_options *o, const char *page);

#endif /* ISOSURF_CLI_VIEW_PAGE_H */
