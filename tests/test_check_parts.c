/*
 * test_check_parts.c - isosurf_mesh_check_part and isosurf_mesh_triangle_terms
 * (issue 25: isosurf-mpi --check): a mesh cut into pieces of consecutive
 * vertices and triangles, each piece's report taken on the whole mesh (which
 * holds every triangle around its vertices), sums to isosurf_mesh_check's
 * counts; the pieces' area and volume terms added in triangle order give its
 * area and volume to the bit; the components of each piece's triangles,
 * joined where pieces share a vertex, are its components. On the gyroid and
 * seeded noise (open at the grid's faces, several components) from every
 * method, a torus (closed, genus 1) and a hand-made mesh with a boundary, a
 * non-manifold edge, a flipped triangle and a degenerate one.
 */
#include "isosurf.h"
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

static uint32_t find(uint32_t *p, uint32_t x)
{
    while (p[x] != x)
        x = p[x] = p[p[x]];
    return x;
}

/* The mesh in `pieces` pieces; compares the sums with the whole report. */
static void check_pieces(const char *what, const isosurf_mesh *m, size_t pieces)
{
    isosurf_mesh_report whole, sum, r;
    isosurf_error err = {0};
    CHECK_MSG(isosurf_mesh_check(m, &whole, NULL, &err) == ISOSURF_OK, "%s: %s", what, err.message);
    memset(&sum, 0, sizeof sum);
    sum.oriented = 1;
    size_t n = m->vertex_count, t = m->triangle_count;
    uint32_t *labels = malloc((n ? n : 1) * sizeof *labels);
    /* piece, label -> node: node = vertex index of the label (labels are
     * vertices), but distinct per piece: piece * n + label */
    uint32_t *owner_node = malloc((n ? n : 1) * sizeof *owner_node);
    uint32_t *parent = malloc((n ? pieces * n : 1) * sizeof *parent);
    double *terms = malloc(2 * (t ? t : 1) * sizeof *terms);
    for (size_t i = 0; i < pieces * n; i++)
        parent[i] = (uint32_t)i;
    for (size_t v = 0; v < n; v++)
        owner_node[v] = UINT32_MAX;
    int first_box = 1;
    size_t joins = 0;
    for (size_t p = 0; p < pieces; p++) {
        isosurf_mesh_check_range range = {n * p / pieces, n * (p + 1) / pieces, t * p / pieces,
                                          t * (p + 1) / pieces, labels};
        CHECK_MSG(isosurf_mesh_check_part(m, &range, &r, NULL, &err) == ISOSURF_OK, "%s: %s", what,
                  err.message);
        sum.vertices += r.vertices;
        sum.unreferenced_vertices += r.unreferenced_vertices;
        sum.triangles += r.triangles;
        sum.edges += r.edges;
        sum.boundary_edges += r.boundary_edges;
        sum.nonmanifold_edges += r.nonmanifold_edges;
        sum.nonmanifold_vertices += r.nonmanifold_vertices;
        sum.components += r.components;
        sum.oriented &= r.oriented;
        for (int a = 0; a < 3 && r.vertices; a++) {
            if (first_box || r.bbox_min[a] < sum.bbox_min[a])
                sum.bbox_min[a] = r.bbox_min[a];
            if (first_box || r.bbox_max[a] > sum.bbox_max[a])
                sum.bbox_max[a] = r.bbox_max[a];
        }
        first_box &= r.vertices == 0;
        /* join this piece's components with the earlier pieces' at shared
         * vertices (owner_node: the first piece's node at each vertex) */
        for (size_t v = 0; v < n; v++) {
            if (labels[v] == UINT32_MAX)
                continue;
            uint32_t node = (uint32_t)(p * n + labels[v]);
            if (owner_node[v] == UINT32_MAX) {
                owner_node[v] = node;
                continue;
            }
            uint32_t a = find(parent, owner_node[v]), b = find(parent, node);
            if (a != b) {
                parent[a < b ? b : a] = a < b ? a : b;
                joins++;
            }
        }
        sum.degenerate_triangles += isosurf_mesh_triangle_terms(
            m, range.triangle_begin, range.triangle_end, (double[3]){0, 0, 0},
            terms + range.triangle_begin, terms + t + range.triangle_begin);
    }
    sum.components -= joins;
    isosurf_mesh_report_finish(&sum);
    /* the terms around the whole box's centre, added in order */
    double centre[3];
    for (int a = 0; a < 3; a++)
        centre[a] = 0.5 * (sum.bbox_min[a] + sum.bbox_max[a]);
    isosurf_mesh_triangle_terms(m, 0, t, centre, terms, terms + t);
    double area = 0, volume = 0;
    for (size_t i = 0; i < t; i++) {
        area += terms[i];
        volume += terms[t + i];
    }
    sum.area = area;
    sum.volume = volume / 6.0;
    CHECK_MSG(memcmp(&sum, &whole, sizeof sum) == 0,
              "%s in %zu pieces: V %zu/%zu unref %zu/%zu E %zu/%zu boundary %zu/%zu nm-e %zu/%zu "
              "nm-v %zu/%zu comp %zu/%zu degen %zu/%zu oriented %d/%d closed %d/%d euler %lld/%lld "
              "genus %lld/%lld area %.17g/%.17g volume %.17g/%.17g",
              what, pieces, sum.vertices, whole.vertices, sum.unreferenced_vertices,
              whole.unreferenced_vertices, sum.edges, whole.edges, sum.boundary_edges,
              whole.boundary_edges, sum.nonmanifold_edges, whole.nonmanifold_edges,
              sum.nonmanifold_vertices, whole.nonmanifold_vertices, sum.components,
              whole.components, sum.degenerate_triangles, whole.degenerate_triangles, sum.oriented,
              whole.oriented, sum.closed, whole.closed, sum.euler, whole.euler, sum.genus,
              whole.genus, sum.area, whole.area, sum.volume, whole.volume);
    free(labels);
    free(owner_node);
    free(parent);
    free(terms);
}

static void check_mesh(const char *what, const isosurf_mesh *m)
{
    for (size_t pieces = 1; pieces <= 7; pieces++)
        check_pieces(what, m, pieces);
}

static void check_field(isosurf_field_kind kind, size_t n, uint64_t seed, double level)
{
    isosurf_volume_data d;
    isosurf_error err = {0};
    if (isosurf_field_generate(kind, n, seed, &d, NULL, &err) != ISOSURF_OK) {
        CHECK_MSG(0, "field: %s", err.message);
        return;
    }
    static const isosurf_method methods[] = {ISOSURF_METHOD_MC33, ISOSURF_METHOD_MC,
                                             ISOSURF_METHOD_MT,   ISOSURF_METHOD_SN,
                                             ISOSURF_METHOD_DC,   ISOSURF_METHOD_MDC};
    for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++) {
        isosurf_extract_options o = {0};
        o.method = methods[i];
        o.threads = 1;
        isosurf_mesh m;
        if (isosurf_extract(&d.view, level, &o, &m, &err) != ISOSURF_OK) {
            CHECK_MSG(0, "extract: %s", err.message);
            continue;
        }
        char what[64];
        snprintf(what, sizeof what, "%s %s", isosurf_field_get_info(kind)->name,
                 isosurf_method_name(methods[i]));
        check_mesh(what, &m);
        isosurf_mesh_free(&m);
    }
    isosurf_volume_data_free(&d);
}

int main(void)
{
    check_field(ISOSURF_FIELD_GYROID, 20, 0, 0.0);
    check_field(ISOSURF_FIELD_NOISE, 18, 3, 0.0);
    check_field(ISOSURF_FIELD_TORUS, 16, 0, 0.0);
    /* a square of two triangles, a third on one edge (non-manifold), a
     * fourth flipped against its neighbour, a fifth degenerate, a sixth
     * apart, an unreferenced vertex */
    float pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, 1,
                   2, 0, 0, 5, 5, 5, 6, 5, 5, 5, 6, 5, 9,    9,    9};
    uint32_t idx[] = {0, 1, 2, 0, 2, 3, 0, 2, 4, 1, 5, 2, 3, 3, 2, 6, 7, 8};
    isosurf_mesh m = {0};
    m.positions = pos;
    m.indices = idx;
    m.vertex_count = sizeof pos / sizeof pos[0] / 3;
    m.triangle_count = sizeof idx / sizeof idx[0] / 3;
    check_mesh("hand-made", &m);
    /* an empty mesh */
    m.triangle_count = 0;
    check_mesh("no triangles", &m);
    /* a range outside the mesh */
    isosurf_mesh_check_range bad = {0, 99, 0, 0, NULL};
    isosurf_mesh_report r;
    isosurf_error err = {0};
    CHECK_MSG(isosurf_mesh_check_part(&m, &bad, &r, NULL, &err) == ISOSURF_ERR_INVALID_ARGUMENT,
              "a range past the vertices is refused");
    fprintf(stderr, "%d checks, %d failed\n", test_checks, test_failures);
    return test_failures ? 1 : 0;
}
