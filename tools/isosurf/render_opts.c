/* render_opts.c - parsing and running the render options (render_opts.h). */
#include "render_opts.h"

#include "cli.h"

#include <stdio.h>
#include <string.h>

const char cli_render_help[] =
    "  --size WxH           image size in pixels (default 1024x768; 16..16384 each)\n"
    "  --view V             iso (default), front, side, top, or all (a 2x2 sheet)\n"
    "  --color C            plain (default), normal (the world normal as RGB) or label\n"
    "                       (each label its own colour, by the label inside each\n"
    "                       triangle: extract --labels, or a PLY it wrote)\n";

int cli_render_option(isosurf_render_options *o, cli_args *a, const char *opt)
{
    int size = strcmp(opt, "--size") == 0, view = strcmp(opt, "--view") == 0;
    int color = strcmp(opt, "--color") == 0;
    if (!size && !view && !color)
        return 0;
    const char *v = cli_args_value(a);
    if (!v)
        return CLI_USAGE;
    if (size) {
        int w, h, n = 0;
        if (sscanf(v, "%dx%d%n", &w, &h, &n) != 2 || v[n] != '\0' || w < 16 || h < 16 ||
            w > 16384 || h > 16384)
            return cli_usage_error(a->cmd, "--size: expected WxH (16..16384 each), got '%s'", v);
        o->width = w;
        o->height = h;
        return 1;
    }
    if (view) {
        static const char *const names[] = {"iso", "front", "side", "top", "all"};
        for (int i = 0; i < 5; i++)
            if (strcmp(v, names[i]) == 0) {
                o->view = (isosurf_view)i;
                return 1;
            }
        return cli_usage_error(a->cmd, "--view: expected iso, front, side, top or all, got '%s'",
                               v);
    }
    if (strcmp(v, "plain") == 0)
        o->color = ISOSURF_COLOR_PLAIN;
    else if (strcmp(v, "normal") == 0)
        o->color = ISOSURF_COLOR_NORMAL;
    else if (strcmp(v, "label") == 0)
        o->color = ISOSURF_COLOR_LABEL;
    else
        return cli_usage_error(a->cmd, "--color: expected plain, normal or label, got '%s'", v);
    return 1;
}

int cli_render_png(const isosurf_mesh *mesh, const isosurf_render_options *o, const char *png)
{
    isosurf_image img;
    isosurf_error err = {0};
    if (isosurf_render(mesh, o, &img, &err) != ISOSURF_OK)
        return cli_fail_error(png, &err);
    isosurf_status st = isosurf_write_png(png, &img, &err);
    isosurf_image_free(&img);
    return st == ISOSURF_OK ? 0 : cli_fail_error(png, &err);
}
