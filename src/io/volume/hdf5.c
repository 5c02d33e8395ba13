/*
 * hdf5.c - HDF5 datasets as volumes, through libhdf5 (hdf5_lib.h, loaded on
 * the first HDF5 read): isosurf__hdf5_read (the whole dataset), the volume
 * source that reads plane ranges as hyperslabs (volume_source.h), and
 * isosurf_list_datasets.
 *
 * A volume is a 3-D dataset of any integer or floating type, in any layout
 * and with any filter the library has (gzip, szip, shuffle, ...): HDF5
 * decodes the chunks and converts the values to the native type picked
 * here (integers of up to 32 bits as they are, 64-bit integers as f64,
 * floats of up to 4 bytes as f32, wider ones as f64). Axis order is
 * C order, as h5py writes numpy arrays: dims (d0, d1, d2) are nz = d0,
 * ny = d1, nx = d2. Spacing from the attribute `element_size_um` (three
 * numbers in the dataset's axis order, z y x: the convention of ImageJ,
 * ilastik and Fiji's HDF5 plugins), else 1; origin 0; no orientation.
 *
 * The dataset is the one options->dataset names, else the part of the path
 * after "FILE.h5:", else the file's only 3-D numeric dataset.
 */
#include "hdf5_lib.h"
#include "volume_source.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define H isosurf__hdf5

int isosurf__hdf5_sniff(const unsigned char *head, size_t n)
{
    return n >= 8 && memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0;
}

/* ---- errors ------------------------------------------------------------------ */

/* The two innermost descriptions on HDF5's error stack, "OUTER: INNER",
 * leaving out the plugin search that follows a missing filter. */
typedef struct why_text {
    char desc[2][160];
    unsigned count;
} why_text;

static herr_t collect_desc(unsigned n, const isosurf_h5_error *e, void *user)
{
    why_text *w = user;
    (void)n;
    if (e->desc && e->desc[0] && strncmp(e->desc, "search in path", 14) != 0 &&
        strncmp(e->desc, "can't open directory", 20) != 0)
        snprintf(w->desc[w->count++ % 2], sizeof w->desc[0], "%s", e->desc);
    return 0;
}

static const char *h5_why(char buf[320])
{
    why_text w;
    w.count = 0;
    H.ewalk2(ISOSURF_H5E_DEFAULT, ISOSURF_H5E_WALK_DOWNWARD, collect_desc, &w);
    H.eclear2(ISOSURF_H5E_DEFAULT);
    if (w.count >= 2)
        snprintf(buf, 320, "%s: %s", w.desc[w.count % 2], w.desc[(w.count - 1) % 2]);
    else if (w.count)
        snprintf(buf, 320, "%s", w.desc[0]);
    else
        snprintf(buf, 320, "no reason given");
    return buf;
}

static isosurf_status load_library(const char *path, isosurf_error *err)
{
    char why[512];
    ISOSURF_RETURN_IF(!isosurf__hdf5_load(why, sizeof why), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: HDF5 support did not load (%s)", path, why);
    return ISOSURF_OK;
}

/* ---- types ------------------------------------------------------------------- */

/* The name isosurf_dataset_info gives a dataset type, and the sample type
 * it is read as (-1: not a number isosurf reads). */
static int classify(hid_t type, char name[16])
{
    int cls = H.tget_class(type);
    size_t size = H.tget_size(type);
    if (cls == ISOSURF_H5T_INTEGER) {
        int is_signed = H.tget_sign(type) != ISOSURF_H5T_SGN_NONE;
        snprintf(name, 16, "%c%zu", is_signed ? 'i' : 'u', size * 8);
        switch (size) {
        case 1:
            return is_signed ? ISOSURF_I8 : ISOSURF_U8;
        case 2:
            return is_signed ? ISOSURF_I16 : ISOSURF_U16;
        case 4:
            return is_signed ? ISOSURF_I32 : ISOSURF_U32;
        default:
            return ISOSURF_F64;
        }
    }
    if (cls == ISOSURF_H5T_FLOAT) {
        snprintf(name, 16, "f%zu", size * 8);
        return size <= 4 ? ISOSURF_F32 : ISOSURF_F64;
    }
    snprintf(name, 16, "%s", cls == ISOSURF_H5T_STRING     ? "string"
                             : cls == ISOSURF_H5T_COMPOUND ? "compound"
                             : cls == 8                    ? "enum"
                                                           : "other");
    return -1;
}

/* ---- one open dataset ---------------------------------------------------------- */

typedef struct h5_volume {
    hid_t file, dset;
    const char *path; /* the file, for messages */
    char name[256];   /* the dataset */
    size_t dims[3];   /* x, y, z */
    isosurf_dtype dtype;
    double spacing[3];
    size_t chunk_z; /* chunk depth along z; 0 contiguous */
    int four_d;     /* dims (t, z, y, x) */
    size_t steps;   /* time steps (1 for 3-D) */
} h5_volume;

static void h5_close(h5_volume *v)
{
    if (v->dset > 0)
        H.dclose(v->dset);
    if (v->file > 0)
        H.fclose(v->file);
    v->dset = v->file = 0;
}

/* Dataset paths for a message: the first few of the file's datasets. */
typedef struct name_list {
    hid_t file;
    char text[400];
    size_t count, volumes;
    char only[256]; /* the last readable volume seen */
} name_list;

static herr_t list_name(hid_t group, const char *name, const void *info, void *user)
{
    name_list *l = user;
    if (*(const int *)info != ISOSURF_H5L_TYPE_HARD)
        return 0;
    hid_t obj = H.oopen(group, name, ISOSURF_H5P_DEFAULT);
    if (obj < 0) {
        H.eclear2(ISOSURF_H5E_DEFAULT);
        return 0;
    }
    if (H.iget_type(obj) == ISOSURF_H5I_DATASET) {
        hid_t space = H.dget_space(obj), type = H.dget_type(obj);
        char dt[16];
        int rank = space >= 0 ? H.sget_simple_extent_ndims(space) : -1;
        int readable = rank == 3 && type >= 0 && classify(type, dt) >= 0;
        if (space >= 0)
            H.sclose(space);
        if (type >= 0)
            H.tclose(type);
        size_t used = strlen(l->text);
        if (l->count < 8 && used + strlen(name) + 4 < sizeof l->text)
            snprintf(l->text + used, sizeof l->text - used, "%s/%s", l->count ? ", " : "", name);
        else if (l->count == 8 && used + 5 < sizeof l->text)
            snprintf(l->text + used, sizeof l->text - used, ", ...");
        l->count++;
        if (readable) {
            l->volumes++;
            snprintf(l->only, sizeof l->only, "/%s", name);
        }
    }
    H.oclose(obj);
    return 0;
}

static void list_names(hid_t file, name_list *l)
{
    memset(l, 0, sizeof *l);
    l->file = file;
    H.lvisit(file, 0, 0, list_name, l);
    H.eclear2(ISOSURF_H5E_DEFAULT);
    if (!l->count)
        snprintf(l->text, sizeof l->text, "none");
}

/* The dataset to read: named, or the only volume. */
static isosurf_status pick_dataset(h5_volume *v, const char *named, isosurf_error *err)
{
    name_list l;
    if (named && named[0]) {
        snprintf(v->name, sizeof v->name, "%s%s", named[0] == '/' ? "" : "/", named);
        if (H.lexists(v->file, v->name, ISOSURF_H5P_DEFAULT) > 0)
            return ISOSURF_OK;
        H.eclear2(ISOSURF_H5E_DEFAULT);
        list_names(v->file, &l);
        return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: no dataset %s (datasets: %s)", v->path,
                             v->name, l.text);
    }
    list_names(v->file, &l);
    ISOSURF_RETURN_IF(l.volumes == 0, err, ISOSURF_ERR_FORMAT,
                      "%s: no 3-D numeric dataset (datasets: %s)", v->path, l.text);
    ISOSURF_RETURN_IF(l.volumes > 1, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: %zu 3-D datasets; name one as %s:/PATH or with --dataset (datasets: "
                      "%s)",
                      v->path, l.volumes, v->path, l.text);
    snprintf(v->name, sizeof v->name, "%s", l.only);
    return ISOSURF_OK;
}

/* element_size_um: three numbers, z y x. */
static isosurf_status read_spacing(h5_volume *v, isosurf_error *err)
{
    for (int a = 0; a < 3; a++)
        v->spacing[a] = 1;
    if (H.aexists(v->dset, "element_size_um") <= 0) {
        H.eclear2(ISOSURF_H5E_DEFAULT);
        return ISOSURF_OK;
    }
    hid_t attr = H.aopen(v->dset, "element_size_um", ISOSURF_H5P_DEFAULT);
    hid_t space = attr >= 0 ? H.aget_space(attr) : -1;
    hsize_t n[8] = {0};
    int rank = space >= 0 ? H.sget_simple_extent_ndims(space) : -1;
    if (rank == 1)
        H.sget_simple_extent_dims(space, n, NULL);
    double s[3] = {0, 0, 0};
    int ok = rank == 1 && n[0] == 3 && H.aread(attr, H.native[ISOSURF_F64], s) >= 0;
    if (space >= 0)
        H.sclose(space);
    if (attr >= 0)
        H.aclose(attr);
    H.eclear2(ISOSURF_H5E_DEFAULT);
    ISOSURF_RETURN_IF(!ok, err, ISOSURF_ERR_FORMAT,
                      "%s: dataset %s: attribute element_size_um is not three numbers", v->path,
                      v->name);
    for (int a = 0; a < 3; a++) {
        ISOSURF_RETURN_IF(!(s[a] > 0 && s[a] < 1e300), err, ISOSURF_ERR_FORMAT,
                          "%s: dataset %s: element_size_um[%d] = %g is not a positive spacing",
                          v->path, v->name, a, s[a]);
        v->spacing[2 - a] = s[a];
    }
    return ISOSURF_OK;
}

static void read_chunk_depth(h5_volume *v)
{
    hid_t dcpl = H.dget_create_plist(v->dset);
    hsize_t chunk[4] = {0, 0, 0, 0};
    int rank = 3 + v->four_d;
    if (dcpl >= 0 && H.pget_layout(dcpl) == ISOSURF_H5D_CHUNKED &&
        H.pget_chunk(dcpl, rank, chunk) == rank)
        v->chunk_z = (size_t)chunk[v->four_d];
    if (dcpl >= 0)
        H.pclose(dcpl);
    H.eclear2(ISOSURF_H5E_DEFAULT);
}

/* Opens the file and its dataset and checks that it is a volume. Holds the
 * lock on entry and exit. */
static isosurf_status h5_open(const char *path, const isosurf_read_options *o, h5_volume *v,
                              isosurf_error *err)
{
    char file[ISOSURF_VOL_PATH_MAX], why[320];
    const char *member = NULL;
    memset(v, 0, sizeof *v);
    isosurf__vol_split_member(path, file, sizeof file, &member);
    v->path = path;
    v->file = H.fopen(file, ISOSURF_H5F_ACC_RDONLY, ISOSURF_H5P_DEFAULT);
    ISOSURF_RETURN_IF(v->file < 0, err, ISOSURF_ERR_FORMAT, "%s: not a readable HDF5 file (%s)",
                      file, h5_why(why));
    isosurf_status st = pick_dataset(v, o->dataset ? o->dataset : member, err);
    if (st)
        return st;
    hid_t obj = H.oopen(v->file, v->name, ISOSURF_H5P_DEFAULT);
    int is_dataset = obj >= 0 && H.iget_type(obj) == ISOSURF_H5I_DATASET;
    if (obj >= 0)
        H.oclose(obj);
    ISOSURF_RETURN_IF(!is_dataset, err, ISOSURF_ERR_FORMAT, "%s: %s is a group, not a dataset",
                      path, v->name);
    v->dset = H.dopen2(v->file, v->name, ISOSURF_H5P_DEFAULT);
    ISOSURF_RETURN_IF(v->dset < 0, err, ISOSURF_ERR_FORMAT, "%s: dataset %s: cannot open (%s)",
                      path, v->name, h5_why(why));
    hid_t space = H.dget_space(v->dset), type = H.dget_type(v->dset);
    int rank = space >= 0 ? H.sget_simple_extent_ndims(space) : -1;
    hsize_t d[32] = {0};
    if (rank > 0 && rank <= 32)
        H.sget_simple_extent_dims(space, d, NULL);
    char dt[16] = "other";
    int dtype = type >= 0 ? classify(type, dt) : -1;
    if (space >= 0)
        H.sclose(space);
    if (type >= 0)
        H.tclose(type);
    H.eclear2(ISOSURF_H5E_DEFAULT);
    ISOSURF_RETURN_IF(dtype < 0, err, ISOSURF_ERR_FORMAT,
                      "%s: dataset %s: its type is %s, not numbers", path, v->name, dt);
    ISOSURF_RETURN_IF(rank != 3 && rank != 4, err, ISOSURF_ERR_FORMAT,
                      "%s: dataset %s has %d dimensions; a volume needs 3 (z, y, x), or 4 (t, z, "
                      "y, x) with a time step",
                      path, v->name, rank);
    v->four_d = rank == 4;
    v->steps = v->four_d ? (size_t)d[0] : 1;
    char label[300];
    snprintf(label, sizeof label, "dataset %s", v->name);
    if ((st = isosurf__vol_time_check(path, label, v->four_d, v->steps, o, err)))
        return st;
    for (int a = 0; a < 3; a++) {
        hsize_t n = d[a + v->four_d];
        ISOSURF_RETURN_IF(n == 0 || n > SIZE_MAX, err, ISOSURF_ERR_FORMAT,
                          "%s: dataset %s: dimension %d is %llu", path, v->name, a + v->four_d,
                          n);
        v->dims[2 - a] = (size_t)n;
    }
    v->dtype = (isosurf_dtype)dtype;
    read_chunk_depth(v);
    return read_spacing(v, err);
}

/* Planes [p0, p1) of step t into dst (one hyperslab read). */
static isosurf_status h5_read_planes(h5_volume *v, size_t t, size_t p0, size_t p1, void *dst,
                                     isosurf_error *err)
{
    char why[320];
    hsize_t start4[4] = {t, p0, 0, 0}, count4[4] = {1, p1 - p0, v->dims[1], v->dims[0]};
    hsize_t *start = v->four_d ? start4 : start4 + 1, *count = v->four_d ? count4 : count4 + 1;
    hid_t file_space = H.dget_space(v->dset);
    hid_t mem_space = H.screate_simple(3 + v->four_d, count, NULL);
    herr_t rc = file_space >= 0 && mem_space >= 0
                    ? H.sselect_hyperslab(file_space, ISOSURF_H5S_SELECT_SET, start, NULL, count,
                                          NULL)
                    : -1;
    if (rc >= 0)
        rc = H.dread(v->dset, H.native[v->dtype], mem_space, file_space, ISOSURF_H5P_DEFAULT, dst);
    if (rc < 0)
        h5_why(why);
    if (file_space >= 0)
        H.sclose(file_space);
    if (mem_space >= 0)
        H.sclose(mem_space);
    H.eclear2(ISOSURF_H5E_DEFAULT);
    ISOSURF_RETURN_IF(rc < 0, err, ISOSURF_ERR_FORMAT,
                      "%s: dataset %s: cannot read planes %zu..%zu (%s)", v->path, v->name, p0,
                      p1 - 1, why);
    return ISOSURF_OK;
}

static void set_geometry(const h5_volume *v, isosurf_volume_data *out)
{
    isosurf_volume_init(&out->view, out->data, v->dtype, v->dims[0], v->dims[1], v->dims[2]);
    for (int a = 0; a < 3; a++)
        out->view.spacing[a] = v->spacing[a];
}

/* ---- the whole dataset ------------------------------------------------------------ */

isosurf_status isosurf__hdf5_read(const char *path, const isosurf_read_options *o,
                                 isosurf_volume_data *out, isosurf_error *err)
{
    return isosurf__vol_read_through_source(path, o, isosurf__hdf5_source_open, out, err);
}

/* ---- the source ------------------------------------------------------------------- */

static isosurf_status source_read(isosurf_volume_source *s, size_t p0, size_t p1, void *dst,
                                  isosurf_error *err)
{
    isosurf__hdf5_lock();
    isosurf_status st = h5_read_planes(s->impl, s->time, p0, p1, dst, err);
    isosurf__hdf5_unlock();
    return st;
}

static void source_close(isosurf_volume_source *s)
{
    isosurf__hdf5_lock();
    h5_close(s->impl);
    isosurf__hdf5_unlock();
    isosurf__free(&s->allocator, s->impl);
    s->impl = NULL;
}

isosurf_status isosurf__hdf5_source_open(const char *path, const isosurf_read_options *o,
                                        isosurf_volume_source *s, isosurf_error *err)
{
    isosurf_status st = load_library(path, err);
    if (st)
        return st;
    h5_volume *v = isosurf__calloc(&s->allocator, 1, sizeof *v);
    ISOSURF_RETURN_IF(!v, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    isosurf__hdf5_lock();
    st = h5_open(path, o, v, err);
    if (st)
        h5_close(v);
    isosurf__hdf5_unlock();
    if (st) {
        isosurf__free(&s->allocator, v);
        return st;
    }
    set_geometry(v, &s->geometry);
    s->geometry.view.data = NULL;
    s->align = v->chunk_z;
    snprintf(s->label, sizeof s->label, "dataset %s", v->name);
    s->time_steps = v->four_d ? v->steps : 0;
    s->read = source_read;
    s->close = source_close;
    s->impl = v;
    return ISOSURF_OK;
}

/* ---- isosurf_list_datasets ------------------------------------------------------- */

typedef struct info_list {
    isosurf_dataset_info *items;
    size_t count, cap;
    int failed;
} info_list;

static void describe_filters(hid_t dcpl, isosurf_dataset_info *d)
{
    int n = H.pget_nfilters(dcpl);
    for (int i = 0; i < n; i++) {
        unsigned flags = 0, cd[8], config = 0;
        size_t cd_count = 8;
        char name[64] = "";
        int id = H.pget_filter2(dcpl, (unsigned)i, &flags, &cd_count, cd, sizeof name, name,
                                &config);
        const char *known = id == 1   ? "gzip"
                            : id == 2 ? "shuffle"
                            : id == 3 ? "fletcher32"
                            : id == 4 ? "szip"
                            : id == 5 ? "nbit"
                            : id == 6 ? "scaleoffset"
                            : id == 32001 ? "blosc"
                            : id == 32004 ? "lz4"
                            : id == 32015 ? "zstd"
                                          : NULL;
        char other[32];
        if (!known) {
            snprintf(other, sizeof other, "filter%d", id);
            known = other;
        }
        size_t used = strlen(d->compression);
        snprintf(d->compression + used, sizeof d->compression - used, "%s%s", used ? "+" : "",
                 known);
    }
}

static void describe(hid_t dset, isosurf_dataset_info *d)
{
    hid_t space = H.dget_space(dset), type = H.dget_type(dset), dcpl = H.dget_create_plist(dset);
    hsize_t dims[32] = {0}, chunk[32] = {0};
    d->rank = space >= 0 ? H.sget_simple_extent_ndims(space) : 0;
    if (d->rank > 0 && d->rank <= 32)
        H.sget_simple_extent_dims(space, dims, NULL);
    for (int i = 0; i < d->rank && i < 8; i++)
        d->dims[i] = (size_t)dims[i];
    int dtype = type >= 0 ? classify(type, d->dtype) : -1;
    d->readable = d->rank == 3 && dtype >= 0;
    if (dcpl >= 0 && H.pget_layout(dcpl) == ISOSURF_H5D_CHUNKED &&
        H.pget_chunk(dcpl, 32, chunk) > 0)
        for (int i = 0; i < d->rank && i < 8; i++)
            d->chunk[i] = (size_t)chunk[i];
    if (dcpl >= 0)
        describe_filters(dcpl, d);
    if (d->rank == 3 && H.aexists(dset, "element_size_um") > 0) {
        hid_t attr = H.aopen(dset, "element_size_um", ISOSURF_H5P_DEFAULT);
        hid_t as = attr >= 0 ? H.aget_space(attr) : -1;
        hsize_t n[8] = {0};
        double s[3];
        if (as >= 0 && H.sget_simple_extent_ndims(as) == 1 &&
            H.sget_simple_extent_dims(as, n, NULL) == 1 && n[0] == 3 &&
            H.aread(attr, H.native[ISOSURF_F64], s) >= 0)
            memcpy(d->element_size, s, sizeof s);
        if (as >= 0)
            H.sclose(as);
        if (attr >= 0)
            H.aclose(attr);
    }
    if (space >= 0)
        H.sclose(space);
    if (type >= 0)
        H.tclose(type);
    if (dcpl >= 0)
        H.pclose(dcpl);
    H.eclear2(ISOSURF_H5E_DEFAULT);
}

static herr_t list_info(hid_t group, const char *name, const void *info, void *user)
{
    info_list *l = user;
    if (*(const int *)info != ISOSURF_H5L_TYPE_HARD)
        return 0;
    hid_t obj = H.oopen(group, name, ISOSURF_H5P_DEFAULT);
    if (obj < 0) {
        H.eclear2(ISOSURF_H5E_DEFAULT);
        return 0;
    }
    if (H.iget_type(obj) == ISOSURF_H5I_DATASET) {
        if (l->count == l->cap) {
            size_t cap = l->cap ? 2 * l->cap : 16;
            isosurf_dataset_info *items = realloc(l->items, cap * sizeof *items);
            if (!items) {
                l->failed = 1;
                H.oclose(obj);
                return 1; /* stops the visit */
            }
            l->items = items;
            l->cap = cap;
        }
        isosurf_dataset_info *d = &l->items[l->count++];
        memset(d, 0, sizeof *d);
        snprintf(d->path, sizeof d->path, "/%s", name);
        describe(obj, d);
    }
    H.oclose(obj);
    return 0;
}

isosurf_status isosurf_list_datasets(const char *path, isosurf_dataset_info **list,
                                     size_t *count, isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL && list != NULL && count != NULL, err);
    *list = NULL;
    *count = 0;
    isosurf_status st = load_library(path, err);
    if (st)
        return st;
    char file[ISOSURF_VOL_PATH_MAX], why[320];
    const char *member;
    isosurf__vol_split_member(path, file, sizeof file, &member);
    info_list l = {0};
    isosurf__hdf5_lock();
    hid_t f = H.fopen(file, ISOSURF_H5F_ACC_RDONLY, ISOSURF_H5P_DEFAULT);
    if (f < 0)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: not a readable HDF5 file (%s)", file,
                           h5_why(why));
    else {
        H.lvisit(f, 0, 0, list_info, &l);
        H.eclear2(ISOSURF_H5E_DEFAULT);
        H.fclose(f);
    }
    isosurf__hdf5_unlock();
    if (!st && l.failed)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory listing datasets", path);
    if (st) {
        free(l.items);
        return st;
    }
    *list = l.items;
    *count = l.count;
    return ISOSURF_OK;
}

void isosurf_dataset_list_free(isosurf_dataset_info *list)
{
    free(list);
}
