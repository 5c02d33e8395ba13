/*
 * _cell_values.c - per-vertex values and the mask of isosurf.marching_cubes
 * (see _cell_values.h): each triangle's cell range, spread to its vertices
 * with an atomic max so that threads may share vertices.
 */
#include "_cell_values.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* One raw sample; the switch is predictable (one dtype per call). */
static inline double load_sample(const char *p, isosurf_dtype d)
{
    switch (d) {
    case ISOSURF_U8: return *(const uint8_t *)p;
    case ISOSURF_I8: return *(const int8_t *)p;
    case ISOSURF_U16: return *(const uint16_t *)p;
    case ISOSURF_I16: return *(const int16_t *)p;
    case ISOSURF_U32: return *(const uint32_t *)p;
    case ISOSURF_I32: return *(const int32_t *)p;
    case ISOSURF_F32: return *(const float *)p;
    case ISOSURF_F64: return *(const double *)p;
    }
    return NAN;
}

/* One call's inputs and outputs, shared by the threads. */
typedef struct cell_values_job {
    const isosurf_volume *v, *mask;
    const isosurf_mesh *m;
    double level;
    uint32_t *values; /* float bits */
    unsigned char *keep; /* NULL: no mask */
} cell_values_job;

/* The work over triangles [t0, t1). */
static void cell_values_range(const cell_values_job *job, size_t t0, size_t t1)
{
    const isosurf_volume *v = job->v;
    const isosurf_mesh *m = job->m;
    double level = job->level;
    unsigned char *kp = job->keep;
    /* Consecutive triangles mostly come from the same cell: keep the last
     * cell's range instead of reading its eight corners again. Corners are
     * read through byte offsets from the cell's first sample. */
    ptrdiff_t corner_off[8];
    for (int c = 0; c < 8; c++)
        corner_off[c] = (c & 1) * v->strides[0] + ((c >> 1) & 1) * v->strides[1] +
                        (c >> 2) * v->strides[2];
    size_t last[3] = {SIZE_MAX, SIZE_MAX, SIZE_MAX};
    double range = 0;
    int inside_mask = 1;
    const float *pos = m->positions;
    for (size_t t = t0; t < t1; t++) {
        const uint32_t *tri = m->indices + 3 * t;
        const float *p0 = pos + 3 * (size_t)tri[0], *p1 = pos + 3 * (size_t)tri[1],
                    *p2 = pos + 3 * (size_t)tri[2];
        size_t cell[3];
        for (int a = 0; a < 3; a++) {
            /* The centroid lies inside the triangle's cell (its corners are on
             * the cell's edges or inside it, and never all on one face). */
            double c = ((double)p0[a] + p1[a] + p2[a]) * (1.0 / 3.0);
            size_t hi = v->dims[a] - 2;
            /* truncation is floor for c >= 0 */
            cell[a] = !(c > 0) ? 0 : c >= (double)hi ? hi : (size_t)c;
        }
        if (cell[0] != last[0] || cell[1] != last[1] || cell[2] != last[2]) {
            last[0] = cell[0];
            last[1] = cell[1];
            last[2] = cell[2];
            const char *base = (const char *)v->data + (ptrdiff_t)cell[0] * v->strides[0] +
                               (ptrdiff_t)cell[1] * v->strides[1] +
                               (ptrdiff_t)cell[2] * v->strides[2];
            double lo = 0, up = 0;
            for (int c = 0; c < 8; c++) {
                double s = load_sample(base + corner_off[c], v->dtype) - level;
                up = s > up ? s : up;
                lo = s < lo ? s : lo;
            }
            range = up - lo;
            if (kp)
                inside_mask = isosurf_volume_sample(job->mask, cell[0] + 1, cell[1] + 1, cell[2] + 1) != 0;
        }
        if (kp)
            kp[t] = (unsigned char)inside_mask;
        if (!inside_mask)
            continue;
        /* Ranges are >= 0, and non-negative floats order like their bits. */
        float rf = (float)range;
        uint32_t r;
        memcpy(&r, &rf, sizeof r);
        for (int k = 0; k < 3; k++) {
            uint32_t *slot = job->values + tri[k];
            uint32_t cur = __atomic_load_n(slot, __ATOMIC_RELAXED);
            while (r > cur &&
                   !__atomic_compare_exchange_n(slot, &cur, r, 1, __ATOMIC_RELAXED,
                                                __ATOMIC_RELAXED)) {
            }
        }
    }
}

void cell_values_compute(const isosurf_volume *volume, const isosurf_volume *mask,
                        const isosurf_mesh *mesh, double level, float *values,
                        unsigned char *keep, int threads)
{
    cell_values_job job = {volume, mask, mesh, level, (uint32_t *)values, mask ? keep : NULL};
    size_t nt = mesh->triangle_count;
    /* Chunks of triangles in parallel: values[] only grows (an atomic max),
     * so the result is the same for every thread count. Below 65536
     * triangles one thread does it all: starting the others costs more. */
#ifdef _OPENMP
    int nthreads = isosurf_thread_count(threads);
    if (nt < 65536)
        nthreads = 1;
    size_t chunk = (nt + (size_t)nthreads * 8 - 1) / ((size_t)nthreads * 8);
    if (chunk == 0)
        chunk = 1;
    long nchunks = (long)((nt + chunk - 1) / chunk);
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 1)
    for (long c = 0; c < nchunks; c++) {
        size_t t0 = (size_t)c * chunk, t1 = t0 + chunk < nt ? t0 + chunk : nt;
        cell_values_range(&job, t0, t1);
    }
#else
    (void)threads;
    cell_values_range(&job, 0, nt);
#endif
}
