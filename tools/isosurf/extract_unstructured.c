/* extract_unstructured.c - `isosurf extract` of an unstructured grid (.vtu,
 * legacy VTK UNSTRUCTURED_GRID, .msh; docs/unstructured.md): the point
 * array (--var, else the first one-component point array, said on stderr;
 * a cell array only with --cell-to-point), the level (-l, else Otsu's over
 * the point values), isosurf_extract_unstructured, the mesh processing
 * options, --check, the mesh written in the file's own coordinates, and
 * the human line or the --json report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "extract_attributes.h"
#include "extract_command.h"
#include "json.h"
#include "render_opts.h"

/* The values to contour: a point array's, or a cell array's averaged. */
static int pick_values(const extract_args *c, const isosurf_unstructured_data *d,
                       const isosurf_unstructured_array **array, double **values)
{
    const isosurf_unstructured_array *A = isosurf_unstructured_find_array(d, c->in.dataset);
    if (!A && c->in.dataset) {
        char names[512] = "";
        for (size_t k = 0; k < d->array_count; k++) {
            size_t n = strlen(names);
            snprintf(names + n, sizeof names - n, "%s'%s'", n ? ", " : "", d->arrays[k].name);
        }
        return cli_fail("%s: --var: no array '%s' (the file has %s)", c->input, c->in.dataset,
                        d->array_count ? names : "none");
    }
    if (!A)
        return cli_fail("%s: the file has no one-component point array to contour", c->input);
    if (A->components != 1)
        return cli_fail("%s: --var: array '%s' has %zu components; only one-component arrays "
                        "are contoured",
                        c->input, A->name, A->components);
    if (A->cell_data && !c->cell_to_point)
        return cli_fail("%s: array '%s' is cell data; --cell-to-point averages it to the points",
                        c->input, A->name);
    if (!c->in.dataset)
        cli_note(c->quiet || c->json, "%s: contouring point array '%s' (--var picks another)",
                 c->input, A->name);
    *array = A;
    if (!A->cell_data) {
        *values = A->data;
        return 0;
    }
    *values = malloc((d->grid.point_count ? d->grid.point_count : 1) * sizeof **values);
    if (!*values)
        return cli_fail("%s: out of memory", c->input);
    isosurf_error err = {0};
    if (isosurf_unstructured_cell_to_point(d, A, *values, &err))
        return cli_fail_error(c->input, &err);
    return 0;
}

static void print_json(const extract_args *c, const extract_run *r,
                       const isosurf_unstructured_data *d, const char *array)
{
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    cli_json_kv_string(&j, "input", c->input);
    cli_json_kv_string(&j, "input_format", d->format);
    cli_json_kv_uint(&j, "points", d->grid.point_count);
    cli_json_kv_uint(&j, "cells", d->grid.cell_count);
    cli_json_kv_string(&j, "array", array);
    cli_json_kv_bool(&j, "cell_to_point", c->cell_to_point);
    if (c->attributes) { /* the attributes written */
        cli_json_key(&j, "attributes");
        cli_json_begin_array(&j);
        for (size_t i = 0; i < r->mesh.attribute_count; i++)
            cli_json_string(&j, r->mesh.attributes[i].name);
        cli_json_end_array(&j);
    }
    cli_json_kv_double(&j, "level", r->level);
    cli_json_kv_string(&j, "level_source", r->level_source);
    cli_json_kv_int(&j, "threads", isosurf_thread_count(c->threads));
    cli_json_kv_uint(&j, "vertices", r->mesh.vertex_count);
    cli_json_kv_uint(&j, "triangles", r->mesh.triangle_count);
    cli_json_kv_string(&j, "output", r->out);
    extract_json_tail(&j, c, r);
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

/* The mean length of the cells' first edges: the "vox" unit of the mesh
 * processing options. */
static double mean_edge(const isosurf_unstructured_grid *g)
{
    double sum = 0;
    size_t n = 0;
    for (size_t c = 0; c < g->cell_count; c += 1 + g->cell_count / 4096) {
        const double *a = g->points + 3 * g->connectivity[g->offsets[c]];
        const double *b = g->points + 3 * g->connectivity[g->offsets[c] + 1];
        double d2 = 0;
        for (int k = 0; k < 3; k++)
            d2 += (a[k] - b[k]) * (a[k] - b[k]);
        sum += sqrt(d2);
        n++;
    }
    return n && sum > 0 ? sum / (double)n : 1.0;
}

static int run(const extract_args *c, extract_run *r, isosurf_unstructured_data *d, double **owned)
{
    if (c->labels || c->level_count > 1 || (c->flags & ISOSURF_EXTRACT_CAP) || c->view_html)
        return cli_usage_error("extract",
                               "%s: an unstructured grid takes one level; --labels, "
                               "--cap and --view-html are for volumes",
                               c->input);
    isosurf_error err = {0};
    if (isosurf_read_unstructured(c->input, NULL, d, &err))
        return cli_fail_error(c->input, &err);
    r->t_load = cli_now() - r->t_start;
    const isosurf_unstructured_array *A = NULL;
    double *values = NULL;
    int rc = pick_values(c, d, &A, &values);
    if (A && A->cell_data)
        *owned = values;
    if (rc)
        return rc;
    r->level = c->level;
    r->level_source = "option";
    if (!c->have_level) {
        isosurf_volume v;
        isosurf_volume_init(&v, values, ISOSURF_F64, d->grid.point_count ? d->grid.point_count : 1,
                            1, 1);
        if (!d->grid.point_count)
            return cli_fail("%s: the grid has no points", c->input);
        if ((rc = cli_summarize_volume(c->input, &v, 1, &r->summary)) != 0)
            return rc;
        if (!r->summary.have_otsu1)
            return cli_fail("%s: no level given and none can be suggested: %s", c->input,
                            r->summary.otsu_error.message);
        r->level = r->summary.otsu1;
        r->level_source = "otsu";
        cli_note(c->quiet, "level not given; using Otsu level %.6g", r->level);
    }
    isosurf_extract_options o;
    memset(&o, 0, sizeof o);
    o.method = c->method;
    o.threads = c->threads;
    o.flags = c->flags;
    cli_attributes attrs;
    memset(&attrs, 0, sizeof attrs);
    if (c->attributes && (rc = cli_attributes_pick(c->input, c->attributes, d, &attrs)) != 0)
        return rc;
    o.point_attributes = attrs.list;
    o.point_attribute_count = attrs.count;
    double t0 = cli_now();
    if (isosurf_extract_unstructured(&d->grid, values, r->level, &o, &r->mesh, &err))
        return cli_fail_error(c->input, &err);
    r->t_extract = cli_now() - t0;
    cli_attributes_finish(&attrs, &r->mesh);
    if (!r->mesh.triangle_count)
        cli_warn("the mesh at level %.6g is empty", r->level);
    cli_attributes_before_steps(&c->steps, c->quiet || c->json, &r->mesh);
    if (cli_mesh_steps_any(&c->steps) &&
        (rc = cli_mesh_steps_run(&c->steps, c->input, mean_edge(&d->grid), c->threads, &r->mesh,
                                 &r->steps)) != 0)
        return rc;
    if (c->check) {
        t0 = cli_now();
        if (isosurf_mesh_check(&r->mesh, &r->report, NULL, &err))
            return cli_fail_error(c->out, &err);
        r->t_check = cli_now() - t0;
    }
    cli_attributes_before_write(c->format, c->out, c->quiet || c->json, &r->mesh);
    t0 = cli_now();
    if (isosurf_write_mesh(c->out, &r->mesh, c->format, c->write_flags, &err))
        return cli_fail_error(c->out, &err);
    r->out = c->out;
    r->t_write = cli_now() - t0;
    if (c->preview && (rc = cli_render_png(&r->mesh, &c->render, c->preview)) != 0)
        return rc;
    r->t_total = cli_now() - r->t_start;
    if (c->json) {
        print_json(c, r, d, A->name);
    } else {
        if (!c->quiet) {
            int threads = isosurf_thread_count(c->threads);
            fprintf(stderr,
                    "isosurf: %s -> %s: %zu vertices, %zu triangles (level %.6g of '%s', %zu "
                    "cells, %d thread%s); %.3f s (load %.3f, extract %.3f, write %.3f)\n",
                    c->input, c->out, r->mesh.vertex_count, r->mesh.triangle_count, r->level,
                    A->name, d->grid.cell_count, threads, threads == 1 ? "" : "s", r->t_total,
                    r->t_load, r->t_extract, r->t_write);
        }
        if (cli_mesh_steps_any(&c->steps))
            cli_mesh_steps_note(c->quiet, &c->steps, &r->steps, &r->mesh);
        if (c->check)
            cli_print_report_line(stdout, &r->report);
    }
    return CLI_OK;
}

int extract_run_unstructured(const extract_args *c, extract_run *r)
{
    isosurf_unstructured_data d;
    memset(&d, 0, sizeof d);
    double *owned = NULL;
    int rc = run(c, r, &d, &owned);
    free(owned);
    isosurf_unstructured_data_free(&d);
    return rc;
}
