/*
 * labels.c - label maps: one welded mesh of every interface between the
 * labels of an integer volume, each triangle carrying its pair of labels.
 *
 * Multi-label surface nets (Gibson 1998's surface nets on the indicator of
 * each label at once, as in Frisken 2022, "SurfaceNets for multi-label
 * segmentations with preservation of sharp boundaries"): a polygon around
 * every grid edge whose two samples differ, joining dual vertices in the four
 * cells around the edge, so two labels that touch share one polygon.
 *
 * Deviation, to keep every label's own surface manifold: a cell does not get
 * one vertex but one per group of its crossed edges. Groups come from the six
 * faces (see face_split): a face joins all its crossed sides unless two
 * diagonal corners carry a label the two others do not, where its crossings
 * form two pairs, one around each of the other corners. Both cells of a face
 * see the same four labels and so make the same decision. A split face also
 * gets one vertex per pair, put into the polygons that cross it: without it,
 * a cell whose groups join both pairs of a split face (through its other
 * faces) would make the two pairs' polygons share one edge, four triangles of
 * the diagonal label on it.
 *
 * The grid is padded with one layer of background all round (outside counts
 * as background), so surfaces touching the border close there. Cells are
 * processed layer by layer in z (two layers of cell records kept), and the
 * polygons of the edges whose cells are done are emitted after each layer;
 * a slab of layers (isosurf__labels_slab) does this on its own, and
 * labels_run.c merges the slabs in order, so the vertices and triangles come
 * in one fixed order for any thread count.
 */
#include "labels.h"
#include "tri_quality.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NO_VERTEX UINT32_MAX

/* Corner c of a cell is at offset (c & 1, c >> 1 & 1, c >> 2). Edge numbers:
 * 4 * axis + u + 2 v, (u, v) the offsets along the two other axes in
 * increasing order. */
static const uint8_t EDGE_CORNERS[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                            {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
/* Face 2 * axis + side: its corners in cyclic order, and side t (between
 * corners t and t + 1) as a cell edge. */
static const uint8_t FACE_CORNERS[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
static const uint8_t FACE_SIDES[6][4] = {{4, 10, 6, 8}, {5, 11, 7, 9}, {0, 9, 2, 8},
                                         {1, 11, 3, 10}, {0, 5, 1, 4}, {2, 7, 3, 6}};

/* Whether the diagonal of label a stays connected rather than that of b on a
 * face whose diagonals carry a and b: a foreground label beats the
 * background, else the smaller label wins. */
static int diagonal_wins(int32_t a, int32_t b, int32_t background)
{
    if (a == background)
        return 0;
    if (b == background)
        return 1;
    return a < b;
}

/* How a face with labels l[0..3] (cyclic) groups its crossed sides: 0 all in
 * one group; 1 corners 0 and 2 connected: sides {0, 1} (around corner 1) and
 * {2, 3} (around corner 3); 2 corners 1 and 3 connected: sides {3, 0} and
 * {1, 2}. Depends only on which diagonal holds which labels, so both cells of
 * a face (which see its corners in other orders) decide alike. */
static int face_split(const int32_t l[4], int32_t background)
{
    int d02 = l[0] == l[2] && l[1] != l[0] && l[3] != l[0];
    int d13 = l[1] == l[3] && l[0] != l[1] && l[2] != l[1];
    if (d02 && d13)
        return diagonal_wins(l[0], l[1], background) ? 1 : 2;
    return d02 ? 1 : d13 ? 2 : 0;
}

/* The pair (0 or 1) side t belongs to on a face split as `split` (1 or 2). */
static int split_group(int split, int t)
{
    return split == 1 ? t >> 1 : (t == 1 || t == 2);
}

static int vec_reserve(label_vec *v, const isosurf_allocator *a, size_t extra)
{
    if (v->count + extra <= v->capacity)
        return 1;
    size_t cap = v->capacity ? v->capacity : 1024, bytes;
    while (cap < v->count + extra) {
        if (cap > SIZE_MAX / 2)
            return 0;
        cap *= 2;
    }
    if (!isosurf_mul_size(cap, v->item, &bytes))
        return 0;
    void *p = isosurf__alloc(a, bytes);
    if (!p)
        return 0;
    if (v->count)
        memcpy(p, v->data, v->count * v->item);
    isosurf__free(a, v->data);
    v->data = p;
    v->capacity = cap;
    return 1;
}

static inline int32_t lab_at(const label_ctx *c, size_t i, size_t j, size_t k)
{
    return c->labels[i + c->padded[0] * (j + c->padded[1] * k)];
}

static inline cell_rec *rec_at(const label_ctx *c, size_t i, size_t j, size_t k)
{
    size_t cx = c->padded[0] - 1, cy = c->padded[1] - 1;
    return &c->ring[(k & 1) * cx * cy + i + cx * j];
}

/* Appends a vertex at padded grid coordinates g (world: origin + (g - 1) s). */
static uint32_t add_vertex(label_ctx *c, const double g[3], uint8_t kind)
{
    if (c->vertices >= UINT32_MAX) {
        c->too_large = 1;
        return 0;
    }
    float *p = (float *)c->pos.data + 3 * c->pos.count;
    for (int a = 0; a < 3; a++)
        p[a] = (float)(c->origin[a] + (g[a] - 1.0) * c->spacing[a]);
    c->pos.count++;
    ((uint8_t *)c->kind.data)[c->kind.count++] = kind;
    return (uint32_t)c->vertices++;
}

static int uf_find(uint8_t *parent, int e)
{
    while (parent[e] != e)
        e = parent[e] = parent[parent[e]];
    return e;
}

static void uf_join(uint8_t *parent, int a, int b)
{
    a = uf_find(parent, a);
    b = uf_find(parent, b);
    if (a < b)
        parent[b] = (uint8_t)a;
    else if (b < a)
        parent[a] = (uint8_t)b;
}

/* Groups the crossed edges of cell (i, j, k) (padded cell coordinates: its
 * corners are the padded samples i..i+1, ...), adds its vertices and those
 * of its split lower faces, and fills its record. Returns 0 on no memory. */
static int build_cell(label_ctx *c, size_t i, size_t j, size_t k)
{
    cell_rec *r = rec_at(c, i, j, k);
    int32_t l[8];
    for (int q = 0; q < 8; q++)
        l[q] = lab_at(c, i + (q & 1), j + (q >> 1 & 1), k + (q >> 2));
    r->vbase = NO_VERTEX;
    r->comp = 0;
    for (int a = 0; a < 3; a++) {
        r->split[a] = 0;
        r->fbase[a] = NO_VERTEX;
    }
    int uniform = 1;
    for (int q = 1; q < 8; q++)
        uniform &= l[q] == l[0];
    if (uniform)
        return 1;
    if (!vec_reserve(&c->pos, c->alloc, 18) || !vec_reserve(&c->kind, c->alloc, 18))
        return 0;

    unsigned crossed = 0;
    for (int e = 0; e < 12; e++)
        crossed |= (unsigned)(l[EDGE_CORNERS[e][0]] != l[EDGE_CORNERS[e][1]]) << e;
    uint8_t parent[12];
    for (int e = 0; e < 12; e++)
        parent[e] = (uint8_t)e;
    int split[6];
    for (int f = 0; f < 6; f++) {
        int32_t fl[4];
        for (int t = 0; t < 4; t++)
            fl[t] = l[FACE_CORNERS[f][t]];
        split[f] = face_split(fl, c->background);
        const uint8_t *s = FACE_SIDES[f];
        if (split[f] == 1) {
            uf_join(parent, s[0], s[1]);
            uf_join(parent, s[2], s[3]);
        } else if (split[f] == 2) {
            uf_join(parent, s[3], s[0]);
            uf_join(parent, s[1], s[2]);
        } else {
            int first = -1;
            for (int t = 0; t < 4; t++) {
                if (!((crossed >> s[t]) & 1))
                    continue;
                if (first < 0)
                    first = s[t];
                else
                    uf_join(parent, first, s[t]);
            }
        }
    }
    /* vertices numbered by their lowest edge */
    int comp_of_root[12], count = 0;
    double sum[12][3];
    int members[12];
    for (int e = 0; e < 12; e++)
        comp_of_root[e] = -1;
    for (int e = 0; e < 12; e++) {
        if (!((crossed >> e) & 1))
            continue;
        int root = uf_find(parent, e);
        if (comp_of_root[root] < 0) {
            comp_of_root[root] = count;
            sum[count][0] = sum[count][1] = sum[count][2] = 0;
            members[count] = 0;
            count++;
        }
        int v = comp_of_root[root];
        r->comp |= (uint64_t)v << (4 * e);
        const uint8_t *q = EDGE_CORNERS[e];
        for (int a = 0; a < 3; a++)
            sum[v][a] += 0.5 * (((q[0] >> a) & 1) + ((q[1] >> a) & 1));
        members[v]++;
    }
    const double base[3] = {(double)i, (double)j, (double)k};
    for (int v = 0; v < count; v++) {
        double g[3];
        for (int a = 0; a < 3; a++)
            g[a] = base[a] + sum[v][a] / members[v];
        uint32_t id = add_vertex(c, g, VERTEX_CELL);
        if (v == 0)
            r->vbase = id;
    }
    /* the lower faces' pair vertices, at the mean of their two sides' midpoints */
    for (int a = 0; a < 3; a++) {
        int f = 2 * a;
        if (!split[f])
            continue;
        r->split[a] = (uint8_t)split[f];
        for (int g = 0; g < 2; g++) {
            double p[3] = {0, 0, 0};
            for (int t = 0; t < 4; t++) {
                if (split_group(split[f], t) != g)
                    continue;
                const uint8_t *q = EDGE_CORNERS[FACE_SIDES[f][t]];
                for (int x = 0; x < 3; x++)
                    p[x] += 0.25 * (((q[0] >> x) & 1) + ((q[1] >> x) & 1));
            }
            for (int x = 0; x < 3; x++)
                p[x] += base[x];
            uint32_t id = add_vertex(c, p, (uint8_t)(VERTEX_FACE + a));
            if (g == 0)
                r->fbase[a] = id;
        }
    }
    return 1;
}

/* The local edge number, in a cell, of the edge along axis a at offsets ob,
 * oc along the axes b = a + 1, c = a + 2 (mod 3). */
static int local_edge(int a, int ob, int oc)
{
    switch (a) {
    case 0: return ob + 2 * oc;     /* (y, z) */
    case 1: return 4 + oc + 2 * ob; /* (x, z) with b = z, c = x */
    default: return 8 + ob + 2 * oc; /* (x, y) */
    }
}

/* The vertex of the lower face of `owner` normal to axis `axis` that
 * belongs to local edge `e`'s pair, or NO_VERTEX if the face is not split. */
static uint32_t face_vertex(const cell_rec *owner, int axis, int e)
{
    int split = owner->split[axis];
    if (!split)
        return NO_VERTEX;
    for (int t = 0; t < 4; t++)
        if (FACE_SIDES[2 * axis][t] == e)
            return owner->fbase[axis] + (uint32_t)split_group(split, t);
    return NO_VERTEX; /* not reached: the edge lies on the face */
}

static void add_tri(label_ctx *c, uint32_t a, uint32_t b, uint32_t d, int32_t front,
                    int32_t back)
{
    uint32_t *t = (uint32_t *)c->tri.data + 3 * c->tri.count++;
    t[0] = a;
    t[1] = b;
    t[2] = d;
    int32_t *l = (int32_t *)c->triangle_labels.data + 2 * c->triangle_labels.count++;
    l[0] = front;
    l[1] = back;
}

/* The polygon of the grid edge along axis a from padded sample g to g + e_a
 * (labels la at g, lb at the other end, different). */
static int emit_polygon(label_ctx *c, int a, const size_t g[3], int32_t la, int32_t lb)
{
    int b = (a + 1) % 3, cc = (a + 2) % 3;
    /* the four cells around the edge, counter-clockwise seen from +a */
    static const int OFF[4][2] = {{-1, -1}, {0, -1}, {0, 0}, {-1, 0}};
    const cell_rec *cell[4];
    int edge[4];
    for (int n = 0; n < 4; n++) {
        size_t at[3] = {g[0], g[1], g[2]};
        at[b] = (size_t)((ptrdiff_t)at[b] + OFF[n][0]);
        at[cc] = (size_t)((ptrdiff_t)at[cc] + OFF[n][1]);
        cell[n] = rec_at(c, at[0], at[1], at[2]);
        edge[n] = local_edge(a, -OFF[n][0], -OFF[n][1]);
    }
    /* faces between consecutive cells: n -> n + 1 crosses the lower b face of
     * cell 1, the lower c face of cell 2, the lower b face of cell 2, the
     * lower c face of cell 3 */
    static const int OWNER[4] = {1, 2, 2, 3};
    const int across[4] = {b, cc, b, cc};
    uint32_t ring[8];
    int n_ring = 0, with_faces = 0;
    for (int n = 0; n < 4; n++) {
        ring[n_ring++] = cell[n]->vbase + (uint32_t)((cell[n]->comp >> (4 * edge[n])) & 15);
        int o = OWNER[n];
        uint32_t f = face_vertex(cell[o], across[n], edge[o]);
        if (f != NO_VERTEX) {
            ring[n_ring++] = f;
            with_faces = 1;
        }
    }
    int32_t back, front;
    if (lb == c->background || (la != c->background && la < lb)) {
        back = la;
        front = lb;
    } else {
        back = lb;
        front = la;
    }
    int forward = back == la; /* the normal points from back to front: +a if back is at g */
    if (!forward)
        for (int n = 0; n < n_ring / 2; n++) {
            uint32_t t = ring[n];
            ring[n] = ring[n_ring - 1 - n];
            ring[n_ring - 1 - n] = t;
        }
    if (!vec_reserve(&c->tri, c->alloc, 8) || !vec_reserve(&c->triangle_labels, c->alloc, 8) ||
        !vec_reserve(&c->pos, c->alloc, 1) || !vec_reserve(&c->kind, c->alloc, 1))
        return 0;
    if (!with_faces) {
        const float *p = (const float *)c->pos.data;
        const float *q0 = p + 3 * (size_t)ring[0], *q1 = p + 3 * (size_t)ring[1],
                    *q2 = p + 3 * (size_t)ring[2], *q3 = p + 3 * (size_t)ring[3];
        double d02 = fmin(tri_quality(q0, q1, q2), tri_quality(q0, q2, q3));
        double d13 = fmin(tri_quality(q0, q1, q3), tri_quality(q1, q2, q3));
        if (d02 >= d13) {
            add_tri(c, ring[0], ring[1], ring[2], front, back);
            add_tri(c, ring[0], ring[2], ring[3], front, back);
        } else {
            add_tri(c, ring[0], ring[1], ring[3], front, back);
            add_tri(c, ring[1], ring[2], ring[3], front, back);
        }
        return 1;
    }
    /* a fan around the edge's midpoint */
    double m[3] = {(double)g[0], (double)g[1], (double)g[2]};
    m[a] += 0.5;
    uint32_t centre = add_vertex(c, m, (uint8_t)(VERTEX_EDGE + a));
    for (int n = 0; n < n_ring; n++)
        add_tri(c, centre, ring[n], ring[(n + 1) % n_ring], front, back);
    return 1;
}

/* Emits the polygons of the crossed edges whose cells are all built once cell
 * layer k is: the x and y edges of sample layer k, the z edges from layer k
 * to k + 1. */
/* Runs of BLOCK edges or cells are tested at once (the loops vectorise):
 * most of a label map is uniform. */
#define BLOCK 16

static int emit_layer(label_ctx *c, size_t k)
{
    size_t px = c->padded[0], py = c->padded[1];
    for (int a = 0; a < 3; a++) {
        if (a < 2 && k == 0)
            continue; /* sample layer 0 is padding */
        /* along a from the padding (its far end may be a sample), across it
         * only over samples (an edge in the padding is never crossed) */
        size_t i0 = a == 0 ? 0 : 1, j0 = a == 1 ? 0 : 1;
        size_t step = a == 0 ? 1 : a == 1 ? px : px * py;
        for (size_t j = j0; j + 1 < py; j++) {
            const int32_t *p = c->labels + px * (j + py * k);
            for (size_t i = i0; i + 1 < px;) {
                size_t end = i + 1;
                if (i + BLOCK < px) {
                    uint32_t d = 0;
                    for (int b = 0; b < BLOCK; b++)
                        d |= (uint32_t)(p[i + b] ^ p[i + b + step]);
                    if (!d) {
                        i += BLOCK;
                        continue;
                    }
                    end = i + BLOCK;
                }
                for (; i < end; i++) {
                    int32_t la = p[i], lb = p[i + step];
                    if (la == lb)
                        continue;
                    size_t g[3] = {i, j, k};
                    if (!emit_polygon(c, a, g, la, lb))
                        return 0;
                }
            }
        }
    }
    return 1;
}

/* Whether the cell whose lowest corner is q holds one label. */
static inline uint32_t cell_differs(const int32_t *q, size_t px, size_t pxy)
{
    int32_t l0 = q[0];
    return (uint32_t)((q[1] ^ l0) | (q[px] ^ l0) | (q[px + 1] ^ l0) | (q[pxy] ^ l0) |
                      (q[pxy + 1] ^ l0) | (q[pxy + px] ^ l0) | (q[pxy + px + 1] ^ l0));
}

/* Builds the cells of layer k; 0 on no memory. A uniform cell gets no
 * record: no polygon reads one (the four cells around a crossed edge hold
 * both its labels). */
static int build_layer(label_ctx *c, size_t k)
{
    size_t px = c->padded[0], py = c->padded[1], pxy = px * py;
    for (size_t j = 0; j + 1 < py; j++) {
        const int32_t *p = c->labels + px * (j + py * k);
        for (size_t i = 0; i + 1 < px;) {
            size_t end = i + 1;
            if (i + BLOCK < px) {
                uint32_t d = 0;
                for (int b = 0; b < BLOCK; b++)
                    d |= cell_differs(p + i + b, px, pxy);
                if (!d) {
                    i += BLOCK;
                    continue;
                }
                end = i + BLOCK;
            }
            for (; i < end; i++)
                if (cell_differs(p + i, px, pxy) && !build_cell(c, i, j, k))
                    return 0;
        }
    }
    return 1;
}

int isosurf__labels_slab(label_ctx *c, size_t k0, size_t k1)
{
    if (k0 > 0) {
        if (!build_layer(c, k0 - 1)) {
            c->failed_layer = k0 - 1;
            return 0;
        }
        c->ghosts = c->vertices;
    }
    for (size_t k = k0; k < k1; k++) {
        c->last_layer_start = c->vertices;
        if (!build_layer(c, k) || !emit_layer(c, k)) {
            c->failed_layer = k;
            return 0;
        }
        if (c->too_large)
            return 0;
    }
    return !c->too_large;
}
