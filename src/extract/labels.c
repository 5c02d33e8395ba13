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
 * the order of vertices and triangles is fixed, so the output does not depend
 * on any thread count.
 */
#include "common.h"
#include "tri_quality.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NO_VERTEX UINT32_MAX

/* Where a vertex may go when relaxed: anywhere in its cell; on its face
 * (normal to axis a); on its grid edge (along axis a). */
enum { VERTEX_CELL = 0, VERTEX_FACE = 1, VERTEX_EDGE = 4 };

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

typedef struct cell_rec {
    uint32_t vbase;    /* first vertex of the cell; NO_VERTEX when none */
    uint32_t fbase[3]; /* first of the two vertices of the lower face normal to each
                          axis, when split */
    uint64_t comp;     /* vertex of crossed edge e (relative to vbase) at bits 4e */
    uint8_t split[3];  /* face_split of the lower faces */
} cell_rec;

/* A growable array from the call's allocator. */
typedef struct vec {
    void *data;
    size_t count, capacity, item;
} vec;

static int vec_reserve(vec *v, const isosurf_allocator *a, size_t extra)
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

typedef struct label_ctx {
    const isosurf_allocator *alloc;
    int32_t *labels;  /* padded labels, (nx + 2) (ny + 2) (nz + 2) */
    size_t padded[3]; /* padded dims */
    int32_t background;
    double origin[3], spacing[3];
    cell_rec *ring;   /* two layers of (p0 - 1) (p1 - 1) cells */
    vec pos;          /* float x 3 */
    vec tri;          /* uint32 x 3 */
    vec triangle_labels; /* int32 x 2: the labels in front of and behind each triangle */
    vec kind;         /* uint8 per vertex: VERTEX_CELL, VERTEX_FACE + a, VERTEX_EDGE + a */
    size_t vertices;
    int too_large;
} label_ctx;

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
static int emit_layer(label_ctx *c, size_t k)
{
    for (int a = 0; a < 3; a++) {
        if (a < 2 && k == 0)
            continue; /* sample layer 0 is padding */
        /* along a from the padding (its far end may be a sample), across it
         * only over samples (an edge in the padding is never crossed) */
        size_t i0 = a == 0 ? 0 : 1, j0 = a == 1 ? 0 : 1;
        for (size_t j = j0; j + 1 < c->padded[1]; j++)
            for (size_t i = i0; i + 1 < c->padded[0]; i++) {
                size_t g[3] = {i, j, k}, h[3] = {i, j, k};
                h[a]++;
                int32_t la = lab_at(c, i, j, k), lb = lab_at(c, h[0], h[1], h[2]);
                if (la != lb && !emit_polygon(c, a, g, la, lb))
                    return 0;
            }
    }
    return 1;
}

/*
 * Constrained relaxation (Gibson 1998, as sn's): each iteration moves every
 * vertex to the mean of its neighbours along triangle edges (an edge of k
 * triangles counted k times), all from the previous iteration's positions,
 * then clamps it back: a cell vertex into its cell shrunk by
 * ISOSURF_EDGE_MARGIN on each side, a face vertex onto its face (inside the
 * face, shrunk alike), an edge midpoint onto its grid edge. Triangles stay
 * those of the unrelaxed mesh. Works in padded grid coordinates, in double,
 * serially: the same bytes every time.
 */
static int relax(label_ctx *c, unsigned iterations)
{
    size_t nv = c->vertices;
    if (iterations == 0 || nv == 0)
        return 1;
    double *g = isosurf__alloc(c->alloc, nv * 3 * sizeof(double));
    double *sum = isosurf__alloc(c->alloc, nv * 3 * sizeof(double));
    double *lo = isosurf__alloc(c->alloc, nv * 3 * sizeof(double));
    uint32_t *count = isosurf__alloc(c->alloc, nv * sizeof(uint32_t));
    if (!g || !sum || !lo || !count) {
        isosurf__free(c->alloc, g);
        isosurf__free(c->alloc, sum);
        isosurf__free(c->alloc, lo);
        isosurf__free(c->alloc, count);
        return 0;
    }
    float *pos = c->pos.data;
    const uint8_t *kind = c->kind.data;
    const uint32_t *tri = c->tri.data;
    /* the cell (face, edge) of each vertex: its lowest corner; NAN along an
     * axis the vertex may not leave */
    for (size_t v = 0; v < nv; v++)
        for (int a = 0; a < 3; a++) {
            g[3 * v + a] = ((double)pos[3 * v + a] - c->origin[a]) / c->spacing[a] + 1.0;
            int fixed = kind[v] >= VERTEX_EDGE ? a != kind[v] - VERTEX_EDGE
                                               : kind[v] >= VERTEX_FACE && a == kind[v] - 1;
            lo[3 * v + a] = fixed ? NAN : floor(g[3 * v + a]);
            if (fixed)
                g[3 * v + a] = round(g[3 * v + a]);
        }
    const double m = ISOSURF_EDGE_MARGIN;
    for (unsigned it = 0; it < iterations; it++) {
        memset(sum, 0, nv * 3 * sizeof(double));
        memset(count, 0, nv * sizeof(uint32_t));
        for (size_t t = 0; t < c->tri.count; t++)
            for (int e = 0; e < 3; e++) {
                uint32_t a = tri[3 * t + e], b = tri[3 * t + (e + 1) % 3];
                for (int x = 0; x < 3; x++) {
                    sum[3 * (size_t)a + x] += g[3 * (size_t)b + x];
                    sum[3 * (size_t)b + x] += g[3 * (size_t)a + x];
                }
                count[a]++;
                count[b]++;
            }
        for (size_t v = 0; v < nv; v++) {
            if (!count[v])
                continue;
            for (int a = 0; a < 3; a++) {
                double l = lo[3 * v + a];
                if (isnan(l))
                    continue;
                double x = sum[3 * v + a] / count[v];
                sum[3 * v + a] = x < l + m ? l + m : x > l + 1 - m ? l + 1 - m : x;
            }
        }
        for (size_t v = 0; v < nv; v++)
            for (int a = 0; a < 3; a++)
                if (count[v] && !isnan(lo[3 * v + a]))
                    g[3 * v + a] = sum[3 * v + a];
    }
    for (size_t v = 0; v < nv; v++)
        for (int a = 0; a < 3; a++)
            pos[3 * v + a] = (float)(c->origin[a] + (g[3 * v + a] - 1.0) * c->spacing[a]);
    isosurf__free(c->alloc, g);
    isosurf__free(c->alloc, sum);
    isosurf__free(c->alloc, lo);
    isosurf__free(c->alloc, count);
    return 1;
}

static int cmp_i32(const void *x, const void *y)
{
    int32_t a = *(const int32_t *)x, b = *(const int32_t *)y;
    return (a > b) - (a < b);
}

/* Reads sample (i, j, k) as a label; 0 and sets *over for a u32 above
 * INT32_MAX. */
static int32_t read_label(const isosurf_volume *v, size_t i, size_t j, size_t k, int *over)
{
    const char *p = (const char *)v->data + (ptrdiff_t)i * v->strides[0] +
                    (ptrdiff_t)j * v->strides[1] + (ptrdiff_t)k * v->strides[2];
    switch (v->dtype) {
    case ISOSURF_U8: return *(const uint8_t *)p;
    case ISOSURF_I8: return *(const int8_t *)p;
    case ISOSURF_U16: { uint16_t x; memcpy(&x, p, 2); return x; }
    case ISOSURF_I16: { int16_t x; memcpy(&x, p, 2); return x; }
    case ISOSURF_U32: {
        uint32_t x;
        memcpy(&x, p, 4);
        if (x > (uint32_t)INT32_MAX) {
            *over = 1;
            return 0;
        }
        return (int32_t)x;
    }
    default: { int32_t x; memcpy(&x, p, 4); return x; }
    }
}

/* Copies the labels into the padded grid, mapping labels outside the wanted
 * list to the background. */
static isosurf_status fill_padded(label_ctx *c, const isosurf_volume *v,
                                  const isosurf_label_options *o, isosurf_error *err)
{
    int32_t *wanted = NULL;
    size_t n_wanted = 0;
    if (o->labels) {
        wanted = isosurf__alloc(c->alloc, (o->label_count ? o->label_count : 1) * sizeof *wanted);
        ISOSURF_RETURN_IF(!wanted, err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
        memcpy(wanted, o->labels, o->label_count * sizeof *wanted);
        n_wanted = o->label_count;
        qsort(wanted, n_wanted, sizeof *wanted, cmp_i32);
    }
    size_t n = c->padded[0] * c->padded[1] * c->padded[2];
    for (size_t x = 0; x < n; x++)
        c->labels[x] = c->background;
    int32_t last = c->background, last_mapped = c->background;
    for (size_t k = 0; k < v->dims[2]; k++)
        for (size_t j = 0; j < v->dims[1]; j++)
            for (size_t i = 0; i < v->dims[0]; i++) {
                int over = 0;
                int32_t l = read_label(v, i, j, k, &over);
                if (over) {
                    isosurf__free(c->alloc, wanted);
                    uint32_t raw;
                    memcpy(&raw,
                           (const char *)v->data + (ptrdiff_t)i * v->strides[0] +
                               (ptrdiff_t)j * v->strides[1] + (ptrdiff_t)k * v->strides[2],
                           4);
                    return isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT,
                                        "labels: sample (%zu, %zu, %zu) has label %u, above "
                                        "the largest supported label 2147483647",
                                        i, j, k, raw);
                }
                if (wanted && l != c->background) {
                    if (l != last) { /* labels come in runs: look each run up once */
                        last = l;
                        last_mapped = bsearch(&l, wanted, n_wanted, sizeof *wanted, cmp_i32)
                                          ? l
                                          : c->background;
                    }
                    l = last_mapped;
                }
                c->labels[(i + 1) + c->padded[0] * ((j + 1) + c->padded[1] * (k + 1))] = l;
            }
    isosurf__free(c->alloc, wanted);
    return ISOSURF_OK;
}

/* The labels that have a surface: every label of a triangle but the
 * background, ascending, each once. */
static isosurf_status list_labels(label_ctx *c, isosurf_label_mesh *out, isosurf_error *err)
{
    size_t n = 2 * c->triangle_labels.count;
    const int32_t *tl = c->triangle_labels.data;
    int32_t *all = isosurf__alloc(c->alloc, (n ? n : 1) * sizeof *all);
    ISOSURF_RETURN_IF(!all, err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
    size_t m = 0;
    for (size_t x = 0; x < n; x++)
        if (tl[x] != c->background && (m == 0 || all[m - 1] != tl[x]))
            all[m++] = tl[x];
    qsort(all, m, sizeof *all, cmp_i32);
    size_t u = 0;
    for (size_t x = 0; x < m; x++)
        if (u == 0 || all[u - 1] != all[x])
            all[u++] = all[x];
    out->labels = all;
    out->label_count = u;
    return ISOSURF_OK;
}

isosurf_status isosurf_extract_labels(const isosurf_volume *volume,
                                      const isosurf_label_options *options,
                                      isosurf_label_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(volume != NULL && out != NULL, err);
    memset(out, 0, sizeof *out);
    isosurf_status st = isosurf_volume_validate(volume, err);
    if (st != ISOSURF_OK)
        return st;
    isosurf_label_options o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    ISOSURF_RETURN_IF(o.labels == NULL && o.label_count != 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "labels: label_count is %zu but labels is NULL", o.label_count);
    ISOSURF_RETURN_IF(volume->dtype == ISOSURF_F32 || volume->dtype == ISOSURF_F64, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "labels: a label map needs integer samples (u8, i8, u16, i16, u32, "
                      "i32), not %s",
                      isosurf_dtype_name(volume->dtype));
    isosurf_volume v = *volume;
    size_t size = isosurf_dtype_size(v.dtype);
    if (!v.strides[0] && !v.strides[1] && !v.strides[2]) {
        v.strides[0] = (ptrdiff_t)size;
        v.strides[1] = (ptrdiff_t)(size * v.dims[0]);
        v.strides[2] = (ptrdiff_t)(size * v.dims[0] * v.dims[1]);
    }

    isosurf_allocator alloc = isosurf__allocator_resolve(o.allocator);
    label_ctx c;
    memset(&c, 0, sizeof c);
    c.alloc = &alloc;
    c.background = o.background;
    for (int a = 0; a < 3; a++) {
        c.padded[a] = v.dims[a] + 2;
        c.origin[a] = v.origin[a];
        c.spacing[a] = v.spacing[a] != 0 ? v.spacing[a] : 1.0;
    }
    c.pos.item = 3 * sizeof(float);
    c.tri.item = 3 * sizeof(uint32_t);
    c.triangle_labels.item = 2 * sizeof(int32_t);
    c.kind.item = 1;
    size_t n_pad, n_ring;
    ISOSURF_RETURN_IF(!isosurf_mul_size(c.padded[0], c.padded[1], &n_pad) ||
                          !isosurf_mul_size(n_pad, c.padded[2], &n_pad) ||
                          !isosurf_mul_size(n_pad, sizeof(int32_t), &n_pad) ||
                          !isosurf_mul_size((c.padded[0] - 1) * (c.padded[1] - 1), 2 * sizeof(cell_rec),
                                            &n_ring),
                      err, ISOSURF_ERR_TOO_LARGE, "labels: %zu x %zu x %zu samples overflow",
                      v.dims[0], v.dims[1], v.dims[2]);
    c.labels = isosurf__alloc(&alloc, n_pad);
    c.ring = isosurf__alloc(&alloc, n_ring);
    if (!c.labels || !c.ring) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "labels: cannot allocate the padded labels of %zu x %zu x %zu samples",
                          v.dims[0], v.dims[1], v.dims[2]);
        goto done;
    }
    st = fill_padded(&c, &v, &o, err);
    if (st != ISOSURF_OK)
        goto done;

    for (size_t k = 0; k + 1 < c.padded[2]; k++) {
        int ok = 1;
        for (size_t j = 0; ok && j + 1 < c.padded[1]; j++)
            for (size_t i = 0; ok && i + 1 < c.padded[0]; i++)
                ok = build_cell(&c, i, j, k);
        if (ok)
            ok = emit_layer(&c, k);
        if (c.too_large) {
            st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                              "labels: more than 2^32 - 1 vertices");
            goto done;
        }
        if (!ok) {
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory at layer %zu",
                              k);
            goto done;
        }
    }

    if (!relax(&c, o.relax_iterations)) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory for relaxation");
        goto done;
    }
    st = list_labels(&c, out, err);
    if (st != ISOSURF_OK)
        goto done;
    st = isosurf_mesh_alloc(&out->mesh, c.vertices, c.tri.count, 0, &alloc, err);
    if (st != ISOSURF_OK)
        goto done;
    out->triangle_labels = isosurf__alloc(&alloc, (c.triangle_labels.count ? c.triangle_labels.count : 1) * c.triangle_labels.item);
    if (!out->triangle_labels) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
        goto done;
    }
    if (c.vertices)
        memcpy(out->mesh.positions, c.pos.data, c.vertices * c.pos.item);
    if (c.tri.count) {
        memcpy(out->mesh.indices, c.tri.data, c.tri.count * c.tri.item);
        memcpy(out->triangle_labels, c.triangle_labels.data, c.triangle_labels.count * c.triangle_labels.item);
    }
done:
    if (st != ISOSURF_OK) { /* the mesh's allocator may be unset yet: free with the call's */
        isosurf__free(&alloc, out->triangle_labels);
        isosurf__free(&alloc, out->labels);
        isosurf_mesh_free(&out->mesh);
        memset(out, 0, sizeof *out);
    }
    isosurf__free(&alloc, c.labels);
    isosurf__free(&alloc, c.ring);
    isosurf__free(&alloc, c.pos.data);
    isosurf__free(&alloc, c.tri.data);
    isosurf__free(&alloc, c.triangle_labels.data);
    isosurf__free(&alloc, c.kind.data);
    return st;
}

void isosurf_label_mesh_free(isosurf_label_mesh *mesh)
{
    if (!mesh)
        return;
    isosurf_allocator a = isosurf__allocator_resolve(&mesh->mesh.allocator);
    isosurf__free(&a, mesh->triangle_labels);
    isosurf__free(&a, mesh->labels);
    isosurf_mesh_free(&mesh->mesh);
    memset(mesh, 0, sizeof *mesh);
}
