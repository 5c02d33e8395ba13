/*
 * fuzz_unstructured.h - the body of the unstructured grid targets
 * (fuzz_vtu.c, fuzz_msh.c): the input written to a file of the given
 * extension and read through isosurf_read_unstructured; a grid that reads
 * (and so is valid) is then extracted at the middle of its first point
 * array's range, and the mesh checked: closed wherever no triangle touches
 * the boundary is not asserted (the level may reach it), but every index
 * must be in range.
 */
#ifndef ISOSURF_FUZZ_UNSTRUCTURED_H
#define ISOSURF_FUZZ_UNSTRUCTURED_H

#include "fuzz_util.h"

#include <math.h>

static inline void fuzz_unstructured(const uint8_t *data, size_t size, const char *name)
{
    char path[512];
    fuzz_path(path, name);
    fuzz_write_file(path, data, size);
    isosurf_unstructured_data d;
    isosurf_error err = {0};
    isosurf_status st = isosurf_read_unstructured(path, NULL, &d, &err);
    FUZZ_ASSERT(st == ISOSURF_OK || err.message[0], "status %d without a message", (int)st);
    const isosurf_unstructured_array *A = st ? NULL : isosurf_unstructured_find_array(&d, NULL);
    if (A && d.grid.cell_count < 100000) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < A->tuple_count; i++)
            if (isfinite(A->data[i])) {
                lo = A->data[i] < lo ? A->data[i] : lo;
                hi = A->data[i] > hi ? A->data[i] : hi;
            }
        if (lo <= hi) {
            isosurf_mesh m;
            isosurf_extract_options o = {0};
            o.threads = 1;
            st = isosurf_extract_unstructured(&d.grid, A->data, lo + 0.5 * (hi - lo), &o, &m, &err);
            FUZZ_ASSERT(st == ISOSURF_OK || st == ISOSURF_ERR_NO_MEMORY, "extract: %s",
                        err.message);
            for (size_t i = 0; st == ISOSURF_OK && i < 3 * m.triangle_count; i++)
                FUZZ_ASSERT(m.indices[i] < m.vertex_count, "index %u of %zu", m.indices[i],
                            m.vertex_count);
            isosurf_mesh_free(&m);
        }
    }
    isosurf_unstructured_data_free(&d);
}

#endif /* ISOSURF_FUZZ_UNSTRUCTURED_H */
