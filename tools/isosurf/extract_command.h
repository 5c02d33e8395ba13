/*
 * extract_command.h - what the three files of `isosurf extract` share:
 * extract_options.c parses and checks the command line into extract_args,
 * cmd_extract.c runs it (extract_run) and extract_report.c prints the
 * human line or the JSON report.
 */
#ifndef ISOSURF_CLI_EXTRACT_COMMAND_H
#define ISOSURF_CLI_EXTRACT_COMMAND_H

#include "cli.h"
#include "extract_labels.h"
#include "inputs.h"
#include "mesh_steps.h"
#include "world_opts.h"

#define EXTRACT_MAX_RELAX 1000000
#define EXTRACT_MAX_LEVELS 64
#define EXTRACT_PATH_MAX 4096

/* The command line, parsed and checked. */
typedef struct extract_args {
    const char *input, *out;
    int have_level;
    double level;                      /* levels[0] */
    double levels[EXTRACT_MAX_LEVELS]; /* -l L1,L2,...: one output per level */
    int level_count;
    isosurf_method method;
    int threads;
    unsigned relax;      /* --relax: surface nets relaxation iterations */
    double dc_threshold; /* --dc-threshold (0: the library's default) */
    int dc_clamp;        /* --dc-clamp */
    double adaptive;     /* --adaptive TOL (dc; 0: the uniform grid) */
    isosurf_interp interp; /* --interp linear|cubic */
    unsigned flags;      /* ISOSURF_EXTRACT_* */
    size_t max_memory;   /* --max-memory, else MemAvailable; 0: unknown, no limit */
    int max_memory_given;
    unsigned write_flags; /* --ascii, --no-sync: ISOSURF_WRITE_* */
    int check, json, quiet;
    isosurf_mesh_format format;
    cli_input_options in;
    cli_mesh_steps steps;          /* --smooth, --min-component-triangles, ... */
    const char *preview;           /* --preview PNG */
    const char *view_html;         /* --view-html PAGE (view_page.h) */
    isosurf_render_options render; /* --size, --view, --color for the preview */
    cli_world_options world;       /* --space, --world-convention */
    int labels;                    /* --labels (or --labels-only, --split-labels): a label map */
    cli_labels_args label_args;    /* --labels-only, --split-labels, --background */
    int cell_to_point;             /* --cell-to-point: a cell array averaged to the points */
    const char *attributes;        /* --attribute NAME[,NAME...]: point arrays onto the mesh */
    const char *attribute_volume;  /* --attribute-volume FILE[:NAME]: a volume onto the mesh */
    double presmooth;              /* --presmooth SIGMA (voxels; 0: none) */
    int fill_holes;                /* --fill-holes */
} extract_args;

/* One run of the command: the input, and the current level's mesh. */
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
    /* Seconds: since the start for t_total, else the step's own. */
    double t_start, t_load, t_extract, t_check, t_write, t_total;
    const char *out; /* this level's output file */
    char out_buf[EXTRACT_PATH_MAX];
    isosurf_extractor *extractor; /* several levels: built (indexed) once, shared */
    double t_index;
    size_t cap_triangles; /* --cap: the mesh's last ones (before processing) */
    double t_presmooth, t_fill; /* --presmooth, --fill-holes (extract_preprocess.c) */
    size_t filled_samples;      /* --fill-holes: samples set inside */
} extract_run;

/* --presmooth: the loaded samples replaced by their Gaussian blur. 0, or
 * CLI_FAIL after a message. (extract_preprocess.c) */
int extract_presmooth(const extract_args *c, extract_run *r);
/* --fill-holes at r->level: cavities filled. 0, or CLI_FAIL after a message. */
int extract_fill_holes(const extract_args *c, extract_run *r);

/* What the JSON report keeps of each level when there are several. */
typedef struct level_result {
    double level;
    char out[EXTRACT_PATH_MAX];
    size_t vertices, triangles, cap_triangles;
    isosurf_mesh_report report;
    cli_mesh_steps_result steps;
    double t_extract, t_check, t_write;
} level_result;

/* Parses and checks argv into *c. Returns -1 to go on, else the exit code
 * (after printing, or 0 after --help). (extract_options.c) */
int extract_parse_args(extract_args *c, int argc, char **argv);

/* OUT with "-LEVEL" before its extension: bone.ply at 80 is bone-80.ply,
 * at -300 bone-m300.ply (a minus sign becomes 'm').
 * 1, or 0 when it does not fit in `size`. (extract_options.c) */
int extract_level_path(const char *out, double level, char *buf, size_t size);

/* The report of one level (human line on stderr, or the JSON object), and
 * of several levels in one JSON object. (extract_report.c) */
void extract_print_human(const extract_args *c, const extract_run *r);
/* The end of one level's JSON object: "seconds", then "check" and
 * "process" where they ran. (extract_report.c) */
struct cli_json;
void extract_json_tail(struct cli_json *j, const extract_args *c, const extract_run *r);
void extract_print_json(const extract_args *c, const extract_run *r);
void extract_print_json_levels(const extract_args *c, const extract_run *r,
                               const level_result *levels, int count);

/* An unstructured grid (.vtu, legacy VTK UNSTRUCTURED_GRID, .msh): read,
 * extract, process, check, write and report it; the exit code.
 * (extract_unstructured.c) */
int extract_run_unstructured(const extract_args *c, extract_run *r);

#endif /* ISOSURF_CLI_EXTRACT_COMMAND_H */
