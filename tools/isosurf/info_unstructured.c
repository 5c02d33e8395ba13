/* info_unstructured.c - `isosurf info` of an unstructured grid (.vtu,
 * legacy VTK UNSTRUCTURED_GRID, .msh): its counts, cell types, bounds and
 * every point and cell array with its range, as text or JSON. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "json.h"

static const unsigned cell_types[4] = {ISOSURF_CELL_TETRA, ISOSURF_CELL_HEXAHEDRON,
                                       ISOSURF_CELL_WEDGE, ISOSURF_CELL_PYRAMID};
static const char *const cell_names[4] = {"tetra", "hexahedron", "wedge", "pyramid"};

/* The range of an array's finite values (NaN, NaN when none). */
static void range(const isosurf_unstructured_array *A, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < A->tuple_count * A->components; i++)
        if (isfinite(A->data[i])) {
            *lo = A->data[i] < *lo ? A->data[i] : *lo;
            *hi = A->data[i] > *hi ? A->data[i] : *hi;
        }
    if (*lo > *hi)
        *lo = *hi = NAN;
}

int cli_info_unstructured(const char *path, int json)
{
    isosurf_unstructured_data d;
    isosurf_error err = {0};
    if (isosurf_read_unstructured(path, NULL, &d, &err)) {
        isosurf_unstructured_data_free(&d);
        return cli_fail_error(path, &err);
    }
    size_t count[4] = {0};
    for (size_t c = 0; c < d.grid.cell_count; c++)
        for (int t = 0; t < 4; t++)
            count[t] += d.cell_types[c] == cell_types[t];
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (size_t p = 0; p < d.grid.point_count; p++)
        for (int k = 0; k < 3; k++) {
            double x = d.points[3 * p + k];
            lo[k] = p == 0 || x < lo[k] ? x : lo[k];
            hi[k] = p == 0 || x > hi[k] ? x : hi[k];
        }
    if (json) {
        cli_json j;
        cli_json_init(&j, stdout);
        cli_json_begin_object(&j);
        cli_json_kv_string(&j, "input", path);
        cli_json_kv_string(&j, "format", d.format);
        cli_json_kv_uint(&j, "points", d.grid.point_count);
        cli_json_kv_uint(&j, "cells", d.grid.cell_count);
        cli_json_key(&j, "cell_types");
        cli_json_begin_object(&j);
        for (int t = 0; t < 4; t++)
            cli_json_kv_uint(&j, cell_names[t], count[t]);
        cli_json_end_object(&j);
        cli_json_kv_double3(&j, "bounds_min", lo);
        cli_json_kv_double3(&j, "bounds_max", hi);
        cli_json_key(&j, "arrays");
        cli_json_begin_array(&j);
        for (size_t k = 0; k < d.array_count; k++) {
            const isosurf_unstructured_array *A = &d.arrays[k];
            double a, b;
            range(A, &a, &b);
            cli_json_begin_object(&j);
            cli_json_kv_string(&j, "name", A->name);
            cli_json_kv_string(&j, "association", A->cell_data ? "cell" : "point");
            cli_json_kv_uint(&j, "components", A->components);
            cli_json_kv_double(&j, "min", a);
            cli_json_kv_double(&j, "max", b);
            cli_json_end_object(&j);
        }
        cli_json_end_array(&j);
        cli_json_end_object(&j);
        cli_json_finish(&j);
    } else {
        printf("%s: %s unstructured grid, %zu points, %zu cells (", path, d.format,
               d.grid.point_count, d.grid.cell_count);
        for (int t = 0, first = 1; t < 4; t++)
            if (count[t]) {
                printf("%s%zu %s", first ? "" : ", ", count[t], cell_names[t]);
                first = 0;
            }
        printf(")\n  bounds [%.6g, %.6g] x [%.6g, %.6g] x [%.6g, %.6g]\n", lo[0], hi[0], lo[1],
               hi[1], lo[2], hi[2]);
        for (size_t k = 0; k < d.array_count; k++) {
            const isosurf_unstructured_array *A = &d.arrays[k];
            double a, b;
            range(A, &a, &b);
            printf("  %s array '%s': %zu component%s, range [%.6g, %.6g]\n",
                   A->cell_data ? "cell" : "point", A->name, A->components,
                   A->components == 1 ? "" : "s", a, b);
        }
        if (!d.array_count)
            printf("  no point or cell arrays\n");
    }
    isosurf_unstructured_data_free(&d);
    return 0;
}
