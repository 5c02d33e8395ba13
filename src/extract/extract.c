/* extract.c - isosurf_extract: validates the call and dispatches to the
 * method table. A new method is one row here and one file beside this. */
#include "methods.h"
#include "volume_index.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Parts: sn's relaxation and dc's adaptive octree work on the whole mesh. */
static int sn_whole_mesh(const isosurf_extract_options *o)
{
    return o->sn.relax_iterations > 0;
}

static int dc_whole_mesh(const isosurf_extract_options *o)
{
    return o->dc.adaptive_tolerance != 0;
}

/* One row per method (methods.h's method_row). The cube methods read two
 * planes below a part and three beyond it: a vertex's normal reads one
 * plane beyond its edge's ends, two with ISOSURF_INTERP_CUBIC (fourth-order
 * differences; its cubic reads one plane beyond each end), one rule for
 * both. The dual methods' vertices and normals come from gradients at their
 * cells' corners, which dc takes from up to two samples on each side
 * (kink-aware differences), as cubic does: three planes each way. */
static const method_row methods[] = {
    {.method = ISOSURF_METHOD_MC, .name = "mc", .fn = isosurf__extract_mc, .final_in_slabs = 1,
     .caps = 1, .part_below = 2, .part_above = 3},
    {.method = ISOSURF_METHOD_MC33, .name = "mc33", .fn = isosurf__extract_mc33,
     .final_in_slabs = 1, .caps = 1, .part_below = 2, .part_above = 3},
    {.method = ISOSURF_METHOD_SN, .name = "sn", .fn = isosurf__extract_sn, .refers_back = 1,
     .part_below = 3, .part_above = 3, .whole_mesh = sn_whole_mesh},
    {.method = ISOSURF_METHOD_MT, .name = "mt", .fn = isosurf__extract_mt, .final_in_slabs = 1,
     .part_below = 2, .part_above = 3},
    {.method = ISOSURF_METHOD_DC, .name = "dc", .fn = isosurf__extract_dc, .refers_back = 1,
     .part_below = 3, .part_above = 3, .whole_mesh = dc_whole_mesh},
    {.method = ISOSURF_METHOD_MDC, .name = "mdc", .fn = isosurf__extract_mdc, .refers_back = 1,
     .part_below = 3, .part_above = 3},
};

#define METHOD_COUNT (sizeof methods / sizeof methods[0])

#define DEFAULT_METHOD ISOSURF_METHOD_MC33

static const method_row *method_row_of(isosurf_method method)
{
    for (size_t i = 0; i < METHOD_COUNT; i++)
        if (methods[i].method == method)
            return &methods[i];
    return NULL;
}

const method_row *isosurf__method_row(isosurf_method method)
{
    return method_row_of(method == ISOSURF_METHOD_DEFAULT ? DEFAULT_METHOD : method);
}

const char *isosurf_method_name(isosurf_method method)
{
    if (method == ISOSURF_METHOD_DEFAULT)
        method = DEFAULT_METHOD;
    const method_row *row = method_row_of(method);
    return row ? row->name : NULL;
}

/* The names of the methods that cap, "mc and mc33" style, for messages. */
static const char *capping_methods(char buf[64])
{
    size_t n = 0, len = 0, total = 0;
    for (size_t i = 0; i < METHOD_COUNT; i++)
        total += methods[i].caps;
    buf[0] = 0;
    for (size_t i = 0; i < METHOD_COUNT && len < 64; i++) {
        if (!methods[i].caps)
            continue;
        const char *sep = n == 0 ? "" : n + 1 == total ? " and " : ", ";
        int w = snprintf(buf + len, 64 - len, "%s%s", sep, methods[i].name);
        len += w > 0 ? (size_t)w : 0;
        n++;
    }
    return buf;
}

int isosurf_method_parse(const char *name, isosurf_method *out)
{
    for (size_t i = 0; name && i < METHOD_COUNT; i++) {
        const char *m = methods[i].name, *n = name; /* ASCII case ignored: MC33 is mc33 */
        while (*m && (*n == *m || (*n >= 'A' && *n <= 'Z' && *n - 'A' + 'a' == *m))) {
            m++;
            n++;
        }
        if (*m == '\0' && *n == '\0') {
            *out = methods[i].method;
            return 1;
        }
    }
    return 0;
}

/* The stream of a method whose mesh isosurf__slab_run did not hand it: the whole
 * finished mesh at once (isosurf_extract_stream). */
static isosurf_status stream_finished_mesh(const isosurf_extract_stream *stream,
                                           isosurf_mesh *out, isosurf_error *err)
{
    if (stream->begin && stream->begin(stream->user, out)) {
        if (stream->abandon)
            stream->abandon(stream->user);
        isosurf_mesh_free(out);
        return isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled by the stream");
    }
    if (stream->ready)
        stream->ready(stream->user, out, 0, out->vertex_count, 0, out->triangle_count);
    return ISOSURF_OK;
}

/* A method's result, with the stream told of it where isosurf__slab_run was not. */
static isosurf_status finish_call(isosurf_status st, const extract_call *call, isosurf_mesh *out,
                                  isosurf_error *err)
{
    const isosurf_extract_stream *stream = call->options.stream;
    if (st != ISOSURF_OK || !stream || call->estimate || *call->stream_begun)
        return st;
    return stream_finished_mesh(stream, out, err);
}

/* isosurf_extract, or with `estimate` set the count pass only. */
static isosurf_status dispatch(const isosurf_volume *volume, double level,
                               const isosurf_extract_options *options,
                               isosurf_extract_estimate *estimate, isosurf_mesh *out,
                               isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_REQUIRE(volume != NULL, err);
    isosurf_status st = isosurf_volume_validate(volume, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(isnan(level), err, ISOSURF_ERR_INVALID_ARGUMENT, "extract: level is NaN");
    int stream_begun = 0;
    extract_call call = {.estimate = estimate, .stream_begun = &stream_begun};
    isosurf_extract_options *o = &call.options;
    if (options)
        *o = *options;
    if (o->cap_triangles)
        *o->cap_triangles = 0;
    ISOSURF_RETURN_IF(o->threads < 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract: threads = %d must be 0 (all cores) or positive", o->threads);
    ISOSURF_RETURN_IF(o->interp != ISOSURF_INTERP_LINEAR && o->interp != ISOSURF_INTERP_CUBIC, err,
                      ISOSURF_ERR_INVALID_ARGUMENT, "extract: interp = %d is not linear (0) or "
                      "cubic (1)", (int)o->interp);
    ISOSURF_RETURN_IF(o->index && !isosurf__volume_index_matches(o->index, volume), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract: the volume index was built for another view (data, dims, "
                      "strides or sample type differ)");
    isosurf_method m = o->method == ISOSURF_METHOD_DEFAULT ? DEFAULT_METHOD : o->method;
    const method_row *row = method_row_of(m);
    int cap = (o->flags & ISOSURF_EXTRACT_CAP) != 0;
    if (row && o->stream && row->final_in_slabs && !cap && !estimate)
        call.slab_stream = o->stream;
    char names[64];
    ISOSURF_RETURN_IF(cap && !(row && row->caps), err, ISOSURF_ERR_UNSUPPORTED,
                      "extract: capping works with %s, not %s", capping_methods(names),
                      row ? row->name : "this method");
    ISOSURF_RETURN_IF(!row, err, ISOSURF_ERR_INVALID_ARGUMENT, "extract: unknown method %d",
                      (int)m);
    if (volume->dims[0] < 2 || volume->dims[1] < 2 || volume->dims[2] < 2) {
        /* no cells: an empty, valid mesh, for every method */
        int with_normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
        st = isosurf_mesh_alloc(out, 0, 0, with_normals, o->allocator, err);
    } else {
        st = row->fn(volume, level, &call, out, err);
    }
    return finish_call(st, &call, out, err);
}

isosurf_status isosurf_extract(const isosurf_volume *volume, double level,
                               const isosurf_extract_options *options, isosurf_mesh *out,
                               isosurf_error *err)
{
    return dispatch(volume, level, options, NULL, out, err);
}

isosurf_status isosurf_extract_estimate_memory(const isosurf_volume *volume, double level,
                                               const isosurf_extract_options *options,
                                               isosurf_extract_estimate *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    isosurf_extract_options o = {0};
    if (options)
        o = *options;
    o.max_memory = 0;
    isosurf_mesh empty; /* allocated only where the mesh is known to be empty */
    isosurf_status st = dispatch(volume, level, &o, out, &empty, err);
    isosurf_mesh_free(&empty);
    return st;
}
