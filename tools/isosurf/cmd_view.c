/* cmd_view.c - `isosurf view INPUT -o PAGE.html`: a self-contained HTML page
 * for the browser. A mesh (.ply, .stl, .obj) is shown with WebGL
 * (isosurf_write_html_view); a volume (any input extract takes) gets the
 * page with a live level slider, which re-extracts in the browser with the
 * library compiled to WebAssembly (isosurf_write_html_volume_view): options
 * -l, -m mc33|mc|sn, --max-samples and the input options (--roi, --step,
 * raw layout, --spacing). */
#include <stdio.h>
#include <math.h>
#include <string.h>

#include "cli.h"
#include "inputs.h"
#include "render_opts.h"
#include "view_page.h"

typedef struct view_args {
    const char *input, *out;
    int quiet;
    int have_level, have_method, have_max_samples;
    double level;
    isosurf_method method;
    size_t max_samples;
    isosurf_render_options render;
    cli_input_options in;
} view_args;

/* --size is refused before its value is read: the page has no fixed size. */
static int refuse_size(void *target, cli_args *a, const char *v)
{
    (void)target;
    (void)a;
    (void)v;
    return cli_usage_error("view", "--size: the page fills the browser window; "
                           "--size is for PNG pictures");
}

static int parse_level(void *target, cli_args *a, const char *v)
{
    view_args *c = target;
    if (!cli_parse_double(v, &c->level))
        return cli_usage_error(a->cmd, "-l: expected one finite number, got '%s'", v);
    c->have_level = 1;
    return 0;
}

static int parse_method(void *target, cli_args *a, const char *v)
{
    view_args *c = target;
    if (!isosurf_method_parse(v, &c->method) ||
        (c->method != ISOSURF_METHOD_MC33 && c->method != ISOSURF_METHOD_MC &&
         c->method != ISOSURF_METHOD_SN))
        return cli_usage_error(a->cmd, "-m: the page extracts with mc33, mc or sn, not '%s'", v);
    c->have_method = 1;
    return 0;
}

static int parse_max_samples(void *target, cli_args *a, const char *v)
{
    view_args *c = target;
    uint64_t n;
    if (!cli_parse_u64(v, &n) || n == 0 || n > ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES)
        return cli_usage_error(a->cmd, "--max-samples: expected 1 to %zu, got '%s'",
                               ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES, v);
    c->max_samples = (size_t)n;
    c->have_max_samples = 1;
    return 0;
}

static const cli_option view_options[] = {
    CLI_OPT_REFUSE("--size", refuse_size),
    CLI_OPT_VALUE("--level", "-l", parse_level),
    CLI_OPT_VALUE("--method", "-m", parse_method),
    CLI_OPT_VALUE("--max-samples", NULL, parse_max_samples),
    CLI_OPT_OUTPUT(view_args),
    CLI_OPT_QUIET(view_args),
};

/* A mesh file the page shows as it is (the formats isosurf_read_mesh reads). */
static int is_mesh_path(const char *path)
{
    return cli_ends_with(path, ".ply") || cli_ends_with(path, ".stl") ||
           cli_ends_with(path, ".obj");
}

/* The page frames the mesh by its bounds in float32: a coordinate that is
 * not finite, or bounds whose extent is not (1e38 and -3e38), cannot be
 * shown. Fails naming the input (the page is not written), else 0. */
static int check_mesh_coordinates(const char *input, const isosurf_mesh *m)
{
    static const char axis[3] = {'x', 'y', 'z'};
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (size_t v = 0; v < m->vertex_count; v++) {
        for (int a = 0; a < 3; a++) {
            float x = m->positions[3 * v + (size_t)a];
            if (!isfinite(x))
                return cli_fail("%s: vertex %zu has a non-finite coordinate (%c = %g): the page "
                                "cannot show it",
                                input, v, axis[a], (double)x);
            lo[a] = v == 0 || x < lo[a] ? x : lo[a];
            hi[a] = v == 0 || x > hi[a] ? x : hi[a];
        }
    }
    for (int a = 0; a < 3; a++)
        if (!isfinite(hi[a] - lo[a]))
            return cli_fail("%s: the %c coordinates span %g to %g, wider than float32 holds: "
                            "the page cannot show them",
                            input, axis[a], (double)lo[a], (double)hi[a]);
    return 0;
}

static int view_mesh(const view_args *c)
{
    if (c->have_level || c->have_method || c->have_max_samples)
        return cli_usage_error("view", "-l, -m and --max-samples are for a volume; %s is a mesh",
                               c->input);
    isosurf_label_mesh lm; /* the label pairs of a label PLY, if any */
    isosurf_error err = {0};
    double t0 = cli_now();
    if (isosurf_read_label_mesh(c->input, NULL, &lm, &err) != ISOSURF_OK)
        return cli_fail_error(c->input, &err);
    if (c->render.color == ISOSURF_COLOR_LABEL && !lm.triangle_labels) {
        isosurf_label_mesh_free(&lm);
        return cli_fail("%s: --color label: the mesh has no per-triangle labels (write one "
                        "with `isosurf extract LABELS --labels -o OUT.ply`)", c->input);
    }
    isosurf_render_options ro = c->render;
    ro.triangle_labels = lm.triangle_labels;
    const isosurf_mesh *mesh = &lm.mesh;
    int rc = check_mesh_coordinates(c->input, mesh);
    if (!rc)
        rc = cli_write_view_html(mesh, c->input, &ro, c->out);
    if (!rc && !c->quiet)
        fprintf(stderr, "isosurf: %s -> %s: %zu vertices, %zu triangles, %.3f s\n", c->input,
                c->out, mesh->vertex_count, mesh->triangle_count, cli_now() - t0);
    isosurf_label_mesh_free(&lm);
    return rc;
}

/* The page of a volume: the histogram and the suggested levels of `isosurf
 * info` marked over the slider, the first level -l or extract's default. */
static int view_volume(const view_args *c)
{
    int rc = cli_input_check("view", c->input, &c->in);
    if (rc)
        return rc;
    double t0 = cli_now();
    cli_input_options io = c->in;
    io.map = 1;
    cli_input in;
    if ((rc = cli_input_open(c->input, &io, &in)) != 0)
        return rc;
    const isosurf_volume *v = &in.data.view;
    size_t samples = v->dims[0] * v->dims[1] * v->dims[2];
    size_t cap = c->have_max_samples ? c->max_samples : ISOSURF_HTML_VOLUME_MAX_SAMPLES;
    if (samples > cap) {
        rc = cli_fail("view: %s: %zu x %zu x %zu = %zu samples are more than the page's cap of "
                      "%zu; raise it with --max-samples N (at most %zu) or take fewer with "
                      "--roi or --step",
                      c->input, v->dims[0], v->dims[1], v->dims[2], samples, cap,
                      ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES);
        cli_input_close(&in);
        return rc;
    }
    cli_volume_summary s;
    double level = c->level;
    const char *source = "option";
    /* the default level first: it fills the summary with one Otsu level only */
    if ((!c->have_level && (rc = cli_default_level(c->input, &in, &s, &level, &source)) != 0) ||
        (rc = cli_summarize_volume(c->input, v, 2, &s)) != 0) {
        cli_input_close(&in);
        return rc;
    }
    isosurf_html_level_mark marks[6];
    size_t n = 0;
    if (s.have_otsu1)
        marks[n++] = (isosurf_html_level_mark){"otsu", s.otsu1};
    if (s.have_otsu2) {
        marks[n++] = (isosurf_html_level_mark){"otsu2 low", s.otsu2[0]};
        marks[n++] = (isosurf_html_level_mark){"otsu2 high", s.otsu2[1]};
    }
    const char *ct_names[3];
    double ct[3];
    for (size_t i = 0, k = cli_ct_levels(&s, ct_names, ct); i < k; i++)
        marks[n++] = (isosurf_html_level_mark){ct_names[i], ct[i]};
    const char *slash = strrchr(c->input, '/');
    isosurf_html_volume_options o = {
        .view = c->render.view,
        .title = slash ? slash + 1 : c->input,
        .method = c->method,
        .have_level = 1,
        .level = level,
        .max_samples = cap,
        .histogram = s.stats.count ? s.counts : NULL,
        .histogram_bins = CLI_OTSU_BINS,
        .histogram_min = s.histogram_min,
        .histogram_max = s.histogram_max,
        .marks = marks,
        .mark_count = n,
    };
    isosurf_error err = {0};
    if (isosurf_write_html_volume_view(c->out, &in.data, &o, &err) != ISOSURF_OK)
        rc = cli_fail_error(c->out, &err);
    else if (!c->quiet)
        fprintf(stderr, "isosurf: %s -> %s: %zu x %zu x %zu %s samples, level %.6g (%s), %.3f s\n",
                c->input, c->out, v->dims[0], v->dims[1], v->dims[2],
                isosurf_dtype_name(v->dtype), level, source, cli_now() - t0);
    cli_input_close(&in);
    return rc;
}

int cli_cmd_view(int argc, char **argv)
{
    view_args c;
    memset(&c, 0, sizeof c);
    cli_args a;
    cli_args_init(&a, "view", argc, argv);
    cli_option_table tables[] = {
        CLI_OPTION_TABLE(view_options, &c),
        cli_input_option_table(&c.in),
        cli_render_option_table(&c.render),
    };
    int rc = cli_parse_command(&a, "INPUT", &c.input, tables, sizeof tables / sizeof tables[0]);
    if (rc >= 0)
        return rc;
    if (!c.input)
        return cli_usage_error("view", "missing INPUT (a mesh or a volume)");
    if (!c.out)
        return cli_usage_error("view", "missing -o PAGE.html");
    if ((rc = cli_check_view_html_name("view", "-o", c.out, &c.render)) != 0)
        return rc;
    rc = is_mesh_path(c.input) ? view_mesh(&c) : view_volume(&c);
    return cli_finish_stdout(rc);
}
