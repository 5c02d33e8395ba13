/*
 * netcdf_info.c - isosurf_list_variables: every variable of a NetCDF file or
 * Zarr store with its dims (and their names), stored type, chunks,
 * compression (NetCDF-4's shuffle and zlib level; a Zarr array's compressor
 * from its .zarray, as libnetcdf 4.9.0 does not report it), attributes, and
 * whether isosurf reads it as a volume or a time series.
 */
#define _DEFAULT_SOURCE /* PATH_MAX */
#include "netcdf_lib.h"
#include "volume_formats.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N isosurf__netcdf

static const char *type_name(int t)
{
    static const char *const names[] = {"other", "i8",  "text", "i16", "i32", "f32", "f64",
                                        "u8",    "u16", "u32",  "i64", "u64", "string"};
    return t >= 1 && t <= ISOSURF_NC_STRING ? names[t] : "other";
}

static void describe_attribute(int ncid, int varid, const char *name, isosurf_variable_info *d)
{
    int k = d->attribute_count, type = 0;
    size_t len = 0;
    if (k >= ISOSURF_VARIABLE_MAX_ATTRIBUTES || N.inq_att(ncid, varid, name, &type, &len))
        return;
    snprintf(d->attribute_names[k], sizeof d->attribute_names[k], "%.63s", name);
    char *out = d->attribute_values[k];
    size_t cap = sizeof d->attribute_values[k];
    out[0] = '\0';
    if (type == ISOSURF_NC_CHAR) {
        char *text = malloc(len + 1);
        if (!text)
            return;
        if (N.get_att_text(ncid, varid, name, text) == 0) {
            text[len] = '\0';
            snprintf(out, cap, "%s", text);
        }
        free(text);
    } else if (type == ISOSURF_NC_STRING) {
        snprintf(out, cap, "(string)");
    } else {
        double *v = malloc((len ? len : 1) * sizeof *v);
        if (!v)
            return;
        if (N.get_att_double(ncid, varid, name, v) == 0)
            for (size_t i = 0; i < len && i < 8; i++) {
                size_t used = strlen(out);
                snprintf(out + used, cap - used, "%s%.17g", i ? ", " : "", v[i]);
            }
        free(v);
        d->attribute_numeric[k] = 1;
    }
    d->attribute_count = k + 1;
}

static void describe(int ncid, int varid, const char *file, isosurf_variable_info *d)
{
    int type = 0, dimids[ISOSURF_NC_MAX_DIMS], natts = 0;
    N.inq_varname(ncid, varid, d->name);
    N.inq_vartype(ncid, varid, &type);
    N.inq_varndims(ncid, varid, &d->rank);
    if (d->rank < 0 || d->rank > ISOSURF_NC_MAX_DIMS || N.inq_vardimid(ncid, varid, dimids))
        d->rank = 0;
    snprintf(d->dtype, sizeof d->dtype, "%s", type_name(type));
    for (int a = 0; a < d->rank && a < 8; a++) {
        char dname[ISOSURF_NC_MAX_NAME + 1] = "";
        N.inq_dimlen(ncid, dimids[a], &d->dims[a]);
        N.inq_dimname(ncid, dimids[a], dname);
        snprintf(d->dim_names[a], sizeof d->dim_names[a], "%.63s", dname);
    }
    d->coordinate = d->rank == 1 && strcmp(d->name, d->dim_names[0]) == 0;
    int numeric = type != ISOSURF_NC_CHAR && type != ISOSURF_NC_STRING && type >= 1 &&
                  type <= ISOSURF_NC_UINT64;
    d->readable = !numeric || d->coordinate ? 0 : d->rank == 3 ? 1 : d->rank == 4 ? 2 : 0;
    d->time_steps = d->readable == 2 ? d->dims[0] : 0;
    int storage = -1;
    size_t chunks[ISOSURF_NC_MAX_DIMS];
    if (d->rank && N.inq_var_chunking(ncid, varid, &storage, chunks) == 0 &&
        storage == ISOSURF_NC_CHUNKED)
        for (int a = 0; a < d->rank && a < 8; a++)
            d->chunk[a] = chunks[a];
    int shuffle = 0, deflate = 0, level = 0;
    char codec[32];
    if (isosurf__zarr_compressor(file, d->name, codec, sizeof codec))
        snprintf(d->compression, sizeof d->compression, "%s", codec);
    else if (N.inq_var_deflate(ncid, varid, &shuffle, &deflate, &level) == 0 && deflate)
        snprintf(d->compression, sizeof d->compression, "%szlib(%d)", shuffle ? "shuffle+" : "",
                 level);
    else if (shuffle)
        snprintf(d->compression, sizeof d->compression, "shuffle");
    if (N.inq_varnatts(ncid, varid, &natts))
        natts = 0;
    for (int i = 0; i < natts; i++) {
        char aname[ISOSURF_NC_MAX_NAME + 1];
        if (N.inq_attname(ncid, varid, i, aname) == 0)
            describe_attribute(ncid, varid, aname, d);
    }
}

isosurf_status isosurf_list_variables(const char *path, isosurf_variable_info **list,
                                      size_t *count, isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL && list != NULL && count != NULL, err);
    *list = NULL;
    *count = 0;
    char why[512];
    ISOSURF_RETURN_IF(!isosurf__netcdf_load(why, sizeof why), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: NetCDF support did not load (%s)", path, why);
    char file[ISOSURF_VOL_PATH_MAX], name[PATH_MAX + 64];
    const char *member;
    isosurf__vol_split_member(path, file, sizeof file, &member);
    isosurf__netcdf_open_name(file, name, sizeof name);
    isosurf_status st = ISOSURF_OK;
    int ncid, nvars = 0;
    isosurf_variable_info *items = NULL;
    isosurf__netcdf_lock();
    int rc = N.open(name, ISOSURF_NC_NOWRITE, &ncid);
    if (rc) {
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                           "%s: not a readable NetCDF file or Zarr store (%s)", path,
                           N.strerror(rc));
    } else {
        if (N.inq_nvars(ncid, &nvars) || nvars < 0)
            nvars = 0;
        items = calloc(nvars ? (size_t)nvars : 1, sizeof *items);
        if (!items)
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory listing variables",
                               path);
        for (int i = 0; items && i < nvars; i++)
            describe(ncid, i, file, &items[i]);
        N.close(ncid);
    }
    isosurf__netcdf_unlock();
    if (st)
        return st;
    *list = items;
    *count = (size_t)nvars;
    return ISOSURF_OK;
}

void isosurf_variable_list_free(isosurf_variable_info *list)
{
    free(list);
}
