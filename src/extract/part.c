/*
 * part.c - isosurf_extract_part: one range of z-layers of a larger grid,
 * for extraction split across processes (isosurf.h, issue 25).
 *
 * The grid methods already split their work into layers: pass 1 counts each
 * layer's vertices and triangles, a prefix sum places every layer, pass 2
 * emits each layer at its place (slab.h), and the output does not depend on
 * the split. A part is that split across processes. The method sees the
 * whole grid (isosurf__grid_part shifts the view's base back to the whole
 * grid's plane 0 and takes its nz), so positions, gradients and the grid's true
 * borders are those of the whole extraction; slab_run counts and emits the
 * part's layers only, numbering vertices from the part's first one. The
 * part's offsets are added to the indices here, after pass 2, so the
 * method's emit code is the whole extraction's, unchanged.
 */
#include "grid.h"
#include "methods.h"

#include <math.h>
#include <string.h>

/* The method's row where it runs in parts (methods.h: its halo, which
 * layer its triangles refer to), else NULL. */
static const method_row *part_row(isosurf_method m)
{
    const method_row *row = isosurf__method_row(m);
    return row && row->part_above ? row : NULL;
}

isosurf_status isosurf_part_planes(isosurf_method method, const isosurf_part *part, size_t *p0,
                                   size_t *p1, isosurf_error *err)
{
    ISOSURF_REQUIRE(part != NULL && p0 != NULL && p1 != NULL, err);
    const method_row *row = part_row(method);
    ISOSURF_RETURN_IF(!row, err, ISOSURF_ERR_UNSUPPORTED, "extract part: unknown method %d (%s)",
                      (int)method, isosurf_method_name(method) ? isosurf_method_name(method) : "?");
    size_t layers = part->nz > 0 ? part->nz - 1 : 0;
    ISOSURF_RETURN_IF(part->z0 > part->z1 || part->z1 > layers, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract part: layers [%zu, %zu) are not within the %zu layers of a grid "
                      "of %zu planes",
                      part->z0, part->z1, layers, part->nz);
    if (part->z0 == part->z1) {
        *p0 = *p1 = part->z0;
        return ISOSURF_OK;
    }
    /* The cube methods' layers z0 .. z1 (pass 1 counts layer z1 too), the
     * dual methods' z0 - 1 .. z1 - 1, with the planes around them their
     * cells and gradients read (extract.c's table). */
    size_t below = row->part_below, above = row->part_above;
    *p0 = part->z0 > below ? part->z0 - below : 0;
    *p1 = part->z1 + above < part->nz ? part->z1 + above : part->nz;
    return ISOSURF_OK;
}

/* Checks the call; fills *call (options resolved, the part attached). */
static isosurf_status part_setup(const isosurf_volume *view, double level,
                                 const isosurf_extract_options *options, const isosurf_part *part,
                                 extract_call *call, extract_part *xp, isosurf_error *err)
{
    ISOSURF_REQUIRE(part != NULL, err);
    /* An empty part reads nothing: a process without layers has no view. */
    int empty = part->z0 == part->z1;
    ISOSURF_REQUIRE(view != NULL || empty, err);
    isosurf_status st = empty ? ISOSURF_OK : isosurf_volume_validate(view, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(isnan(level), err, ISOSURF_ERR_INVALID_ARGUMENT, "extract: level is NaN");
    isosurf_extract_options *o = &call->options;
    if (options)
        *o = *options;
    if (o->cap_triangles)
        *o->cap_triangles = 0;
    const method_row *row = part_row(o->method);
    ISOSURF_RETURN_IF(!row, err, ISOSURF_ERR_UNSUPPORTED, "extract part: unknown method %d (%s)",
                      (int)o->method,
                      isosurf_method_name(o->method) ? isosurf_method_name(o->method) : "?");
    o->method = row->method;
    ISOSURF_RETURN_IF(o->threads < 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract: threads = %d must be 0 (all cores) or positive", o->threads);
    ISOSURF_RETURN_IF(o->interp != ISOSURF_INTERP_LINEAR && o->interp != ISOSURF_INTERP_CUBIC, err,
                      ISOSURF_ERR_INVALID_ARGUMENT, "extract: interp = %d is not linear (0) or "
                      "cubic (1)", (int)o->interp);
    ISOSURF_RETURN_IF(o->index || (o->flags & ISOSURF_EXTRACT_CAP), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract part: a volume index and ISOSURF_EXTRACT_CAP are not available "
                      "for parts");
    ISOSURF_RETURN_IF(o->stream && part->vertex_offset, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract part: with a stream, vertex_offset must be 0 (the stream places "
                      "the part)");
    /* A method whose parts' meshes are final as slabs finish: the stream
     * sees each slab as it is emitted; the others, the finished part. */
    call->slab_stream = row->final_in_slabs && !call->estimate ? o->stream : NULL;
    ISOSURF_RETURN_IF(row->whole_mesh && row->whole_mesh(o), err, ISOSURF_ERR_UNSUPPORTED,
                      "extract part: %s with these options works on the whole mesh after "
                      "extraction, not on parts",
                      row->name);
    size_t p0, p1;
    if ((st = isosurf_part_planes(o->method, part, &p0, &p1, err)) != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(!empty && (part->view_z > p0 || view->dims[2] > part->nz - part->view_z ||
                                 part->view_z + view->dims[2] < p1),
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract part: the view holds planes [%zu, %zu) of the grid, but layers "
                      "[%zu, %zu) need planes [%zu, %zu)",
                      part->view_z, part->view_z + view->dims[2], part->z0, part->z1, p0, p1);
    xp->part = *part;
    xp->refers_back = row->refers_back;
    xp->lead = 0;
    call->part = xp;
    return ISOSURF_OK;
}

/* Runs the method on the part, or fills an empty mesh where it has no
 * layers or the grid no cells. */
static isosurf_status part_run(const isosurf_volume *view, double level, const extract_call *call,
                               isosurf_mesh *out, isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    const isosurf_part *part = &call->part->part;
    if (part->z0 == part->z1 || view->dims[0] < 2 || view->dims[1] < 2 || part->nz < 2)
        return isosurf_mesh_alloc(out, 0, 0, !(o->flags & ISOSURF_EXTRACT_NO_NORMALS), o->allocator,
                                  err);
    return isosurf__method_row(o->method)->fn(view, level, call, out, err);
}

/* The part's indices to the whole mesh's: slab_run numbered them from the
 * first vertex of layer z0 (cube methods) or of the `lead` vertices of
 * layer z0 - 1 before it (dual methods, which the previous part stores).
 * The whole mesh's index is then offset - lead + index; with offset 0 the
 * previous part's vertices get negative indices, kept modulo 2^32 (the
 * caller adds its offset later, modulo 2^32 too). */
static isosurf_status offset_indices(isosurf_mesh *mesh, size_t offset, size_t lead,
                                     isosurf_error *err)
{
    size_t n = 3 * mesh->triangle_count;
    uint32_t *ix = mesh->indices;
    if (offset == lead || !n)
        return ISOSURF_OK;
    if (offset) {
        uint32_t top = 0;
        for (size_t i = 0; i < n; i++)
            top = ix[i] > top ? ix[i] : top;
        ISOSURF_RETURN_IF(offset < lead, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "extract part: vertex_offset %zu is less than the %zu vertices of the "
                          "layer before the part",
                          offset, lead);
        if (offset - lead > UINT32_MAX - (size_t)top) {
            isosurf_mesh_free(mesh);
            return isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                                 "extract part: vertex %zu is past the 2^32-1 that 32-bit "
                                 "indices address",
                                 offset - lead + top);
        }
    }
    uint32_t add = (uint32_t)(offset - lead); /* modulo 2^32 */
    for (size_t i = 0; i < n; i++)
        ix[i] += add;
    return ISOSURF_OK;
}

isosurf_status isosurf_extract_part(const isosurf_volume *view, double level,
                                    const isosurf_extract_options *options,
                                    const isosurf_part *part, isosurf_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    int stream_begun = 0;
    extract_call call = {.stream_begun = &stream_begun};
    extract_part xp;
    isosurf_status st = part_setup(view, level, options, part, &call, &xp, err);
    if (st == ISOSURF_OK)
        st = part_run(view, level, &call, out, err);
    if (st == ISOSURF_OK)
        st = offset_indices(out, part->vertex_offset, xp.lead, err);
    const isosurf_extract_stream *stream = call.options.stream;
    if (st == ISOSURF_OK && stream && !stream_begun) { /* the whole part at once */
        if (stream->begin && stream->begin(stream->user, out)) {
            if (stream->abandon)
                stream->abandon(stream->user);
            st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled by the stream");
        } else if (stream->ready) {
            stream->ready(stream->user, out, 0, out->vertex_count, 0, out->triangle_count);
        }
    }
    if (st != ISOSURF_OK)
        isosurf_mesh_free(out);
    return st;
}

isosurf_status isosurf_extract_part_estimate(const isosurf_volume *view, double level,
                                             const isosurf_extract_options *options,
                                             const isosurf_part *part,
                                             isosurf_extract_estimate *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    int stream_begun = 0;
    extract_call call = {.estimate = out, .stream_begun = &stream_begun};
    extract_part xp;
    isosurf_status st = part_setup(view, level, options, part, &call, &xp, err);
    if (st != ISOSURF_OK)
        return st;
    call.options.max_memory = 0;
    isosurf_mesh empty; /* allocated only where the part is known to be empty */
    memset(&empty, 0, sizeof empty);
    st = part_run(view, level, &call, &empty, err);
    isosurf_mesh_free(&empty);
    return st;
}

void isosurf__grid_part(mc_ctx *c, const extract_call *call)
{
    const extract_part *part = call->part;
    if (!part)
        return;
    /* Sample (i, j, k) of the whole grid sits at base + k * stride[2]: the
     * view's first plane is the whole grid's view_z. Only planes the view
     * holds are read, and c->end stays the view's (how far a row read may
     * reach). */
    c->base = (const char *)((uintptr_t)c->base -
                             (uintptr_t)((ptrdiff_t)part->part.view_z * c->stride[2]));
    c->nz = part->part.nz;
}
