/*
 * world_opts.h - world coordinates in the CLI: extract's --space and
 * --world-convention, and the orientation lines and keys of `info`.
 */
#ifndef ISOSURF_CLI_WORLD_OPTS_H
#define ISOSURF_CLI_WORLD_OPTS_H

#include "args.h"
#include "json.h"

#include <isosurf.h>
#include <stdio.h>

typedef struct cli_world_options {
    int index;           /* --space index: keep the extraction frame */
    isosurf_space convention; /* --world-convention; UNKNOWN: LPS (RAS for .gii) */
} cli_world_options;

/* --space and --world-convention as an option table writing into `o`. */
cli_option_table cli_world_option_table(cli_world_options *o);

/* The convention a mesh written to `format` gets. */
isosurf_space cli_world_convention(const cli_world_options *o, isosurf_mesh_format format);

/* Maps an extracted mesh into the volume's world (unless --space index);
 * 0 or CLI_FAIL after printing. */
int cli_world_apply(const cli_world_options *o, isosurf_mesh_format format,
                    const isosurf_volume_data *volume, const char *what, isosurf_mesh *mesh);

/* "index", "RAS", "LPS", "other" (oriented, no named convention) or
 * "unknown" (axis-aligned: no orientation known) for a mesh's space. */
const char *cli_mesh_space_name(const isosurf_mesh *mesh, int index);

/* info: the space, the direction and the world bounding box of the
 * samples, in the file's own convention. */
void cli_world_print(FILE *fp, const isosurf_volume_data *volume);
void cli_world_json(cli_json *j, const isosurf_volume_data *volume);

/* extract --help: the two options. */
#define CLI_WORLD_HELP \
    "  --space world|index  world (the default): vertices in the scanner's world as the\n" \
    "                       file gives it (NIfTI sform/qform, NRRD space directions,\n" \
    "                       MetaImage TransformMatrix, VTK Direction, DICOM), rotated\n" \
    "                       about the origin, normals rotated, winding kept outward for\n" \
    "                       mirrored grids; files without an orientation (raw, .npy,\n" \
    "                       .vtk, TIFF, gen:) give the same mesh either way. index: the\n" \
    "                       axis-aligned frame origin + (i*sx, j*sy, k*sz)\n" \
    "  --world-convention lps|ras\n" \
    "                       world output in LPS (the default; DICOM, ITK and 3D Slicer's\n" \
    "                       model files) or RAS (NIfTI; the default for .gii): x and y\n" \
    "                       negated when the file's convention is the other one. Written\n" \
    "                       into the file as Slicer reads it: SPACE=LPS in the STL\n" \
    "                       header, a PLY or OBJ comment, VTP field data; a GLB asset\n" \
    "                       extra (glTF's +Y up is not applied); GIfTI's coordinate\n" \
    "                       system (NIFTI_XFORM_SCANNER_ANAT is RAS)\n"

#endif /* ISOSURF_CLI_WORLD_OPTS_H */
