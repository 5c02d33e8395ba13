/*
 * extract_labels.h - `isosurf extract LABELS --labels`: the label map mode of
 * extract (isosurf_extract_labels), its output files and its report.
 */
#ifndef ISOSURF_CLI_EXTRACT_LABELS_H
#define ISOSURF_CLI_EXTRACT_LABELS_H

#include <isosurf.h>

#include "world_opts.h"

#define CLI_LABELS_MAX_ONLY 4096

typedef struct cli_labels_args {
    const char *input, *out;
    isosurf_mesh_format format;
    unsigned write_flags; /* --ascii, --no-sync: ISOSURF_WRITE_* */
    int check, json, quiet, threads;
    int split;                          /* --split-labels: one file per label */
    int32_t background;                 /* --background N (default 0) */
    unsigned relax;                     /* --relax N: relaxation iterations */
    int32_t only[CLI_LABELS_MAX_ONLY];  /* --labels-only L1,L2,...: only_count of them */
    size_t only_count;
    const char *preview;                /* --preview PNG */
    isosurf_render_options render;
    cli_world_options world;            /* --space, --world-convention */
} cli_labels_args;

/* Parses --labels-only's list into a->only. Returns 0 or CLI_USAGE after
 * printing. */
int cli_labels_parse_only(cli_labels_args *a, const char *list);

/* Extracts, checks, writes and reports the label mesh of `volume` (already
 * loaded, in t_load seconds), in its world unless --space index. Returns
 * the exit code. */
int cli_extract_labels(const cli_labels_args *a, const isosurf_volume_data *volume,
                       double t_load);

#endif /* ISOSURF_CLI_EXTRACT_LABELS_H */
