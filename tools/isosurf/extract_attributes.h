/* extract_attributes.h - `extract --attribute NAME[,NAME...]` on an
 * unstructured grid (docs/unstructured.md): the point arrays named, carried
 * onto the surface by isosurf_extract_unstructured (isosurf.h) and written
 * by the formats that keep attributes (.ply, .vtp, .glb). */
#ifndef ISOSURF_CLI_EXTRACT_ATTRIBUTES_H
#define ISOSURF_CLI_EXTRACT_ATTRIBUTES_H

#include "cli.h"
#include "inputs.h"
#include "mesh_steps.h"

#define CLI_MAX_ATTRIBUTES 16

typedef struct cli_attributes {
    isosurf_point_attribute list[CLI_MAX_ATTRIBUTES];
    char names[CLI_MAX_ATTRIBUTES][64]; /* as written (NAME, or NAME_magnitude) */
    int magnitude[CLI_MAX_ATTRIBUTES];  /* NAME:magnitude: the vector's length */
    size_t count;
} cli_attributes;

/* Parses `spec` (NAME or NAME:magnitude, comma separated) against the
 * file's point arrays into *a; the exit code (nonzero: printed). */
int cli_attributes_pick(const char *input, const char *spec, const isosurf_unstructured_data *d,
                        cli_attributes *a);

/* After the extraction: the NAME:magnitude attributes become one float a
 * vertex, the vector's length. */
void cli_attributes_finish(const cli_attributes *a, isosurf_mesh *mesh);

/* Drops the mesh's attributes where a step would not keep them in step
 * with the vertices (every step but --smooth and --orient), and where the
 * output format writes none; says so on stderr unless quiet. */
void cli_attributes_before_steps(const cli_mesh_steps *s, int quiet, isosurf_mesh *mesh);
void cli_attributes_before_write(isosurf_mesh_format format, const char *out, int quiet,
                                 isosurf_mesh *mesh);

/* --attribute-volume FILE[:NAME] on a volume: FILE (any input; the same
 * --spacing, --roi, --step, raw options as the input) read whole, checked
 * to be the same grid as `grid`, sampled at the mesh's vertices (in the
 * extraction's frame) into attribute NAME (default: FILE's stem). The exit
 * code (nonzero: printed). */
int cli_attribute_volume_add(const char *spec, const cli_input_options *options,
                             const isosurf_volume *grid, int threads, isosurf_mesh *mesh);

#endif /* ISOSURF_CLI_EXTRACT_ATTRIBUTES_H */
