/*
 * test_mesh_decimate_report.c - isosurf_mesh_decimate's report, threads and
 * progress: the same bytes for 1 to 4 threads (the costing runs in
 * parallel above 65,536 triangles); the report says "target" when the
 * target is reached, "no allowed collapse" when the genus stops it (the
 * gyroid, a surface with many handles, cannot reach 0.1% of its triangles)
 * and "max error" when max_error does; the progress callback is called a
 * bounded number of times with increasing fractions, and cancelling returns
 * ISOSURF_ERR_CANCELLED with the mesh unchanged.
 */
#include "mesh_util.h"

static int same_mesh(const isosurf_mesh *a, const isosurf_mesh *b)
{
    return a->vertex_count == b->vertex_count && a->triangle_count == b->triangle_count &&
           memcmp(a->positions, b->positions, 12 * a->vertex_count) == 0 &&
           memcmp(a->indices, b->indices, 12 * a->triangle_count) == 0;
}

static void test_threads(void)
{
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_GYROID, 64);
    CHECK_MSG(base.triangle_count > 2 * 65536, "gyroid:64 has %zu triangles", base.triangle_count);
    isosurf_mesh ref = {0};
    for (int threads = 1; threads <= 4; threads++) {
        isosurf_mesh m = mesh_copy(&base);
        isosurf_decimate_report rep;
        isosurf_decimate_options o = {.target_ratio = 0.1, .threads = threads, .report = &rep};
        isosurf_error err;
        CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
        CHECK_MSG(rep.stopped == ISOSURF_DECIMATE_STOP_TARGET && rep.triangles == m.triangle_count &&
                  rep.triangles <= rep.target_triangles &&
                  rep.triangles_before == base.triangle_count && rep.collapses > 0,
              "threads %d: report stopped %d, %zu of target %zu", threads, (int)rep.stopped,
              rep.triangles, rep.target_triangles);
        if (threads == 1) {
            ref = m;
            continue;
        }
        CHECK_MSG(same_mesh(&ref, &m), "%d threads differ from one", threads);
        isosurf_mesh_free(&m);
    }
    printf("gyroid:64 %zu -> %zu triangles, same bytes for 1-4 threads\n", base.triangle_count,
           ref.triangle_count);
    isosurf_mesh_free(&ref);
    isosurf_mesh_free(&base);
}

static void test_stops(void)
{
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_GYROID, 32);
    isosurf_mesh_report r0 = mesh_report(&base);
    isosurf_mesh m = mesh_copy(&base);
    isosurf_decimate_report rep;
    isosurf_decimate_options o = {.target_ratio = 0.001, .report = &rep};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    isosurf_mesh_report r = mesh_report(&m);
    printf("gyroid:32 to 0.1%%: %zu -> %zu (target %zu), stopped %d\n", base.triangle_count,
           rep.triangles, rep.target_triangles, (int)rep.stopped);
    CHECK_MSG(rep.stopped == ISOSURF_DECIMATE_STOP_NO_COLLAPSE && rep.triangles > rep.target_triangles &&
              rep.triangles == m.triangle_count && r.euler == r0.euler,
          "short of the target: stopped %d, %zu of %zu, Euler %lld -> %lld", (int)rep.stopped,
          rep.triangles, rep.target_triangles, r0.euler, r.euler);
    isosurf_mesh_free(&m);

    m = mesh_copy(&base);
    o = (isosurf_decimate_options){.target_ratio = 0.01, .max_error = 1e-4, .report = &rep};
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    CHECK_MSG(rep.stopped == ISOSURF_DECIMATE_STOP_MAX_ERROR && rep.triangles > rep.target_triangles,
          "max_error: stopped %d, %zu of %zu", (int)rep.stopped, rep.triangles,
          rep.target_triangles);
    isosurf_mesh_free(&m);

    /* Already under the target: filled all the same. */
    m = mesh_copy(&base);
    o = (isosurf_decimate_options){.target_triangles = base.triangle_count + 5, .report = &rep};
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    CHECK_MSG(rep.stopped == ISOSURF_DECIMATE_STOP_TARGET && rep.collapses == 0 &&
              rep.triangles == base.triangle_count,
          "no work: stopped %d, %zu collapses", (int)rep.stopped, rep.collapses);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&base);
}

typedef struct progress_log {
    int calls, cancel_at;
    double last;
    int increasing;
} progress_log;

static int on_progress(void *user, double f)
{
    progress_log *l = user;
    l->increasing &= f >= l->last && f >= 0 && f <= 1;
    l->last = f;
    return ++l->calls == l->cancel_at;
}

static void test_progress(void)
{
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_TORUS, 96);
    isosurf_mesh m = mesh_copy(&base);
    progress_log log = {.increasing = 1};
    isosurf_decimate_options o = {
        .target_ratio = 0.05, .progress = on_progress, .progress_user = &log};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    printf("progress: %d calls, last %.3f\n", log.calls, log.last);
    CHECK_MSG(log.calls >= 10 && log.calls <= 300 && log.increasing && log.last > 0.9,
          "progress: %d calls, last %g, increasing %d", log.calls, log.last, log.increasing);
    isosurf_mesh_free(&m);

    m = mesh_copy(&base);
    log = (progress_log){.increasing = 1, .cancel_at = 5};
    isosurf_status st = isosurf_mesh_decimate(&m, &o, &err);
    CHECK_MSG(st == ISOSURF_ERR_CANCELLED && log.calls == 5, "cancel: status %d after %d calls",
          (int)st, log.calls);
    CHECK_MSG(same_mesh(&m, &base), "a cancelled decimation changed the mesh");
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&base);
}

int main(void)
{
    test_threads();
    test_stops();
    test_progress();
    return test_finish("test_mesh_decimate_report");
}
