/* info_datasets.c - see info_datasets.h. */
#include "info_datasets.h"

#include "cli.h"

#include <stdio.h>
#include <string.h>

int cli_datasets_load(const char *spec, const cli_input_options *o, cli_dataset_list *l)
{
    memset(l, 0, sizeof *l);
    const char *fmt = cli_input_format_name(spec, o);
    if (fmt && (strcmp(fmt, "netcdf") == 0 || strcmp(fmt, "zarr") == 0))
        return cli_variables_load(spec, o, l);
    if (!fmt || strcmp(fmt, "hdf5") != 0)
        return 0;
    l->format = "hdf5";
    isosurf_error err = {0};
    if (isosurf_list_datasets(spec, &l->items, &l->count, &err) != ISOSURF_OK)
        return cli_fail_error(spec, &err);
    for (size_t i = 0; i < l->count; i++)
        l->readable += l->items[i].readable != 0;
    l->named = o->dataset != NULL || strstr(spec, ".h5:") || strstr(spec, ".hdf5:");
    l->only_list = l->count && !l->named && l->readable != 1;
    return 0;
}

static void dims_text(const size_t *d, int rank, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; i < rank && i < 8; i++) {
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%zu", i ? " x " : "", d[i]);
    }
    if (rank == 0)
        snprintf(buf, size, "scalar");
}

void cli_datasets_print(const cli_dataset_list *l)
{
    if (l->vars) {
        cli_variables_print(l);
        return;
    }
    printf("%-14s %zu (%zu readable as volumes)\n", "datasets", l->count, l->readable);
    for (size_t i = 0; i < l->count; i++) {
        const isosurf_dataset_info *d = &l->items[i];
        char dims[160], chunk[160];
        dims_text(d->dims, d->rank, dims, sizeof dims);
        snprintf(chunk, sizeof chunk, "chunks ");
        if (d->chunk[0])
            dims_text(d->chunk, d->rank, chunk + 7, sizeof chunk - 7);
        else
            snprintf(chunk, sizeof chunk, "contiguous");
        printf("  %s  %s %s, %s%s%s%s\n", d->path, dims, d->dtype, chunk,
               d->compression[0] ? ", " : "", d->compression, d->readable ? "" : " (not a volume)");
    }
}

void cli_datasets_json(cli_json *j, const cli_dataset_list *l)
{
    if (l->vars) {
        cli_variables_json(j, l);
        return;
    }
    cli_json_key(j, "datasets");
    cli_json_begin_array(j);
    for (size_t i = 0; i < l->count; i++) {
        const isosurf_dataset_info *d = &l->items[i];
        int rank = d->rank < 8 ? d->rank : 8;
        cli_json_begin_object(j);
        cli_json_kv_string(j, "path", d->path);
        cli_json_key(j, "shape");
        cli_json_begin_array(j);
        for (int a = 0; a < rank; a++)
            cli_json_uint(j, d->dims[a]);
        cli_json_end_array(j);
        cli_json_kv_string(j, "dtype", d->dtype);
        cli_json_key(j, "chunks");
        if (d->chunk[0]) {
            cli_json_begin_array(j);
            for (int a = 0; a < rank; a++)
                cli_json_uint(j, d->chunk[a]);
            cli_json_end_array(j);
        } else
            cli_json_null(j);
        cli_json_kv_string(j, "compression", d->compression);
        cli_json_kv_bool(j, "volume", d->readable);
        if (d->element_size[0] > 0) {
            double s[3] = {d->element_size[0], d->element_size[1], d->element_size[2]};
            cli_json_kv_double3(j, "element_size_um", s);
        }
        cli_json_end_object(j);
    }
    cli_json_end_array(j);
}

void cli_datasets_free(cli_dataset_list *l)
{
    isosurf_dataset_list_free(l->items);
    isosurf_variable_list_free(l->vars);
    memset(l, 0, sizeof *l);
}
