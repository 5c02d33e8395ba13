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
    "                       triangle: extract --labels, or a PLY it wrote), or\n"
    "                       attribute:NAME (a vertex attribute, extract --attribute;\n"
    "                       a vector's length; viridis, with a colour bar)\n";

static int parse_size(void *target, cli_args *a, const char *v)
{
    isosurf_render_options *o = target;
    int w, h, n = 0;
    if (sscanf(v, "%dx%d%n", &w, &h, &n) != 2 || v[n] != '\0' || w < 16 || h < 16 || w > 16384 ||
        h > 16384)
        return cli_usage_error(a->cmd, "--size: expected WxH (16..16384 each), got '%s'", v);
    o->width = w;
    o->height = h;
    return 0;
}

static int parse_view(void *target, cli_args *a, const char *v)
{
    isosurf_render_options *o = target;
    static const char *const names[] = {"iso", "front", "side", "top", "all"};
    for (int i = 0; i < 5; i++)
        if (strcmp(v, names[i]) == 0) {
            o->view = (isosurf_view)i;
            return 0;
        }
    return cli_usage_error(a->cmd, "--view: expected iso, front, side, top or all, got '%s'", v);
}

static int parse_color(void *target, cli_args *a, const char *v)
{
    isosurf_render_options *o = target;
    if (strcmp(v, "plain") == 0)
        o->color = ISOSURF_COLOR_PLAIN;
    else if (strcmp(v, "normal") == 0)
        o->color = ISOSURF_COLOR_NORMAL;
    else if (strcmp(v, "label") == 0)
        o->color = ISOSURF_COLOR_LABEL;
    else if (strncmp(v, "attribute:", 10) == 0 && v[10]) {
        o->color = ISOSURF_COLOR_ATTRIBUTE; /* the mesh's attribute (extract --attribute) */
        o->color_attribute = v + 10;
    } else
        return cli_usage_error(a->cmd, "--color: expected plain, normal, label or "
                               "attribute:NAME, got '%s'", v);
    return 0;
}

static const cli_option render_options[] = {
    CLI_OPT_VALUE("--size", NULL, parse_size),
    CLI_OPT_VALUE("--view", NULL, parse_view),
    CLI_OPT_VALUE("--color", NULL, parse_color),
};

cli_option_table cli_render_option_table(isosurf_render_options *o)
{
    cli_option_table t = CLI_OPTION_TABLE(render_options, o);
    return t;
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

static const cli_option picture_options[] = {
    CLI_OPT_OUTPUT(cli_picture_args),
    CLI_OPT_QUIET(cli_picture_args),
};

int cli_parse_picture_args(const char *cmd, int argc, char **argv, const char *out_name,
                           const cli_option_table *own, cli_picture_args *c)
{
    memset(c, 0, sizeof *c);
    cli_args a;
    cli_args_init(&a, cmd, argc, argv);
    cli_option_table tables[3], *t = tables;
    if (own)
        *t++ = *own;
    *t++ = cli_render_option_table(&c->render);
    *t++ = (cli_option_table)CLI_OPTION_TABLE(picture_options, c);
    int rc = cli_parse_command(&a, "MESH", &c->mesh, tables, (size_t)(t - tables));
    if (rc >= 0)
        return rc;
    if (!c->mesh)
        return cli_usage_error(cmd, "missing MESH");
    if (!c->out)
        return cli_usage_error(cmd, "missing -o %s", out_name);
    return -1;
}
