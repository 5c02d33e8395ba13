/*
 * volume_formats.h - internal interface between the volume file front ends
 * (volume_read.c, volume_write.c, through the table of
 * volume_format_table.c) and the per-format files (raw.c, nrrd.c, nifti.c,
 * npy.c, metaimage.c, vtk_legacy.c, vti.c, tiff.c, dicom.c), and the helpers
 * the format files share: volume_file.c (layout defaults, byte order, a
 * bounded file reader), volume_load.c (the loader), sample_write.c (sample
 * output), orientation.c, volume_map.c.
 *
 * Reading is two steps. A format's header parser checks every field and
 * fills an isosurf_vol_layout: what the samples are, where they lie and how
 * they are encoded; it allocates nothing but small fixed buffers. Then the
 * shared loader (isosurf__vol_load) checks the layout against the data file,
 * allocates the samples with the caller's allocator, reads or inflates them
 * and swaps them to native byte order.
 *
 * Writing: volume_write.c validates the view, picks the format and opens the
 * atomic output; the format's writer emits its header and calls
 * isosurf__vol_write_samples for the samples (always little endian).
 */
#ifndef ISOSURF_VOLUME_FORMATS_H
#define ISOSURF_VOLUME_FORMATS_H

#include "common.h"
#include "file_io.h"
#include "gzip.h"

#include <stdio.h>

/* Longest path a layout holds (a detached NRRD data file is built from the
 * header's folder and the "data file" value). */
#define ISOSURF_VOL_PATH_MAX 4096

typedef enum isosurf_vol_encoding {
    ISOSURF_VOL_ENC_RAW = 0,  /* samples as bytes */
    ISOSURF_VOL_ENC_GZIP = 1, /* a gzip stream (one or more members) of the bytes */
    ISOSURF_VOL_ENC_ASCII = 2, /* whitespace- or comma-separated numbers */
    ISOSURF_VOL_ENC_ZLIB = 3,  /* one zlib stream of the bytes (MetaImage CompressedData) */
    ISOSURF_VOL_ENC_VTK = 4    /* a VTK XML binary data array: a byte-count or zlib block
                                  header, then the bytes or the blocks, raw or base64
                                  (vtk_data.c) */
} isosurf_vol_encoding;

/* Where and how a file's samples are stored; filled by a header parser. */
typedef struct isosurf_vol_layout {
    const char *header_path;              /* the file the caller named (for messages) */
    char data_path[ISOSURF_VOL_PATH_MAX]; /* the file holding the samples */
    isosurf_dtype dtype;
    size_t dims[3];
    double spacing[3];
    double origin[3];
    double value_scale, value_offset;
    int space;               /* isosurf_space; UNKNOWN: direction unused */
    double direction[3][3];  /* column a: unit world vector of axis a */
    int big_endian; /* byte order of the stored samples */
    isosurf_vol_encoding encoding;
    uint64_t data_offset;       /* bytes of the data file before the samples
                                   (gzip: before the compressed stream) */
    uint64_t line_skip;         /* lines skipped at data_offset first (NRRD) */
    uint64_t byte_skip;         /* raw/ascii: bytes skipped after the lines */
    uint64_t skip_after_decode; /* gzip: decompressed bytes before the samples */
    int data_at_end;            /* raw: the samples are the file's last bytes
                                   (NRRD "byte skip: -1") */
    uint64_t compressed_size;   /* zlib: compressed bytes (0: to the end of the file) */
    int vtk_base64;             /* vtk: the array is base64 text */
    int vtk_header_size;        /* vtk: 4 (UInt32) or 8 (UInt64) bytes per header word */
    int vtk_zlib;               /* vtk: vtkZLibDataCompressor blocks */
    size_t time_steps;          /* NIfTI: dim[4] of a 4-D image; 0: no time axis */
    uint64_t step_bytes;        /* NIfTI: the bytes of one time step's samples */
    uint64_t after_samples;     /* gzip: decompressed bytes declared after the samples
                                   (the later time steps of a 4-D NIfTI) */
} isosurf_vol_layout;

/* 1 if `path` ends with `suffix`, ignoring ASCII case. */
int isosurf__vol_ends_with(const char *path, const char *suffix);
/* The format named by a path's extension (the table's extensions, any
 * case); ISOSURF_VOLUME_FORMAT_AUTO when it is none of them. */
isosurf_volume_format isosurf__vol_format_from_path(const char *path);

/* Sets defaults: spacing 1, origin 0, scale 1, offset 0, raw encoding, data
 * in `path` at offset 0. */
void isosurf__vol_layout_init(isosurf_vol_layout *layout, const char *path);

/* Fills out->view from the layout once out->data holds the samples: the
 * layout's x and y, `planes` z-planes (the whole grid's L->dims[2], or a
 * part's planes, isosurf_read_volume_planes), the whole grid's spacing,
 * origin, value scale and orientation. */
void isosurf__vol_set_view(const isosurf_vol_layout *L, size_t planes, isosurf_volume_data *out);

/* nx * ny * nz * sample size, or TOO_LARGE naming `path` and `what`. */
isosurf_status isosurf__vol_byte_count(const char *path, const char *what, const size_t dims[3],
                                      isosurf_dtype dtype, size_t *bytes, isosurf_error *err);

/* orientation.c: sets L->space and L->direction from `col` (col[a] is the
 * world vector of index axis a, any length) after checking that every
 * column is finite and nonzero and that the normalised matrix is not
 * singular (|det| > 1e-6); with spacing_from_norms, L->spacing[a] becomes
 * |col[a]|. Errors name `path` and `field`. */
isosurf_status isosurf__vol_orient(const char *path, const char *field, isosurf_vol_layout *L,
                                  int space, const double col[3][3], int spacing_from_norms,
                                  isosurf_error *err);
/* D * v with L's direction (v itself when L->space is UNKNOWN). */
void isosurf__vol_direct(const isosurf_vol_layout *L, const double v[3], double out[3]);

/* A bounded reader over one regular file. */
typedef struct isosurf_vol_file {
    FILE *fp;
    uint64_t size;
    const char *path;
} isosurf_vol_file;

isosurf_status isosurf__vol_file_open(isosurf_vol_file *f, const char *path, isosurf_error *err);
/* Reads up to n bytes at `offset`; *got < n only at the end of the file. */
isosurf_status isosurf__vol_file_read_at(isosurf_vol_file *f, uint64_t offset, void *buf, size_t n,
                                        size_t *got, isosurf_error *err);
void isosurf__vol_file_close(isosurf_vol_file *f);

/* volume_load.c: reads the samples a layout describes into `out` (see the
 * top comment); TOO_LARGE when max_bytes is not 0 and the samples need more.
 * With ISOSURF_READ_MAP in `flags`, raw samples in native order are mapped. */
isosurf_status isosurf__vol_load(const isosurf_vol_layout *layout,
                                const isosurf_allocator *allocator, size_t max_bytes,
                                unsigned flags, isosurf_volume_data *out, isosurf_error *err);

/* volume_map.c: maps `bytes` of the file at byte `start` (a multiple of the
 * sample size) into out->mapping / out->data (isosurf_volume_data_free
 * unmaps it); 1 on success, 0 when the
 * system cannot (the caller then reads the samples). */
int isosurf__vol_map(FILE *fp, uint64_t start, size_t bytes, isosurf_volume_data *out);

/* 1 on a big-endian host. */
int isosurf__vol_host_big_endian(void);
/* Reverses the bytes of each of `count` samples of `size` bytes in place. */
void isosurf__vol_swap(void *data, size_t count, size_t size);

/* Header parsers; each fills `layout` or fails naming the file and field.
 * Temporary buffers come from options->allocator (NULL: malloc). */
typedef isosurf_status isosurf_vol_layout_fn(const char *path, const isosurf_read_options *options,
                                             isosurf_vol_layout *layout, isosurf_error *err);
isosurf_vol_layout_fn isosurf__raw_layout, isosurf__nrrd_layout, isosurf__nifti_layout,
    isosurf__npy_layout, isosurf__mha_layout, isosurf__vtk_layout, isosurf__vti_layout;

/* TIFF stacks are read whole by tiff.c (strips and tiles do not fit a layout). */
isosurf_status isosurf__tiff_read(const char *path, const isosurf_read_options *options,
                                 isosurf_volume_data *out, isosurf_error *err);

/* DICOM series (dicom.c): a folder of slices or one file; UNSUPPORTED in
 * builds without DCMTK. _sniff: 1 when head[0..n) has "DICM" at byte 128. */
isosurf_status isosurf__dicom_read(const char *path, const isosurf_read_options *options,
                                  isosurf_volume_data *out, isosurf_error *err);
int isosurf__dicom_sniff(const unsigned char *head, size_t n);

/* HDF5 (hdf5.c): one 3-D dataset, through libhdf5 loaded on first use;
 * UNSUPPORTED where it cannot be loaded. _sniff: the HDF5 signature at
 * byte 0. */
isosurf_status isosurf__hdf5_read(const char *path, const isosurf_read_options *options,
                                 isosurf_volume_data *out, isosurf_error *err);
int isosurf__hdf5_sniff(const unsigned char *head, size_t n);

/* NetCDF-3/4 and Zarr (netcdf.c), through libnetcdf loaded on first use.
 * _sniff: the NetCDF-3 signature "CDF" 1/2/5 at byte 0. */
isosurf_status isosurf__netcdf_read(const char *path, const isosurf_read_options *options,
                                   isosurf_volume_data *out, isosurf_error *err);
int isosurf__netcdf_sniff(const unsigned char *head, size_t n);

/* SEG-Y (segy.c): a post-stack cube through segyio, loaded on first use. */
isosurf_status isosurf__segy_read(const char *path, const isosurf_read_options *options,
                                 isosurf_volume_data *out, isosurf_error *err);

/* volume_file.c: the rules of isosurf_read_options.time for `label` ("variable
 * temp", "dataset /a") of `path`, 4-D (dims t, z, y, x: `steps` along t) or
 * not: a 4-D input of several steps needs ISOSURF_READ_TIME and a step before
 * the last; a 3-D one must not have the flag. */
isosurf_status isosurf__vol_time_check(const char *path, const char *label, int four_d,
                                      size_t steps, const isosurf_read_options *options,
                                      isosurf_error *err);

/* "FILE:MEMBER" (an HDF5 dataset path or a NetCDF/Zarr variable after the
 * file's name): when `path` names no file but its part before a ':' does (a
 * regular file, or a folder ending in .zarr), that part goes to file
 * (file_size bytes) and *member points at the rest; else 0 and file is
 * path itself. */
int isosurf__vol_split_member(const char *path, char *file, size_t file_size,
                             const char **member);

/* VTK XML binary arrays (ISOSURF_VOL_ENC_VTK), for the loader: _check reads
 * the array's header at `pos` and checks it against `bytes` (the samples'
 * size) and the file before anything large is allocated; _read fills buf. */
isosurf_status isosurf__vtk_data_check(isosurf_vol_file *f, uint64_t pos,
                                      const isosurf_vol_layout *layout, size_t bytes,
                                      const isosurf_allocator *allocator, isosurf_error *err);
isosurf_status isosurf__vtk_data_read(isosurf_vol_file *f, uint64_t pos,
                                     const isosurf_vol_layout *layout, void *buf, size_t bytes,
                                     const isosurf_allocator *allocator, isosurf_error *err);

/* Magic-byte tests on the first bytes of a file (n of them available). */
int isosurf__nifti_sniff(const unsigned char *head, size_t n);
int isosurf__tiff_sniff(const unsigned char *head, size_t n);

/* Writes the samples of `volume` (any strides) as little-endian bytes, row
 * by row, through `gz` when not NULL, else straight to `f`. */
isosurf_status isosurf__vol_write_samples(isosurf_atomic_file *f, isosurf_gzip_writer *gz,
                                         const isosurf_volume *volume, isosurf_error *err);
/* One gzip member holding head[0..head_size) and then the samples. */
isosurf_status isosurf__vol_write_gzip(isosurf_atomic_file *f, const void *head, size_t head_size,
                                      const isosurf_volume *volume, isosurf_error *err);
/* The samples as text, one x row per line (value_scale 1, value_offset 0). */
isosurf_status isosurf__vol_write_ascii(isosurf_atomic_file *f, const isosurf_volume *volume,
                                       isosurf_error *err);
/* Bytes through `gz` when not NULL, else straight to `f`. */
isosurf_status isosurf__vol_write_bytes(isosurf_atomic_file *f, isosurf_gzip_writer *gz,
                                       const void *data, size_t size, isosurf_error *err);

/* Format writers: header and samples into an opened atomic file. The front
 * end has validated the view and checked value_scale/value_offset. */
isosurf_status isosurf__raw_write(isosurf_atomic_file *f, const isosurf_volume *volume,
                                 isosurf_error *err);
isosurf_status isosurf__nrrd_write(isosurf_atomic_file *f, const isosurf_volume *volume,
                                  unsigned flags, isosurf_error *err);
/* isosurf__nrrd_write with an "isosurf level:=LEVEL" line when `level` is not
 * NULL (isosurf_write_volume_level). */
isosurf_status isosurf__nrrd_write_level(isosurf_atomic_file *f, const isosurf_volume *volume,
                                        unsigned flags, const double *level, isosurf_error *err);
isosurf_status isosurf__nifti_write(isosurf_atomic_file *f, const isosurf_volume *volume,
                                   unsigned flags, isosurf_error *err);
isosurf_status isosurf__npy_write(isosurf_atomic_file *f, const isosurf_volume *volume,
                                 isosurf_error *err);
isosurf_status isosurf__mha_write(isosurf_atomic_file *f, const isosurf_volume *volume,
                                 isosurf_error *err);

/* ---- the format table (volume_format_table.c) --------------------------------- */

/* The first bytes of a file for the sniffers, and when it is a gzip stream
 * its first inflated bytes (inflated_got 0 otherwise). */
typedef struct isosurf_vol_head {
    const unsigned char *head, *inflated;
    size_t got, inflated_got;
} isosurf_vol_head;

/* What a writer can store beyond plain binary samples. */
#define ISOSURF_VOL_WRITES_GZIP 1u  /* ISOSURF_WRITE_GZIP */
#define ISOSURF_VOL_WRITES_ASCII 2u /* ISOSURF_WRITE_ASCII */
#define ISOSURF_VOL_WRITES_SCALE 4u /* value_scale / value_offset */
#define ISOSURF_VOL_WRITES_GZ_NAME 8u /* a path ending in .gz asks for gzip (.nii.gz) */

typedef struct isosurf_volume_format_entry {
    isosurf_volume_format format;
    const char *name;          /* in messages */
    const char *extensions[2]; /* matched ignoring case; [0] is the one written */
    int (*sniff)(const isosurf_vol_head *head); /* NULL: by extension (or raw_dims) only */
    /* One of the two readers: a header parser for the shared loader, or a
     * reader of its own (strips, tiles and slices do not fit a layout). */
    isosurf_vol_layout_fn *layout;
    isosurf_status (*read)(const char *path, const isosurf_read_options *options,
                           isosurf_volume_data *out, isosurf_error *err);
    isosurf_status (*write)(isosurf_atomic_file *f, const isosurf_volume *volume, unsigned flags,
                            isosurf_error *err); /* NULL: read, not written */
    unsigned writes;             /* ISOSURF_VOL_WRITES_* */
    const char *detached_header; /* an extension of a detached header, not written */
    bool folders;                /* also read from a folder of slices */
} isosurf_volume_format_entry;

/* The rows, in sniffing order; the row of a format, or NULL. */
extern const isosurf_volume_format_entry isosurf__volume_formats[];
extern const size_t isosurf__volume_format_count;
const isosurf_volume_format_entry *isosurf__volume_format_find(isosurf_volume_format format);

#endif /* ISOSURF_VOLUME_FORMATS_H */
