/* cmd_render.c - `isosurf render MESH -o OUT.png [--size WxH] [--view V]
 * [--color C]`: a shaded picture of a mesh file (isosurf_render). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "render_opts.h"

int cli_cmd_render(int argc, char **argv)
{
    cli_picture_args c;
    int rc = cli_parse_picture_args("render", argc, argv, "OUT.png", NULL, &c);
    if (rc >= 0)
        return rc;
    if (!cli_ends_with(c.out, ".png"))
        return cli_usage_error("render", "-o: the picture is written as PNG; name it .png, got "
                               "'%s'", c.out);
    isosurf_label_mesh lm; /* the label pairs of a label PLY, if any */
    isosurf_error err = {0};
    double t0 = cli_now();
    if (isosurf_read_label_mesh(c.mesh, NULL, &lm, &err) != ISOSURF_OK)
        return cli_fail_error(c.mesh, &err);
    if (c.render.color == ISOSURF_COLOR_LABEL && !lm.triangle_labels) {
        isosurf_label_mesh_free(&lm);
        return cli_fail("%s: --color label: the mesh has no per-triangle labels (write one "
                        "with `isosurf extract LABELS --labels -o OUT.ply`)", c.mesh);
    }
    c.render.triangle_labels = lm.triangle_labels;
    rc = cli_render_png(&lm.mesh, &c.render, c.out);
    if (!rc && !c.quiet)
        fprintf(stderr, "isosurf: %s -> %s: %zu triangles, %.3f s\n", c.mesh, c.out,
                lm.mesh.triangle_count, cli_now() - t0);
    isosurf_label_mesh_free(&lm);
    return cli_finish_stdout(rc);
}
