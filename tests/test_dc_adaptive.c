/*
 * test_dc_adaptive.c - adaptive dual contouring (dc.adaptive_tolerance,
 * src/extract/dc_octree.c): on closed fields (sphere, torus, box, csg, with
 * exact and with sampled Hermite data) the octree's mesh is closed (every
 * edge in exactly two triangles: no cracks between levels), consistently
 * oriented, with uniform dc's Euler characteristic, and never more
 * triangles; the triangle count falls strictly as the tolerance grows (sphere,
 * csg); with a tolerance no curved node can meet, it is uniform dc's mesh
 * triangle for triangle; the box's flat faces collapse until the mesh is the
 * box (8 vertices on its corners, 12 triangles); on padded noise, exactly
 * uniform dc's non-manifold edges and vertices; its vertices stay within a
 * bound (below) of the uniform mesh and the uniform vertices within it of
 * the adaptive mesh; byte-identical output for 1, 2 and 4 threads; the
 * memory estimate counts what the extraction returns; option errors; mdc
 * ignores the option. Grids of 40 samples (39 cells, not a power of two):
 * the octree is padded in thought.
 */
#include "extract_util.h"

static isosurf_extract_options dc_opts(field_user *u, double tol, int threads)
{
    isosurf_extract_options o = {.method = ISOSURF_METHOD_DC, .threads = threads};
    o.dc.adaptive_tolerance = tol;
    if (u) {
        o.dc.field = exact_field;
        o.dc.field_user = u;
    }
    return o;
}

static isosurf_mesh extract(const isosurf_volume *v, double level, const isosurf_extract_options *o)
{
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_extract(v, level, o, &m, &err)) {
        fprintf(stderr, "extract: %s\n", err.message);
        exit(2);
    }
    return m;
}

static isosurf_mesh_report check_mesh(const isosurf_mesh *m)
{
    isosurf_mesh_report r;
    isosurf_error err;
    if (isosurf_mesh_check(m, &r, NULL, &err)) {
        fprintf(stderr, "check: %s\n", err.message);
        exit(2);
    }
    return r;
}

/* ---- distances: point to triangle, brute force (small meshes) ---- */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Squared distance from p to triangle abc (Ericson's closest-point regions). */
static double point_tri2(const double p[3], const float *fa, const float *fb, const float *fc)
{
    double a[3], b[3], c[3], ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
    for (int d = 0; d < 3; d++) {
        a[d] = fa[d], b[d] = fb[d], c[d] = fc[d];
        ab[d] = b[d] - a[d], ac[d] = c[d] - a[d], ap[d] = p[d] - a[d];
        bp[d] = p[d] - b[d], cp[d] = p[d] - c[d];
    }
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap), d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    double va = d3 * d6 - d5 * d4, vb = d5 * d2 - d1 * d6, vc = d1 * d4 - d3 * d2;
    if (d1 <= 0 && d2 <= 0)
        memcpy(q, a, sizeof q);
    else if (d3 >= 0 && d4 <= d3)
        memcpy(q, b, sizeof q);
    else if (d6 >= 0 && d5 <= d6)
        memcpy(q, c, sizeof q);
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double t = d1 / (d1 - d3);
        for (int d = 0; d < 3; d++)
            q[d] = a[d] + t * ab[d];
    } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        double t = d2 / (d2 - d6);
        for (int d = 0; d < 3; d++)
            q[d] = a[d] + t * ac[d];
    } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int d = 0; d < 3; d++)
            q[d] = b[d] + t * (c[d] - b[d]);
    } else {
        double den = 1.0 / (va + vb + vc), v = vb * den, w = vc * den;
        for (int d = 0; d < 3; d++)
            q[d] = a[d] + v * ab[d] + w * ac[d];
    }
    double s = 0;
    for (int d = 0; d < 3; d++)
        s += (p[d] - q[d]) * (p[d] - q[d]);
    return s;
}

/* Triangles of a mesh bucketed in a uniform grid of cells of side `cell` or
 * more (each triangle in every cell its bounding box meets). */
typedef struct tri_buckets {
    double lo[3], cell;
    size_t n[3];
    size_t *start, *items; /* CSR: cell c's triangles are items[start[c] .. start[c+1]) */
} tri_buckets;

static size_t bucket_of(const tri_buckets *b, const double p[3], int a)
{
    double x = floor((p[a] - b->lo[a]) / b->cell);
    return x < 0 ? 0 : x >= (double)b->n[a] ? b->n[a] - 1 : (size_t)x;
}

static tri_buckets buckets_build(const isosurf_mesh *m, double cell)
{
    tri_buckets b = {{INFINITY, INFINITY, INFINITY}, cell, {1, 1, 1}, NULL, NULL};
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t v = 0; v < 3 * m->vertex_count; v++) {
        b.lo[v % 3] = fmin(b.lo[v % 3], m->positions[v]);
        hi[v % 3] = fmax(hi[v % 3], m->positions[v]);
    }
    for (int a = 0; a < 3; a++) /* at most 64 cells per axis */
        b.cell = fmax(b.cell, (hi[a] - b.lo[a]) / 64);
    for (int a = 0; a < 3; a++)
        b.n[a] = m->vertex_count ? (size_t)((hi[a] - b.lo[a]) / b.cell) + 1 : 1;
    size_t cells = b.n[0] * b.n[1] * b.n[2];
    b.start = calloc(cells + 1, sizeof *b.start);
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            for (size_t c = 0; c < cells; c++)
                b.start[c + 1] += b.start[c];
            b.items = malloc((b.start[cells] + 1) * sizeof *b.items);
        }
        size_t *fill = pass ? calloc(cells, sizeof *fill) : NULL;
        for (size_t t = 0; t < m->triangle_count; t++) {
            double tlo[3] = {INFINITY, INFINITY, INFINITY}, thi[3] = {-INFINITY, -INFINITY,
                                                                      -INFINITY};
            for (int c = 0; c < 3; c++)
                for (int a = 0; a < 3; a++) {
                    double x = m->positions[3 * m->indices[3 * t + (size_t)c] + (size_t)a];
                    tlo[a] = fmin(tlo[a], x);
                    thi[a] = fmax(thi[a], x);
                }
            size_t l[3], h[3];
            for (int a = 0; a < 3; a++) {
                l[a] = bucket_of(&b, tlo, a);
                h[a] = bucket_of(&b, thi, a);
            }
            for (size_t z = l[2]; z <= h[2]; z++)
                for (size_t y = l[1]; y <= h[1]; y++)
                    for (size_t x = l[0]; x <= h[0]; x++) {
                        size_t c = x + b.n[0] * (y + b.n[1] * z);
                        if (pass == 0)
                            b.start[c + 1]++;
                        else
                            b.items[b.start[c] + fill[c]++] = t;
                    }
        }
        free(fill);
    }
    return b;
}

/* The largest distance, up to `bound` (beyond it: INFINITY), from a vertex
 * of `from` or a triangle's centroid to the surface of `to`: only the
 * triangles of the buckets within one cell (cell >= bound) are searched. */
static double one_sided(const isosurf_mesh *from, const isosurf_mesh *to, double bound)
{
    tri_buckets b = buckets_build(to, bound);
    double worst = 0;
    for (size_t s = 0; s < from->vertex_count + from->triangle_count; s++) {
        double p[3];
        if (s < from->vertex_count) {
            for (int d = 0; d < 3; d++)
                p[d] = from->positions[3 * s + (size_t)d];
        } else {
            const uint32_t *t = from->indices + 3 * (s - from->vertex_count);
            for (int d = 0; d < 3; d++)
                p[d] = (from->positions[3 * t[0] + (size_t)d] +
                        from->positions[3 * t[1] + (size_t)d] +
                        from->positions[3 * t[2] + (size_t)d]) / 3.0;
        }
        size_t c[3];
        for (int a = 0; a < 3; a++)
            c[a] = bucket_of(&b, p, a);
        double best = INFINITY;
        for (size_t z = c[2] ? c[2] - 1 : 0; z <= c[2] + 1 && z < b.n[2]; z++)
            for (size_t y = c[1] ? c[1] - 1 : 0; y <= c[1] + 1 && y < b.n[1]; y++)
                for (size_t x = c[0] ? c[0] - 1 : 0; x <= c[0] + 1 && x < b.n[0]; x++) {
                    size_t cell = x + b.n[0] * (y + b.n[1] * z);
                    for (size_t q = b.start[cell]; q < b.start[cell + 1]; q++) {
                        const uint32_t *i = to->indices + 3 * b.items[q];
                        double d2 = point_tri2(p, to->positions + 3 * i[0],
                                               to->positions + 3 * i[1],
                                               to->positions + 3 * i[2]);
                        best = d2 < best ? d2 : best;
                    }
                }
        best = best <= bound * bound ? sqrt(best) : INFINITY;
        worst = best > worst ? best : worst;
    }
    free(b.start);
    free(b.items);
    return worst;
}

/* ---- triangle sets ---- */

typedef struct tri_key {
    float p[9];
} tri_key;

static int cmp_tri(const void *a, const void *b) { return memcmp(a, b, sizeof(tri_key)); }

/* The triangles as position triples, each rotated to start at its smallest
 * corner (keeping the winding), sorted: equal for the same mesh up to
 * vertex and triangle order. Caller frees. */
static tri_key *tri_set(const isosurf_mesh *m)
{
    tri_key *k = malloc((m->triangle_count + 1) * sizeof *k);
    for (size_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *i = m->indices + 3 * t;
        int first = 0;
        for (int c = 1; c < 3; c++)
            if (memcmp(m->positions + 3 * i[c], m->positions + 3 * i[first], 12) < 0)
                first = c;
        for (int c = 0; c < 3; c++)
            memcpy(k[t].p + 3 * c, m->positions + 3 * i[(first + c) % 3], 12);
    }
    qsort(k, m->triangle_count, sizeof *k, cmp_tri);
    return k;
}

static int same_triangles(const isosurf_mesh *a, const isosurf_mesh *b)
{
    if (a->triangle_count != b->triangle_count)
        return 0;
    tri_key *x = tri_set(a), *y = tri_set(b);
    int same = memcmp(x, y, a->triangle_count * sizeof *x) == 0;
    free(x);
    free(y);
    return same;
}

/* ---- the properties ---- */

#define N 40

static const double tolerances[] = {1e-6, 1e-5, 1e-4, 1e-3};
#define NTOL (sizeof tolerances / sizeof tolerances[0])

/*
 * Closed, oriented, same Euler characteristic as uniform dc, no more
 * triangles, and within the distance bound, for every field and tolerance.
 *
 * The bound: a collapsed vertex x has E(x) = sum of squared distances to
 * its node's tangent planes < TOL, so it is within sqrt(TOL) of each of
 * them; a uniform vertex is the same for its cell's planes (with E of its
 * own, the cell's curvature error). Between vertices, the adaptive mesh's
 * triangles are chords over spans of up to the largest node, whose sag
 * on a surface of curvature radius R is about span^2 / (8 R). The test
 * allows sqrt(TOL) + one grid spacing h: on these fields (R >= 0.25) the
 * nodes that collapse under the tolerances here span a few cells at most
 * where the surface curves (the flat faces, where nodes are large, sag 0).
 */
static void check_closed_fields(void)
{
    static const isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_TORUS,
                                               ISOSURF_FIELD_BOX, ISOSURF_FIELD_CSG};
    for (size_t ki = 0; ki < 4; ki++)
        for (int exact = 0; exact < 2; exact++) {
            isosurf_field_kind kind = kinds[ki];
            if (exact && kind != ISOSURF_FIELD_BOX && kind != ISOSURF_FIELD_CSG)
                continue;
            const isosurf_field_info *info = isosurf_field_get_info(kind);
            field_user user = {kind};
            isosurf_volume_data v = make_field(kind, N, 0);
            double h = v.view.spacing[0];
            isosurf_extract_options uo = dc_opts(exact ? &user : NULL, 0, 1);
            isosurf_mesh um = extract(&v.view, info->level, &uo);
            isosurf_mesh_report ur = check_mesh(&um);
            CHECK(ur.closed && ur.oriented);
            for (size_t ti = 0; ti < NTOL; ti++) {
                isosurf_extract_options ao = dc_opts(exact ? &user : NULL, tolerances[ti], 1);
                isosurf_mesh am = extract(&v.view, info->level, &ao);
                isosurf_mesh_report ar = check_mesh(&am);
                CHECK_MSG(ar.closed && ar.oriented && ar.boundary_edges == 0 &&
                              ar.nonmanifold_edges == 0 && ar.euler == ur.euler &&
                              ar.unreferenced_vertices == 0,
                          "%s (%s) tol %g: closed %d oriented %d boundary %zu nm-edges %zu "
                          "euler %lld (uniform %lld) unreferenced %zu",
                          info->name, exact ? "exact" : "sampled", tolerances[ti], ar.closed,
                          ar.oriented, ar.boundary_edges, ar.nonmanifold_edges, ar.euler,
                          ur.euler, ar.unreferenced_vertices);
                /* Manifold on these smooth fields, as uniform dc is (not a
                 * guarantee: one vertex per leaf can join two sheets). */
                CHECK_MSG(ar.nonmanifold_vertices == 0 && ur.nonmanifold_vertices == 0,
                          "%s tol %g: %zu non-manifold vertices", info->name, tolerances[ti],
                          ar.nonmanifold_vertices);
                CHECK_MSG(am.triangle_count <= um.triangle_count, "%s tol %g: %zu > %zu",
                          info->name, tolerances[ti], am.triangle_count, um.triangle_count);
                CHECK_MSG(ar.volume > 0, "%s tol %g: volume %g (inward winding?)", info->name,
                          tolerances[ti], ar.volume);
                double bound = sqrt(tolerances[ti]) + h;
                double d1 = one_sided(&am, &um, bound), d2 = one_sided(&um, &am, bound);
                CHECK_MSG(d1 <= bound && d2 <= bound,
                          "%s (%s) tol %g: distances %g, %g > bound %g (h %g)", info->name,
                          exact ? "exact" : "sampled", tolerances[ti], d1, d2, bound, h);
                isosurf_mesh_free(&am);
            }
            isosurf_mesh_free(&um);
            isosurf_volume_data_free(&v);
        }
}

/* Triangle counts fall strictly as the tolerance grows on the sphere and
 * on csg (its sphere part coarsens gradually, its box part at once). */
static void check_monotone(void)
{
    static const double tol[] = {1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
    static const isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_CSG};
    for (int ki = 0; ki < 2; ki++) {
        field_user user = {kinds[ki]};
        field_user *u = kinds[ki] == ISOSURF_FIELD_CSG ? &user : NULL;
        isosurf_volume_data v = make_field(kinds[ki], N, 0);
        isosurf_extract_options uo = dc_opts(u, 0, 1);
        isosurf_mesh um = extract(&v.view, 0.0, &uo);
        size_t prev = um.triangle_count;
        for (size_t t = kinds[ki] == ISOSURF_FIELD_CSG; t < sizeof tol / sizeof tol[0]; t++) {
            isosurf_extract_options o = dc_opts(u, tol[t], 1);
            isosurf_mesh m = extract(&v.view, 0.0, &o);
            CHECK_MSG(m.triangle_count < prev, "%s tol %g: %zu triangles, not fewer than %zu",
                      isosurf_field_get_info(kinds[ki])->name, tol[t], m.triangle_count, prev);
            prev = m.triangle_count;
            isosurf_mesh_free(&m);
        }
        isosurf_mesh_free(&um);
        isosurf_volume_data_free(&v);
    }
}

/*
 * Flat faces collapse: the box's faces are planes (to rounding, with exact
 * and with sampled Hermite data), so any tolerance merges them. On the 40^3
 * grid the box lies inside the first 32^3 cells, one corner in each of the
 * eight nodes of 16^3 cells, and the mesh is the box itself: 8 vertices,
 * 12 triangles, each vertex on a corner (within 1e-3 h with exact data,
 * 0.1 h from the samples: the accuracy uniform dc has at corners,
 * test_dual_contouring.c), at every tolerance.
 */
static void check_box_collapses(void)
{
    static const double c[3] = {0.0123, -0.0217, 0.0311}, hw[3] = {0.4571, 0.5523, 0.4933};
    field_user user = {ISOSURF_FIELD_BOX};
    isosurf_volume_data v = make_field(ISOSURF_FIELD_BOX, N, 0);
    double h = v.view.spacing[0];
    for (int exact = 0; exact < 2; exact++)
        for (double tol = 1e-9; tol < 2; tol *= 1000) {
            isosurf_extract_options o = dc_opts(exact ? &user : NULL, tol, 1);
            isosurf_mesh m = extract(&v.view, 0.0, &o);
            CHECK_MSG(m.vertex_count == 8 && m.triangle_count == 12,
                      "box (%s) tol %g: %zu vertices, %zu triangles", exact ? "exact" : "sampled",
                      tol, m.vertex_count, m.triangle_count);
            double worst = 0;
            for (size_t p = 0; p < m.vertex_count; p++) {
                double best = INFINITY;
                for (int q = 0; q < 8; q++) {
                    double d2 = 0;
                    for (int a = 0; a < 3; a++) {
                        double x = c[a] + ((q >> a) & 1 ? hw[a] : -hw[a]);
                        d2 += (m.positions[3 * p + (size_t)a] - x) *
                              (m.positions[3 * p + (size_t)a] - x);
                    }
                    best = fmin(best, sqrt(d2));
                }
                worst = fmax(worst, best);
            }
            CHECK_MSG(worst <= (exact ? 1e-3 : 0.1) * h, "box (%s) tol %g: a vertex %g h off "
                      "the corners", exact ? "exact" : "sampled", tol, worst / h);
            isosurf_mesh_free(&m);
        }
    isosurf_volume_data_free(&v);
}

/* A tolerance no curved node meets: the sphere's and torus's every node
 * of 8 cells has a residual far above 1e-300, so nothing collapses and the
 * mesh is uniform dc's, triangle for triangle (same positions, same
 * windings, same diagonals), in another vertex and triangle order. */
static void check_tiny_tolerance(void)
{
    static const isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_TORUS};
    for (int ki = 0; ki < 2; ki++) {
        isosurf_volume_data v = make_field(kinds[ki], N, 0);
        isosurf_extract_options uo = dc_opts(NULL, 0, 1), ao = dc_opts(NULL, 1e-300, 1);
        isosurf_mesh um = extract(&v.view, 0.0, &uo), am = extract(&v.view, 0.0, &ao);
        CHECK(am.vertex_count == um.vertex_count);
        CHECK_MSG(same_triangles(&am, &um), "%s: %zu vs %zu triangles, or different ones",
                  isosurf_field_get_info(kinds[ki])->name, am.triangle_count,
                  um.triangle_count);
        isosurf_mesh_free(&um);
        isosurf_mesh_free(&am);
        isosurf_volume_data_free(&v);
    }
}

/* Seeded noise padded with an outside layer: uniform dc has non-manifold
 * edges and vertices there (ambiguous faces). The octree never collapses
 * around them (children and node must be manifold configurations), so the
 * adaptive mesh has exactly uniform dc's non-manifold edges and vertices,
 * boundary (none) and Euler characteristic, with fewer triangles. */
static void check_noise(void)
{
    for (uint64_t seed = 1; seed <= 4; seed++) {
        isosurf_volume_data f = make_field(ISOSURF_FIELD_NOISE, 32, seed);
        isosurf_volume_data v = pad_field(&f, -1.0f);
        isosurf_extract_options uo = dc_opts(NULL, 0, 1);
        isosurf_mesh um = extract(&v.view, 0.0, &uo);
        isosurf_mesh_report ur = check_mesh(&um);
        CHECK(ur.nonmanifold_edges > 0);
        for (double tol = 1e-4; tol < 2; tol *= 100) {
            isosurf_extract_options ao = dc_opts(NULL, tol, 1);
            isosurf_mesh am = extract(&v.view, 0.0, &ao);
            isosurf_mesh_report ar = check_mesh(&am);
            CHECK_MSG(ar.nonmanifold_edges == ur.nonmanifold_edges &&
                          ar.nonmanifold_vertices == ur.nonmanifold_vertices &&
                          ar.boundary_edges == 0 && ar.oriented && ar.euler == ur.euler &&
                          am.triangle_count < um.triangle_count,
                      "noise %llu tol %g: nm-edges %zu/%zu nm-verts %zu/%zu boundary %zu euler "
                      "%lld/%lld triangles %zu/%zu",
                      (unsigned long long)seed, tol, ar.nonmanifold_edges, ur.nonmanifold_edges,
                      ar.nonmanifold_vertices, ur.nonmanifold_vertices, ar.boundary_edges,
                      ar.euler, ur.euler, am.triangle_count, um.triangle_count);
            isosurf_mesh_free(&am);
        }
        isosurf_mesh_free(&um);
        isosurf_volume_data_free(&v);
        isosurf_volume_data_free(&f);
    }
}

/* Byte-identical output for 1, 2 and 4 threads, with normals; and the
 * estimate counts what the extraction returns. */
static void check_threads_and_estimate(void)
{
    field_user user = {ISOSURF_FIELD_CSG};
    isosurf_volume_data v = make_field(ISOSURF_FIELD_CSG, N, 0);
    isosurf_extract_options o1 = dc_opts(&user, 1e-4, 1);
    isosurf_mesh m1 = extract(&v.view, 0.0, &o1);
    for (int threads = 2; threads <= 4; threads *= 2) {
        isosurf_extract_options o = dc_opts(&user, 1e-4, threads);
        isosurf_mesh m = extract(&v.view, 0.0, &o);
        CHECK_MSG(meshes_identical(&m1, &m), "threads %d differ", threads);
        isosurf_mesh_free(&m);
    }
    isosurf_extract_estimate e;
    isosurf_error err;
    CHECK_OK(isosurf_extract_estimate_memory(&v.view, 0.0, &o1, &e, &err), &err);
    CHECK(e.vertices == m1.vertex_count && e.triangles == m1.triangle_count);
    CHECK(e.mesh_bytes == m1.vertex_count * 24 + m1.triangle_count * 12);
    CHECK(e.work_bytes > 0 && e.total_bytes == e.mesh_bytes + e.work_bytes);
    /* A memory limit below the estimate fails cleanly, leaving the mesh zeroed. */
    isosurf_extract_options lo = o1;
    lo.max_memory = e.total_bytes - 1;
    isosurf_mesh m;
    CHECK(isosurf_extract(&v.view, 0.0, &lo, &m, &err) == ISOSURF_ERR_TOO_LARGE);
    CHECK(m.vertex_count == 0 && m.positions == NULL);
    CHECK(strstr(err.message, "memory limit") != NULL);
    lo.max_memory = e.total_bytes;
    CHECK_OK(isosurf_extract(&v.view, 0.0, &lo, &m, &err), &err);
    CHECK(meshes_identical(&m, &m1));
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&m1);
    isosurf_volume_data_free(&v);
}

static void check_options(void)
{
    isosurf_volume_data v = make_field(ISOSURF_FIELD_SPHERE, 16, 0);
    isosurf_mesh m;
    isosurf_error err;
    isosurf_extract_options o = dc_opts(NULL, -1, 1);
    CHECK(isosurf_extract(&v.view, 0.0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "extract: dc.adaptive_tolerance = -1 must be finite and >= 0 "
                                  "(0: no octree)") == 0,
              "%s", err.message);
    o.dc.adaptive_tolerance = NAN;
    CHECK(isosurf_extract(&v.view, 0.0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    /* mdc ignores the option */
    isosurf_extract_options a = {.method = ISOSURF_METHOD_MDC}, b = a;
    b.dc.adaptive_tolerance = 1e-3;
    isosurf_mesh ma = extract(&v.view, 0.0, &a), mb = extract(&v.view, 0.0, &b);
    CHECK(meshes_identical(&ma, &mb));
    isosurf_mesh_free(&ma);
    isosurf_mesh_free(&mb);
    /* a level outside the data: an empty mesh */
    o = dc_opts(NULL, 1e-3, 1);
    isosurf_mesh e = extract(&v.view, 1e9, &o);
    CHECK(e.vertex_count == 0 && e.triangle_count == 0);
    isosurf_mesh_free(&e);
    isosurf_volume_data_free(&v);
}

int main(void)
{
    check_options();
    check_tiny_tolerance();
    check_monotone();
    check_box_collapses();
    check_threads_and_estimate();
    check_noise();
    check_closed_fields();
    return test_finish("test_dc_adaptive");
}
