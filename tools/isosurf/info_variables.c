/* info_variables.c - `isosurf info`'s listing of a NetCDF file's or Zarr
 * store's variables (info_datasets.h). */
#include "info_datasets.h"

#include "cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_variables_load(const char *spec, const cli_input_options *o, cli_dataset_list *l)
{
    isosurf_error err = {0};
    if (isosurf_list_variables(spec, &l->vars, &l->count, &err) != ISOSURF_OK)
        return cli_fail_error(spec, &err);
    l->format = cli_input_format_name(spec, o);
    const isosurf_variable_info *chosen = NULL;
    const char *colon = strrchr(spec, ':');
    const char *named = o->dataset ? o->dataset
                        : colon && (strstr(spec, ".nc:") || strstr(spec, ".zarr:")) ? colon + 1
                                                                                      : NULL;
    for (size_t i = 0; i < l->count; i++) {
        const isosurf_variable_info *v = &l->vars[i];
        if (v->readable)
            l->readable++;
        if (named ? strcmp(v->name, named) == 0 : v->readable && !chosen)
            chosen = v;
    }
    l->named = named != NULL;
    /* the reader's own errors (no such variable, several) come from describing */
    l->only_list = (!named && l->readable != 1) ||
                   (chosen && chosen->readable == 2 && !o->have_time);
    return 0;
}

static void shape_text(const isosurf_variable_info *v, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int a = 0; a < v->rank && a < 8; a++) {
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%s=%zu", a ? " x " : "", v->dim_names[a], v->dims[a]);
    }
    if (v->rank == 0)
        snprintf(buf, size, "scalar");
}

void cli_variables_print(const cli_dataset_list *l)
{
    printf("%-14s %zu (%zu readable as volumes or time series)\n", "variables", l->count,
           l->readable);
    for (size_t i = 0; i < l->count; i++) {
        const isosurf_variable_info *v = &l->vars[i];
        char shape[600], chunk[200] = "contiguous";
        shape_text(v, shape, sizeof shape);
        if (v->chunk[0]) {
            snprintf(chunk, sizeof chunk, "chunks ");
            for (int a = 0; a < v->rank && a < 8; a++) {
                size_t used = strlen(chunk);
                snprintf(chunk + used, sizeof chunk - used, "%s%zu", a ? " x " : "", v->chunk[a]);
            }
        }
        char kind[64] = "";
        if (v->readable == 2)
            snprintf(kind, sizeof kind, ", time series of %zu steps", v->time_steps);
        else if (v->coordinate)
            snprintf(kind, sizeof kind, ", coordinate");
        printf("  %s  %s %s, %s%s%s%s\n", v->name, shape, v->dtype, chunk,
               v->compression[0] ? ", " : "", v->compression, kind);
        for (int k = 0; k < v->attribute_count; k++)
            printf(v->attribute_numeric[k] ? "      %s = %s\n" : "      %s = \"%s\"\n",
                   v->attribute_names[k], v->attribute_values[k]);
    }
}

/* A numeric attribute's text ("1, 2.5") as a JSON array of numbers. */
static void json_numbers(cli_json *j, const char *text)
{
    cli_json_begin_array(j);
    for (const char *p = text; *p;) {
        char *end;
        double d = strtod(p, &end);
        if (end == p)
            break;
        cli_json_double(j, d);
        p = end;
        while (*p == ',' || *p == ' ')
            p++;
    }
    cli_json_end_array(j);
}

static void json_list(cli_json *j, const size_t *v, int rank)
{
    cli_json_begin_array(j);
    for (int a = 0; a < rank && a < 8; a++)
        cli_json_uint(j, v[a]);
    cli_json_end_array(j);
}

void cli_variables_json(cli_json *j, const cli_dataset_list *l)
{
    cli_json_key(j, "variables");
    cli_json_begin_array(j);
    for (size_t i = 0; i < l->count; i++) {
        const isosurf_variable_info *v = &l->vars[i];
        cli_json_begin_object(j);
        cli_json_kv_string(j, "name", v->name);
        cli_json_key(j, "shape");
        json_list(j, v->dims, v->rank);
        cli_json_key(j, "dims");
        cli_json_begin_array(j);
        for (int a = 0; a < v->rank && a < 8; a++)
            cli_json_string(j, v->dim_names[a]);
        cli_json_end_array(j);
        cli_json_kv_string(j, "dtype", v->dtype);
        cli_json_key(j, "chunks");
        if (v->chunk[0])
            json_list(j, v->chunk, v->rank);
        else
            cli_json_null(j);
        cli_json_kv_string(j, "compression", v->compression);
        cli_json_kv_bool(j, "volume", v->readable == 1);
        cli_json_kv_uint(j, "time_steps", v->time_steps);
        cli_json_kv_bool(j, "coordinate", v->coordinate);
        cli_json_key(j, "attributes");
        cli_json_begin_object(j);
        for (int k = 0; k < v->attribute_count; k++) {
            cli_json_key(j, v->attribute_names[k]);
            if (v->attribute_numeric[k])
                json_numbers(j, v->attribute_values[k]);
            else
                cli_json_string(j, v->attribute_values[k]);
        }
        cli_json_end_object(j);
        cli_json_end_object(j);
    }
    cli_json_end_array(j);
}
