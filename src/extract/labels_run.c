/*
 * labels_run.c - isosurf_extract_labels: the padded copy of the labels, the
 * cell layers in slabs on every thread (labels.c), their merge into one mesh
 * in slab order, and the relaxation.
 *
 * Each slab numbers its vertices and triangles locally; the merge shifts them
 * by the counts of the slabs before, and maps a slab's ghost vertices (its
 * copy of the cells of the layer just before it, see labels.h) to the
 * vertices the slab before made for them. A slab makes its vertices and
 * triangles in the order the serial walk does, so the merged mesh is the
 * same bytes for any slab count and any thread count.
 */
#include "labels.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/*
 * Constrained relaxation (Gibson 1998, as sn's): each iteration moves every
 * vertex to the mean of its neighbours along triangle edges (an edge of k
 * triangles counted k times), all from the previous iteration's positions,
 * then clamps it back: a cell vertex into its cell shrunk by
 * ISOSURF_EDGE_MARGIN on each side, a face vertex onto its face (inside the
 * face, shrunk alike), an edge midpoint onto its grid edge. Triangles stay
 * those of the unrelaxed mesh. Works in padded grid coordinates, in double,
 * serially: the same bytes every time. `kind` is c->kind.data.
 */
static int relax(label_ctx *c, float *pos, const uint32_t *tri, size_t nt, unsigned iterations)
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
    const uint8_t *kind = c->kind.data;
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
        for (size_t t = 0; t < nt; t++)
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

/* Row (j, k) of the volume as labels into row; 1 when a u32 label is
 * above INT32_MAX (stored as 0). */
static int read_row(const isosurf_volume *v, size_t j, size_t k, int32_t *row)
{
    const char *p = (const char *)v->data + (ptrdiff_t)j * v->strides[1] +
                    (ptrdiff_t)k * v->strides[2];
    ptrdiff_t s = v->strides[0];
    size_t n = v->dims[0];
    int over = 0;
#define ROW(T)                                                                                     \
    for (size_t i = 0; i < n; i++) {                                                               \
        T x;                                                                                       \
        memcpy(&x, p + (ptrdiff_t)i * s, sizeof x);                                                \
        row[i] = (int32_t)x;                                                                       \
    }
    switch (v->dtype) {
    case ISOSURF_U8: ROW(uint8_t) break;
    case ISOSURF_I8: ROW(int8_t) break;
    case ISOSURF_U16: ROW(uint16_t) break;
    case ISOSURF_I16: ROW(int16_t) break;
    case ISOSURF_U32:
        for (size_t i = 0; i < n; i++) {
            uint32_t x;
            memcpy(&x, p + (ptrdiff_t)i * s, sizeof x);
            over |= x > (uint32_t)INT32_MAX;
            row[i] = x > (uint32_t)INT32_MAX ? 0 : (int32_t)x;
        }
        break;
    default: ROW(int32_t) break;
    }
#undef ROW
    return over;
}

/* The first sample of layer k (volume coordinates) whose u32 label is above
 * INT32_MAX, as (i, j); 0 when none. */
static int over_in_layer(const isosurf_volume *v, size_t k, size_t *at_i, size_t *at_j,
                         uint32_t *raw)
{
    for (size_t j = 0; j < v->dims[1]; j++)
        for (size_t i = 0; i < v->dims[0]; i++) {
            int over = 0;
            (void)read_label(v, i, j, k, &over);
            if (over) {
                memcpy(raw,
                       (const char *)v->data + (ptrdiff_t)i * v->strides[0] +
                           (ptrdiff_t)j * v->strides[1] + (ptrdiff_t)k * v->strides[2],
                       4);
                *at_i = i;
                *at_j = j;
                return 1;
            }
        }
    return 0;
}

/* Copies the labels into the padded grid (its layers in parallel), mapping
 * labels outside the wanted list to the background. */
static isosurf_status fill_padded(int32_t *labels, const size_t padded[3], int32_t background,
                                  const isosurf_volume *v, const isosurf_label_options *o,
                                  const isosurf_allocator *alloc, int threads,
                                  isosurf_error *err)
{
    int32_t *wanted = NULL;
    size_t n_wanted = 0;
    if (o->labels) {
        wanted = isosurf__alloc(alloc, (o->label_count ? o->label_count : 1) * sizeof *wanted);
        ISOSURF_RETURN_IF(!wanted, err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
        memcpy(wanted, o->labels, o->label_count * sizeof *wanted);
        n_wanted = o->label_count;
        qsort(wanted, n_wanted, sizeof *wanted, cmp_i32);
    }
    size_t layer = padded[0] * padded[1];
    ptrdiff_t nk = (ptrdiff_t)padded[2], bad = PTRDIFF_MAX;
    (void)threads;
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
#endif
    for (ptrdiff_t pk = 0; pk < nk; pk++) {
        int32_t *dst = labels + (size_t)pk * layer;
        for (size_t x = 0; x < layer; x++)
            dst[x] = background;
        if (pk == 0 || pk == nk - 1)
            continue;
        size_t k = (size_t)pk - 1;
        int32_t last = background, last_mapped = background;
        int over = 0;
        for (size_t j = 0; j < v->dims[1]; j++) {
            int32_t *row = dst + 1 + padded[0] * (j + 1);
            over |= read_row(v, j, k, row);
            if (!wanted)
                continue;
            for (size_t i = 0; i < v->dims[0]; i++) {
                int32_t l = row[i];
                if (l == background)
                    continue;
                if (l != last) { /* labels come in runs: look each run up once */
                    last = l;
                    last_mapped =
                        bsearch(&l, wanted, n_wanted, sizeof *wanted, cmp_i32) ? l : background;
                }
                row[i] = last_mapped;
            }
        }
        if (over) {
#ifdef _OPENMP
#pragma omp critical
#endif
            if ((ptrdiff_t)k < bad)
                bad = (ptrdiff_t)k;
        }
    }
    isosurf__free(alloc, wanted);
    size_t i, j;
    uint32_t raw;
    if (bad != PTRDIFF_MAX && over_in_layer(v, (size_t)bad, &i, &j, &raw))
        return isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT,
                            "labels: sample (%zu, %zu, %zu) has label %u, above "
                            "the largest supported label 2147483647",
                            i, j, (size_t)bad, raw);
    return ISOSURF_OK;
}

/* The labels of n triangle labels but the background, ascending, each once
 * (a hash set of the distinct ones, then a sort of those), into *found;
 * 0 on no memory. */
static int distinct_labels(const int32_t *tl, size_t n, int32_t background,
                           const isosurf_allocator *alloc, int32_t **found, size_t *count)
{
    size_t cap = 1024, used = 0;
    int32_t *set = NULL, *all = NULL;
    uint8_t *full = NULL;
    int32_t last = background;
    for (size_t x = 0;; x++) {
        if (!set || 2 * used >= cap) { /* (re)build twice as large from the start */
            isosurf__free(alloc, set);
            isosurf__free(alloc, full);
            if (set)
                cap *= 2;
            set = isosurf__alloc(alloc, cap * sizeof *set);
            full = isosurf__calloc(alloc, cap, 1);
            if (!set || !full)
                break;
            used = 0;
            x = 0;
            last = background;
        }
        if (x >= n)
            break;
        int32_t l = tl[x];
        if (l == background || l == last)
            continue;
        last = l;
        size_t h = ((uint32_t)l * 2654435761u) & (cap - 1);
        while (full[h] && set[h] != l)
            h = (h + 1) & (cap - 1);
        if (!full[h]) {
            full[h] = 1;
            set[h] = l;
            used++;
        }
    }
    if (set && full)
        all = isosurf__alloc(alloc, (used ? used : 1) * sizeof *all);
    if (!all) {
        isosurf__free(alloc, set);
        isosurf__free(alloc, full);
        return 0;
    }
    size_t u = 0;
    for (size_t h = 0; h < cap; h++)
        if (full[h])
            all[u++] = set[h];
    qsort(all, u, sizeof *all, cmp_i32);
    isosurf__free(alloc, set);
    isosurf__free(alloc, full);
    *found = all;
    *count = u;
    return 1;
}

/* The labels that have a surface: the union of the slabs' (see label_ctx). */
static isosurf_status list_labels(const label_ctx *sl, size_t n_slabs, int32_t background,
                                  const isosurf_allocator *alloc, isosurf_label_mesh *out,
                                  isosurf_error *err)
{
    size_t n = 0;
    for (size_t s = 0; s < n_slabs; s++)
        n += sl[s].found_count;
    int32_t *all = isosurf__alloc(alloc, (n ? n : 1) * sizeof *all);
    ISOSURF_RETURN_IF(!all, err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
    n = 0;
    for (size_t s = 0; s < n_slabs; s++) {
        if (sl[s].found_count) /* found may be NULL when empty */
            memcpy(all + n, sl[s].found, sl[s].found_count * sizeof *all);
        n += sl[s].found_count;
    }
    int ok = distinct_labels(all, n, background, alloc, &out->labels, &out->label_count);
    isosurf__free(alloc, all);
    ISOSURF_RETURN_IF(!ok, err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
    return ISOSURF_OK;
}

/* Splits the cell layers 0..layers - 1 into at most `want` slabs of about
 * equal work: a layer's weight is the label changes along x in its two
 * sample layers plus a share for its uniform cells. bounds[0..n] (n
 * returned). */
static size_t plan_slabs(const int32_t *labels, const size_t padded[3], size_t want,
                         const isosurf_allocator *alloc, int threads, size_t *bounds)
{
    size_t layers = padded[2] - 1, layer = padded[0] * padded[1];
    if (want > layers)
        want = layers;
    bounds[0] = 0;
    if (want <= 1) {
        bounds[1] = layers;
        return 1;
    }
    double *w = isosurf__alloc(alloc, padded[2] * sizeof *w);
    if (!w) { /* equal layer counts: the output is the same either way */
        for (size_t s = 1; s <= want; s++)
            bounds[s] = layers * s / want;
        return want;
    }
    ptrdiff_t nk = (ptrdiff_t)padded[2];
    (void)threads;
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(static)
#endif
    for (ptrdiff_t k = 0; k < nk; k++) {
        const int32_t *l = labels + (size_t)k * layer;
        size_t changes = 0;
        for (size_t x = 0; x + 1 < layer; x++)
            changes += l[x] != l[x + 1];
        w[k] = (double)changes + (double)layer / 16;
    }
    double total = 0;
    for (size_t k = 0; k < layers; k++)
        total += w[k] + w[k + 1];
    size_t n = 1;
    double acc = 0;
    for (size_t k = 0; k < layers && n < want; k++) {
        acc += w[k] + w[k + 1];
        if (acc >= total * (double)n / (double)want && k + 1 < layers)
            bounds[n++] = k + 1;
    }
    bounds[n] = layers;
    isosurf__free(alloc, w);
    return n;
}

/* Frees a slab's buffers but its list of labels. */
static void free_slab(label_ctx *s)
{
    isosurf__free(s->alloc, s->ring);
    isosurf__free(s->alloc, s->pos.data);
    isosurf__free(s->alloc, s->tri.data);
    isosurf__free(s->alloc, s->triangle_labels.data);
    isosurf__free(s->alloc, s->kind.data);
    s->ring = NULL;
    memset(&s->pos, 0, sizeof s->pos);
    memset(&s->tri, 0, sizeof s->tri);
    memset(&s->triangle_labels, 0, sizeof s->triangle_labels);
    memset(&s->kind, 0, sizeof s->kind);
}

/* Slab s's part of the merged mesh: its own vertices (not its ghosts) at
 * voff[s], its triangles at toff[s] with their vertex numbers made global. */
static void merge_slab(const label_ctx *sl, size_t s, const size_t *voff, const size_t *toff,
                       float *pos, uint8_t *kind, uint32_t *tri, int32_t *tl)
{
    const label_ctx *c = &sl[s];
    size_t own = c->vertices - c->ghosts;
    /* an empty slab's buffers may be NULL, which memcpy may not be given */
    if (own) {
        memcpy(pos + 3 * voff[s], (const float *)c->pos.data + 3 * c->ghosts,
               3 * own * sizeof(float));
        memcpy(kind + voff[s], (const uint8_t *)c->kind.data + c->ghosts, own);
    }
    if (c->tri.count)
        memcpy(tl + 2 * toff[s], c->triangle_labels.data, 2 * c->tri.count * sizeof(int32_t));
    /* ghost g is the slab before's vertex last_layer_start + g (its local
     * numbering, which starts with its own ghosts) */
    uint32_t own_shift = (uint32_t)(voff[s] - c->ghosts);
    uint32_t ghost_shift =
        s ? (uint32_t)(voff[s - 1] + sl[s - 1].last_layer_start - sl[s - 1].ghosts) : 0;
    const uint32_t *src = c->tri.data;
    uint32_t *dst = tri + 3 * toff[s], g = (uint32_t)c->ghosts;
    for (size_t x = 0; x < 3 * c->tri.count; x++)
        dst[x] = src[x] < g ? src[x] + ghost_shift : src[x] + own_shift;
}

/* The slabs' vertex and triangle offsets; 0 when the mesh is too large. */
static int slab_offsets(const label_ctx *sl, size_t n, size_t *voff, size_t *toff)
{
    voff[0] = toff[0] = 0;
    for (size_t s = 0; s < n; s++) {
        voff[s + 1] = voff[s] + (sl[s].vertices - sl[s].ghosts);
        toff[s + 1] = toff[s] + sl[s].tri.count;
    }
    return voff[n] <= UINT32_MAX;
}

#define MAX_SLABS 256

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
    int threads = isosurf_thread_count(o.threads);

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
    int32_t *labels = isosurf__alloc(&alloc, n_pad);
    label_ctx *sl = NULL;
    uint8_t *kind = NULL;
    size_t n_slabs = 0, bounds[MAX_SLABS + 1], voff[MAX_SLABS + 1], toff[MAX_SLABS + 1];
    if (!labels) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "labels: cannot allocate the padded labels of %zu x %zu x %zu samples",
                          v.dims[0], v.dims[1], v.dims[2]);
        goto done;
    }
    c.labels = labels;
    st = fill_padded(labels, c.padded, c.background, &v, &o, &alloc, threads, err);
    if (st != ISOSURF_OK)
        goto done;

    /* two slabs per thread, so uneven ones even out (each costs a ghost layer) */
    size_t want = threads > 1 ? 2 * (size_t)threads : 1;
    n_slabs = plan_slabs(labels, c.padded, want < MAX_SLABS ? want : MAX_SLABS, &alloc, threads,
                         bounds);
    sl = isosurf__calloc(&alloc, n_slabs, sizeof *sl);
    if (!sl) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
        goto done;
    }
    for (size_t s = 0; s < n_slabs; s++)
        sl[s] = c;
    /* each slab's two layers of cell records live while it runs: at most one
     * per thread at a time */
    ptrdiff_t ns = (ptrdiff_t)n_slabs;
    uint8_t *failed = isosurf__calloc(&alloc, n_slabs, 1);
    if (!failed) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
        goto done;
    }
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
#endif
    for (ptrdiff_t s = 0; s < ns; s++) {
        label_ctx *slab = &sl[s];
        slab->ring = isosurf__alloc(&alloc, n_ring);
        if (!slab->ring)
            slab->failed_layer = bounds[s];
        failed[s] = !slab->ring || !isosurf__labels_slab(slab, bounds[s], bounds[s + 1]) ||
                    !distinct_labels(slab->triangle_labels.data, 2 * slab->tri.count,
                                     slab->background, &alloc, &slab->found,
                                     &slab->found_count);
        isosurf__free(&alloc, slab->ring);
        slab->ring = NULL;
    }
    for (size_t s = 0; s < n_slabs && st == ISOSURF_OK; s++) {
        if (sl[s].too_large)
            st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "labels: more than 2^32 - 1 vertices");
        else if (failed[s])
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory at layer %zu",
                              sl[s].failed_layer);
    }
    isosurf__free(&alloc, failed);
    if (st != ISOSURF_OK)
        goto done;
    if (!slab_offsets(sl, n_slabs, voff, toff)) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "labels: more than 2^32 - 1 vertices");
        goto done;
    }
    c.vertices = voff[n_slabs];
    size_t nt = toff[n_slabs];
    st = isosurf_mesh_alloc(&out->mesh, c.vertices, nt, 0, &alloc, err);
    if (st != ISOSURF_OK)
        goto done;
    out->triangle_labels = isosurf__alloc(&alloc, (nt ? nt : 1) * 2 * sizeof(int32_t));
    kind = isosurf__alloc(&alloc, c.vertices ? c.vertices : 1);
    if (!out->triangle_labels || !kind) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory");
        goto done;
    }
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
#endif
    for (ptrdiff_t s = 0; s < ns; s++) {
        merge_slab(sl, (size_t)s, voff, toff, out->mesh.positions, kind, out->mesh.indices,
                   out->triangle_labels);
        free_slab(&sl[s]);
    }
    c.kind.data = kind;
    if (!relax(&c, out->mesh.positions, out->mesh.indices, nt, o.relax_iterations)) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "labels: out of memory for relaxation");
        goto done;
    }
    st = list_labels(sl, n_slabs, c.background, &alloc, out, err);
done:
    if (st != ISOSURF_OK) { /* the mesh's allocator may be unset yet: free with the call's */
        isosurf__free(&alloc, out->triangle_labels);
        isosurf__free(&alloc, out->labels);
        isosurf_mesh_free(&out->mesh);
        memset(out, 0, sizeof *out);
    }
    for (size_t s = 0; sl && s < n_slabs; s++) {
        free_slab(&sl[s]);
        isosurf__free(&alloc, sl[s].found);
    }
    isosurf__free(&alloc, sl);
    isosurf__free(&alloc, kind);
    isosurf__free(&alloc, labels);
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
