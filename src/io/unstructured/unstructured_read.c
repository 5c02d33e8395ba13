/*
 * unstructured_read.c - isosurf_read_unstructured and its helpers
 * (isosurf.h): the reader of the file's kind (vtu.c, vtk_unstructured.c,
 * msh.c), then the cells of dimension below 3 (vertices, lines, triangles,
 * quadrilaterals: a mesh's boundary and its marks, which hold no volume)
 * dropped with their cell data, and the grid checked
 * (isosurf_unstructured_validate) with the file's name in front of the
 * message.
 */
#include "unstructured_formats.h"
#include "volume_formats.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* VTK's linear and quadratic cells of dimension 0, 1 and 2. */
static int low_dimension(unsigned type)
{
    return (type >= 1 && type <= 9) || (type >= 21 && type <= 23) || type == 28 || type == 30;
}

isosurf_unstructured_array *isosurf__ugrid_add_array(isosurf_unstructured_data *out,
                                                     const char *name, size_t components,
                                                     size_t tuples, int cell_data)
{
    const isosurf_allocator *a = &out->allocator;
    if (components && tuples > SIZE_MAX / sizeof(double) / components)
        return NULL;
    isosurf_unstructured_array *arrays = isosurf__alloc(a, (out->array_count + 1) * sizeof *arrays);
    if (!arrays)
        return NULL;
    if (out->array_count)
        memcpy(arrays, out->arrays, out->array_count * sizeof *arrays);
    isosurf__free(a, out->arrays);
    out->arrays = arrays;
    isosurf_unstructured_array *r = &arrays[out->array_count];
    memset(r, 0, sizeof *r);
    snprintf(r->name, sizeof r->name, "%s", name);
    r->components = components;
    r->tuple_count = tuples;
    r->cell_data = cell_data;
    size_t n = tuples * components;
    r->data = isosurf__alloc(a, (n ? n : 1) * sizeof(double));
    if (!r->data)
        return NULL;
    out->array_count++;
    return r;
}

/* Drops the cells of dimension below 3 and their tuples of cell data. */
static void drop_low_cells(isosurf_unstructured_data *d)
{
    size_t cells = d->grid.cell_count, kept = 0, at = 0;
    for (size_t c = 0; c < cells; c++) {
        if (low_dimension(d->cell_types[c]))
            continue;
        int64_t begin = d->offsets[c], n = d->offsets[c + 1] - begin;
        memmove(d->connectivity + at, d->connectivity + begin, (size_t)n * sizeof(int64_t));
        d->cell_types[kept] = d->cell_types[c];
        for (size_t k = 0; k < d->array_count; k++) {
            isosurf_unstructured_array *A = &d->arrays[k];
            if (A->cell_data)
                memmove(A->data + kept * A->components, A->data + c * A->components,
                        A->components * sizeof(double));
        }
        d->offsets[kept] = (int64_t)at;
        at += (size_t)n;
        kept++;
    }
    d->offsets[kept] = (int64_t)at;
    for (size_t k = 0; k < d->array_count; k++)
        if (d->arrays[k].cell_data)
            d->arrays[k].tuple_count = kept;
    d->grid.cell_count = kept;
}

static const char *kind_of(const char *path)
{
    if (isosurf__vol_ends_with(path, ".vtu"))
        return "vtu";
    if (isosurf__vol_ends_with(path, ".msh"))
        return "msh";
    if (isosurf__vol_ends_with(path, ".vtk") && isosurf__vtk_ugrid_sniff(path))
        return "vtk";
    return NULL;
}

int isosurf_unstructured_sniff(const char *path)
{
    return path && kind_of(path) != NULL;
}

isosurf_status isosurf_read_unstructured(const char *path, const isosurf_allocator *allocator,
                                         isosurf_unstructured_data *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(path && out, err);
    memset(out, 0, sizeof *out);
    out->allocator = isosurf__allocator_resolve(allocator);
    const char *kind = kind_of(path);
    ISOSURF_RETURN_IF(!kind, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: not an unstructured grid (.vtu, .msh, or .vtk with DATASET "
                      "UNSTRUCTURED_GRID)",
                      path);
    out->format = kind;
    isosurf_status st = kind[1] == 't' && kind[2] == 'u' ? isosurf__vtu_read(path, out, err)
                        : kind[0] == 'm'                 ? isosurf__msh_read(path, out, err)
                                                         : isosurf__vtk_ugrid_read(path, out, err);
    if (st)
        return st;
    drop_low_cells(out);
    out->grid.points = out->points;
    out->grid.cell_types = out->cell_types;
    out->grid.offsets = out->offsets;
    out->grid.connectivity = out->connectivity;
    isosurf_error inner = {0};
    st = isosurf_unstructured_validate(&out->grid, &inner);
    if (st)
        return isosurf__fail(err, st, "%s: %s", path, inner.message);
    return ISOSURF_OK;
}

const isosurf_unstructured_array *
isosurf_unstructured_find_array(const isosurf_unstructured_data *data, const char *name)
{
    if (!data)
        return NULL;
    for (size_t k = 0; k < data->array_count; k++) {
        const isosurf_unstructured_array *A = &data->arrays[k];
        if (name ? strcmp(A->name, name) == 0 : !A->cell_data && A->components == 1)
            return A;
    }
    return NULL;
}

isosurf_status isosurf_unstructured_cell_to_point(const isosurf_unstructured_data *data,
                                                  const isosurf_unstructured_array *cells,
                                                  double *values, isosurf_error *err)
{
    ISOSURF_REQUIRE(data && cells && values, err);
    ISOSURF_RETURN_IF(!cells->cell_data || cells->components != 1, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "cell_to_point: '%s' is not a one-component cell array", cells->name);
    const isosurf_unstructured_grid *g = &data->grid;
    uint32_t *count =
        isosurf__calloc(&data->allocator, g->point_count ? g->point_count : 1, sizeof *count);
    ISOSURF_RETURN_IF(!count, err, ISOSURF_ERR_NO_MEMORY, "cell_to_point: out of memory");
    for (size_t p = 0; p < g->point_count; p++)
        values[p] = 0;
    for (size_t c = 0; c < g->cell_count; c++)
        for (int64_t i = g->offsets[c]; i < g->offsets[c + 1]; i++) {
            values[g->connectivity[i]] += cells->data[c];
            count[g->connectivity[i]]++;
        }
    for (size_t p = 0; p < g->point_count; p++)
        values[p] = count[p] ? values[p] / count[p] : NAN;
    isosurf__free(&data->allocator, count);
    return ISOSURF_OK;
}

void isosurf_unstructured_data_free(isosurf_unstructured_data *d)
{
    if (!d)
        return;
    const isosurf_allocator *a = &d->allocator;
    if (a->free) {
        isosurf__free(a, d->points);
        isosurf__free(a, d->cell_types);
        isosurf__free(a, d->offsets);
        isosurf__free(a, d->connectivity);
        for (size_t k = 0; k < d->array_count; k++)
            isosurf__free(a, d->arrays[k].data);
        isosurf__free(a, d->arrays);
    }
    memset(d, 0, sizeof *d);
}
