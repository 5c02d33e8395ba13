/*
 * test_mesh_stream.c - writing a mesh while it is extracted.
 *
 * isosurf_extract_stream: `ready` reports ranges that are disjoint, cover
 * the mesh and already hold their final values (copied at the call and
 * compared with the finished mesh), in several parts for mc, mc33 and mt
 * (their slabs) and in one for the others; `begin` can cancel; a cancel
 * after it calls `abandon`.
 * isosurf_mesh_stream: the file is byte for byte the one isosurf_write_mesh
 * gives the finished mesh, for every method, with and without normals, at
 * 1 and 3 threads, empty meshes and meshes mapped to a mirrored world in
 * the hooks included, and with ISOSURF_WRITE_RELEASE_MESH (whose mesh then
 * reads as zeros where its pages went back); the extraction's mesh is the
 * one it gives without a stream. Failures leave the target as it was and no temporary file: a
 * cancelled extraction, a file size limit hit while writing (RLIMIT_FSIZE:
 * "write failed: File too large"), parts never reported, a process killed
 * while it writes (the temporary is an O_TMPFILE); open refuses what it
 * cannot stream (another format, ASCII, a device) and names a folder that
 * does not exist.
 */
#define _GNU_SOURCE /* O_TMPFILE */
#include "extract_util.h"
#include "mesh_formats.h" /* ISOSURF_WRITE_STREAM_SMALL_CHUNKS */

#include <isosurf.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

static isosurf_volume_data field(isosurf_field_kind kind, size_t n)
{
    return make_field(kind, n, 7);
}

static int same_mesh(const isosurf_mesh *a, const isosurf_mesh *b)
{
    if (a->vertex_count != b->vertex_count || a->triangle_count != b->triangle_count ||
        !a->normals != !b->normals)
        return 0;
    size_t v = 3 * a->vertex_count * sizeof(float), t = 3 * a->triangle_count * sizeof(uint32_t);
    return memcmp(a->positions, b->positions, v) == 0 &&
           (!a->normals || memcmp(a->normals, b->normals, v) == 0) &&
           memcmp(a->indices, b->indices, t) == 0;
}

/* Temporary files of the atomic writers left in the test folder. */
static int leftover_temporaries(void)
{
    DIR *d = opendir(test_tmp_dir());
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        n += e->d_name[0] == '.' && strstr(e->d_name, ".tmp") != NULL;
    if (d)
        closedir(d);
    return n;
}

/* Temporaries an earlier run left (one killed, or built with a bug), so that
 * this run counts its own only. */
static void remove_old_temporaries(void)
{
    DIR *d = opendir(test_tmp_dir());
    char path[1400];
    for (struct dirent *e; d && (e = readdir(d));)
        if (e->d_name[0] == '.' && strstr(e->d_name, ".tmp") != NULL &&
            snprintf(path, sizeof path, "%s/%s", test_tmp_dir(), e->d_name) < (int)sizeof path)
            remove(path);
    if (d)
        closedir(d);
}

/* ---- the extraction's side: what the hooks are told -------------------- */

typedef struct recorder {
    int begins, abandons, cancel_at_begin;
    size_t calls, vertices, triangles;
    size_t v_count, t_count;
    float *positions, *normals; /* copies taken at each ready */
    uint32_t *indices;
    unsigned char *v_seen, *t_seen;
    int overlap, out_of_range;
} recorder;

static int rec_begin(void *user, const isosurf_mesh *m)
{
    recorder *r = user;
    r->begins++;
    r->v_count = m->vertex_count;
    r->t_count = m->triangle_count;
    r->positions = calloc(3 * m->vertex_count + 1, sizeof(float));
    r->normals = calloc(3 * m->vertex_count + 1, sizeof(float));
    r->indices = calloc(3 * m->triangle_count + 1, sizeof(uint32_t));
    r->v_seen = calloc(m->vertex_count + 1, 1);
    r->t_seen = calloc(m->triangle_count + 1, 1);
    return r->cancel_at_begin;
}

static void rec_ready(void *user, isosurf_mesh *m, size_t v0, size_t v1, size_t t0, size_t t1)
{
    recorder *r = user;
#ifdef _OPENMP
#pragma omp critical(test_recorder)
#endif
    {
        r->calls++;
        if (v0 > v1 || v1 > r->v_count || t0 > t1 || t1 > r->t_count) {
            r->out_of_range = 1;
        } else {
            for (size_t v = v0; v < v1; v++) {
                r->overlap |= r->v_seen[v];
                r->v_seen[v] = 1;
            }
            for (size_t t = t0; t < t1; t++) {
                r->overlap |= r->t_seen[t];
                r->t_seen[t] = 1;
            }
            r->vertices += v1 - v0;
            r->triangles += t1 - t0;
            memcpy(r->positions + 3 * v0, m->positions + 3 * v0, 3 * (v1 - v0) * sizeof(float));
            if (m->normals)
                memcpy(r->normals + 3 * v0, m->normals + 3 * v0, 3 * (v1 - v0) * sizeof(float));
            memcpy(r->indices + 3 * t0, m->indices + 3 * t0, 3 * (t1 - t0) * sizeof(uint32_t));
        }
    }
}

static void rec_abandon(void *user) { ((recorder *)user)->abandons++; }

static void rec_free(recorder *r)
{
    free(r->positions);
    free(r->normals);
    free(r->indices);
    free(r->v_seen);
    free(r->t_seen);
}

static void check_reports(const isosurf_volume *v, isosurf_method method, unsigned flags,
                          int threads, const char *what)
{
    recorder r = {0};
    isosurf_extract_stream hooks = {rec_begin, rec_ready, rec_abandon, &r};
    isosurf_extract_options o = {0};
    o.method = method;
    o.flags = flags;
    o.threads = threads;
    o.stream = &hooks;
    isosurf_mesh m, plain;
    isosurf_error err;
    CHECK_OK(isosurf_extract(v, 0.0, &o, &m, &err), &err);
    o.stream = NULL;
    CHECK_OK(isosurf_extract(v, 0.0, &o, &plain, &err), &err);
    CHECK_MSG(same_mesh(&m, &plain), "%s: the streamed extraction's mesh differs", what);
    CHECK_MSG(r.begins == 1 && r.abandons == 0, "%s: %d begins, %d abandons", what, r.begins,
              r.abandons);
    CHECK_MSG(!r.out_of_range && !r.overlap, "%s: ranges out of the mesh or overlapping", what);
    CHECK_MSG(r.vertices == m.vertex_count && r.triangles == m.triangle_count,
              "%s: reported %zu of %zu vertices, %zu of %zu triangles", what, r.vertices,
              m.vertex_count, r.triangles, m.triangle_count);
    size_t vb = 3 * m.vertex_count * sizeof(float);
    CHECK_MSG(memcmp(r.positions, m.positions, vb) == 0 &&
                  (!m.normals || memcmp(r.normals, m.normals, vb) == 0) &&
                  memcmp(r.indices, m.indices, 3 * m.triangle_count * sizeof(uint32_t)) == 0,
              "%s: a range changed after it was reported final", what);
    int in_slabs = (method == ISOSURF_METHOD_MC || method == ISOSURF_METHOD_MC33 ||
                    method == ISOSURF_METHOD_MT) &&
                   !(flags & ISOSURF_EXTRACT_CAP);
    if (in_slabs)
        CHECK_MSG(r.calls >= 8, "%s: %zu parts; the slabs should be reported as they finish",
                  what, r.calls);
    else
        CHECK_MSG(r.calls == 1, "%s: %zu parts for a mesh finished at once", what, r.calls);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&plain);
    rec_free(&r);
}

/* Cancels in the emit pass. Run with one thread: the calling thread then
 * reports after every slab and checks before the next, so the cancel always
 * lands while slabs are left (with several, a busy host can let the other
 * threads finish the pass before the caller's thread reports). */
static int cancel_late(void *user, double fraction)
{
    (void)user;
    return fraction > 0.75;
}

static void check_cancels(const isosurf_volume *v)
{
    isosurf_error err;
    isosurf_mesh m;
    recorder r = {0};
    r.cancel_at_begin = 1;
    isosurf_extract_stream hooks = {rec_begin, rec_ready, rec_abandon, &r};
    isosurf_extract_options o = {0};
    o.method = ISOSURF_METHOD_MC;
    o.stream = &hooks;
    isosurf_status st = isosurf_extract(v, 0.0, &o, &m, &err);
    CHECK_MSG(st == ISOSURF_ERR_CANCELLED && r.calls == 0 && r.abandons == 1,
              "begin's refusal: status %d, %zu ready calls, %d abandons", (int)st, r.calls,
              r.abandons);
    CHECK(m.positions == NULL && m.vertex_count == 0);
    CHECK(strcmp(err.message, "extract: cancelled by the stream") == 0);
    rec_free(&r);

    /* Cancelled from the progress callback in the emit pass. */
    memset(&r, 0, sizeof r);
    o.progress = cancel_late;
    o.threads = 1;
    st = isosurf_extract(v, 0.0, &o, &m, &err);
    CHECK_MSG(st == ISOSURF_ERR_CANCELLED && r.begins == 1 && r.abandons == 1,
              "cancel in pass 2: status %d, %d begins, %d abandons", (int)st, r.begins,
              r.abandons);
    rec_free(&r);

    /* The same for sn, whose mesh is handed over whole: no begin at all. */
    memset(&r, 0, sizeof r);
    o.method = ISOSURF_METHOD_SN;
    st = isosurf_extract(v, 0.0, &o, &m, &err);
    CHECK_MSG(st == ISOSURF_ERR_CANCELLED && r.begins == 0 && r.abandons == 0,
              "sn cancelled: status %d, %d begins, %d abandons", (int)st, r.begins, r.abandons);
    rec_free(&r);

    /* The memory estimate tells the stream nothing. */
    memset(&r, 0, sizeof r);
    o.progress = NULL;
    o.method = ISOSURF_METHOD_MC;
    isosurf_extract_estimate e;
    CHECK_OK(isosurf_extract_estimate_memory(v, 0.0, &o, &e, &err), &err);
    CHECK(r.begins == 0 && r.calls == 0);
    rec_free(&r);
}

/* ---- the writer's side: the file ---------------------------------------- */

/* Extracts into `stream_path` through the stream and writes the finished
 * mesh to `whole_path`; the two must be the same bytes. */
static void check_file_chunks(const isosurf_volume *v, double level, isosurf_method method,
                              unsigned flags, int threads, unsigned write_flags, const char *what)
{
    const char *streamed = test_path("streamed.ply"), *whole = test_path("whole.ply");
    isosurf_error err;
    isosurf_mesh_stream *s;
    CHECK_OK(isosurf_mesh_stream_open(streamed, ISOSURF_MESH_FORMAT_AUTO, write_flags, &s, &err),
             &err);
    isosurf_extract_stream hooks = isosurf_mesh_stream_hooks(s);
    isosurf_extract_options o = {0};
    o.method = method;
    o.flags = flags;
    o.threads = threads;
    o.stream = &hooks;
    isosurf_mesh m;
    CHECK_OK(isosurf_extract(v, level, &o, &m, &err), &err);
    CHECK_OK(isosurf_mesh_stream_commit(s, &err), &err);
    if (write_flags & ISOSURF_WRITE_RELEASE_MESH) {
        /* The mesh's pages went back as they were written: most of its
         * indices read as zeros now; the file is made from a mesh kept. */
        size_t zero = 0, n = 3 * m.triangle_count;
        for (size_t i = 0; i < n; i++)
            zero += m.indices[i] == 0;
        CHECK_MSG(zero > n / 2, "%s: %zu of %zu indices released", what, zero, n);
        isosurf_mesh_free(&m);
        o.stream = NULL;
        CHECK_OK(isosurf_extract(v, level, &o, &m, &err), &err);
    }
    CHECK_OK(isosurf_write_mesh(whole, &m, ISOSURF_MESH_FORMAT_PLY, 0, &err), &err);
    CHECK_MSG(test_same_file(streamed, whole),
              "%s%s: the streamed file differs (%zu against %zu bytes)", what,
              write_flags & ISOSURF_WRITE_STREAM_SMALL_CHUNKS ? ", small chunks" : "",
              test_file_size(streamed),
              test_file_size(whole));
    isosurf_mesh_free(&m);
}

/* With the writer's chunks, and with chunks of a few KiB (many chunks,
 * records cut at all offsets, writes while the extraction runs). */
static void check_file(const isosurf_volume *v, double level, isosurf_method method,
                       unsigned flags, int threads, const char *what)
{
    check_file_chunks(v, level, method, flags, threads, 0, what);
    check_file_chunks(v, level, method, flags, threads, ISOSURF_WRITE_STREAM_SMALL_CHUNKS, what);
}

/* Hooks of the caller's own: each part mapped to a mirrored, rotated world
 * before it is handed to the stream, as the CLI does. */
typedef struct world_hooks {
    isosurf_mesh_stream *stream;
    isosurf_world_map map;
} world_hooks;

static int world_begin(void *user, const isosurf_mesh *mesh)
{
    world_hooks *w = user;
    isosurf_mesh named = *mesh;
    named.space = w->map.space;
    return isosurf_mesh_stream_begin(w->stream, &named);
}

static void world_ready(void *user, isosurf_mesh *mesh, size_t v0, size_t v1, size_t t0,
                        size_t t1)
{
    world_hooks *w = user;
    isosurf_world_map_apply(&w->map, mesh, v0, v1, t0, t1);
    isosurf_mesh_stream_ready(w->stream, v0, v1, t0, t1);
}

static void world_abandon(void *user) { isosurf_mesh_stream_abandon(((world_hooks *)user)->stream); }

static void check_world_file(isosurf_volume_data *vol)
{
    /* x and y swapped: a mirror (determinant -1, kept by the RAS -> LPS
     * flip), so the map reverses every winding. */
    vol->space = ISOSURF_SPACE_RAS;
    double d[3][3] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    memcpy(vol->direction, d, sizeof d);
    const char *streamed = test_path("world_streamed.ply"), *whole = test_path("world_whole.ply");
    isosurf_error err;
    world_hooks w;
    CHECK_OK(isosurf_world_map_init(&w.map, vol, ISOSURF_SPACE_LPS, &err), &err);
    CHECK(w.map.moves && w.map.reverse && w.map.space == ISOSURF_SPACE_LPS);
    CHECK_OK(isosurf_mesh_stream_open(streamed, ISOSURF_MESH_FORMAT_PLY, 0, &w.stream, &err),
             &err);
    isosurf_extract_stream hooks = {world_begin, world_ready, world_abandon, &w};
    isosurf_extract_options o = {0};
    o.method = ISOSURF_METHOD_MC33;
    o.threads = 3;
    o.stream = &hooks;
    isosurf_mesh m, plain;
    CHECK_OK(isosurf_extract(&vol->view, 0.0, &o, &m, &err), &err);
    m.space = w.map.space;
    CHECK_OK(isosurf_mesh_stream_commit(w.stream, &err), &err);
    o.stream = NULL;
    CHECK_OK(isosurf_extract(&vol->view, 0.0, &o, &plain, &err), &err);
    CHECK_OK(isosurf_mesh_to_world(&plain, vol, ISOSURF_SPACE_LPS, &err), &err);
    CHECK_MSG(same_mesh(&m, &plain), "world: the parts mapped differ from the mesh mapped");
    CHECK_OK(isosurf_write_mesh(whole, &plain, ISOSURF_MESH_FORMAT_PLY, 0, &err), &err);
    CHECK_MSG(test_same_file(streamed, whole), "world: the streamed file differs");
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&plain);
    vol->space = ISOSURF_SPACE_UNKNOWN;
}

static void check_failures(const isosurf_volume *v)
{
    const char *target = test_path("kept.ply");
    test_write_file(target, "old contents", 12);
    isosurf_error err;
    isosurf_mesh_stream *s;
    isosurf_mesh m;

    /* A cancelled extraction: abandon, then abort. */
    CHECK_OK(isosurf_mesh_stream_open(target, ISOSURF_MESH_FORMAT_PLY, 0, &s, &err), &err);
    isosurf_extract_stream hooks = isosurf_mesh_stream_hooks(s);
    isosurf_extract_options o = {0};
    o.method = ISOSURF_METHOD_MC;
    o.threads = 1;
    o.progress = cancel_late;
    o.stream = &hooks;
    CHECK(isosurf_extract(v, 0.0, &o, &m, &err) == ISOSURF_ERR_CANCELLED);
    isosurf_mesh_stream_abort(s);
    CHECK(test_file_size(target) == 12 && leftover_temporaries() == 0);

    /* Parts never reported: the commit refuses. */
    CHECK_OK(isosurf_mesh_stream_open(target, ISOSURF_MESH_FORMAT_PLY, 0, &s, &err), &err);
    o.progress = NULL;
    o.stream = NULL;
    o.threads = 2;
    CHECK_OK(isosurf_extract(v, 0.0, &o, &m, &err), &err);
    CHECK(isosurf_mesh_stream_begin(s, &m) == 0);
    isosurf_mesh_stream_ready(s, 0, m.vertex_count / 2, 0, m.triangle_count);
    isosurf_status st = isosurf_mesh_stream_commit(s, &err);
    char want[1400];
    snprintf(want, sizeof want,
             "%s: the extraction did not report the whole mesh (%zu of %zu vertices, %zu of %zu "
             "triangles)",
             target, m.vertex_count / 2, m.vertex_count, m.triangle_count, m.triangle_count);
    CHECK_MSG(st == ISOSURF_ERR_INVALID_ARGUMENT && strcmp(err.message, want) == 0,
              "unreported parts: %d '%s'", (int)st, err.message);
    CHECK(test_file_size(target) == 12 && leftover_temporaries() == 0);

    /* The file size limit reached while the writer runs. */
    struct rlimit old;
    getrlimit(RLIMIT_FSIZE, &old);
    struct rlimit low = {1 << 20, old.rlim_max};
    void (*handler)(int) = signal(SIGXFSZ, SIG_IGN);
    CHECK(setrlimit(RLIMIT_FSIZE, &low) == 0);
    CHECK_OK(isosurf_mesh_stream_open(target, ISOSURF_MESH_FORMAT_PLY, 0, &s, &err), &err);
    hooks = isosurf_mesh_stream_hooks(s);
    o.stream = &hooks;
    isosurf_mesh big;
    CHECK_OK(isosurf_extract(v, 0.0, &o, &big, &err), &err);
    st = isosurf_mesh_stream_commit(s, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, handler);
    snprintf(want, sizeof want, "%s: write failed: File too large", target);
    CHECK_MSG(st == ISOSURF_ERR_IO && strcmp(err.message, want) == 0, "size limit: %d '%s'",
              (int)st, err.message);
    CHECK(test_file_size(target) == 12 && leftover_temporaries() == 0);
    isosurf_mesh_free(&big);
    isosurf_mesh_free(&m);

    /* What open refuses. */
    CHECK(isosurf_mesh_stream_open(test_path("m.stl"), ISOSURF_MESH_FORMAT_AUTO, 0, &s, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(s == NULL);
    CHECK(isosurf_mesh_stream_open(target, ISOSURF_MESH_FORMAT_PLY, ISOSURF_WRITE_ASCII, &s,
                                   &err) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(isosurf_mesh_stream_open("/dev/null", ISOSURF_MESH_FORMAT_PLY, 0, &s, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    const char *missing = test_path("no_such_folder/m.ply");
    st = isosurf_mesh_stream_open(missing, ISOSURF_MESH_FORMAT_PLY, 0, &s, &err);
    snprintf(want, sizeof want, "%s: cannot create: No such file or directory", missing);
    CHECK_MSG(st == ISOSURF_ERR_IO && strcmp(err.message, want) == 0, "missing folder: '%s'",
              err.message);
    isosurf_mesh_stream_abort(NULL);
    CHECK(leftover_temporaries() == 0);
}

static int kill_self_late(void *user, double fraction)
{
    (void)user;
    if (fraction > 0.75)
        raise(SIGKILL);
    return 0;
}

/* A process killed while it writes (here in the emit pass, the writer
 * running) leaves the target as it was and, where the folder takes
 * O_TMPFILE, no temporary file: it has no name until the commit. Run
 * before any OpenMP team exists, so the child's fork is safe. */
static void check_killed_writer(void)
{
    int fd = open(test_tmp_dir(), O_TMPFILE | O_WRONLY, 0600);
    if (fd < 0) {
        printf("test_mesh_stream: no O_TMPFILE in %s; the killed-writer check is skipped\n",
               test_tmp_dir());
        return;
    }
    close(fd);
    const char *target = test_path("killed.ply");
    test_write_file(target, "old contents", 12);
    pid_t pid = fork();
    if (pid == 0) {
        isosurf_volume_data g = field(ISOSURF_FIELD_GYROID, 64);
        isosurf_error err;
        isosurf_mesh_stream *s;
        if (isosurf_mesh_stream_open(target, ISOSURF_MESH_FORMAT_PLY,
                                     ISOSURF_WRITE_STREAM_SMALL_CHUNKS, &s, &err))
            _exit(3);
        isosurf_extract_stream hooks = isosurf_mesh_stream_hooks(s);
        isosurf_extract_options o = {0};
        o.method = ISOSURF_METHOD_MC;
        o.threads = 1;
        o.progress = kill_self_late;
        o.stream = &hooks;
        isosurf_mesh m;
        isosurf_extract(&g.view, 0.0, &o, &m, &err);
        _exit(4); /* not reached: killed in the emit pass */
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL, "the child ended with %d",
              status);
    CHECK(test_file_size(target) == 12);
    CHECK_MSG(leftover_temporaries() == 0, "a killed writer left a temporary file");
}

int main(void)
{
    remove_old_temporaries();
    check_killed_writer();
    isosurf_volume_data gyroid = field(ISOSURF_FIELD_GYROID, 40);
    isosurf_volume_data noise = field(ISOSURF_FIELD_NOISE, 24);
    isosurf_volume_data sphere = field(ISOSURF_FIELD_SPHERE, 33);
    const isosurf_method methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33, ISOSURF_METHOD_MT,
                                      ISOSURF_METHOD_SN, ISOSURF_METHOD_DC, ISOSURF_METHOD_MDC};
    char what[128];
    for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++)
        for (int threads = 1; threads <= 3; threads += 2)
            for (int normals = 0; normals < 2; normals++) {
                unsigned flags = normals ? 0 : ISOSURF_EXTRACT_NO_NORMALS;
                snprintf(what, sizeof what, "%s, %d threads, %s",
                         isosurf_method_name(methods[i]), threads,
                         normals ? "normals" : "no normals");
                check_reports(&gyroid.view, methods[i], flags, threads, what);
                check_file(&gyroid.view, 0.0, methods[i], flags, threads, what);
                check_file(&noise.view, 0.0, methods[i], flags, threads, what);
            }
    check_reports(&sphere.view, ISOSURF_METHOD_MC, ISOSURF_EXTRACT_CAP, 2, "mc with a cap");
    check_file(&sphere.view, 0.0, ISOSURF_METHOD_MC33, ISOSURF_EXTRACT_CAP, 2, "mc33 with a cap");
    check_file(&sphere.view, 1e9, ISOSURF_METHOD_MC, 0, 2, "an empty mesh");
    /* A mesh of several of the writer's own chunks (about 18 MB). */
    isosurf_volume_data big = field(ISOSURF_FIELD_GYROID, 160);
    check_file_chunks(&big.view, 0.0, ISOSURF_METHOD_MC, 0, 2, 0, "gyroid 160, normals");
    check_file_chunks(&big.view, 0.0, ISOSURF_METHOD_MC, ISOSURF_EXTRACT_NO_NORMALS, 2, 0,
                      "gyroid 160, no normals");
    check_file_chunks(&big.view, 0.0, ISOSURF_METHOD_MC, 0, 2, ISOSURF_WRITE_RELEASE_MESH,
                      "gyroid 160, normals, released");
    check_file_chunks(&big.view, 0.0, ISOSURF_METHOD_MC33, ISOSURF_EXTRACT_NO_NORMALS, 3,
                      ISOSURF_WRITE_RELEASE_MESH, "gyroid 160, no normals, released");
    isosurf_volume_data_free(&big);
    check_world_file(&gyroid);
    check_cancels(&gyroid.view);
    check_failures(&gyroid.view);
    isosurf_volume_data_free(&gyroid);
    isosurf_volume_data_free(&noise);
    isosurf_volume_data_free(&sphere);
    return test_finish("test_mesh_stream");
}
