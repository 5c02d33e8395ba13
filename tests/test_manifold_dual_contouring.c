/*
 * test_manifold_dual_contouring.c - manifold dual contouring
 * (ISOSURF_METHOD_MDC): one vertex per piece of the mc table's polygons in
 * each cell, a polygon that holds both segments of an ambiguous face being
 * split in two. On seeded noise (sizes 8-32, three levels, padded so the
 * level sets close) and random three-valued volumes, where dc has
 * non-manifold edges and vertices, mdc has none: closed, manifold (edges and
 * vertices), oriented, the Euler characteristic and component count of mc on
 * the same field, and exactly one vertex per mc polygon plus one per split
 * polygon, both counted here from the mc table. The fields include many
 * faces where the unsplit dual would pinch (doubly joined faces, counted
 * here), so the test fails if the split is lost. Where the level set
 * reaches the grid border: a boundary, but still no non-manifold edge or
 * vertex and no unreferenced vertex. Where no cell has two
 * pieces, mdc is dc, byte for byte. Identical output for 1-4 threads.
 */
#include "extract_util.h"
#include "mc_table.h"

static const isosurf_extract_options mdc_opts = {.method = ISOSURF_METHOD_MDC};
static const isosurf_extract_options dc_opts = {.method = ISOSURF_METHOD_DC};

static unsigned cell_code(const isosurf_volume *v, double level, const size_t at[3])
{
    unsigned code = 0;
    for (int q = 0; q < 8; q++)
        code |= (unsigned)(isosurf_volume_sample(v, at[0] + (q & 1), at[1] + ((q >> 1) & 1),
                                                 at[2] + (q >> 2)) >= level)
                << q;
    return code;
}

/* The mc polygon (cycle) of each crossed edge of case `code`. */
static void edge_cycles(unsigned code, int of_edge[12])
{
    mc_cycles cy;
    isosurf__mc_case_cycles(code, &cy);
    for (int e = 0; e < 12; e++)
        of_edge[e] = -1;
    for (int q = 0; q < cy.count; q++)
        for (int e = 0; e < cy.length[q]; e++)
            of_edge[cy.edges[q][e]] = q;
}

/* The edges of face (axis a, side s) of a cell. */
static void face_edges(int a, int s, int out[4])
{
    int corners[4], n = 0;
    mc_face_corners(a, s, corners);
    for (int q = 0; q < 4; q++)
        out[n++] = isosurf__mc_edge_between(corners[q], corners[(q + 1) % 4]);
}

/* Does polygon q of case `code` hold both segments of an ambiguous face? */
static int wraps_a_face(unsigned code, const int of_edge[12], int q)
{
    for (int a = 0; a < 3; a++)
        for (int side = 0; side < 2; side++) {
            int fe[4], hits = 0;
            if (!mc_face_is_ambiguous(code, a, side))
                continue;
            face_edges(a, side, fe);
            for (int t = 0; t < 4; t++)
                hits += of_edge[fe[t]] == q;
            if (hits == 4)
                return 1;
        }
    return 0;
}

/*
 * Over the cells of v: the mc polygons, those that wrap a face (mdc splits
 * each in two), and the interior faces whose four crossed edges belong to ONE
 * polygon in each of the two cells: without the split the two polygons would
 * share both segments of the face, the dual would join their vertices by two
 * coincident edges (one edge of four triangles) and pinch both vertices.
 */
typedef struct mc_census {
    size_t polygons, wrapping, doubly_joined;
} mc_census;

static mc_census census(const isosurf_volume *v, double level)
{
    mc_census n = {0, 0, 0};
    size_t cx = v->dims[0] - 1, cy = v->dims[1] - 1, cz = v->dims[2] - 1;
    for (size_t k = 0; k < cz; k++)
        for (size_t j = 0; j < cy; j++)
            for (size_t i = 0; i < cx; i++) {
                size_t at[3] = {i, j, k};
                unsigned code = cell_code(v, level, at);
                mc_cycles cyc;
                isosurf__mc_case_cycles(code, &cyc);
                n.polygons += (size_t)cyc.count;
                int mine[12];
                edge_cycles(code, mine);
                for (int q = 0; q < cyc.count; q++)
                    n.wrapping += (size_t)wraps_a_face(code, mine, q);
                for (int a = 0; a < 3; a++) {
                    if (at[a] + 1 >= v->dims[a] - 1 || !mc_face_is_ambiguous(code, a, 1))
                        continue;
                    size_t nb[3] = {i, j, k};
                    nb[a]++;
                    int theirs[12], fe[4], ge[4];
                    edge_cycles(cell_code(v, level, nb), theirs);
                    face_edges(a, 1, fe);
                    face_edges(a, 0, ge);
                    int one_here = 1, one_there = 1;
                    for (int q = 1; q < 4; q++) {
                        one_here &= mine[fe[q]] == mine[fe[0]];
                        one_there &= theirs[ge[q]] == theirs[ge[0]];
                    }
                    n.doubly_joined += (size_t)(one_here && one_there);
                }
            }
    return n;
}

static const isosurf_extract_options mc_opts = {.method = ISOSURF_METHOD_MC};

typedef struct tally {
    size_t meshes, dc_bad_meshes, dc_bad, mdc_bad, doubly_joined, wrapping, degenerate[2];
} tally;

/* mdc, dc and mc on one closed field; noise: a smooth field (no zero-area
 * triangles expected, positive volume). */
static void check_field(const isosurf_volume *v, double level, int noise, const char *what,
                        tally *t)
{
    isosurf_mesh m, d;
    isosurf_mesh_report r = mesh_and_check(v, level, &mdc_opts, &m);
    isosurf_mesh_report rd = mesh_and_check(v, level, &dc_opts, &d);
    isosurf_mesh_report rc = mesh_and_check(v, level, &mc_opts, NULL);
    mc_census n = census(v, level);
    CHECK_MSG(r.closed && r.boundary_edges == 0 && r.nonmanifold_edges == 0 &&
                  r.nonmanifold_vertices == 0 && r.oriented && r.unreferenced_vertices == 0 &&
                  (!noise || r.degenerate_triangles == 0),
              "mdc %s: closed %d boundary %zu nm-edges %zu nm-verts %zu oriented %d degenerate "
              "%zu unreferenced %zu (doubly joined faces %zu)",
              what, r.closed, r.boundary_edges, r.nonmanifold_edges, r.nonmanifold_vertices,
              r.oriented, r.degenerate_triangles, r.unreferenced_vertices, n.doubly_joined);
    CHECK_MSG(r.euler == rc.euler && r.components == rc.components,
              "mdc %s: euler %lld components %zu, mc: %lld %zu", what, r.euler, r.components,
              rc.euler, rc.components);
    CHECK_MSG(m.vertex_count == n.polygons + n.wrapping,
              "mdc %s: %zu vertices, %zu mc polygons + %zu split", what, m.vertex_count,
              n.polygons, n.wrapping);
    if (noise)
        CHECK_MSG(r.volume > 0, "mdc %s: volume %g", what, r.volume);
    t->meshes += m.triangle_count > 0;
    t->dc_bad += rd.nonmanifold_edges + rd.nonmanifold_vertices;
    t->dc_bad_meshes += rd.nonmanifold_edges + rd.nonmanifold_vertices > 0;
    t->mdc_bad += r.nonmanifold_edges + r.nonmanifold_vertices;
    t->doubly_joined += n.doubly_joined;
    t->wrapping += n.wrapping;
    t->degenerate[0] += rd.degenerate_triangles;
    t->degenerate[1] += r.degenerate_triangles;
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&d);
}

static void print_tally(const char *what, const tally *t)
{
    printf("%s: %zu meshes; dc non-manifold in %zu, %zu nm edges+vertices; mdc %zu (%zu doubly "
           "joined faces, %zu split polygons); zero-area triangles dc %zu, mdc %zu\n",
           what, t->meshes, t->dc_bad_meshes, t->dc_bad, t->mdc_bad, t->doubly_joined,
           t->wrapping, t->degenerate[0], t->degenerate[1]);
}

static void check_random_fields(void)
{
    /* Seeded smooth noise: its lattice has 8 cells per axis, so size 8 has
     * a feature per cell and many ambiguous faces, size 32 few. Three levels
     * around the median; the padding is outside at each. */
    static const double levels[3] = {-0.15, 0.0, 0.15};
    tally noise = {0};
    for (size_t n = 8; n <= 32; n += 3)
        for (uint64_t seed = 1; seed <= 3; seed++)
            for (int li = 0; li < 3; li++) {
                isosurf_volume_data f = make_field(ISOSURF_FIELD_NOISE, n, seed);
                isosurf_volume_data p = pad_field(&f, -10.0f);
                char what[80];
                snprintf(what, sizeof what, "noise n=%zu seed %llu level %g", n,
                         (unsigned long long)seed, levels[li]);
                check_field(&p.view, levels[li], 1, what, &noise);
                isosurf_volume_data_free(&p);
                isosurf_volume_data_free(&f);
            }
    print_tally("seeded noise", &noise);
    /* {0, 1, 2} with a third at the level: ambiguous faces everywhere. */
    tally ternary = {0};
    uint64_t s = 11;
    for (int trial = 0; trial < 200; trial++) {
        isosurf_volume_data p = make_ternary(&s, trial);
        char what[64];
        snprintf(what, sizeof what, "ternary trial %d", trial);
        check_field(&p.view, 1.0, 0, what, &ternary);
        isosurf_volume_data_free(&p);
    }
    print_tally("three-valued", &ternary);
    /* The fields are hard: dc is non-manifold on most of them, and they have
     * many faces where an unsplit mdc would be. */
    CHECK(noise.meshes == 81 && noise.dc_bad_meshes > 60 && noise.doubly_joined > 20);
    CHECK(ternary.meshes > 180 && ternary.dc_bad_meshes > 150 && ternary.doubly_joined > 100);
    CHECK(noise.mdc_bad == 0 && ternary.mdc_bad == 0);
}

/*
 * Level sets that reach the grid border (unpadded noise, and slabs one and
 * two cells thick): a boundary there, and still no non-manifold edge or
 * vertex and no unreferenced vertex (a border piece whose crossings with a
 * dual polygon fall into several runs gets a vertex per run, one with none
 * gets none), while dc has non-manifold elements on most of them.
 */
static void check_open_fields(void)
{
    static const double levels[3] = {-0.15, 0.0, 0.15};
    size_t meshes = 0, dc_bad_meshes = 0, boundary = 0;
    for (size_t n = 8; n <= 32; n += 6)
        for (uint64_t seed = 1; seed <= 2; seed++)
            for (int li = 0; li < 3; li++) {
                isosurf_volume_data f = make_field(ISOSURF_FIELD_NOISE, n, seed);
                isosurf_volume views[3] = {f.view, f.view, f.view};
                views[1].dims[2] = 2; /* one cell thick: both borders in one cell */
                views[2].dims[1] = 3;
                for (int w = 0; w < 3; w++) {
                    isosurf_mesh m;
                    isosurf_mesh_report r = mesh_and_check(&views[w], levels[li], &mdc_opts, &m);
                    isosurf_mesh_report rd = mesh_and_check(&views[w], levels[li], &dc_opts, NULL);
                    CHECK_MSG(r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0 &&
                                  r.unreferenced_vertices == 0 && r.oriented,
                              "mdc open noise n=%zu seed %llu level %g view %d: nm-edges %zu "
                              "nm-verts %zu unreferenced %zu oriented %d",
                              n, (unsigned long long)seed, levels[li], w, r.nonmanifold_edges,
                              r.nonmanifold_vertices, r.unreferenced_vertices, r.oriented);
                    meshes += m.triangle_count > 0;
                    boundary += r.boundary_edges;
                    dc_bad_meshes += rd.nonmanifold_edges + rd.nonmanifold_vertices > 0;
                    isosurf_mesh_free(&m);
                }
                isosurf_volume_data_free(&f);
            }
    printf("open noise: %zu meshes, %zu boundary edges; dc non-manifold in %zu\n", meshes,
           boundary, dc_bad_meshes);
    CHECK(meshes > 80 && boundary > 0 && dc_bad_meshes > 60);
}

/* No cell with two pieces: mdc is dc. Padded gyroid: mdc closed and manifold. */
static void check_same_as_dc(void)
{
    static const isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_TORUS,
                                               ISOSURF_FIELD_BOX, ISOSURF_FIELD_CSG};
    for (size_t ki = 0; ki < 4; ki++) {
        isosurf_volume_data f = make_field(kinds[ki], 40, 0);
        isosurf_mesh a, b;
        isosurf_mesh_report r = mesh_and_check(&f.view, 0.0, &mdc_opts, &a);
        mesh_and_check(&f.view, 0.0, &dc_opts, &b);
        CHECK_CLOSED_MANIFOLD(r, isosurf_field_get_info(kinds[ki])->name);
        CHECK_MSG(meshes_identical(&a, &b), "%s: mdc differs from dc",
                  isosurf_field_get_info(kinds[ki])->name);
        isosurf_mesh_free(&a);
        isosurf_mesh_free(&b);
        isosurf_volume_data_free(&f);
    }
    for (size_t n = 32; n <= 64; n += 16) {
        isosurf_volume_data f = make_field(ISOSURF_FIELD_GYROID, n, 0);
        isosurf_volume_data p = pad_field(&f, -10.0f);
        isosurf_mesh m, d;
        isosurf_mesh_report r = mesh_and_check(&p.view, 0.0, &mdc_opts, &m);
        isosurf_mesh_report rd = mesh_and_check(&p.view, 0.0, &dc_opts, &d);
        char what[64];
        snprintf(what, sizeof what, "mdc padded gyroid n=%zu", n);
        printf("%s: dc nm-edges %zu, mdc %zu\n", what, rd.nonmanifold_edges,
               r.nonmanifold_edges);
        CHECK_CLOSED_MANIFOLD(r, what);
        CHECK(rd.nonmanifold_edges > 0);
        isosurf_mesh_free(&m);
        isosurf_mesh_free(&d);
        isosurf_volume_data_free(&p);
        isosurf_volume_data_free(&f);
    }
}

static void check_determinism(void)
{
    isosurf_volume_data g = make_field(ISOSURF_FIELD_NOISE, 64, 3);
    check_threads_identical(&g.view, 0.0, &mdc_opts, 4, "mdc noise 64");
    isosurf_volume thin = g.view;
    thin.dims[2] = 21;
    isosurf_extract_options o = mdc_opts;
    o.dc.clamp = 1;
    check_threads_identical(&thin, 0.0, &o, 4, "mdc clamped noise 64x64x21");
    isosurf_volume_data_free(&g);
    /* Many split polygons, across slab boundaries (slabs of 4 layers). */
    isosurf_volume_data f = make_field(ISOSURF_FIELD_NOISE, 14, 2);
    isosurf_volume_data p = pad_field(&f, -10.0f);
    CHECK(census(&p.view, 0.15).wrapping > 20);
    check_threads_identical(&p.view, 0.15, &mdc_opts, 4, "mdc padded noise 14");
    isosurf_volume_data_free(&p);
    isosurf_volume_data_free(&f);
    check_method_name(ISOSURF_METHOD_MDC, "mdc");
}

int main(void)
{
    check_random_fields();
    check_open_fields();
    check_same_as_dc();
    check_determinism();
    return test_finish("test_manifold_dual_contouring");
}
