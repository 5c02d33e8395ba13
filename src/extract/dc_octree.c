/*
 * dc_octree.c - adaptive dual contouring on an octree (T. Ju, F. Losasso,
 * S. Schaefer, J. Warren, "Dual contouring of Hermite data", SIGGRAPH 2002,
 * section 4: octree simplification with QEFs, contouring the simplified
 * octree, topology-safe simplification).
 *
 * The tree. Level 0 holds the grid's active cells (a corner inside, a
 * corner outside), each with the QEF of its Hermite data (the uniform dc's,
 * dc_cell_qef in dual_contouring.c). A node of level l covers the 2^l cells
 * per axis from its first corner; the grid is padded to a power of two only
 * in thought: a node reaching past the grid never collapses, and cells
 * outside it are never active. Nodes of a level are kept sorted by the
 * Morton code of their coordinates, so a node's children are consecutive in
 * the level below and the tree is built bottom-up in linear passes (serially
 * and in a fixed order: the result does not depend on the thread count; only
 * the cells' QEFs, independent of each other, are computed in parallel).
 *
 * Collapse. A node collapses into one vertex when all its children are
 * leaves (collapsed nodes, single cells, or empty: a block without active
 * cells has all its samples on one side), it lies inside the grid and holds
 * no active cell on the grid's outer faces (so where a surface reaches the
 * border, its open rim is uniform dc's, made of single cells), it
 * passes the topology-safety test below, and the residual E(x) of the sum of
 * its children's QEFs (isosurf__qef_merge: A^T A, A^T b, b^T b and the mass point
 * add) at its vertex x is below the tolerance. x is the truncated-SVD
 * minimiser about the mass point, as in uniform dc (clamped into the node
 * with dc.clamp, E then taken at the clamped point). E is the sum over the
 * node's Hermite samples of the squared distance from x to their planes,
 * so the tolerance is in world units squared and grows with the number of
 * samples a node merges, not an average: a flat patch (E = 0 up to
 * rounding) collapses at any tolerance, a curved one stops collapsing once
 * its nodes' summed error passes it.
 *
 * Topology safety (section 4.2, after Gerstner and Pajarola's test for
 * tetrahedral meshes), on the signs of the node's 27 samples at its corners,
 * edge midpoints, face centres and centre:
 *   1. every active child's sign configuration is manifold;
 *   2. the node's own configuration (its eight corners) is manifold;
 *   3. the sign at the midpoint of each node edge equals the sign at one (at
 *      least) of the edge's ends;
 *   4. the sign at the centre of each face equals that of one of its corners;
 *   5. the sign at the centre equals that of one of the eight corners.
 * "Manifold" here: the mc table traces one polygon (isosurf__mc_case_cycles) and no
 * face has its corners alternating (mc_face_is_ambiguous), the cases where
 * one dc vertex stands for one disc of surface. Together with the children's
 * own tests this makes the samples along every edge of a leaf change sign at
 * most once (by induction: each half of the edge is an edge of a collapsed
 * child, and by 3 the midpoint agrees with an end).
 *
 * Contouring: the paper's recursion. cellProc(node) recurses into the
 * node's 8 children, its 12 inner faces (faceProc) and the 6 halves of its
 * 3 inner edges (edgeProc); faceProc(two nodes) into the 4 sub-faces and
 * the 4 edges inside the face; edgeProc(four nodes) into the 2 halves of the
 * edge, until all four are leaves (a leaf stands in for its would-be
 * children): then the edge is minimal (an edge of the smallest of them),
 * and when its ends differ in sign the leaves' vertices form a quad, or a
 * triangle when one leaf holds two of the four quadrants. Each minimal edge
 * is visited once, and its polygon joins the vertices of all the leaves
 * around it whatever their sizes, so polygons on either side of a change of
 * level share their edges: no cracks. An empty block (no active cell, or outside the grid) ends the
 * recursion: no polygon uses it, so, as in uniform dc, edges on the grid's
 * outer faces give none. Quads split along the better diagonal by the rule
 * of uniform dc (surface_nets.c), so a region of single cells triangulates
 * as uniform dc does.
 *
 * The same polygons come from the grid's own crossed edges (which the
 * sanitizer build checks, counting them: grid_polygons): a minimal edge is a run of grid edges along
 * an edge of a leaf, whose samples change sign at most once (above), so
 * exactly one of its grid edges is crossed when its ends differ and none
 * when they agree, and the four cells of that grid edge lie in the four
 * leaves around the minimal edge; a crossed grid edge inside a face of a
 * leaf is an edge of the finer leaves across it (a triangle) or of none.
 *
 * Output order: vertices by the Morton order of each leaf's first active
 * cell; triangles in the recursion's order from the root (the single node
 * of the top level).
 *
 * Memory: one bit per sample, about 190 bytes per active cell and per node
 * above it, and the mesh. Deviations from the paper: the tree is built
 * bottom-up from the grid (no Hermite octree as input); no collapse of
 * nodes reaching past the grid or holding an active cell on its outer
 * faces; the manifold test of a configuration as stated above.
 */
#include "dc_octree_tree.h"
#include "tri_quality.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The polygon of the crossed edge whose cells' leaves are id[0..3] (counter-
 * clockwise around the edge's axis): written to `out` unless NULL; returns
 * the triangles (0, 1 or 2). `rel`: the vertices relative to the grid's
 * first sample, as floats (the diagonal rule of uniform dc). */
static size_t edge_polygon(const uint32_t id[4], int forward, const float *rel, uint32_t *out)
{
    uint32_t v[4], w[4];
    int n = 0;
    for (int q = 0; q < 4; q++)
        v[q] = id[forward ? q : 3 - q];
    for (int q = 0; q < 4; q++)
        if (v[q] != v[(q + 3) % 4])
            w[n++] = v[q];
    if (n < 3 || (n == 4 && (w[0] == w[2] || w[1] == w[3])))
        return 0;
    if (n == 3) {
        if (out)
            memcpy(out, w, 3 * sizeof *w);
        return 1;
    }
    if (!out)
        return 2;
    const float *x[4];
    for (int q = 0; q < 4; q++)
        x[q] = rel + 3 * (size_t)w[q];
    double a = tri_quality(x[0], x[1], x[2]), b = tri_quality(x[0], x[2], x[3]);
    double e = tri_quality(x[0], x[1], x[3]), f = tri_quality(x[1], x[2], x[3]);
    double d02 = a < b ? a : b, d13 = e < f ? e : f;
    if (d13 > d02) { /* ties: the diagonal from w[0], as uniform dc */
        out[0] = w[0], out[1] = w[1], out[2] = w[3];
        out[3] = w[1], out[4] = w[2], out[5] = w[3];
    } else {
        out[0] = w[0], out[1] = w[1], out[2] = w[2];
        out[3] = w[0], out[4] = w[2], out[5] = w[3];
    }
    return 2;
}

/* ---- contouring: the paper's cellProc, faceProc and edgeProc ---- */

/* A node of the final tree: level and index, or empty (a block without
 * active cells, or outside the grid: at == SIZE_MAX). */
typedef struct ot_ref {
    int level;
    size_t at;
} ot_ref;

typedef struct contour {
    octree *t;
    const float *rel;  /* vertices relative to sample (0, 0, 0), for the diagonals */
    uint32_t *out;     /* the triangles so far, room for `room` */
    size_t triangles, room;
    isosurf_status st; /* a failed growth of `out` */
    isosurf_error *err;
} contour;

/* Room for two more triangles in x->out (doubling). */
static int reserve(contour *x)
{
    if (x->triangles + 2 <= x->room)
        return 1;
    if (x->st != ISOSURF_OK)
        return 0;
    size_t room = x->room ? 2 * x->room : 4096;
    uint32_t *grown = isosurf__ot_alloc(x->t, room, 3 * sizeof *grown, x->err, &x->st);
    if (!grown)
        return 0;
    if (x->out) {
        memcpy(grown, x->out, x->triangles * 3 * sizeof *grown);
        isosurf__free(x->t->alloc, x->out);
        x->t->work -= x->room * 3 * sizeof *grown;
    }
    x->out = grown;
    x->room = room;
    return 1;
}

static int is_empty(ot_ref r) { return r.at == SIZE_MAX; }

/* A leaf of the final tree: a cell, or a collapsed node (the recursion
 * stops at the first collapsed node it meets, its highest). Empty blocks
 * are leaves too. */
static int is_leaf(const octree *t, ot_ref r)
{
    return is_empty(r) || r.level == 0 || t->node[r.level][r.at].collapsed;
}

/* Child c (c = x + 2y + 4z) of r, or r itself when r is a leaf (a leaf
 * stands in for its would-be children, as in the paper). */
static ot_ref sub(const octree *t, ot_ref r, int c)
{
    if (is_leaf(t, r))
        return r;
    const ot_node *p = &t->node[r.level][r.at], *n = t->node[r.level - 1];
    uint64_t key = p->key << 3 | (uint64_t)c;
    ot_ref out = {r.level - 1, SIZE_MAX};
    for (size_t q = p->first; q < p->first + p->children && n[q].key <= key; q++)
        if (n[q].key == key)
            out.at = q;
    return out;
}

/* Quadrant q of the four nodes around an edge along axis a, counter-
 * clockwise around +a: q = 0 (-u, -v), 1 (+u, -v), 2 (+u, +v), 3 (-u, +v)
 * with u = a+1, v = a+2 (mod 3). */
static int quad_u(int q) { return q == 1 || q == 2; }
static int quad_v(int q) { return q >= 2; }

/* Four leaves around a minimal edge along a: a polygon when the edge's ends
 * (the edge of the smallest of them) differ in sign, outward when the lower
 * end is inside. */
static void process_edge(contour *x, const ot_ref r[4], int a)
{
    const octree *t = x->t;
    int u = (a + 1) % 3, v = (a + 2) % 3, q = 0;
    for (int p = 1; p < 4; p++)
        if (r[p].level < r[q].level)
            q = p;
    const ot_node *n = &t->node[r[q].level][r[q].at];
    size_t size = (size_t)1 << r[q].level, e[3];
    for (int b = 0; b < 3; b++)
        e[b] = (size_t)n->at[b] << r[q].level;
    e[u] += quad_u(q) ? 0 : size; /* the edge is on the node's side facing it */
    e[v] += quad_v(q) ? 0 : size;
    int in0 = ot_inside_at(t, e[0], e[1], e[2]);
    e[a] += size;
    if (ot_inside_at(t, e[0], e[1], e[2]) == in0)
        return;
    uint32_t id[4];
    for (int p = 0; p < 4; p++)
        id[p] = t->node[r[p].level][r[p].at].vid;
    if (reserve(x))
        x->triangles += edge_polygon(id, in0, x->rel, x->out + 3 * x->triangles);
}

static void edge_proc(contour *x, const ot_ref r[4], int a)
{
    int leaves = 1;
    for (int q = 0; q < 4; q++) {
        if (is_empty(r[q]))
            return; /* no polygon can use an empty block */
        leaves &= is_leaf(x->t, r[q]);
    }
    if (leaves) {
        process_edge(x, r, a);
        return;
    }
    int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int s = 0; s < 2; s++) { /* the two halves of the edge */
        ot_ref e[4];
        for (int q = 0; q < 4; q++) /* the child touching the edge */
            e[q] = sub(x->t, r[q], s << a | !quad_u(q) << u | !quad_v(q) << v);
        edge_proc(x, e, a);
    }
}

/* The face between r0 (below along a) and r1 (above). */
static void face_proc(contour *x, ot_ref r0, ot_ref r1, int a)
{
    const octree *t = x->t;
    if (is_empty(r0) || is_empty(r1) || (is_leaf(t, r0) && is_leaf(t, r1)))
        return;
    int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int c = 0; c < 4; c++) { /* the four sub-faces */
        int in_plane = (c & 1) << u | (c >> 1) << v;
        face_proc(x, sub(t, r0, 1 << a | in_plane), sub(t, r1, in_plane), a);
    }
    for (int k = 0; k < 2; k++) { /* the edges along u and along v inside the face */
        int b = k ? v : u, w = k ? u : v, bu = (b + 1) % 3;
        for (int s = 0; s < 2; s++) {
            ot_ref e[4];
            for (int q = 0; q < 4; q++) {
                int side_a = bu == a ? quad_u(q) : quad_v(q);
                int side_w = bu == a ? quad_v(q) : quad_u(q);
                /* next to the face in a, on its side of the face's middle in w */
                int c = !side_a << a | side_w << w | s << b;
                e[q] = sub(t, side_a ? r1 : r0, c);
            }
            edge_proc(x, e, b);
        }
    }
}

static void cell_proc(contour *x, ot_ref r)
{
    const octree *t = x->t;
    if (is_leaf(t, r))
        return;
    ot_ref ch[8];
    for (int c = 0; c < 8; c++)
        ch[c] = sub(t, r, c);
    for (int c = 0; c < 8; c++)
        cell_proc(x, ch[c]);
    for (int a = 0; a < 3; a++)
        for (int c = 0; c < 8; c++)
            if (!((c >> a) & 1))
                face_proc(x, ch[c], ch[c | 1 << a], a);
    for (int a = 0; a < 3; a++) {
        int u = (a + 1) % 3, v = (a + 2) % 3;
        for (int s = 0; s < 2; s++) {
            ot_ref e[4];
            for (int q = 0; q < 4; q++)
                e[q] = ch[s << a | quad_u(q) << u | quad_v(q) << v];
            edge_proc(x, e, a);
        }
    }
}

/* The triangles of the whole tree, from its root (the single node of the
 * top level), into x->out (the caller frees it, also on failure). */
static isosurf_status contour_tree(contour *x)
{
    if (x->t->count[0] > 0) {
        ot_ref root = {x->t->levels - 1, 0};
        cell_proc(x, root);
    }
    return x->st;
}

#if OT_CROSS_CHECK
/* The vertex of the leaf holding active cell (i, j, k). */
static uint32_t cell_vertex(const octree *t, size_t i, size_t j, size_t k)
{
    uint64_t key = ot_morton(i, j, k);
    size_t lo = 0, hi = t->count[0];
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->node[0][mid].key <= key)
            lo = mid;
        else
            hi = mid;
    }
    ISOSURF_ASSERT(t->node[0][lo].key == key); /* the cells around a crossed edge are active */
    return t->cell_vid[lo];
}

/* The triangles of every crossed grid edge whose four cells are in the grid
 * (header comment), counted: the same count as the recursion's, which
 * debug builds assert. For an edge along axis a
 * with u = a+1, v = a+2 (mod 3), the cells at (du, dv) = (-1,-1), (0,-1),
 * (0,0), (-1,0) from its start: counter-clockwise around +a, outward when
 * the start is inside (as uniform dc). */
static size_t grid_polygons(const octree *t, const float *rel)
{
    static const int du[4] = {-1, 0, 0, -1}, dv[4] = {-1, -1, 0, 0};
    size_t tris = 0;
    for (size_t k = 0; k < t->n[2]; k++)
        for (size_t j = 0; j < t->n[1]; j++)
            for (size_t i = 0; i < t->n[0]; i++) {
                size_t s[3] = {i, j, k};
                int in = ot_inside_at(t, i, j, k);
                for (int a = 0; a < 3; a++) {
                    int u = (a + 1) % 3, v = (a + 2) % 3;
                    if (s[a] + 1 >= t->n[a] || s[u] < 1 || s[u] + 1 >= t->n[u] || s[v] < 1 ||
                        s[v] + 1 >= t->n[v])
                        continue;
                    size_t e[3] = {i, j, k};
                    e[a]++;
                    if (ot_inside_at(t, e[0], e[1], e[2]) == in)
                        continue;
                    uint32_t id[4];
                    for (int q = 0; q < 4; q++) {
                        size_t cell[3] = {i, j, k};
                        cell[u] = (size_t)((ptrdiff_t)cell[u] + du[q]);
                        cell[v] = (size_t)((ptrdiff_t)cell[v] + dv[q]);
                        id[q] = cell_vertex(t, cell[0], cell[1], cell[2]);
                    }
                    tris += edge_polygon(id, in, rel, NULL);
                }
            }
    return tris;
}

#endif

/* Reports progress; nonzero: the caller cancelled. */
static int progress(const isosurf_extract_options *o, double fraction)
{
    return o->progress && o->progress(o->progress_user, fraction);
}

isosurf_status isosurf__dc_octree_run(dual_ctx *c, const dc_octree_params *p, const isosurf_volume *v,
                             double level, const extract_call *call, isosurf_mesh *out,
                             isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    ISOSURF_RETURN_IF(!(p->tolerance >= 0) || !isfinite(p->tolerance), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract: dc.adaptive_tolerance = %g must be finite and >= 0 (0: no "
                      "octree)", p->tolerance);
    for (int a = 0; a < 3; a++)
        ISOSURF_RETURN_IF(v->dims[a] - 1 > ((size_t)1 << OT_MAX_LEVEL), err,
                          ISOSURF_ERR_TOO_LARGE,
                          "extract: the adaptive octree takes at most %zu cells per axis, "
                          "dims[%d] = %zu", (size_t)1 << OT_MAX_LEVEL, a, v->dims[a]);
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    int with_normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
    isosurf_extract_estimate *estimate = call->estimate;
    if (isosurf__grid_setup(&c->mc, v, level, o)) { /* one side only */
        if (estimate)
            return ISOSURF_OK;
        return isosurf_mesh_alloc(out, 0, 0, with_normals, &alloc, err);
    }
    octree t;
    memset(&t, 0, sizeof t);
    t.c = c;
    t.p = p;
    t.alloc = &alloc;
    t.limit = estimate ? 0 : o->max_memory;
    for (int a = 0; a < 3; a++)
        t.n[a] = v->dims[a];
    for (unsigned code = 0; code < 256; code++)
        t.manifold[code] = (uint8_t)isosurf__ot_code_is_manifold(code);

    float *rel = NULL;
    contour tris = {&t, NULL, NULL, 0, 0, ISOSURF_OK, err};
    isosurf_status st = isosurf__ot_build_cells(&t, err);
    if (st != ISOSURF_OK)
        goto done;
    qsort(t.node[0], t.count[0], sizeof(ot_node), isosurf__ot_by_key);
    isosurf__ot_cell_qefs(&t, isosurf_thread_count(o->threads));
    if (progress(o, 0.6))
        goto cancelled;
    for (int l = 0; l < OT_MAX_LEVEL && t.count[l] > 1; l++) {
        size_t collapsed = 0;
        if ((st = isosurf__ot_build_level(&t, l, &collapsed, err)) != ISOSURF_OK)
            goto done;
        if (t.count[l + 1] <= 1) /* the root: one node */
            break;
    }
    if (OT_CROSS_CHECK &&
        !(t.cell_vid = isosurf__ot_alloc(&t, t.count[0] ? t.count[0] : 1, sizeof *t.cell_vid, err, &st)))
        goto done;
    t.vertex = isosurf__ot_alloc(&t, t.count[0] ? t.count[0] : 1, sizeof *t.vertex, err, &st);
    if (!t.vertex)
        goto done;
    isosurf__ot_number_leaves(&t);
    rel = isosurf__ot_alloc(&t, 3 * t.vertices + 1, sizeof *rel, err, &st);
    if (!rel)
        goto done;
    for (size_t q = 0; q < t.vertices; q++)
        for (int a = 0; a < 3; a++)
            rel[3 * q + (size_t)a] = (float)t.vertex[q]->rel[a];
    if (progress(o, 0.8))
        goto cancelled;
    tris.rel = rel;
    if ((st = contour_tree(&tris)) != ISOSURF_OK)
        goto done;
    size_t triangles = tris.triangles;
#if OT_CROSS_CHECK /* the claim of the header comment */
    ISOSURF_ASSERT(grid_polygons(&t, rel) == triangles);
#endif
    size_t mesh = isosurf_add_size_sat(t.vertices * 3 * sizeof(float) * (with_normals ? 2 : 1),
                                       triangles * 3 * sizeof(uint32_t));
    if (estimate) {
        estimate->vertices = t.vertices;
        estimate->triangles = triangles;
        estimate->mesh_bytes = mesh;
        estimate->work_bytes = t.peak;
        estimate->total_bytes = isosurf_add_size_sat(mesh, t.peak);
        goto done;
    }
    if (t.limit && isosurf_add_size_sat(mesh, t.peak) > t.limit) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                          "extract: the mesh of %zu vertices and %zu triangles needs %zu bytes "
                          "(%zu with the adaptive octree), more than the memory limit of %zu "
                          "bytes",
                          t.vertices, triangles, mesh, isosurf_add_size_sat(mesh, t.peak),
                          t.limit);
        goto done;
    }
    st = isosurf_mesh_alloc(out, t.vertices, triangles, with_normals, &alloc, err);
    if (st != ISOSURF_OK)
        goto done;
    for (size_t q = 0; q < t.vertices; q++) {
        const ot_node *nd = t.vertex[q];
        for (int a = 0; a < 3; a++)
            out->positions[3 * q + (size_t)a] = (float)(c->mc.origin[a] + nd->rel[a]);
        if (!with_normals)
            continue;
        double n2 = nd->nsum[0] * nd->nsum[0] + nd->nsum[1] * nd->nsum[1] +
                    nd->nsum[2] * nd->nsum[2];
        float *nrm = out->normals + 3 * q;
        if (n2 > 0 && isfinite(n2)) {
            double inv = 1.0 / sqrt(n2);
            for (int a = 0; a < 3; a++)
                nrm[a] = (float)(nd->nsum[a] * inv);
        } else { /* no usable gradient: any unit vector, as uniform dc */
            nrm[0] = nrm[1] = 0.0f;
            nrm[2] = 1.0f;
        }
    }
    if (triangles)
        memcpy(out->indices, tris.out, triangles * 3 * sizeof *out->indices);
    if (progress(o, 1.0)) {
        isosurf_mesh_free(out);
        goto cancelled;
    }
    goto done;
cancelled:
    st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled");
done:
    isosurf__free(&alloc, tris.out);
    isosurf__free(&alloc, rel);
    isosurf__ot_free(&t);
    return st;
}
