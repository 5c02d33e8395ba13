/*
 * extract_util.h - helpers for the extraction tests: fields as plain float
 * arrays, padding with an outside layer so open level sets close, meshing a
 * view and checking it in one call, and the checks that every method's test
 * runs the same way (sphere and torus against the analytic values, random
 * volumes, allocation failures, cancelling, the method's name).
 */
#ifndef ISOSURF_EXTRACT_UTIL_H
#define ISOSURF_EXTRACT_UTIL_H

#include "field_callback.h"
#include "test_alloc.h"
#include "test_util.h"

/* Copies an n^3 f32 field into an (n+2)^3 one whose border samples are
 * `outside`; spacing and origin extended by one sample on each side. */
static inline isosurf_volume_data pad_field(const isosurf_volume_data *f, float outside)
{
    isosurf_volume_data out;
    size_t n[3] = {f->view.dims[0], f->view.dims[1], f->view.dims[2]};
    isosurf_error err;
    if (isosurf_volume_data_alloc(&out, ISOSURF_F32, n[0] + 2, n[1] + 2, n[2] + 2, NULL, &err)) {
        fprintf(stderr, "pad_field: %s\n", err.message);
        exit(2);
    }
    float *dst = out.data;
    for (size_t k = 0; k < n[2] + 2; k++)
        for (size_t j = 0; j < n[1] + 2; j++)
            for (size_t i = 0; i < n[0] + 2; i++) {
                int border = i == 0 || j == 0 || k == 0 || i == n[0] + 1 || j == n[1] + 1 ||
                             k == n[2] + 1;
                dst[(k * (n[1] + 2) + j) * (n[0] + 2) + i] =
                    border ? outside : (float)isosurf_volume_sample(&f->view, i - 1, j - 1, k - 1);
            }
    for (int a = 0; a < 3; a++) {
        out.view.spacing[a] = f->view.spacing[a];
        out.view.origin[a] = f->view.origin[a] - f->view.spacing[a];
    }
    return out;
}

static inline isosurf_volume_data make_field(isosurf_field_kind kind, size_t n, uint64_t seed)
{
    isosurf_volume_data v;
    isosurf_error err;
    if (isosurf_field_generate(kind, n, seed, &v, NULL, &err)) {
        fprintf(stderr, "make_field: %s\n", err.message);
        exit(2);
    }
    return v;
}

/* The method the property tests run with when their options leave it at
 * the default; each test's main runs its checks once per cube method. */
static isosurf_method test_method = ISOSURF_METHOD_MC;

static inline isosurf_extract_options with_test_method(const isosurf_extract_options *o)
{
    isosurf_extract_options r = {0};
    if (o)
        r = *o;
    if (r.method == ISOSURF_METHOD_DEFAULT)
        r.method = test_method;
    return r;
}

/* Extracts and checks; exits on an API failure (a test bug). */
static inline isosurf_mesh_report mesh_and_check(const isosurf_volume *v, double level,
                                                 const isosurf_extract_options *o,
                                                 isosurf_mesh *keep)
{
    isosurf_mesh m;
    isosurf_mesh_report r;
    isosurf_error err;
    isosurf_extract_options opt = with_test_method(o);
    if (isosurf_extract(v, level, &opt, &m, &err) || isosurf_mesh_check(&m, &r, NULL, &err)) {
        fprintf(stderr, "mesh_and_check: %s\n", err.message);
        exit(2);
    }
    if (keep)
        *keep = m;
    else
        isosurf_mesh_free(&m);
    return r;
}

/* The properties every closed extraction must have. */
#define CHECK_CLOSED_MANIFOLD(r, what)                                                             \
    do {                                                                                           \
        CHECK_MSG((r).closed && (r).oriented && (r).nonmanifold_edges == 0 &&                      \
                      (r).nonmanifold_vertices == 0 && (r).degenerate_triangles == 0 &&            \
                      (r).unreferenced_vertices == 0,                                              \
                  "%s: closed %d oriented %d boundary %zu nm-edges %zu nm-verts %zu degenerate "   \
                  "%zu unreferenced %zu",                                                          \
                  what, (r).closed, (r).oriented, (r).boundary_edges, (r).nonmanifold_edges,       \
                  (r).nonmanifold_vertices, (r).degenerate_triangles, (r).unreferenced_vertices);  \
    } while (0)

static inline int meshes_identical(const isosurf_mesh *a, const isosurf_mesh *b)
{
    if (a->vertex_count != b->vertex_count || a->triangle_count != b->triangle_count)
        return 0;
    if ((a->normals == NULL) != (b->normals == NULL))
        return 0;
    size_t vb = a->vertex_count * 3 * sizeof(float), tb = a->triangle_count * 3 * sizeof(uint32_t);
    return memcmp(a->positions, b->positions, vb) == 0 && memcmp(a->indices, b->indices, tb) == 0 &&
           (!a->normals || memcmp(a->normals, b->normals, vb) == 0);
}

/* The tests' small deterministic generator (an LCG's high bits). */
static inline uint64_t rng_next(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 33;
}

/* A random volume of values {0, 1, 2} with dims 3..12 per axis and a border
 * of 0 (so a level of 1 closes): u8 for odd trials, i16 for even ones. About
 * a third of the samples sit exactly at level 1. */
static inline isosurf_volume_data make_ternary(uint64_t *s, int trial)
{
    size_t n[3];
    for (int a = 0; a < 3; a++)
        n[a] = 3 + rng_next(s) % 10;
    isosurf_volume_data v;
    isosurf_error err;
    isosurf_dtype t = trial % 2 ? ISOSURF_U8 : ISOSURF_I16;
    if (isosurf_volume_data_alloc(&v, t, n[0], n[1], n[2], NULL, &err)) {
        fprintf(stderr, "make_ternary: %s\n", err.message);
        exit(2);
    }
    for (size_t k = 1; k + 1 < n[2]; k++)
        for (size_t j = 1; j + 1 < n[1]; j++)
            for (size_t i = 1; i + 1 < n[0]; i++) {
                size_t at = (k * n[1] + j) * n[0] + i;
                int val = (int)(rng_next(s) % 3);
                if (t == ISOSURF_U8)
                    ((uint8_t *)v.data)[at] = (uint8_t)val;
                else
                    ((int16_t *)v.data)[at] = (int16_t)val;
            }
    return v;
}

/* Replaces about 1 in 64 interior samples of an f32 volume by NaN and 1 in 64
 * by +-Inf (seeded). The border is left alone: an infinite (inside) sample
 * there would open the surface. */
static inline void sprinkle_nan_inf(isosurf_volume_data *f)
{
    size_t nx = f->view.dims[0], ny = f->view.dims[1], nz = f->view.dims[2];
    float *d = f->data;
    uint64_t x = 12345;
    for (size_t s = 0; s < nx * ny * nz; s++) {
        size_t i = s % nx, j = s / nx % ny, k = s / (nx * ny);
        if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1)
            continue;
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        if ((x >> 58) == 0)
            d[s] = NAN;
        else if ((x >> 58) == 1)
            d[s] = (x >> 20) & 1 ? INFINITY : -INFINITY;
    }
}

/* Threads 2..max_threads give the bytes of threads 1 (with `base`'s method
 * and flags), and the mesh is not empty. */
static inline void check_threads_identical(const isosurf_volume *v, double level,
                                           const isosurf_extract_options *base, int max_threads,
                                           const char *what)
{
    isosurf_extract_options o = *base;
    o.threads = 1;
    isosurf_mesh ref;
    mesh_and_check(v, level, &o, &ref);
    CHECK_MSG(ref.triangle_count > 0, "%s: empty", what);
    for (int t = 2; t <= max_threads; t++) {
        o.threads = t;
        isosurf_mesh m;
        mesh_and_check(v, level, &o, &m);
        CHECK_MSG(meshes_identical(&ref, &m), "%s: threads %d differ from threads 1", what, t);
        isosurf_mesh_free(&m);
    }
    isosurf_mesh_free(&ref);
}

/* Cell faces whose four corners alternate (inside where the sample is >=
 * level), counting faces inside the grid only: a dual method (sn, dc) joins
 * the face's two cells into one vertex pair there, so the mesh edge between
 * their vertices is used by four triangles (one non-manifold edge per face). */
static inline size_t ambiguous_faces(const isosurf_volume *v, double level)
{
    size_t n = 0;
    for (int a = 0; a < 3; a++) {
        int u = (a + 1) % 3, w = (a + 2) % 3;
        size_t p[3];
        for (p[2] = 0; p[2] < v->dims[2]; p[2]++)
            for (p[1] = 0; p[1] < v->dims[1]; p[1]++)
                for (p[0] = 0; p[0] < v->dims[0]; p[0]++) {
                    if (p[a] < 1 || p[a] + 1 >= v->dims[a] || p[u] + 1 >= v->dims[u] ||
                        p[w] + 1 >= v->dims[w])
                        continue;
                    int in[4];
                    for (int q = 0; q < 4; q++) {
                        size_t c[3] = {p[0], p[1], p[2]};
                        c[u] += q & 1;
                        c[w] += q >> 1;
                        in[q] = isosurf_volume_sample(v, c[0], c[1], c[2]) >= level;
                    }
                    n += in[0] == in[3] && in[1] == in[2] && in[0] != in[1];
                }
    }
    return n;
}

/* make_field's sphere (radius 0.75) or torus (radii 0.55 and 0.25): the
 * relative errors of a mesh's area and volume against the analytic values,
 * below 5% at every size and halving (or below 1e-3) from the coarsest grid
 * to the finest; normals unit and outward (away from the centre, or from the
 * tube's core circle). One call per mesh, the coarsest first. */
typedef struct shape_errors {
    double first_area, first_volume, last_area, last_volume;
} shape_errors;

static inline void check_shape_mesh(const char *what, int torus, const isosurf_mesh_report *r,
                                    const isosurf_mesh *m, int coarsest, shape_errors *e)
{
    double area, vol;
    if (!torus) {
        area = 4 * M_PI * 0.75 * 0.75;
        vol = 4.0 / 3.0 * M_PI * 0.75 * 0.75 * 0.75;
    } else {
        area = 4 * M_PI * M_PI * 0.55 * 0.25;
        vol = 2 * M_PI * M_PI * 0.55 * 0.25 * 0.25;
    }
    double ae = fabs(r->area - area) / area, ve = fabs(r->volume - vol) / vol;
    printf("%s: V %zu F %zu area err %.4f volume err %.4f\n", what, m->vertex_count,
           m->triangle_count, ae, ve);
    CHECK_MSG(ae < 0.05 && ve < 0.05, "%s: area err %.3g volume err %.3g", what, ae, ve);
    if (coarsest) {
        e->first_area = ae;
        e->first_volume = ve;
    }
    e->last_area = ae;
    e->last_volume = ve;

    size_t bad = 0;
    for (size_t p = 0; p < m->vertex_count; p++) {
        const float *x = m->positions + 3 * p, *nv = m->normals + 3 * p;
        double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
        double d[3] = {x[0], x[1], x[2]};
        if (torus) {
            double rho = sqrt(x[0] * x[0] + x[1] * x[1]);
            d[0] = x[0] - 0.55 * x[0] / rho;
            d[1] = x[1] - 0.55 * x[1] / rho;
        }
        double dot = nv[0] * d[0] + nv[1] * d[1] + nv[2] * d[2];
        bad += fabs(len - 1) > 1e-5 || !(dot > 0);
    }
    CHECK_MSG(bad == 0, "%s: %zu bad normals", what, bad);
}

static inline void check_shape_convergence(int torus, const shape_errors *e)
{
    CHECK_MSG(e->last_area < e->first_area * 0.5 || e->last_area < 1e-3,
              "shape %d: area err %.3g at the finest, %.3g at the coarsest", torus, e->last_area,
              e->first_area);
    CHECK_MSG(e->last_volume < e->first_volume * 0.5 || e->last_volume < 1e-3,
              "shape %d: volume err %.3g at the finest, %.3g at the coarsest", torus,
              e->last_volume, e->first_volume);
}

/* A method's own checks of one mesh (check_sphere_torus_with,
 * check_padded_with): the volume it was meshed from, its report, the mesh. */
typedef void (*mesh_method_check)(const char *what, const isosurf_volume *v,
                                  const isosurf_mesh_report *r, const isosurf_mesh *m);

/* The sphere and the torus at n = 24 .. 96, meshed at level 0 with o: closed
 * and manifold, one component of Euler characteristic 2 (sphere) or 0
 * (torus), then `method_check` (the method's own), then check_shape_mesh;
 * and check_shape_convergence over the sizes. `name` starts each message. */
static inline void check_sphere_torus_with(const isosurf_extract_options *o, const char *name,
                                           mesh_method_check method_check)
{
    static const size_t sizes[] = {24, 32, 48, 64, 96};
    for (int shape = 0; shape < 2; shape++) {
        shape_errors e = {0};
        for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
            size_t n = sizes[si];
            isosurf_field_kind kind = shape ? ISOSURF_FIELD_TORUS : ISOSURF_FIELD_SPHERE;
            isosurf_volume_data f = make_field(kind, n, 0);
            isosurf_mesh m;
            isosurf_mesh_report r = mesh_and_check(&f.view, 0.0, o, &m);
            char what[64];
            snprintf(what, sizeof what, "%s %s n=%zu", name, shape ? "torus" : "sphere", n);
            CHECK_CLOSED_MANIFOLD(r, what);
            CHECK_MSG(r.euler == (shape ? 0 : 2) && r.components == 1, "%s: euler %lld comps %zu",
                      what, r.euler, r.components);
            method_check(what, &f.view, &r, &m);
            check_shape_mesh(what, shape, &r, &m, si == 0, &e);
            isosurf_mesh_free(&m);
            isosurf_volume_data_free(&f);
        }
        check_shape_convergence(shape, &e);
    }
}

/* make_field(kind, n, seed) padded with -10 (pad_field: a closed level set
 * at 0), meshed at level 0 with o and checked by `check`. */
static inline void check_padded_with(isosurf_field_kind kind, size_t n, uint64_t seed,
                                     const isosurf_extract_options *o, const char *what,
                                     mesh_method_check check)
{
    isosurf_volume_data f = make_field(kind, n, seed);
    isosurf_volume_data p = pad_field(&f, -10.0f);
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_and_check(&p.view, 0.0, o, &m);
    check(what, &p.view, &r, &m);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&p);
    isosurf_volume_data_free(&f);
}

/* A random f32 volume of 37 x 29 x 45 samples in [-1, 1] from the stream s,
 * with anisotropic spacing and an offset origin. */
static inline isosurf_volume_data random_volume_f32(uint64_t *s)
{
    isosurf_volume_data r;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&r, ISOSURF_F32, 37, 29, 45, NULL, &err), &err);
    float *d = r.data;
    for (size_t q = 0; q < 37 * 29 * 45; q++)
        d[q] = (float)(rng_next(s) % 2001) / 1000.0f - 1.0f;
    r.view.spacing[0] = 0.5;
    r.view.spacing[2] = 2.0;
    r.view.origin[1] = -3.0;
    return r;
}

/* check_threads_identical on the volumes every grid method is run on: the
 * gyroid at n = 64; the same cut to 21 layers (slabs of the minimum size, so
 * most layers are a slab's first); and random_volume_f32 from the stream s
 * (left where it ended, for the caller's further volumes). */
static inline void check_threads_identical_standard(const isosurf_extract_options *o,
                                                    uint64_t *s)
{
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 64, 0);
    check_threads_identical(&g.view, 0.0, o, 4, "gyroid 64");
    isosurf_volume thin = g.view;
    thin.dims[2] = 21;
    check_threads_identical(&thin, 0.0, o, 4, "gyroid 64x64x21");
    isosurf_volume_data_free(&g);

    isosurf_volume_data r = random_volume_f32(s);
    check_threads_identical(&r.view, 0.1, o, 4, "random f32");
    isosurf_volume_data_free(&r);
}

/* Coordinates and normals of m that are NaN or infinite. */
static inline size_t nonfinite_values(const isosurf_mesh *m)
{
    size_t bad = 0;
    for (size_t q = 0; q < 3 * m->vertex_count; q++)
        bad += !isfinite(m->positions[q]) || (m->normals && !isfinite(m->normals[q]));
    return bad;
}

/* The metaballs field (n = 48, seed 1) with NaN and Inf sprinkled inside
 * (sprinkle_nan_inf) meshed at level 0.5 with o into m: no coordinate or
 * normal of m is NaN or infinite. Returns m's report, for the method's own
 * topology checks. */
static inline isosurf_mesh_report mesh_nan_metaballs(const isosurf_extract_options *o,
                                                     isosurf_mesh *m)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_METABALLS, 48, 1);
    sprinkle_nan_inf(&f);
    isosurf_mesh_report r = mesh_and_check(&f.view, 0.5, o, m);
    size_t bad = nonfinite_values(m);
    CHECK_MSG(bad == 0, "%zu non-finite coordinates", bad);
    isosurf_volume_data_free(&f);
    return r;
}

/* Extracts v at `level` with *base (threads 2) under allocators that fail
 * after 0, 1, 2, ... allocations, up to 200, until one run succeeds: every
 * failed run returns NO_MEMORY with no mesh, no run leaks, and the run that
 * succeeds has triangles. Returns the number of failed runs. */
static inline long check_extract_allocation_failures(const isosurf_volume *v, double level,
                                                     const isosurf_extract_options *base,
                                                     const char *what)
{
    int succeeded = 0;
    long failures = 0;
    for (long budget = 0; budget < 200 && !succeeded; budget++) {
        test_alloc c = {.budget = budget};
        isosurf_allocator a = test_alloc_allocator(&c);
        isosurf_extract_options o = *base;
        o.threads = 2;
        o.allocator = &a;
        isosurf_mesh m;
        isosurf_error err;
        isosurf_status st = isosurf_extract(v, level, &o, &m, &err);
        if (st == ISOSURF_OK) {
            succeeded = 1;
            CHECK_MSG(m.triangle_count > 0, "%s: empty mesh", what);
            isosurf_mesh_free(&m);
        } else {
            failures++;
            CHECK_MSG(st == ISOSURF_ERR_NO_MEMORY, "%s budget %ld: %s", what, budget, err.message);
            CHECK(m.positions == NULL && m.vertex_count == 0);
        }
        CHECK_MSG(c.live == 0, "%s budget %ld: %ld allocations leaked", what, budget, c.live);
    }
    CHECK_MSG(succeeded, "%s: no budget under 200 allocations succeeded", what);
    return failures;
}

static inline int cancel_at_half(void *user, double fraction)
{
    if (user)
        ++*(int *)user;
    return fraction >= 0.5;
}

/* A progress callback that asks to stop halfway cancels the extraction of an
 * n^3 sphere with *base (one thread): CANCELLED, no mesh, and the callback
 * was called. */
static inline void check_extract_cancel(const isosurf_extract_options *base, size_t n)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, n, 0);
    int calls = 0;
    isosurf_extract_options o = *base;
    o.threads = 1;
    o.progress = cancel_at_half;
    o.progress_user = &calls;
    isosurf_mesh m;
    isosurf_error err;
    CHECK(isosurf_extract(&f.view, 0.0, &o, &m, &err) == ISOSURF_ERR_CANCELLED);
    CHECK(calls > 0 && m.positions == NULL);
    isosurf_volume_data_free(&f);
}

/* With *base plus ISOSURF_EXTRACT_NO_NORMALS, v at `level` gives the mesh
 * `with` (extracted with *base) without normals: the same positions and
 * triangles, normals NULL. */
static inline void check_no_normals_same(const isosurf_volume *v, double level,
                                         const isosurf_extract_options *base,
                                         const isosurf_mesh *with)
{
    isosurf_extract_options o = *base;
    o.flags |= ISOSURF_EXTRACT_NO_NORMALS;
    isosurf_mesh b;
    mesh_and_check(v, level, &o, &b);
    CHECK(b.normals == NULL && b.vertex_count == with->vertex_count);
    CHECK(memcmp(with->positions, b.positions, 3 * sizeof(float) * with->vertex_count) == 0);
    CHECK(memcmp(with->indices, b.indices, 3 * sizeof(uint32_t) * with->triangle_count) == 0);
    isosurf_mesh_free(&b);
}

/* A negative value_scale swaps the sides of the closed surface of v: a
 * closed mesh of negative volume. */
static inline void check_negative_scale(const isosurf_volume *v, double level,
                                        const isosurf_extract_options *o)
{
    isosurf_volume neg = *v;
    neg.value_scale = -1.0;
    isosurf_mesh b;
    isosurf_mesh_report r = mesh_and_check(&neg, level, o, &b);
    CHECK(r.volume < 0 && r.closed);
    isosurf_mesh_free(&b);
}

/* Moving v's origin by a fixed shift moves every vertex of `at_origin` (v's
 * mesh at `level` with *o) by the shift, within 2e-5, and changes no index. */
static inline void check_translation_of(const isosurf_volume *v, double level,
                                        const isosurf_extract_options *o,
                                        const isosurf_mesh *at_origin)
{
    const isosurf_mesh *a = at_origin;
    isosurf_volume moved = *v;
    const double shift[3] = {100.5, -20.25, 3.0};
    for (int d = 0; d < 3; d++)
        moved.origin[d] = v->origin[d] + shift[d];
    isosurf_mesh b;
    mesh_and_check(&moved, level, o, &b);
    CHECK(a->vertex_count == b.vertex_count && a->triangle_count == b.triangle_count);
    CHECK(memcmp(a->indices, b.indices, a->triangle_count * 3 * sizeof(uint32_t)) == 0);
    double worst = 0;
    for (size_t q = 0; q < 3 * a->vertex_count; q++)
        worst = fmax(worst, fabs(b.positions[q] - (a->positions[q] + shift[q % 3])));
    CHECK_MSG(worst < 2e-5, "translated vertices off by %g", worst);
    isosurf_mesh_free(&b);
}

/* One layer of samples (no cell) gives an empty mesh. */
static inline void check_flat_empty(const isosurf_volume *v, const isosurf_extract_options *o)
{
    isosurf_volume flat = *v;
    flat.dims[2] = 1;
    isosurf_mesh b;
    mesh_and_check(&flat, 0.0, o, &b);
    CHECK(b.vertex_count == 0 && b.triangle_count == 0);
    isosurf_mesh_free(&b);
}

/* The method's name parses back to it and is what isosurf_method_name says. */
static inline void check_method_name(isosurf_method method, const char *name)
{
    isosurf_method parsed = ISOSURF_METHOD_DEFAULT;
    CHECK_MSG(isosurf_method_parse(name, &parsed) && parsed == method, "parse '%s'", name);
    CHECK_MSG(strcmp(isosurf_method_name(method), name) == 0, "name of '%s'", name);
}

#endif /* ISOSURF_EXTRACT_UTIL_H */
