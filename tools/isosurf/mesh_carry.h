/*
 * mesh_carry.h - what `isosurf process` carries from its input besides the
 * geometry: the per-triangle label pairs (label_front/label_back of a label
 * mesh's PLY) and the vertex attributes (a PLY's vertex colours, the mesh
 * attribute "color"). The attributes ride in the mesh itself (the library's
 * welding and component filter move them with their vertex); the label
 * pairs are followed here through each step that drops or flips triangles.
 * Decimation carries neither: they are dropped before it, and said so.
 */
#ifndef ISOSURF_CLI_MESH_CARRY_H
#define ISOSURF_CLI_MESH_CARRY_H

#include "cli.h"

typedef struct cli_carry {
    int32_t *labels;       /* 2 per triangle ([front, back]) or NULL; the caller's buffer */
    int had_labels;        /* the input had label pairs */
    int had_attributes;    /* the input had vertex attributes */
    const char *labels_dropped;     /* why they were dropped (a phrase), or NULL */
    const char *attributes_dropped; /* the same for the vertex attributes */
    uint64_t *keys;        /* scratch: one fingerprint per triangle before a step */
    size_t key_count;
} cli_carry;

/* Before a step that may drop triangles (keeping the others' order and
 * corner order): fingerprints of every triangle. Returns 0, or CLI_FAIL
 * after a message (out of memory). With no labels it does nothing. */
int cli_carry_before(cli_carry *c, const isosurf_mesh *mesh);
/* After that step: the label pairs of the kept triangles, compacted. */
void cli_carry_after(cli_carry *c, const isosurf_mesh *mesh);
/* Around isosurf_mesh_orient: `before` is a copy of the indices (same
 * triangle count after); a triangle whose corners changed was flipped, so
 * its front and back swap. */
void cli_carry_flipped(cli_carry *c, const uint32_t *before, const isosurf_mesh *mesh);
/* Before decimation: drops the labels and the mesh's attributes, noting why. */
void cli_carry_drop_for_decimation(cli_carry *c, isosurf_mesh *mesh);
void cli_carry_free(cli_carry *c);

/* The "vertex_colors"-style names of what was dropped, for --json: adds
 * the keys "labels" / "vertex_attributes" (true: written) and, when
 * something was dropped, "dropped": {what: why}. Nothing for an input
 * that had neither. `labels_written` / `attributes_written` say whether
 * the output format stores them. */
void cli_carry_json(cli_json *j, const cli_carry *c, int labels_written, int attributes_written,
                    const char *format);
/* The same as notes on stderr (unless quiet). */
void cli_carry_note(int quiet, const cli_carry *c, int labels_written, int attributes_written,
                    const char *format);

#endif /* ISOSURF_CLI_MESH_CARRY_H */
