/*
 * mesh_steps.h - the mesh processing options `isosurf extract` and
 * `isosurf process` share (--smooth, --smooth-bound, --weld, --orient,
 * --min-component-triangles, --largest-component, --decimate,
 * --decimate-error, --decimate-boundary), their parsing, running
 * them in a fixed order on a mesh, and their JSON / human summary.
 */
#ifndef ISOSURF_CLI_MESH_STEPS_H
#define ISOSURF_CLI_MESH_STEPS_H

#include "cli.h"
#include "mesh_carry.h"

typedef struct cli_mesh_steps {
    int weld;                 /* --weld TOL given */
    double weld_tolerance;
    int orient;               /* --orient */
    size_t min_component_triangles; /* 0: keep all */
    int largest_component;    /* --largest-component */
    int smooth;               /* --smooth given */
    isosurf_smooth_method smooth_method;
    unsigned smooth_iterations;
    double smooth_bound;      /* --smooth-bound value (0: none) */
    int smooth_bound_voxels;  /* the value had the suffix "vox" */
    double decimate_ratio;    /* --decimate RATIO (0: none) */
    double decimate_error;    /* --decimate-error D (0: none) */
    int decimate_boundary;    /* --decimate-boundary: boundary edges may collapse */
    int progress;             /* set by the command: show the progress line (progress.h) */
} cli_mesh_steps;

/* What a run did, for the summaries. */
typedef struct cli_mesh_steps_result {
    isosurf_clean_report clean;
    size_t vertices_before, triangles_before;
    double smooth_bound_world; /* the bound actually used (world units) */
    double seconds;
    /* Each step's own seconds (0 where it did not run). */
    double t_weld, t_components, t_orient, t_smooth, t_decimate;
    isosurf_decimate_report decimate; /* when decimation ran */
} cli_mesh_steps_result;

/* The options above as an option table writing into `s`. */
cli_option_table cli_mesh_steps_option_table(cli_mesh_steps *s);

/* 1 if any step is asked for. */
int cli_mesh_steps_any(const cli_mesh_steps *s);

/* Runs the steps in the order weld (+ degenerate/duplicate removal),
 * component filter, orient, smooth, decimate. `voxel` is the grid spacing that a
 * "vox" bound is measured in (0: none known, which is then a usage error
 * reported by cli_mesh_steps_check). Returns 0 or CLI_FAIL after a message
 * naming `what`. */
int cli_mesh_steps_run(const cli_mesh_steps *s, const char *what, double voxel, int threads,
                       isosurf_mesh *mesh, cli_mesh_steps_result *res);

/* cli_mesh_steps_run carrying the label pairs of `carry` (NULL: none; the
 * vertex attributes ride in the mesh) through the steps (mesh_carry.h). */
int cli_mesh_steps_run_carry(const cli_mesh_steps *s, const char *what, double voxel, int threads,
                             isosurf_mesh *mesh, cli_carry *carry, cli_mesh_steps_result *res);

/* Usage checks that depend on the command: CLI_USAGE after a message, or 0. */
int cli_mesh_steps_check(const cli_mesh_steps *s, const char *cmd, int have_voxel);

/* The "process" object of --json: the steps and what they changed. */
void cli_mesh_steps_json(cli_json *j, const cli_mesh_steps *s, const cli_mesh_steps_result *r,
                         const isosurf_mesh *mesh);
/* One human line, to stderr unless quiet. */
void cli_mesh_steps_note(int quiet, const cli_mesh_steps *s, const cli_mesh_steps_result *r,
                         const isosurf_mesh *mesh);

/* A note on stderr (unless quiet), also with --json, when decimation stopped
 * short of its target, saying why and what reaches further. */
void cli_mesh_steps_warn(int quiet, const cli_mesh_steps *s, const cli_mesh_steps_result *r);

/* The help text of these options (a literal, for main.c's command table). */
#define CLI_MESH_STEPS_HELP                                                                     \
    "mesh processing, in this order (each optional):\n"                                         \
    "  --weld TOL           merge vertices within TOL (world units, per coordinate; 0:\n"       \
    "                       equal positions), then drop degenerate and duplicate triangles\n"  \
    "  --min-component-triangles N\n"                                                          \
    "                       drop connected pieces with fewer than N triangles (specks)\n"      \
    "  --largest-component  keep only the piece with the most triangles\n"                     \
    "  --orient             make the winding consistent per piece; closed pieces outward\n"    \
    "  --smooth METHOD[:N]  taubin (lambda 0.5, mu -0.53; keeps the volume) or laplacian\n"    \
    "                       (shrinks), N iterations (default 10); boundary vertices stay\n"    \
    "  --smooth-bound D     no vertex moves farther than D (world units) from its start;\n"   \
    "                       DVOX (e.g. 0.5vox): D grid spacings (extract only)\n"             \
    "  --decimate RATIO     quadric-error edge collapse to RATIO (0..1] of the triangles;\n"  \
    "                       keeps the mesh manifold, its genus and its boundary\n"          \
    "  --decimate-error D   stop collapsing before the error passes D (world units)\n"      \
    "  --decimate-boundary  let boundary edges collapse too (the outline is kept\n"          \
    "                       approximately, the number of boundary loops exactly)\n"         \
    "  Normals present in the mesh are recomputed (area-weighted) after smoothing or\n"     \
    "  decimation.\n"

#endif /* ISOSURF_CLI_MESH_STEPS_H */
