/*
 * test_surface_nets.c - surface nets (ISOSURF_METHOD_SN): one vertex per
 * active cell, closed oriented meshes of closed level sets with the right
 * Euler characteristic, area and volume converging, identical output for any
 * thread count, outward normals, and integer volumes at integer levels.
 */
#include "extract_util.h"

static const isosurf_extract_options sn_opts = {.method = ISOSURF_METHOD_SN};

/* Cells whose eight corners are not all on one side (inside: f >= level, or
 * f < level when inverted), counted straight from the samples. */
static size_t active_cells(const isosurf_volume *v, double level, int invert)
{
    size_t n = 0;
    for (size_t k = 0; k + 1 < v->dims[2]; k++)
        for (size_t j = 0; j + 1 < v->dims[1]; j++)
            for (size_t i = 0; i + 1 < v->dims[0]; i++) {
                int in = 0;
                for (int q = 0; q < 8; q++) {
                    double f = isosurf_volume_sample(v, i + (q & 1), j + ((q >> 1) & 1),
                                                     k + (q >> 2));
                    in += invert ? f < level : f >= level;
                }
                n += in != 0 && in != 8;
            }
    return n;
}

/* Every vertex lies strictly inside the box of the grid. */
static int vertices_in_grid(const isosurf_mesh *m, const isosurf_volume *v)
{
    for (size_t p = 0; p < m->vertex_count; p++)
        for (int a = 0; a < 3; a++) {
            double s = v->spacing[a] ? v->spacing[a] : 1.0;
            double g = (m->positions[3 * p + a] - v->origin[a]) / s;
            if (!(g > 0 && g < (double)(v->dims[a] - 1)))
                return 0;
        }
    return 1;
}

static void sn_shape_check(const char *what, const isosurf_volume *v,
                           const isosurf_mesh_report *r, const isosurf_mesh *m)
{
    CHECK_MSG(r->volume > 0, "%s: volume %g", what, r->volume);
    size_t cells = active_cells(v, 0.0, 0);
    CHECK_MSG(m->vertex_count == cells, "%s: %zu vertices, %zu active cells", what,
              m->vertex_count, cells);
    CHECK(vertices_in_grid(m, v));
}

static void check_sphere_torus(void)
{
    check_sphere_torus_with(&sn_opts, "sn", sn_shape_check);
}

/* Inverting swaps the sides: the same surface, reversed winding. A negative
 * value_scale does the same. NO_NORMALS leaves normals NULL. */
static void check_flags(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 32, 0);
    isosurf_extract_options o = sn_opts;
    isosurf_mesh a, b;
    isosurf_mesh_report ra = mesh_and_check(&f.view, 0.0, &o, &a);
    o.flags = ISOSURF_EXTRACT_INVERT;
    isosurf_mesh_report rb = mesh_and_check(&f.view, 0.0, &o, &b);
    CHECK(ra.closed && rb.closed && ra.oriented && rb.oriented);
    CHECK_NEAR(rb.volume, -ra.volume, 1e-6 * fabs(ra.volume));
    CHECK(b.vertex_count == active_cells(&f.view, 0.0, 1));
    isosurf_mesh_free(&b);

    check_negative_scale(&f.view, 0.0, &sn_opts);
    check_no_normals_same(&f.view, 0.0, &sn_opts, &a);
    isosurf_mesh_free(&a);

    /* Too few samples for a cell, or for a quad. */
    check_flat_empty(&f.view, &sn_opts);
    float cube[8] = {1, -1, -1, -1, -1, -1, -1, -1};
    isosurf_volume tiny;
    isosurf_volume_init(&tiny, cube, ISOSURF_F32, 2, 2, 2);
    mesh_and_check(&tiny, 0.0, &sn_opts, &b);
    CHECK(b.vertex_count == 1 && b.triangle_count == 0); /* every edge is on the border */
    isosurf_mesh_free(&b);
    isosurf_volume_data_free(&f);
}

/* What every surface nets mesh of a closed level set has, ambiguous faces
 * or not: no boundary edge, every vertex used, consistent orientation across
 * manifold edges, no zero-area triangle, one vertex per active cell, a
 * positive volume; and exactly one non-manifold edge per ambiguous face. */
#define CHECK_SN_CLOSED(r, m, v, level, what)                                                      \
    do {                                                                                           \
        size_t amb_ = ambiguous_faces(v, level);                                                   \
        CHECK_MSG((r).boundary_edges == 0 && (r).unreferenced_vertices == 0 && (r).oriented &&     \
                      (r).degenerate_triangles == 0 && (r).nonmanifold_edges == amb_,              \
                  "%s: boundary %zu unreferenced %zu oriented %d degenerate %zu nm-edges %zu "     \
                  "ambiguous faces %zu",                                                           \
                  what, (r).boundary_edges, (r).unreferenced_vertices, (r).oriented,               \
                  (r).degenerate_triangles, (r).nonmanifold_edges, amb_);                          \
        CHECK_MSG((m).vertex_count == active_cells(v, level, 0), "%s: vertex count", what);        \
        CHECK_MSG((m).triangle_count == 0 || (r).volume > 0, "%s: volume %g", what, (r).volume);   \
    } while (0)

/*
 * Padded gyroid and seeded noise: closed level sets of rich topology. NOT
 * manifold: both fields have cell faces whose corners alternate (saddles of
 * the field near the level), where plain surface nets, with one vertex per
 * cell, joins the two sheets that pass the face; each such face gives one
 * edge used by four triangles and two non-manifold vertices (e.g. 54 edges
 * for the padded gyroid at n = 64). So "closed" in isosurf_mesh_check's
 * sense (no boundary and no non-manifold edge) does not hold; what does is
 * CHECK_SN_CLOSED. Splitting such vertices (manifold dual contouring) would
 * be a later option.
 */
static void sn_padded_gyroid_check(const char *what, const isosurf_volume *v,
                                   const isosurf_mesh_report *r, const isosurf_mesh *m)
{
    CHECK_SN_CLOSED(*r, *m, v, 0.0, what);
    printf("%s: V %zu F %zu nm-edges %zu nm-verts %zu\n", what, m->vertex_count,
           m->triangle_count, r->nonmanifold_edges, r->nonmanifold_vertices);
}

static void sn_padded_noise_check(const char *what, const isosurf_volume *v,
                                  const isosurf_mesh_report *r, const isosurf_mesh *m)
{
    CHECK_SN_CLOSED(*r, *m, v, 0.0, what);
}

static void check_gyroid_noise(void)
{
    static const size_t sizes[] = {32, 48, 64};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        char what[64];
        snprintf(what, sizeof what, "sn padded gyroid n=%zu", sizes[si]);
        check_padded_with(ISOSURF_FIELD_GYROID, sizes[si], 0, &sn_opts, what,
                          sn_padded_gyroid_check);
    }
    for (uint64_t seed = 1; seed <= 6; seed++) {
        size_t n = 24 + 8 * (size_t)seed;
        char what[64];
        snprintf(what, sizeof what, "sn padded noise seed %llu n=%zu", (unsigned long long)seed,
                 n);
        check_padded_with(ISOSURF_FIELD_NOISE, n, seed, &sn_opts, what, sn_padded_noise_check);
    }
}

static void check_determinism(void)
{
    uint64_t s = 99;
    check_threads_identical_standard(&sn_opts, &s);
}

/*
 * Integer volumes of values {0, 1, 2} padded with 0, level 1 (a third of the
 * samples on the level). NOT manifold in general: random data is full of
 * faces with alternating corners (inside pieces touching along a grid edge),
 * and surface nets, with one vertex per cell, joins the sheets there (about
 * 9 in 10 of these meshes have non-manifold edges and vertices). What holds
 * is CHECK_SN_CLOSED: no boundary edge, oriented, every vertex used, one
 * vertex per active cell, exactly one non-manifold edge per ambiguous face,
 * and no zero-area triangle although many samples sit on the level.
 * Manifold, closed and Euler 2 are checked on balls of voxels (no ambiguous
 * faces).
 */
static void check_integer(void)
{
    uint64_t s = 7;
    size_t nonmanifold = 0, cases = 0, degenerate = 0;
    for (int trial = 0; trial < 300; trial++) {
        isosurf_volume_data v = make_ternary(&s, trial);
        isosurf_mesh m;
        isosurf_mesh_report r = mesh_and_check(&v.view, 1.0, &sn_opts, &m);
        char what[64];
        snprintf(what, sizeof what, "sn ternary trial %d", trial);
        CHECK_SN_CLOSED(r, m, &v.view, 1.0, what);
        degenerate += r.degenerate_triangles;
        nonmanifold += r.nonmanifold_edges + r.nonmanifold_vertices > 0;
        cases += m.triangle_count > 0;
        isosurf_mesh_free(&m);
        isosurf_volume_data_free(&v);
    }
    printf("sn ternary: %zu of %zu meshes non-manifold, %zu degenerate triangles\n", nonmanifold,
           cases, degenerate);
    CHECK(cases > 250);
    CHECK_MSG(degenerate == 0, "%zu degenerate triangles", degenerate);

    /* Balls of voxels (values 2 inside, 1 on a shell at the level, 0 out). */
    for (int rad = 2; rad <= 9; rad++) {
        size_t n = 2 * (size_t)rad + 5;
        isosurf_volume_data v;
        isosurf_error err;
        CHECK_OK(isosurf_volume_data_alloc(&v, ISOSURF_U8, n, n, n, NULL, &err), &err);
        uint8_t *d = v.data;
        double c = (double)(n - 1) / 2;
        for (size_t k = 0; k < n; k++)
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++) {
                    double x = i - c, y = j - c, z = k - c, q = sqrt(x * x + y * y + z * z);
                    d[(k * n + j) * n + i] = q <= rad - 1 ? 2 : q <= rad ? 1 : 0;
                }
        isosurf_mesh m;
        isosurf_mesh_report r = mesh_and_check(&v.view, 1.0, &sn_opts, &m);
        char what[64];
        snprintf(what, sizeof what, "sn voxel ball r=%d", rad);
        CHECK_CLOSED_MANIFOLD(r, what);
        CHECK(r.euler == 2 && r.volume > 0);
        isosurf_mesh_free(&m);
        isosurf_volume_data_free(&v);
    }
}

/* Translating the grid translates every vertex and changes no index (the
 * diagonals are chosen from grid-relative positions). */
static void check_translation(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_TORUS, 41, 0);
    isosurf_mesh a;
    mesh_and_check(&f.view, 0.0, &sn_opts, &a);
    check_translation_of(&f.view, 0.0, &sn_opts, &a);
    isosurf_mesh_free(&a);
    isosurf_volume_data_free(&f);
}

/* NaN samples are outside; NaN and Inf never give non-finite coordinates or
 * normals. (They make ambiguous faces, hence CHECK_SN_CLOSED.) */
static void check_nan_samples(void)
{
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_nan_metaballs(&sn_opts, &m);
    CHECK(r.boundary_edges == 0 && r.oriented && r.degenerate_triangles == 0 &&
          r.unreferenced_vertices == 0 && m.triangle_count > 0);
    isosurf_mesh_free(&m);
}

/*
 * Constrained relaxation (relax_iterations): the same triangles and normals,
 * a closed mesh still, every vertex inside its own cell (shrunk by the edge
 * margin), a bounded shrinking, identical output for any thread count, and
 * relax 0 (or another method) the same as no relaxation.
 */
static void check_relax(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 48, 0);
    const isosurf_volume *v = &f.view;
    isosurf_extract_options o = sn_opts;
    isosurf_mesh m0, m1, m3, z;
    isosurf_mesh_report r0 = mesh_and_check(v, 0.0, &o, &m0);
    o.sn.relax_iterations = 10;
    o.threads = 1;
    isosurf_mesh_report r1 = mesh_and_check(v, 0.0, &o, &m1);
    o.threads = 3;
    mesh_and_check(v, 0.0, &o, &m3);
    CHECK_MSG(meshes_identical(&m1, &m3), "relax 10: threads 1 and 3 differ");
    CHECK_CLOSED_MANIFOLD(r1, "sn sphere 48 relax 10");
    CHECK(r1.euler == 2 && r1.components == 1);
    CHECK(m1.vertex_count == m0.vertex_count && m1.triangle_count == m0.triangle_count);
    CHECK(memcmp(m1.indices, m0.indices, 3 * sizeof(uint32_t) * m0.triangle_count) == 0);
    CHECK(m1.normals && memcmp(m1.normals, m0.normals, 3 * sizeof(float) * m0.vertex_count) == 0);

    size_t outside = 0, moved = 0;
    for (size_t p = 0; p < m0.vertex_count; p++)
        for (int a = 0; a < 3; a++) {
            double s = v->spacing[a], o0 = v->origin[a];
            double cell = floor(((double)m0.positions[3 * p + a] - o0) / s);
            double g = ((double)m1.positions[3 * p + a] - o0) / s - cell;
            double lo = ISOSURF_EDGE_MARGIN * (1 - 1e-3), hi = 1 - lo;
            outside += !(g >= lo && g <= hi);
            moved += m1.positions[3 * p + a] != m0.positions[3 * p + a];
        }
    CHECK_MSG(outside == 0, "relax 10: %zu coordinates outside their cell", outside);
    CHECK_MSG(moved > m0.vertex_count, "relax 10: only %zu coordinates moved", moved);

    /* Laplacian relaxation shrinks a convex surface (each vertex moves
     * towards the mean of its neighbours, inside the sphere) until the cell
     * boxes stop it. On a smooth field the mean crossings are already within
     * 2% of a cell of the sphere (area error 0.2% here), so relaxing makes
     * the area smaller and its error larger (about 1.9% after 10
     * iterations): bound that, and check the shrinking. */
    double area = 4 * M_PI * 0.75 * 0.75;
    double e0 = fabs(r0.area - area) / area, e1 = fabs(r1.area - area) / area;
    printf("sn sphere 48: area err %.5f unrelaxed, %.5f relax 10\n", e0, e1);
    CHECK_MSG(e1 < 0.03 && r1.area < r0.area && r1.volume < r0.volume,
              "relax 10: area err %.4g, unrelaxed %.4g", e1, e0);

    /* relax 0 is no relaxation; other methods ignore the field. */
    o.sn.relax_iterations = 0;
    o.threads = 2;
    mesh_and_check(v, 0.0, &o, &z);
    CHECK(meshes_identical(&z, &m0));
    isosurf_mesh_free(&z);
    isosurf_mesh a, b;
    isosurf_extract_options mo = {.method = ISOSURF_METHOD_MC};
    mesh_and_check(v, 0.0, &mo, &a);
    mo.sn.relax_iterations = 5;
    mesh_and_check(v, 0.0, &mo, &b);
    CHECK(meshes_identical(&a, &b));
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);

    /* A mesh without triangles (every edge on the border) stays as it is. */
    float cube[8] = {1, -1, -1, -1, -1, -1, -1, -1};
    isosurf_volume tiny;
    isosurf_volume_init(&tiny, cube, ISOSURF_F32, 2, 2, 2);
    o.sn.relax_iterations = 3;
    mesh_and_check(&tiny, 0.0, &o, &a);
    o.sn.relax_iterations = 0;
    mesh_and_check(&tiny, 0.0, &o, &b);
    CHECK(a.vertex_count == 1 && meshes_identical(&a, &b));
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);

    isosurf_mesh_free(&m0);
    isosurf_mesh_free(&m1);
    isosurf_mesh_free(&m3);
    isosurf_volume_data_free(&f);

    /* Non-manifold meshes and an anisotropic grid: still thread-count
     * independent, vertices still used, nothing open. */
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 40, 0);
    isosurf_volume_data pg = pad_field(&g, -10.0f);
    pg.view.spacing[0] = 0.5;
    pg.view.spacing[2] = 2.0;
    o.sn.relax_iterations = 4;
    o.threads = 1;
    mesh_and_check(&pg.view, 0.0, &o, &a);
    for (int t = 2; t <= 4; t++) {
        o.threads = t;
        isosurf_mesh_report r = mesh_and_check(&pg.view, 0.0, &o, &b);
        CHECK_MSG(meshes_identical(&a, &b), "relaxed gyroid: threads %d differ", t);
        CHECK(r.boundary_edges == 0 && r.unreferenced_vertices == 0);
        isosurf_mesh_free(&b);
    }
    CHECK(vertices_in_grid(&a, &pg.view));
    isosurf_mesh_free(&a);
    isosurf_volume_data_free(&pg);
    isosurf_volume_data_free(&g);
}

/* The relaxation's own allocations fail cleanly too. */
static void check_allocation_failures(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 24, 0);
    check_extract_allocation_failures(&f.view, 0.0, &sn_opts, "sn");
    isosurf_extract_options relax = sn_opts;
    relax.sn.relax_iterations = 2;
    check_extract_allocation_failures(&f.view, 0.0, &relax, "sn relax");
    isosurf_volume_data_free(&f);
}

int main(void)
{
    check_method_name(ISOSURF_METHOD_SN, "sn");
    check_sphere_torus();
    check_flags();
    check_gyroid_noise();
    check_determinism();
    check_integer();
    check_translation();
    check_nan_samples();
    check_relax();
    check_allocation_failures();
    check_extract_cancel(&sn_opts, 48);
    return test_finish("test_surface_nets");
}
