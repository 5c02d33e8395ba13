/* extract_options.c - the command line of `isosurf extract`: one table row
 * per option, the checks between options, and the per-level file names. */
#include <stdio.h>
#include <string.h>

#include "extract_command.h"
#include "memory_limit.h"
#include "outputs.h"
#include "render_opts.h"
#include "view_page.h"

static int parse_method(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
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
static int parse_levels(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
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

static int parse_labels_only(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    c->labels = 1;
    return cli_labels_parse_only(&c->label_args, v);
}

static int parse_background(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    long long n;
    (void)a;
    if (!cli_parse_int(v, INT32_MIN, INT32_MAX, &n))
        return cli_usage_error("extract", "--background: expected an integer label, got '%s'", v);
    c->label_args.background = (int32_t)n;
    return 0;
}

static int parse_preview(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    if (!cli_ends_with(v, ".png"))
        return cli_usage_error("extract", "--preview: the picture is written as PNG; name it "
                               ".png, got '%s'", v);
    c->preview = v;
    return 0;
}

static int parse_max_memory(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    if (!cli_parse_size(v, &c->max_memory))
        return cli_usage_error("extract", "--max-memory: expected a size such as 512M, 8G or "
                               "1500000000, got '%s'", v);
    c->max_memory_given = 1;
    return 0;
}

static int parse_dc_threshold(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    if (!cli_parse_double(v, &c->dc_threshold) || !(c->dc_threshold > 0) || c->dc_threshold > 1)
        return cli_usage_error("extract", "--dc-threshold: expected a number in (0, 1] (dc, "
                               "mdc), got '%s'", v);
    return 0;
}

static int parse_adaptive(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    if (!cli_parse_double(v, &c->adaptive) || !(c->adaptive > 0))
        return cli_usage_error("extract", "--adaptive: expected a positive number (the QEF "
                               "residual in world units squared; dc), got '%s'", v);
    return 0;
}

static int parse_relax(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    long long n;
    (void)a;
    if (!cli_parse_int(v, 0, EXTRACT_MAX_RELAX, &n))
        return cli_usage_error("extract", "--relax: expected an integer in 0..%d (iterations; "
                               "sn only), got '%s'", EXTRACT_MAX_RELAX, v);
    c->relax = (unsigned)n;
    return 0;
}

static int parse_interp(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    if (strcmp(v, "linear") == 0)
        c->interp = ISOSURF_INTERP_LINEAR;
    else if (strcmp(v, "cubic") == 0)
        c->interp = ISOSURF_INTERP_CUBIC;
    else
        return cli_usage_error("extract", "--interp: expected linear or cubic, got '%s'", v);
    return 0;
}

static int parse_threads(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    return cli_parse_threads(a, v, &c->threads);
}

static int set_split_labels(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    (void)v;
    c->labels = c->label_args.split = 1;
    return 0;
}

static int parse_presmooth(void *target, cli_args *a, const char *v)
{
    extract_args *c = target;
    (void)a;
    if (!cli_parse_double(v, &c->presmooth) || !(c->presmooth > 0) || c->presmooth > 64)
        return cli_usage_error("extract", "--presmooth: expected a sigma in (0, 64] voxels, got "
                               "'%s'", v);
    return 0;
}

static const cli_option extract_options[] = {
    CLI_OPT_OUTPUT(extract_args),
    CLI_OPT_VALUE("--level", "-l", parse_levels),
    CLI_OPT_VALUE("--method", "-m", parse_method),
    CLI_OPT_VALUE("--threads", NULL, parse_threads),
    CLI_OPT_VALUE("--relax", NULL, parse_relax),
    CLI_OPT_VALUE("--max-memory", NULL, parse_max_memory),
    CLI_OPT_VALUE("--dc-threshold", NULL, parse_dc_threshold),
    CLI_OPT_VALUE("--preview", NULL, parse_preview),
    CLI_OPT_STRING("--view-html", NULL, extract_args, view_html), /* named in check_args */
    CLI_OPT_VALUE("--adaptive", NULL, parse_adaptive),
    CLI_OPT_VALUE("--labels-only", NULL, parse_labels_only),
    CLI_OPT_VALUE("--background", NULL, parse_background),
    CLI_OPT_BITS("--no-normals", NULL, extract_args, flags, ISOSURF_EXTRACT_NO_NORMALS),
    CLI_OPT_BITS("--invert", NULL, extract_args, flags, ISOSURF_EXTRACT_INVERT),
    CLI_OPT_BITS("--ascii", NULL, extract_args, write_flags, ISOSURF_WRITE_ASCII),
    CLI_OPT_SET("--check", NULL, extract_args, check),
    CLI_OPT_SET("--json", NULL, extract_args, json),
    CLI_OPT_QUIET(extract_args),
    CLI_OPT_SET("--dc-clamp", NULL, extract_args, dc_clamp),
    CLI_OPT_BITS("--cap", NULL, extract_args, flags, ISOSURF_EXTRACT_CAP),
    CLI_OPT_SET("--labels", NULL, extract_args, labels),
    CLI_OPT_FLAG("--split-labels", NULL, set_split_labels),
    CLI_OPT_BITS("--no-sync", NULL, extract_args, write_flags, ISOSURF_WRITE_NO_SYNC),
    CLI_OPT_SET("--cell-to-point", NULL, extract_args, cell_to_point),
    CLI_OPT_VALUE("--interp", NULL, parse_interp),
    CLI_OPT_STRING("--attribute", NULL, extract_args, attributes), /* unstructured grids */
    CLI_OPT_STRING("--attribute-volume", NULL, extract_args, attribute_volume), /* volumes */
    CLI_OPT_VALUE("--presmooth", NULL, parse_presmooth),
    CLI_OPT_SET("--fill-holes", NULL, extract_args, fill_holes),
};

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
    if (c->labels && (c->presmooth > 0 || c->fill_holes))
        return cli_usage_error("extract", "--labels: --presmooth and --fill-holes would mix the "
                               "labels; they apply to scalar volumes");
    if (c->fill_holes && c->level_count > 1)
        return cli_usage_error("extract", "--fill-holes fills the cavities of one level; give "
                               "one -l");
    if (!c->labels && (c->label_args.background || c->label_args.split))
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

int extract_level_path(const char *out, double level, char *buf, size_t size)
{
    const char *slash = strrchr(out, '/');
    const char *dot = strrchr(slash ? slash + 1 : out, '.');
    int stem = (int)(dot - out);
    /* A negative level's minus sign is an 'm': bone-m300.ply, not bone--300.ply. */
    char value[40];
    snprintf(value, sizeof value, "%.6g", level);
    int n = snprintf(buf, size, "%.*s-%s%s%s", stem, out, value[0] == '-' ? "m" : "",
                     value[0] == '-' ? value + 1 : value, dot);
    return n > 0 && (size_t)n < size;
}

/* Several levels must give several file names (-1: they do). */
static int check_level_paths(const extract_args *c)
{
    static char a[EXTRACT_PATH_MAX], b[EXTRACT_PATH_MAX];
    for (int i = 0; c->level_count > 1 && i < c->level_count; i++)
        for (int k = i + 1; k < c->level_count; k++) {
            if (!extract_level_path(c->out, c->levels[i], a, sizeof a) ||
                !extract_level_path(c->out, c->levels[k], b, sizeof b))
                return cli_usage_error("extract", "-o: '%s' is too long for per-level names",
                                       c->out);
            if (strcmp(a, b) == 0)
                return cli_usage_error("extract", "-l: levels %.17g and %.17g would both be "
                                       "written to '%s'", c->levels[i], c->levels[k], a);
        }
    return -1;
}

int extract_parse_args(extract_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "extract", argc, argv);
    memset(c, 0, sizeof *c);
    cli_option_table tables[] = {
        CLI_OPTION_TABLE(extract_options, c),
        cli_mesh_steps_option_table(&c->steps),
        cli_render_option_table(&c->render),
        cli_world_option_table(&c->world),
        cli_input_option_table(&c->in),
    };
    int rc = cli_parse_command(&a, "INPUT", &c->input, tables, sizeof tables / sizeof tables[0]);
    if (rc >= 0)
        return rc;
    rc = check_args(c);
    if (rc >= 0)
        return rc;
    if (cli_mesh_output_format("extract", c->out, &c->format))
        return CLI_USAGE;
    if ((rc = check_level_paths(c)) >= 0)
        return rc;
    /* Every output's folder before any work: a missing one fails now. */
    const char *outputs[] = {c->out, c->preview, c->view_html};
    for (size_t i = 0; i < sizeof outputs / sizeof outputs[0]; i++)
        if (outputs[i] && cli_output_check_folder(outputs[i]))
            return CLI_FAIL;
    return -1;
}
