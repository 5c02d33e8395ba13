/* input_source.c - INPUT read slab by slab (cli_input_open_source), and the
 * time steps of --time all (cli_input_open_steps, cli_input_step; inputs.h). */
#include "inputs.h"

#include "cli.h"
#include "memory_limit.h"

#include <string.h>

/* Inputs whose samples cannot be mapped from the file: reading them whole
 * takes their size in memory. */
static int needs_memory(const char *path, const cli_input *in)
{
    return (in->format && (strcmp(in->format, "hdf5") == 0 || strcmp(in->format, "netcdf") == 0 ||
                           strcmp(in->format, "zarr") == 0 || strcmp(in->format, "segy") == 0)) ||
           cli_ends_with(path, ".gz");
}

/* The read options of INPUT for a source (--dims, --var/--dataset, --time). */
static void source_options(const cli_input_options *o, isosurf_read_options *ro)
{
    memset(ro, 0, sizeof *ro);
    if (o->have_dims) {
        ro->format = ISOSURF_VOLUME_FORMAT_RAW;
        memcpy(ro->raw_dims, o->raw_dims, sizeof ro->raw_dims);
        ro->raw_dtype = o->raw_dtype;
        ro->raw_big_endian = o->big_endian;
        ro->raw_offset = o->offset;
    }
    ro->dataset = o->dataset;
    cli_input_time(o, ro);
}

/* Bytes of one plane and of the whole grid of a source. */
static size_t plane_bytes(const isosurf_volume_source *src, double *bytes)
{
    const isosurf_volume *g = &isosurf_volume_source_geometry(src)->view;
    size_t plane = g->dims[0] * g->dims[1] * isosurf_dtype_size(g->dtype);
    *bytes = (double)plane * (double)g->dims[2];
    return plane;
}

/* 1 when `src` should be read slab by slab: --slab, or by itself for volumes
 * of some size (a small one and a tiny limit fail as they always have). */
static int wants_slabs(const cli_input_options *o, const isosurf_volume_source *src)
{
    double bytes;
    plane_bytes(src, &bytes);
    if (o->have_roi || o->step > 1)
        return 0; /* a view of the whole, as before */
    return o->slab_layers ||
           (o->max_bytes && bytes > 0.5 * (double)o->max_bytes && bytes >= (double)(64u << 20));
}

/* in->source = src, read slab by slab. */
static void use_slabs(const cli_input_options *o, isosurf_volume_source *src, const char *fmt,
                      cli_input *in)
{
    double bytes;
    size_t plane = plane_bytes(src, &bytes);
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
}

int cli_input_open_source(const char *spec, const cli_input_options *o, cli_input *in,
                          int *opened)
{
    *opened = 0;
    isosurf_read_options ro;
    source_options(o, &ro);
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
    if (!wants_slabs(o, src)) {
        isosurf_volume_source_close(src);
        return 0;
    }
    use_slabs(o, src, fmt, in);
    *opened = 1;
    return 0;
}

int cli_input_open_steps(const char *spec, const cli_input_options *o,
                         isosurf_volume_source **src)
{
    isosurf_read_options ro;
    source_options(o, &ro);
    ro.flags |= ISOSURF_READ_TIME;
    ro.time = 0;
    isosurf_error err = {0};
    if (isosurf_volume_source_open(spec, &ro, src, &err) != ISOSURF_OK)
        return cli_fail_error(spec, &err);
    return 0;
}

int cli_input_step(const char *spec, const cli_input_options *o, isosurf_volume_source *src,
                   size_t step, cli_input *in)
{
    memset(in, 0, sizeof *in);
    isosurf_error err = {0};
    if (isosurf_volume_source_set_time(src, step, &err) != ISOSURF_OK)
        return cli_fail_error(spec, &err);
    const char *fmt = cli_input_format_name(spec, o);
    if (o->have_roi || o->step > 1)
        return cli_fail("%s: --time all does not combine with --roi or --step", spec);
    if (wants_slabs(o, src)) {
        use_slabs(o, src, fmt, in);
    } else {
        double bytes;
        plane_bytes(src, &bytes);
        if (o->max_bytes && bytes > (double)o->max_bytes) {
            char need[32], limit[32];
            cli_fail("%s: time step %zu: the samples need %s, more than the memory limit of %s",
                     spec, step, isosurf_format_bytes((size_t)bytes, need),
                     isosurf_format_bytes(o->max_bytes, limit));
            cli_memory_hint(o->max_bytes, o->max_bytes_given, 0);
            return CLI_FAIL;
        }
        const isosurf_volume_data *g = isosurf_volume_source_geometry(src);
        isosurf_volume_data buf;
        if (isosurf_volume_data_alloc(&buf, g->view.dtype, g->view.dims[0], g->view.dims[1],
                                      g->view.dims[2], NULL, &err) != ISOSURF_OK)
            return cli_fail_error(spec, &err);
        isosurf_plane_reader r = isosurf_volume_source_reader(src);
        if (r.read(r.user, 0, g->view.dims[2], buf.data, &err) != ISOSURF_OK) {
            isosurf_volume_data_free(&buf);
            return cli_fail_error(spec, &err);
        }
        in->data = *g;
        in->data.data = buf.data;
        in->data.data_size = buf.data_size;
        in->data.allocator = buf.allocator;
        in->data.view.data = buf.data;
        in->format = fmt;
    }
    in->source_borrowed = in->source != NULL;
    if (o->have_spacing) {
        memcpy(in->data.view.spacing, o->spacing, sizeof o->spacing);
        in->spacing_overridden = 1;
    }
    return 0;
}
