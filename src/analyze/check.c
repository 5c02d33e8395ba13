/*
 * check.c - topology and measures of an indexed triangle mesh
 * (isosurf_mesh_check): referenced vertices, undirected edges and their use
 * counts, boundary and non-manifold edges, non-manifold vertices, connected
 * components, degenerate triangles, orientation, Euler characteristic and
 * genus, surface area, signed volume and bounding box.
 *
 * Method, linear in the mesh size apart from sorting each vertex's small link
 * (fastest when triangles come in grid order as extraction writes them: the
 * corner -> triangle lookups then stay in cache):
 *   1. Vertex -> corner adjacency as offset + data arrays (CSR), built by a
 *      counting sort of the 3m corners (corner id = 3 * triangle + slot).
 *   2. For each vertex v, its link: for every corner of v, the two other
 *      vertices of the triangle with the direction of the edge (v -> next is
 *      "out", prev -> v is "in"). Sorting the link by the other vertex w groups
 *      the uses of each undirected edge {v, w}; the edge is counted at its
 *      smaller vertex. The corners of v are joined by a local union-find
 *      through the edges {v, w} used exactly twice; v is manifold when they
 *      form one fan (a disk or half-disk) and no edge of v has 3+ uses.
 *   3. Components: a union-find over vertices joined by each triangle.
 *
 * Conventions for odd input:
 *   - An edge whose two ends are the same vertex (a triangle with a repeated
 *     index) is not an edge; the triangle counts as degenerate. Its other
 *     edges are counted as usual, so (v, v, w) uses {v, w} twice, once each
 *     way; its corners at v are one face of v's fan.
 *   - An empty mesh (no triangles) is closed and oriented, with euler 0,
 *     genus 0 and 0 components; every vertex is unreferenced, bbox is 0.
 *   - The genus is (2 * components - euler) / 2, reported only for a closed,
 *     oriented mesh with no non-manifold vertex; otherwise -1.
 */
#include "common.h"
#include "index_check.h"
#include "sort.h"
#include "union_find.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The checker stores corner ids and per-vertex corner positions (shifted left
 * by one) in 32 bits. */
#define CHECK_MAX_TRIANGLES ((size_t)0x7fffffff / 3)

/* Scratch of one call, released together. */
typedef struct check_work {
    isosurf_allocator alloc;
    uint32_t *offsets; /* vertex_count + 1: corners of v are corners[offsets[v]..offsets[v+1]) */
    uint32_t *corners; /* 3 * triangle_count corner ids, grouped by vertex */
    uint32_t *parent;  /* vertex_count: union-find over vertices (components) */
    uint64_t *links;   /* 2 * max degree: the link of one vertex */
    uint32_t *local;   /* max degree: union-find over the corners of one vertex */
    uint32_t max_degree;
} check_work;

static void work_free(check_work *w)
{
    isosurf__free(&w->alloc, w->offsets);
    isosurf__free(&w->alloc, w->corners);
    isosurf__free(&w->alloc, w->parent);
    isosurf__free(&w->alloc, w->links);
    isosurf__free(&w->alloc, w->local);
}

/* Step 1: offsets[v] = first corner of v; corners[] = corner ids by vertex.
 * Returns the largest vertex degree (in corners). */
static uint32_t build_vertex_corners(const isosurf_mesh *mesh, uint32_t *offsets,
                                     uint32_t *corners)
{
    const uint32_t *idx = mesh->indices;
    size_t n = mesh->vertex_count, corner_count = 3 * mesh->triangle_count;
    memset(offsets, 0, (n + 1) * sizeof *offsets);
    for (size_t h = 0; h < corner_count; h++)
        offsets[idx[h] + 1]++;
    uint32_t max_degree = 0;
    for (size_t v = 0; v < n; v++) {
        if (offsets[v + 1] > max_degree)
            max_degree = offsets[v + 1];
        offsets[v + 1] += offsets[v];
    }
    /* Scatter with offsets[v] as v's write cursor; afterwards offsets[v] is
     * the end of v's range (the start of v + 1), so shift back by one. */
    for (size_t h = 0; h < corner_count; h++)
        corners[offsets[idx[h]]++] = (uint32_t)h;
    memmove(offsets + 1, offsets, n * sizeof *offsets);
    offsets[0] = 0;
    return max_degree;
}

static void measure_bbox(const isosurf_mesh *mesh, const uint32_t *offsets, size_t v0, size_t v1,
                         isosurf_mesh_report *r)
{
    const float *pos = mesh->positions;
    int first = 1;
    for (size_t v = v0; v < v1; v++) {
        if (offsets[v + 1] == offsets[v])
            continue;
        r->vertices++;
        for (int a = 0; a < 3; a++) {
            double x = pos[3 * v + (size_t)a];
            if (first || x < r->bbox_min[a])
                r->bbox_min[a] = x;
            if (first || x > r->bbox_max[a])
                r->bbox_max[a] = x;
        }
        first = 0;
    }
    r->unreferenced_vertices = (v1 - v0) - r->vertices;
}

/* Triangle t's area and six times its signed volume relative to `centre`
 * (the triple product), in double; 1 if it is degenerate. The check sums
 * these in triangle order, so isosurf_mesh_triangle_terms' callers that add
 * them in that order get the check's bits. */
static int triangle_terms(const float *pos, const uint32_t *idx, size_t t, const double centre[3],
                          double *area, double *volume)
{
    uint32_t i0 = idx[3 * t], i1 = idx[3 * t + 1], i2 = idx[3 * t + 2];
    double q[3][3];
    for (int a = 0; a < 3; a++) {
        q[0][a] = pos[3 * (size_t)i0 + (size_t)a] - centre[a];
        q[1][a] = pos[3 * (size_t)i1 + (size_t)a] - centre[a];
        q[2][a] = pos[3 * (size_t)i2 + (size_t)a] - centre[a];
    }
    double e1[3] = {q[1][0] - q[0][0], q[1][1] - q[0][1], q[1][2] - q[0][2]};
    double e2[3] = {q[2][0] - q[0][0], q[2][1] - q[0][1], q[2][2] - q[0][2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    *area = 0.5 * len;
    /* dot(q0, cross(q1, q2)) */
    *volume = q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) +
              q[0][1] * (q[1][2] * q[2][0] - q[1][0] * q[2][2]) +
              q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
    return i0 == i1 || i1 == i2 || i2 == i0 || len == 0;
}

/* Area, signed volume (relative to the bbox centre, to keep the triple
 * products small) and degenerate triangles, all in double. */
static void measure_triangles(const isosurf_mesh *mesh, isosurf_mesh_report *r)
{
    double centre[3];
    for (int a = 0; a < 3; a++)
        centre[a] = 0.5 * (r->bbox_min[a] + r->bbox_max[a]);
    double area = 0, volume = 0;
    for (size_t t = 0; t < mesh->triangle_count; t++) {
        double a, v;
        r->degenerate_triangles +=
            (size_t)triangle_terms(mesh->positions, mesh->indices, t, centre, &a, &v);
        area += a;
        volume += v;
    }
    r->area = area;
    r->volume = volume / 6.0;
}

size_t isosurf_mesh_triangle_terms(const isosurf_mesh *mesh, size_t t0, size_t t1,
                                   const double centre[3], double *area, double *volume)
{
    size_t degenerate = 0;
    for (size_t t = t0; t < t1; t++)
        degenerate += (size_t)triangle_terms(mesh->positions, mesh->indices, t, centre,
                                             &area[t - t0], &volume[t - t0]);
    return degenerate;
}

/* Link entry: other vertex w in the high 32 bits, then the corner's position
 * within v's fan (31 bits) and the direction bit (1: v -> w). */
static size_t gather_link(const uint32_t *idx, uint32_t v, const uint32_t *fan, uint32_t degree,
                          uint64_t *links, uint32_t *local)
{
    size_t count = 0;
    for (uint32_t l = 0; l < degree; l++) {
        uint32_t h = fan[l], t = h / 3, c = h % 3;
        /* Two corners of one (degenerate) triangle are one face of the fan;
         * they sit next to each other since corners are scattered in order. */
        local[l] = (l > 0 && fan[l - 1] / 3 == t) ? l - 1 : l;
        uint32_t next = idx[3 * (size_t)t + (c == 2 ? 0 : c + 1)];
        uint32_t prev = idx[3 * (size_t)t + (c == 0 ? 2 : c - 1)];
        if (next != v)
            links[count++] = (uint64_t)next << 32 | (uint64_t)l << 1 | 1u;
        if (prev != v)
            links[count++] = (uint64_t)prev << 32 | (uint64_t)l << 1;
    }
    return count;
}

/* Step 2 for one vertex: counts the edges at their smaller end and returns 1
 * if the vertex is non-manifold. */
static int analyse_vertex(const isosurf_mesh *mesh, check_work *w, uint32_t v,
                          isosurf_mesh_report *r)
{
    uint32_t begin = w->offsets[v], degree = w->offsets[v + 1] - begin;
    uint32_t *local = w->local;
    uint64_t *links = w->links;
    size_t count = gather_link(mesh->indices, v, w->corners + begin, degree, links, local);
    isosurf_sort_small_u64(links, count);
    int nonmanifold = 0;
    for (size_t g = 0; g < count;) {
        uint32_t other = (uint32_t)(links[g] >> 32);
        size_t end = g, outs = 0;
        while (end < count && (uint32_t)(links[end] >> 32) == other)
            outs += links[end++] & 1u;
        size_t uses = end - g;
        if (other > v) {
            r->edges++;
            if (uses == 1)
                r->boundary_edges++;
            else if (uses >= 3)
                r->nonmanifold_edges++;
            else if (outs != 1)
                r->oriented = 0;
        }
        if (uses >= 3)
            nonmanifold = 1;
        else if (uses == 2)
            isosurf_uf_union(local, (uint32_t)(links[g] >> 1) & 0x7fffffffu,
                     (uint32_t)(links[g + 1] >> 1) & 0x7fffffffu);
        g = end;
    }
    uint32_t fans = 0;
    for (uint32_t l = 0; l < degree; l++)
        fans += isosurf_uf_find(local, l) == l;
    return nonmanifold || fans > 1;
}

static void analyse_vertices(const isosurf_mesh *mesh, check_work *w, size_t v0, size_t v1,
                             isosurf_mesh_report *r)
{
    for (size_t v = v0; v < v1; v++) {
        if (w->offsets[v + 1] == w->offsets[v])
            continue;
        r->nonmanifold_vertices += (size_t)analyse_vertex(mesh, w, (uint32_t)v, r);
    }
}

/* Step 3: components of the triangles [t0, t1), connected through shared
 * vertices. `label` (vertex_count entries, or NULL; filled with UINT32_MAX
 * by the caller): each vertex's component (its root), left UINT32_MAX where
 * none of those triangles uses it. */
static size_t count_components(const isosurf_mesh *mesh, check_work *w, size_t t0, size_t t1,
                               uint32_t *label)
{
    uint32_t *parent = w->parent;
    const uint32_t *idx = mesh->indices;
    for (size_t v = 0; v < mesh->vertex_count; v++)
        parent[v] = (uint32_t)v;
    for (size_t t = t0; t < t1; t++) {
        isosurf_uf_union(parent, idx[3 * t], idx[3 * t + 1]);
        isosurf_uf_union(parent, idx[3 * t], idx[3 * t + 2]);
    }
    size_t components = 0;
    if (!label) { /* the whole mesh's triangles: every referenced vertex */
        for (size_t v = 0; v < mesh->vertex_count; v++)
            components += w->offsets[v + 1] != w->offsets[v] && parent[v] == v;
        return components;
    }
    for (size_t h = 3 * t0; h < 3 * t1; h++) {
        uint32_t v = idx[h], root = isosurf_uf_find(parent, v);
        components += label[v] == UINT32_MAX && v == root;
        label[v] = root;
    }
    return components;
}

void isosurf_mesh_report_finish(isosurf_mesh_report *r)
{
    r->closed = r->boundary_edges == 0 && r->nonmanifold_edges == 0;
    r->euler = (long long)r->vertices - (long long)r->edges + (long long)r->triangles;
    if (r->closed && r->oriented && r->nonmanifold_vertices == 0)
        r->genus = (2 * (long long)r->components - r->euler) / 2;
    else
        r->genus = -1;
}

/* isosurf_mesh_check, or with `range` isosurf_mesh_check_part. */
static isosurf_status check(const isosurf_mesh *mesh, const isosurf_mesh_check_range *range,
                            isosurf_mesh_report *report, const isosurf_allocator *allocator,
                            isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL && report != NULL, err);
    memset(report, 0, sizeof *report);
    ISOSURF_REQUIRE(mesh->triangle_count == 0 || mesh->indices != NULL, err);
    ISOSURF_REQUIRE(mesh->vertex_count == 0 || mesh->positions != NULL, err);
    ISOSURF_RETURN_IF(mesh->vertex_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "mesh: %zu vertices exceed 2^32-1", mesh->vertex_count);
    ISOSURF_RETURN_IF(mesh->triangle_count > CHECK_MAX_TRIANGLES, err, ISOSURF_ERR_TOO_LARGE,
                      "mesh: %zu triangles exceed the checker's limit of %zu",
                      mesh->triangle_count, CHECK_MAX_TRIANGLES);
    size_t n = mesh->vertex_count, m = mesh->triangle_count;
    size_t v0 = range ? range->vertex_begin : 0, v1 = range ? range->vertex_end : n;
    size_t t0 = range ? range->triangle_begin : 0, t1 = range ? range->triangle_end : m;
    ISOSURF_RETURN_IF(v0 > v1 || v1 > n || t0 > t1 || t1 > m, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "mesh check: vertices [%zu, %zu) and triangles [%zu, %zu) are not within "
                      "the mesh's %zu and %zu",
                      v0, v1, t0, t1, n, m);
    isosurf_status st = isosurf__check_indices(mesh, ISOSURF_ERR_FORMAT, "mesh", err);
    if (st != ISOSURF_OK)
        return st;

    report->triangles = t1 - t0;
    report->unreferenced_vertices = v1 - v0;
    report->oriented = 1;
    report->closed = 1;
    if (range && range->components)
        for (size_t v = 0; v < n; v++)
            range->components[v] = UINT32_MAX;
    if (mesh->triangle_count == 0)
        return ISOSURF_OK;

    check_work w = {.alloc = isosurf__allocator_resolve(allocator)};
    w.offsets = isosurf__alloc(&w.alloc, (n + 1) * sizeof *w.offsets);
    w.corners = isosurf__alloc(&w.alloc, 3 * m * sizeof *w.corners);
    w.parent = isosurf__alloc(&w.alloc, n * sizeof *w.parent);
    if (!w.offsets || !w.corners || !w.parent)
        goto no_memory;
    w.max_degree = build_vertex_corners(mesh, w.offsets, w.corners);
    w.links = isosurf__alloc(&w.alloc, 2 * (size_t)w.max_degree * sizeof *w.links);
    w.local = isosurf__alloc(&w.alloc, (size_t)w.max_degree * sizeof *w.local);
    if (!w.links || !w.local)
        goto no_memory;

    measure_bbox(mesh, w.offsets, v0, v1, report);
    if (!range)
        measure_triangles(mesh, report);
    analyse_vertices(mesh, &w, v0, v1, report);
    report->components = count_components(mesh, &w, t0, t1, range ? range->components : NULL);
    if (range)
        report->closed = report->boundary_edges == 0 && report->nonmanifold_edges == 0;
    else
        isosurf_mesh_report_finish(report);
    work_free(&w);
    return ISOSURF_OK;

no_memory:
    work_free(&w);
    memset(report, 0, sizeof *report);
    return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                        "mesh check: cannot allocate work space for %zu vertices, %zu triangles",
                        n, m);
}

isosurf_status isosurf_mesh_check(const isosurf_mesh *mesh, isosurf_mesh_report *report,
                                  const isosurf_allocator *allocator, isosurf_error *err)
{
    return check(mesh, NULL, report, allocator, err);
}

isosurf_status isosurf_mesh_check_part(const isosurf_mesh *mesh,
                                       const isosurf_mesh_check_range *range,
                                       isosurf_mesh_report *report,
                                       const isosurf_allocator *allocator, isosurf_error *err)
{
    ISOSURF_REQUIRE(range != NULL, err);
    return check(mesh, range, report, allocator, err);
}
