/*
 * cap.c - closing a marching-cubes mesh where the surface leaves the grid
 * (ISOSURF_EXTRACT_CAP), so that the output is watertight: on each of the
 * grid's six faces, the region where the samples are inside is triangulated
 * (marching squares on the face's samples) and joined to the mesh.
 *
 * A cap's boundary must be the mesh's own boundary: the crossing on a face
 * edge is computed by the same kernel call that made the mesh's vertex
 * there, so its position is bit-identical and the cap reuses that vertex
 * (found by position); an ambiguous face square is cut as the method cut it
 * (mc: the inside corners separated, mc_table.c's face rule; mc33: the
 * asymptotic decider of the border cell, isosurf__mc33_face_joins). Inside samples
 * on the faces become new vertices, shared along the grid's edges by the
 * caps of both faces. Cap polygons wind counter-clockwise seen from outside
 * the grid (their normal points out of the box), like the rest of the mesh
 * seen from outside the solid; cap vertices get that face normal. The cap
 * triangles follow the mesh's own: they are its last cap_triangles.
 */
#include "cap.h"

#include <string.h>

/* ---- a small open-addressing map, uint64 key -> uint32 value ------------ */

typedef struct cap_map {
    uint64_t *keys; /* key + 1; 0: empty */
    uint32_t *values;
    size_t mask, count;
} cap_map;

static uint64_t mix(uint64_t x)
{
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    return x ^ (x >> 33);
}

static int map_init(cap_map *m, size_t want, const isosurf_allocator *a)
{
    size_t cap = 64;
    while (cap < 2 * want + 2)
        cap *= 2;
    m->keys = isosurf__calloc(a, cap, sizeof *m->keys);
    m->values = isosurf__alloc(a, cap * sizeof *m->values);
    m->mask = cap - 1;
    m->count = 0;
    return m->keys && m->values;
}

static void map_free(cap_map *m, const isosurf_allocator *a)
{
    isosurf__free(a, m->keys);
    isosurf__free(a, m->values);
}

/* The slot of `key`: found (*found = 1) or where it goes. */
static size_t map_slot(const cap_map *m, uint64_t key, int *found)
{
    for (size_t i = mix(key) & m->mask;; i = (i + 1) & m->mask) {
        if (m->keys[i] == key + 1) {
            *found = 1;
            return i;
        }
        if (!m->keys[i]) {
            *found = 0;
            return i;
        }
    }
}

/* ---- growable arrays ------------------------------------------------------ */

typedef struct cap_buf {
    void *data;
    size_t count, cap, size;
} cap_buf;

static void *buf_push(cap_buf *b, size_t n, const isosurf_allocator *a)
{
    if (b->count + n > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 1024;
        while (cap < b->count + n)
            cap *= 2;
        void *d = isosurf__alloc(a, cap * b->size);
        if (!d)
            return NULL;
        if (b->count)
            memcpy(d, b->data, b->count * b->size);
        isosurf__free(a, b->data);
        b->data = d;
        b->cap = cap;
    }
    void *p = (char *)b->data + b->count * b->size;
    b->count += n;
    return p;
}

/* ---- the caps ------------------------------------------------------------- */

#define CORNER_REF 0x80000000u /* a ref with this bit is a corner, else a crossing */

typedef struct cap_state {
    const mc_ctx *c;
    const isosurf_allocator *a;
    cap_map crossings, corners; /* grid edge / sample id -> local id */
    cap_buf cross_pos;          /* float[3] per crossing */
    cap_buf corner_pos;         /* float[3] + face normal float[3] per corner */
    cap_buf triangles;          /* uint32 refs, 3 per triangle */
    isosurf_mesh scratch;       /* one vertex, for the kernel */
    int failed;
} cap_state;

static int grow_map(cap_state *s, cap_map *m)
{
    if (2 * (m->count + 1) <= m->mask + 1)
        return 1;
    cap_map bigger;
    if (!map_init(&bigger, 2 * m->count + 2, s->a))
        return 0;
    for (size_t i = 0; i <= m->mask; i++)
        if (m->keys[i]) {
            int found;
            size_t slot = map_slot(&bigger, m->keys[i] - 1, &found);
            bigger.keys[slot] = m->keys[i];
            bigger.values[slot] = m->values[i];
            bigger.count++;
        }
    map_free(m, s->a);
    *m = bigger;
    return 1;
}

static size_t sample_id(const mc_ctx *c, const size_t p[3])
{
    return (p[2] * c->ny + p[1]) * c->nx + p[0];
}

/* The ref of the crossing on the grid edge from sample p along `axis`. */
static uint32_t crossing_ref(cap_state *s, const size_t p[3], int axis)
{
    uint64_t key = (uint64_t)sample_id(s->c, p) * 3 + (uint64_t)axis;
    int found;
    if (!grow_map(s, &s->crossings))
        return s->failed = 1, 0;
    size_t slot = map_slot(&s->crossings, key, &found);
    if (found)
        return s->crossings.values[slot];
    uint32_t id = (uint32_t)s->cross_pos.count;
    float *pos = buf_push(&s->cross_pos, 1, s->a);
    if (!pos)
        return s->failed = 1, 0;
    const uint32_t i = (uint32_t)p[0], j = (uint32_t)p[1];
    s->c->kernel->edge_vertices(s->c, axis, p[2], &i, &j, 0, 1, &s->scratch);
    memcpy(pos, s->scratch.positions, 3 * sizeof(float));
    s->crossings.keys[slot] = key + 1;
    s->crossings.values[slot] = id;
    s->crossings.count++;
    return id;
}

/* The ref of the inside sample p on face (axis, side). */
static uint32_t corner_ref(cap_state *s, const size_t p[3], int axis, int side)
{
    uint64_t key = sample_id(s->c, p);
    int found;
    if (!grow_map(s, &s->corners))
        return s->failed = 1, 0;
    size_t slot = map_slot(&s->corners, key, &found);
    if (found)
        return s->corners.values[slot] | CORNER_REF;
    uint32_t id = (uint32_t)s->corner_pos.count;
    float *v = buf_push(&s->corner_pos, 1, s->a);
    if (!v)
        return s->failed = 1, 0;
    for (int d = 0; d < 3; d++) {
        v[d] = (float)(s->c->origin[d] + (double)p[d] * s->c->spacing[d]);
        v[3 + d] = d == axis ? (side ? 1.0f : -1.0f) : 0.0f;
    }
    s->corners.keys[slot] = key + 1;
    s->corners.values[slot] = id;
    s->corners.count++;
    return id | CORNER_REF;
}

static void emit_polygon(cap_state *s, const uint32_t *refs, int n)
{
    for (int t = 1; t + 1 < n; t++) {
        uint32_t *tri = buf_push(&s->triangles, 3, s->a);
        if (!tri) {
            s->failed = 1;
            return;
        }
        tri[0] = refs[0];
        tri[1] = refs[t];
        tri[2] = refs[t + 1];
    }
}

static int positive(double x, int ties) { return x > 0 || (x == 0 && ties); }

/* The cap polygons of square (u0, v0) of face (axis, side). */
static void cap_square(cap_state *s, int axis, int side, int ua, int va, size_t u0, size_t v0)
{
    const mc_ctx *c = s->c;
    const size_t n[3] = {c->nx, c->ny, c->nz};
    size_t cell[3];
    cell[axis] = side ? n[axis] - 2 : 0;
    cell[ua] = u0;
    cell[va] = v0;
    double r[8];
    c->kernel->cell_values(c, cell[0], cell[1], cell[2], r);
    unsigned code = 0;
    for (int q = 0; q < 8; q++)
        code |= (unsigned)positive(r[q], c->ties_inside) << q;
    /* The square's corners counter-clockwise seen from outside the grid:
     * (u, v) = (0,0) (1,0) (1,1) (0,1) winds counter-clockwise seen from +axis. */
    static const int du_ccw[4] = {0, 1, 1, 0}, dv_ccw[4] = {0, 0, 1, 1};
    int q[4], in[4], count = 0;
    size_t p[4][3];
    for (int k = 0; k < 4; k++) {
        int m = side ? k : (4 - k) % 4;
        int du = du_ccw[m], dv = dv_ccw[m];
        q[k] = (side << axis) | (du << ua) | (dv << va);
        in[k] = (code >> q[k]) & 1;
        count += in[k];
        p[k][axis] = cell[axis] + (size_t)side;
        p[k][ua] = u0 + (size_t)du;
        p[k][va] = v0 + (size_t)dv;
    }
    if (count == 0)
        return;
    /* The crossing between corner k and k+1 (they differ along one axis). */
    uint32_t cross[4] = {0};
    for (int k = 0; k < 4; k++) {
        int l = (k + 1) & 3;
        if (in[k] == in[l])
            continue;
        int along = p[k][ua] != p[l][ua] ? ua : va;
        const size_t *low = p[k][along] < p[l][along] ? p[k] : p[l];
        cross[k] = crossing_ref(s, low, along);
    }
    int ambiguous = count == 2 && in[0] == in[2];
    int join = ambiguous && c->topological && isosurf__mc33_face_joins(r, code, axis, side, c->ties_inside);
    if (ambiguous && !join) {
        for (int k = 0; k < 4; k++)
            if (in[k]) { /* corner k cut off: k, crossing after it, crossing before it */
                uint32_t tri[3] = {corner_ref(s, p[k], axis, side), cross[k], cross[(k + 3) & 3]};
                emit_polygon(s, tri, 3);
            }
        return;
    }
    uint32_t poly[8];
    int m = 0;
    for (int k = 0; k < 4; k++) {
        if (in[k])
            poly[m++] = corner_ref(s, p[k], axis, side);
        if (in[k] != in[(k + 1) & 3])
            poly[m++] = cross[k];
    }
    emit_polygon(s, poly, m);
}

/* Finds each crossing's vertex in the mesh by its exact position. */
static int resolve_crossings(cap_state *s, const isosurf_mesh *mesh, uint32_t *vertex_of)
{
    size_t n = s->cross_pos.count;
    const float *pos = s->cross_pos.data;
    cap_map by_pos;
    if (!map_init(&by_pos, n, s->a))
        return 0;
    for (size_t i = 0; i < n; i++) {
        uint32_t b[3];
        memcpy(b, pos + 3 * i, sizeof b);
        uint64_t key = mix((uint64_t)b[0] << 32 | b[1]) ^ b[2];
        int found;
        size_t slot = map_slot(&by_pos, key, &found);
        while (found) /* a hash collision: probe on (positions are distinct) */
            slot = (slot + 1) & by_pos.mask, found = by_pos.keys[slot] != 0;
        by_pos.keys[slot] = key + 1;
        by_pos.values[slot] = (uint32_t)i;
        vertex_of[i] = UINT32_MAX;
    }
    for (size_t v = 0; v < mesh->vertex_count; v++) {
        uint32_t b[3];
        memcpy(b, mesh->positions + 3 * v, sizeof b);
        uint64_t key = mix((uint64_t)b[0] << 32 | b[1]) ^ b[2];
        for (size_t i = mix(key) & by_pos.mask; by_pos.keys[i]; i = (i + 1) & by_pos.mask)
            if (by_pos.keys[i] == key + 1 &&
                memcmp(pos + 3 * by_pos.values[i], mesh->positions + 3 * v, 12) == 0)
                vertex_of[by_pos.values[i]] = (uint32_t)v;
    }
    map_free(&by_pos, s->a);
    return 1;
}

isosurf_status isosurf__mc_cap_mesh(const mc_ctx *c, isosurf_mesh *mesh, const isosurf_allocator *a,
                           isosurf_error *err)
{
    cap_state s = {c, a, {0}, {0}, {0, 0, 0, 3 * sizeof(float)}, {0, 0, 0, 6 * sizeof(float)},
                   {0, 0, 0, sizeof(uint32_t)}, {0}, 0};
    float one[6];
    s.scratch.positions = one;
    s.scratch.normals = c->with_normals ? one + 3 : NULL;
    s.scratch.vertex_count = 1;
    isosurf_status st = ISOSURF_OK;
    uint32_t *vertex_of = NULL;
    isosurf_mesh out = {0};
    if (!map_init(&s.crossings, 1024, a) || !map_init(&s.corners, 1024, a)) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: cap: out of memory");
        goto done;
    }
    const size_t n[3] = {c->nx, c->ny, c->nz};
    for (int axis = 0; axis < 3 && !s.failed; axis++) {
        int ua = (axis + 1) % 3, va = (axis + 2) % 3;
        for (int side = 0; side < 2 && !s.failed; side++)
            for (size_t v0 = 0; v0 + 1 < n[va] && !s.failed; v0++)
                for (size_t u0 = 0; u0 + 1 < n[ua]; u0++)
                    cap_square(&s, axis, side, ua, va, u0, v0);
    }
    size_t ncross = s.cross_pos.count, ncorner = s.corner_pos.count;
    size_t ntri = s.triangles.count / 3;
    if (!s.failed && ncross)
        s.failed = !(vertex_of = isosurf__alloc(a, ncross * sizeof *vertex_of)) ||
                   !resolve_crossings(&s, mesh, vertex_of);
    if (s.failed) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: cap: out of memory");
        goto done;
    }
    for (size_t i = 0; i < ncross; i++)
        if (vertex_of[i] == UINT32_MAX) {
            st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                              "extract: cap: a crossing on the grid's faces has no mesh vertex "
                              "(a bug: please report it)");
            goto done;
        }
    size_t nv = mesh->vertex_count + ncorner;
    if (nv > UINT32_MAX) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                          "extract: cap: %zu vertices exceed 32-bit indices", nv);
        goto done;
    }
    if ((st = isosurf_mesh_alloc(&out, nv, mesh->triangle_count + ntri, mesh->normals != NULL,
                                 a, err)) != ISOSURF_OK)
        goto done;
    memcpy(out.positions, mesh->positions, 12 * mesh->vertex_count);
    if (mesh->normals)
        memcpy(out.normals, mesh->normals, 12 * mesh->vertex_count);
    memcpy(out.indices, mesh->indices, 12 * mesh->triangle_count);
    const float *cp = s.corner_pos.data;
    for (size_t i = 0; i < ncorner; i++) {
        memcpy(out.positions + 3 * (mesh->vertex_count + i), cp + 6 * i, 12);
        if (out.normals)
            memcpy(out.normals + 3 * (mesh->vertex_count + i), cp + 6 * i + 3, 12);
    }
    const uint32_t *refs = s.triangles.data;
    uint32_t *dst = out.indices + 3 * mesh->triangle_count;
    for (size_t i = 0; i < 3 * ntri; i++)
        dst[i] = refs[i] & CORNER_REF ? (uint32_t)mesh->vertex_count + (refs[i] & ~CORNER_REF)
                                      : vertex_of[refs[i]];
    isosurf_mesh_free(mesh);
    *mesh = out;
done:
    map_free(&s.crossings, a);
    map_free(&s.corners, a);
    isosurf__free(a, s.cross_pos.data);
    isosurf__free(a, s.corner_pos.data);
    isosurf__free(a, s.triangles.data);
    isosurf__free(a, vertex_of);
    return st;
}
