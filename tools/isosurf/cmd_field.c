/* cmd_field.c - `isosurf field NAME[:N] -o OUT [--seed S]`: writes a
 * synthetic field as a volume file, the format taken from OUT's extension. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "inputs.h"
#include "progress.h"

typedef struct field_args {
    const char *spec;
    const char *out;
    uint64_t seed;
    int gzip;
    int quiet;
} field_args;

/* 1 if the volume writers know OUT's extension. */
static int known_volume_extension(const char *path)
{
    static const char *const exts[] = {".nrrd", ".nii", ".nii.gz", ".npy", ".mha", ".raw"};
    for (size_t i = 0; i < sizeof exts / sizeof exts[0]; i++)
        if (cli_ends_with(path, exts[i]))
            return 1;
    return 0;
}

static int parse_seed(void *target, cli_args *a, const char *v)
{
    field_args *c = target;
    return cli_parse_seed(a, v, &c->seed);
}

static const cli_option field_options[] = {
    CLI_OPT_OUTPUT(field_args),
    CLI_OPT_VALUE("--seed", NULL, parse_seed),
    CLI_OPT_SET("--gzip", NULL, field_args, gzip),
    CLI_OPT_QUIET(field_args),
};

static int parse_args(field_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "field", argc, argv);
    memset(c, 0, sizeof *c);
    cli_option_table table = CLI_OPTION_TABLE(field_options, c);
    int rc = cli_parse_command(&a, "NAME[:N]", &c->spec, &table, 1);
    if (rc >= 0)
        return rc;
    if (!c->spec)
        return cli_usage_error("field", "missing NAME[:N]");
    if (!c->out)
        return cli_usage_error("field", "missing -o OUT");
    if (!known_volume_extension(c->out))
        return cli_usage_error("field", "cannot tell the format of '%s' from its extension "
                               "(.nrrd .nii .nii.gz .npy .mha .raw)", c->out);
    if (c->gzip && !cli_ends_with(c->out, ".nrrd"))
        return cli_usage_error("field", "--gzip is for .nrrd output (use .nii.gz for NIfTI)");
    return -1;
}

int cli_cmd_field(int argc, char **argv)
{
    field_args c;
    int rc = parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    isosurf_field_kind kind;
    size_t n;
    if ((rc = cli_parse_field_spec("field", c.spec, &kind, &n)) != 0)
        return rc;
    isosurf_volume_data data;
    memset(&data, 0, sizeof data);
    isosurf_error err = {0};
    cli_progress progress;
    cli_progress_stage(&progress, "generating", !c.quiet);
    isosurf_status st = isosurf_field_generate(kind, n, c.seed, &data, NULL, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(c.spec, &err);
    unsigned flags = c.gzip ? ISOSURF_WRITE_GZIP : 0;
    cli_progress_stage(&progress, "writing", !c.quiet);
    /* The field's natural level goes with it (NRRD), for extract's default. */
    const isosurf_field_info *info = isosurf_field_get_info(kind);
    st = info ? isosurf_write_volume_level(c.out, &data.view, ISOSURF_VOLUME_FORMAT_AUTO, flags,
                                           info->level, &err)
              : isosurf_write_volume(c.out, &data.view, ISOSURF_VOLUME_FORMAT_AUTO, flags, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        rc = cli_fail_error(c.out, &err);
    else
        rc = CLI_OK;
    if (rc == CLI_OK)
        cli_note(c.quiet, "wrote %s (%zu^3 %s samples)", c.out, n,
                 isosurf_dtype_name(data.view.dtype));
    isosurf_volume_data_free(&data);
    return rc;
}
