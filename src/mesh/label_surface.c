/*
 * label_surface.c - the surfaces of labels out of a mesh whose triangles
 * carry label pairs (isosurf_extract_labels, or a PLY read back).
 *
 * The triangles are put in one bucket per asked-for label in a single pass
 * (a triangle between labels A and B is in both buckets), so all L surfaces
 * cost O(T log T) together instead of L passes over the whole mesh: with a
 * thousand labels the per-label passes took minutes.
 *
 * Where a label touches itself at a single vertex (two fans of its
 * triangles meeting only there: a vertex of the extraction's cell shared by
 * two pieces of the label that its neighbours' labels keep apart), the
 * label's surface gets one copy of that vertex per fan, at the same place:
 * every surface is a manifold, its Euler characteristic and components those
 * of the label's own pieces. The copies come after the other vertices, in
 * the order of the vertices they copy.
 */
#include "common.h"
#include "index_check.h"
#include "sort.h"
#include "union_find.h"

#include <stdlib.h>
#include <string.h>

/* A label and where it is in the caller's list. */
typedef struct label_slot {
    int32_t label;
    uint32_t index;
} label_slot;

static int cmp_slot(const void *a, const void *b)
{
    const label_slot *x = a, *y = b;
    return (x->label > y->label) - (x->label < y->label);
}

/* The caller's index of `label`, or -1 when it was not asked for. */
static long find_slot(const label_slot *slots, size_t n, int32_t label)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (slots[mid].label < label)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && slots[lo].label == label ? (long)slots[lo].index : -1;
}

/* Whether corners x and y (at the same vertex) lie on a common edge: their
 * triangles share a second vertex. */
static int share_edge(const uint32_t *idx, uint32_t x, uint32_t y)
{
    uint32_t tx = x / 3, cx = x % 3, ty = y / 3, cy = y % 3;
    uint32_t a0 = idx[3 * tx + (cx + 1) % 3], a1 = idx[3 * tx + (cx + 2) % 3];
    uint32_t b0 = idx[3 * ty + (cy + 1) % 3], b1 = idx[3 * ty + (cy + 2) % 3];
    return a0 == b0 || a0 == b1 || a1 == b0 || a1 == b1;
}

/* Gives each fan of a pinched vertex but its first (the one with the lowest
 * triangle) a copy of the vertex (see the top). */
static isosurf_status split_pinches(isosurf_mesh *s, const isosurf_allocator *a,
                                    isosurf_error *err)
{
    size_t nv = s->vertex_count, nc = 3 * s->triangle_count;
    if (nc == 0)
        return ISOSURF_OK;
    uint32_t *start = isosurf__calloc(a, nv + 1, sizeof *start);
    uint32_t *corner = isosurf__alloc(a, nc * sizeof *corner);
    uint32_t *parent = isosurf__alloc(a, nc * sizeof *parent);
    uint32_t *to = isosurf__alloc(a, nc * sizeof *to);
    isosurf_status st = ISOSURF_OK;
    if (!start || !corner || !parent || !to) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "label surfaces: out of memory");
        goto done;
    }
    const uint32_t *idx = s->indices;
    for (size_t x = 0; x < nc; x++)
        start[idx[x] + 1]++;
    for (size_t v = 0; v < nv; v++)
        start[v + 1] += start[v];
    for (size_t x = 0; x < nc; x++) /* each vertex's corners by triangle */
        corner[start[idx[x]]++] = (uint32_t)x;
    memmove(start + 1, start, nv * sizeof *start);
    start[0] = 0;
    size_t extra = 0;
    for (size_t v = 0; v < nv; v++) {
        uint32_t lo = start[v], hi = start[v + 1];
        for (uint32_t e = lo; e < hi; e++) {
            parent[e] = e;
            for (uint32_t f = lo; f < e; f++)
                if (share_edge(idx, corner[e], corner[f]))
                    isosurf_uf_union(parent, e, f);
        }
        for (uint32_t e = lo; e < hi; e++) {
            uint32_t r = isosurf_uf_find(parent, e);
            if (r == e && e != lo) /* a further fan: roots are their fans' lowest entries */
                to[e] = (uint32_t)(nv + extra++);
        }
        for (uint32_t e = lo; e < hi; e++) {
            uint32_t r = isosurf_uf_find(parent, e);
            parent[e] = r;
        }
    }
    if (extra == 0)
        goto done;
    if (nv + extra > UINT32_MAX) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                          "label surfaces: more than 2^32 - 1 vertices");
        goto done;
    }
    isosurf_mesh m;
    memset(&m, 0, sizeof m);
    st = isosurf_mesh_alloc(&m, nv + extra, s->triangle_count, 0, a, err);
    if (st != ISOSURF_OK)
        goto done;
    if (nv) /* an empty surface's buffers may be NULL */
        memcpy(m.positions, s->positions, 3 * nv * sizeof(float));
    if (nc)
        memcpy(m.indices, s->indices, nc * sizeof(uint32_t));
    for (size_t v = 0; v < nv; v++) {
        uint32_t lo = start[v], hi = start[v + 1];
        for (uint32_t e = lo; e < hi; e++) {
            uint32_t r = parent[e];
            if (r == lo)
                continue;
            uint32_t id = to[r];
            m.indices[corner[e]] = id;
            memcpy(m.positions + 3 * (size_t)id, s->positions + 3 * v, 3 * sizeof(float));
        }
    }
    isosurf_mesh_free(s);
    *s = m;
done:
    isosurf__free(a, start);
    isosurf__free(a, corner);
    isosurf__free(a, parent);
    isosurf__free(a, to);
    return st;
}

/* One label's surface from its triangles `tris` (ascending): vertices in
 * their order in `mesh`, triangles flipped where the label is in front. */
static isosurf_status build_surface(const isosurf_mesh *mesh, const int32_t *triangle_labels,
                                    int32_t label, const uint32_t *tris, size_t nt,
                                    uint32_t *verts, uint32_t *remap,
                                    const isosurf_allocator *a, isosurf_mesh *out,
                                    isosurf_error *err)
{
    size_t nv = 0;
    for (size_t i = 0; i < nt; i++)
        for (int c = 0; c < 3; c++)
            verts[nv++] = mesh->indices[3 * (size_t)tris[i] + c];
    qsort(verts, nv, sizeof *verts, isosurf_cmp_u32);
    size_t unique = 0;
    for (size_t i = 0; i < nv; i++)
        if (unique == 0 || verts[unique - 1] != verts[i])
            verts[unique++] = verts[i];
    isosurf_status st = isosurf_mesh_alloc(out, unique, nt, 0, a, err);
    if (st != ISOSURF_OK)
        return st;
    for (size_t i = 0; i < unique; i++) {
        remap[verts[i]] = (uint32_t)i;
        memcpy(out->positions + 3 * i, mesh->positions + 3 * (size_t)verts[i], 3 * sizeof(float));
    }
    for (size_t i = 0; i < nt; i++) {
        size_t t = tris[i];
        int front = triangle_labels[2 * t] == label, back = triangle_labels[2 * t + 1] == label;
        const uint32_t *tri = mesh->indices + 3 * t;
        uint32_t *dst = out->indices + 3 * i;
        dst[0] = remap[tri[0]];
        dst[1] = remap[front && !back ? tri[2] : tri[1]];
        dst[2] = remap[front && !back ? tri[1] : tri[2]];
    }
    return split_pinches(out, a, err);
}

isosurf_status isosurf_label_surfaces(const isosurf_mesh *mesh, const int32_t *triangle_labels,
                                      const int32_t *labels, size_t label_count,
                                      isosurf_label_surface_fn each, void *user,
                                      const isosurf_allocator *allocator, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL && each != NULL, err);
    ISOSURF_REQUIRE(triangle_labels != NULL || mesh->triangle_count == 0, err);
    ISOSURF_REQUIRE(labels != NULL || label_count == 0, err);
    ISOSURF_RETURN_IF(label_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "label surfaces: %zu labels", label_count);
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    isosurf_status st = isosurf__check_indices(mesh, ISOSURF_ERR_FORMAT, "mesh", err);
    if (st != ISOSURF_OK)
        return st;
    size_t nt = mesh->triangle_count;
    label_slot *slots = isosurf__alloc(&a, (label_count + 1) * sizeof *slots);
    size_t *start = isosurf__calloc(&a, label_count + 1, sizeof *start);
    uint32_t *tris = isosurf__alloc(&a, (2 * nt + 1) * sizeof *tris);
    uint32_t *verts = isosurf__alloc(&a, (3 * nt + 1) * sizeof *verts);
    uint32_t *remap = isosurf__alloc(&a, (mesh->vertex_count + 1) * sizeof *remap);
    if (!slots || !start || !tris || !verts || !remap) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "label surfaces: out of memory");
        goto done;
    }
    for (size_t i = 0; i < label_count; i++)
        slots[i] = (label_slot){labels[i], (uint32_t)i};
    qsort(slots, label_count, sizeof *slots, cmp_slot);
    /* Counts, then offsets, then the triangles of each bucket in order. */
    for (int pass = 0; pass < 2; pass++) {
        for (size_t t = 0; t < nt; t++) {
            int32_t f = triangle_labels[2 * t], b = triangle_labels[2 * t + 1];
            long sf = find_slot(slots, label_count, f);
            long sb = b == f ? -1 : find_slot(slots, label_count, b);
            for (int side = 0; side < 2; side++) {
                long s = side ? sb : sf;
                if (s < 0)
                    continue;
                if (pass == 0)
                    start[s + 1]++;
                else
                    tris[start[s]++] = (uint32_t)t;
            }
        }
        if (pass == 0)
            for (size_t i = 0; i < label_count; i++)
                start[i + 1] += start[i];
        else /* the fill moved each start to the next bucket's: back by one */
            memmove(start + 1, start, label_count * sizeof *start), start[0] = 0;
    }
    for (size_t i = 0; i < label_count && st == ISOSURF_OK; i++) {
        isosurf_mesh s;
        memset(&s, 0, sizeof s);
        st = build_surface(mesh, triangle_labels, labels[i], tris + start[i],
                           start[i + 1] - start[i], verts, remap, &a, &s, err);
        if (st == ISOSURF_OK)
            st = each(user, i, labels[i], &s, err);
        isosurf_mesh_free(&s);
    }
done:
    isosurf__free(&a, slots);
    isosurf__free(&a, start);
    isosurf__free(&a, tris);
    isosurf__free(&a, verts);
    isosurf__free(&a, remap);
    return st;
}

/* isosurf_label_surface's callback: takes the surface over. */
static isosurf_status take_surface(void *user, size_t index, int32_t label,
                                   isosurf_mesh *surface, isosurf_error *err)
{
    (void)index, (void)label, (void)err;
    *(isosurf_mesh *)user = *surface;
    memset(surface, 0, sizeof *surface);
    return ISOSURF_OK;
}

isosurf_status isosurf_label_surface(const isosurf_mesh *mesh, const int32_t *triangle_labels,
                                     int32_t label, const isosurf_allocator *allocator,
                                     isosurf_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL && out != NULL, err);
    memset(out, 0, sizeof *out);
    return isosurf_label_surfaces(mesh, triangle_labels, &label, 1, take_surface, out, allocator,
                                  err);
}
