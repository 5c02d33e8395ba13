/* slab.c - the two-pass, slab-parallel driver described in slab.h. */
#include "slab.h"
#include "methods.h"

#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* Layers per slab with one thread: a few slabs, for progress and cancel
 * checks, but each slab redoes one boundary plane, so not too thin. */
static size_t serial_slab_size(size_t layers)
{
    size_t size = (layers + 3) / 4;
    return size < 4 ? 4 : size;
}

/*
 * isosurf__slab_plan (slab.h). With several threads the slabs are "guided": each
 * takes 1/(2T) of the work still left, but at least 1/(16T) of the whole
 * and two layers, so the slabs handed out last are small. Handed out in
 * order to whichever thread is free (run_pass), they let threads that run
 * at different speeds, or layers that cost different amounts, finish
 * together, where equal slabs leave one thread waiting for another's last
 * slab (bench/README.md). The split does not
 * change the output (slab.h).
 */
size_t isosurf__slab_plan(const double *weight, size_t layers, int threads, double max_share,
                 size_t *bounds)
{
    size_t n = 0;
    bounds[0] = 0;
    if (threads <= 1) {
        size_t size = serial_slab_size(layers);
        if (max_share > 0 && (double)size > max_share * (double)layers)
            size = (size_t)(max_share * (double)layers) > 4 ? (size_t)(max_share * (double)layers)
                                                            : 4;
        for (size_t k = 0; k < layers; k += size)
            bounds[++n] = k + size < layers ? k + size : layers;
        return n;
    }
    double total = 0;
    for (size_t k = 0; k < layers; k++)
        total += weight ? weight[k] : 1.0;
    double left = total, least = total / (16.0 * threads);
    for (size_t k = 0; k < layers;) {
        double want = left / (2.0 * threads), got = 0;
        if (want < least)
            want = least;
        if (max_share > 0 && want > max_share * total)
            want = max_share * total;
        size_t k1 = k;
        while (k1 < layers && (got < want || k1 - k < 2)) {
            got += weight ? weight[k1] : 1.0;
            k1++;
        }
        /* A remainder thinner than two layers joins this slab. */
        if (layers - k1 < 2)
            k1 = layers;
        left -= got;
        bounds[++n] = k1;
        k = k1;
    }
    return n;
}

typedef struct progress_state {
    isosurf_progress_fn fn;
    void *user;
    size_t total; /* layer visits over both passes */
    size_t done;  /* updated atomically */
    int cancelled;
} progress_state;

/* Records `n` finished layer visits; the master thread reports progress.
 * Returns nonzero once the caller asked to cancel. */
static int progress_step(progress_state *p, size_t n)
{
    if (!p->fn)
        return 0;
    size_t done;
#ifdef _OPENMP
#pragma omp atomic capture
#endif
    done = p->done += n;
    int is_master = 1;
#ifdef _OPENMP
    is_master = omp_get_thread_num() == 0;
#endif
    if (is_master && p->fn(p->user, (double)done / (double)p->total)) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
        p->cancelled = 1;
    }
    int c;
#ifdef _OPENMP
#pragma omp atomic read
#endif
    c = p->cancelled;
    return c;
}

typedef struct pass_args {
    const slab_method *method;
    void *ctx;
    const size_t *bounds; /* isosurf__slab_plan */
    size_t slabs;
    int threads;
    const isosurf_allocator *alloc;
    progress_state *progress;
    slab_counts *counts;        /* pass 1 output */
    const size_t *vertex_offset, *triangle_offset; /* pass 2 input */
    isosurf_mesh *out;          /* pass 2 output; NULL in pass 1 */
    const isosurf_extract_stream *stream; /* pass 2: told of each finished slab; NULL: none */
    int changed; /* pass 2: a slab disagreed with pass 1's counts (slab.h's emit) */
} pass_args;

static int pass_changed(const pass_args *p)
{
    int c;
#ifdef _OPENMP
#pragma omp atomic read
#endif
    c = p->changed;
    return c;
}

/* One pass over all slabs. Every thread must reach the worksharing loop
 * (OpenMP requires it), so a thread whose scratch allocation failed still
 * takes part and skips its slabs. Returns nonzero if any scratch failed. */
static int run_pass(pass_args *p)
{
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel num_threads(p->threads)
#endif
    {
        const slab_method *m = p->method;
        void *scratch = m->scratch_new ? m->scratch_new(p->ctx, p->alloc) : NULL;
        int usable = !m->scratch_new || scratch;
        if (!usable) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
        for (size_t s = 0; s < p->slabs; s++) {
            size_t k0 = p->bounds[s], k1 = p->bounds[s + 1];
            if (usable && !progress_step(p->progress, 0)) {
                if (p->out) {
                    const size_t *voff = p->vertex_offset, *toff = p->triangle_offset;
                    /* once a slab disagreed, the mesh is abandoned: no more
                     * slabs, and none handed to the stream */
                    if (pass_changed(p)) {
                    } else if (m->emit(p->ctx, scratch, k0, k1, voff, toff, p->out)) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
                        p->changed = 1;
                    } else if (p->stream)
                        p->stream->ready(p->stream->user, p->out, voff[k0], voff[k1], toff[k0],
                                         toff[k1]);
                } else
                    m->count(p->ctx, scratch, k0, k1, p->counts);
            }
            progress_step(p->progress, k1 - k0);
        }
        if (scratch)
            m->scratch_free(p->ctx, scratch, p->alloc);
    }
    return failed;
}

static size_t sat_mul(size_t a, size_t b)
{
    size_t r;
    return isosurf_mul_size(a, b, &r) ? r : SIZE_MAX;
}

static size_t mesh_bytes(size_t vertices, size_t triangles, int with_normals)
{
    size_t v = sat_mul(vertices, 3 * sizeof(float) * (with_normals ? 2 : 1));
    return isosurf_add_size_sat(v, sat_mul(triangles, 3 * sizeof(uint32_t)));
}

/* Working memory apart from the mesh: every thread's plane buffers, the
 * per-layer counts, offsets, weights and slab bounds here and in the
 * method's context (at most 8 words a layer in all), and what the method
 * allocates afterwards. */
static size_t work_bytes(const slab_method *m, const void *ctx, const isosurf_extract_options *o,
                         size_t layers, size_t plane, int threads, size_t vertices,
                         size_t triangles)
{
    size_t per_thread = isosurf_add_size_sat(
        m->scratch_bytes ? m->scratch_bytes(ctx) : sat_mul(m->scratch_per_plane_sample, plane),
        4096);
    size_t w = isosurf_add_size_sat(sat_mul((size_t)threads, per_thread),
                                    sat_mul(layers + 2, 8 * sizeof(size_t)));
    w = isosurf_add_size_sat(w, m->ctx_size);
    if (m->spare) { /* emit's spare past the mesh (slab.h) */
        size_t sv = 0, st = 0;
        m->spare(ctx, &sv, &st);
        w = isosurf_add_size_sat(w, mesh_bytes(sv, st, 1));
    }
    if (m->after_bytes)
        w = isosurf_add_size_sat(w, m->after_bytes(ctx, o, vertices, triangles));
    return w;
}

static isosurf_status over_limit(isosurf_error *err, size_t need, size_t limit, size_t vertices,
                                 size_t triangles, size_t mesh)
{
    char a[32], b[32], c[32];
    if (mesh == 0)
        return isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                            "extract: the working memory alone needs %s, more than the memory "
                            "limit of %s",
                            isosurf_format_bytes(need, a), isosurf_format_bytes(limit, b));
    return isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                        "extract: the mesh of %zu vertices and %zu triangles needs %s (%s with "
                        "working memory), more than the memory limit of %s",
                        vertices, triangles, isosurf_format_bytes(mesh, c),
                        isosurf_format_bytes(need, a), isosurf_format_bytes(limit, b));
}

/* isosurf__slab_plan over layers [lo, hi) (all of them but for a part):
 * the bounds are layer numbers. */
static size_t part_plan(const double *weight, size_t lo, size_t hi, int threads,
                        double max_share, size_t *bounds)
{
    size_t n = isosurf__slab_plan(weight ? weight + lo : NULL, hi - lo, threads, max_share, bounds);
    for (size_t s = 0; lo && s <= n; s++)
        bounds[s] += lo;
    return n;
}

isosurf_status isosurf__slab_run(const slab_method *m, void *ctx, size_t layers, size_t plane,
                        int with_normals, const extract_call *call, isosurf_mesh *out,
                        isosurf_error *err)
{
    const isosurf_extract_options *options = &call->options;
    isosurf_allocator alloc = isosurf__allocator_resolve(options->allocator);
    int threads = isosurf_thread_count(options->threads);
    size_t *bounds = isosurf__alloc(&alloc, (layers + 1) * sizeof *bounds);
    if (!bounds)
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: cannot allocate %zu layer counts",
                            layers);
    /* A part (isosurf_extract_part, methods.h) emits layers [lo, hi) only,
     * but counts [first, counted): also the layer whose vertex numbers its
     * triangles refer to, the next (cube methods) or the previous (dual
     * methods). Its triangles start at 0 at layer lo, its vertex numbers at
     * layer `first`; the `lead` vertices before lo are not stored. */
    extract_part *part = call->part;
    size_t lo = part ? part->part.z0 : 0, hi = part ? part->part.z1 : layers;
    size_t first = part && part->refers_back && lo > 0 ? lo - 1 : lo;
    size_t counted = part && !part->refers_back && hi < layers ? hi + 1 : hi;
    size_t slabs = part_plan(NULL, first, counted, threads, 0, bounds);
    if ((size_t)threads > slabs)
        threads = (int)(slabs ? slabs : 1);
    isosurf_extract_estimate *estimate = call->estimate;
    size_t limit = estimate ? 0 : options->max_memory;
    size_t work0 = work_bytes(m, ctx, options, layers, plane, threads, 0, 0);
    if (limit && work0 > limit) {
        isosurf__free(&alloc, bounds);
        return over_limit(err, work0, limit, 0, 0, 0);
    }

    isosurf_status st = ISOSURF_OK;
    slab_counts *counts = isosurf__calloc(&alloc, layers + 1, sizeof *counts);
    size_t *voff = isosurf__calloc(&alloc, layers + 1, sizeof *voff);
    size_t *toff = isosurf__calloc(&alloc, layers + 1, sizeof *toff);
    double *weight = isosurf__alloc(&alloc, (layers + 1) * sizeof *weight);
    progress_state prog = {options->progress, options->progress_user, (counted - first) + (hi - lo),
                           0, 0};
    if (!counts || !voff || !toff || !weight) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: cannot allocate %zu layer counts",
                          layers);
        goto done;
    }

    /* Pass 1: count. */
    pass_args pass = {.method = m,
                      .ctx = ctx,
                      .bounds = bounds,
                      .slabs = slabs,
                      .threads = threads,
                      .alloc = &alloc,
                      .progress = &prog,
                      .counts = counts,
                      .vertex_offset = voff,
                      .triangle_offset = toff};
    if (run_pass(&pass)) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: cannot allocate thread scratch");
        goto done;
    }
    if (prog.cancelled) {
        st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled");
        goto done;
    }

    for (size_t k = first; k < counted; k++) {
        voff[k + 1] = voff[k] + counts[k].vertices;
        toff[k + 1] = k < lo ? 0 : toff[k] + counts[k].triangles;
    }
    size_t lead = voff[lo], own = voff[hi] - lead;
    size_t mesh = mesh_bytes(own, toff[hi], with_normals);
    size_t work = work_bytes(m, ctx, options, layers, plane, threads, own, toff[hi]);
    if (estimate) { /* count only: the mesh is not built */
        estimate->vertices = own;
        estimate->triangles = toff[hi];
        estimate->mesh_bytes = mesh;
        estimate->work_bytes = work;
        estimate->total_bytes = isosurf_add_size_sat(mesh, work);
        goto done;
    }
    if (voff[counted] > UINT32_MAX) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                          "extract: the mesh would have %zu vertices, more than the 2^32-1 that "
                          "32-bit indices address",
                          voff[counted]);
        goto done;
    }
    if (limit && isosurf_add_size_sat(mesh, work) > limit) {
        st = over_limit(err, isosurf_add_size_sat(mesh, work), limit, own, toff[hi], mesh);
        goto done;
    }
    /* emit's spare vertices and triangles past the end (slab.h) */
    size_t spare_v = 0, spare_t = 0;
    if (m->spare)
        m->spare(ctx, &spare_v, &spare_t);
    st = isosurf__mesh_alloc_spare(out, own, toff[hi], with_normals, &alloc, spare_v, spare_t, err);
    if (st != ISOSURF_OK)
        goto done;
    /* The mesh has its final size: a stream can place every slab's part. */
    const isosurf_extract_stream *stream = call->slab_stream;
    if (stream) {
        *call->stream_begun = 1;
        if (stream->begin && stream->begin(stream->user, out)) {
            if (stream->abandon)
                stream->abandon(stream->user);
            isosurf_mesh_free(out);
            st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled by the stream");
            goto done;
        }
    }

    /* Pass 2: emit, in slabs of about equal work by pass 1's counts: a
     * layer costs about one unit per vertex and per triangle it writes,
     * plus one per 64 samples of its planes (masks, cell loops). */
    for (size_t k = lo; k < hi; k++)
        weight[k] = (double)counts[k].vertices + (double)counts[k].triangles + (double)plane / 64;
    /* A stream writes a slab's part once it and those before it are done:
     * slabs of at most 1/(8T) of the work let it start sooner. */
    pass.slabs = part_plan(weight, lo, hi, threads, stream ? 1.0 / (8.0 * threads) : 0, bounds);
    /* A dual part's vertex v is stored at v - lead (pass 2 writes only
     * vertices of layers lo.., numbered from `first`). */
    isosurf_mesh shifted = *out;
    if (lead) {
        shifted.positions = out->positions - 3 * lead;
        shifted.normals = out->normals ? out->normals - 3 * lead : NULL;
    }
    if (part)
        part->lead = lead;
    pass.out = lead ? &shifted : out;
    pass.stream = stream && stream->ready ? stream : NULL;
    int failed = run_pass(&pass);
    if (failed || prog.cancelled || pass.changed) {
        if (stream && stream->abandon)
            stream->abandon(stream->user);
        isosurf_mesh_free(out);
        st = failed         ? isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                                           "extract: cannot allocate thread scratch")
             : pass.changed ? isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                           "extract: the volume changed while it was read (the "
                                           "second pass found other crossings than the first "
                                           "counted)")
                            : isosurf__fail(err, ISOSURF_ERR_CANCELLED, "extract: cancelled");
    }

done:
    isosurf__free(&alloc, bounds);
    isosurf__free(&alloc, weight);
    isosurf__free(&alloc, counts);
    isosurf__free(&alloc, voff);
    isosurf__free(&alloc, toff);
    return st;
}
