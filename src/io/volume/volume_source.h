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
};

/* hdf5.c: an HDF5 dataset as a source (the dataset as isosurf__hdf5_read
 * picks it). */
isosurf_status isosurf__hdf5_source_open(const char *path, const isosurf_read_options *options,
                                        isosurf_volume_source *s, isosurf_error *err);

/* netcdf.c: a NetCDF variable or Zarr array as a source. */
isosurf_status isosurf__netcdf_source_open(const char *path, const isosurf_read_options *options,
                                          isosurf_volume_source *s, isosurf_error *err);

#endif /* ISOSURF_VOLUME_SOURCE_H */
