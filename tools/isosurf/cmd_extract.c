/* cmd_extract.c - `isosurf extract INPUT -o OUT ...`: load a volume (or
 * generate a field), pick the level, extract, optionally check, write. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli.h"
#include "extract_labels.h"
#include "extract_stream.h"
#include "inputs.h"
#include "memory_limit.h"
#include "mesh_steps.h"
#include "progress.h"
#include "render_opts.h"
#include "view_page.h"
#include "world_opts.h"

#define EXTRACT_MAX_THREADS 65536
#define EXTRACT_MAX_RELAX 1000000
#define EXTRACT_MAX_LEVELS 64
#define EXTRACT_PATH_MAX 4096

typedef struct extract_args {
    const char *input, *out;
    int have_level;
    double level;                       /* levels[0] */
    double levels[EXTRACT_MAX_LEVELS]; /* -l L1,L2,...: one output per level */
    int level_count;
    isosurf_method method;
    int threads;
    unsigned relax; /* --relax: surface nets relaxation iterations */
    double dc_threshold; /* --dc-threshold (0: the library's default) */
    int dc_clamp;        /* --dc-clamp */
    double adaptive;     /* --adaptive TOL (dc; 0: the uniform grid) */
    unsigned flags; /* ISOSURF_EXTRACT_* */
    size_t max_memory; /* --max-memory, else MemAvailable; 0: unknown, no limit */
    int max_memory_given;
    unsigned write_flags; /* --ascii, --no-sync: ISOSURF_WRITE_* */
    int check, json, quiet;
    isosurf_mesh_format format;
    cli_input_options in;
    cli_mesh_steps steps; /* --smooth, --min-component-triangles, ... */
    const char *preview;  /* --preview PNG */
    const char *view_html; /* --view-html PAGE (view_page.h) */
    isosurf_render_options render; /* --size, --view, --color for the preview */
    cli_world_options world;       /* --space, --world-convention */
    int labels;           /* --labels (or --labels-only, --split-labels): a label map */
    cli_labels_args lab;  /* its options: --labels-only, --split-labels, --background */
} extract_args;

typedef struct extract_run {
    cli_input in;
    double level;
    const char *level_source; /* "option", "field" or "otsu" */
    int have_summary;
    cli_volume_summary summary;
    int exact_hermite; /* dc with the generated field's exact Hermite data */
    isosurf_mesh mesh;
    isosurf_mesh_report report;
    cli_mesh_steps_result steps;
    double t_start, t_load, t_extract, t_check, t_write, t_total;
    const char *out;                    /* this level's output file */
    char out_buf[EXTRACT_PATH_MAX];
    isosurf_volume_index *index;        /* several levels: built once, shared */
    double t_index;
    size_t cap_triangles;               /* --cap: the mesh's last ones (before processing) */
} extract_run;

/* What the JSON report keeps of each level when there are several. */
typedef struct level_result {
    double level;
    char out[EXTRACT_PATH_MAX];
    size_t vertices, triangles, cap_triangles;
    isosurf_mesh_report report;
    cli_mesh_steps_result steps;
    double t_extract, t_check, t_write;
} level_result;

/* The thread count the library resolves `requested` to (threads.c: 0 means
 * every processor OpenMP sees; a serial build always runs one). */
static int resolve_threads(int requested)
{
#ifdef _OPENMP
    if (requested > 0)
        return requested;
    int n = omp_get_num_procs();
    return n > 0 ? n : 1;
#else
    (void)requested;
    return 1;
#endif
}

static const char *mesh_format_name(isosurf_mesh_format f)
{
    const char *name = isosurf_mesh_format_name(f);
    return name ? name : "?";
}

static int mesh_format_of(const char *path, isosurf_mesh_format *out)
{
    *out = isosurf_mesh_format_from_path(path);
    return *out != ISOSURF_MESH_FORMAT_AUTO;
}

static int parse_method(extract_args *c, const char *v)
{
    if (isosurf_method_parse(v, &c->method))
        return 0;
    char names[256] = "";
    for (int m = 1; m < 64; m++) {
        const char *name = isosurf_method_name((isosurf_method)m);
        if (!name)
            break;
        size_t len = strlen(names);
        snprintf(names + len, sizeof names - len, "%s%s", len ? ", " : "", name);
    }
    return cli_usage_error("extract", "-m: unknown method '%s' (known: %s)", v, names);
}

/* -l L or -l L1,L2,...: distinct finite levels. */
static int parse_levels(extract_args *c, const char *v)
{
    if (strcmp(v, "auto") == 0) { /* the first suggestion: as without -l */
        c->level_count = 0;
        c->have_level = 0;
        return 0;
    }
    char buf[1024];
    if (strlen(v) >= sizeof buf)
        return cli_usage_error("extract", "-l: the list is longer than %zu characters",
                               sizeof buf - 1);
    strcpy(buf, v);
    c->level_count = 0;
    for (char *item = buf, *next; item; item = next) {
        next = strchr(item, ',');
        if (next)
            *next++ = '\0';
        double level;
        if (!cli_parse_double(item, &level))
            return cli_usage_error("extract", "-l: expected a finite number or a comma-separated "
                                   "list of them, got '%s'", v);
        if (c->level_count == EXTRACT_MAX_LEVELS)
            return cli_usage_error("extract", "-l: at most %d levels", EXTRACT_MAX_LEVELS);
        for (int i = 0; i < c->level_count; i++)
            if (c->levels[i] == level)
                return cli_usage_error("extract", "-l: level %.6g is given twice", level);
        c->levels[c->level_count++] = level;
    }
    c->level = c->levels[0];
    c->have_level = 1;
    return 0;
}

/* Options that take a value. Returns 1 if `arg` is not one of them. */
static int parse_value_option(extract_args *c, cli_args *a, const char *arg)
{
    int is_out = strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0;
    int is_level = strcmp(arg, "-l") == 0 || strcmp(arg, "--level") == 0;
    int is_method = strcmp(arg, "-m") == 0 || strcmp(arg, "--method") == 0;
    int is_threads = strcmp(arg, "--threads") == 0;
    int is_relax = strcmp(arg, "--relax") == 0;
    int is_max_memory = strcmp(arg, "--max-memory") == 0;
    int is_dc_threshold = strcmp(arg, "--dc-threshold") == 0;
    int is_preview = strcmp(arg, "--preview") == 0;
    int is_view_html = strcmp(arg, "--view-html") == 0;
    int is_adaptive = strcmp(arg, "--adaptive") == 0;
    int is_only = strcmp(arg, "--labels-only") == 0;
    int is_background = strcmp(arg, "--background") == 0;
    if (!is_out && !is_level && !is_method && !is_threads && !is_relax && !is_max_memory &&
        !is_dc_threshold && !is_preview && !is_adaptive && !is_view_html && !is_only &&
        !is_background)
        return 1;
    const char *v = cli_args_value(a);
    if (!v)
        return CLI_USAGE;
    long long n;
    if (is_view_html) {
        c->view_html = v; /* its name is checked with --view (check_args) */
    } else if (is_only) {
        c->labels = 1;
        return cli_labels_parse_only(&c->lab, v);
    } else if (is_background) {
        if (!cli_parse_int(v, INT32_MIN, INT32_MAX, &n))
            return cli_usage_error("extract", "--background: expected an integer label, got "
                                   "'%s'", v);
        c->lab.background = (int32_t)n;
    } else if (is_preview) {
        if (!cli_ends_with(v, ".png"))
            return cli_usage_error("extract", "--preview: the picture is written as PNG; name "
                                   "it .png, got '%s'", v);
        c->preview = v;
    } else if (is_out) {
        c->out = v;
    } else if (is_level) {
        return parse_levels(c, v);
    } else if (is_method) {
        return parse_method(c, v);
    } else if (is_max_memory) {
        if (!cli_parse_size(v, &c->max_memory))
            return cli_usage_error("extract", "--max-memory: expected a size such as 512M, 8G "
                                   "or 1500000000, got '%s'", v);
        c->max_memory_given = 1;
    } else if (is_dc_threshold) {
        if (!cli_parse_double(v, &c->dc_threshold) || !(c->dc_threshold > 0) ||
            c->dc_threshold > 1)
            return cli_usage_error("extract", "--dc-threshold: expected a number in (0, 1] "
                                   "(dc, mdc), got '%s'", v);
    } else if (is_adaptive) {
        if (!cli_parse_double(v, &c->adaptive) || !(c->adaptive > 0))
            return cli_usage_error("extract", "--adaptive: expected a positive number (the QEF "
                                   "residual in world units squared; dc), got '%s'", v);
    } else if (is_relax) {
        if (!cli_parse_int(v, 0, EXTRACT_MAX_RELAX, &n))
            return cli_usage_error("extract", "--relax: expected an integer in 0..%d "
                                   "(iterations; sn only), got '%s'", EXTRACT_MAX_RELAX, v);
        c->relax = (unsigned)n;
    } else {
        if (!cli_parse_int(v, 0, EXTRACT_MAX_THREADS, &n))
            return cli_usage_error("extract", "--threads: expected an integer in 0..%d "
                                   "(0: all cores), got '%s'", EXTRACT_MAX_THREADS, v);
        c->threads = (int)n;
    }
    return 0;
}

/* Flags. Returns 1 if `arg` is not one of them. */
static int parse_flag(extract_args *c, cli_args *a, const char *arg)
{
    static const char *const names[] = {"--no-normals", "--invert", "--ascii", "--check",
                                        "--json", "--quiet", "-q", "--dc-clamp", "--cap",
                                        "--labels", "--split-labels", "--no-sync"};
    size_t n = sizeof names / sizeof names[0], which = n;
    for (size_t i = 0; i < n; i++)
        if (strcmp(arg, names[i]) == 0)
            which = i;
    if (which == n)
        return 1;
    if (!cli_args_flag(a))
        return CLI_USAGE;
    switch (which) {
    case 0: c->flags |= ISOSURF_EXTRACT_NO_NORMALS; break;
    case 1: c->flags |= ISOSURF_EXTRACT_INVERT; break;
    case 2: c->write_flags |= ISOSURF_WRITE_ASCII; break;
    case 3: c->check = 1; break;
    case 4: c->json = 1; break;
    case 7: c->dc_clamp = 1; break;
    case 8: c->flags |= ISOSURF_EXTRACT_CAP; break;
    case 9: c->labels = 1; break;
    case 10: c->labels = c->lab.split = 1; break;
    case 11: c->write_flags |= ISOSURF_WRITE_NO_SYNC; break;
    default: c->quiet = 1; break;
    }
    return 0;
}

static int parse_option(extract_args *c, cli_args *a, const char *arg)
{
    int rc = parse_value_option(c, a, arg);
    if (rc != 1)
        return rc;
    if ((rc = parse_flag(c, a, arg)) != 1)
        return rc;
    if ((rc = cli_mesh_steps_option(&c->steps, a, arg, "extract")) != 1)
        return rc;
    if ((rc = cli_render_option(&c->render, a, arg)) != 0)
        return rc == 1 ? 0 : rc;
    if ((rc = cli_world_option(&c->world, a, arg)) != 0)
        return rc == 1 ? 0 : rc;
    rc = cli_input_option(&c->in, a, arg);
    if (rc == 1)
        return 0;
    if (rc != 0)
        return rc;
    return cli_usage_error("extract", "unknown option '%s'", arg);
}

static int option_of(void *c, cli_args *a, const char *arg)
{
    return parse_option(c, a, arg);
}

/* A label map takes none of the isosurface options. */
static int check_label_args(const extract_args *c)
{
    if (c->have_level || c->level_count)
        return cli_usage_error("extract", "--labels extracts every label; it takes no -l");
    if (c->method || c->flags || c->dc_clamp || c->dc_threshold > 0 || c->adaptive > 0)
        return cli_usage_error("extract", "--labels has its own construction; -m, --cap, "
                               "--invert, --no-normals and the dc options do not apply");
    if (cli_mesh_steps_any(&c->steps))
        return cli_usage_error("extract", "--labels: the mesh processing options would break "
                               "the shared interfaces; run them on the --split-labels files");
    if (c->view_html)
        return cli_usage_error("extract", "--labels: --view-html shows plain meshes; run "
                               "`isosurf view` on a --split-labels file");
    return -1;
}

static int check_args(const extract_args *c)
{
    if (c->labels && check_label_args(c) >= 0)
        return CLI_USAGE;
    if (!c->labels && (c->lab.background || c->lab.split))
        return cli_usage_error("extract", "--background applies to --labels only");
    if (c->adaptive > 0 && c->method != ISOSURF_METHOD_DC)
        return cli_usage_error("extract", "--adaptive applies to -m dc only (method %s)",
                               isosurf_method_name(c->method));
    if (!c->input)
        return cli_usage_error("extract", "missing INPUT");
    if (!c->out)
        return cli_usage_error("extract", "missing -o OUT");
    if (cli_input_check("extract", c->input, &c->in))
        return CLI_USAGE;
    if (cli_mesh_steps_check(&c->steps, "extract", 1))
        return CLI_USAGE;
    if (c->view_html && cli_check_view_html_name("extract", "--view-html", c->view_html,
                                                 &c->render))
        return CLI_USAGE;
    return -1;
}

static int level_path(const char *out, double level, char *buf, size_t size);

/* Several levels must give several file names (-1: they do). */
static int check_level_paths(const extract_args *c)
{
    static char a[EXTRACT_PATH_MAX], b[EXTRACT_PATH_MAX];
    for (int i = 0; c->level_count > 1 && i < c->level_count; i++)
        for (int k = i + 1; k < c->level_count; k++) {
            if (!level_path(c->out, c->levels[i], a, sizeof a) ||
                !level_path(c->out, c->levels[k], b, sizeof b))
                return cli_usage_error("extract", "-o: '%s' is too long for per-level names",
                                       c->out);
            if (strcmp(a, b) == 0)
                return cli_usage_error("extract", "-l: levels %.17g and %.17g would both be "
                                       "written to '%s'", c->levels[i], c->levels[k], a);
        }
    return -1;
}

/* Returns -1 to go on, else the exit code. */
static int parse_args(extract_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "extract", argc, argv);
    memset(c, 0, sizeof *c);
    int rc = cli_parse_command(&a, "INPUT", &c->input, option_of, c);
    if (rc >= 0)
        return rc;
    rc = check_args(c);
    if (rc >= 0)
        return rc;
    if (!mesh_format_of(c->out, &c->format))
        return cli_usage_error("extract", "cannot tell the format of '%s' from its extension "
                               "(.stl .obj .ply .glb .vtp .gii)", c->out);
    return check_level_paths(c);
}

/* The level when -l is absent: the field's own, or Otsu over the data. */
static int default_level(const extract_args *c, extract_run *r)
{
    if (r->in.is_gen) {
        const isosurf_field_info *info = isosurf_field_get_info(r->in.kind);
        r->level = info ? info->level : 0.0;
        r->level_source = "field";
        cli_note(c->quiet, "level not given; using the %s field's level %.6g",
                 info && info->name ? info->name : "generated", r->level);
        return 0;
    }
    int rc = cli_summarize_volume(c->input, &r->in.data.view, 1, &r->summary);
    if (rc)
        return rc;
    r->have_summary = 1;
    if (!r->summary.have_otsu1)
        return cli_fail("%s: cannot suggest a level (%s); give one with -l", c->input,
                        r->summary.otsu_error.message);
    r->level = r->summary.otsu1;
    r->level_source = "otsu";
    cli_note(c->quiet, "level not given; using Otsu level %.6g", r->level);
    return 0;
}

/* OUT with "-LEVEL" before its extension: bone.ply at 80 is bone-80.ply. */
static int level_path(const char *out, double level, char *buf, size_t size)
{
    const char *slash = strrchr(out, '/');
    const char *dot = strrchr(slash ? slash + 1 : out, '.');
    int stem = (int)(dot - out);
    int n = snprintf(buf, size, "%.*s-%.6g%s", stem, out, level, dot);
    return n > 0 && (size_t)n < size;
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
    opts.dc.threshold = c->dc_threshold;
    opts.dc.clamp = c->dc_clamp;
    opts.dc.adaptive_tolerance = c->adaptive;
    int dual = c->method == ISOSURF_METHOD_DC || c->method == ISOSURF_METHOD_MDC;
    if ((c->dc_clamp || c->dc_threshold > 0) && !dual)
        cli_note(c->quiet,
                 "--dc-clamp and --dc-threshold apply to -m dc and mdc only; ignored");
    r->exact_hermite = dual && cli_input_exact_field(&r->in, &opts);
    opts.progress = cli_progress_callback;
    opts.progress_user = &progress;
    opts.index = r->index;
    opts.cap_triangles = &r->cap_triangles;
    opts.stream = stream;
    isosurf_error err = {0};
    double t0 = cli_now();
    cli_progress_start(&progress, !c->quiet && !c->json);
    isosurf_status st = isosurf_extract(&r->in.data.view, r->level, &opts, &r->mesh, &err);
    cli_progress_finish(&progress);
    r->t_extract = cli_now() - t0;
    if (st != ISOSURF_OK) {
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
    if (isosurf_mesh_check(&r->mesh, &r->report, NULL, &err) != ISOSURF_OK)
        return cli_fail_error(r->out, &err);
    r->t_check = cli_now() - t0;
    return 0;
}

/* The whole mesh, or the wait for a stream's last parts. */
static int run_write(const extract_args *c, extract_run *r, cli_extract_stream *stream)
{
    double t0 = cli_now();
    if (stream->writer) {
        int rc = cli_extract_stream_commit(stream, r->out);
        r->t_write = cli_now() - t0;
        return rc;
    }
    isosurf_error err = {0};
    if (isosurf_write_mesh(r->out, &r->mesh, c->format, c->write_flags, &err) != ISOSURF_OK)
        return cli_fail_error(r->out, &err);
    r->t_write = cli_now() - t0;
    return 0;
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
    cli_json_kv_int(j, "threads", resolve_threads(c->threads));
    cli_json_kv_string(j, "space", cli_mesh_space_name(&r->mesh, c->world.index));
    cli_json_kv_bool(j, "normals", normals);
    cli_json_kv_bool(j, "invert", (c->flags & ISOSURF_EXTRACT_INVERT) != 0);
}

/* Several levels: the common keys, then "levels": one object per level. */
static void print_json_levels(const extract_args *c, const extract_run *r,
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

static void print_json(const extract_args *c, const extract_run *r)
{
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    json_input(&j, c, r);
    cli_json_kv_double(&j, "level", r->level);
    cli_json_kv_string(&j, "level_source", r->level_source);
    json_method(&j, c, r, r->mesh.normals != NULL);
    cli_json_kv_uint(&j, "vertices", r->mesh.vertex_count);
    cli_json_kv_uint(&j, "triangles", r->mesh.triangle_count);
    if (c->flags & ISOSURF_EXTRACT_CAP)
        cli_json_kv_uint(&j, "cap_triangles", r->cap_triangles);
    cli_json_kv_string(&j, "output", r->out);
    cli_json_kv_string(&j, "format", mesh_format_name(c->format));
    cli_json_key(&j, "seconds");
    cli_json_begin_object(&j);
    cli_json_kv_double(&j, "load", r->t_load);
    cli_json_kv_double(&j, "extract", r->t_extract);
    if (c->check)
        cli_json_kv_double(&j, "check", r->t_check);
    cli_json_kv_double(&j, "write", r->t_write);
    cli_json_kv_double(&j, "total", r->t_total);
    cli_json_end_object(&j);
    if (c->check) {
        cli_json_key(&j, "check");
        cli_json_report(&j, &r->report);
    }
    if (cli_mesh_steps_any(&c->steps)) {
        cli_json_key(&j, "process");
        cli_mesh_steps_json(&j, &c->steps, &r->steps, &r->mesh);
    }
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

static void print_human(const extract_args *c, const extract_run *r)
{
    if (!c->quiet) {
        const char *method = isosurf_method_name(c->method);
        int threads = resolve_threads(c->threads);
        fprintf(stderr,
                "isosurf: %s -> %s: %zu vertices, %zu triangles (level %.6g, %s, %d thread%s); "
                "%.3f s (load %.3f, extract %.3f, write %.3f)\n",
                c->input, r->out, r->mesh.vertex_count, r->mesh.triangle_count, r->level,
                method ? method : "?", threads, threads == 1 ? "" : "s", r->t_total, r->t_load,
                r->t_extract, r->t_write);
    }
    if (cli_mesh_steps_any(&c->steps))
        cli_mesh_steps_note(c->quiet, &c->steps, &r->steps, &r->mesh);
    if (c->check)
        cli_print_report_line(stdout, &r->report);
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
    return cli_mesh_steps_run(&c->steps, c->input, voxel, c->threads, &r->mesh, &r->steps);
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
    if (!cli_mesh_steps_any(&c->steps) &&
        (rc = cli_extract_stream_open(stream, r->out, c->format, flags, &c->world,
                                      &r->in.data)) != 0)
        return rc;
    if ((rc = run_extract(c, r, stream->writer ? &stream->hooks : NULL)) != 0 ||
        (rc = warn_if_empty(c, r)) != 0)
        return rc;
    if (stream->writer)
        cli_extract_stream_finished(stream, &r->mesh);
    else if ((rc = cli_world_apply(&c->world, c->format, &r->in.data, c->input, &r->mesh)) !=
                 0 ||
             (rc = run_steps(c, r)) != 0)
        return rc;
    return c->check ? run_check(c, r) : 0;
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
    /* The preview and the page of each level are named like its mesh:
     * PNG-LEVEL.png, PAGE-LEVEL.html. */
    char name[EXTRACT_PATH_MAX];
    if (c->preview) {
        if (c->level_count > 1 && !level_path(c->preview, r->level, name, sizeof name))
            return cli_fail("extract: %s: the preview name for level %.6g is too long",
                            c->preview, r->level);
        if ((rc = cli_render_png(&r->mesh, &c->render, c->level_count > 1 ? name : c->preview)))
            return rc;
    }
    if (c->view_html) {
        if (c->level_count > 1 && !level_path(c->view_html, r->level, name, sizeof name))
            return cli_fail("extract: %s: the page name for level %.6g is too long",
                            c->view_html, r->level);
        return cli_write_view_html(&r->mesh, r->out, &c->render,
                                   c->level_count > 1 ? name : c->view_html);
    }
    return 0;
}

/*
 * Several levels (-l L1,L2,...): one file per level, OUT with "-LEVEL"
 * before its extension. The volume is indexed once (isosurf_volume_index),
 * so each level after the first skips the blocks it does not cross.
 */
static int run_levels(const extract_args *c, extract_run *r)
{
    level_result *levels = calloc((size_t)c->level_count, sizeof *levels);
    if (!levels)
        return cli_fail("extract: out of memory");
    isosurf_error err = {0};
    double t0 = cli_now();
    int rc = 0;
    if (isosurf_volume_index_build(&r->in.data.view, c->threads, NULL, &r->index, &err))
        rc = cli_fail_error(c->input, &err);
    r->t_index = cli_now() - t0;
    for (int i = 0; i < c->level_count && !rc; i++) {
        r->level = c->levels[i];
        if (!level_path(c->out, r->level, r->out_buf, sizeof r->out_buf)) {
            rc = cli_fail("extract: %s: the output name for level %.6g is too long", c->out,
                          r->level);
            break;
        }
        r->out = r->out_buf;
        isosurf_mesh_free(&r->mesh);
        memset(&r->steps, 0, sizeof r->steps);
        if ((rc = run_level(c, r)) != 0)
            break;
        level_result *l = &levels[i];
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
        r->t_total = cli_now() - r->t_start;
        if (!c->json)
            print_human(c, r);
    }
    r->t_total = cli_now() - r->t_start;
    if (!rc && c->json)
        print_json_levels(c, r, levels, c->level_count);
    free(levels);
    return rc;
}

static int run(const extract_args *c, extract_run *r)
{
    r->t_start = cli_now();
    cli_input_options in = c->in;
    in.map = 1;
    int rc = cli_input_open(c->input, &in, &r->in);
    if (rc)
        return rc;
    r->t_load = cli_now() - r->t_start;
    if (c->labels) {
        cli_labels_args la = c->lab;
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
    if ((rc = run_level(c, r)) != 0)
        return rc;
    r->t_total = cli_now() - r->t_start;
    if (c->json)
        print_json(c, r);
    else
        print_human(c, r);
    return CLI_OK;
}

int cli_cmd_extract(int argc, char **argv)
{
    extract_args c;
    int rc = parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    if (!c.max_memory_given)
        c.max_memory = cli_available_memory();
    c.in.max_bytes = c.max_memory;
    c.in.max_bytes_given = c.max_memory_given;
    extract_run r;
    memset(&r, 0, sizeof r);
    rc = run(&c, &r);
    isosurf_mesh_free(&r.mesh);
    isosurf_volume_index_free(r.index);
    cli_input_close(&r.in);
    return cli_finish_stdout(rc);
}
