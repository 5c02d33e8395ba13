/*
 * volume_source.h - the volume source behind isosurf_volume_source_open
 * (volume_source.c): a file's whole-grid geometry and a reader of z-plane
 * ranges. Each kind of file fills one in: hdf5.c (hyperslabs),
 * volume_source.c itself (raw bytes through isosurf_read_volume_planes'
 * formats, gzip inflated layer by layer).
 */
#ifndef ISOSURF_VOLUME_SOURCE_H
#define ISOSURF_VOLUME_SOURCE_H

#include "volume_formats.h"

struct isosurf_volume_source {
    isosurf_volume_data geometry; /* view.data NULL */
    size_t align;                 /* isosurf_plane_reader.align */
    /* planes [p0, p1) into dst, native byte order */
    isosurf_status (*read)(isosurf_volume_source *s, size_t p0, size_t p1, void *dst,
                           isosurf_error *err);
    void (*close)(isosurf_volume_source *s); /* frees impl */
    void *impl;
    isosurf_allocator allocator;
    size_t time_steps; /* 4-D inputs opened with ISOSURF_READ_TIME; else 1 */
    size_t time;       /* the step `read` returns */
    char label[300];   /* for messages: "dataset /a", "variable temp", or "" */
};

typedef isosurf_status isosurf_vol_source_open_fn(const char *path,
                                                  const isosurf_read_options *options,
                                                  isosurf_volume_source *s, isosurf_error *err);

/* volume_source.c: the whole volume (the step options->time of a 4-D one)
 * through a format's source: opened with `open`, every plane read in runs of
 * the source's align (else 64 planes: one read of a whole dataset makes
 * libhdf5 hold far more than the samples meanwhile), closed. The samples
 * come from options->allocator and must fit options->max_bytes. */
isosurf_status isosurf__vol_read_through_source(const char *path,
                                               const isosurf_read_options *options,
                                               isosurf_vol_source_open_fn *open,
                                               isosurf_volume_data *out, isosurf_error *err);

/* hdf5.c: an HDF5 dataset as a source (the dataset as isosurf__hdf5_read
 * picks it). */
isosurf_vol_source_open_fn isosurf__hdf5_source_open;

/* netcdf.c: a NetCDF variable or Zarr array as a source. */
isosurf_vol_source_open_fn isosurf__netcdf_source_open;

/* segy.c: a SEG-Y cube as a source (inline ranges, trace by trace). */
isosurf_vol_source_open_fn isosurf__segy_source_open;

#endif /* ISOSURF_VOLUME_SOURCE_H */
