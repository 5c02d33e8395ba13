/*
 * smooth.c - Laplacian and Taubin smoothing (isosurf_mesh_smooth).
 *
 * G. Taubin, "A signal processing approach to fair surface design",
 * SIGGRAPH 1995: the umbrella operator L(v) = mean of v's neighbours - v with
 * uniform weights; a lambda step x += lambda L(x) followed by a mu step
 * x += mu L(x) with mu < -lambda is a low-pass filter that does not shrink.
 *
 * Deviations and choices: every step reads the previous step's positions
 * (Jacobi, not Gauss-Seidel), so the result is independent of the vertex
 * order and the thread count; vertices on boundary or non-manifold edges are
 * fixed; an optional bound clamps each vertex into a ball around its start
 * after every step. Positions are carried in double between steps and
 * rounded to float once at the end.
 *
 * The hot loop streams the CSR neighbour lists in vertex order; for meshes in
 * extraction order neighbours are close in memory, so the gathers mostly hit
 * cache.
 */
#include "adjacency.h"

#include <float.h>
#include <math.h>
#include <string.h>

typedef struct smooth_params {
    isosurf_smooth_method method;
    unsigned iterations;
    double lambda, mu, bound;
    int threads;
} smooth_params;

static isosurf_status resolve_params(const isosurf_smooth_options *o, smooth_params *p,
                                     isosurf_error *err)
{
    isosurf_smooth_options zero;
    memset(&zero, 0, sizeof zero);
    if (!o)
        o = &zero;
    ISOSURF_RETURN_IF(o->method != ISOSURF_SMOOTH_TAUBIN && o->method != ISOSURF_SMOOTH_LAPLACIAN,
                      err, ISOSURF_ERR_INVALID_ARGUMENT, "smooth: unknown method %d",
                      (int)o->method);
    p->method = o->method;
    p->iterations = o->iterations ? o->iterations : 10;
    p->lambda = o->lambda != 0 ? o->lambda : 0.5;
    p->mu = o->mu != 0 ? o->mu : -0.53;
    p->bound = o->max_displacement;
    p->threads = isosurf_thread_count(o->threads);
    ISOSURF_RETURN_IF(!(p->lambda > 0 && p->lambda <= 1), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "smooth: lambda %g is not in (0, 1]", p->lambda);
    ISOSURF_RETURN_IF(p->method == ISOSURF_SMOOTH_TAUBIN && !(p->mu >= -1 && p->mu < -p->lambda),
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "smooth: mu %g is not in [-1, -lambda) = [-1, %g)", p->mu, -p->lambda);
    ISOSURF_RETURN_IF(!(p->bound >= 0 && isfinite(p->bound)), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "smooth: max_displacement %g is not a finite distance >= 0", p->bound);
    return ISOSURF_OK;
}

/* One Jacobi step from `src` to `dst` with factor f, clamped around `orig`. */
static void smooth_step(const mesh_neighbours *nb, const float *orig, const double *src,
                        double *dst, long long n, double f, double bound, int threads)
{
    (void)threads;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long v = 0; v < n; v++) {
        const double *x = src + 3 * v;
        uint32_t begin = nb->offsets[v], end = nb->offsets[v + 1];
        if (nb->on_rim[v] || begin == end) {
            memcpy(dst + 3 * v, x, 3 * sizeof *x);
            continue;
        }
        double m[3] = {0, 0, 0};
        for (uint32_t k = begin; k < end; k++) {
            const double *y = src + 3 * (size_t)nb->adj[k];
            m[0] += y[0];
            m[1] += y[1];
            m[2] += y[2];
        }
        double inv = 1.0 / (double)(end - begin), q[3];
        for (int a = 0; a < 3; a++)
            q[a] = x[a] + f * (m[a] * inv - x[a]);
        if (bound > 0) {
            double d[3], d2 = 0;
            for (int a = 0; a < 3; a++) {
                d[a] = q[a] - orig[3 * v + a];
                d2 += d[a] * d[a];
            }
            /* Clamp a little inside the ball, by more than the rounding to
             * float at the end can add (half an ulp per coordinate). */
            double o = fmax(fabs(orig[3 * v]), fmax(fabs(orig[3 * v + 1]), fabs(orig[3 * v + 2])));
            double r = bound - 2 * FLT_EPSILON * (o + bound);
            if (r < 0)
                r = 0;
            if (d2 > r * r) {
                double s = d2 > 0 ? r / sqrt(d2) : 0;
                for (int a = 0; a < 3; a++)
                    q[a] = orig[3 * v + a] + d[a] * s;
            }
        }
        memcpy(dst + 3 * v, q, sizeof q);
    }
}

isosurf_status isosurf_mesh_smooth(isosurf_mesh *mesh, const isosurf_smooth_options *options,
                                   isosurf_error *err)
{
    smooth_params p = {0};
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK || (st = resolve_params(options, &p, err)) != ISOSURF_OK)
        return st;
    if (mesh->triangle_count == 0)
        return ISOSURF_OK;
    isosurf_allocator a = isosurf__mesh_scratch_allocator(mesh, options ? options->allocator : NULL);
    size_t n = mesh->vertex_count;
    mesh_neighbours nb;
    mesh_vertex_triangles vt = {0};
    if ((st = isosurf__mesh_neighbours_build(mesh, &a, &nb, err)) != ISOSURF_OK)
        return st;
    double *x = isosurf__alloc(&a, 3 * n * sizeof *x), *y = isosurf__alloc(&a, 3 * n * sizeof *y);
    if (!x || !y) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "smooth: cannot allocate positions for %zu vertices", n);
        goto done;
    }
    if (mesh->normals && (st = isosurf__mesh_vertex_triangles_build(mesh, &a, &vt, err)) != ISOSURF_OK)
        goto done;
    for (size_t i = 0; i < 3 * n; i++)
        x[i] = mesh->positions[i];
    /* Progress at most ~256 times; a cancel leaves the mesh as it was. */
    isosurf_progress_fn progress = options ? options->progress : NULL;
    unsigned every = p.iterations / 256 + 1;
    for (unsigned it = 0; it < p.iterations; it++) {
        if (progress && it % every == 0 &&
            progress(options->progress_user, (double)it / (double)p.iterations)) {
            st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "smooth: cancelled");
            goto done;
        }
        smooth_step(&nb, mesh->positions, x, y, (long long)n, p.lambda, p.bound, p.threads);
        double *t = x;
        x = y;
        y = t;
        if (p.method == ISOSURF_SMOOTH_TAUBIN) {
            smooth_step(&nb, mesh->positions, x, y, (long long)n, p.mu, p.bound, p.threads);
            t = x;
            x = y;
            y = t;
        }
    }
    if (progress && progress(options->progress_user, 1.0)) {
        st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "smooth: cancelled");
        goto done;
    }
    for (size_t i = 0; i < 3 * n; i++)
        mesh->positions[i] = (float)x[i];
    if (mesh->normals)
        isosurf__mesh_normals_from_adjacency(mesh, &vt, p.threads);
done:
    isosurf__free(&a, x);
    isosurf__free(&a, y);
    isosurf__mesh_neighbours_free(&a, &nb);
    isosurf__mesh_vertex_triangles_free(&a, &vt);
    return st;
}
