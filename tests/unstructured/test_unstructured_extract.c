/*
 * test_unstructured_extract.c - isosurf_extract_unstructured on grids made
 * here:
 *   - a hexahedral grid that is a regular grid gives mc33's grid mesh: the
 *     same triangles in the same order, corner by corner at the same
 *     positions, and as many vertices (random values: every ambiguous case);
 *   - a random conforming mix of hexahedra, wedges, pyramids and tetrahedra
 *     (each cube face a quadrilateral or two triangles split from its
 *     smallest node) with the level set inside: closed, manifold, oriented,
 *     no degenerate triangle, the same bytes for 1 to 4 threads;
 *   - a sphere in a grid of tetrahedra: closed, genus 0, area near 4 pi r^2;
 *   - linear point fields carried as attributes: exact at every vertex;
 *     rendered by attribute with a colour bar over their range;
 *   - bad grids: the validation's messages.
 */
#include "mesh_util.h"
#include "test_util.h"

#include <float.h>
#include <stdint.h>

static uint64_t rng_state = 12345;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

typedef struct grid_builder {
    double *points;
    size_t point_count, point_cap;
    uint8_t *types;
    int64_t *offsets, *conn;
    size_t cell_count, cell_cap, conn_count, conn_cap;
} grid_builder;

static size_t add_point(grid_builder *b, double x, double y, double z)
{
    if (b->point_count == b->point_cap) {
        b->point_cap = b->point_cap ? 2 * b->point_cap : 1024;
        b->points = realloc(b->points, 3 * b->point_cap * sizeof(double));
    }
    double *p = b->points + 3 * b->point_count;
    p[0] = x;
    p[1] = y;
    p[2] = z;
    return b->point_count++;
}

static double volume_sign(const grid_builder *b, const int64_t *n, int count);

/* Adds a cell, flipping it when its nodes run the other way. */
static void add_cell(grid_builder *b, uint8_t type, const int64_t *nodes, int n)
{
    int64_t v[8];
    memcpy(v, nodes, (size_t)n * sizeof *v);
    if (volume_sign(b, v, n) < 0) {
        int64_t t;
        if (n == 4) {
            t = v[1];
            v[1] = v[2];
            v[2] = t;
        } else if (n == 5) {
            t = v[1];
            v[1] = v[3];
            v[3] = t;
        } else if (n == 6) {
            t = v[1];
            v[1] = v[2];
            v[2] = t;
            t = v[4];
            v[4] = v[5];
            v[5] = t;
        }
    }
    if (b->cell_count + 1 >= b->cell_cap) {
        b->cell_cap = b->cell_cap ? 2 * b->cell_cap : 1024;
        b->types = realloc(b->types, b->cell_cap);
        b->offsets = realloc(b->offsets, (b->cell_cap + 1) * sizeof(int64_t));
    }
    if (b->conn_count + 8 > b->conn_cap) {
        b->conn_cap = b->conn_cap ? 2 * b->conn_cap : 8192;
        b->conn = realloc(b->conn, b->conn_cap * sizeof(int64_t));
    }
    if (!b->cell_count)
        b->offsets[0] = 0;
    b->types[b->cell_count] = type;
    memcpy(b->conn + b->conn_count, v, (size_t)n * sizeof *v);
    b->conn_count += (size_t)n;
    b->offsets[++b->cell_count] = (int64_t)b->conn_count;
}

/* The sign of a cell's volume by the library's own rule. */
static double volume_sign(const grid_builder *b, const int64_t *n, int count)
{
    int64_t off[2] = {0, count}, local[8];
    double pts[24];
    for (int q = 0; q < count; q++) {
        memcpy(pts + 3 * q, b->points + 3 * n[q], 3 * sizeof(double));
        local[q] = q;
    }
    uint8_t type = count == 4   ? ISOSURF_CELL_TETRA
                   : count == 5 ? ISOSURF_CELL_PYRAMID
                   : count == 6 ? ISOSURF_CELL_WEDGE
                                : ISOSURF_CELL_HEXAHEDRON;
    isosurf_unstructured_grid g = {pts, (size_t)count, &type, off, local, 1};
    isosurf_error err = {0};
    isosurf_status st = isosurf_unstructured_validate(&g, &err);
    return st && strstr(err.message, "inverted") ? -1.0 : 1.0;
}

static isosurf_unstructured_grid grid_of(const grid_builder *b)
{
    isosurf_unstructured_grid g = {b->points,  b->point_count, b->types,
                                   b->offsets, b->conn,        b->cell_count};
    return g;
}

static void builder_free(grid_builder *b)
{
    free(b->points);
    free(b->types);
    free(b->offsets);
    free(b->conn);
    memset(b, 0, sizeof *b);
}

/* The hexahedral grid of n^3 points at spacing 0.5 (exact in binary), point
 * (i, j, k) numbered i + n (j + n k), cells in raster order. */
static void hex_grid(grid_builder *b, size_t n)
{
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                add_point(b, 0.5 * (double)i, 0.5 * (double)j, 0.5 * (double)k);
    for (size_t k = 0; k + 1 < n; k++)
        for (size_t j = 0; j + 1 < n; j++)
            for (size_t i = 0; i + 1 < n; i++) {
                int64_t p = (int64_t)(i + n * (j + n * k)), dx = 1, dy = (int64_t)n,
                        dz = (int64_t)(n * n);
                int64_t h[8] = {p,      p + dx,      p + dx + dy,      p + dy,
                                p + dz, p + dx + dz, p + dx + dy + dz, p + dy + dz};
                add_cell(b, ISOSURF_CELL_HEXAHEDRON, h, 8);
            }
}

static void test_hex_grid_is_mc33(void)
{
    const size_t n = 14;
    for (int round = 0; round < 3; round++) {
        grid_builder b = {0};
        hex_grid(&b, n);
        double *values = malloc(b.point_count * sizeof *values);
        for (size_t p = 0; p < b.point_count; p++)
            values[p] = round == 2 ? urand() - 0.5 : (double)(int)(urand() * 5) - 2.0;
        isosurf_volume vol;
        isosurf_volume_init(&vol, values, ISOSURF_F64, n, n, n);
        vol.spacing[0] = vol.spacing[1] = vol.spacing[2] = 0.5;
        isosurf_extract_options o = {0};
        o.method = ISOSURF_METHOD_MC33;
        o.flags = ISOSURF_EXTRACT_NO_NORMALS | (round == 1 ? ISOSURF_EXTRACT_INVERT : 0);
        double level = round == 2 ? 0.01 : 0.0;
        isosurf_mesh grid = {0}, un = {0};
        isosurf_error err = {0};
        CHECK_OK(isosurf_extract(&vol, level, &o, &grid, &err), &err);
        o.method = ISOSURF_METHOD_DEFAULT;
        isosurf_unstructured_grid g = grid_of(&b);
        CHECK_OK(isosurf_extract_unstructured(&g, values, level, &o, &un, &err), &err);
        CHECK_MSG(grid.triangle_count == un.triangle_count && grid.triangle_count > 100,
                  "round %d: %zu triangles on the grid, %zu unstructured", round,
                  grid.triangle_count, un.triangle_count);
        CHECK_MSG(grid.vertex_count == un.vertex_count, "round %d: %zu vertices vs %zu", round,
                  grid.vertex_count, un.vertex_count);
        size_t differ = 0;
        for (size_t t = 0; t < grid.triangle_count && t < un.triangle_count; t++)
            for (int c = 0; c < 3; c++) {
                const float *p = grid.positions + 3 * grid.indices[3 * t + c];
                const float *q = un.positions + 3 * un.indices[3 * t + c];
                for (int a = 0; a < 3; a++)
                    differ += fabsf(p[a] - q[a]) > 1e-6f;
            }
        CHECK_MSG(differ == 0, "round %d: %zu corner coordinates differ", round, differ);
        isosurf_mesh_free(&grid);
        isosurf_mesh_free(&un);
        free(values);
        builder_free(&b);
    }
}

/* A per-face flag for the mixed grid: 1 when the face is two triangles. */
static int face_split(size_t n, int axis, size_t i, size_t j, size_t k)
{
    uint64_t h =
        (uint64_t)axis * 0x9E3779B97F4A7C15ull ^ (i + 131 * (j + 131 * k)) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 29;
    (void)n;
    return (int)(h % 3 == 0);
}

/* A conforming mixed grid on n^3 points: each cube a hexahedron (all faces
 * quadrilaterals, half of them), two wedges (top and bottom split, sides
 * not), or a center point with a pyramid on each quadrilateral face and two
 * tetrahedra on each split face. A split face is cut along the diagonal
 * from its smallest node (the Freudenthal diagonal), so both cubes agree. */
static void mixed_grid(grid_builder *b, size_t n, uint64_t seed)
{
    rng_state = seed;
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                add_point(b, (double)i + 0.1 * (urand() - 0.5), (double)j + 0.1 * (urand() - 0.5),
                          (double)k + 0.1 * (urand() - 0.5));
    for (size_t k = 0; k + 1 < n; k++)
        for (size_t j = 0; j + 1 < n; j++)
            for (size_t i = 0; i + 1 < n; i++) {
                int64_t c[8]; /* mc corners x + 2y + 4z */
                for (int q = 0; q < 8; q++)
                    c[q] =
                        (int64_t)((i + (q & 1)) + n * ((j + ((q >> 1) & 1)) + n * (k + (q >> 2))));
                /* faces (axis, side): split flags */
                int split[3][2];
                size_t at[3] = {i, j, k};
                for (int a = 0; a < 3; a++)
                    for (int s = 0; s < 2; s++) {
                        size_t f[3] = {at[0], at[1], at[2]};
                        f[a] += (size_t)s;
                        split[a][s] = face_split(n, a, f[0], f[1], f[2]);
                    }
                int any = 0, sides = 0;
                for (int a = 0; a < 3; a++)
                    for (int s = 0; s < 2; s++) {
                        any |= split[a][s];
                        sides |= a < 2 && split[a][s];
                    }
                double r = urand();
                if (!any && r < 0.6) {
                    int64_t h[8] = {c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6]};
                    add_cell(b, ISOSURF_CELL_HEXAHEDRON, h, 8);
                    continue;
                }
                if (!sides && split[2][0] && split[2][1]) {
                    int64_t w1[6] = {c[0], c[1], c[3], c[4], c[5], c[7]};
                    int64_t w2[6] = {c[0], c[3], c[2], c[4], c[7], c[6]};
                    add_cell(b, ISOSURF_CELL_WEDGE, w1, 6);
                    add_cell(b, ISOSURF_CELL_WEDGE, w2, 6);
                    continue;
                }
                double cx = 0, cy = 0, cz = 0;
                for (int q = 0; q < 8; q++) {
                    cx += b->points[3 * c[q]] / 8;
                    cy += b->points[3 * c[q] + 1] / 8;
                    cz += b->points[3 * c[q] + 2] / 8;
                }
                int64_t m = (int64_t)add_point(b, cx, cy, cz);
                static const int faces[3][2][4] = {{{0, 4, 6, 2}, {1, 3, 7, 5}},
                                                   {{0, 1, 5, 4}, {2, 6, 7, 3}},
                                                   {{0, 2, 3, 1}, {4, 5, 7, 6}}};
                for (int a = 0; a < 3; a++)
                    for (int s = 0; s < 2; s++) {
                        const int *f = faces[a][s];
                        if (!split[a][s]) {
                            int64_t p[5] = {c[f[0]], c[f[1]], c[f[2]], c[f[3]], m};
                            add_cell(b, ISOSURF_CELL_PYRAMID, p, 5);
                            continue;
                        }
                        /* the diagonal from the face's smallest corner (lowest bits) */
                        int lo = 0;
                        for (int q = 1; q < 4; q++)
                            if (c[f[q]] < c[f[lo]])
                                lo = q;
                        int o = (lo + 2) & 3;
                        int64_t t1[4] = {c[f[lo]], c[f[(lo + 1) & 3]], c[f[o]], m};
                        int64_t t2[4] = {c[f[lo]], c[f[o]], c[f[(lo + 3) & 3]], m};
                        add_cell(b, ISOSURF_CELL_TETRA, t1, 4);
                        add_cell(b, ISOSURF_CELL_TETRA, t2, 4);
                    }
            }
}

static void test_mixed(void)
{
    for (uint64_t seed = 1; seed <= 3; seed++) {
        grid_builder b = {0};
        const size_t n = 16;
        mixed_grid(&b, n, seed);
        size_t kinds[15] = {0};
        for (size_t c = 0; c < b.cell_count; c++)
            kinds[b.types[c]]++;
        CHECK(kinds[10] && kinds[12] && kinds[13] && kinds[14]);
        double *values = malloc(b.point_count * sizeof *values);
        for (size_t p = 0; p < b.point_count; p++) {
            const double *x = b.points + 3 * p;
            double d = 0;
            for (int a = 0; a < 3; a++)
                d += (x[a] - 7.5) * (x[a] - 7.5);
            /* noise inside, outside (negative) near the boundary */
            values[p] = sqrt(d) > 6.0 ? -1.0 : urand() - 0.45;
        }
        isosurf_unstructured_grid g = grid_of(&b);
        isosurf_mesh first = {0};
        for (int threads = 1; threads <= 4; threads++) {
            isosurf_extract_options o = {0};
            o.threads = threads;
            isosurf_mesh m = {0};
            isosurf_error err = {0};
            CHECK_OK(isosurf_extract_unstructured(&g, values, 0.0, &o, &m, &err), &err);
            if (threads == 1) {
                isosurf_mesh_report r = mesh_report(&m);
                CHECK_MSG(r.closed && r.oriented && r.nonmanifold_edges == 0 &&
                              r.nonmanifold_vertices == 0 && r.degenerate_triangles == 0 &&
                              r.boundary_edges == 0 && m.triangle_count > 1000,
                          "seed %llu: %zu triangles, closed %d oriented %d, %zu boundary %zu "
                          "non-manifold edges %zu vertices, %zu degenerate",
                          (unsigned long long)seed, m.triangle_count, r.closed, r.oriented,
                          r.boundary_edges, r.nonmanifold_edges, r.nonmanifold_vertices,
                          r.degenerate_triangles);
                CHECK(r.volume > 0);
                first = m;
                continue;
            }
            CHECK(m.vertex_count == first.vertex_count && m.triangle_count == first.triangle_count);
            if (m.vertex_count == first.vertex_count && m.triangle_count == first.triangle_count) {
                CHECK(!memcmp(m.positions, first.positions, 12 * m.vertex_count));
                CHECK(!memcmp(m.normals, first.normals, 12 * m.vertex_count));
                CHECK(!memcmp(m.indices, first.indices, 12 * m.triangle_count));
            }
            isosurf_mesh_free(&m);
        }
        isosurf_mesh_free(&first);
        free(values);
        builder_free(&b);
    }
}

/* Every cube of an n^3 grid as six Freudenthal tetrahedra, values the
 * distance from the center: a sphere of radius r. */
static void test_tet_sphere(void)
{
    double prev = 1e9;
    for (size_t n = 12; n <= 48; n *= 2) {
        grid_builder b = {0};
        double h = 2.0 / (double)(n - 1);
        for (size_t k = 0; k < n; k++)
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++)
                    add_point(&b, -1 + h * (double)i, -1 + h * (double)j, -1 + h * (double)k);
        static const int kuhn[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                       {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
        for (size_t k = 0; k + 1 < n; k++)
            for (size_t j = 0; j + 1 < n; j++)
                for (size_t i = 0; i + 1 < n; i++)
                    for (int t = 0; t < 6; t++) {
                        int64_t v[4];
                        for (int q = 0; q < 4; q++) {
                            int c = kuhn[t][q];
                            v[q] = (int64_t)((i + (c & 1)) +
                                             n * ((j + ((c >> 1) & 1)) + n * (k + (c >> 2))));
                        }
                        add_cell(&b, ISOSURF_CELL_TETRA, v, 4);
                    }
        double *values = malloc(b.point_count * sizeof *values);
        for (size_t p = 0; p < b.point_count; p++) {
            const double *x = b.points + 3 * p;
            values[p] = 0.7 - sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        }
        isosurf_unstructured_grid g = grid_of(&b);
        isosurf_mesh m = {0};
        isosurf_error err = {0};
        CHECK_OK(isosurf_extract_unstructured(&g, values, 0.0, NULL, &m, &err), &err);
        isosurf_mesh_report r = mesh_report(&m);
        double exact = 4 * M_PI * 0.49, rel = fabs(r.area - exact) / exact;
        CHECK_MSG(r.closed && r.oriented && r.genus == 0 && r.components == 1 &&
                      r.degenerate_triangles == 0,
                  "n %zu: closed %d genus %lld components %zu", n, r.closed, r.genus, r.components);
        CHECK_MSG(rel < prev && rel < 0.03, "n %zu: area %g, exact %g", n, r.area, exact);
        prev = rel;
        /* normals point outward, away from the center (decreasing values) */
        size_t inward = 0;
        for (size_t v = 0; v < m.vertex_count; v++) {
            const float *p = m.positions + 3 * v, *nn = m.normals + 3 * v;
            inward += p[0] * nn[0] + p[1] * nn[1] + p[2] * nn[2] < 0;
        }
        CHECK(inward == 0);
        isosurf_mesh_free(&m);
        free(values);
        builder_free(&b);
    }
}

/* Linear fields carried as attributes are the field at every vertex, up to
 * float rounding: edge vertices (tetrahedra, wedges, pyramids, hexahedra)
 * and mc33's vertices inside hexahedra; the same bytes for 1 and 3
 * threads; bad attributes are INVALID_ARGUMENT. */
static double lin_scalar(const double *x)
{
    return 2 * x[0] - 3 * x[1] + 0.5 * x[2] + 1;
}

static void test_attributes(void)
{
    grid_builder b = {0};
    const size_t n = 12;
    mixed_grid(&b, n, 7);
    double *values = malloc(b.point_count * sizeof *values);
    double *scalar = malloc(b.point_count * sizeof *scalar);
    double *vec = malloc(3 * b.point_count * sizeof *vec);
    for (size_t p = 0; p < b.point_count; p++) {
        const double *x = b.points + 3 * p;
        double d = 0;
        for (int a = 0; a < 3; a++)
            d += (x[a] - 5.5) * (x[a] - 5.5);
        values[p] = sqrt(d) > 4.5 ? -1.0 : urand() - 0.45;
        scalar[p] = lin_scalar(x);
        vec[3 * p] = x[0];
        vec[3 * p + 1] = x[1] + x[2];
        vec[3 * p + 2] = -4 * x[2];
    }
    isosurf_point_attribute attrs[2] = {{"pressure", scalar, 1}, {"velocity", vec, 3}};
    isosurf_unstructured_grid g = grid_of(&b);
    isosurf_extract_options o = {0};
    o.point_attributes = attrs;
    o.point_attribute_count = 2;
    isosurf_mesh m = {0}, m3 = {0}, plain = {0};
    isosurf_error err = {0};
    o.threads = 1;
    CHECK_OK(isosurf_extract_unstructured(&g, values, 0.0, &o, &m, &err), &err);
    o.threads = 3;
    CHECK_OK(isosurf_extract_unstructured(&g, values, 0.0, &o, &m3, &err), &err);
    CHECK_OK(isosurf_extract_unstructured(&g, values, 0.0, NULL, &plain, &err), &err);
    CHECK(plain.attribute_count == 0 && plain.attributes == NULL);
    CHECK(m.attribute_count == 2 && m.vertex_count == plain.vertex_count);
    CHECK(!memcmp(m.positions, plain.positions, 12 * m.vertex_count));
    CHECK(!memcmp(m.indices, plain.indices, 12 * m.triangle_count));
    CHECK(!strcmp(m.attributes[0].name, "pressure") && m.attributes[0].components == 1);
    CHECK(!strcmp(m.attributes[1].name, "velocity") && m.attributes[1].components == 3);
    CHECK(m3.attribute_count == 2 && m3.vertex_count == m.vertex_count);
    for (int i = 0; i < 2 && m3.vertex_count == m.vertex_count; i++)
        CHECK(!memcmp(m.attributes[i].values, m3.attributes[i].values,
                      4 * m.attributes[i].components * m.vertex_count));
    /* the vertices inside hexahedra come after those on edges: count them */
    size_t bad = 0, interior = 0;
    double worst = 0;
    for (size_t v = 0; v < m.vertex_count; v++) {
        const float *pf = m.positions + 3 * v;
        double x[3] = {pf[0], pf[1], pf[2]};
        double want[4] = {lin_scalar(x), x[0], x[1] + x[2], -4 * x[2]};
        /* |error| <= |grad| |position rounding| + the value's rounding */
        double scale[4] = {2 * fabs(x[0]) + 3 * fabs(x[1]) + 0.5 * fabs(x[2]) + 1, fabs(x[0]),
                           fabs(x[1]) + fabs(x[2]), 4 * fabs(x[2])};
        float got[4] = {m.attributes[0].values[v], m.attributes[1].values[3 * v],
                        m.attributes[1].values[3 * v + 1], m.attributes[1].values[3 * v + 2]};
        for (int k = 0; k < 4; k++) {
            double e = fabs(got[k] - want[k]) / (scale[k] * FLT_EPSILON);
            worst = e > worst ? e : worst;
            bad += e > 4;
        }
    }
    for (size_t c = 0; c < b.cell_count; c++)
        interior += b.types[c] == ISOSURF_CELL_HEXAHEDRON;
    CHECK_MSG(bad == 0, "%zu attribute values off the linear field (worst %.2f float epsilons)",
              bad, worst);
    CHECK(interior > 0 && m.vertex_count > 500);
    /* coloured by an attribute: the bar spans its range, viridis from dark
     * purple (bottom) to yellow (top), in the 112 columns at the right */
    float lo = INFINITY, hi = -INFINITY;
    for (size_t v = 0; v < m.vertex_count; v++) {
        float x = m.attributes[0].values[v];
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
    }
    isosurf_render_options ro = {0};
    ro.width = 512;
    ro.height = 384;
    ro.color = ISOSURF_COLOR_ATTRIBUTE;
    ro.color_attribute = "pressure";
    isosurf_image img = {0};
    CHECK_OK(isosurf_render(&m, &ro, &img, &err), &err);
    CHECK(img.color_min == lo && img.color_max == hi && lo < hi);
    if (img.rgb) {
        const uint8_t *top = img.rgb + 3 * (50 * 512 + 419), *bottom = img.rgb + 3 * (335 * 512 + 419);
        CHECK_MSG(top[0] > 200 && top[1] > 180 && top[2] < 100, "bar top %d %d %d", top[0], top[1],
                  top[2]);
        CHECK_MSG(bottom[0] < 100 && bottom[1] < 40 && bottom[2] > 60, "bar bottom %d %d %d",
                  bottom[0], bottom[1], bottom[2]);
        size_t coloured = 0; /* the mesh's pixels, left of the bar: not grey */
        for (size_t i = 0; i < (size_t)384 * 512; i++) {
            const uint8_t *q = img.rgb + 3 * i;
            coloured += (i % 512) < 400 && (abs(q[0] - q[1]) > 30 || abs(q[1] - q[2]) > 30);
        }
        CHECK(coloured > 1000);
    }
    isosurf_image_free(&img);
    ro.color_attribute = "nosuch";
    CHECK(isosurf_render(&m, &ro, &img, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "render: colour by attribute 'nosuch': the mesh has "
                                  "'pressure', 'velocity'") == 0,
              "%s", err.message);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&m3);
    isosurf_mesh_free(&plain);
    /* bad attributes */
    isosurf_point_attribute wide = {"t", vec, 5}, noname = {"", vec, 1}, novalues = {"u", NULL, 1};
    const isosurf_point_attribute *badlist[3] = {&wide, &noname, &novalues};
    for (int i = 0; i < 3; i++) {
        o.point_attributes = badlist[i];
        o.point_attribute_count = 1;
        CHECK(isosurf_extract_unstructured(&g, values, 0.0, &o, &m, &err) ==
              ISOSURF_ERR_INVALID_ARGUMENT);
        CHECK(m.vertex_count == 0 && m.attributes == NULL);
    }
    free(values);
    free(scalar);
    free(vec);
    builder_free(&b);
}

static void expect_error(isosurf_unstructured_grid *g, const char *message)
{
    isosurf_error err = {0};
    isosurf_status st = isosurf_unstructured_validate(g, &err);
    CHECK_MSG(st != ISOSURF_OK && strcmp(err.message, message) == 0, "got '%s', want '%s'",
              err.message, message);
}

static void test_bad(void)
{
    double pts[5 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    int64_t conn[4] = {0, 1, 2, 3}, off[2] = {0, 4};
    uint8_t type = ISOSURF_CELL_TETRA;
    isosurf_unstructured_grid g = {pts, 5, &type, off, conn, 1};
    isosurf_error err = {0};
    CHECK_OK(isosurf_unstructured_validate(&g, &err), &err);
    conn[3] = 7;
    expect_error(&g, "cell 0 (tetra): node 3 is point 7, out of range (5 points)");
    conn[3] = 3;
    type = 42;
    expect_error(&g, "cell 0 has type 42: only tetra (10), hexahedron (12), wedge (13) and "
                     "pyramid (14) are read");
    type = ISOSURF_CELL_TETRA;
    conn[1] = 2;
    conn[2] = 1;
    expect_error(&g, "cell 0 (tetra) is inverted: volume -0.166667");
    conn[1] = 1;
    conn[2] = 2;
    conn[3] = 1;
    expect_error(&g, "cell 0 (tetra) is degenerate: volume 0");
    conn[3] = 3;
    pts[4] = NAN;
    expect_error(&g, "point 1 has a coordinate that is not finite (nan)");
    pts[4] = 0;
    off[1] = 5;
    expect_error(&g, "cell 0 (tetra) has 5 nodes, not 4");
}

int main(void)
{
    test_hex_grid_is_mc33();
    test_mixed();
    test_tet_sphere();
    test_attributes();
    test_bad();
    return test_finish("test_unstructured_extract");
}
