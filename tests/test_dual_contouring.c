/*
 * test_dual_contouring.c - dual contouring (ISOSURF_METHOD_DC): sharp
 * features kept on the box and csg fields (exact Hermite data: the vertex of
 * every cell holding a box corner within 1e-3 h of the corner, of every cell
 * crossed by a box edge within 1e-3 h of the edge's line; sampled Hermite
 * data: within 0.1 h), where mc and sn round them off; closed, manifold
 * meshes with the right Euler characteristic, area and volume on sphere,
 * torus, box and csg; non-manifold edges exactly at ambiguous faces (as
 * surface nets, whose quads dc shares); identical output for 1-4 threads;
 * the clamp option; the QEF solver; option errors.
 */
#include "extract_util.h"
#include "qef.h"

static const double box_c[3] = {0.0123, -0.0217, 0.0311};
static const double box_h[3] = {0.4571, 0.5523, 0.4933};

/* dc options with (exact) or without the exact field. */
static isosurf_extract_options dc_opts(field_user *u)
{
    isosurf_extract_options o = {.method = ISOSURF_METHOD_DC};
    if (u) {
        o.dc.field = exact_field;
        o.dc.field_user = u;
    }
    return o;
}

/* vertex[cell] = the dc/sn vertex of cell (i + cx*(j + cy*k)), or -1 when
 * the cell is not active: the vertices are the active cells in raster
 * order. Caller frees. */
static long *cell_vertices(const isosurf_volume *v, double level)
{
    size_t cx = v->dims[0] - 1, cy = v->dims[1] - 1, cz = v->dims[2] - 1;
    long *map = malloc(cx * cy * cz * sizeof *map);
    long next = 0;
    for (size_t k = 0; k < cz; k++)
        for (size_t j = 0; j < cy; j++)
            for (size_t i = 0; i < cx; i++) {
                int in = 0;
                for (int q = 0; q < 8; q++)
                    in += isosurf_volume_sample(v, i + (q & 1), j + ((q >> 1) & 1),
                                                k + (q >> 2)) >= level;
                map[i + cx * (j + cy * k)] = in != 0 && in != 8 ? next++ : -1;
            }
    return map;
}

static double dist3(const float *p, const double q[3])
{
    double d0 = p[0] - q[0], d1 = p[1] - q[1], d2 = p[2] - q[2];
    return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

/* Distance from p to the line through q along axis a. */
static double line_dist(const float *p, const double q[3], int a)
{
    double s = 0;
    for (int b = 0; b < 3; b++)
        if (b != a)
            s += (p[b] - q[b]) * (p[b] - q[b]);
    return sqrt(s);
}

static size_t cell_of(double x, const isosurf_volume *v, int a)
{
    return (size_t)floor((x - v->origin[a]) / v->spacing[a]);
}

/* The sharp-feature errors of a mesh, in units of the spacing h. */
typedef struct feature_error {
    double corner_cell;  /* worst over the corners: the corner cell's vertex */
    double corner_cell_min; /* best over the corners: the corner cell's vertex */
    double corner_near;  /* worst over the corners: the nearest vertex of the mesh */
    double corner_near_min; /* best over the corners: the nearest vertex */
    double edge_cell;    /* worst over cells crossed by an edge (not a corner's) */
    size_t edge_cells;
} feature_error;

/* With `cell_mapped`, the mesh's vertices are one per active cell (dc, sn). */
static feature_error box_features(const isosurf_mesh *m, const isosurf_volume *v, int cell_mapped)
{
    feature_error e = {0, INFINITY, 0, INFINITY, 0, 0};
    double h = v->spacing[0];
    long *map = cell_mapped ? cell_vertices(v, 0.0) : NULL;
    size_t cx = v->dims[0] - 1, cy = v->dims[1] - 1;
    for (int c = 0; c < 8; c++) {
        double q[3];
        size_t at[3];
        for (int a = 0; a < 3; a++) {
            q[a] = box_c[a] + ((c >> a) & 1 ? box_h[a] : -box_h[a]);
            at[a] = cell_of(q[a], v, a);
        }
        double near = INFINITY;
        for (size_t p = 0; p < m->vertex_count; p++) {
            double d = dist3(m->positions + 3 * p, q);
            near = d < near ? d : near;
        }
        e.corner_near = fmax(e.corner_near, near / h);
        e.corner_near_min = fmin(e.corner_near_min, near / h);
        if (map) {
            long vi = map[at[0] + cx * (at[1] + cy * at[2])];
            CHECK(vi >= 0);
            if (vi >= 0) {
                double d = dist3(m->positions + 3 * vi, q) / h;
                e.corner_cell = fmax(e.corner_cell, d);
                e.corner_cell_min = fmin(e.corner_cell_min, d);
            }
        }
    }
    /* Edges along axis a at the four (u, w) sign combinations. */
    for (int a = 0; map && a < 3; a++) {
        int u = (a + 1) % 3, w = (a + 2) % 3;
        for (int sq = 0; sq < 4; sq++) {
            double q[3];
            q[a] = box_c[a];
            q[u] = box_c[u] + (sq & 1 ? box_h[u] : -box_h[u]);
            q[w] = box_c[w] + (sq & 2 ? box_h[w] : -box_h[w]);
            size_t at[3];
            at[u] = cell_of(q[u], v, u);
            at[w] = cell_of(q[w], v, w);
            size_t lo = cell_of(box_c[a] - box_h[a], v, a), hi = cell_of(box_c[a] + box_h[a], v, a);
            for (at[a] = lo + 1; at[a] < hi; at[a]++) { /* lo and hi hold the corners */
                long vi = map[at[0] + cx * (at[1] + cy * at[2])];
                CHECK(vi >= 0);
                if (vi < 0)
                    continue;
                e.edge_cell = fmax(e.edge_cell, line_dist(m->positions + 3 * vi, q, a) / h);
                e.edge_cells++;
            }
        }
    }
    free(map);
    return e;
}

/* Worst distance (in h) from the circle where csg's sphere meets the box's
 * +x face to the vertices of the cells the circle passes through. */
static double csg_crease_error(const isosurf_mesh *m, const isosurf_volume *v, size_t *cells)
{
    long *map = cell_vertices(v, 0.0);
    size_t cx = v->dims[0] - 1, cy = v->dims[1] - 1, cz = v->dims[2] - 1;
    char *seen = calloc(cx * cy * cz, 1);
    const double sc[3] = {box_c[0] + box_h[0], box_c[1], box_c[2]}, r = 0.3;
    double h = v->spacing[0], worst = 0;
    *cells = 0;
    for (int s = 0; s < 20000; s++) {
        double u = 2 * M_PI * s / 20000;
        double q[3] = {sc[0], sc[1] + r * cos(u), sc[2] + r * sin(u)};
        size_t at = cell_of(q[0], v, 0) + cx * (cell_of(q[1], v, 1) + cy * cell_of(q[2], v, 2));
        if (seen[at] || map[at] < 0)
            continue;
        seen[at] = 1;
        ++*cells;
        const float *p = m->positions + 3 * map[at];
        double dy = p[1] - sc[1], dz = p[2] - sc[2], rho = sqrt(dy * dy + dz * dz);
        double d = sqrt((p[0] - sc[0]) * (p[0] - sc[0]) + (rho - r) * (rho - r));
        worst = fmax(worst, d / h);
    }
    free(seen);
    free(map);
    return worst;
}

/*
 * The headline property. Box: with exact Hermite data (the field callback),
 * the vertex of each cell holding one of the 8 corners is within 1e-3 h of
 * the corner, and that of each cell crossed by one of the 12 edges (between
 * the corner cells) within 1e-3 h of the edge's line; from the samples alone
 * (no callback: kink-aware crossings and gradients), within 0.1 h. Surface
 * nets' vertex of a corner cell and mc's nearest vertex to a corner are at
 * least 0.2 h away at every corner. csg: the same at the box's corners and
 * edges with exact data, and from the samples at the corners and, where the
 * sphere is at least 3 cells from the box's edges (n >= 33: the kink test
 * reads samples up to 3 cells along a grid line), at the edges. The vertices
 * on csg's circular crease are within 0.1 h of it with exact data (a curved
 * crease: the sphere's tangent planes turn across a cell, so not exact).
 */
static void check_box_features(void)
{
    static const size_t sizes[] = {24, 33, 48, 65};
    for (int csg = 0; csg < 2; csg++) {
        isosurf_field_kind kind = csg ? ISOSURF_FIELD_CSG : ISOSURF_FIELD_BOX;
        field_user user = {kind};
        for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
            size_t n = sizes[si];
            char what[64];
            snprintf(what, sizeof what, "%s n=%zu", csg ? "csg" : "box", n);
            isosurf_volume_data f = make_field(kind, n, 0);
            isosurf_mesh m;
            isosurf_extract_options o = dc_opts(&user);
            isosurf_mesh_report r = mesh_and_check(&f.view, 0.0, &o, &m);
            feature_error exact = box_features(&m, &f.view, 1);
            CHECK_CLOSED_MANIFOLD(r, what);
            size_t crease_cells = 0;
            double crease = csg ? csg_crease_error(&m, &f.view, &crease_cells) : 0;
            isosurf_mesh_free(&m);
            o = dc_opts(NULL);
            r = mesh_and_check(&f.view, 0.0, &o, &m);
            CHECK_CLOSED_MANIFOLD(r, what);
            feature_error sampled = box_features(&m, &f.view, 1);
            isosurf_mesh_free(&m);
            o = (isosurf_extract_options){.method = ISOSURF_METHOD_SN};
            mesh_and_check(&f.view, 0.0, &o, &m);
            feature_error sn = box_features(&m, &f.view, 1);
            isosurf_mesh_free(&m);
            o = (isosurf_extract_options){.method = ISOSURF_METHOD_MC};
            mesh_and_check(&f.view, 0.0, &o, &m);
            feature_error mc = box_features(&m, &f.view, 0);
            isosurf_mesh_free(&m);
            printf("%s (in h): dc exact corner %.1e edge %.1e (%zu edge cells)%s%.3f; dc sampled "
                   "corner %.1e edge %.1e; sn corner cell %.3f..%.3f; mc nearest %.3f..%.3f\n",
                   what, exact.corner_cell, exact.edge_cell, exact.edge_cells,
                   csg ? " crease " : "", csg ? crease : 0.0, sampled.corner_cell,
                   sampled.edge_cell, sn.corner_cell_min, sn.corner_cell, mc.corner_near_min,
                   mc.corner_near);
            CHECK_MSG(exact.corner_cell < 1e-3 && exact.edge_cell < 1e-3 && exact.edge_cells > 0,
                      "%s: exact dc corner %g edge %g", what, exact.corner_cell, exact.edge_cell);
            CHECK_MSG(sampled.corner_cell < 0.1 && (sampled.edge_cell < 0.1 || (csg && n < 33)),
                      "%s: sampled dc corner %g edge %g", what, sampled.corner_cell,
                      sampled.edge_cell);
            CHECK_MSG(sn.corner_cell_min > 0.2 && mc.corner_near_min > 0.2,
                      "%s: sn corner %g, mc corner %g", what, sn.corner_cell_min,
                      mc.corner_near_min);
            if (csg)
                CHECK_MSG(crease < 0.1 && crease_cells > 20, "%s: crease %g (%zu cells)", what,
                          crease, crease_cells);
            isosurf_volume_data_free(&f);
        }
    }
}

/* Closed fields: closed, manifold, oriented, one component of the right
 * Euler characteristic, area and volume within 1% of the analytic values
 * (csg with exact data: 0.2%; box, exact or sampled: 1e-6, the box itself up
 * to float rounding, since every vertex is on a face, edge or corner), errors
 * shrinking with n for sphere and torus; normals unit length and outward. */
static void check_closed_fields(void)
{
    static const isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_TORUS,
                                               ISOSURF_FIELD_BOX, ISOSURF_FIELD_CSG};
    static const size_t sizes[] = {32, 48, 64, 96};
    for (size_t ki = 0; ki < sizeof kinds / sizeof kinds[0]; ki++) {
        const isosurf_field_info *info = isosurf_field_get_info(kinds[ki]);
        field_user user = {kinds[ki]};
        for (int exact = 0; exact < 2; exact++) {
            double first = 0, last = 0;
            for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
                size_t n = sizes[si];
                isosurf_volume_data f = make_field(kinds[ki], n, 0);
                isosurf_extract_options o = dc_opts(exact ? &user : NULL);
                isosurf_mesh m;
                isosurf_mesh_report r = mesh_and_check(&f.view, 0.0, &o, &m);
                char what[64];
                snprintf(what, sizeof what, "dc %s %s n=%zu", exact ? "exact" : "sampled",
                         info->name, n);
                CHECK_CLOSED_MANIFOLD(r, what);
                CHECK_MSG(r.components == 1 && r.genus == info->genus, "%s: genus %lld, %zu "
                          "components", what, r.genus, r.components);
                double ae = fabs(r.area - info->area) / info->area;
                double ve = fabs(r.volume - info->volume) / info->volume;
                double tol = kinds[ki] == ISOSURF_FIELD_BOX ? 1e-6
                             : kinds[ki] == ISOSURF_FIELD_CSG && exact ? 2e-3 : 1e-2;
                printf("%s: F %zu area err %.2e volume err %.2e\n", what, m.triangle_count, ae,
                       ve);
                CHECK_MSG(ae < tol && ve < tol, "%s: area err %g volume err %g", what, ae, ve);
                if (si == 0)
                    first = ae + ve;
                last = ae + ve;
                size_t bad = 0;
                for (size_t p = 0; p < m.vertex_count; p++) {
                    const float *nv = m.normals + 3 * p;
                    double x[3] = {m.positions[3 * p], m.positions[3 * p + 1],
                                   m.positions[3 * p + 2]}, g[3], fv;
                    isosurf_field_eval(kinds[ki], 0, x, &fv, g, NULL);
                    double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
                    double dot = -(nv[0] * g[0] + nv[1] * g[1] + nv[2] * g[2]);
                    bad += fabs(len - 1) > 1e-5 || !(dot > 0);
                }
                CHECK_MSG(bad == 0, "%s: %zu normals not unit or not outward", what, bad);
                isosurf_mesh_free(&m);
                isosurf_volume_data_free(&f);
            }
            if (kinds[ki] == ISOSURF_FIELD_SPHERE || kinds[ki] == ISOSURF_FIELD_TORUS)
                CHECK_MSG(last < 0.5 * first, "%s: error %g at the finest, %g at the coarsest",
                          info->name, last, first);
        }
    }
}

/*
 * Where dc is NOT manifold: it has surface nets' cells and quads, so a cell
 * holding two pieces of the surface gets one vertex joining them. On padded
 * seeded noise (closed level sets): no boundary edge, oriented, every vertex
 * used, no zero-area triangle, and exactly one non-manifold edge per
 * ambiguous face (at least one such mesh has some), with and without clamp.
 */
static void check_nonmanifold_where_expected(void)
{
    size_t meshes_with_nonmanifold = 0;
    for (uint64_t seed = 1; seed <= 6; seed++) {
        size_t n = 24 + 8 * (size_t)seed;
        isosurf_volume_data f = make_field(ISOSURF_FIELD_NOISE, n, seed);
        isosurf_volume_data p = pad_field(&f, -10.0f);
        for (int clamp = 0; clamp < 2; clamp++) {
            isosurf_extract_options o = dc_opts(NULL);
            o.dc.clamp = clamp;
            isosurf_mesh m;
            isosurf_mesh_report r = mesh_and_check(&p.view, 0.0, &o, &m);
            size_t amb = ambiguous_faces(&p.view, 0.0);
            CHECK_MSG(r.boundary_edges == 0 && r.oriented && r.unreferenced_vertices == 0 &&
                          r.degenerate_triangles == 0 && r.nonmanifold_edges == amb,
                      "noise seed %llu clamp %d: boundary %zu oriented %d unreferenced %zu "
                      "degenerate %zu nm-edges %zu ambiguous faces %zu",
                      (unsigned long long)seed, clamp, r.boundary_edges, r.oriented,
                      r.unreferenced_vertices, r.degenerate_triangles, r.nonmanifold_edges, amb);
            CHECK(r.volume > 0);
            meshes_with_nonmanifold += r.nonmanifold_edges + r.nonmanifold_vertices > 0;
            isosurf_mesh_free(&m);
        }
        isosurf_volume_data_free(&p);
        isosurf_volume_data_free(&f);
    }
    printf("dc padded noise: %zu of 12 meshes non-manifold\n", meshes_with_nonmanifold);
    CHECK(meshes_with_nonmanifold > 0);
}

/* A random f32 volume with anisotropic spacing and an offset origin. */
static isosurf_volume_data random_volume(uint64_t seed)
{
    return random_volume_f32(&seed);
}

/* The same bytes for 1 to 4 threads: sampled and exact Hermite data,
 * clamped or not, slabs of the minimum size, random data. */
static void check_determinism(void)
{
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 64, 0);
    field_user gyroid = {ISOSURF_FIELD_GYROID}, box = {ISOSURF_FIELD_BOX};
    isosurf_extract_options o = dc_opts(NULL);
    check_threads_identical(&g.view, 0.0, &o, 4, "dc gyroid 64");
    o = dc_opts(&gyroid);
    check_threads_identical(&g.view, 0.0, &o, 4, "dc exact gyroid 64");
    isosurf_volume thin = g.view;
    thin.dims[2] = 21;
    o.dc.clamp = 1;
    check_threads_identical(&thin, 0.0, &o, 4, "dc exact clamped gyroid 64x64x21");
    isosurf_volume_data_free(&g);

    isosurf_volume_data b = make_field(ISOSURF_FIELD_BOX, 40, 0);
    o = dc_opts(&box);
    check_threads_identical(&b.view, 0.0, &o, 4, "dc exact box 40");
    isosurf_volume_data_free(&b);

    isosurf_volume_data r = random_volume(99);
    o = dc_opts(NULL);
    check_threads_identical(&r.view, 0.1, &o, 4, "dc random f32");
    o.dc.clamp = 1;
    o.dc.threshold = 0.01;
    check_threads_identical(&r.view, 0.1, &o, 4, "dc clamped random f32");
    isosurf_volume_data_free(&r);
}

/* Number of vertices outside their own cell shrunk by the edge margin. */
static size_t vertices_outside_cells(const isosurf_mesh *m, const isosurf_volume *v, double level)
{
    long *map = cell_vertices(v, level);
    size_t cx = v->dims[0] - 1, cy = v->dims[1] - 1, cz = v->dims[2] - 1, out = 0;
    for (size_t c = 0; c < cx * cy * cz; c++) {
        if (map[c] < 0)
            continue;
        size_t at[3] = {c % cx, c / cx % cy, c / cx / cy};
        for (int a = 0; a < 3; a++) {
            double s = v->spacing[a] ? v->spacing[a] : 1.0;
            double u = (m->positions[3 * map[c] + a] - v->origin[a]) / s - (double)at[a];
            if (!(u >= ISOSURF_EDGE_MARGIN * 0.99 && u <= 1 - ISOSURF_EDGE_MARGIN * 0.99)) {
                out++;
                break;
            }
        }
    }
    free(map);
    return out;
}

/* dc.clamp keeps every vertex in its cell; without it, random data puts some
 * QEF minimisers outside (so the option is doing something), and the
 * threshold matters: a smaller one keeps more directions, moving more out. */
static void check_clamp_and_threshold(void)
{
    isosurf_volume_data r = random_volume(5);
    isosurf_extract_options o = dc_opts(NULL);
    isosurf_mesh m;
    mesh_and_check(&r.view, 0.1, &o, &m);
    size_t free_default = vertices_outside_cells(&m, &r.view, 0.1), vertices = m.vertex_count;
    isosurf_mesh_free(&m);
    o.dc.threshold = 0.001;
    mesh_and_check(&r.view, 0.1, &o, &m);
    size_t free_small = vertices_outside_cells(&m, &r.view, 0.1);
    isosurf_mesh_free(&m);
    o.dc.clamp = 1;
    mesh_and_check(&r.view, 0.1, &o, &m);
    size_t clamped = vertices_outside_cells(&m, &r.view, 0.1);
    CHECK(m.vertex_count == vertices);
    isosurf_mesh_free(&m);
    o.dc.threshold = 1.0; /* only the largest direction: still in the cell when clamped */
    mesh_and_check(&r.view, 0.1, &o, &m);
    clamped += vertices_outside_cells(&m, &r.view, 0.1);
    isosurf_mesh_free(&m);
    printf("dc random: %zu vertices; outside their cell: %zu (threshold 0.1), %zu (0.001), "
           "%zu clamped\n", vertices, free_default, free_small, clamped);
    CHECK(free_default > 0 && free_small > free_default && clamped == 0);
    isosurf_volume_data_free(&r);

    /* Sphere: clamped, still closed and manifold. */
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 40, 0);
    o = dc_opts(NULL);
    o.dc.clamp = 1;
    isosurf_mesh_report rep = mesh_and_check(&f.view, 0.0, &o, &m);
    CHECK_CLOSED_MANIFOLD(rep, "dc clamped sphere");
    CHECK(vertices_outside_cells(&m, &f.view, 0.0) == 0);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&f);
}

static void check_qef(void)
{
    /* Eigen-decomposition: V diag(w) V^T reproduces the matrix, V orthonormal. */
    uint64_t s = 3;
    for (int t = 0; t < 200; t++) {
        double a[6], w[3], v[3][3];
        for (int q = 0; q < 6; q++)
            a[q] = (double)(rng_next(&s) % 2001) / 1000.0 - 1.0;
        if (t % 4 == 0)
            a[1] = a[2] = a[4] = 0; /* already diagonal */
        isosurf__qef_eigen_sym3(a, w, v);
        const int idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
        double worst = 0;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                double m = 0, o = 0;
                for (int e = 0; e < 3; e++) {
                    m += v[r][e] * w[e] * v[c][e];
                    o += v[e][r] * v[e][c];
                }
                worst = fmax(worst, fabs(m - a[idx[r][c]]));
                worst = fmax(worst, fabs(o - (r == c)));
            }
        CHECK_MSG(worst < 1e-12, "eigen trial %d: off by %g", t, worst);
    }

    /* Three planes: their corner. Two: the crease line point nearest the
     * mass point. One: the mass point projected onto it. */
    const double corner[3] = {0.3, 0.7, 0.2};
    qef q;
    isosurf__qef_init(&q);
    const double nx[3] = {1, 0, 0}, ny[3] = {0, 1, 0}, nz[3] = {0, 0, 1};
    const double px[3] = {0.3, 0.1, 0.9}, py[3] = {0.9, 0.7, 0.5}, pz[3] = {0.5, 0.4, 0.2};
    double x[3];
    isosurf__qef_add(&q, px, nx);
    CHECK(isosurf__qef_solve(&q, 0.1, x) == 1);
    CHECK_NEAR(x[0], 0.3, 1e-15);
    CHECK_NEAR(x[1], 0.1, 1e-15);
    isosurf__qef_add(&q, py, ny);
    CHECK(isosurf__qef_solve(&q, 0.1, x) == 2);
    CHECK_NEAR(x[0], 0.3, 1e-15);
    CHECK_NEAR(x[1], 0.7, 1e-15);
    CHECK_NEAR(x[2], 0.7, 1e-15); /* the mass point's z */
    isosurf__qef_add(&q, pz, nz);
    CHECK(isosurf__qef_solve(&q, 0.1, x) == 3);
    for (int a = 0; a < 3; a++)
        CHECK_NEAR(x[a], corner[a], 1e-14);

    /* Two nearly parallel planes: their singular values differ by more
     * than the threshold, so the weak direction is dropped and the vertex
     * stays near the mass point instead of flying to the far intersection. */
    isosurf__qef_init(&q);
    double n1[3] = {1, 0, 0}, n2[3] = {cos(0.01), sin(0.01), 0};
    const double p1[3] = {0.5, 0.5, 0.5}, p2[3] = {0.51, 0.5, 0.5};
    isosurf__qef_add(&q, p1, n1);
    isosurf__qef_add(&q, p2, n2);
    CHECK(isosurf__qef_solve(&q, 0.1, x) == 1);
    CHECK_MSG(fabs(x[1] - 0.5) < 0.01, "near-parallel planes: y %g", x[1]);
    CHECK(isosurf__qef_solve(&q, 1e-4, x) == 2); /* kept: the exact intersection, y far off */
    CHECK_MSG(fabs(x[1] - 0.5) > 0.3, "near-parallel planes, tiny threshold: y %g", x[1]);

    /* No planes (no usable normal): the mass point. */
    isosurf__qef_init(&q);
    isosurf__qef_add(&q, p1, NULL);
    isosurf__qef_add(&q, p2, NULL);
    CHECK(isosurf__qef_solve(&q, 0.1, x) == 0);
    CHECK_NEAR(x[0], 0.505, 1e-15);
}

/* Inverting swaps the sides (same vertices, reversed volume), NO_NORMALS
 * leaves normals out and changes nothing else, translating the grid moves
 * every vertex and changes no index; NaN/Inf samples give finite output. */
static void check_flags_translation_nan(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_CSG, 41, 0);
    field_user csg = {ISOSURF_FIELD_CSG};
    for (int exact = 0; exact < 2; exact++) {
        isosurf_extract_options o = dc_opts(exact ? &csg : NULL);
        isosurf_mesh a, b;
        isosurf_mesh_report ra = mesh_and_check(&f.view, 0.0, &o, &a);
        o.flags = ISOSURF_EXTRACT_INVERT;
        isosurf_mesh_report rb = mesh_and_check(&f.view, 0.0, &o, &b);
        CHECK(rb.closed && rb.oriented && ra.closed);
        CHECK_NEAR(rb.volume, -ra.volume, 1e-3 * ra.volume);
        isosurf_mesh_free(&b);
        o.flags = 0;
        check_no_normals_same(&f.view, 0.0, &o, &a);
        if (!exact) /* the exact field is fixed in space: no translation */
            check_translation_of(&f.view, 0.0, &o, &a);
        isosurf_mesh_free(&a);
    }
    isosurf_volume_data_free(&f);

    isosurf_extract_options o = dc_opts(NULL);
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_nan_metaballs(&o, &m);
    CHECK(r.boundary_edges == 0 && r.oriented && m.triangle_count > 0);
    isosurf_mesh_free(&m);
}

/* A field callback that returns NaN (or disagrees with the samples) leaves
 * the sampled Hermite data: the same mesh as without a callback. */
static double nan_field(void *user, const double p[3], double g[3])
{
    (void)user;
    (void)p;
    g[0] = g[1] = g[2] = NAN;
    return NAN;
}

static void check_errors(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 24, 0);
    isosurf_extract_options o = dc_opts(NULL);
    isosurf_mesh m, ref;
    isosurf_error err;
    const double bad[] = {-0.1, 1.5, NAN, INFINITY};
    for (int b = 0; b < 4; b++) {
        o.dc.threshold = bad[b];
        CHECK(isosurf_extract(&f.view, 0.0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
        CHECK_MSG(strstr(err.message, "dc.threshold") && strstr(err.message, "[0, 1]"),
                  "message: %s", err.message);
        CHECK(m.positions == NULL);
    }
    o.dc.threshold = 0;
    mesh_and_check(&f.view, 0.0, &o, &ref);
    o.dc.field = nan_field;
    mesh_and_check(&f.view, 0.0, &o, &m);
    CHECK(meshes_identical(&ref, &m));
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&ref);
    check_method_name(ISOSURF_METHOD_DC, "dc");
    check_extract_allocation_failures(&f.view, 0.0,
                                      &(isosurf_extract_options){.method = ISOSURF_METHOD_DC},
                                      "dc");
    isosurf_volume_data_free(&f);
}

int main(void)
{
    check_qef();
    check_errors();
    check_flags_translation_nan();
    check_clamp_and_threshold();
    check_nonmanifold_where_expected();
    check_determinism();
    check_box_features();
    check_closed_fields();
    return test_finish("test_dual_contouring");
}
