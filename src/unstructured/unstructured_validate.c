/*
 * unstructured_validate.c - isosurf_unstructured_validate: an unstructured
 * grid's offsets, cell types, point indices, points and cell shapes, checked
 * before any cell is read (isosurf.h).
 *
 * A cell's volume is the sum of the six tetrahedra of its marching-cubes
 * corners around the diagonal from corner 0 to corner 7 (the Freudenthal
 * split; wedges and pyramids as hexahedra with collapsed edges), a
 * tetrahedron's its own: exact for cells with planar faces, and of the
 * right sign for any cell that is not folded.
 */
#include "unstructured_cells.h"

#include <math.h>

static const uint8_t kuhn[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                   {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};

static double tet_volume(const double *a, const double *b, const double *c, const double *d)
{
    double u[3], v[3], w[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        v[k] = c[k] - a[k];
        w[k] = d[k] - a[k];
    }
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
            u[2] * (v[0] * w[1] - v[1] * w[0])) /
           6.0;
}

/* The cell's volume and its longest edge. */
static void cell_measure(const isosurf_unstructured_grid *g, const ucell *cell, double *volume,
                         double *longest)
{
    const double *x[8];
    int corners = cell->is_tet ? 4 : 8, edges = cell->is_tet ? 6 : 12;
    for (int q = 0; q < corners; q++)
        x[q] = g->points + 3 * cell->node[q];
    double vol = 0, l2 = 0;
    if (cell->is_tet) {
        vol = tet_volume(x[0], x[1], x[2], x[3]);
    } else {
        for (int t = 0; t < 6; t++)
            vol += tet_volume(x[kuhn[t][0]], x[kuhn[t][1]], x[kuhn[t][2]], x[kuhn[t][3]]);
    }
    for (int e = 0; e < edges; e++) {
        int64_t a, b;
        isosurf__ucell_edge_nodes(cell, e, &a, &b);
        double d2 = 0;
        for (int k = 0; k < 3; k++) {
            double d = g->points[3 * a + k] - g->points[3 * b + k];
            d2 += d * d;
        }
        l2 = d2 > l2 ? d2 : l2;
    }
    *volume = vol;
    *longest = sqrt(l2);
}

isosurf_status isosurf_unstructured_validate(const isosurf_unstructured_grid *g, isosurf_error *err)
{
    ISOSURF_REQUIRE(g, err);
    ISOSURF_RETURN_IF((g->point_count && !g->points) ||
                          (g->cell_count && (!g->cell_types || !g->connectivity)) || !g->offsets,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "unstructured grid: points, cell_types, offsets or connectivity is NULL");
    ISOSURF_RETURN_IF(g->point_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "unstructured grid: %zu points, more than 2^32 - 1", g->point_count);
    for (size_t p = 0; p < g->point_count; p++)
        for (int k = 0; k < 3; k++)
            ISOSURF_RETURN_IF(!isfinite(g->points[3 * p + k]), err, ISOSURF_ERR_FORMAT,
                              "point %zu has a coordinate that is not finite (%g)", p,
                              g->points[3 * p + k]);
    ISOSURF_RETURN_IF(g->offsets[0] != 0, err, ISOSURF_ERR_FORMAT, "offsets[0] is %lld, not 0",
                      (long long)g->offsets[0]);
    for (size_t c = 0; c < g->cell_count; c++) {
        unsigned type = g->cell_types[c];
        int n = isosurf__ucell_node_count(type);
        ISOSURF_RETURN_IF(!n, err, ISOSURF_ERR_UNSUPPORTED,
                          "cell %zu has type %u: only tetra (10), hexahedron (12), wedge (13) "
                          "and pyramid (14) are read",
                          c, type);
        ISOSURF_RETURN_IF(g->offsets[c + 1] - g->offsets[c] != n, err, ISOSURF_ERR_FORMAT,
                          "cell %zu (%s) has %lld nodes, not %d", c, isosurf__ucell_type_name(type),
                          (long long)(g->offsets[c + 1] - g->offsets[c]), n);
        const int64_t *nodes = g->connectivity + g->offsets[c];
        for (int q = 0; q < n; q++)
            ISOSURF_RETURN_IF(
                nodes[q] < 0 || (uint64_t)nodes[q] >= g->point_count, err, ISOSURF_ERR_FORMAT,
                "cell %zu (%s): node %d is point %lld, out of range (%zu points)", c,
                isosurf__ucell_type_name(type), q, (long long)nodes[q], g->point_count);
    }
    /* The shapes, once every index is known to be good: the first bad cell
     * found on all cores (the smallest index, whatever the threads), then
     * its message. */
    long long cells = (long long)g->cell_count, first = cells;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (long long c = 0; c < cells; c++) {
        ucell cell = {0};
        isosurf__ucell_load(g, NULL, (size_t)c, 0, 0, &cell);
        double vol, longest;
        cell_measure(g, &cell, &vol, &longest);
        if (!(fabs(vol) > 1e-12 * longest * longest * longest) || vol < 0)
            first = c < first ? c : first;
    }
    if (first < cells) {
        size_t c = (size_t)first;
        ucell cell = {0};
        isosurf__ucell_load(g, NULL, c, 0, 0, &cell);
        double vol, longest;
        cell_measure(g, &cell, &vol, &longest);
        const char *name = isosurf__ucell_type_name(g->cell_types[c]);
        ISOSURF_RETURN_IF(!(fabs(vol) > 1e-12 * longest * longest * longest), err,
                          ISOSURF_ERR_FORMAT, "cell %zu (%s) is degenerate: volume %g", c, name,
                          vol);
        return isosurf__fail(err, ISOSURF_ERR_FORMAT, "cell %zu (%s) is inverted: volume %g", c,
                             name, vol);
    }
    return ISOSURF_OK;
}
