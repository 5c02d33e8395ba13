/*
 * netcdf.c - NetCDF-3/4 variables and Zarr v2 arrays as volumes, through
 * libnetcdf (netcdf_lib.h, loaded on first use; netCDF-C 4.9 reads Zarr
 * directory stores through NCZarr): isosurf__netcdf_read and the volume
 * source that reads plane ranges with nc_get_vara (volume_source.h).
 *
 * The variable is options->dataset (--var), else the file's only 3-D
 * numeric variable that is not a coordinate variable. Axis order is the
 * variable's, C order: dims (d0, d1, d2) are nz = d0, ny = d1, nx = d2, as
 * xarray and netCDF4-python write them. CF conventions (CF 1.10 s. 5, 8.1):
 *   - a coordinate variable (1-D, named as its dimension) gives the axis's
 *     spacing (the uniform step) and origin (its first value); one that is
 *     not uniform (a step more than 1e-5 of the mean step off), or that does
 *     not increase, is an error naming it; no coordinate variable: 1 and 0.
 *   - _FillValue and missing_value: those samples become NaN (so they are
 *     outside every level); the samples are then read as f32 (types up to 16
 *     bits, f32) or f64.
 *   - scale_factor and add_offset: the view's value scale and offset (as
 *     NIfTI's scl_slope/scl_inter), so levels are in unpacked units.
 * A Zarr store is a folder ending in .zarr: opened as
 * "file:///ABS/STORE.zarr#mode=zarr,file".
 */
#define _DEFAULT_SOURCE /* realpath, PATH_MAX */
#include "netcdf_lib.h"
#include "volume_source.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N isosurf__netcdf

typedef struct nc_volume {
    int ncid, open;
    int varid;
    const char *path;
    char file[ISOSURF_VOL_PATH_MAX]; /* the file or store without ":VARIABLE" */
    char name[ISOSURF_NC_MAX_NAME + 1];
    int nctype;
    size_t dims[3]; /* x, y, z */
    isosurf_dtype dtype;
    double spacing[3], origin[3];
    double scale, offset;
    int has_fill[2];
    double fill[2]; /* _FillValue, missing_value */
    size_t chunk_z;
    int four_d;   /* dims (t, z, y, x) */
    size_t steps; /* time steps (1 for 3-D) */
} nc_volume;

static isosurf_status nc_fail(const nc_volume *v, int rc, const char *what, isosurf_error *err)
{
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: %s%s%s: %s", v->path,
                         v->name[0] ? "variable " : "", v->name, what, N.strerror(rc));
}

/* The sample type a variable is read as; -1 for text. */
static int read_type(int nctype, int with_fill)
{
    static const int plain[] = {-1, ISOSURF_I8, -1, ISOSURF_I16, ISOSURF_I32, ISOSURF_F32,
                                ISOSURF_F64, ISOSURF_U8, ISOSURF_U16, ISOSURF_U32, ISOSURF_F64,
                                ISOSURF_F64};
    if (nctype < 1 || nctype > ISOSURF_NC_UINT64 || nctype == ISOSURF_NC_CHAR)
        return -1;
    if (!with_fill)
        return plain[nctype];
    int small = nctype == ISOSURF_NC_BYTE || nctype == ISOSURF_NC_UBYTE ||
                nctype == ISOSURF_NC_SHORT || nctype == ISOSURF_NC_USHORT ||
                nctype == ISOSURF_NC_FLOAT;
    return small ? ISOSURF_F32 : ISOSURF_F64;
}

/* A numeric attribute of one value; 1 when present. */
static int att_double(int ncid, int varid, const char *name, double *value)
{
    int type;
    size_t len;
    if (N.inq_att(ncid, varid, name, &type, &len) != 0 || len < 1 || type == ISOSURF_NC_CHAR ||
        type == ISOSURF_NC_STRING)
        return 0;
    double vals[16];
    if (len > 16 || N.get_att_double(ncid, varid, name, vals) != 0)
        return 0;
    *value = vals[0];
    return 1;
}

/* 1 if variable `varid` is a coordinate variable (1-D, named as its dim). */
static int is_coordinate(int ncid, int varid)
{
    int nd = 0, dim;
    char vname[ISOSURF_NC_MAX_NAME + 1], dname[ISOSURF_NC_MAX_NAME + 1];
    if (N.inq_varndims(ncid, varid, &nd) || nd != 1 || N.inq_vardimid(ncid, varid, &dim) ||
        N.inq_varname(ncid, varid, vname) || N.inq_dimname(ncid, dim, dname))
        return 0;
    return strcmp(vname, dname) == 0;
}

static isosurf_status pick_variable(nc_volume *v, const char *named, isosurf_error *err)
{
    int nvars = 0, count = 0;
    char list[400] = "";
    N.inq_nvars(v->ncid, &nvars);
    for (int i = 0; i < nvars; i++) {
        char name[ISOSURF_NC_MAX_NAME + 1];
        int nd = 0, type = 0;
        if (N.inq_varname(v->ncid, i, name) || N.inq_varndims(v->ncid, i, &nd) ||
            N.inq_vartype(v->ncid, i, &type))
            continue;
        size_t used = strlen(list);
        if (used + strlen(name) + 8 < sizeof list)
            snprintf(list + used, sizeof list - used, "%s%s", used ? ", " : "", name);
        if ((nd == 3 || nd == 4) && read_type(type, 0) >= 0 && !is_coordinate(v->ncid, i)) {
            count++;
            if (!named)
                v->varid = i;
        }
    }
    if (named) {
        snprintf(v->name, sizeof v->name, "%s", named);
        int rc = N.inq_varid(v->ncid, named, &v->varid);
        ISOSURF_RETURN_IF(rc != 0, err, ISOSURF_ERR_FORMAT, "%s: no variable %s (variables: %s)",
                          v->path, named, list[0] ? list : "none");
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(count == 0, err, ISOSURF_ERR_FORMAT,
                      "%s: no 3-D numeric variable (variables: %s)%s", v->path,
                      list[0] ? list : "none",
                      isosurf__vol_ends_with(v->path, ".zarr")
                          ? "; a Zarr store is read as a group of arrays (as xarray and "
                            "zarr.open_group write it), not as one array at its root"
                          : "");
    ISOSURF_RETURN_IF(count > 1, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: %d 3-D variables; name one with --var (variables: %s)", v->path, count,
                      list);
    N.inq_varname(v->ncid, v->varid, v->name);
    return ISOSURF_OK;
}

/* Spacing and origin of axis a (dimension `dim`) from its coordinate
 * variable, when it has one. */
static isosurf_status read_coordinate(nc_volume *v, int dim, int a, isosurf_error *err)
{
    char dname[ISOSURF_NC_MAX_NAME + 1];
    int cv, nd = 0, cdim = -1;
    v->spacing[a] = 1;
    v->origin[a] = 0;
    if (N.inq_dimname(v->ncid, dim, dname) || N.inq_varid(v->ncid, dname, &cv) ||
        N.inq_varndims(v->ncid, cv, &nd) || nd != 1 || N.inq_vardimid(v->ncid, cv, &cdim) ||
        cdim != dim)
        return ISOSURF_OK;
    size_t n = v->dims[a], start = 0;
    double *c = malloc(n * sizeof *c);
    ISOSURF_RETURN_IF(!c, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", v->path);
    int rc = N.get_vara_double(v->ncid, cv, &start, &n, c);
    if (rc) {
        free(c);
        return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: coordinate variable %s: %s", v->path,
                             dname, N.strerror(rc));
    }
    isosurf_status st = ISOSURF_OK;
    double step = n > 1 ? (c[n - 1] - c[0]) / (double)(n - 1) : 1;
    if (!(isfinite(c[0]) && isfinite(step)) || (n > 1 && !(step > 0)))
        st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                           "%s: coordinate variable %s does not increase (%g to %g); isosurf "
                           "reads increasing coordinates only",
                           v->path, dname, c[0], c[n - 1]);
    for (size_t i = 1; !st && i < n; i++)
        if (!(fabs((c[i] - c[i - 1]) - step) <= 1e-5 * fabs(step)))
            st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                               "%s: coordinate variable %s is not uniform: step %g between %zu "
                               "and %zu, %g on average; isosurf reads regular grids only",
                               v->path, dname, c[i] - c[i - 1], i - 1, i, step);
    if (!st) {
        v->spacing[a] = step;
        v->origin[a] = c[0];
    }
    free(c);
    return st;
}

static void nc_close_volume(nc_volume *v)
{
    if (v->open)
        N.close(v->ncid);
    v->open = 0;
}

/* netcdf_lib.h */
void isosurf__netcdf_open_name(const char *path, char *out, size_t size)
{
    if (isosurf__vol_ends_with(path, ".zarr") || isosurf__vol_ends_with(path, ".zarr/")) {
        char abs[PATH_MAX];
        if (realpath(path, abs)) {
            snprintf(out, size, "file://%s#mode=zarr,file", abs);
            return;
        }
    }
    snprintf(out, size, "%s", path);
}

/* NetCDF-3 (classic, 64-bit offset, CDF-5) reads past the end of a file
 * cut short as fill values, without an error: such a file must at least
 * hold the variable's stored bytes (a lower bound; the header's own offsets
 * are not exposed by the library). */
static isosurf_status classic_size_check(const nc_volume *v, isosurf_error *err)
{
    FILE *fp = fopen(v->file, "rb");
    if (!fp)
        return ISOSURF_OK; /* a Zarr folder, or a URL */
    unsigned char magic[4] = {0};
    size_t got = fread(magic, 1, 4, fp);
    long long size = fseeko(fp, 0, SEEK_END) == 0 ? (long long)ftello(fp) : -1;
    fclose(fp);
    if (got < 4 || !isosurf__netcdf_sniff(magic, got) || size < 0)
        return ISOSURF_OK;
    static const size_t bytes_of[] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
    double need = (double)v->steps * (double)v->dims[0] * (double)v->dims[1] * (double)v->dims[2] *
                  (double)bytes_of[v->nctype <= ISOSURF_NC_UINT64 ? v->nctype : 0];
    ISOSURF_RETURN_IF(need + 32 > (double)size, err, ISOSURF_ERR_FORMAT,
                      "%s: variable %s needs %.0f bytes but the file has %lld (cut short?)",
                      v->path, v->name, need, size);
    return ISOSURF_OK;
}

/* netcdf_lib.h */
int isosurf__zarr_compressor(const char *file, const char *var, char *codec, size_t size)
{
    if (!isosurf__vol_ends_with(file, ".zarr"))
        return 0;
    char meta[PATH_MAX + 300], text[8192];
    snprintf(meta, sizeof meta, "%s/%s/.zarray", file, var);
    FILE *fp = fopen(meta, "rb");
    if (!fp)
        return 0;
    size_t n = fread(text, 1, sizeof text - 1, fp);
    fclose(fp);
    text[n] = '\0';
    const char *key = strstr(text, "\"compressor\"");
    if (!key)
        return 0;
    const char *c = key + strlen("\"compressor\"");
    while (*c == ' ' || *c == '\t' || *c == '\n' || *c == '\r' || *c == ':')
        c++;
    if (strncmp(c, "null", 4) == 0)
        return 0;
    const char *id = strstr(c, "\"id\"");
    char found[32] = "?";
    if (id && sscanf(id, "\"id\"%*[ \t\r\n:]\"%31[^\"]\"", found) != 1)
        snprintf(found, sizeof found, "?");
    snprintf(codec, size, "%s", found);
    return 1;
}

/* Zarr: libnetcdf decodes compressed Zarr chunks only through NCZarr's
 * filter plugins (HDF5_PLUGIN_PATH), and 4.9.0 without them reads garbage
 * or crashes: such an array is refused unless HDF5_PLUGIN_PATH is set. */
static isosurf_status zarr_codec_check(const nc_volume *v, isosurf_error *err)
{
    char codec[32];
    if (getenv("HDF5_PLUGIN_PATH") || !isosurf__zarr_compressor(v->file, v->name, codec,
                                                                  sizeof codec))
        return ISOSURF_OK;
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                         "%s: variable %s: Zarr compressor %s: this libnetcdf decodes "
                         "compressed Zarr chunks only with NCZarr's filter plugins "
                         "(HDF5_PLUGIN_PATH); write the store uncompressed, or as NetCDF-4 "
                         "or HDF5",
                         v->path, v->name, codec);
}

/* Opens the file and its variable and checks it (lock held). */
static isosurf_status nc_open_volume(const char *path, const isosurf_read_options *o,
                                     nc_volume *v, isosurf_error *err)
{
    char name[PATH_MAX + 64];
    const char *member = NULL;
    memset(v, 0, sizeof *v);
    v->path = path;
    isosurf__vol_split_member(path, v->file, sizeof v->file, &member);
    isosurf__netcdf_open_name(v->file, name, sizeof name);
    int rc = N.open(name, ISOSURF_NC_NOWRITE, &v->ncid);
    ISOSURF_RETURN_IF(rc != 0, err, ISOSURF_ERR_FORMAT, "%s: not a readable NetCDF file or Zarr "
                      "store (%s)", path, N.strerror(rc));
    v->open = 1;
    isosurf_status st = pick_variable(v, o->dataset ? o->dataset : member, err);
    if (!st)
        st = zarr_codec_check(v, err);
    if (st)
        return st;
    int nd = 0, dimids[ISOSURF_NC_MAX_DIMS];
    if ((rc = N.inq_varndims(v->ncid, v->varid, &nd)) || (rc = N.inq_vartype(v->ncid, v->varid,
                                                                             &v->nctype)))
        return nc_fail(v, rc, "", err);
    ISOSURF_RETURN_IF(read_type(v->nctype, 0) < 0, err, ISOSURF_ERR_FORMAT,
                      "%s: variable %s: its type is text, not numbers", path, v->name);
    ISOSURF_RETURN_IF(nd != 3 && nd != 4, err, ISOSURF_ERR_FORMAT,
                      "%s: variable %s has %d dimensions; a volume needs 3 (z, y, x), or 4 (t, "
                      "z, y, x) with a time step",
                      path, v->name, nd);
    if ((rc = N.inq_vardimid(v->ncid, v->varid, dimids)))
        return nc_fail(v, rc, "", err);
    v->four_d = nd == 4;
    v->steps = 1;
    if (v->four_d && (rc = N.inq_dimlen(v->ncid, dimids[0], &v->steps)))
        return nc_fail(v, rc, "", err);
    char label[ISOSURF_NC_MAX_NAME + 16];
    snprintf(label, sizeof label, "variable %s", v->name);
    if ((st = isosurf__vol_time_check(path, label, v->four_d, v->steps, o, err)))
        return st;
    int *spatial = dimids + v->four_d;
    for (int a = 0; a < 3; a++) {
        size_t len = 0;
        if ((rc = N.inq_dimlen(v->ncid, spatial[2 - a], &len)))
            return nc_fail(v, rc, "", err);
        ISOSURF_RETURN_IF(len == 0, err, ISOSURF_ERR_FORMAT,
                          "%s: variable %s: dimension %d has length 0", path, v->name,
                          2 - a + v->four_d);
        v->dims[a] = len;
    }
    for (int a = 0; a < 3 && !st; a++)
        st = read_coordinate(v, spatial[2 - a], a, err);
    if (st)
        return st;
    v->has_fill[0] = att_double(v->ncid, v->varid, "_FillValue", &v->fill[0]);
    v->has_fill[1] = att_double(v->ncid, v->varid, "missing_value", &v->fill[1]);
    v->dtype = (isosurf_dtype)read_type(v->nctype, v->has_fill[0] || v->has_fill[1]);
    v->scale = 1;
    v->offset = 0;
    att_double(v->ncid, v->varid, "scale_factor", &v->scale);
    att_double(v->ncid, v->varid, "add_offset", &v->offset);
    ISOSURF_RETURN_IF(!(isfinite(v->scale) && v->scale != 0 && isfinite(v->offset)), err,
                      ISOSURF_ERR_FORMAT,
                      "%s: variable %s: scale_factor %g / add_offset %g are not usable", path,
                      v->name, v->scale, v->offset);
    if ((st = classic_size_check(v, err)) != ISOSURF_OK)
        return st;
    int storage = -1;
    size_t chunks[ISOSURF_NC_MAX_DIMS];
    if (N.inq_var_chunking(v->ncid, v->varid, &storage, chunks) == 0 &&
        storage == ISOSURF_NC_CHUNKED)
        v->chunk_z = chunks[v->four_d];
    return ISOSURF_OK;
}

/* Planes [p0, p1) of step t into dst, fill values as NaN (lock held). */
static isosurf_status nc_read_planes(nc_volume *v, size_t t, size_t p0, size_t p1, void *dst,
                                     isosurf_error *err)
{
    size_t start4[4] = {t, p0, 0, 0}, count4[4] = {1, p1 - p0, v->dims[1], v->dims[0]};
    size_t *start = v->four_d ? start4 : start4 + 1, *count = v->four_d ? count4 : count4 + 1;
    size_t n = (p1 - p0) * v->dims[1] * v->dims[0];
    int rc;
    if (v->dtype == ISOSURF_F32 && (v->has_fill[0] || v->has_fill[1]))
        rc = N.get_vara_float(v->ncid, v->varid, start, count, dst);
    else if (v->dtype == ISOSURF_F64 && v->nctype != ISOSURF_NC_DOUBLE)
        rc = N.get_vara_double(v->ncid, v->varid, start, count, dst);
    else
        rc = N.get_vara(v->ncid, v->varid, start, count, dst); /* the stored type */
    if (rc)
        return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: variable %s: cannot read planes "
                             "%zu..%zu%s (%s)", v->path, v->name, p0, p1 - 1,
                             v->four_d ? " of a time step" : "", N.strerror(rc));
    for (int k = 0; k < 2; k++) {
        if (!v->has_fill[k])
            continue;
        if (v->dtype == ISOSURF_F32) {
            float *s = dst, f = (float)v->fill[k];
            for (size_t i = 0; i < n; i++)
                if (s[i] == f)
                    s[i] = NAN;
        } else {
            double *s = dst, f = v->fill[k];
            for (size_t i = 0; i < n; i++)
                if (s[i] == f)
                    s[i] = NAN;
        }
    }
    return ISOSURF_OK;
}

static void set_geometry(const nc_volume *v, isosurf_volume_data *out)
{
    isosurf_volume_init(&out->view, out->data, v->dtype, v->dims[0], v->dims[1], v->dims[2]);
    for (int a = 0; a < 3; a++) {
        out->view.spacing[a] = v->spacing[a];
        out->view.origin[a] = v->origin[a];
    }
    out->view.value_scale = v->scale;
    out->view.value_offset = v->offset;
}

static isosurf_status load_library(const char *path, isosurf_error *err)
{
    char why[512];
    ISOSURF_RETURN_IF(!isosurf__netcdf_load(why, sizeof why), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: NetCDF support did not load (%s)", path, why);
    return ISOSURF_OK;
}

isosurf_status isosurf__netcdf_read(const char *path, const isosurf_read_options *o,
                                   isosurf_volume_data *out, isosurf_error *err)
{
    return isosurf__vol_read_through_source(path, o, isosurf__netcdf_source_open, out, err);
}

static isosurf_status source_read(isosurf_volume_source *s, size_t p0, size_t p1, void *dst,
                                  isosurf_error *err)
{
    isosurf__netcdf_lock();
    isosurf_status st = nc_read_planes(s->impl, s->time, p0, p1, dst, err);
    isosurf__netcdf_unlock();
    return st;
}

static void source_close(isosurf_volume_source *s)
{
    isosurf__netcdf_lock();
    nc_close_volume(s->impl);
    isosurf__netcdf_unlock();
    isosurf__free(&s->allocator, s->impl);
    s->impl = NULL;
}

isosurf_status isosurf__netcdf_source_open(const char *path, const isosurf_read_options *o,
                                          isosurf_volume_source *s, isosurf_error *err)
{
    isosurf_status st = load_library(path, err);
    if (st)
        return st;
    nc_volume *v = isosurf__calloc(&s->allocator, 1, sizeof *v);
    ISOSURF_RETURN_IF(!v, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    isosurf__netcdf_lock();
    st = nc_open_volume(path, o, v, err);
    if (st)
        nc_close_volume(v);
    isosurf__netcdf_unlock();
    if (st) {
        isosurf__free(&s->allocator, v);
        return st;
    }
    set_geometry(v, &s->geometry);
    s->geometry.view.data = NULL;
    s->align = v->chunk_z;
    snprintf(s->label, sizeof s->label, "variable %s", v->name);
    s->time_steps = v->four_d ? v->steps : 0;
    s->read = source_read;
    s->close = source_close;
    s->impl = v;
    return ISOSURF_OK;
}

int isosurf__netcdf_sniff(const unsigned char *head, size_t n)
{
    return n >= 4 && memcmp(head, "CDF", 3) == 0 && (head[3] == 1 || head[3] == 2 || head[3] == 5);
}
