/*
 * test_concurrency.c - the library is reentrant (isosurf.h: no global
 * mutable state): 4 POSIX threads run whole pipelines at once through the
 * public API - generate a field, write it as a volume file, read it back,
 * extract with every method (some with 2 OpenMP threads inside), write the
 * mesh, read the mesh file back - each on its own files, and every result
 * must be byte-identical to the same job run alone beforehand.
 */
#include "extract_util.h"
#include "test_util.h"

#include <pthread.h>
#include <string.h>

#define WORKERS 4
#define ROUNDS 3

typedef struct job {
    isosurf_field_kind field;
    size_t n;
    isosurf_method method;
    int threads;
    const char *volume_ext, *mesh_ext;
} job;

static const job jobs[] = {
    {ISOSURF_FIELD_SPHERE, 24, ISOSURF_METHOD_MC, 1, "nrrd", "ply"},
    {ISOSURF_FIELD_GYROID, 20, ISOSURF_METHOD_MC33, 2, "nii.gz", "stl"},
    {ISOSURF_FIELD_TORUS, 22, ISOSURF_METHOD_SN, 1, "npy", "obj"},
    {ISOSURF_FIELD_METABALLS, 20, ISOSURF_METHOD_MT, 2, "nii", "ply"},
    {ISOSURF_FIELD_NOISE, 18, ISOSURF_METHOD_MC33, 1, "nrrd", "obj"},
};
#define JOB_COUNT (sizeof jobs / sizeof jobs[0])

/* What a job produces: the extracted mesh and the mesh file read back. */
typedef struct result {
    isosurf_mesh mesh, reread;
    int ok;
} result;

static const char *tmp_dir; /* set once before the threads start */

/* Runs job j with files tagged `tag`; the result's meshes are the caller's. */
static void run_job(const job *j, int tag, result *r, unsigned char **mesh_file, size_t *mesh_size)
{
    memset(r, 0, sizeof *r);
    /* (test_path's rotating buffers are not thread safe) */
    char vfull[1200], mfull[1200];
    snprintf(vfull, sizeof vfull, "%s/vol_%d.%s", tmp_dir, tag, j->volume_ext);
    snprintf(mfull, sizeof mfull, "%s/mesh_%d.%s", tmp_dir, tag, j->mesh_ext);
    isosurf_error err;
    isosurf_volume_data field, read;
    if (isosurf_field_generate(j->field, j->n, 7, &field, NULL, &err) != ISOSURF_OK)
        return;
    int ok =
        isosurf_write_volume(vfull, &field.view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err) == ISOSURF_OK;
    isosurf_volume_data_free(&field);
    if (!ok || isosurf_read_volume(vfull, NULL, &read, &err) != ISOSURF_OK)
        return;
    double level = isosurf_field_get_info(j->field)->level;
    isosurf_extract_options o = {.method = j->method, .threads = j->threads};
    ok = isosurf_extract(&read.view, level, &o, &r->mesh, &err) == ISOSURF_OK;
    isosurf_volume_data_free(&read);
    ok = ok && isosurf_write_mesh(mfull, &r->mesh, ISOSURF_MESH_FORMAT_AUTO, 0, &err) == ISOSURF_OK;
    ok = ok &&
         isosurf_read_mesh(mfull, ISOSURF_MESH_FORMAT_AUTO, NULL, &r->reread, &err) == ISOSURF_OK;
    ok = ok && (*mesh_file = test_read_file(mfull, mesh_size)) != NULL;
    if (!ok)
        fprintf(stderr, "job %d: %s\n", tag, err.message);
    r->ok = ok;
}

static result reference[JOB_COUNT];
static unsigned char *reference_file[JOB_COUNT];
static size_t reference_size[JOB_COUNT];

typedef struct worker {
    int id;
    int mismatches, failures, runs;
} worker;

static void *worker_main(void *arg)
{
    worker *w = arg;
    for (int round = 0; round < ROUNDS; round++)
        for (size_t k = 0; k < JOB_COUNT; k++) {
            /* Workers start at different jobs so that different methods and
             * formats overlap in time. */
            size_t ji = (k + (size_t)w->id) % JOB_COUNT;
            result r;
            unsigned char *file = NULL;
            size_t size = 0;
            run_job(&jobs[ji], 100 + w->id * 1000 + round * 100 + (int)ji, &r, &file, &size);
            w->runs++;
            if (!r.ok)
                w->failures++;
            else if (!meshes_identical(&r.mesh, &reference[ji].mesh) ||
                     !meshes_identical(&r.reread, &reference[ji].reread) ||
                     size != reference_size[ji] || memcmp(file, reference_file[ji], size) != 0)
                w->mismatches++;
            isosurf_mesh_free(&r.mesh);
            isosurf_mesh_free(&r.reread);
            free(file);
        }
    return NULL;
}

int main(void)
{
    tmp_dir = test_tmp_dir();
    for (size_t j = 0; j < JOB_COUNT; j++) {
        run_job(&jobs[j], (int)j, &reference[j], &reference_file[j], &reference_size[j]);
        CHECK_MSG(reference[j].ok && reference[j].mesh.triangle_count > 0, "reference job %zu", j);
    }
    pthread_t t[WORKERS];
    worker w[WORKERS];
    for (int i = 0; i < WORKERS; i++) {
        w[i] = (worker){.id = i};
        CHECK(pthread_create(&t[i], NULL, worker_main, &w[i]) == 0);
    }
    for (int i = 0; i < WORKERS; i++) {
        CHECK(pthread_join(t[i], NULL) == 0);
        CHECK_MSG(w[i].runs == ROUNDS * (int)JOB_COUNT, "worker %d ran %d jobs", i, w[i].runs);
        CHECK_MSG(w[i].failures == 0, "worker %d: %d jobs failed", i, w[i].failures);
        CHECK_MSG(w[i].mismatches == 0, "worker %d: %d results differ from the serial ones", i,
                  w[i].mismatches);
    }
    for (size_t j = 0; j < JOB_COUNT; j++) {
        isosurf_mesh_free(&reference[j].mesh);
        isosurf_mesh_free(&reference[j].reread);
        free(reference_file[j]);
    }
    return test_finish("test_concurrency");
}
