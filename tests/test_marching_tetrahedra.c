/*
 * test_marching_tetrahedra.c - marching tetrahedra (ISOSURF_METHOD_MT): one
 * vertex per crossed edge of the six-tetrahedra grid (grid edges, face and
 * body diagonals), closed manifold oriented meshes of closed level sets with
 * the right Euler characteristic, area and volume converging, identical
 * output for any thread count, outward normals, integer volumes at integer
 * levels, linear fields reproduced exactly, NaN/Inf samples, and every
 * out-of-memory path.
 */
#include "extract_util.h"

static const isosurf_extract_options mt_opts = {.method = ISOSURF_METHOD_MT};

/* Crossed edges of the tetrahedral grid, counted straight from the samples:
 * from every sample, the seven offsets d in {0,1}^3 \ {0} that stay in the
 * grid (inside: f >= level, or f < level when inverted; NaN is outside). */
static size_t crossed_edges(const isosurf_volume *v, double level, int invert)
{
    size_t n = 0;
    for (size_t k = 0; k < v->dims[2]; k++)
        for (size_t j = 0; j < v->dims[1]; j++)
            for (size_t i = 0; i < v->dims[0]; i++) {
                double f = isosurf_volume_sample(v, i, j, k);
                int a = invert ? f < level : f >= level;
                for (unsigned d = 1; d < 8; d++) {
                    size_t p[3] = {i + (d & 1), j + (d >> 1 & 1), k + (d >> 2)};
                    if (p[0] >= v->dims[0] || p[1] >= v->dims[1] || p[2] >= v->dims[2])
                        continue;
                    double g = isosurf_volume_sample(v, p[0], p[1], p[2]);
                    n += a != (invert ? g < level : g >= level);
                }
            }
    return n;
}

static void mt_shape_check(const char *what, const isosurf_volume *v,
                           const isosurf_mesh_report *r, const isosurf_mesh *m)
{
    (void)r;
    CHECK_MSG(m->vertex_count == crossed_edges(v, 0.0, 0), "%s: vertex count", what);
}

static void check_sphere_torus(void)
{
    check_sphere_torus_with(&mt_opts, "mt", mt_shape_check);
}

/* Triangle (x, y, z) rotated so that its smallest index comes first. */
static void canonical(const uint32_t *t, uint32_t out[3])
{
    int r = t[1] < t[0] && t[1] < t[2] ? 1 : t[2] < t[0] && t[2] < t[1] ? 2 : 0;
    for (int q = 0; q < 3; q++)
        out[q] = t[(r + q) % 3];
}

static int cmp_tri(const void *pa, const void *pb)
{
    const uint32_t *x = pa, *y = pb;
    for (int q = 0; q < 3; q++)
        if (x[q] != y[q])
            return x[q] < y[q] ? -1 : 1;
    return 0;
}

/* Do a and b hold the same triangles, each reversed in b (in any order)? */
static int same_triangles_reversed(const isosurf_mesh *a, const isosurf_mesh *b)
{
    size_t n = a->triangle_count;
    if (b->triangle_count != n)
        return 0;
    uint32_t *x = malloc(3 * n * sizeof *x + 1), *y = malloc(3 * n * sizeof *y + 1);
    if (!x || !y)
        exit(2);
    for (size_t t = 0; t < n; t++) {
        const uint32_t *p = b->indices + 3 * t;
        uint32_t rev[3] = {p[0], p[2], p[1]};
        canonical(a->indices + 3 * t, x + 3 * t);
        canonical(rev, y + 3 * t);
    }
    qsort(x, n, 3 * sizeof *x, cmp_tri);
    qsort(y, n, 3 * sizeof *y, cmp_tri);
    int same = memcmp(x, y, 3 * n * sizeof *x) == 0;
    free(x);
    free(y);
    return same;
}

/* Inverting swaps the sides: the same vertices, reversed winding, negated
 * volume. A negative value_scale does the same. NO_NORMALS leaves normals
 * NULL and changes nothing else. One cell with one corner inside gives the
 * six tetrahedra's six triangles around it on its seven edges. */
static void check_flags(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 32, 0);
    isosurf_extract_options o = mt_opts;
    isosurf_mesh a, b;
    isosurf_mesh_report ra = mesh_and_check(&f.view, 0.0, &o, &a);
    o.flags = ISOSURF_EXTRACT_INVERT;
    isosurf_mesh_report rb = mesh_and_check(&f.view, 0.0, &o, &b);
    CHECK_CLOSED_MANIFOLD(rb, "mt inverted sphere");
    CHECK(ra.volume > 0);
    CHECK_NEAR(rb.volume, -ra.volume, 1e-6 * fabs(ra.volume));
    CHECK(b.vertex_count == crossed_edges(&f.view, 0.0, 1));
    CHECK(b.vertex_count == a.vertex_count && b.triangle_count == a.triangle_count);
    CHECK(memcmp(a.positions, b.positions, 3 * sizeof(float) * a.vertex_count) == 0);
    CHECK(same_triangles_reversed(&a, &b));
    size_t flipped = 0;
    for (size_t q = 0; q < 3 * a.vertex_count; q++)
        flipped += a.normals[q] == -b.normals[q];
    CHECK(flipped == 3 * a.vertex_count);
    isosurf_mesh_free(&b);

    check_negative_scale(&f.view, 0.0, &mt_opts);
    check_no_normals_same(&f.view, 0.0, &mt_opts, &a);
    isosurf_mesh_free(&a);

    check_flat_empty(&f.view, &mt_opts);
    for (int corner = 0; corner < 8; corner++) {
        float cube[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
        cube[corner] = 1;
        isosurf_volume tiny;
        isosurf_volume_init(&tiny, cube, ISOSURF_F32, 2, 2, 2);
        isosurf_mesh_report r = mesh_and_check(&tiny, 0.0, &mt_opts, &b);
        /* corners 0 and 7 are in all six tetrahedra, the others in two */
        int ends = corner == 0 || corner == 7;
        CHECK_MSG(b.vertex_count == (ends ? 7u : 4u) && b.triangle_count == (ends ? 6u : 2u),
                  "corner %d: V %zu F %zu", corner, b.vertex_count, b.triangle_count);
        CHECK(r.oriented && r.degenerate_triangles == 0 && r.nonmanifold_edges == 0);
        /* the open fan faces away from the inside corner */
        double cx = corner & 1, cy = corner >> 1 & 1, cz = corner >> 2, dot = 0;
        for (size_t t = 0; t < b.triangle_count; t++) {
            const float *p0 = b.positions + 3 * b.indices[3 * t],
                        *p1 = b.positions + 3 * b.indices[3 * t + 1],
                        *p2 = b.positions + 3 * b.indices[3 * t + 2];
            double u[3], w[3], mid[3];
            for (int d = 0; d < 3; d++) {
                u[d] = p1[d] - p0[d];
                w[d] = p2[d] - p0[d];
                mid[d] = (p0[d] + p1[d] + p2[d]) / 3;
            }
            double nn[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                            u[0] * w[1] - u[1] * w[0]};
            double out[3] = {mid[0] - cx, mid[1] - cy, mid[2] - cz};
            double s = nn[0] * out[0] + nn[1] * out[1] + nn[2] * out[2];
            dot += s > 0 ? 1 : -1;
        }
        CHECK_MSG(dot == (double)b.triangle_count, "corner %d: triangles face inward", corner);
        isosurf_mesh_free(&b);
    }
    isosurf_volume_data_free(&f);
}

static void mt_padded_gyroid_check(const char *what, const isosurf_volume *v,
                                   const isosurf_mesh_report *r, const isosurf_mesh *m)
{
    CHECK_CLOSED_MANIFOLD(*r, what);
    CHECK(m->vertex_count == crossed_edges(v, 0.0, 0));
    CHECK(r->volume > 0);
    printf("%s: V %zu F %zu euler %lld\n", what, m->vertex_count, m->triangle_count, r->euler);
}

static void mt_padded_noise_check(const char *what, const isosurf_volume *v,
                                  const isosurf_mesh_report *r, const isosurf_mesh *m)
{
    (void)v;
    CHECK_CLOSED_MANIFOLD(*r, what);
    CHECK(m->triangle_count == 0 || r->volume > 0);
}

/* Padded gyroid and seeded noise: closed level sets of rich topology, with
 * saddles that sn joins into non-manifold edges; mt has none. */
static void check_gyroid_noise(void)
{
    static const size_t sizes[] = {32, 48, 64};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        char what[64];
        snprintf(what, sizeof what, "mt padded gyroid n=%zu", sizes[si]);
        check_padded_with(ISOSURF_FIELD_GYROID, sizes[si], 0, &mt_opts, what,
                          mt_padded_gyroid_check);
    }
    for (uint64_t seed = 1; seed <= 6; seed++) {
        size_t n = 24 + 8 * (size_t)seed;
        char what[64];
        snprintf(what, sizeof what, "mt padded noise seed %llu n=%zu", (unsigned long long)seed, n);
        check_padded_with(ISOSURF_FIELD_NOISE, n, seed, &mt_opts, what, mt_padded_noise_check);
    }
    for (uint64_t seed = 0; seed < 4; seed++) {
        isosurf_volume_data f = make_field(ISOSURF_FIELD_METABALLS, 40, seed);
        isosurf_volume_data p = pad_field(&f, 0.0f);
        isosurf_mesh m;
        isosurf_mesh_report r = mesh_and_check(&p.view, 0.5, &mt_opts, &m);
        char what[64];
        snprintf(what, sizeof what, "mt padded metaballs seed %llu", (unsigned long long)seed);
        CHECK_CLOSED_MANIFOLD(r, what);
        CHECK_MSG(m.triangle_count > 0 && r.volume > 0, "%s: F %zu volume %g", what,
                  m.triangle_count, r.volume);
        isosurf_mesh_free(&m);
        isosurf_volume_data_free(&p);
        isosurf_volume_data_free(&f);
    }
}

static void check_determinism(void)
{
    uint64_t s = 99;
    check_threads_identical_standard(&mt_opts, &s);

    isosurf_volume_data r;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&r, ISOSURF_U8, 33, 40, 27, NULL, &err), &err);
    uint8_t *u = r.data;
    for (size_t q = 0; q < 33 * 40 * 27; q++)
        u[q] = (uint8_t)(rng_next(&s) % 3);
    check_threads_identical(&r.view, 1.0, &mt_opts, 4, "random ternary u8");
    isosurf_volume_data_free(&r);
}

/* Integer volumes of values {0, 1, 2} padded with 0, level 1: a third of the
 * samples on the level (inside), inside pieces touching along edges and at
 * corners everywhere. Marching tetrahedra has no ambiguous case, so every
 * mesh is closed and manifold, and the margin keeps every triangle's area
 * above zero. */
static void check_integer(void)
{
    uint64_t s = 7;
    size_t cases = 0, degenerate = 0;
    for (int trial = 0; trial < 300; trial++) {
        isosurf_volume_data v = make_ternary(&s, trial);
        isosurf_mesh m;
        isosurf_mesh_report r = mesh_and_check(&v.view, 1.0, &mt_opts, &m);
        char what[64];
        snprintf(what, sizeof what, "mt ternary trial %d", trial);
        CHECK_CLOSED_MANIFOLD(r, what);
        CHECK_MSG(m.vertex_count == crossed_edges(&v.view, 1.0, 0), "%s: vertex count", what);
        CHECK_MSG(m.triangle_count == 0 || r.volume > 0, "%s: volume %g", what, r.volume);
        degenerate += r.degenerate_triangles;
        cases += m.triangle_count > 0;
        isosurf_mesh_free(&m);
        isosurf_volume_data_free(&v);
    }
    printf("mt ternary: %zu non-empty meshes, %zu degenerate triangles\n", cases, degenerate);
    CHECK(cases > 250);
    CHECK_MSG(degenerate == 0, "%zu degenerate triangles", degenerate);
}

/*
 * A linear field f = i - 2j + 3k in grid units, on a grid with uneven
 * spacing and an offset origin: linear interpolation along any edge is
 * exact, so every vertex lies on the plane f = level (level 0.37 keeps every
 * crossing at least 0.37/4 of its edge off the samples, past the margin),
 * and every normal is the exact unit gradient, pointing down the field.
 */
static void check_linear(void)
{
    size_t n[3] = {14, 11, 9};
    double sp[3] = {0.5, 1.25, 2.0}, org[3] = {-3.0, 1.5, 10.0}, level = 0.37;
    isosurf_volume_data v;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&v, ISOSURF_F64, n[0], n[1], n[2], NULL, &err), &err);
    double *d = v.data;
    for (size_t k = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++)
                d[(k * n[1] + j) * n[0] + i] = (double)i - 2.0 * (double)j + 3.0 * (double)k;
    for (int a = 0; a < 3; a++) {
        v.view.spacing[a] = sp[a];
        v.view.origin[a] = org[a];
    }
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_and_check(&v.view, level, &mt_opts, &m);
    CHECK(m.triangle_count > 0 && r.oriented && r.nonmanifold_edges == 0 &&
          r.degenerate_triangles == 0 && r.components == 1 && r.euler == 1);
    CHECK(m.vertex_count == crossed_edges(&v.view, level, 0));
    double g[3] = {1.0 / sp[0], -2.0 / sp[1], 3.0 / sp[2]};
    double glen = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]), worst = 0, worst_n = 0;
    for (size_t p = 0; p < m.vertex_count; p++) {
        const float *x = m.positions + 3 * p, *nv = m.normals + 3 * p;
        double f = 0;
        for (int a = 0; a < 3; a++) {
            f += g[a] * ((double)x[a] - org[a]);
            double e = fabs(nv[a] + g[a] / glen);
            worst_n = e > worst_n ? e : worst_n;
        }
        double e = fabs(f - level) / glen; /* world distance to the plane */
        worst = e > worst ? e : worst;
    }
    printf("mt linear: V %zu F %zu, worst distance to the plane %.3g, normal error %.3g\n",
           m.vertex_count, m.triangle_count, worst, worst_n);
    CHECK_MSG(worst < 1e-5, "linear field: a vertex %g off the plane", worst);
    CHECK_MSG(worst_n < 1e-6, "linear field: a normal off by %g", worst_n);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&v);
}

/* NaN samples are outside; NaN and Inf never give non-finite coordinates or
 * normals, and the mesh stays closed and manifold (its topology is the
 * inside mask's alone). */
static void check_nan_samples(void)
{
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_nan_metaballs(&mt_opts, &m);
    CHECK_CLOSED_MANIFOLD(r, "mt metaballs with NaN and Inf");
    CHECK(m.triangle_count > 0);
    isosurf_mesh_free(&m);
}

static void check_allocation_failures(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 24, 0);
    CHECK(check_extract_allocation_failures(&f.view, 0.0, &mt_opts, "mt") > 3);
    isosurf_volume_data_free(&f);
}

int main(void)
{
    check_method_name(ISOSURF_METHOD_MT, "mt");
    check_sphere_torus();
    check_flags();
    check_gyroid_noise();
    check_determinism();
    check_integer();
    check_linear();
    check_nan_samples();
    check_allocation_failures();
    check_extract_cancel(&mt_opts, 48);
    return test_finish("test_marching_tetrahedra");
}
