/*
 * test_extract_memory.c - the memory estimate and limit (issue 7):
 *   - isosurf_extract_estimate_memory gives exactly the vertex and triangle
 *     counts isosurf_extract returns, and the mesh's exact byte size, for
 *     every method, with and without normals, for several thread counts;
 *   - its total is an upper bound: a size-tracking allocator sees the peak
 *     of live bytes during the real extraction stay at or below it (sn with
 *     relaxation included);
 *   - max_memory: one byte below the total fails with TOO_LARGE and a message
 *     naming the counts and the limit, before any mesh is allocated; the
 *     total itself succeeds; a limit below the working memory fails before
 *     the count pass;
 *   - the estimate under a failing allocator (every k-th allocation): NO_MEMORY,
 *     nothing leaked;
 *   - grids without cells and one-sided levels estimate an empty mesh;
 *   - more than 2^32 - 1 vertices: counted exactly, refused before the mesh.
 */
#include "extract_util.h"
#include "test_alloc.h"
#include "test_util.h"

#include <stdatomic.h>
#include <string.h>

/* An allocator that records each block's size in a header and tracks the
 * peak of live bytes (thread safe). */
typedef struct peak_alloc {
    atomic_size_t live, peak;
    atomic_long blocks;
} peak_alloc;

#define PEAK_HEADER 16

static void *peak_alloc_fn(void *user, size_t size)
{
    peak_alloc *p = user;
    unsigned char *b = malloc(size + PEAK_HEADER);
    if (!b)
        return NULL;
    memcpy(b, &size, sizeof size);
    size_t now = atomic_fetch_add(&p->live, size) + size;
    size_t old = atomic_load(&p->peak);
    while (now > old && !atomic_compare_exchange_weak(&p->peak, &old, now))
        ;
    atomic_fetch_add(&p->blocks, 1);
    return b + PEAK_HEADER;
}

static void peak_free_fn(void *user, void *ptr)
{
    peak_alloc *p = user;
    if (!ptr)
        return;
    unsigned char *b = (unsigned char *)ptr - PEAK_HEADER;
    size_t size;
    memcpy(&size, b, sizeof size);
    atomic_fetch_sub(&p->live, size);
    atomic_fetch_sub(&p->blocks, 1);
    free(b);
}

static const isosurf_method all_methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33,
                                             ISOSURF_METHOD_SN, ISOSURF_METHOD_MT};
#define METHOD_COUNT (sizeof all_methods / sizeof all_methods[0])

static void check_estimate_exact(const isosurf_volume *v, double level, isosurf_method method,
                                 unsigned flags, int threads, unsigned relax, const char *what)
{
    const char *name = isosurf_method_name(method);
    isosurf_extract_options o = {
        .method = method, .flags = flags, .threads = threads, .sn.relax_iterations = relax};
    isosurf_extract_estimate e;
    isosurf_error err;
    CHECK_OK(isosurf_extract_estimate_memory(v, level, &o, &e, &err), &err);

    peak_alloc p = {0};
    isosurf_allocator a = {peak_alloc_fn, peak_free_fn, &p};
    o.allocator = &a;
    isosurf_mesh m;
    CHECK_OK(isosurf_extract(v, level, &o, &m, &err), &err);
    size_t normals = (flags & ISOSURF_EXTRACT_NO_NORMALS) ? 0 : 1;
    size_t mesh = m.vertex_count * 12 * (1 + normals) + m.triangle_count * 12;
    CHECK_MSG(e.vertices == m.vertex_count && e.triangles == m.triangle_count,
              "%s %s: estimate %zu/%zu, extraction %zu/%zu", what, name, e.vertices, e.triangles,
              m.vertex_count, m.triangle_count);
    CHECK_MSG(e.mesh_bytes == mesh, "%s %s: mesh_bytes %zu, want %zu", what, name, e.mesh_bytes,
              mesh);
    CHECK(e.total_bytes == e.mesh_bytes + e.work_bytes);
    CHECK_MSG(atomic_load(&p.peak) <= e.total_bytes,
              "%s %s (threads %d, relax %u): peak %zu bytes above the estimate %zu", what, name,
              threads, relax, (size_t)atomic_load(&p.peak), e.total_bytes);
    CHECK(m.triangle_count > 0);
    isosurf_mesh_free(&m);
    CHECK(atomic_load(&p.live) == 0 && atomic_load(&p.blocks) == 0);

    /* The limit: the total succeeds, one byte less fails before the mesh. */
    o.allocator = NULL;
    o.max_memory = e.total_bytes;
    CHECK_OK(isosurf_extract(v, level, &o, &m, &err), &err);
    isosurf_mesh_free(&m);
    o.max_memory = e.total_bytes - 1;
    test_alloc c = {.budget = -1};
    isosurf_allocator ca = test_alloc_allocator(&c);
    o.allocator = &ca;
    isosurf_status st = isosurf_extract(v, level, &o, &m, &err);
    CHECK_MSG(st == ISOSURF_ERR_TOO_LARGE, "%s %s: limit - 1 gave %d", what, name, (int)st);
    char want[128];
    snprintf(want, sizeof want, "the mesh of %zu vertices and %zu triangles needs", e.vertices,
             e.triangles);
    CHECK_MSG(strstr(err.message, want) && strstr(err.message, "more than the memory limit of"),
              "%s %s: message '%s'", what, name, err.message);
    CHECK(m.positions == NULL && c.live == 0);
    /* No block as large as the mesh's positions was requested. */
    CHECK(c.allocs < 64);
}

static void check_limits_and_empty(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 20, 0);
    isosurf_extract_options o = {.method = ISOSURF_METHOD_MC, .max_memory = 100};
    isosurf_mesh m;
    isosurf_error err;
    CHECK(isosurf_extract(&f.view, 0.0, &o, &m, &err) == ISOSURF_ERR_TOO_LARGE);
    CHECK_MSG(strstr(err.message, "extract: the working memory alone needs") &&
                  strstr(err.message, "more than the memory limit of 100 bytes"),
              "message '%s'", err.message);

    /* One-sided level, and grids without cells: an empty estimate. */
    isosurf_extract_estimate e;
    CHECK_OK(isosurf_extract_estimate_memory(&f.view, 5.0, NULL, &e, &err), &err);
    CHECK(e.vertices == 0 && e.triangles == 0 && e.mesh_bytes == 0);
    isosurf_volume slice = f.view;
    slice.dims[2] = 1;
    CHECK_OK(isosurf_extract_estimate_memory(&slice, 0.0, NULL, &e, &err), &err);
    CHECK(e.vertices == 0 && e.triangles == 0 && e.total_bytes == 0);
    /* The estimate ignores max_memory; contract errors are those of extract. */
    o.max_memory = 1;
    CHECK_OK(isosurf_extract_estimate_memory(&f.view, 0.0, &o, &e, &err), &err);
    CHECK(e.triangles > 0);
    CHECK(isosurf_extract_estimate_memory(&f.view, NAN, NULL, &e, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    isosurf_volume_data_free(&f);
}

static void check_estimate_allocation_failures(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_TORUS, 16, 0);
    for (size_t mi = 0; mi < METHOD_COUNT; mi++) {
        int succeeded = 0;
        for (long budget = 0; budget < 200 && !succeeded; budget++) {
            test_alloc c = {.budget = budget};
            isosurf_allocator a = test_alloc_allocator(&c);
            isosurf_extract_options o = {
                .method = all_methods[mi], .threads = 2, .allocator = &a, .sn.relax_iterations = 2};
            isosurf_extract_estimate e;
            isosurf_error err;
            isosurf_status st = isosurf_extract_estimate_memory(&f.view, 0.0, &o, &e, &err);
            if (st == ISOSURF_OK)
                succeeded = 1;
            else
                CHECK_MSG(st == ISOSURF_ERR_NO_MEMORY, "budget %ld: %s", budget, err.message);
            CHECK_MSG(c.live == 0, "budget %ld: %ld blocks leaked", budget, (long)c.live);
        }
        CHECK(succeeded);
    }
    isosurf_volume_data_free(&f);
}

/*
 * More than 2^32 - 1 vertices: a 3-D checkerboard of 0 and 255 crosses the
 * level on every grid edge, so mc gives exactly one vertex per edge,
 * 3 n^2 (n - 1) for n^3 samples: 4.3e9 for n = 1130. The volume is a view
 * whose z stride equals its y stride over a 2n x n plane (sample (i, j, k) =
 * plane[i + (j + k) n] = (i + j + k) & 1), so it takes 2.5 MB. The estimate
 * reports the exact count; extract fails with TOO_LARGE after the count
 * pass, before it allocates the 100 GB mesh. About a second of counting in
 * an optimised build; left out under the sanitizers (Debug, -O0), where
 * the same code runs on the smaller grids above.
 */
static void check_too_many_vertices(void)
{
#if defined(__SANITIZE_ADDRESS__)
    printf("too-many-vertices case skipped under AddressSanitizer\n");
#else
    const size_t n = 1130;
    unsigned char *plane = malloc(2 * n * n);
    CHECK(plane != NULL);
    if (!plane)
        return;
    for (size_t j = 0; j < 2 * n; j++)
        for (size_t i = 0; i < n; i++)
            plane[i + j * n] = (unsigned char)(((i + j) & 1) * 255);
    isosurf_volume v;
    isosurf_volume_init(&v, plane, ISOSURF_U8, n, n, n);
    v.strides[0] = 1;
    v.strides[1] = v.strides[2] = (ptrdiff_t)n;
    isosurf_extract_options o = {.method = ISOSURF_METHOD_MC};
    isosurf_extract_estimate e;
    isosurf_error err;
    CHECK_OK(isosurf_extract_estimate_memory(&v, 100.0, &o, &e, &err), &err);
    size_t edges = 3 * n * n * (n - 1);
    CHECK_MSG(e.vertices == edges && e.vertices > UINT32_MAX, "%zu vertices, want %zu",
              e.vertices, edges);
    test_alloc c = {.budget = -1};
    isosurf_allocator a = test_alloc_allocator(&c);
    o.allocator = &a;
    isosurf_mesh m;
    CHECK(isosurf_extract(&v, 100.0, &o, &m, &err) == ISOSURF_ERR_TOO_LARGE);
    char want[160];
    snprintf(want, sizeof want,
             "extract: the mesh would have %zu vertices, more than the 2^32-1 that 32-bit "
             "indices address",
             edges);
    CHECK_MSG(strcmp(err.message, want) == 0, "message '%s'", err.message);
    CHECK(m.positions == NULL && c.live == 0 && c.allocs < 64);
    free(plane);
#endif
}

/* The byte counts of the memory-limit messages (isosurf_format_bytes). */
static void check_format_bytes(void)
{
    static const struct {
        size_t bytes;
        const char *text;
    } cases[] = {{0, "0 bytes"},          {1023, "1023 bytes"},       {1024, "1.0 KiB"},
                 {1536, "1.5 KiB"},       {100u << 20, "100.0 MiB"}, {(size_t)3 << 30, "3.0 GiB"},
                 {SIZE_MAX, "16.0 EiB"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char buf[32];
        const char *got = isosurf_format_bytes(cases[i].bytes, buf);
        CHECK_MSG(got == buf && strcmp(buf, cases[i].text) == 0, "%zu: '%s', want '%s'",
                  cases[i].bytes, buf, cases[i].text);
    }
}

int main(void)
{
    check_format_bytes();
    isosurf_volume_data sphere = make_field(ISOSURF_FIELD_SPHERE, 24, 0);
    isosurf_volume_data gyroid = make_field(ISOSURF_FIELD_GYROID, 20, 0);
    for (size_t mi = 0; mi < METHOD_COUNT; mi++)
        for (int threads = 1; threads <= 3; threads++) {
            check_estimate_exact(&sphere.view, 0.0, all_methods[mi], 0, threads, 0, "sphere");
            check_estimate_exact(&gyroid.view, 0.0, all_methods[mi], ISOSURF_EXTRACT_NO_NORMALS,
                                 threads, 0, "gyroid");
        }
    for (int threads = 1; threads <= 2; threads++)
        check_estimate_exact(&gyroid.view, 0.1, ISOSURF_METHOD_SN, 0, threads, 3, "gyroid relax");
    isosurf_volume_data_free(&sphere);
    isosurf_volume_data_free(&gyroid);
    check_limits_and_empty();
    check_estimate_allocation_failures();
    check_too_many_vertices();
    return test_finish("test_extract_memory");
}
