/* cmd_extract.c - `isosurf extract INPUT -o OUT ...`: load a volume (or
 * generate a field), pick the level, extract, optionally check, write.
 * The command line is parsed in extract_options.c, the report printed by
 * extract_report.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "extract_attributes.h"
#include "extract_command.h"
#include "extract_stream.h"
#include "memory_limit.h"
#include "outputs.h"
#include "progress.h"
#include "render_opts.h"
#include "view_page.h"

/* The level when -l is absent: the field's own, or Otsu over the data. */
static int default_level(const extract_args *c, extract_run *r)
{
    cli_progress progress;
    cli_progress_stage(&progress, "choosing the level", !c->quiet && !c->json);
    int rc = cli_default_level(c->input, &r->in, &r->summary, &r->level, &r->level_source);
    cli_progress_finish(&progress);
    if (rc)
        return rc;
    r->have_summary = !r->in.is_gen && strcmp(r->level_source, "file") != 0;
    if (strcmp(r->level_source, "file") == 0) {
        cli_note(c->quiet, "level not given; using the level %.6g stored in %s", r->level,
                 c->input);
    } else if (r->in.is_gen) {
        const isosurf_field_info *info = isosurf_field_get_info(r->in.kind);
        cli_note(c->quiet, "level not given; using the %s field's level %.6g",
                 info && info->name ? info->name : "generated", r->level);
    } else {
        cli_note(c->quiet, "level not given; using Otsu level %.6g", r->level);
    }
    return 0;
}

/* `stream`: the mesh's parts go to it as they are made (NULL: none). */
static int run_extract(const extract_args *c, extract_run *r, const isosurf_extract_stream *stream)
{
    cli_progress progress;
    isosurf_extract_options opts;
    memset(&opts, 0, sizeof opts);
    opts.method = c->method;
    opts.threads = c->threads;
    opts.flags = c->flags;
    opts.sn.relax_iterations = c->relax;
    if (c->relax > 0 && c->method != ISOSURF_METHOD_SN)
        cli_note(c->quiet, "--relax applies to -m sn only; ignored");
    /* What the limit leaves after the volume (which is already in memory). */
    size_t volume_bytes = r->in.data.data_size;
    if (c->max_memory)
        opts.max_memory = c->max_memory > volume_bytes ? c->max_memory - volume_bytes : 1;
    opts.allocator = cli_memory_allocator();
    opts.dc.threshold = c->dc_threshold;
    opts.dc.clamp = c->dc_clamp;
    opts.dc.adaptive_tolerance = c->adaptive;
    opts.interp = c->interp;
    int dual = c->method == ISOSURF_METHOD_DC || c->method == ISOSURF_METHOD_MDC;
    if ((c->dc_clamp || c->dc_threshold > 0) && !dual)
        cli_note(c->quiet,
                 "--dc-clamp and --dc-threshold apply to -m dc and mdc only; ignored");
    /* The exact field no longer describes presmoothed or filled samples. */
    r->exact_hermite = dual && !(c->presmooth > 0) && !c->fill_holes &&
                       cli_input_exact_field(&r->in, &opts);
    opts.progress = cli_progress_callback;
    opts.progress_user = &progress;
    opts.cap_triangles = &r->cap_triangles;
    opts.stream = stream;
    isosurf_error err = {0};
    double t0 = cli_now();
    cli_progress_start(&progress, !c->quiet && !c->json);
    isosurf_status st;
    cli_memory_budget_enforce(0);
    if (r->in.source) { /* slab by slab (input_source.c) */
        isosurf_plane_reader reader = isosurf_volume_source_reader(r->in.source);
        reader.geometry = r->in.data.view; /* with --spacing */
        st = isosurf_extract_planes(&reader, r->level, &opts, r->in.slab_layers, &r->mesh, &err);
    } else if (r->extractor) {
        st = isosurf_extractor_extract_with(r->extractor, r->level, &opts, &r->mesh, &err);
    } else {
        st = isosurf_extract(&r->in.data.view, r->level, &opts, &r->mesh, &err);
    }
    cli_memory_budget_enforce(1);
    cli_progress_finish(&progress);
    r->t_extract = cli_now() - t0;
    if (st != ISOSURF_OK) {
        /* The library compares with what the limit leaves after the volume;
         * say so in words, so that only the limit itself is printed (by the
         * hint below) as a number. */
        char *tail = st == ISOSURF_ERR_TOO_LARGE && opts.max_memory && volume_bytes
                         ? strstr(err.message, ", more than the memory limit of ")
                         : NULL;
        if (tail) {
            char vb[32];
            snprintf(tail, sizeof err.message - (size_t)(tail - err.message),
                     "; with the volume's samples (%s) that is more than the memory limit",
                     isosurf_format_bytes(volume_bytes, vb));
        }
        int rc = cli_fail_error(c->input, &err);
        if (st == ISOSURF_ERR_TOO_LARGE && opts.max_memory && strstr(err.message, "limit"))
            cli_memory_hint(c->max_memory, c->max_memory_given, volume_bytes);
        return rc;
    }
    return 0;
}

/* An empty mesh from a level outside the data deserves a warning. */
static int warn_if_empty(const extract_args *c, extract_run *r)
{
    if (r->mesh.triangle_count > 0)
        return 0;
    const size_t *d = r->in.data.view.dims;
    if (d[0] < 2 || d[1] < 2 || d[2] < 2) {
        cli_warn("%s: dims %zu x %zu x %zu: a surface needs at least 2 samples along every "
                 "axis; the mesh is empty", c->input, d[0], d[1], d[2]);
        return 0;
    }
    if (r->in.source) { /* the samples are not in memory */
        cli_warn("the mesh at level %.6g is empty", r->level);
        return 0;
    }
    if (!r->have_summary) {
        int rc = cli_summarize_volume(c->input, &r->in.data.view, 0, &r->summary);
        if (rc)
            return rc;
        r->have_summary = 1;
    }
    const isosurf_volume_stats *s = &r->summary.stats;
    if (s->count == 0)
        cli_warn("%s has no finite samples; the mesh is empty", c->input);
    else if (r->level < s->min || r->level > s->max)
        cli_warn("level %.6g is outside the data range [%.6g, %.6g]; the mesh is empty",
                 r->level, s->min, s->max);
    else
        cli_warn("the mesh at level %.6g is empty", r->level);
    return 0;
}

static int run_check(const extract_args *c, extract_run *r)
{
    double t0 = cli_now();
    isosurf_error err = {0};
    cli_progress progress;
    cli_progress_stage(&progress, "checking", !c->quiet && !c->json);
    isosurf_status st = isosurf_mesh_check(&r->mesh, &r->report, cli_memory_allocator(), &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(r->out, &err);
    r->t_check = cli_now() - t0;
    return 0;
}

/* The whole mesh, or the wait for a stream's last parts. */
static int run_write(const extract_args *c, extract_run *r, cli_extract_stream *stream)
{
    double t0 = cli_now();
    cli_progress progress;
    cli_progress_stage(&progress, "writing", !c->quiet && !c->json);
    if (stream->writer) {
        int rc = cli_extract_stream_commit(stream, r->out);
        cli_progress_finish(&progress);
        r->t_write = cli_now() - t0;
        return rc;
    }
    isosurf_error err = {0};
    const char *path = cli_output_pending(r->out);
    if (!path) {
        cli_progress_finish(&progress);
        return CLI_FAIL;
    }
    cli_attributes_before_write(c->format, r->out, c->quiet || c->json, &r->mesh);
    isosurf_status st = isosurf_write_mesh(path, &r->mesh, c->format, c->write_flags, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(r->out, &err);
    r->t_write = cli_now() - t0;
    return 0;
}

/* The mesh processing steps; "vox" bounds are in the smallest spacing. */
static int run_steps(const extract_args *c, extract_run *r)
{
    if (!cli_mesh_steps_any(&c->steps))
        return 0;
    const double *sp = r->in.data.view.spacing;
    double voxel = sp[0] < sp[1] ? sp[0] : sp[1];
    voxel = sp[2] < voxel ? sp[2] : voxel;
    if (!(voxel > 0))
        voxel = 1; /* a zero spacing means 1 (isosurf_volume) */
    int rc = cli_mesh_steps_run(&c->steps, c->input, voxel, c->threads, &r->mesh, &r->steps);
    if (rc == 0)
        cli_mesh_steps_warn(c->quiet, &c->steps, &r->steps);
    return rc;
}

/* Extract, map to world, process and check the mesh of one level. A mesh
 * that is not processed further is written while it is extracted, where
 * the output allows (extract_stream.h). */
static int make_mesh(const extract_args *c, extract_run *r, cli_extract_stream *stream)
{
    int rc;
    /* Only --check, --preview and --view-html look at the mesh after it
     * is written; without them its memory goes back as it is written. */
    unsigned flags = c->write_flags;
    if (!c->check && !c->preview && !c->view_html)
        flags |= ISOSURF_WRITE_RELEASE_MESH;
    const char *path = NULL;
    if (!cli_mesh_steps_any(&c->steps) && !c->attribute_volume &&
        (!(path = cli_output_pending(r->out)) ||
         (rc = cli_extract_stream_open(stream, path, c->format, flags, &c->world,
                                       &r->in.data)) != 0))
        return path ? rc : CLI_FAIL;
    if ((rc = run_extract(c, r, stream->writer ? &stream->hooks : NULL)) != 0 ||
        (rc = warn_if_empty(c, r)) != 0)
        return rc;
    if (c->attribute_volume && !stream->writer &&
        (rc = cli_attribute_volume_add(c->attribute_volume, &c->in, &r->in.data.view, c->threads,
                                       &r->mesh)) != 0)
        return rc;
    if (c->attribute_volume)
        cli_attributes_before_steps(&c->steps, c->quiet || c->json, &r->mesh);
    if (stream->writer)
        cli_extract_stream_finished(stream, &r->mesh);
    else if ((rc = cli_world_apply(&c->world, c->format, &r->in.data, c->input, &r->mesh)) !=
                 0 ||
             (rc = run_steps(c, r)) != 0)
        return rc;
    return c->check ? run_check(c, r) : 0;
}

/* The file `path` (the preview or the page, `what`) of this level: `path`
 * itself for one level, else PATH-LEVEL.EXT in `buf` like the mesh's name.
 * NULL after printing when that name does not fit. */
static const char *level_file(const extract_args *c, const extract_run *r, const char *path,
                              const char *what, char *buf, size_t size)
{
    if (c->level_count <= 1)
        return path;
    if (extract_level_path(path, r->level, buf, size))
        return buf;
    cli_fail("extract: %s: the %s name for level %.6g is too long", path, what, r->level);
    return NULL;
}

/* Extract, process, check and write one level into r->out. */
static int run_level(const extract_args *c, extract_run *r)
{
    cli_extract_stream stream = {0};
    int rc = make_mesh(c, r, &stream);
    if (rc) {
        cli_extract_stream_abort(&stream);
        return rc;
    }
    if ((rc = run_write(c, r, &stream)) != 0)
        return rc;
    char name[EXTRACT_PATH_MAX];
    const char *file;
    if (c->preview) {
        if (!(file = level_file(c, r, c->preview, "preview", name, sizeof name)))
            return CLI_FAIL;
        if (!(file = cli_output_pending(file)))
            return CLI_FAIL;
        if ((rc = cli_render_png(&r->mesh, &c->render, file)) != 0)
            return rc;
    }
    if (c->view_html) {
        if (!(file = level_file(c, r, c->view_html, "page", name, sizeof name)))
            return CLI_FAIL;
        if (!(file = cli_output_pending(file)))
            return CLI_FAIL;
        return cli_write_view_html(&r->mesh, r->out, &c->render, file);
    }
    return 0;
}

/* What the JSON report of several levels (or steps) keeps of this one. */
static void keep_result(const extract_run *r, level_result *l)
{
    l->level = r->level;
    snprintf(l->out, sizeof l->out, "%s", r->out);
    l->vertices = r->mesh.vertex_count;
    l->triangles = r->mesh.triangle_count;
    l->cap_triangles = r->cap_triangles;
    l->report = r->report;
    l->steps = r->steps;
    l->t_extract = r->t_extract;
    l->t_check = r->t_check;
    l->t_write = r->t_write;
}

/*
 * Several levels (-l L1,L2,...): one file per level, OUT with "-LEVEL"
 * before its extension. One extractor (isosurf_extractor) indexes the volume
 * once, so each level after the first skips the blocks it does not cross.
 */
static int run_levels(const extract_args *c, extract_run *r)
{
    level_result *levels = calloc((size_t)c->level_count, sizeof *levels);
    if (!levels)
        return cli_fail("extract: out of memory");
    isosurf_error err = {0};
    double t0 = cli_now();
    int rc = 0;
    isosurf_extract_options eo = {.threads = c->threads};
    if (isosurf_extractor_new(&r->in.data.view, &eo, &r->extractor, &err))
        rc = cli_fail_error(c->input, &err);
    r->t_index = cli_now() - t0;
    for (int i = 0; i < c->level_count && !rc; i++) {
        r->level = c->levels[i];
        if (!extract_level_path(c->out, r->level, r->out_buf, sizeof r->out_buf)) {
            rc = cli_fail("extract: %s: the output name for level %.6g is too long", c->out,
                          r->level);
            break;
        }
        r->out = r->out_buf;
        isosurf_mesh_free(&r->mesh);
        memset(&r->steps, 0, sizeof r->steps);
        if ((rc = run_level(c, r)) != 0)
            break;
        keep_result(r, &levels[i]);
        r->t_total = cli_now() - r->t_start;
        if (!c->json)
            extract_print_human(c, r);
    }
    r->t_total = cli_now() - r->t_start;
    if (!rc && c->json)
        extract_print_json_levels(c, r, levels, c->level_count);
    free(levels);
    return rc;
}

/* OUT with "-tNNN" before its extension (three digits, more past 999):
 * 1, or 0 when it does not fit. */
static int time_path(const char *out, size_t step, char *buf, size_t size)
{
    const char *slash = strrchr(out, '/');
    const char *dot = strrchr(slash ? slash + 1 : out, '.');
    int stem = dot ? (int)(dot - out) : (int)strlen(out);
    int n = snprintf(buf, size, "%.*s-t%03zu%s", stem, out, step, dot ? dot : "");
    return n > 0 && (size_t)n < size;
}

/*
 * --time all: every step of a 4-D input, from one open of the file; one
 * output per step, OUT-tNNN.EXT, each the mesh of that step alone (as
 * --time N gives it). The JSON report has the several-levels form, one entry
 * per step in step order.
 */
static int run_time_steps(const extract_args *c, extract_run *r)
{
    cli_input_options in = c->in;
    in.map = 1;
    in.slab_ok = 1;
    isosurf_volume_source *src = NULL;
    int rc = cli_input_open_steps(c->input, &in, &src);
    if (rc)
        return rc;
    size_t steps = isosurf_volume_source_time_steps(src);
    level_result *results = calloc(steps, sizeof *results);
    if (!results)
        rc = cli_fail("extract: out of memory");
    for (size_t t = 0; t < steps && !rc; t++) {
        double t0 = cli_now();
        cli_input_close(&r->in); /* the step before (the last one stays for the report) */
        if ((rc = cli_input_step(c->input, &in, src, t, &r->in)) != 0)
            break;
        cli_memory_budget_start(c->max_memory, c->max_memory_given, r->in.data.data_size);
        r->t_load = cli_now() - t0;
        if (r->in.source && !c->have_level) {
            rc = cli_fail("%s: read slab by slab (--slab, or larger than half the memory "
                          "limit): give one level with -l (the Otsu level needs the whole "
                          "volume)",
                          c->input);
            break;
        }
        if (!time_path(c->out, t, r->out_buf, sizeof r->out_buf)) {
            rc = cli_fail("extract: %s: the output name for time step %zu is too long", c->out,
                          t);
            break;
        }
        r->out = r->out_buf;
        r->level = c->level;
        r->level_source = "option";
        r->have_summary = 0;
        isosurf_mesh_free(&r->mesh);
        memset(&r->steps, 0, sizeof r->steps);
        if ((!c->have_level && (rc = default_level(c, r)) != 0) || (rc = run_level(c, r)) != 0)
            break;
        keep_result(r, &results[t]);
        r->t_total = cli_now() - r->t_start;
        if (!c->json)
            extract_print_human(c, r);
    }
    r->t_total = cli_now() - r->t_start;
    if (!rc && c->json)
        extract_print_json_levels(c, r, results, (int)steps);
    free(results);
    cli_input_close(&r->in);
    isosurf_volume_source_close(src);
    return rc;
}

static int run(const extract_args *c, extract_run *r)
{
    r->t_start = cli_now();
    if (isosurf_unstructured_sniff(c->input)) {
        if (c->presmooth > 0 || c->fill_holes)
            return cli_fail("%s: an unstructured grid: --presmooth and --fill-holes apply to "
                            "volumes on a grid", c->input);
        return extract_run_unstructured(c, r);
    }
    if (c->attributes)
        return cli_usage_error("extract", "%s: --attribute names an unstructured grid's point "
                               "arrays (.vtu, .vtk, .msh); --attribute-volume FILE[:NAME] "
                               "samples a volume", c->input);
    if (c->attribute_volume && c->labels)
        return cli_usage_error("extract", "--attribute-volume: --labels meshes carry no "
                               "attributes");
    if (c->in.time_all) {
        if (c->labels || c->level_count > 1)
            return cli_fail("%s: --time all extracts one level per step (%s)", c->input,
                            c->labels ? "not --labels" : "not several levels");
        if (c->presmooth > 0 || c->fill_holes)
            return cli_fail("%s: --time all: --presmooth and --fill-holes apply to one step "
                            "(--time T)", c->input);
        return run_time_steps(c, r);
    }
    cli_input_options in = c->in;
    in.map = 1;
    in.slab_ok = 1;
    cli_progress progress;
    cli_progress_stage(&progress, strncmp(c->input, "gen:", 4) == 0 ? "generating" : "loading",
                       !c->quiet && !c->json);
    int rc = cli_input_open(c->input, &in, &r->in);
    cli_progress_finish(&progress);
    if (rc)
        return rc;
    cli_memory_budget_start(c->max_memory, c->max_memory_given, r->in.data.data_size);
    r->t_load = cli_now() - r->t_start;
    if (r->in.source && c->attribute_volume)
        return cli_fail("%s: read slab by slab (--slab, or larger than half the memory limit): "
                        "--attribute-volume needs the whole volume", c->input);
    if (r->in.source && (c->labels || c->level_count > 1 || !c->have_level))
        return cli_fail("%s: read slab by slab (--slab, or larger than half the memory limit): "
                        "give one level with -l (%s)",
                        c->input, c->labels ? "--labels needs the whole volume"
                                  : c->level_count > 1 ? "several levels are not read slab by slab"
                                                       : "the Otsu level needs the whole volume");
    if ((c->presmooth > 0 || c->fill_holes) && r->in.source)
        return cli_fail("%s: read slab by slab (--slab, or larger than half the memory limit): "
                        "--presmooth and --fill-holes need the whole volume", c->input);
    if ((rc = extract_presmooth(c, r)) != 0)
        return rc;
    if (c->labels) {
        cli_labels_args la = c->label_args;
        la.input = c->input;
        la.out = c->out;
        la.format = c->format;
        la.write_flags = c->write_flags;
        la.check = c->check;
        la.json = c->json;
        la.quiet = c->quiet;
        la.threads = c->threads;
        la.relax = c->relax;
        la.preview = c->preview;
        la.render = c->render;
        la.world = c->world;
        return cli_extract_labels(&la, &r->in.data, r->t_load);
    }
    if (c->level_count > 1)
        return run_levels(c, r);
    r->level = c->level;
    r->level_source = "option";
    r->out = c->out;
    if (!c->have_level && (rc = default_level(c, r)) != 0)
        return rc;
    if ((rc = extract_fill_holes(c, r)) != 0)
        return rc;
    if ((rc = run_level(c, r)) != 0)
        return rc;
    r->t_total = cli_now() - r->t_start;
    if (c->json)
        extract_print_json(c, r);
    else
        extract_print_human(c, r);
    return CLI_OK;
}

int cli_cmd_extract(int argc, char **argv)
{
    extract_args c;
    int rc = extract_parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    if (!c.max_memory_given)
        c.max_memory = cli_available_memory();
    c.steps.progress = !c.quiet && !c.json;
    c.in.max_bytes = c.max_memory;
    c.in.max_bytes_given = c.max_memory_given;
    extract_run r;
    memset(&r, 0, sizeof r);
    rc = run(&c, &r);
    isosurf_mesh_free(&r.mesh);
    isosurf_extractor_free(r.extractor);
    cli_input_close(&r.in);
    return cli_finish_stdout(rc);
}
