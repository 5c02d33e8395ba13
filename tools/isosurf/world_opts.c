/* world_opts.c - --space, --world-convention and info's orientation (see
 * world_opts.h). */
#include "world_opts.h"

#include "cli.h"

#include <string.h>

static int parse_space(void *target, cli_args *a, const char *v)
{
    cli_world_options *o = target;
    if (strcmp(v, "world") != 0 && strcmp(v, "index") != 0)
        return cli_usage_error(a->cmd, "--space: expected world or index, got '%s'", v);
    o->index = strcmp(v, "index") == 0;
    return 0;
}

static int parse_convention(void *target, cli_args *a, const char *v)
{
    cli_world_options *o = target;
    if (strcmp(v, "lps") == 0 || strcmp(v, "LPS") == 0)
        o->convention = ISOSURF_SPACE_LPS;
    else if (strcmp(v, "ras") == 0 || strcmp(v, "RAS") == 0)
        o->convention = ISOSURF_SPACE_RAS;
    else
        return cli_usage_error(a->cmd, "--world-convention: expected lps or ras, got '%s'", v);
    return 0;
}

static const cli_option world_options[] = {
    CLI_OPT_VALUE("--space", NULL, parse_space),
    CLI_OPT_VALUE("--world-convention", NULL, parse_convention),
};

cli_option_table cli_world_option_table(cli_world_options *o)
{
    cli_option_table t = CLI_OPTION_TABLE(world_options, o);
    return t;
}

isosurf_space cli_world_convention(const cli_world_options *o, isosurf_mesh_format format)
{
    if (o->convention != ISOSURF_SPACE_UNKNOWN)
        return o->convention;
    return format == ISOSURF_MESH_FORMAT_GIFTI ? ISOSURF_SPACE_RAS : ISOSURF_SPACE_LPS;
}

int cli_world_apply(const cli_world_options *o, isosurf_mesh_format format,
                    const isosurf_volume_data *volume, const char *what, isosurf_mesh *mesh)
{
    if (o->index)
        return 0;
    isosurf_error err = {0};
    if (isosurf_mesh_to_world(mesh, volume, cli_world_convention(o, format), &err) != ISOSURF_OK)
        return cli_fail_error(what, &err);
    return 0;
}

const char *cli_mesh_space_name(const isosurf_mesh *mesh, int index)
{
    return index ? "index" : isosurf_space_name((isosurf_space)mesh->space);
}

/* The samples' world bounding box: the 8 corners of the grid mapped. */
static void world_bbox(const isosurf_volume_data *v, double lo[3], double hi[3])
{
    double m[4][4];
    isosurf_volume_world_affine(v, ISOSURF_SPACE_UNKNOWN, m);
    for (int r = 0; r < 3; r++) {
        lo[r] = hi[r] = m[r][3];
        for (int c = 0; c < 3; c++) {
            double e = m[r][c] * (double)(v->view.dims[c] - 1);
            lo[r] += e < 0 ? e : 0;
            hi[r] += e > 0 ? e : 0;
        }
    }
}

void cli_world_print(FILE *fp, const isosurf_volume_data *v)
{
    fprintf(fp, "%-14s %s\n", "space", isosurf_space_name((isosurf_space)v->space));
    if (v->space)
        for (int r = 0; r < 3; r++)
            fprintf(fp, "%-14s %12.9f %12.9f %12.9f\n", r == 0 ? "direction" : "",
                    v->direction[r][0], v->direction[r][1], v->direction[r][2]);
    double lo[3], hi[3];
    world_bbox(v, lo, hi);
    fprintf(fp, "%-14s %.9g %.9g %.9g to %.9g %.9g %.9g\n", "world bbox", lo[0], lo[1], lo[2],
            hi[0], hi[1], hi[2]);
}

void cli_world_json(cli_json *j, const isosurf_volume_data *v)
{
    cli_json_kv_string(j, "space", isosurf_space_name((isosurf_space)v->space));
    cli_json_key(j, "direction");
    if (!v->space) {
        cli_json_null(j);
    } else {
        cli_json_begin_array(j);
        for (int r = 0; r < 3; r++) {
            cli_json_begin_array(j);
            for (int c = 0; c < 3; c++)
                cli_json_double(j, v->direction[r][c]);
            cli_json_end_array(j);
        }
        cli_json_end_array(j);
    }
    double lo[3], hi[3];
    world_bbox(v, lo, hi);
    cli_json_key(j, "world_bbox");
    cli_json_begin_object(j);
    cli_json_kv_double3(j, "min", lo);
    cli_json_kv_double3(j, "max", hi);
    cli_json_end_object(j);
}
