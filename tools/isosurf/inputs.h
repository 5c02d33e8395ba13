/*
 * inputs.h - the INPUT argument of extract and info: a volume file (with the
 * raw layout options) or gen:NAME[:N], a synthetic field on an N^3 grid.
 */
#ifndef ISOSURF_CLI_INPUTS_H
#define ISOSURF_CLI_INPUTS_H

#include "args.h"
#include "isosurf.h"

#define CLI_GEN_DEFAULT_N 64
#define CLI_GEN_MIN_N 2
#define CLI_GEN_MAX_N 2048

/* Options that shape how INPUT is read; all-zero means none given. */
typedef struct cli_input_options {
    int have_dims;           /* --dims: the file is raw */
    size_t raw_dims[3];
    int have_type;           /* --type */
    isosurf_dtype raw_dtype;
    int have_endian;         /* --endian */
    int big_endian;
    int have_offset;         /* --offset */
    uint64_t offset;
    int have_spacing;        /* --spacing: overrides the file's */
    double spacing[3];
    int have_seed;           /* --seed: for gen:metaballs and gen:noise */
    uint64_t seed;
    int have_roi;            /* --roi X0:X1,Y0:Y1,Z0:Z1: samples [X0, X1) x ... */
    size_t roi[3][2];
    size_t step;             /* --step N: every Nth sample along each axis; 0: 1 */
    size_t max_bytes;        /* set by extract (--max-memory): a file whose samples
                                need more fails before reading; 0: no limit */
    int max_bytes_given;     /* max_bytes came from --max-memory (for the message) */
    int map;                 /* map raw samples from the file (ISOSURF_READ_MAP):
                                extract and info; bench copies, to time extraction
                                from memory */
    const char *dataset;     /* --dataset PATH: the HDF5 dataset (else FILE.h5:PATH) */
    size_t slab_layers;      /* --slab N: read the volume N layers at a time (0: only
                                when it needs more than half the memory limit) */
    int slab_ok;             /* set by extract: the input may be read slab by slab */
    int have_time;           /* --time T|all: a 4-D input's step */
    int time_all;            /* --time all (extract: every step; time is then 0) */
    size_t time;
} cli_input_options;

/* The input options above as an option table writing into `o`. */
cli_option_table cli_input_option_table(cli_input_options *o);

/* --seed S (an unsigned integer) into *seed: 0, or CLI_USAGE after printing;
 * `field` takes the same option. */
int cli_parse_seed(cli_args *a, const char *v, uint64_t *seed);

/* The input options' text for help screens. */
extern const char cli_input_help[];

/* An opened input. */
typedef struct cli_input {
    isosurf_volume_data data;
    int is_gen;
    isosurf_field_kind kind; /* when is_gen */
    size_t gen_n;
    uint64_t seed;           /* when is_gen */
    int spacing_overridden;  /* --spacing replaced the input's spacing */
    const char *format;      /* "generated", "raw", "nrrd", "nifti", "npy", or NULL */
    /* Non-NULL: the samples are read slab by slab from here (input_source.c);
     * data.view has the whole grid's geometry and data NULL. */
    isosurf_volume_source *source;
    size_t slab_layers;      /* the slab isosurf_extract_planes is given */
    int source_borrowed;     /* `source` is not this input's: close leaves it open */
} cli_input;

/* The format name from the extension ("nrrd", "nifti", "npy", "hdf5", ...),
 * or NULL when the reader must look. */
const char *cli_input_format_name(const char *path, const cli_input_options *o);

/* Opens INPUT as a volume source when extract may and should read it slab
 * by slab (input_source.c): with --slab, or when the samples of an HDF5 or
 * gzip input need more than half of o->max_bytes. *opened 0: read it
 * whole as usual. Returns 0, or CLI_FAIL after printing. */
int cli_input_open_source(const char *spec, const cli_input_options *o, cli_input *in,
                          int *opened);

/* --time all (input_source.c): opens INPUT once as a source of its time
 * steps (*src, which the caller closes); then cli_input_step makes `in` the
 * step `step` of it, read slab by slab as cli_input_open_source would (the
 * source borrowed), else whole into memory. Both return 0, or CLI_FAIL after
 * printing. */
int cli_input_open_steps(const char *spec, const cli_input_options *o,
                         isosurf_volume_source **src);
int cli_input_step(const char *spec, const cli_input_options *o, isosurf_volume_source *src,
                   size_t step, cli_input *in);

/* Parses NAME[:N] (a leading "gen:" is allowed). Returns 0, or CLI_USAGE
 * after printing a usage error (unknown name: the known names are listed;
 * N must be in [CLI_GEN_MIN_N, CLI_GEN_MAX_N]). */
int cli_parse_field_spec(const char *cmd, const char *spec, isosurf_field_kind *kind, size_t *n);

/* Checks the options against INPUT (raw options need a file and --dims
 * needs --type, a .raw file needs --dims, gen: syntax). Returns 0 or
 * CLI_USAGE after printing. Call before cli_input_open. */
int cli_input_check(const char *cmd, const char *spec, const cli_input_options *o);

/* Opens INPUT. Returns 0, or CLI_FAIL after printing the library's message. */
int cli_input_open(const char *spec, const cli_input_options *o, cli_input *in);

void cli_input_close(cli_input *in);

/* --time into read options (ISOSURF_READ_TIME and the step; step 0 for all). */
void cli_input_time(const cli_input_options *o, isosurf_read_options *ro);

/* Sets options->dc.field to the exact field (isosurf_field_eval) for gen:box
 * and gen:csg, the fields with sharp features, where dual contouring needs
 * exact Hermite data; nothing for other inputs, or when --spacing moved the
 * samples off the field. Returns 1 if set. `in` must outlive the call. */
int cli_input_exact_field(const cli_input *in, isosurf_extract_options *options);

/* The level of `in` when -l is absent: the generated field's own level
 * (*source "field"), else the Otsu level over the data (*source "otsu"),
 * for which `summary` is filled. Returns 0, or CLI_FAIL after printing that
 * no level can be suggested. (cmd_info.c, beside cli_summarize_volume) */
struct cli_volume_summary;
int cli_default_level(const char *input, const cli_input *in, struct cli_volume_summary *summary,
                      double *level, const char **source);

#endif /* ISOSURF_CLI_INPUTS_H */
