/* cmd_info.c - `isosurf info INPUT [--json]`: a volume's layout, statistics,
 * histogram and suggested levels; also the summary extract uses for its
 * default level. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "info_datasets.h"
#include "inputs.h"
#include "world_opts.h"

/* The histogram info prints: CLI_OTSU_BINS bins merged by this factor. */
#define INFO_BINS 64
#define INFO_MERGE (CLI_OTSU_BINS / INFO_BINS)
/* Rows of the human histogram. */
#define INFO_ROWS 16

static void suggest_levels(cli_volume_summary *s, int levels)
{
    const isosurf_volume_stats *st = &s->stats;
    if (st->count == 0) {
        snprintf(s->otsu_error.message, sizeof s->otsu_error.message, "no finite samples");
        return;
    }
    if (!(st->max > st->min)) { /* constant: every level is the value */
        s->have_otsu1 = s->have_otsu2 = 1;
        s->otsu1 = s->otsu2[0] = s->otsu2[1] = st->min;
        return;
    }
    s->have_otsu1 = isosurf_otsu_levels(s->counts, CLI_OTSU_BINS, s->histogram_min, s->histogram_max, 1, &s->otsu1,
                                        &s->otsu_error) == ISOSURF_OK;
    if (levels >= 2)
        s->have_otsu2 = isosurf_otsu_levels(s->counts, CLI_OTSU_BINS, s->histogram_min, s->histogram_max, 2, s->otsu2,
                                            &s->otsu_error) == ISOSURF_OK;
}

int cli_summarize_volume(const char *what, const isosurf_volume *v, int levels,
                         cli_volume_summary *s)
{
    memset(s, 0, sizeof *s);
    isosurf_error err = {0};
    if (isosurf_volume_stats_compute(v, &s->stats, &err) != ISOSURF_OK)
        return cli_fail_error(what, &err);
    s->histogram_min = s->stats.count ? s->stats.min : NAN;
    s->histogram_max = s->stats.count ? s->stats.max : NAN;
    if (s->stats.count > 0 && s->stats.max > s->stats.min) {
        if (isosurf_volume_histogram(v, s->histogram_min, s->histogram_max, CLI_OTSU_BINS, s->counts, &err) !=
            ISOSURF_OK)
            return cli_fail_error(what, &err);
    } else {
        s->counts[0] = s->stats.count;
    }
    if (levels > 0)
        suggest_levels(s, levels);
    return 0;
}

static void merged_counts(const cli_volume_summary *s, size_t bins, uint64_t *out)
{
    size_t merge = CLI_OTSU_BINS / bins;
    for (size_t b = 0; b < bins; b++) {
        out[b] = 0;
        for (size_t i = 0; i < merge; i++)
            out[b] += s->counts[b * merge + i];
    }
}

/*
 * CT data in Hounsfield units (air at -1000, water at 0, dense bone above
 * 1000) gets the usual surface thresholds: skin (the air/skin boundary),
 * soft tissue and bone. Recognised by its range: the smallest value at or
 * below -900 (air; scanners store -1024 or -2048 outside the field of view)
 * and the largest at or above 300, with no value below -3072 (the format's
 * floor) or above 31743 (12-bit scanners' ceiling plus offset).
 */
static const struct {
    const char *name;
    double level;
} ct_levels[] = {{"skin", -300}, {"soft_tissue", 40}, {"bone", 300}};

static int looks_like_hounsfield(const cli_volume_summary *s)
{
    return s->stats.count > 0 && s->stats.min <= -900 && s->stats.min >= -3072 &&
           s->stats.max >= 300 && s->stats.max <= 31743;
}

size_t cli_ct_levels(const cli_volume_summary *s, const char **names, double *levels)
{
    if (!looks_like_hounsfield(s))
        return 0;
    size_t n = sizeof ct_levels / sizeof ct_levels[0];
    for (size_t i = 0; i < n; i++) {
        names[i] = ct_levels[i].name;
        levels[i] = ct_levels[i].level;
    }
    return n;
}

static void json_levels(cli_json *j, const cli_volume_summary *s)
{
    cli_json_key(j, "suggested_levels");
    cli_json_begin_object(j);
    cli_json_key(j, "otsu1");
    cli_json_begin_array(j);
    if (s->have_otsu1)
        cli_json_double(j, s->otsu1);
    cli_json_end_array(j);
    cli_json_key(j, "otsu2");
    cli_json_begin_array(j);
    if (s->have_otsu2) {
        cli_json_double(j, s->otsu2[0]);
        cli_json_double(j, s->otsu2[1]);
    }
    cli_json_end_array(j);
    if (looks_like_hounsfield(s)) {
        cli_json_key(j, "ct");
        cli_json_begin_object(j);
        for (size_t i = 0; i < sizeof ct_levels / sizeof ct_levels[0]; i++)
            cli_json_kv_double(j, ct_levels[i].name, ct_levels[i].level);
        cli_json_end_object(j);
    }
    cli_json_end_object(j);
}

static void print_json(const char *spec, const cli_input *in, const cli_volume_summary *s,
                       const cli_dataset_list *datasets)
{
    const isosurf_volume *v = &in->data.view;
    uint64_t counts[INFO_BINS];
    merged_counts(s, INFO_BINS, counts);
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    cli_json_kv_string(&j, "input", spec);
    cli_json_kv_string(&j, "format", in->format);
    if (datasets->count)
        cli_datasets_json(&j, datasets);
    cli_json_kv_size3(&j, "dims", v->dims);
    cli_json_kv_string(&j, "dtype", isosurf_dtype_name(v->dtype));
    cli_json_kv_double3(&j, "spacing", v->spacing);
    cli_json_kv_double3(&j, "origin", v->origin);
    cli_world_json(&j, &in->data);
    cli_json_kv_double(&j, "value_scale", v->value_scale == 0 ? 1.0 : v->value_scale);
    cli_json_kv_double(&j, "value_offset", v->value_offset);
    cli_json_kv_uint(&j, "count", s->stats.count);
    cli_json_kv_uint(&j, "nan_count", s->stats.nan_count);
    cli_json_kv_uint(&j, "inf_count", s->stats.inf_count);
    cli_json_kv_double(&j, "min", s->stats.count ? s->stats.min : NAN);
    cli_json_kv_double(&j, "max", s->stats.count ? s->stats.max : NAN);
    cli_json_kv_double(&j, "mean", s->stats.count ? s->stats.mean : NAN);
    cli_json_key(&j, "histogram");
    cli_json_begin_object(&j);
    cli_json_kv_double(&j, "lo", s->histogram_min);
    cli_json_kv_double(&j, "hi", s->histogram_max);
    cli_json_kv_uint(&j, "bins", INFO_BINS);
    cli_json_key(&j, "counts");
    cli_json_begin_array(&j);
    for (size_t b = 0; b < INFO_BINS; b++)
        cli_json_uint(&j, counts[b]);
    cli_json_end_array(&j);
    cli_json_end_object(&j);
    json_levels(&j, s);
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

static void print_histogram(const cli_volume_summary *s)
{
    uint64_t counts[INFO_ROWS], peak = 0;
    merged_counts(s, INFO_ROWS, counts);
    for (size_t b = 0; b < INFO_ROWS; b++)
        peak = counts[b] > peak ? counts[b] : peak;
    double width = (s->histogram_max - s->histogram_min) / INFO_ROWS;
    printf("histogram (%d of the %d bins over [min, max] merged per row):\n", INFO_ROWS,
           INFO_BINS);
    for (size_t b = 0; b < INFO_ROWS; b++) {
        int bar = peak ? (int)((double)counts[b] * 40.0 / (double)peak + 0.5) : 0;
        if (bar == 0 && counts[b] > 0)
            bar = 1;
        printf("  %12.6g %12llu  %.*s\n", s->histogram_min + width * (double)b, (unsigned long long)counts[b],
               bar, "########################################");
    }
}

static void print_human(const char *spec, const cli_input *in, const cli_volume_summary *s)
{
    const isosurf_volume *v = &in->data.view;
    printf("%-14s %s", "input", spec);
    printf(in->format ? " (%s)\n" : "\n", in->format);
    printf("%-14s %zu x %zu x %zu\n", "dims", v->dims[0], v->dims[1], v->dims[2]);
    printf("%-14s %s\n", "dtype", isosurf_dtype_name(v->dtype));
    printf("%-14s %.9g %.9g %.9g\n", "spacing", v->spacing[0], v->spacing[1], v->spacing[2]);
    printf("%-14s %.9g %.9g %.9g\n", "origin", v->origin[0], v->origin[1], v->origin[2]);
    cli_world_print(stdout, &in->data);
    printf("%-14s scale %.9g, offset %.9g\n", "values", v->value_scale == 0 ? 1.0 : v->value_scale,
           v->value_offset);
    printf("%-14s %zu finite, %zu NaN, %zu infinite\n", "samples", s->stats.count,
           s->stats.nan_count, s->stats.inf_count);
    if (s->stats.count == 0) {
        printf("no finite samples: no statistics or levels\n");
        return;
    }
    printf("%-14s %.9g\n%-14s %.9g\n%-14s %.9g\n", "min", s->stats.min, "max", s->stats.max,
           "mean", s->stats.mean);
    if (s->have_otsu1)
        printf("%-14s %.9g\n", "otsu level", s->otsu1);
    if (s->have_otsu2)
        printf("%-14s %.9g, %.9g\n", "otsu 2 levels", s->otsu2[0], s->otsu2[1]);
    if (looks_like_hounsfield(s))
        printf("%-14s skin %g, soft tissue %g, bone %g (Hounsfield units)\n", "CT levels",
               ct_levels[0].level, ct_levels[1].level, ct_levels[2].level);
    if (s->stats.max > s->stats.min)
        print_histogram(s);
}

typedef struct info_args {
    const char *input;
    int json;
    cli_input_options in;
} info_args;

static const cli_option info_options[] = {
    CLI_OPT_SET("--json", NULL, info_args, json),
};

static int parse_args(info_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "info", argc, argv);
    memset(c, 0, sizeof *c);
    cli_option_table tables[] = {CLI_OPTION_TABLE(info_options, c),
                                 cli_input_option_table(&c->in)};
    int rc = cli_parse_command(&a, "INPUT", &c->input, tables, sizeof tables / sizeof tables[0]);
    if (rc >= 0)
        return rc;
    if (!c->input)
        return cli_usage_error("info", "missing INPUT");
    return cli_input_check("info", c->input, &c->in) ? CLI_USAGE : -1;
}

/* An HDF5 file or NetCDF/Zarr store with no one volume to describe: its
 * datasets or variables alone. */
static int info_datasets_only(const char *spec, int json, cli_dataset_list *datasets)
{
    if (json) {
        cli_json j;
        cli_json_init(&j, stdout);
        cli_json_begin_object(&j);
        cli_json_kv_string(&j, "input", spec);
        cli_json_kv_string(&j, "format", datasets->format);
        cli_datasets_json(&j, datasets);
        cli_json_end_object(&j);
        cli_json_finish(&j);
    } else {
        printf("%-14s %s (%s)\n", "input", spec, datasets->format);
        cli_datasets_print(datasets);
    }
    cli_datasets_free(datasets);
    return 0;
}

int cli_cmd_info(int argc, char **argv)
{
    info_args c;
    int rc = parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    if (isosurf_unstructured_sniff(c.input))
        return cli_finish_stdout(cli_info_unstructured(c.input, c.json));
    cli_dataset_list datasets;
    if ((rc = cli_datasets_load(c.input, &c.in, &datasets)) != 0)
        return rc;
    if (datasets.only_list)
        return cli_finish_stdout(info_datasets_only(c.input, c.json, &datasets));
    cli_input in;
    c.in.map = 1;
    if ((rc = cli_input_open(c.input, &c.in, &in)) != 0) {
        cli_datasets_free(&datasets);
        return rc;
    }
    cli_volume_summary s;
    rc = cli_summarize_volume(c.input, &in.data.view, 2, &s);
    if (rc == 0) {
        if (c.json)
            print_json(c.input, &in, &s, &datasets);
        else {
            print_human(c.input, &in, &s);
            if (datasets.count)
                cli_datasets_print(&datasets);
        }
    }
    cli_datasets_free(&datasets);
    cli_input_close(&in);
    return cli_finish_stdout(rc);
}

int cli_default_level(const char *input, const cli_input *in, cli_volume_summary *summary,
                      double *level, const char **source)
{
    if (in->is_gen) {
        const isosurf_field_info *info = isosurf_field_get_info(in->kind);
        *level = info ? info->level : 0.0;
        *source = "field";
        return 0;
    }
    /* A level stored with the samples (isosurf field writes it into NRRD). */
    if (isosurf_read_volume_level(input, level)) {
        *source = "file";
        return 0;
    }
    int rc = cli_summarize_volume(input, &in->data.view, 1, summary);
    if (rc)
        return rc;
    *source = "otsu";
    if (!summary->have_otsu1)
        return cli_fail("%s: cannot suggest a level (%s); give one with -l", input,
                        summary->otsu_error.message);
    *level = summary->otsu1;
    return 0;
}
