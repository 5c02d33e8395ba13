/*
 * extract_planes.c - isosurf_extract_planes (isosurf.h): the level set of a
 * grid read from a plane reader, slab by slab, never held whole.
 *
 * It is the extraction in parts (part.c on slab.c's two passes) run one
 * part after another in one process: part i is layers [z_i, z_i+1), read
 * from the planes isosurf_part_planes names for it. A window holds those
 * planes; moving to the next part keeps the planes the two parts share
 * (the few either side of the boundary) and reads only the new ones, so
 * each pass reads every plane once and the requests are increasing and
 * disjoint, as a chunked or compressed source wants them.
 *
 * Part boundaries are placed so that each request ends on a multiple of
 * the reader's `align` (an HDF5 chunk's depth) where the grid allows:
 * then every chunk is decoded once per pass.
 *
 * Pass 1 counts every part (isosurf_extract_part_estimate), which gives the
 * whole mesh's counts and so every part's place; pass 2 extracts each part
 * with its vertex offset (so its indices are the whole mesh's), copies it
 * into its place and tells the stream. The concatenation of the parts is
 * isosurf_extract's mesh byte for byte (isosurf_part).
 */
#include "common.h"

#include <string.h>

#define DEFAULT_SLAB_LAYERS 64

typedef struct window {
    const isosurf_plane_reader *reader;
    unsigned char *buf;
    size_t plane_bytes;
    size_t w0, w1; /* planes held: [w0, w1) */
} window;

/* Makes the window hold planes [p0, p1) (p0 >= w0 within a pass). */
static isosurf_status window_move(window *w, size_t p0, size_t p1, isosurf_error *err)
{
    size_t from = p0;
    if (p0 >= w->w0 && p0 < w->w1) { /* the planes the parts share stay */
        memmove(w->buf, w->buf + (p0 - w->w0) * w->plane_bytes, (w->w1 - p0) * w->plane_bytes);
        from = w->w1 < p1 ? w->w1 : p1;
    }
    w->w0 = p0;
    w->w1 = from; /* what is held if the read fails */
    if (from < p1) {
        isosurf_status st = w->reader->read(w->reader->user, from, p1,
                                            w->buf + (from - p0) * w->plane_bytes, err);
        if (st)
            return st;
    }
    w->w1 = p1;
    return ISOSURF_OK;
}

/* How far a part's planes reach before z0 and after z1 (isosurf_part_planes
 * away from the grid's ends). */
static isosurf_status reach(isosurf_method method, size_t *before, size_t *after,
                            isosurf_error *err)
{
    isosurf_part probe = {1000, 0, 500, 501, 0};
    size_t p0, p1;
    isosurf_status st = isosurf_part_planes(method, &probe, &p0, &p1, err);
    if (st)
        return st;
    *before = probe.z0 - p0;
    *after = p1 - probe.z1;
    return ISOSURF_OK;
}

/* The end of the part that starts at layer z0: about `slab` layers on, and
 * with `align`, where the part's last plane read (z1 + after) is a
 * multiple of it: the last such end within the slab, else the first one
 * after z0. */
static size_t part_end(size_t z0, size_t layers, size_t slab, size_t align, size_t after)
{
    size_t z1 = z0 + slab;
    if (align > 1) {
        size_t e = (z0 + slab + after) / align * align;
        if (e < z0 + after + 1)
            e = ((z0 + after) / align + 1) * align;
        z1 = e - after;
    }
    /* a remainder thinner than a quarter slab joins this part */
    if (z1 >= layers || layers - z1 < slab / 4)
        z1 = layers;
    return z1;
}

typedef struct planes_run {
    const isosurf_plane_reader *reader;
    double level;
    isosurf_extract_options part_options;
    const isosurf_extract_options *options;
    size_t nz, layers, slab, align, before, after;
    window win;
} planes_run;

/* The most planes any part holds (the window's size). */
static isosurf_status most_planes(const planes_run *r, size_t *most, isosurf_error *err)
{
    *most = 0;
    for (size_t z0 = 0; z0 < r->layers;) {
        size_t z1 = part_end(z0, r->layers, r->slab, r->align, r->after), p0, p1;
        isosurf_part part = {r->nz, 0, z0, z1, 0};
        isosurf_status st = isosurf_part_planes(r->part_options.method, &part, &p0, &p1, err);
        if (st)
            return st;
        if (p1 - p0 > *most)
            *most = p1 - p0;
        z0 = z1;
    }
    return ISOSURF_OK;
}

static void part_view(const planes_run *r, size_t p0, size_t p1, isosurf_volume *view)
{
    const isosurf_volume *g = &r->reader->geometry;
    isosurf_volume_init(view, r->win.buf, g->dtype, g->dims[0], g->dims[1], p1 - p0);
    memcpy(view->spacing, g->spacing, sizeof view->spacing);
    memcpy(view->origin, g->origin, sizeof view->origin);
    view->value_scale = g->value_scale;
    view->value_offset = g->value_offset;
}

static int cancelled(const planes_run *r, int pass, size_t z1)
{
    const isosurf_extract_options *o = r->options;
    return o->progress &&
           o->progress(o->progress_user,
                       ((double)pass * (double)r->layers + (double)z1) / (2.0 * (double)r->layers));
}

/* One pass over the parts: counting (out NULL) into *vertices and
 * *triangles, or extracting into out. */
static isosurf_status run_pass(planes_run *r, int pass, isosurf_mesh *out, size_t *vertices,
                               size_t *triangles, isosurf_error *err)
{
    isosurf_status st = ISOSURF_OK;
    size_t vertex_at = 0, triangle_at = 0;
    r->win.w0 = r->win.w1 = 0;
    for (size_t z0 = 0; z0 < r->layers && !st;) {
        size_t z1 = part_end(z0, r->layers, r->slab, r->align, r->after);
        isosurf_part part = {r->nz, 0, z0, z1, vertex_at};
        size_t p0, p1;
        if ((st = isosurf_part_planes(r->part_options.method, &part, &p0, &p1, err)) ||
            (st = window_move(&r->win, p0, p1, err)))
            break;
        part.view_z = p0;
        isosurf_volume view;
        part_view(r, p0, p1, &view);
        if (!out) {
            isosurf_extract_estimate e;
            st = isosurf_extract_part_estimate(&view, r->level, &r->part_options, &part, &e, err);
            vertex_at += e.vertices;
            triangle_at += e.triangles;
        } else {
            isosurf_mesh m;
            st = isosurf_extract_part(&view, r->level, &r->part_options, &part, &m, err);
            if (!st && (vertex_at + m.vertex_count > out->vertex_count ||
                        triangle_at + m.triangle_count > out->triangle_count))
                st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                   "extract: layers %zu..%zu gave more vertices or triangles than "
                                   "the first pass counted (did the source change?)",
                                   z0, z1 - 1);
            if (!st) {
                memcpy(out->positions + 3 * vertex_at, m.positions,
                       3 * sizeof(float) * m.vertex_count);
                if (out->normals && m.normals)
                    memcpy(out->normals + 3 * vertex_at, m.normals,
                           3 * sizeof(float) * m.vertex_count);
                memcpy(out->indices + 3 * triangle_at, m.indices,
                       3 * sizeof(uint32_t) * m.triangle_count);
                const isosurf_extract_stream *s = r->options->stream;
                if (s && s->ready)
                    s->ready(s->user, out, vertex_at, vertex_at + m.vertex_count, triangle_at,
                             triangle_at + m.triangle_count);
                vertex_at += m.vertex_count;
                triangle_at += m.triangle_count;
            }
            isosurf_mesh_free(&m);
        }
        if (!st && cancelled(r, pass, z1))
            st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled");
        z0 = z1;
    }
    *vertices = vertex_at;
    *triangles = triangle_at;
    return st;
}

/* A grid of one slab or less: read whole and extracted as it is. */
static isosurf_status extract_whole(planes_run *r, isosurf_mesh *out, isosurf_error *err)
{
    isosurf_status st = window_move(&r->win, 0, r->nz, err);
    if (st)
        return st;
    isosurf_volume view;
    part_view(r, 0, r->nz, &view);
    return isosurf_extract(&view, r->level, r->options, out, err);
}

isosurf_status isosurf_extract_planes(const isosurf_plane_reader *reader, double level,
                                      const isosurf_extract_options *options, size_t slab_layers,
                                      isosurf_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(reader != NULL && reader->read != NULL && out != NULL, err);
    memset(out, 0, sizeof *out);
    const isosurf_extract_options defaults = {0};
    const isosurf_extract_options *o = options ? options : &defaults;
    const isosurf_volume *g = &reader->geometry;
    size_t size = isosurf_dtype_size(g->dtype), plane;
    ISOSURF_RETURN_IF(size == 0 || !g->dims[0] || !g->dims[1] || !g->dims[2], err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract: the plane reader's geometry has no samples (dims %zu x %zu x %zu, "
                      "type %d)",
                      g->dims[0], g->dims[1], g->dims[2], (int)g->dtype);
    ISOSURF_RETURN_IF(!isosurf_mul_size(g->dims[0], g->dims[1], &plane) ||
                          !isosurf_mul_size(plane, size, &plane),
                      err, ISOSURF_ERR_TOO_LARGE, "extract: a plane of %zu x %zu samples is too "
                      "large", g->dims[0], g->dims[1]);
    planes_run r = {.reader = reader, .level = level, .part_options = *o, .options = o,
                    .nz = g->dims[2], .layers = g->dims[2] - 1,
                    .slab = slab_layers ? slab_layers : DEFAULT_SLAB_LAYERS};
    r.part_options.stream = NULL;
    r.part_options.progress = NULL;
    if (o->cap_triangles)
        *o->cap_triangles = 0;
    isosurf_status st = reach(o->method, &r.before, &r.after, err);
    if (st)
        return st;
    int whole = r.layers <= r.slab;
    /* a chunk much deeper than a slab is read in slabs all the same */
    r.align = reader->align > 1 && reader->align <= 4 * r.slab ? reader->align : 0;
    size_t capacity = r.nz, bytes;
    if (!whole && (st = most_planes(&r, &capacity, err)) != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(!isosurf_mul_size(capacity, plane, &bytes), err, ISOSURF_ERR_TOO_LARGE,
                      "extract: %zu planes of %zu bytes are too large", capacity, plane);
    isosurf_allocator a = isosurf__allocator_resolve(o->allocator);
    r.win.reader = reader;
    r.win.plane_bytes = plane;
    r.win.buf = isosurf__alloc(&a, bytes);
    ISOSURF_RETURN_IF(!r.win.buf, err, ISOSURF_ERR_NO_MEMORY,
                      "extract: cannot allocate %zu bytes for %zu planes", bytes, capacity);
    if (whole) {
        st = extract_whole(&r, out, err);
        goto done;
    }
    size_t vertices, triangles;
    if ((st = run_pass(&r, 0, NULL, &vertices, &triangles, err)) != ISOSURF_OK)
        goto done;
    if (vertices > UINT32_MAX) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                           "extract: the mesh would have %zu vertices, more than the 2^32-1 that "
                           "32-bit indices address",
                           vertices);
        goto done;
    }
    st = isosurf_mesh_alloc(out, vertices, triangles, !(o->flags & ISOSURF_EXTRACT_NO_NORMALS), &a,
                            err);
    if (st)
        goto done;
    const isosurf_extract_stream *s = o->stream;
    if (s && s->begin && s->begin(s->user, out)) {
        if (s->abandon)
            s->abandon(s->user);
        isosurf_mesh_free(out);
        st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled by the stream");
        goto done;
    }
    size_t v2, t2;
    st = run_pass(&r, 1, out, &v2, &t2, err);
    if (!st && (v2 != vertices || t2 != triangles))
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                           "extract: the second pass gave %zu vertices and %zu triangles, the "
                           "first %zu and %zu (did the source change?)",
                           v2, t2, vertices, triangles);
    if (st) {
        if (s && s->abandon)
            s->abandon(s->user);
        isosurf_mesh_free(out);
    }
done:
    isosurf__free(&a, r.win.buf);
    return st;
}
