/* view_page.c - the browser page of `view` and `extract --view-html`
 * (view_page.h). */
#include "view_page.h"

#include "cli.h"

#include <string.h>

int cli_check_view_html_name(const char *cmd, const char *opt, const char *page,
                             const isosurf_render_options *o)
{
    if (!cli_ends_with(page, ".html") && !cli_ends_with(page, ".htm"))
        return cli_usage_error(cmd, "%s: the viewer is written as an HTML page; name it .html, "
                               "got '%s'", opt, page);
    if (o->view == ISOSURF_VIEW_ALL)
        return cli_usage_error(cmd, "--view all: the page shows one view at a time; use iso, "
                               "front, side or top");
    return 0;
}

int cli_write_view_html(const isosurf_mesh *mesh, const char *mesh_path,
                        const isosurf_render_options *o, const char *page)
{
    const char *slash = strrchr(mesh_path, '/');
    isosurf_html_view_options v = {o->view, o->color, slash ? slash + 1 : mesh_path,
                                   o->triangle_labels};
    isosurf_error err = {0};
    if (isosurf_write_html_view(page, mesh, &v, &err) != ISOSURF_OK)
        return cli_fail_error(page, &err);
    return 0;
}
