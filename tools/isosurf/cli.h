/*
 * cli.h - what the command files of the isosurf tool share: the commands,
 * help, library error reporting, and the volume and mesh summaries used by
 * more than one command.
 */
#ifndef ISOSURF_CLI_H
#define ISOSURF_CLI_H

#include <stdio.h>

#include "args.h"
#include "isosurf.h"
#include "json.h"

/* Each command gets argv with argv[0] = its name; returns the exit code. */
int cli_cmd_extract(int argc, char **argv);
int cli_cmd_info(int argc, char **argv);
int cli_cmd_check(int argc, char **argv);
int cli_cmd_field(int argc, char **argv);
int cli_cmd_bench(int argc, char **argv);
int cli_cmd_process(int argc, char **argv);
int cli_cmd_render(int argc, char **argv);
int cli_cmd_view(int argc, char **argv);

/* Prints the help of `cmd` (NULL: the overview) to `fp`. Returns 0, or
 * CLI_USAGE after a message if the command is unknown. (main.c) */
int cli_help(const char *cmd, FILE *fp);

/* The argument loop the commands share: one positional argument (`what`
 * names it in the message when there are two, e.g. "INPUT"), --help / -h,
 * and every other option looked up in `tables` (args.h); one that none of
 * them has is an "unknown option". Returns -1 when the loop went through
 * (*positional may still be NULL), else the exit code (0 after --help).
 * (main.c) */
int cli_parse_command(cli_args *a, const char *what, const char **positional,
                      const cli_option_table *tables, size_t count);

/* The mesh format of an output file from its extension: 0, or CLI_USAGE
 * after printing that `cmd` cannot tell it. (main.c) */
int cli_mesh_output_format(const char *cmd, const char *path, isosurf_mesh_format *format);

/* "isosurf: <message>" for a failed library call; `what` (the file or
 * input) is prefixed when the message does not already name it. Returns
 * CLI_FAIL. (main.c) */
int cli_fail_error(const char *what, const isosurf_error *err);

/* Checks stdout for write errors at the end of a command. (main.c) */
int cli_finish_stdout(int rc);

/* The bins of the histogram the Otsu levels come from. */
#define CLI_OTSU_BINS 256

/* Statistics and suggested levels of a volume (cmd_info.c). */
typedef struct cli_volume_summary {
    isosurf_volume_stats stats;
    double histogram_min, histogram_max; /* the histogram's range: the data's [min, max] */
    uint64_t counts[CLI_OTSU_BINS];  /* histogram over [lo, hi] */
    int have_otsu1, have_otsu2;      /* 0 when there are no finite samples */
    double otsu1, otsu2[2];
    isosurf_error otsu_error;        /* why a level is missing */
} cli_volume_summary;

/* Computes stats, the histogram and, when `levels` is 1 or 2, that many
 * Otsu levels (2 also computes the single level). Returns 0 or CLI_FAIL
 * after printing; a level that cannot be suggested (no finite samples, or
 * the Otsu call failed) is not a failure: its have_ flag stays 0. */
int cli_summarize_volume(const char *what, const isosurf_volume *v, int levels,
                         cli_volume_summary *s);

/* The CT levels (skin, soft tissue, bone, in Hounsfield units) that `info`
 * suggests where the summary looks like CT: their count (0 or 3), names and
 * levels (arrays of 3). (cmd_info.c) */
size_t cli_ct_levels(const cli_volume_summary *s, const char **names, double *levels);

/* The mesh check report as one JSON object (the value of "check" in
 * extract --json and the whole output of check --json). (check_report.c) */
void cli_json_report(cli_json *j, const isosurf_mesh_report *r);
/* The report's keys inside an object the caller opened (check_report.c). */
void cli_json_report_fields(cli_json *j, const isosurf_mesh_report *r);
/* One human line summarising a report. (check_report.c) */
void cli_print_report_line(FILE *fp, const isosurf_mesh_report *r);

/* `isosurf info` of an unstructured grid: counts, cell types, bounds and
 * its arrays; the exit code. (info_unstructured.c) */
int cli_info_unstructured(const char *path, int json);

#endif /* ISOSURF_CLI_H */
