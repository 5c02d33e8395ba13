/* extract_labels.c - the label map mode of `isosurf extract` (extract_labels.h). */
#include "extract_labels.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "memory_limit.h"
#include "outputs.h"
#include "render_opts.h"

#define LABELS_PATH_MAX 4096

int cli_labels_parse_only(cli_labels_args *a, const char *list)
{
    const char *s = list;
    a->only_count = 0;
    for (;;) {
        const char *end = strchr(s, ',');
        size_t len = end ? (size_t)(end - s) : strlen(s);
        char item[32];
        long long v;
        if (len == 0 || len >= sizeof item)
            return cli_usage_error("extract", "--labels-only: expected a comma-separated list "
                                   "of integer labels, got '%s'", list);
        memcpy(item, s, len);
        item[len] = '\0';
        if (!cli_parse_int(item, INT32_MIN, INT32_MAX, &v))
            return cli_usage_error("extract", "--labels-only: '%s' is not a label (an integer "
                                   "in %d..%d)", item, INT32_MIN, INT32_MAX);
        if (a->only_count == CLI_LABELS_MAX_ONLY)
            return cli_usage_error("extract", "--labels-only: at most %d labels",
                                   CLI_LABELS_MAX_ONLY);
        a->only[a->only_count++] = (int32_t)v;
        if (!end)
            return 0;
        s = end + 1;
    }
}

/* OUT with "-LABEL" before its extension: brain.ply, label 7: brain-7.ply. */
static int label_path(const char *out, int32_t label, char *buf, size_t size)
{
    const char *slash = strrchr(out, '/');
    const char *dot = strrchr(slash ? slash + 1 : out, '.');
    int stem = (int)(dot - out);
    int n = snprintf(buf, size, "%.*s-%d%s", stem, out, (int)label, dot);
    return n > 0 && (size_t)n < size;
}

/* What --check measured of one label's own surface. */
typedef struct label_result {
    int32_t label;
    size_t triangles;
    isosurf_mesh_report report;
} label_result;

/* What check_labels and write_split need in isosurf_label_surfaces' walk. */
typedef struct label_walk {
    const cli_labels_args *args;
    label_result *results; /* check_labels */
    const char *failed;    /* write_split: the file a write failed for */
    char path[LABELS_PATH_MAX];
} label_walk;

static isosurf_status check_one(void *user, size_t i, int32_t label, isosurf_mesh *s,
                                isosurf_error *err)
{
    label_walk *w = user;
    w->results[i].label = label;
    w->results[i].triangles = s->triangle_count;
    return isosurf_mesh_check(s, &w->results[i].report, cli_memory_allocator(), err);
}

static int check_labels(const cli_labels_args *a, const isosurf_label_mesh *m,
                        label_result *res)
{
    isosurf_error err = {0};
    label_walk w = {.args = a, .results = res};
    if (isosurf_label_surfaces(&m->mesh, m->triangle_labels, m->labels, m->label_count,
                               check_one, &w, NULL, &err) != ISOSURF_OK)
        return cli_fail_error(a->input, &err);
    return 0;
}

static isosurf_status write_one(void *user, size_t i, int32_t label, isosurf_mesh *s,
                                isosurf_error *err)
{
    (void)i;
    label_walk *w = user;
    const cli_labels_args *a = w->args;
    if (!label_path(a->out, label, w->path, sizeof w->path)) {
        cli_fail("extract: %s: the output name for label %d is too long", a->out, (int)label);
        w->failed = "";
        return ISOSURF_ERR_INVALID_ARGUMENT;
    }
    const char *pending = cli_output_pending(w->path);
    if (!pending) {
        w->failed = ""; /* said */
        return ISOSURF_ERR_NO_MEMORY;
    }
    w->failed = w->path;
    return isosurf_write_mesh(pending, s, a->format, a->write_flags, err);
}

/* --split-labels: one closed surface per label, OUT-LABEL.EXT. */
static int write_split(const cli_labels_args *a, const isosurf_label_mesh *m)
{
    isosurf_error err = {0};
    label_walk w = {.args = a};
    if (isosurf_label_surfaces(&m->mesh, m->triangle_labels, m->labels, m->label_count,
                               write_one, &w, NULL, &err) == ISOSURF_OK)
        return 0;
    if (w.failed && !w.failed[0])
        return CLI_FAIL; /* already said */
    return cli_fail_error(w.failed ? w.failed : a->input, &err);
}

static void print_json(const cli_labels_args *a, const isosurf_volume *v,
                       const isosurf_label_mesh *m, const isosurf_mesh_report *whole,
                       const label_result *res, const double t[4])
{
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    cli_json_kv_string(&j, "input", a->input);
    cli_json_kv_size3(&j, "dims", v->dims);
    cli_json_kv_string(&j, "dtype", isosurf_dtype_name(v->dtype));
    cli_json_kv_double3(&j, "spacing", v->spacing);
    cli_json_kv_double3(&j, "origin", v->origin);
    cli_json_kv_string(&j, "method", "labels");
    cli_json_kv_string(&j, "space", cli_mesh_space_name(&m->mesh, a->world.index));
    cli_json_kv_int(&j, "background", a->background);
    cli_json_kv_uint(&j, "relax", a->relax);
    cli_json_kv_uint(&j, "label_count", m->label_count);
    cli_json_kv_uint(&j, "vertices", m->mesh.vertex_count);
    cli_json_kv_uint(&j, "triangles", m->mesh.triangle_count);
    cli_json_kv_string(&j, "output", a->out);
    cli_json_kv_string(&j, "format", isosurf_mesh_format_name(a->format));
    cli_json_kv_bool(&j, "split", a->split);
    cli_json_kv_bool(&j, "label_attributes", !a->split && (a->format == ISOSURF_MESH_FORMAT_PLY ||
                                                           a->format == ISOSURF_MESH_FORMAT_VTP));
    cli_json_key(&j, "seconds");
    cli_json_begin_object(&j);
    cli_json_kv_double(&j, "load", t[0]);
    cli_json_kv_double(&j, "extract", t[1]);
    if (a->check)
        cli_json_kv_double(&j, "check", t[2]);
    cli_json_kv_double(&j, "write", t[3]);
    cli_json_end_object(&j);
    if (a->check) {
        cli_json_key(&j, "check");
        cli_json_report(&j, whole);
        cli_json_key(&j, "labels");
        cli_json_begin_array(&j);
        for (size_t i = 0; i < m->label_count; i++) {
            const isosurf_mesh_report *r = &res[i].report;
            cli_json_begin_object(&j);
            cli_json_kv_int(&j, "label", res[i].label);
            cli_json_kv_uint(&j, "triangles", res[i].triangles);
            cli_json_kv_bool(&j, "closed", r->closed);
            cli_json_kv_uint(&j, "nonmanifold_edges", r->nonmanifold_edges);
            cli_json_kv_uint(&j, "nonmanifold_vertices", r->nonmanifold_vertices);
            cli_json_kv_bool(&j, "oriented", r->oriented);
            cli_json_kv_int(&j, "euler", r->euler);
            cli_json_kv_uint(&j, "components", r->components);
            cli_json_kv_double(&j, "area", r->area);
            cli_json_kv_double(&j, "volume", r->volume);
            cli_json_end_object(&j);
        }
        cli_json_end_array(&j);
    }
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

static void print_human(const cli_labels_args *a, const isosurf_label_mesh *m,
                        const label_result *res, const double t[4])
{
    if (!a->quiet)
        fprintf(stderr,
                "isosurf: %s -> %s%s: %zu vertices, %zu triangles, %zu labels (label map); "
                "%.3f s (load %.3f, extract %.3f, write %.3f)\n",
                a->input, a->out, a->split ? " (one file per label)" : "",
                m->mesh.vertex_count, m->mesh.triangle_count, m->label_count,
                t[0] + t[1] + t[2] + t[3], t[0], t[1], t[3]);
    if (!a->check)
        return;
    size_t good = 0;
    for (size_t i = 0; i < m->label_count; i++) {
        const isosurf_mesh_report *r = &res[i].report;
        if (r->closed && r->nonmanifold_edges == 0)
            good++;
        else
            printf("label %d: %zu triangles, %s, %zu non-manifold edges\n", (int)res[i].label,
                   res[i].triangles, r->closed ? "closed" : "open", r->nonmanifold_edges);
    }
    printf("labels: %zu of %zu closed and manifold\n", good, m->label_count);
}

int cli_extract_labels(const cli_labels_args *a, const isosurf_volume_data *volume,
                       double t_load)
{
    isosurf_label_options o;
    memset(&o, 0, sizeof o);
    o.threads = a->threads;
    o.background = a->background;
    o.relax_iterations = a->relax;
    o.allocator = cli_memory_allocator();
    if (a->only_count) {
        o.labels = a->only;
        o.label_count = a->only_count;
    }
    isosurf_label_mesh m;
    isosurf_error err = {0};
    double t[4] = {t_load, 0, 0, 0}, t0 = cli_now();
    if (isosurf_extract_labels(&volume->view, &o, &m, &err) != ISOSURF_OK)
        return cli_fail_error(a->input, &err);
    /* A mirroring direction reverses the winding too, so each triangle's
     * front label stays on the side its normal points to. */
    if (cli_world_apply(&a->world, a->format, volume, a->input, &m.mesh) != 0) {
        isosurf_label_mesh_free(&m);
        return CLI_FAIL;
    }
    t[1] = cli_now() - t0;
    if (m.label_count == 0)
        cli_warn("%s: no label but the background %d%s; the mesh is empty", a->input,
                 (int)a->background, a->only_count ? " among --labels-only" : "");
    int rc = 0;
    isosurf_mesh_report whole;
    memset(&whole, 0, sizeof whole);
    label_result *res = calloc(m.label_count ? m.label_count : 1, sizeof *res);
    if (!res)
        rc = cli_fail("extract: out of memory");
    t0 = cli_now();
    if (!rc && a->check) {
        if (isosurf_mesh_check(&m.mesh, &whole, cli_memory_allocator(), &err) != ISOSURF_OK)
            rc = cli_fail_error(a->input, &err);
        else
            rc = check_labels(a, &m, res);
    }
    t[2] = cli_now() - t0;
    t0 = cli_now();
    if (!rc && a->split) {
        rc = write_split(a, &m);
    } else if (!rc) {
        unsigned flags = a->write_flags;
        if (a->format != ISOSURF_MESH_FORMAT_PLY && a->format != ISOSURF_MESH_FORMAT_VTP)
            cli_note(a->quiet || a->json,
                     "%s: .%s holds the geometry only; the label pairs need .ply or .vtp",
                     a->out, isosurf_mesh_format_name(a->format));
        const char *pending = cli_output_pending(a->out);
        if (!pending)
            rc = CLI_FAIL;
        else if (isosurf_write_label_mesh(pending, &m, a->format, flags, &err) != ISOSURF_OK)
            rc = cli_fail_error(a->out, &err);
    }
    t[3] = cli_now() - t0;
    if (!rc && a->preview) {
        isosurf_render_options ro = a->render;
        ro.triangle_labels = m.triangle_labels;
        const char *pending = cli_output_pending(a->preview);
        rc = pending ? cli_render_png(&m.mesh, &ro, pending) : CLI_FAIL;
    }
    if (!rc) {
        if (a->json)
            print_json(a, &volume->view, &m, &whole, res, t);
        else
            print_human(a, &m, res, t);
    }
    free(res);
    isosurf_label_mesh_free(&m);
    return rc;
}
