/*
 * volume_attribute.c - isosurf_mesh_add_volume_attribute (isosurf.h): a
 * second volume of the extracted grid sampled at the mesh's vertices, as a
 * named per-vertex attribute (extract --attribute-volume).
 *
 * A vertex of mc, mc33 or mt on a grid edge lies on that edge up to the
 * float rounding of its position: its index coordinates within SNAP of an
 * integer are taken as that integer, so the trilinear mix below is the
 * linear one along the edge, with the vertex position's weight. Vertices
 * elsewhere (mc33's inside cells, sn, dc, mt's on cell diagonals) get the
 * trilinear interpolant of their cell. Corners of weight 0 are skipped, so
 * a NaN sample off the vertex's edge does not reach it.
 */
#include "common.h"

#include <math.h>
#include <string.h>

#define SNAP 1e-4 /* of a cell: far above float rounding, below any cut */

/* The trilinear mix of `values` at index coordinates u (clamped in). */
static double sample_at(const isosurf_volume *values, const double u[3])
{
    size_t lo[3];
    double f[3];
    for (int a = 0; a < 3; a++) {
        double hi = (double)(values->dims[a] - 1), x = u[a];
        x = !(x >= 0) ? 0 : x > hi ? hi : x; /* NaN too: no index from it */
        double r = floor(x + 0.5);
        if (fabs(x - r) < SNAP)
            x = r;
        double fl = floor(x);
        lo[a] = (size_t)fl;
        f[a] = x - fl;
        if (lo[a] + 1 >= values->dims[a] && f[a] == 0 && lo[a] > 0) {
            lo[a]--; /* the last sample: the cell below, weight 1 on its top */
            f[a] = 1;
        }
    }
    double sum = 0;
    for (int c = 0; c < 8; c++) {
        double w = 1;
        size_t at[3];
        for (int a = 0; a < 3; a++) {
            int up = (c >> a) & 1;
            w *= up ? f[a] : 1 - f[a];
            at[a] = lo[a] + (size_t)up;
        }
        if (w != 0)
            sum += w * isosurf_volume_sample(values, at[0], at[1], at[2]);
    }
    return sum;
}

static double spacing_of(const isosurf_volume *v, int a)
{
    return v->spacing[a] > 0 ? v->spacing[a] : 1.0; /* zero spacing means 1 */
}

isosurf_status isosurf_mesh_add_volume_attribute(isosurf_mesh *mesh, const isosurf_volume *grid,
                                                 const isosurf_volume *values, const char *name,
                                                 int threads, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh && grid && values && name, err);
    ISOSURF_REQUIRE(mesh->positions || !mesh->vertex_count, err);
    size_t len = strlen(name);
    ISOSURF_RETURN_IF(len == 0 || len >= 64, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "attribute name: 1 to 63 bytes, got %zu", len);
    isosurf_status st = isosurf_volume_validate(values, err);
    if (st)
        return st;
    for (int a = 0; a < 3; a++) {
        ISOSURF_RETURN_IF(values->dims[a] != grid->dims[a], err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "attribute '%s': the volume is %zu x %zu x %zu samples, the extracted "
                          "grid %zu x %zu x %zu",
                          name, values->dims[0], values->dims[1], values->dims[2], grid->dims[0],
                          grid->dims[1], grid->dims[2]);
        double s = spacing_of(values, a), g = spacing_of(grid, a);
        ISOSURF_RETURN_IF(fabs(s - g) > 1e-9 * fabs(g) ||
                              fabs(values->origin[a] - grid->origin[a]) > 1e-9 * g,
                          err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "attribute '%s': the volume's spacing (%g, %g, %g) and origin (%g, %g, "
                          "%g) are not the extracted grid's (%g, %g, %g) and (%g, %g, %g)",
                          name, spacing_of(values, 0), spacing_of(values, 1),
                          spacing_of(values, 2), values->origin[0], values->origin[1],
                          values->origin[2], spacing_of(grid, 0), spacing_of(grid, 1),
                          spacing_of(grid, 2), grid->origin[0], grid->origin[1], grid->origin[2]);
    }
    for (size_t i = 0; i < mesh->attribute_count; i++)
        ISOSURF_RETURN_IF(strcmp(mesh->attributes[i].name, name) == 0, err,
                          ISOSURF_ERR_INVALID_ARGUMENT, "attribute '%s': the mesh has one",
                          name);
    isosurf_allocator alloc = isosurf__allocator_resolve(&mesh->allocator);
    float *out = isosurf__alloc(&alloc, (mesh->vertex_count ? mesh->vertex_count : 1) *
                                            sizeof(float));
    isosurf_vertex_attribute *list =
        isosurf__alloc(&alloc, (mesh->attribute_count + 1) * sizeof *list);
    if (!out || !list) {
        isosurf__free(&alloc, out);
        isosurf__free(&alloc, list);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "attribute '%s': out of memory", name);
    }
    long long nv = (long long)mesh->vertex_count;
    const float *pos = mesh->positions;
    (void)threads;
#pragma omp parallel for schedule(static) num_threads(isosurf_thread_count(threads))
    for (long long v = 0; v < nv; v++) {
        double u[3];
        for (int a = 0; a < 3; a++)
            u[a] = ((double)pos[3 * v + a] - grid->origin[a]) / spacing_of(grid, a);
        out[v] = (float)sample_at(values, u);
    }
    if (mesh->attribute_count)
        memcpy(list, mesh->attributes, mesh->attribute_count * sizeof *list);
    isosurf_vertex_attribute *a = &list[mesh->attribute_count];
    memset(a, 0, sizeof *a);
    memcpy(a->name, name, len + 1);
    a->components = 1;
    a->values = out;
    isosurf__free(&alloc, mesh->attributes);
    mesh->attributes = list;
    mesh->attribute_count++;
    return ISOSURF_OK;
}
