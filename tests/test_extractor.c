/*
 * test_extractor.c - isosurf_extractor: every level's mesh is byte-identical
 * with isosurf_extract's (methods mc, mc33, sn, mt, dc; levels below, inside
 * and above the range, in any order, again after others), per-call options
 * replace the extractor's, several threads may extract from one extractor
 * at once, and the contract errors.
 */
#include "extract_util.h"

#include <pthread.h>
#include <string.h>

static int same_as_extract(const isosurf_extractor *x, const isosurf_volume *v, double level,
                           const isosurf_extract_options *o)
{
    isosurf_mesh a, b;
    isosurf_error err = {0};
    isosurf_status sa = o ? isosurf_extractor_extract_with(x, level, o, &a, &err)
                          : isosurf_extractor_extract(x, level, &a, &err);
    isosurf_status sb = isosurf_extract(v, level, o, &b, &err);
    int same = sa == ISOSURF_OK && sb == ISOSURF_OK && meshes_identical(&a, &b);
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);
    return same;
}

typedef struct {
    const isosurf_extractor *x;
    const isosurf_volume *v;
    double level;
    int same;
} job;

static void *run_job(void *p)
{
    job *j = p;
    j->same = same_as_extract(j->x, j->v, j->level, NULL);
    return NULL;
}

int main(void)
{
    const isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_GYROID,
                                        ISOSURF_FIELD_NOISE};
    const isosurf_method methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33, ISOSURF_METHOD_SN,
                                      ISOSURF_METHOD_MT, ISOSURF_METHOD_DC};
    for (size_t f = 0; f < sizeof kinds / sizeof kinds[0]; f++) {
        isosurf_volume_data d;
        isosurf_error err = {0};
        CHECK_OK(isosurf_field_generate(kinds[f], 70, 7, &d, NULL, &err), &err);
        isosurf_extractor *x = NULL;
        isosurf_extract_options eo = {.threads = 2};
        CHECK_OK(isosurf_extractor_new(&d.view, &eo, &x, &err), &err);
        double lo, hi;
        isosurf_extractor_range(x, &lo, &hi);
        CHECK(lo < hi);
        /* below, the middle first, then the others (a slider's order), and
         * the first again */
        const double t[] = {0.5, 0.9, 0.1, -0.2, 1.3, 0.5};
        for (size_t l = 0; l < sizeof t / sizeof t[0]; l++) {
            double level = lo + t[l] * (hi - lo);
            CHECK_MSG(same_as_extract(x, &d.view, level, NULL), "field %zu level %g", f, level);
            for (size_t m = 0; m < sizeof methods / sizeof methods[0]; m++) {
                isosurf_extract_options o = {.method = methods[m], .threads = 1 + (int)(l % 2)};
                o.flags = l == 2 ? ISOSURF_EXTRACT_NO_NORMALS : 0;
                CHECK_MSG(same_as_extract(x, &d.view, level, &o), "field %zu method %s level %g",
                          f, isosurf_method_name(methods[m]), level);
            }
        }
        /* several threads on one extractor */
        job jobs[4];
        pthread_t th[4];
        for (int i = 0; i < 4; i++) {
            jobs[i] = (job){x, &d.view, lo + (0.2 + 0.15 * i) * (hi - lo), 0};
            CHECK(pthread_create(&th[i], NULL, run_job, &jobs[i]) == 0);
        }
        for (int i = 0; i < 4; i++) {
            pthread_join(th[i], NULL);
            CHECK_MSG(jobs[i].same, "thread %d", i);
        }
        /* the extractor's own options (NO_NORMALS) are used by _extract */
        isosurf_extractor *y = NULL;
        isosurf_extract_options no = {.flags = ISOSURF_EXTRACT_NO_NORMALS,
                                      .method = ISOSURF_METHOD_MC};
        CHECK_OK(isosurf_extractor_new(&d.view, &no, &y, &err), &err);
        isosurf_mesh m;
        CHECK_OK(isosurf_extractor_extract(y, 0.5 * (lo + hi), &m, &err), &err);
        CHECK(m.normals == NULL && m.vertex_count > 0);
        isosurf_mesh_free(&m);
        CHECK(same_as_extract(y, &d.view, 0.5 * (lo + hi), &no));
        /* errors: a NaN level, as isosurf_extract */
        CHECK(isosurf_extractor_extract(y, NAN, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
        CHECK(m.vertex_count == 0 && m.positions == NULL);
        isosurf_extractor_free(y);
        isosurf_extractor_free(x);
        isosurf_volume_data_free(&d);
    }
    /* contract: an index given, negative threads, a bad view */
    isosurf_volume_data d;
    isosurf_error err = {0};
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_SPHERE, 16, 0, &d, NULL, &err), &err);
    isosurf_volume_index *index = NULL;
    CHECK_OK(isosurf_volume_index_build(&d.view, 1, NULL, &index, &err), &err);
    isosurf_extractor *x = (isosurf_extractor *)&err; /* overwritten with NULL */
    isosurf_extract_options o = {.index = index};
    CHECK(isosurf_extractor_new(&d.view, &o, &x, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(x == NULL && strstr(err.message, "index") != NULL);
    o = (isosurf_extract_options){.threads = -1};
    CHECK(isosurf_extractor_new(&d.view, &o, &x, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    isosurf_volume bad = d.view;
    bad.dims[0] = 0;
    CHECK(isosurf_extractor_new(&bad, NULL, &x, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(x == NULL);
    double lo = 0, hi = 0;
    isosurf_extractor_range(NULL, &lo, &hi);
    CHECK(isnan(lo) && isnan(hi));
    isosurf_extractor_free(NULL);
    isosurf_volume_index_free(index);
    isosurf_volume_data_free(&d);
    return test_finish("test_extractor");
}
