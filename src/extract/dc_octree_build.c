/*
 * dc_octree_build.c - building the adaptive dual-contouring octree bottom-up
 * from the grid's active cells and collapsing its nodes where the merged QEF
 * fits and the topology-safety test passes (see the top of dc_octree.c).
 */
#include "dc_octree_tree.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* ---- helpers ---- */

int isosurf__ot_by_key(const void *a, const void *b)
{
    uint64_t x = ((const ot_node *)a)->key, y = ((const ot_node *)b)->key;
    return (x > y) - (x < y);
}

void *isosurf__ot_alloc(octree *t, size_t count, size_t size, isosurf_error *err, isosurf_status *st)
{
    size_t bytes;
    if (!isosurf_mul_size(count, size, &bytes)) {
        *st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                           "extract: the adaptive octree of %zu "
                           "nodes overflows the address space",
                           count);
        return NULL;
    }
    if (t->limit && (bytes > t->limit || t->work > t->limit - bytes)) {
        *st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                           "extract: the adaptive octree needs more than the memory limit of "
                           "%zu bytes",
                           t->limit);
        return NULL;
    }
    void *p = isosurf__calloc(t->alloc, count, size);
    if (!p) {
        *st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                           "extract: out of memory (adaptive "
                           "octree, %zu bytes)",
                           bytes);
        return NULL;
    }
    t->work += bytes;
    if (t->work > t->peak)
        t->peak = t->work;
    return p;
}

/* Tests 1 and 2's notion of a manifold configuration (header comment). */
int isosurf__ot_code_is_manifold(unsigned code)
{
    mc_cycles cy;
    isosurf__mc_case_cycles(code, &cy);
    if (cy.count > 1)
        return 0;
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++)
            if (mc_face_is_ambiguous(code, axis, side))
                return 0;
    return 1;
}

/* The node's vertex from its QEF (as uniform dc's dc_place, in a node of
 * 2^level cells): writes nd->rel and the point E is measured at, y (node
 * frame). */
static void node_vertex(const octree *t, ot_node *nd, int level, double y[3])
{
    const double *s = t->c->mc.spacing;
    double size = (double)((size_t)1 << level), x[3];
    isosurf__qef_solve(&nd->q, t->p->threshold, x);
    if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])))
        for (int b = 0; b < 3; b++) /* cannot happen with finite data; be safe */
            x[b] = nd->q.mass[b] / (double)nd->q.points;
    for (int b = 0; b < 3; b++) {
        double v = x[b] / s[b];
        y[b] = x[b];
        if (t->p->clamp) {
            if (!(v >= ISOSURF_EDGE_MARGIN))
                v = ISOSURF_EDGE_MARGIN;
            if (v > size - ISOSURF_EDGE_MARGIN)
                v = size - ISOSURF_EDGE_MARGIN;
            y[b] = v * s[b];
        }
        nd->rel[b] = ((double)((size_t)nd->at[b] << level) + v) * s[b];
    }
}

/* Tests 3-5 on the 27 samples of the node with first sample g and half
 * size h (in samples): every sample that is not a corner has the sign of a
 * corner of the edge, face or cube it is the centre of. */
static int signs_safe(const octree *t, const size_t g[3], size_t h)
{
    int s[27];
    for (int z = 0; z < 3; z++)
        for (int y = 0; y < 3; y++)
            for (int x = 0; x < 3; x++)
                s[x + 3 * y + 9 * z] = ot_inside_at(t, g[0] + (size_t)x * h, g[1] + (size_t)y * h,
                                                    g[2] + (size_t)z * h);
    for (int q = 0; q < 27; q++) {
        int c[3] = {q % 3, q / 3 % 3, q / 9}, free[3], nf = 0;
        for (int a = 0; a < 3; a++)
            if (c[a] == 1)
                free[nf++] = a;
        if (nf == 0)
            continue; /* a corner */
        int found = 0;
        for (int m = 0; m < (1 << nf) && !found; m++) {
            int d[3] = {c[0], c[1], c[2]};
            for (int f = 0; f < nf; f++)
                d[free[f]] = ((m >> f) & 1) ? 2 : 0;
            found = s[d[0] + 3 * d[1] + 9 * d[2]] == s[q];
        }
        if (!found)
            return 0;
    }
    return 1;
}

/* Decides whether parent P (level l + 1) of the level-l nodes ch[0..n-1]
 * collapses, merging their QEFs into it when it may. */
static int try_collapse(const octree *t, const ot_node *ch, size_t n, int l, ot_node *P)
{
    const double *s = t->c->mc.spacing;
    size_t size = (size_t)2 << l, h = (size_t)1 << l, g[3];
    for (size_t q = 0; q < n; q++)
        P->rim |= ch[q].rim;
    if (P->rim)
        return 0; /* keeps an open surface's rim where uniform dc has it */
    for (size_t q = 0; q < n; q++)
        if (!ch[q].collapsed || !t->manifold[ch[q].code])
            return 0;
    for (int a = 0; a < 3; a++) {
        g[a] = (size_t)P->at[a] * size;
        if (g[a] + size > t->n[a] - 1)
            return 0; /* reaches past the grid */
    }
    unsigned code = 0;
    for (int q = 0; q < 8; q++)
        code |= (unsigned)ot_inside_at(t, g[0] + (q & 1) * size, g[1] + ((q >> 1) & 1) * size,
                                       g[2] + (q >> 2) * size)
                << q;
    P->code = (uint8_t)code;
    if (!t->manifold[code] || !signs_safe(t, g, h))
        return 0;
    isosurf__qef_init(&P->q);
    for (size_t q = 0; q < n; q++) {
        double shift[3];
        for (int a = 0; a < 3; a++) {
            shift[a] = (double)((size_t)ch[q].at[a] * h - g[a]) * s[a];
            P->nsum[a] += ch[q].nsum[a];
        }
        isosurf__qef_merge(&P->q, &ch[q].q, shift);
    }
    double y[3];
    node_vertex(t, P, l + 1, y);
    return isosurf__qef_error(&P->q, y) < t->p->tolerance;
}

/* ---- building ---- */

/* Inside bits of every sample, and the active cells as level 0 (unsorted
 * yet), in two passes over byte masks of the planes. */
isosurf_status isosurf__ot_build_cells(octree *t, isosurf_error *err)
{
    const dual_ctx *c = t->c;
    size_t nx = t->n[0], ny = t->n[1], nz = t->n[2], plane = nx * ny, words;
    isosurf_status st = ISOSURF_OK;
    if (!isosurf_mul_size(plane, nz, &words))
        return isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "extract: the grid is too large");
    words = words / 64 + 1;
    t->inside = isosurf__ot_alloc(t, words, sizeof *t->inside, err, &st);
    uint8_t *m[2] = {NULL, NULL};
    if (!t->inside)
        return st;
    m[0] = isosurf__ot_alloc(t, plane, 1, err, &st);
    m[1] = m[0] ? isosurf__ot_alloc(t, plane, 1, err, &st) : NULL;
    if (!m[1])
        goto done;
    for (int pass = 0; pass < 2; pass++) {
        size_t n = 0;
        c->mc.kernel->mask_plane(&c->mc, 0, m[0]);
        for (size_t k = 0; k < nz; k++) {
            if (pass == 0)
                for (size_t q = 0; q < plane; q++)
                    if (m[0][q]) {
                        size_t b = q + plane * k;
                        t->inside[b >> 6] |= (uint64_t)1 << (b & 63);
                    }
            if (k + 1 == nz)
                break;
            c->mc.kernel->mask_plane(&c->mc, k + 1, m[1]);
            for (size_t j = 0; j + 1 < ny; j++)
                for (size_t i = 0; i + 1 < nx; i++) {
                    unsigned code = 0;
                    for (int q = 0; q < 8; q++)
                        code |= (unsigned)m[q >> 2][(j + ((q >> 1) & 1)) * nx + i + (q & 1)] << q;
                    if (code == 0 || code == 255)
                        continue;
                    if (pass == 1) {
                        ot_node *nd = &t->node[0][n];
                        nd->at[0] = (uint32_t)i;
                        nd->at[1] = (uint32_t)j;
                        nd->at[2] = (uint32_t)k;
                        nd->key = ot_morton(i, j, k);
                        nd->code = (uint8_t)code;
                        nd->collapsed = 1;
                        nd->rim =
                            i == 0 || j == 0 || k == 0 || i + 2 == nx || j + 2 == ny || k + 2 == nz;
                        nd->vid = OT_NO_VERTEX;
                    }
                    n++;
                }
            uint8_t *tm = m[0];
            m[0] = m[1];
            m[1] = tm;
        }
        if (pass == 0) {
            t->count[0] = n;
            if (n > UINT32_MAX) {
                st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                                  "extract: the mesh would have %zu vertices, more than the "
                                  "2^32-1 that 32-bit indices address",
                                  n);
                goto done;
            }
            t->node[0] = isosurf__ot_alloc(t, n ? n : 1, sizeof(ot_node), err, &st);
            if (!t->node[0])
                goto done;
        }
    }
    t->levels = 1;
done:
    if (m[0])
        t->work -= plane;
    if (m[1])
        t->work -= plane;
    isosurf__free(t->alloc, m[0]);
    isosurf__free(t->alloc, m[1]);
    return st;
}

/* Each active cell's QEF and vertex: independent, so in parallel. */
void isosurf__ot_cell_qefs(octree *t, int threads)
{
    ptrdiff_t n = (ptrdiff_t)t->count[0];
    ot_node *nodes = t->node[0];
    (void)threads;
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(dynamic, 256)
#endif
    for (ptrdiff_t q = 0; q < n; q++) {
        ot_node *nd = &nodes[q];
        double y[3];
        t->p->cell_qef(t->c, nd->at[0], nd->at[1], nd->at[2], nd->code, 0xfffu, &nd->q, nd->nsum);
        node_vertex(t, nd, 0, y);
    }
}

/* Builds level l + 1 from level l. Returns the number of collapsed nodes
 * in it (the build stops at a level without any). */
isosurf_status isosurf__ot_build_level(octree *t, int l, size_t *collapsed, isosurf_error *err)
{
    ot_node *cur = t->node[l];
    size_t n = t->count[l], parents = 0;
    isosurf_status st = ISOSURF_OK;
    for (size_t q = 0; q < n; q++)
        parents += q == 0 || cur[q].key >> 3 != cur[q - 1].key >> 3;
    ot_node *next = isosurf__ot_alloc(t, parents ? parents : 1, sizeof *next, err, &st);
    if (!next)
        return st;
    *collapsed = 0;
    size_t p = 0;
    for (size_t q0 = 0; q0 < n;) {
        size_t q1 = q0 + 1;
        while (q1 < n && cur[q1].key >> 3 == cur[q0].key >> 3)
            q1++;
        ot_node *P = &next[p];
        P->key = cur[q0].key >> 3;
        for (int a = 0; a < 3; a++)
            P->at[a] = cur[q0].at[a] >> 1;
        P->vid = OT_NO_VERTEX;
        P->first = q0;
        P->children = (uint8_t)(q1 - q0);
        P->collapsed = (uint8_t)try_collapse(t, cur + q0, q1 - q0, l, P);
        *collapsed += P->collapsed;
        for (size_t q = q0; q < q1; q++)
            cur[q].parent = p;
        p++;
        q0 = q1;
    }
    t->node[l + 1] = next;
    t->count[l + 1] = parents;
    t->levels = l + 2;
    return ISOSURF_OK;
}

/* Every active cell's leaf (its highest collapsed ancestor: a node collapses
 * only when its children are collapsed, so the collapsed levels of a cell
 * are 0 .. its leaf's), numbered in the order of the cells. */
void isosurf__ot_number_leaves(octree *t)
{
    for (size_t q = 0; q < t->count[0]; q++) {
        int l = 0;
        size_t at = q;
        while (l + 1 < t->levels && t->node[l + 1][t->node[l][at].parent].collapsed) {
            at = t->node[l][at].parent;
            l++;
        }
        ot_node *leaf = &t->node[l][at];
        if (leaf->vid == OT_NO_VERTEX) {
            leaf->vid = (uint32_t)t->vertices;
            t->vertex[t->vertices++] = leaf;
        }
        if (t->cell_vid)
            t->cell_vid[q] = leaf->vid;
    }
}

void isosurf__ot_free(octree *t)
{
    isosurf__free(t->alloc, t->inside);
    for (int l = 0; l <= OT_MAX_LEVEL; l++)
        isosurf__free(t->alloc, t->node[l]);
    isosurf__free(t->alloc, t->cell_vid);
    isosurf__free(t->alloc, (void *)t->vertex);
}
