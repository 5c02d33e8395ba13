/* cmd_view.c - `isosurf view MESH -o PAGE.html [--view V] [--color C]`: a
 * self-contained HTML page that shows the mesh in a browser with WebGL
 * (isosurf_write_html_view). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "render_opts.h"
#include "view_page.h"

/* --size is refused before its value is read: the page has no fixed size. */
static int refuse_size(void *target, cli_args *a, const char *v)
{
    (void)target;
    (void)a;
    (void)v;
    return cli_usage_error("view", "--size: the page fills the browser window; "
                           "--size is for PNG pictures");
}

static const cli_option view_options[] = {
    CLI_OPT_REFUSE("--size", refuse_size),
};

int cli_cmd_view(int argc, char **argv)
{
    cli_picture_args c; /* --view and --color; --size is refused */
    cli_option_table own = CLI_OPTION_TABLE(view_options, NULL);
    int rc = cli_parse_picture_args("view", argc, argv, "PAGE.html", &own, &c);
    if (rc >= 0)
        return rc;
    if ((rc = cli_check_view_html_name("view", "-o", c.out, &c.render)) != 0)
        return rc;
    isosurf_mesh mesh;
    isosurf_error err = {0};
    double t0 = cli_now();
    if (isosurf_read_mesh(c.mesh, ISOSURF_MESH_FORMAT_AUTO, NULL, &mesh, &err) != ISOSURF_OK)
        return cli_fail_error(c.mesh, &err);
    rc = cli_write_view_html(&mesh, c.mesh, &c.render, c.out);
    if (!rc && !c.quiet)
        fprintf(stderr, "isosurf: %s -> %s: %zu vertices, %zu triangles, %.3f s\n", c.mesh,
                c.out, mesh.vertex_count, mesh.triangle_count, cli_now() - t0);
    isosurf_mesh_free(&mesh);
    return cli_finish_stdout(rc);
}
