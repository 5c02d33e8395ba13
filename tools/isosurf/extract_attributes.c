/* extract_attributes.c - `extract --attribute` (extract_attributes.h). */
#include "extract_attributes.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* A name as the writers take it: letters, digits, '_', '-', '.'; others
 * become '_'. 1 if anything changed. */
static int clean_name(char *name)
{
    int changed = 0;
    for (char *p = name; *p; p++) {
        char ch = *p;
        int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                 ch == '_' || ch == '-' || ch == '.';
        if (!ok) {
            *p = '_';
            changed = 1;
        }
    }
    return changed;
}

static int pick_one(const char *input, const char *item, size_t len,
                    const isosurf_unstructured_data *d, cli_attributes *a)
{
    char name[160];
    if (len == 0 || len >= sizeof name)
        return cli_usage_error("extract", "--attribute: expected NAME[,NAME...], got '%s'", item);
    memcpy(name, item, len);
    name[len] = 0;
    int magnitude = 0;
    char *colon = strrchr(name, ':');
    if (colon && strcmp(colon + 1, "magnitude") == 0) {
        *colon = 0;
        magnitude = 1;
    }
    const isosurf_unstructured_array *A = name[0] ? isosurf_unstructured_find_array(d, name) : NULL;
    if (!A)
        return cli_fail("%s: --attribute: no array '%s'", input, name);
    if (A->cell_data)
        return cli_fail("%s: --attribute: array '%s' is cell data; only point arrays are "
                        "interpolated onto the surface",
                        input, name);
    if (A->components < 1 || A->components > 4)
        return cli_fail("%s: --attribute: array '%s' has %zu components; 1 to 4 are carried",
                        input, name, A->components);
    if (magnitude && A->components == 1)
        return cli_fail("%s: --attribute: '%s:magnitude': array '%s' has one component", input,
                        name, name);
    if (a->count == CLI_MAX_ATTRIBUTES)
        return cli_usage_error("extract", "--attribute: at most %d arrays", CLI_MAX_ATTRIBUTES);
    size_t i = a->count++;
    char *out = a->names[i];
    snprintf(out, sizeof a->names[i], "%.*s%s", magnitude ? 53 : 63, name,
             magnitude ? "_magnitude" : "");
    if (clean_name(out))
        cli_warn("--attribute: array '%s' is written as '%s' (mesh formats take letters, digits, "
                 "'_', '-' and '.')",
                 name, out);
    for (size_t k = 0; k < i; k++)
        if (strcmp(a->names[k], out) == 0)
            return cli_usage_error("extract", "--attribute: '%s' given twice", out);
    a->list[i].name = out;
    a->list[i].values = A->data;
    a->list[i].components = (unsigned)A->components;
    a->magnitude[i] = magnitude;
    return 0;
}

int cli_attributes_pick(const char *input, const char *spec, const isosurf_unstructured_data *d,
                        cli_attributes *a)
{
    memset(a, 0, sizeof *a);
    for (const char *p = spec;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        int rc = pick_one(input, p, len, d, a);
        if (rc)
            return rc;
        if (!comma)
            return 0;
        p = comma + 1;
    }
}

void cli_attributes_finish(const cli_attributes *a, isosurf_mesh *mesh)
{
    for (size_t i = 0; i < mesh->attribute_count && i < a->count; i++) {
        isosurf_vertex_attribute *m = &mesh->attributes[i];
        if (!a->magnitude[i])
            continue;
        /* In place: vertex v's length goes to values[v], which is at or
         * before its components (v <= v * components). */
        for (size_t v = 0; v < mesh->vertex_count; v++) {
            double s = 0;
            for (unsigned k = 0; k < m->components; k++) {
                double x = m->values[(size_t)m->components * v + k];
                s += x * x;
            }
            m->values[v] = (float)sqrt(s);
        }
        m->components = 1;
    }
}

static void drop(isosurf_mesh *mesh)
{
    isosurf_mesh held;
    memset(&held, 0, sizeof held);
    held.allocator = mesh->allocator;
    held.attributes = mesh->attributes;
    held.attribute_count = mesh->attribute_count;
    mesh->attributes = NULL;
    mesh->attribute_count = 0;
    isosurf_mesh_free(&held);
}

void cli_attributes_before_steps(const cli_mesh_steps *s, int quiet, isosurf_mesh *mesh)
{
    if (!mesh->attribute_count)
        return;
    if (s->weld || s->min_component_triangles || s->largest_component || s->decimate_ratio > 0 ||
        s->decimate_error > 0) {
        cli_note(quiet, "--attribute: the attributes are dropped: --weld, the component "
                        "filters and --decimate do not carry them (--smooth and --orient do)");
        drop(mesh);
    }
}

void cli_attributes_before_write(isosurf_mesh_format format, const char *out, int quiet,
                                 isosurf_mesh *mesh)
{
    if (!mesh->attribute_count || format == ISOSURF_MESH_FORMAT_PLY ||
        format == ISOSURF_MESH_FORMAT_VTP || format == ISOSURF_MESH_FORMAT_GLB)
        return;
    cli_note(quiet, "%s: this format keeps no attributes (.ply, .vtp and .glb do); --attribute "
                    "dropped",
             out);
    drop(mesh);
}

/* 1 when `s` is an attribute name as the writers take it. */
static int name_ok(const char *s)
{
    char copy[64];
    size_t n = strlen(s);
    if (n == 0 || n >= sizeof copy)
        return 0;
    memcpy(copy, s, n + 1);
    return !clean_name(copy);
}

static int all_digits(const char *s)
{
    for (; *s; s++)
        if (*s < '0' || *s > '9')
            return 0;
    return 1;
}

/* FILE and NAME of FILE[:NAME]: NAME when the text after the last ':' is
 * a name and the text before it an existing file (or a gen: spec, whose
 * own last part is a number). */
static void split_spec(const char *spec, char *file, size_t fsize, char *name, size_t nsize)
{
    snprintf(file, fsize, "%s", spec);
    name[0] = 0;
    char *colon = strrchr(file, ':');
    struct stat st;
    if (colon && name_ok(colon + 1)) {
        *colon = 0;
        int gen = strncmp(file, "gen:", 4) == 0 && !all_digits(colon + 1);
        if (gen || (stat(file, &st) == 0 && strncmp(file, "gen:", 4) != 0)) {
            snprintf(name, nsize, "%s", colon + 1);
            return;
        }
        *colon = ':';
    }
    /* the stem of the file's name */
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    if (strncmp(base, "gen:", 4) == 0)
        base += 4;
    snprintf(name, nsize, "%.63s", base);
    char *dot = strchr(name, '.');
    if (dot && dot != name)
        *dot = 0;
    for (char *p = name; *p; p++)
        if (*p == ':')
            *p = '_';
    clean_name(name);
}

int cli_attribute_volume_add(const char *spec, const cli_input_options *options,
                             const isosurf_volume *grid, int threads, isosurf_mesh *mesh)
{
    char file[4096], name[64];
    split_spec(spec, file, sizeof file, name, sizeof name);
    cli_input_options o = *options;
    o.map = 1;
    o.slab_ok = 0;
    o.dataset = NULL;
    if (cli_input_check("extract", file, &o))
        return CLI_USAGE;
    cli_input in;
    memset(&in, 0, sizeof in);
    int rc = cli_input_open(file, &o, &in);
    if (rc) {
        cli_input_close(&in);
        return rc;
    }
    isosurf_error err = {0};
    if (isosurf_mesh_add_volume_attribute(mesh, grid, &in.data.view, name, threads, &err))
        rc = cli_fail("%s: --attribute-volume: %s", file, err.message);
    cli_input_close(&in);
    return rc;
}
