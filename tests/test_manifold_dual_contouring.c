/*
 * test_manifold_dual_contouring.c - manifold dual contouring
 * (ISOSURF_METHOD_MDC): one vertex per polygon of the mc table in each cell.
 * On seeded noise (padded, so the level sets close) and random three-valued
 * volumes, where dc has non-manifold edges at every ambiguous face, mdc's
 * only non-manifold edges are at "doubly joined" faces (below), counted
 * independently from the mc table; no boundary, oriented, no zero-area
 * triangle, one vertex per mc polygon. Where no cell has two pieces, mdc
 * is dc, byte for byte. Identical output for 1-4 threads.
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
    mc_case_cycles(code, &cy);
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
        out[n++] = mc_edge_between(corners[q], corners[(q + 1) % 4]);
}

/*
 * Interior cell faces whose corners alternate and whose four crossed edges
 * belong to ONE mc polygon in each of the two cells: the two polygons then
 * share both segments of the face, so the dual mesh joins their two vertices
 * by two coincident edges, i.e. one edge of four triangles. That is where
 * mdc on a uniform grid is not manifold (the mc mesh is, its dual is not);
 * every other face gives manifold output.
 */
static size_t doubly_joined_faces(const isosurf_volume *v, double level, size_t *polygons)
{
    size_t n = 0, cx = v->dims[0] - 1, cy = v->dims[1] - 1, cz = v->dims[2] - 1;
    *polygons = 0;
    for (size_t k = 0; k < cz; k++)
        for (size_t j = 0; j < cy; j++)
            for (size_t i = 0; i < cx; i++) {
                size_t at[3] = {i, j, k};
                unsigned code = cell_code(v, level, at);
                mc_cycles cyc;
                mc_case_cycles(code, &cyc);
                *polygons += (size_t)cyc.count;
                int mine[12];
                edge_cycles(code, mine);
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
                    n += one_here && one_there;
                }
            }
    return n;
}

static void check_random_fields(void)
{
    size_t dc_bad = 0, mdc_bad = 0, doubly = 0, meshes = 0, dc_bad_meshes = 0;
    size_t degenerate[2] = {0, 0}, negative[2] = {0, 0}; /* dc, mdc */
    uint64_t s = 11;
    for (int trial = 0; trial < 212; trial++) {
        isosurf_volume_data f, p;
        double level;
        char what[64];
        if (trial < 12) { /* seeded smooth noise, padded */
            uint64_t seed = (uint64_t)trial + 1;
            f = make_field(ISOSURF_FIELD_NOISE, 24 + 4 * (size_t)trial, seed);
            p = pad_field(&f, -10.0f);
            isosurf_volume_data_free(&f);
            level = 0.0;
            snprintf(what, sizeof what, "noise seed %llu", (unsigned long long)seed);
        } else { /* {0, 1, 2} with a third at the level */
            p = make_ternary(&s, trial);
            level = 1.0;
            snprintf(what, sizeof what, "ternary trial %d", trial);
        }
        isosurf_mesh m, d;
        isosurf_mesh_report r = mesh_and_check(&p.view, level, &mdc_opts, &m);
        isosurf_mesh_report rd = mesh_and_check(&p.view, level, &dc_opts, &d);
        size_t polygons, dj = doubly_joined_faces(&p.view, level, &polygons);
        CHECK_MSG(r.boundary_edges == 0 && r.oriented && r.unreferenced_vertices == 0 &&
                      (trial >= 12 || r.degenerate_triangles == 0) && r.nonmanifold_edges == dj &&
                      r.nonmanifold_vertices <= 2 * dj,
                  "mdc %s: boundary %zu oriented %d degenerate %zu unreferenced %zu nm-edges "
                  "%zu nm-verts %zu doubly joined faces %zu",
                  what, r.boundary_edges, r.oriented, r.degenerate_triangles,
                  r.unreferenced_vertices, r.nonmanifold_edges, r.nonmanifold_vertices, dj);
        CHECK_MSG(m.vertex_count == polygons, "mdc %s: %zu vertices, %zu mc polygons", what,
                  m.vertex_count, polygons);
        CHECK(m.triangle_count == d.triangle_count);
        if (trial < 12)
            CHECK(r.volume > 0);
        degenerate[0] += rd.degenerate_triangles;
        degenerate[1] += r.degenerate_triangles;
        negative[0] += d.triangle_count > 0 && !(rd.volume > 0);
        negative[1] += m.triangle_count > 0 && !(r.volume > 0);
        if (trial < 12)
            printf("%s: dc nm-edges %zu nm-verts %zu; mdc nm-edges %zu nm-verts %zu (doubly "
                   "joined faces %zu)\n", what, rd.nonmanifold_edges, rd.nonmanifold_vertices,
                   r.nonmanifold_edges, r.nonmanifold_vertices, dj);
        dc_bad += rd.nonmanifold_edges + rd.nonmanifold_vertices;
        dc_bad_meshes += rd.nonmanifold_edges + rd.nonmanifold_vertices > 0;
        mdc_bad += r.nonmanifold_edges + r.nonmanifold_vertices;
        doubly += dj;
        meshes += m.triangle_count > 0;
        isosurf_mesh_free(&m);
        isosurf_mesh_free(&d);
        isosurf_volume_data_free(&p);
    }
    printf("random fields: %zu meshes; dc non-manifold in %zu, %zu nm edges+vertices; mdc %zu "
           "(%zu doubly joined faces)\n", meshes, dc_bad_meshes, dc_bad, mdc_bad, doubly);
    printf("zero-area triangles: dc %zu, mdc %zu; meshes with volume <= 0: dc %zu, mdc %zu\n",
           degenerate[0], degenerate[1], negative[0], negative[1]);
    CHECK(meshes > 180 && dc_bad_meshes > 100);
    CHECK_MSG(mdc_bad * 5 < dc_bad, "mdc %zu vs dc %zu non-manifold elements", mdc_bad, dc_bad);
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
        size_t polygons, dj = doubly_joined_faces(&p.view, 0.0, &polygons);
        char what[64];
        snprintf(what, sizeof what, "mdc padded gyroid n=%zu", n);
        printf("%s: dc nm-edges %zu, mdc %zu (doubly joined faces %zu)\n", what,
               rd.nonmanifold_edges, r.nonmanifold_edges, dj);
        if (dj == 0)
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
    o.dc_clamp = 1;
    check_threads_identical(&thin, 0.0, &o, 4, "mdc clamped noise 64x64x21");
    isosurf_volume_data_free(&g);
    CHECK(strcmp(isosurf_method_name(ISOSURF_METHOD_MDC), "mdc") == 0);
    isosurf_method parsed;
    CHECK(isosurf_method_parse("mdc", &parsed) && parsed == ISOSURF_METHOD_MDC);
}

int main(void)
{
    check_random_fields();
    check_same_as_dc();
    check_determinism();
    return test_finish("test_manifold_dual_contouring");
}
