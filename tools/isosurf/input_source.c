/* input_source.c - INPUT read slab by slab (cli_input_open_source, inputs.h). */
#include "inputs.h"

#include "cli.h"

#include <string.h>

/* Inputs whose samples cannot be mapped from the file: reading them whole
 * takes their size in memory. */
static int needs_memory(const char *path, const cli_input *in)
{
    return (in->format && (strcmp(in->format, "hdf5") == 0 || strcmp(in->format, "netcdf") == 0 ||
                           strcmp(in->format, "zarr") == 0)) ||
           cli_ends_with(path, ".gz");
}

int cli_input_open_source(const char *spec, const cli_input_options *o, cli_input *in,
                          int *opened)
{
    *opened = 0;
    isosurf_read_options ro;
    memset(&ro, 0, sizeof ro);
    if (o->have_dims) {
        ro.format = ISOSURF_VOLUME_FORMAT_RAW;
        memcpy(ro.raw_dims, o->raw_dims, sizeof ro.raw_dims);
        ro.raw_dtype = o->raw_dtype;
        ro.raw_big_endian = o->big_endian;
        ro.raw_offset = o->offset;
    }
    ro.dataset = o->dataset;
    cli_input probe = {0};
    const char *fmt = cli_input_format_name(spec, o);
    probe.format = fmt;
    if (!o->slab_layers && !needs_memory(spec, &probe))
        return 0;
    if (o->slab_layers && (o->have_roi || o->step > 1))
        return cli_fail("%s: --slab does not combine with --roi or --step", spec);
    isosurf_error err = {0};
    isosurf_volume_source *src = NULL;
    isosurf_status st = isosurf_volume_source_open(spec, &ro, &src, &err);
    if (st != ISOSURF_OK) {
        if (o->slab_layers)
            return cli_fail_error(spec, &err);
        return 0; /* read whole, which reports the problem as it always has */
    }
    const isosurf_volume *g = &isosurf_volume_source_geometry(src)->view;
    size_t plane = g->dims[0] * g->dims[1] * isosurf_dtype_size(g->dtype);
    double bytes = (double)plane * (double)g->dims[2];
    /* by itself only for volumes of some size: a small one and a tiny limit
     * fail as they always have */
    if (!o->slab_layers &&
        !(o->max_bytes && bytes > 0.5 * (double)o->max_bytes && bytes >= (double)(64u << 20))) {
        isosurf_volume_source_close(src);
        return 0;
    }
    if (o->have_roi || o->step > 1) {
        isosurf_volume_source_close(src);
        return 0; /* a view of the whole, as before */
    }
    /* a slab's planes in a quarter of the limit, 8..256 layers */
    size_t slab = o->slab_layers;
    if (!slab) {
        slab = o->max_bytes / 4 / (plane ? plane : 1);
        slab = slab < 8 ? 8 : slab > 256 ? 256 : slab;
    }
    in->source = src;
    in->slab_layers = slab;
    in->data = *isosurf_volume_source_geometry(src);
    /* what the window of planes holds, for extract's memory limit (no
     * samples are owned: cli_input_close closes the source instead) */
    size_t align = isosurf_volume_source_reader(src).align;
    in->data.data_size = (slab + (align <= 4 * slab ? align : 0) + 8) * plane;
    in->format = fmt;
    *opened = 1;
    return 0;
}
