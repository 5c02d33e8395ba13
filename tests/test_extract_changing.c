/*
 * test_extract_changing.c - a volume that changes between the extraction's
 * count pass and its emit pass (a mapped file rewritten in place, a numpy
 * array written by another thread) must fail with "the volume changed while
 * it was read", never write past the mesh pass 1 sized (run under
 * ISOSURF_SANITIZE: ASan sees any such write), for every method, whole and
 * in parts, with and without a stream. The change is made deterministic by
 * the progress callback: with one thread its first call at or past half
 * way comes after the last layer was counted and before the first is
 * emitted (slab.c's progress over both passes).
 */
#include "test_util.h"

#include <stdint.h>
#include <string.h>

#define N 40

enum change { CHANGE_NONE, CHANGE_NOISE, CHANGE_FLAT, CHANGE_TOP, CHANGE_SAME_SIGN };
static const char *const change_names[] = {"none", "noise everywhere", "flat (no crossing)",
                                           "noise in the top planes", "same signs"};

typedef struct changing {
    float data[N * N * N];
    enum change change;
    int changed; /* the change was made */
    int planes;  /* the view's planes (a part's window) */
} changing;

static uint64_t rng(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* A gyroid: every layer has triangles, the last ones too. */
static void fill_gyroid(changing *c)
{
    for (int z = 0; z < N; z++)
        for (int y = 0; y < N; y++)
            for (int x = 0; x < N; x++) {
                double a = 0.37 * x + 0.1, b = 0.37 * y + 0.2, d = 0.37 * z + 0.3;
                c->data[(z * N + y) * N + x] =
                    (float)(sin(a) * cos(b) + sin(b) * cos(d) + sin(d) * cos(a));
            }
}

static void apply(changing *c)
{
    uint64_t s = 0x9e3779b97f4a7c15u;
    size_t plane = (size_t)N * N, n = plane * (size_t)c->planes;
    size_t from = c->change == CHANGE_TOP ? n - 3 * plane : 0;
    for (size_t i = from; i < n; i++) {
        switch (c->change) {
        case CHANGE_NOISE:
        case CHANGE_TOP:
            c->data[i] = (rng(&s) & 1) ? 1.0f : -1.0f;
            break;
        case CHANGE_FLAT:
            c->data[i] = 5.0f;
            break;
        case CHANGE_SAME_SIGN: /* other values, the same sides: counts hold */
            c->data[i] = c->data[i] > 0 ? c->data[i] * 2.0f : c->data[i] * 0.5f;
            break;
        default:
            break;
        }
    }
}

static int progress(void *user, double fraction)
{
    changing *c = user;
    if (!c->changed && fraction >= 0.5) {
        apply(c);
        c->changed = 1;
    }
    return 0;
}

typedef struct stream_log {
    size_t begun, ready, abandoned;
} stream_log;

static int on_begin(void *user, const isosurf_mesh *m)
{
    stream_log *l = user;
    (void)m;
    l->begun++;
    return 0;
}

static void on_ready(void *user, isosurf_mesh *m, size_t v0, size_t v1, size_t t0,
                     size_t t1)
{
    stream_log *l = user;
    (void)m, (void)v0, (void)v1, (void)t0, (void)t1;
    l->ready++;
}

static void on_abandon(void *user)
{
    stream_log *l = user;
    l->abandoned++;
}

static isosurf_volume view_of(changing *c, size_t planes)
{
    isosurf_volume v;
    isosurf_volume_init(&v, c->data, ISOSURF_F32, N, N, planes);
    return v;
}

static int indices_in_range(const isosurf_mesh *m)
{
    for (size_t t = 0; t < 3 * m->triangle_count; t++)
        if (m->indices[t] >= m->vertex_count) {
            fprintf(stderr, "index %zu of %zu: %u, %zu vertices\n", t, 3 * m->triangle_count,
                    m->indices[t], m->vertex_count);
            return 0;
        }
    return 1;
}

static changing vol; /* 256 KiB: not on the stack */

/* One extraction with the change made between the passes; `part` 1: the
 * layers [10, 30) of the grid as isosurf_extract_part. */
static void run(isosurf_method method, enum change change, int threads, int with_stream,
                int part)
{
    fill_gyroid(&vol);
    vol.change = change;
    vol.changed = 0;
    vol.planes = N;
    isosurf_extract_options o = {0};
    o.method = method;
    o.threads = threads;
    o.progress = progress;
    o.progress_user = &vol;
    stream_log log = {0, 0, 0};
    isosurf_extract_stream stream = {0};
    if (with_stream) {
        stream.begin = on_begin;
        stream.ready = on_ready;
        stream.abandon = on_abandon;
        stream.user = &log;
        o.stream = &stream;
    }
    isosurf_mesh m;
    isosurf_error err = {0};
    isosurf_status st;
    isosurf_volume v;
    if (part) {
        isosurf_part p = {N, 0, 10, 30, 0};
        size_t p0, p1;
        CHECK_OK(isosurf_part_planes(method, &p, &p0, &p1, &err), &err);
        p.view_z = p0;
        /* the window's planes start at the buffer's start */
        memmove(vol.data, vol.data + p0 * N * N, (p1 - p0) * N * N * sizeof(float));
        vol.planes = (int)(p1 - p0);
        v = view_of(&vol, p1 - p0);
        st = isosurf_extract_part(&v, 0.0, &o, &p, &m, &err);
    } else {
        v = view_of(&vol, N);
        st = isosurf_extract(&v, 0.0, &o, &m, &err);
    }
    const char *name = isosurf_method_name(method);
    const char *what = change_names[change];
    if (change == CHANGE_NONE || change == CHANGE_SAME_SIGN) {
        CHECK_MSG(st == ISOSURF_OK, "%s, %s, %d threads%s%s: %s", name, what, threads,
                  with_stream ? ", stream" : "", part ? ", part" : "", err.message);
        CHECK_MSG(st != ISOSURF_OK || m.triangle_count > 100, "%s: %zu triangles", name,
                  m.triangle_count);
        /* a dual part's triangles also refer to the layer before it */
        CHECK(st != ISOSURF_OK || part || indices_in_range(&m));
    } else if (threads == 1) {
        CHECK(vol.changed);
        CHECK_MSG(st == ISOSURF_ERR_FORMAT && strstr(err.message, "changed while it was read"),
                  "%s, %s%s%s: status %d, %s", name, what, with_stream ? ", stream" : "",
                  part ? ", part" : "", (int)st, err.message);
        CHECK(m.positions == NULL && m.indices == NULL && m.triangle_count == 0);
        /* begun: abandoned (the slabs before the change were handed out);
         * else never told of a mesh */
        if (with_stream)
            CHECK_MSG(log.begun ? log.abandoned == 1 : log.ready == 0 && !log.abandoned,
                      "%s, %s: %zu begins, %zu abandons, %zu ready", name, what, log.begun,
                      log.abandoned, log.ready);
    } else {
        /* which slabs see the change depends on timing; either way no
         * write past the mesh, and a mesh that is returned is one */
        CHECK_MSG(st == ISOSURF_OK || strstr(err.message, "changed while it was read"),
                  "%s, %s, %d threads: %s", name, what, threads, err.message);
        CHECK_MSG(st != ISOSURF_OK || indices_in_range(&m), "%s, %s, %d threads", name, what,
                  threads);
    }
    isosurf_mesh_free(&m);
}

int main(void)
{
    const isosurf_method methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33, ISOSURF_METHOD_MT,
                                      ISOSURF_METHOD_SN, ISOSURF_METHOD_DC,
                                      ISOSURF_METHOD_MDC};
    for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++) {
        for (int c = CHANGE_NONE; c <= CHANGE_SAME_SIGN; c++) {
            run(methods[i], (enum change)c, 1, 0, 0);
            run(methods[i], (enum change)c, 4, 0, 0);
        }
        run(methods[i], CHANGE_NOISE, 1, 1, 0);
        run(methods[i], CHANGE_TOP, 1, 1, 0);
        run(methods[i], CHANGE_NONE, 1, 0, 1);
        run(methods[i], CHANGE_NOISE, 1, 0, 1);
        run(methods[i], CHANGE_TOP, 1, 0, 1);
        run(methods[i], CHANGE_FLAT, 1, 0, 1);
    }
    printf("test_extract_changing: %d checks, %d failures\n", test_checks, test_failures);
    return test_failures ? 1 : 0;
}
