/* mesh_steps.c - the shared mesh processing options of extract and process:
 * parsing, running in a fixed order, summaries. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_steps.h"
#include "progress.h"

#define STEPS_MAX_ITERATIONS 100000

static int parse_smooth(void *target, cli_args *a, const char *v)
{
    cli_mesh_steps *s = target;
    const char *cmd = a->cmd;
    const char *colon = strchr(v, ':');
    size_t len = colon ? (size_t)(colon - v) : strlen(v);
    if (len == 6 && strncmp(v, "taubin", 6) == 0)
        s->smooth_method = ISOSURF_SMOOTH_TAUBIN;
    else if (len == 9 && strncmp(v, "laplacian", 9) == 0)
        s->smooth_method = ISOSURF_SMOOTH_LAPLACIAN;
    else
        return cli_usage_error(cmd, "--smooth: expected taubin[:N] or laplacian[:N], got '%s'",
                               v);
    s->smooth_iterations = 10;
    if (colon) {
        long long n;
        if (!cli_parse_int(colon + 1, 1, STEPS_MAX_ITERATIONS, &n))
            return cli_usage_error(cmd, "--smooth: expected iterations in 1..%d after ':', got "
                                   "'%s'", STEPS_MAX_ITERATIONS, colon + 1);
        s->smooth_iterations = (unsigned)n;
    }
    s->smooth = 1;
    return 0;
}

static int parse_bound(void *target, cli_args *a, const char *v)
{
    cli_mesh_steps *s = target;
    const char *cmd = a->cmd;
    char buf[64];
    size_t len = strlen(v);
    int vox = len > 3 && strcmp(v + len - 3, "vox") == 0;
    if (len >= sizeof buf)
        len = sizeof buf - 1;
    memcpy(buf, v, len);
    buf[vox ? len - 3 : len] = '\0';
    double d;
    if (!cli_parse_double(buf, &d) || d < 0)
        return cli_usage_error(cmd, "--smooth-bound: expected a distance >= 0 (or Dvox), got "
                               "'%s'", v);
    s->smooth_bound = d;
    s->smooth_bound_voxels = vox;
    return 0;
}

static int parse_decimate(void *target, cli_args *a, const char *v)
{
    cli_mesh_steps *s = target;
    if (!cli_parse_double(v, &s->decimate_ratio) || !(s->decimate_ratio > 0) ||
        s->decimate_ratio > 1)
        return cli_usage_error(a->cmd, "--decimate: expected a ratio in (0, 1], got '%s'", v);
    return 0;
}

static int parse_decimate_error(void *target, cli_args *a, const char *v)
{
    cli_mesh_steps *s = target;
    if (!cli_parse_double(v, &s->decimate_error) || !(s->decimate_error > 0))
        return cli_usage_error(a->cmd, "--decimate-error: expected a distance > 0, got '%s'", v);
    return 0;
}

static int parse_weld(void *target, cli_args *a, const char *v)
{
    cli_mesh_steps *s = target;
    if (!cli_parse_double(v, &s->weld_tolerance) || s->weld_tolerance < 0)
        return cli_usage_error(a->cmd, "--weld: expected a tolerance >= 0, got '%s'", v);
    s->weld = 1;
    return 0;
}

static int parse_min_component(void *target, cli_args *a, const char *v)
{
    cli_mesh_steps *s = target;
    long long n;
    if (!cli_parse_int(v, 0, 2147483647LL, &n))
        return cli_usage_error(a->cmd, "--min-component-triangles: expected an integer in "
                               "0..2147483647, got '%s'", v);
    s->min_component_triangles = (size_t)n;
    return 0;
}

static const cli_option steps_options[] = {
    CLI_OPT_SET("--orient", NULL, cli_mesh_steps, orient),
    CLI_OPT_SET("--largest-component", NULL, cli_mesh_steps, largest_component),
    CLI_OPT_SET("--decimate-boundary", NULL, cli_mesh_steps, decimate_boundary),
    CLI_OPT_VALUE("--weld", NULL, parse_weld),
    CLI_OPT_VALUE("--min-component-triangles", NULL, parse_min_component),
    CLI_OPT_VALUE("--smooth", NULL, parse_smooth),
    CLI_OPT_VALUE("--smooth-bound", NULL, parse_bound),
    CLI_OPT_VALUE("--decimate", NULL, parse_decimate),
    CLI_OPT_VALUE("--decimate-error", NULL, parse_decimate_error),
};

cli_option_table cli_mesh_steps_option_table(cli_mesh_steps *s)
{
    cli_option_table t = CLI_OPTION_TABLE(steps_options, s);
    return t;
}

int cli_mesh_steps_any(const cli_mesh_steps *s)
{
    return s->weld || s->orient || s->min_component_triangles || s->largest_component ||
           s->smooth || s->decimate_ratio > 0 || s->decimate_error > 0;
}

int cli_mesh_steps_check(const cli_mesh_steps *s, const char *cmd, int have_voxel)
{
    if (s->decimate_boundary && !(s->decimate_ratio > 0 || s->decimate_error > 0))
        return cli_usage_error(cmd, "--decimate-boundary needs --decimate or --decimate-error");
    if (s->smooth_bound > 0 && !s->smooth)
        return cli_usage_error(cmd, "--smooth-bound needs --smooth");
    if (s->smooth_bound_voxels && !have_voxel)
        return cli_usage_error(cmd, "--smooth-bound: a bound in voxels (vox) needs a volume; "
                               "give a world distance");
    return 0;
}

/* Each step between a progress stage's start and end, timed into *t. */
#define STEP(label, t, call)                                                                   \
    do {                                                                                       \
        cli_progress pr_;                                                                      \
        double t0_ = cli_now();                                                                \
        cli_progress_stage(&pr_, label, s->progress);                                          \
        call;                                                                                  \
        cli_progress_finish(&pr_);                                                             \
        *(t) = cli_now() - t0_;                                                                \
    } while (0)

int cli_mesh_steps_run(const cli_mesh_steps *s, const char *what, double voxel, int threads,
                       isosurf_mesh *mesh, cli_mesh_steps_result *res)
{
    return cli_mesh_steps_run_carry(s, what, voxel, threads, mesh, NULL, res);
}

/* isosurf_mesh_orient, with the label pairs of `carry` following the flips. */
static isosurf_status orient_carry(isosurf_mesh *mesh, cli_carry *carry,
                                   isosurf_clean_report *clean, isosurf_error *err)
{
    uint32_t *before = NULL;
    if (carry && carry->labels) {
        size_t n = 3 * mesh->triangle_count;
        before = malloc((n ? n : 1) * sizeof *before);
        if (!before) {
            err->status = ISOSURF_ERR_NO_MEMORY;
            snprintf(err->message, sizeof err->message, "orient: cannot copy %zu triangles",
                     mesh->triangle_count);
            return err->status;
        }
        memcpy(before, mesh->indices, n * sizeof *before);
    }
    isosurf_status st = isosurf_mesh_orient(mesh, NULL, clean, err);
    if (st == ISOSURF_OK)
        cli_carry_flipped(carry, before, mesh);
    free(before);
    return st;
}

int cli_mesh_steps_run_carry(const cli_mesh_steps *s, const char *what, double voxel, int threads,
                             isosurf_mesh *mesh, cli_carry *carry, cli_mesh_steps_result *res)
{
    memset(res, 0, sizeof *res);
    res->vertices_before = mesh->vertex_count;
    res->triangles_before = mesh->triangle_count;
    double t0 = cli_now();
    isosurf_error err = {0};
    isosurf_status st = ISOSURF_OK;
    int carry_failed = 0; /* the carried labels could not be matched up */
    if (s->weld)
        STEP("welding", &res->t_weld, {
            /* welding keeps every triangle in its place: the labels stay */
            st = isosurf_mesh_weld(mesh, s->weld_tolerance, NULL, &res->clean, &err);
            if (st == ISOSURF_OK && cli_carry_before(carry, mesh)) {
                carry_failed = 1;
            } else if (st == ISOSURF_OK) {
                st = isosurf_mesh_remove_degenerate(mesh, NULL, &res->clean, &err);
                if (st == ISOSURF_OK)
                    cli_carry_after(carry, mesh);
            }
        });
    if (carry_failed)
        return CLI_FAIL;
    if (st == ISOSURF_OK && (s->min_component_triangles || s->largest_component))
        STEP("filtering components", &res->t_components, {
            if (cli_carry_before(carry, mesh)) {
                carry_failed = 1;
            } else {
                st = isosurf_mesh_filter_components(mesh, s->min_component_triangles,
                                                    s->largest_component ? 1 : 0, NULL,
                                                    &res->clean, &err);
                if (st == ISOSURF_OK)
                    cli_carry_after(carry, mesh);
            }
        });
    if (carry_failed)
        return CLI_FAIL;
    if (st == ISOSURF_OK && s->orient)
        STEP("orienting", &res->t_orient, st = orient_carry(mesh, carry, &res->clean, &err));
    if (st == ISOSURF_OK && s->smooth) {
        isosurf_smooth_options o;
        memset(&o, 0, sizeof o);
        o.method = s->smooth_method;
        o.iterations = s->smooth_iterations;
        o.threads = threads;
        o.max_displacement = s->smooth_bound * (s->smooth_bound_voxels ? voxel : 1.0);
        res->smooth_bound_world = o.max_displacement;
        o.progress = cli_progress_callback;
        STEP("smoothing", &res->t_smooth, {
            o.progress_user = &pr_;
            st = isosurf_mesh_smooth(mesh, &o, &err);
        });
    }
    if (st == ISOSURF_OK && (s->decimate_ratio > 0 || s->decimate_error > 0)) {
        isosurf_decimate_options o;
        memset(&o, 0, sizeof o);
        o.target_ratio = s->decimate_ratio;
        o.max_error = s->decimate_error;
        o.collapse_boundary = s->decimate_boundary;
        o.threads = threads;
        o.report = &res->decimate;
        o.progress = cli_progress_callback;
        cli_carry_drop_for_decimation(carry, mesh);
        STEP("decimating", &res->t_decimate, {
            o.progress_user = &pr_;
            st = isosurf_mesh_decimate(mesh, &o, &err);
        });
    }
    res->seconds = cli_now() - t0;
    if (st != ISOSURF_OK)
        return cli_fail_error(what, &err);
    return 0;
}

static const char *decimate_stop_name(isosurf_decimate_stop s)
{
    return s == ISOSURF_DECIMATE_STOP_NO_COLLAPSE ? "no allowed collapse"
           : s == ISOSURF_DECIMATE_STOP_MAX_ERROR ? "max error"
                                                  : "target";
}

void cli_mesh_steps_json(cli_json *j, const cli_mesh_steps *s, const cli_mesh_steps_result *r,
                         const isosurf_mesh *mesh)
{
    const isosurf_clean_report *c = &r->clean;
    cli_json_begin_object(j);
    cli_json_kv_uint(j, "vertices_before", r->vertices_before);
    cli_json_kv_uint(j, "triangles_before", r->triangles_before);
    cli_json_kv_uint(j, "vertices", mesh->vertex_count);
    cli_json_kv_uint(j, "triangles", mesh->triangle_count);
    cli_json_kv_uint(j, "welded_vertices", c->welded_vertices);
    cli_json_kv_uint(j, "degenerate_triangles", c->degenerate_triangles);
    cli_json_kv_uint(j, "duplicate_triangles", c->duplicate_triangles);
    cli_json_kv_uint(j, "removed_components", c->removed_components);
    cli_json_kv_uint(j, "removed_triangles", c->removed_triangles);
    cli_json_kv_uint(j, "flipped_triangles", c->flipped_triangles);
    cli_json_kv_uint(j, "nonorientable_components", c->nonorientable_components);
    cli_json_key(j, "smooth");
    if (s->smooth) {
        cli_json_begin_object(j);
        cli_json_kv_string(j, "method",
                           s->smooth_method == ISOSURF_SMOOTH_TAUBIN ? "taubin" : "laplacian");
        cli_json_kv_uint(j, "iterations", s->smooth_iterations);
        cli_json_kv_double(j, "bound", r->smooth_bound_world);
        cli_json_end_object(j);
    } else {
        cli_json_null(j);
    }
    cli_json_key(j, "decimate");
    if (s->decimate_ratio > 0 || s->decimate_error > 0) {
        cli_json_begin_object(j);
        cli_json_kv_double(j, "ratio", s->decimate_ratio);
        cli_json_kv_double(j, "max_error", s->decimate_error);
        cli_json_kv_bool(j, "boundary", s->decimate_boundary);
        cli_json_kv_uint(j, "target", r->decimate.target_triangles);
        cli_json_kv_uint(j, "reached", r->decimate.triangles);
        cli_json_kv_string(j, "stopped", decimate_stop_name(r->decimate.stopped));
        cli_json_end_object(j);
    } else {
        cli_json_null(j);
    }
    cli_json_kv_double(j, "seconds", r->seconds);
    cli_json_end_object(j);
}

void cli_mesh_steps_note(int quiet, const cli_mesh_steps *s, const cli_mesh_steps_result *r,
                         const isosurf_mesh *mesh)
{
    const isosurf_clean_report *c = &r->clean;
    char smooth[96] = "";
    if (s->smooth)
        snprintf(smooth, sizeof smooth, "; %s x%u",
                 s->smooth_method == ISOSURF_SMOOTH_TAUBIN ? "taubin" : "laplacian",
                 s->smooth_iterations);
    /* Every step that ran, with its own time. */
    char steps[256] = "";
    size_t n = 0;
    const struct {
        int ran;
        const char *name;
        double t;
    } list[] = {{s->weld, "weld", r->t_weld},
                {s->min_component_triangles || s->largest_component, "components",
                 r->t_components},
                {s->orient, "orient", r->t_orient},
                {s->smooth, "smooth", r->t_smooth},
                {s->decimate_ratio > 0 || s->decimate_error > 0, "decimate", r->t_decimate}};
    for (size_t i = 0; i < sizeof list / sizeof list[0]; i++)
        if (list[i].ran && n < sizeof steps)
            n += (size_t)snprintf(steps + n, sizeof steps - n, "%s%s %.3f", n ? ", " : " (",
                                  list[i].name, list[i].t);
    if (n && n < sizeof steps)
        snprintf(steps + n, sizeof steps - n, ")");
    cli_note(quiet,
             "processed: %zu -> %zu vertices, %zu -> %zu triangles (welded %zu, degenerate %zu, "
             "duplicate %zu, components removed %zu, flipped %zu%s); %.3f s%s",
             r->vertices_before, mesh->vertex_count, r->triangles_before, mesh->triangle_count,
             c->welded_vertices, c->degenerate_triangles, c->duplicate_triangles,
             c->removed_components, c->flipped_triangles, smooth, r->seconds, steps);
}

void cli_mesh_steps_warn(int quiet, const cli_mesh_steps *s, const cli_mesh_steps_result *r)
{
    const isosurf_decimate_report *d = &r->decimate;
    if ((s->decimate_ratio > 0 || s->decimate_error > 0) && d->target_triangles > 0 &&
        d->triangles > d->target_triangles)
        cli_note(quiet,
                 "decimate: stopped at %zu triangles, short of the target %zu: %s; smoothing "
                 "first (--presmooth, --smooth), --largest-component or a level with fewer "
                 "handles reaches further (docs/cli.md)",
                 d->triangles, d->target_triangles,
                 d->stopped == ISOSURF_DECIMATE_STOP_MAX_ERROR
                     ? "the next collapse would exceed --decimate-error"
                     : "no allowed collapse is left (each would change the topology, fold a "
                       "triangle or move a locked vertex)");
}
