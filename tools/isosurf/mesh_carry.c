/* mesh_carry.c - label pairs and vertex attributes through `process`
 * (mesh_carry.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_carry.h"

/* A triangle's fingerprint: its corner positions, bit for bit, in corner
 * order (the steps that drop triangles move the kept ones unchanged; their
 * vertices may be renumbered, their positions are not touched). */
static uint64_t triangle_key(const isosurf_mesh *m, size_t t)
{
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < 3; k++) {
        const float *p = m->positions + 3 * (size_t)m->indices[3 * t + (size_t)k];
        for (int c = 0; c < 3; c++) {
            uint32_t b;
            memcpy(&b, p + c, sizeof b);
            h = (h ^ b) * 0x100000001B3ull;
            h ^= h >> 29;
        }
    }
    return h;
}

int cli_carry_before(cli_carry *c, const isosurf_mesh *mesh)
{
    if (!c || !c->labels)
        return 0;
    free(c->keys);
    c->keys = malloc((mesh->triangle_count ? mesh->triangle_count : 1) * sizeof *c->keys);
    if (!c->keys)
        return cli_fail("process: cannot allocate %zu triangle keys", mesh->triangle_count);
    for (size_t t = 0; t < mesh->triangle_count; t++)
        c->keys[t] = triangle_key(mesh, t);
    c->key_count = mesh->triangle_count;
    return 0;
}

void cli_carry_after(cli_carry *c, const isosurf_mesh *mesh)
{
    if (!c || !c->labels || !c->keys)
        return;
    /* The kept triangles are a subsequence of the earlier ones: walk both.
     * A kept triangle matches the first earlier one with its fingerprint
     * (a dropped duplicate is always a later one). */
    size_t i = 0;
    for (size_t t = 0; t < mesh->triangle_count; t++, i++) {
        uint64_t k = triangle_key(mesh, t);
        while (i < c->key_count && c->keys[i] != k)
            i++;
        if (i == c->key_count) { /* cannot happen with the library's steps */
            c->labels = NULL;
            c->labels_dropped = "a step reordered the triangles";
            break;
        }
        c->labels[2 * t] = c->labels[2 * i];
        c->labels[2 * t + 1] = c->labels[2 * i + 1];
    }
    free(c->keys);
    c->keys = NULL;
}

void cli_carry_flipped(cli_carry *c, const uint32_t *before, const isosurf_mesh *mesh)
{
    if (!c || !c->labels || !before)
        return;
    for (size_t t = 0; t < mesh->triangle_count; t++)
        if (memcmp(before + 3 * t, mesh->indices + 3 * t, 3 * sizeof *before) != 0) {
            int32_t f = c->labels[2 * t];
            c->labels[2 * t] = c->labels[2 * t + 1];
            c->labels[2 * t + 1] = f;
        }
}

void cli_carry_drop_for_decimation(cli_carry *c, isosurf_mesh *mesh)
{
    if (!c)
        return;
    if (c->labels) {
        c->labels = NULL;
        c->labels_dropped = "decimation does not carry them";
    }
    if (mesh->attribute_count) {
        /* isosurf_mesh_free of a mesh holding only the attributes */
        isosurf_mesh only;
        memset(&only, 0, sizeof only);
        only.allocator = mesh->allocator;
        only.attributes = mesh->attributes;
        only.attribute_count = mesh->attribute_count;
        isosurf_mesh_free(&only);
        mesh->attributes = NULL;
        mesh->attribute_count = 0;
        c->attributes_dropped = "decimation does not carry them";
    }
}

void cli_carry_free(cli_carry *c)
{
    free(c->keys);
    c->keys = NULL;
}

/* Why the labels / attributes are not in the output, or NULL. */
static const char *labels_why(const cli_carry *c, int written, const char *format, char *buf,
                              size_t size)
{
    if (!c->had_labels)
        return NULL;
    if (c->labels_dropped)
        return c->labels_dropped;
    if (written)
        return NULL;
    snprintf(buf, size, "%s files hold no label pairs (PLY and VTP do)", format);
    return buf;
}

static const char *attributes_why(const cli_carry *c, int written, const char *format, char *buf,
                                  size_t size)
{
    if (!c->had_attributes)
        return NULL;
    if (c->attributes_dropped)
        return c->attributes_dropped;
    if (written)
        return NULL;
    snprintf(buf, size, "%s files hold no vertex colours (PLY does)", format);
    return buf;
}

void cli_carry_json(cli_json *j, const cli_carry *c, int labels_written, int attributes_written,
                    const char *format)
{
    char b1[96], b2[96];
    const char *lw = labels_why(c, labels_written, format, b1, sizeof b1);
    const char *aw = attributes_why(c, attributes_written, format, b2, sizeof b2);
    if (c->had_labels)
        cli_json_kv_bool(j, "labels", lw == NULL);
    if (c->had_attributes)
        cli_json_kv_bool(j, "vertex_colors", aw == NULL);
    if (!lw && !aw)
        return;
    cli_json_key(j, "dropped");
    cli_json_begin_object(j);
    if (lw)
        cli_json_kv_string(j, "labels", lw);
    if (aw)
        cli_json_kv_string(j, "vertex_colors", aw);
    cli_json_end_object(j);
}

void cli_carry_note(int quiet, const cli_carry *c, int labels_written, int attributes_written,
                    const char *format)
{
    char b1[96], b2[96];
    const char *lw = labels_why(c, labels_written, format, b1, sizeof b1);
    const char *aw = attributes_why(c, attributes_written, format, b2, sizeof b2);
    if (lw)
        cli_note(quiet, "dropped the input's label_front/label_back: %s", lw);
    if (aw)
        cli_note(quiet, "dropped the input's vertex colours: %s", aw);
}
