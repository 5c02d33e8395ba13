/*
 * render_opts.h - the options `render` and `extract --preview` share:
 * --size WxH, --view, --color, parsed into isosurf_render_options.
 */
#ifndef ISOSURF_CLI_RENDER_OPTS_H
#define ISOSURF_CLI_RENDER_OPTS_H

#include "args.h"

#include <isosurf.h>

/* --size, --view and --color as an option table writing into `o`. */
cli_option_table cli_render_option_table(isosurf_render_options *o);

/* Renders `mesh` and writes the PNG; 0 or CLI_FAIL after printing. */
int cli_render_png(const isosurf_mesh *mesh, const isosurf_render_options *o, const char *png);

extern const char cli_render_help[];

/* The command line of `render` and `view`: MESH -o OUT, -q, and the render
 * options. */
typedef struct cli_picture_args {
    const char *mesh, *out;
    int quiet;
    isosurf_render_options render;
} cli_picture_args;

/* Parses argv of `cmd` into *c; `own` (NULL: none) is looked up before the
 * shared options. `out_name` names OUT in "missing -o OUT_NAME". Returns
 * -1 to go on, else the exit code (after printing, or 0 after --help). */
int cli_parse_picture_args(const char *cmd, int argc, char **argv, const char *out_name,
                           const cli_option_table *own, cli_picture_args *c);

#endif /* ISOSURF_CLI_RENDER_OPTS_H */
