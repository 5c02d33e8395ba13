/* cmd_view.c - `isosurf view MESH -o PAGE.html [--view V] [--color C]`: a
 * self-contained HTML page that shows the mesh in a browser with WebGL
 * (isosurf_write_html_view). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "render_opts.h"
#include "view_page.h"

typedef struct view_args {
    const char *mesh, *out;
    int quiet;
    isosurf_render_options render; /* --view and --color; --size is refused */
} view_args;

static int option_of(void *vc, cli_args *a, const char *arg)
{
    view_args *c = vc;
    if (strcmp(arg, "--size") == 0)
        return cli_usage_error("view", "--size: the page fills the browser window; "
                               "--size is for PNG pictures");
    int rc = cli_render_option(&c->render, a, arg);
    if (rc)
        return rc == 1 ? 0 : rc;
    if ((rc = cli_output_option(a, arg, &c->out, &c->quiet)) != 1)
        return rc;
    return cli_usage_error("view", "unknown option '%s'", arg);
}

int cli_cmd_view(int argc, char **argv)
{
    view_args c;
    memset(&c, 0, sizeof c);
    cli_args a;
    cli_args_init(&a, "view", argc, argv);
    int rc = cli_parse_command(&a, "MESH", &c.mesh, option_of, &c);
    if (rc >= 0)
        return rc;
    if (!c.mesh)
        return cli_usage_error("view", "missing MESH");
    if (!c.out)
        return cli_usage_error("view", "missing -o PAGE.html");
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
