/* extract_report.c - what `isosurf extract` prints after a run: one human
 * line per level on stderr, or one JSON object on stdout. */
#include <stdio.h>

#include "extract_command.h"

static const char *mesh_format_name(isosurf_mesh_format f)
{
    const char *name = isosurf_mesh_format_name(f);
    return name ? name : "?";
}

/* The keys before "level": the input. */
static void json_input(cli_json *j, const extract_args *c, const extract_run *r)
{
    const isosurf_volume *v = &r->in.data.view;
    cli_json_kv_string(j, "input", c->input);
    cli_json_kv_size3(j, "dims", v->dims);
    cli_json_kv_string(j, "dtype", isosurf_dtype_name(v->dtype));
    cli_json_kv_double3(j, "spacing", v->spacing);
    cli_json_kv_double3(j, "origin", v->origin);
}

/* The keys between "level_source" and "vertices": how it was extracted. */
static void json_method(cli_json *j, const extract_args *c, const extract_run *r, int normals)
{
    const char *method = isosurf_method_name(c->method);
    cli_json_kv_string(j, "method", method);
    cli_json_kv_uint(j, "relax", c->relax);
    if (c->method == ISOSURF_METHOD_DC || c->method == ISOSURF_METHOD_MDC) {
        cli_json_kv_string(j, "hermite", r->exact_hermite ? "exact" : "samples");
        cli_json_kv_bool(j, "dc_clamp", c->dc_clamp != 0);
        cli_json_kv_double(j, "dc_threshold", c->dc_threshold > 0 ? c->dc_threshold : 0.1);
        if (c->method == ISOSURF_METHOD_DC)
            cli_json_kv_double(j, "adaptive", c->adaptive);
    }
    if (c->interp == ISOSURF_INTERP_CUBIC) /* only when asked: linear reports stay as they were */
        cli_json_kv_string(j, "interp", "cubic");
    cli_json_kv_int(j, "threads", isosurf_thread_count(c->threads));
    cli_json_kv_string(j, "space", cli_mesh_space_name(&r->mesh, c->world.index));
    cli_json_kv_bool(j, "normals", normals);
    cli_json_kv_bool(j, "invert", (c->flags & ISOSURF_EXTRACT_INVERT) != 0);
}

/* Several levels: the common keys, then "levels": one object per level. */
void extract_print_json_levels(const extract_args *c, const extract_run *r,
                               const level_result *levels, int count)
{
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    json_input(&j, c, r);
    json_method(&j, c, r, !(c->flags & ISOSURF_EXTRACT_NO_NORMALS));
    cli_json_kv_string(&j, "format", mesh_format_name(c->format));
    cli_json_key(&j, "seconds");
    cli_json_begin_object(&j);
    cli_json_kv_double(&j, "load", r->t_load);
    cli_json_kv_double(&j, "index", r->t_index);
    cli_json_kv_double(&j, "total", r->t_total);
    cli_json_end_object(&j);
    cli_json_key(&j, "levels");
    cli_json_begin_array(&j);
    for (int i = 0; i < count; i++) {
        const level_result *l = &levels[i];
        cli_json_begin_object(&j);
        cli_json_kv_double(&j, "level", l->level);
        cli_json_kv_uint(&j, "vertices", l->vertices);
        cli_json_kv_uint(&j, "triangles", l->triangles);
        if (c->flags & ISOSURF_EXTRACT_CAP)
            cli_json_kv_uint(&j, "cap_triangles", l->cap_triangles);
        cli_json_kv_string(&j, "output", l->out);
        cli_json_key(&j, "seconds");
        cli_json_begin_object(&j);
        cli_json_kv_double(&j, "extract", l->t_extract);
        if (c->check)
            cli_json_kv_double(&j, "check", l->t_check);
        cli_json_kv_double(&j, "write", l->t_write);
        cli_json_end_object(&j);
        if (c->check) {
            cli_json_key(&j, "check");
            cli_json_report(&j, &l->report);
        }
        if (cli_mesh_steps_any(&c->steps)) {
            isosurf_mesh counts = {0};
            counts.vertex_count = l->vertices;
            counts.triangle_count = l->triangles;
            cli_json_key(&j, "process");
            cli_mesh_steps_json(&j, &c->steps, &l->steps, &counts);
        }
        cli_json_end_object(&j);
    }
    cli_json_end_array(&j);
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

void extract_json_tail(cli_json *j, const extract_args *c, const extract_run *r)
{
    cli_json_key(j, "seconds");
    cli_json_begin_object(j);
    cli_json_kv_double(j, "load", r->t_load);
    if (c->presmooth > 0)
        cli_json_kv_double(j, "presmooth", r->t_presmooth);
    if (c->fill_holes)
        cli_json_kv_double(j, "fill_holes", r->t_fill);
    cli_json_kv_double(j, "extract", r->t_extract);
    if (c->check)
        cli_json_kv_double(j, "check", r->t_check);
    cli_json_kv_double(j, "write", r->t_write);
    cli_json_kv_double(j, "total", r->t_total);
    cli_json_end_object(j);
    if (c->check) {
        cli_json_key(j, "check");
        cli_json_report(j, &r->report);
    }
    if (cli_mesh_steps_any(&c->steps)) {
        cli_json_key(j, "process");
        cli_mesh_steps_json(j, &c->steps, &r->steps, &r->mesh);
    }
}

void extract_print_json(const extract_args *c, const extract_run *r)
{
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    json_input(&j, c, r);
    cli_json_kv_double(&j, "level", r->level);
    cli_json_kv_string(&j, "level_source", r->level_source);
    if (c->presmooth > 0) /* only when asked: other reports stay as they were */
        cli_json_kv_double(&j, "presmooth", c->presmooth);
    if (c->fill_holes)
        cli_json_kv_uint(&j, "filled_samples", r->filled_samples);
    json_method(&j, c, r, r->mesh.normals != NULL);
    cli_json_kv_uint(&j, "vertices", r->mesh.vertex_count);
    cli_json_kv_uint(&j, "triangles", r->mesh.triangle_count);
    if (c->flags & ISOSURF_EXTRACT_CAP)
        cli_json_kv_uint(&j, "cap_triangles", r->cap_triangles);
    cli_json_kv_string(&j, "output", r->out);
    cli_json_kv_string(&j, "format", mesh_format_name(c->format));
    extract_json_tail(&j, c, r);
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

void extract_print_human(const extract_args *c, const extract_run *r)
{
    if (!c->quiet) {
        const char *method = isosurf_method_name(c->method);
        int threads = isosurf_thread_count(c->threads);
        char pre[96] = "", extra[96] = "";
        int n = 0;
        if (c->presmooth > 0)
            n += snprintf(pre + n, sizeof pre - (size_t)n, ", presmooth %.3f", r->t_presmooth);
        if (c->fill_holes && n >= 0 && (size_t)n < sizeof pre)
            snprintf(pre + n, sizeof pre - (size_t)n, ", fill holes %.3f (%zu samples)",
                     r->t_fill, r->filled_samples);
        n = 0;
        if (cli_mesh_steps_any(&c->steps))
            n += snprintf(extra + n, sizeof extra - (size_t)n, ", process %.3f", r->steps.seconds);
        if (c->check && n >= 0 && (size_t)n < sizeof extra)
            snprintf(extra + n, sizeof extra - (size_t)n, ", check %.3f", r->t_check);
        fprintf(stderr,
                "isosurf: %s -> %s: %zu vertices, %zu triangles (level %.6g, %s, %d thread%s); "
                "%.3f s (load %.3f%s, extract %.3f%s, write %.3f)\n",
                c->input, r->out, r->mesh.vertex_count, r->mesh.triangle_count, r->level,
                method ? method : "?", threads, threads == 1 ? "" : "s", r->t_total, r->t_load,
                pre, r->t_extract, extra, r->t_write);
    }
    if (cli_mesh_steps_any(&c->steps))
        cli_mesh_steps_note(c->quiet, &c->steps, &r->steps, &r->mesh);
    if (c->check)
        cli_print_report_line(stdout, &r->report);
}
