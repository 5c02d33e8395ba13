/*
 * test_fields.c - the synthetic fields: info table, name parsing, grid
 * geometry, values against the closed-form formulas (which also pins the axis
 * order), determinism and seeds, metaballs below the level on the border,
 * errors and out-of-memory paths, and the time for a 256^3 gyroid.
 */
#include "test_alloc.h"
#include "test_util.h"

#include <stdint.h>
#include <time.h>

#define PI 3.14159265358979323846

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static float at(const isosurf_volume_data *v, size_t i, size_t j, size_t k)
{
    return (float)isosurf_volume_sample(&v->view, i, j, k);
}

static void test_info(void)
{
    static const char *names[ISOSURF_FIELD_COUNT] = {"sphere", "torus", "gyroid", "metaballs",
                                                     "saddle", "noise",  "box",    "csg"};
    for (int k = 0; k < ISOSURF_FIELD_COUNT; k++) {
        const isosurf_field_info *info = isosurf_field_get_info((isosurf_field_kind)k);
        CHECK(info != NULL && strcmp(info->name, names[k]) == 0);
        isosurf_field_kind parsed = ISOSURF_FIELD_COUNT;
        CHECK(isosurf_field_parse(names[k], &parsed) == 1 && parsed == (isosurf_field_kind)k);
    }
    isosurf_field_kind kind;
    CHECK(isosurf_field_parse("TORUS", &kind) == 1 && kind == ISOSURF_FIELD_TORUS);
    CHECK(isosurf_field_parse("cube", &kind) == 0);
    CHECK(isosurf_field_parse(NULL, &kind) == 0);
    CHECK(isosurf_field_get_info((isosurf_field_kind)ISOSURF_FIELD_COUNT) == NULL);

    const isosurf_field_info *s = isosurf_field_get_info(ISOSURF_FIELD_SPHERE);
    CHECK(s->level == 0 && s->genus == 0 && s->closed == 1);
    CHECK_NEAR(s->area, 4 * PI * 0.5625, 1e-12);
    CHECK_NEAR(s->volume, 4.0 / 3.0 * PI * 0.421875, 1e-12);
    const isosurf_field_info *t = isosurf_field_get_info(ISOSURF_FIELD_TORUS);
    CHECK(t->level == 0 && t->genus == 1 && t->closed == 1);
    CHECK_NEAR(t->area, 4 * PI * PI * 0.55 * 0.25, 1e-12);
    CHECK_NEAR(t->volume, 2 * PI * PI * 0.55 * 0.0625, 1e-12);
    const isosurf_field_info *m = isosurf_field_get_info(ISOSURF_FIELD_METABALLS);
    CHECK(m->level == 0.5 && m->closed == 1 && m->genus == -1 && isnan(m->area));
    static const isosurf_field_kind open_kinds[] = {ISOSURF_FIELD_GYROID, ISOSURF_FIELD_SADDLE,
                                                    ISOSURF_FIELD_NOISE};
    for (int k = 0; k < 3; k++) {
        const isosurf_field_info *o = isosurf_field_get_info(open_kinds[k]);
        CHECK(o->level == 0 && o->closed == 0 && o->genus == -1);
        CHECK(isnan(o->area) && isnan(o->volume));
    }
}

static double coord(size_t i, size_t n) { return -1.0 + 2.0 * (double)i / (double)(n - 1); }

/* The closed-form fields, -1 for the seeded ones. */
static int formula(isosurf_field_kind kind, double x, double y, double z, double *out)
{
    switch (kind) {
    case ISOSURF_FIELD_SPHERE: *out = 0.75 - sqrt(x * x + y * y + z * z); return 1;
    case ISOSURF_FIELD_TORUS: {
        double q = sqrt(x * x + y * y) - 0.55;
        *out = 0.25 - sqrt(q * q + z * z);
        return 1;
    }
    case ISOSURF_FIELD_GYROID: {
        double u = 4 * PI * (x + 1), v = 4 * PI * (y + 1), w = 4 * PI * (z + 1);
        *out = sin(u) * cos(v) + sin(v) * cos(w) + sin(w) * cos(u);
        return 1;
    }
    case ISOSURF_FIELD_SADDLE: *out = x * x - y * y - z; return 1;
    default: return 0;
    }
}

static void test_values(void)
{
    isosurf_error err = {0}, *errp = &err;
    const size_t n = 21; /* odd: the centre is a sample */
    for (int kk = 0; kk < ISOSURF_FIELD_COUNT; kk++) {
        isosurf_field_kind kind = (isosurf_field_kind)kk;
        isosurf_volume_data v;
        CHECK_OK(isosurf_field_generate(kind, n, 7, &v, NULL, errp), errp);
        CHECK(v.view.dtype == ISOSURF_F32 && v.data_size == n * n * n * sizeof(float));
        for (int a = 0; a < 3; a++) {
            CHECK(v.view.dims[a] == n && v.view.origin[a] == -1.0);
            CHECK_NEAR(v.view.spacing[a], 0.1, 1e-15);
        }
        double worst = 0;
        for (size_t k = 0; k < n; k++)
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++) {
                    double want;
                    if (!formula(kind, coord(i, n), coord(j, n), coord(k, n), &want))
                        continue;
                    double d = fabs(at(&v, i, j, k) - want);
                    worst = d > worst ? d : worst;
                }
        CHECK_MSG(worst <= 1e-6, "%s: off the formula by %g",
                  isosurf_field_get_info(kind)->name, worst);
        isosurf_volume_data_free(&v);
    }

    isosurf_volume_data v;
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_SPHERE, n, 0, &v, NULL, errp), errp);
    CHECK(at(&v, 10, 10, 10) == 0.75f);
    CHECK(at(&v, 0, 0, 0) == (float)(0.75 - sqrt(3.0)));
    CHECK(at(&v, 20, 10, 10) == -0.25f);
    isosurf_volume_data_free(&v);
    /* Saddle pins the axis order: x^2 - y^2 - z. */
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_SADDLE, n, 0, &v, NULL, errp), errp);
    CHECK(at(&v, 0, 10, 10) == 1.0f && at(&v, 10, 0, 10) == -1.0f && at(&v, 10, 10, 0) == 1.0f);
    isosurf_volume_data_free(&v);
    /* Torus: on the core circle at (0.55, 0, 0)... n = 41 puts x = 0.55 at i = 31. */
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_TORUS, 41, 0, &v, NULL, errp), errp);
    CHECK_NEAR(at(&v, 31, 20, 20), 0.25, 1e-6);
    CHECK_NEAR(at(&v, 20, 20, 20), 0.25 - 0.55, 1e-6);
    isosurf_volume_data_free(&v);
}

static void test_seeded(void)
{
    isosurf_error err = {0}, *errp = &err;
    const size_t n = 33;

    /* Metaballs: below the level on the whole border, above it somewhere. */
    for (uint64_t seed = 0; seed <= 20; seed++) {
        isosurf_volume_data v;
        CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_METABALLS, n, seed, &v, NULL, errp), errp);
        const float *f = v.data;
        float border_max = 0, max = 0, min = 1;
        for (size_t k = 0; k < n; k++)
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++) {
                    float x = f[(k * n + j) * n + i];
                    int border = i == 0 || j == 0 || k == 0 || i == n - 1 || j == n - 1 ||
                                 k == n - 1;
                    if (border && x > border_max)
                        border_max = x;
                    max = x > max ? x : max;
                    min = x < min ? x : min;
                }
        CHECK_MSG(border_max < 0.14f, "seed %llu: border reaches %g", (unsigned long long)seed,
                  border_max);
        CHECK_MSG(max > 0.6f && max <= 6 && min >= 0, "seed %llu: range [%g, %g]",
                  (unsigned long long)seed, min, max);
        isosurf_volume_data_free(&v);
    }

    /* Noise: in [-1, 1], both signs, continuous (small steps). */
    isosurf_volume_data v;
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_NOISE, n, 3, &v, NULL, errp), errp);
    const float *f = v.data;
    int neg = 0, pos = 0;
    float step = 0;
    size_t outside = 0;
    for (size_t s = 0; s < n * n * n; s++) {
        outside += !(f[s] >= -1 && f[s] <= 1);
        neg |= f[s] < 0;
        pos |= f[s] > 0;
        if (s % n) {
            float d = fabsf(f[s] - f[s - 1]);
            step = d > step ? d : step;
        }
    }
    CHECK(neg && pos && outside == 0);
    /* 4 samples per cell: the fade rises by at most 0.3965 per step, lattice
     * values differ by at most 2. */
    CHECK_MSG(step < 0.8f, "noise step %g", step);
    isosurf_volume_data_free(&v);
}

static int same_field(isosurf_field_kind kind, size_t n, uint64_t s1, uint64_t s2)
{
    isosurf_volume_data a, b;
    isosurf_error err = {0}, *errp = &err;
    CHECK_OK(isosurf_field_generate(kind, n, s1, &a, NULL, errp), errp);
    CHECK_OK(isosurf_field_generate(kind, n, s2, &b, NULL, errp), errp);
    int same = a.data && b.data && memcmp(a.data, b.data, a.data_size) == 0;
    isosurf_volume_data_free(&a);
    isosurf_volume_data_free(&b);
    return same;
}

static void test_determinism(void)
{
    for (int kk = 0; kk < ISOSURF_FIELD_COUNT; kk++) {
        isosurf_field_kind kind = (isosurf_field_kind)kk;
        CHECK_MSG(same_field(kind, 40, 5, 5), "%s not deterministic",
                  isosurf_field_get_info(kind)->name);
        int seeded = kind == ISOSURF_FIELD_METABALLS || kind == ISOSURF_FIELD_NOISE;
        CHECK_MSG(same_field(kind, 40, 5, 6) == !seeded, "%s: seed effect wrong",
                  isosurf_field_get_info(kind)->name);
    }
    CHECK(!same_field(ISOSURF_FIELD_METABALLS, 17, 0, 1));
    CHECK(!same_field(ISOSURF_FIELD_NOISE, 17, 0, 1));
}

static void test_errors(void)
{
    isosurf_volume_data v;
    isosurf_error err = {0};
    CHECK(isosurf_field_generate(ISOSURF_FIELD_SPHERE, 0, 0, &v, NULL, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(isosurf_field_generate(ISOSURF_FIELD_SPHERE, 1, 0, &v, NULL, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(v.data == NULL && strstr(err.message, "n = 1") != NULL);
    CHECK(isosurf_field_generate((isosurf_field_kind)99, 8, 0, &v, NULL, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(isosurf_field_generate(ISOSURF_FIELD_GYROID, (size_t)1 << 22, 0, &v, NULL, &err) ==
          ISOSURF_ERR_TOO_LARGE);
    CHECK(v.data == NULL);

    for (size_t limit = 0; limit < 2; limit++) {
        test_alloc f = {.budget = (long)limit};
        isosurf_allocator a = test_alloc_allocator(&f);
        CHECK(isosurf_field_generate(ISOSURF_FIELD_NOISE, 8, 0, &v, &a, &err) ==
              ISOSURF_ERR_NO_MEMORY);
        CHECK(f.live == 0 && v.data == NULL);
    }
    test_alloc f = {.budget = 2};
    isosurf_allocator a = test_alloc_allocator(&f);
    CHECK(isosurf_field_generate(ISOSURF_FIELD_NOISE, 8, 0, &v, &a, &err) == ISOSURF_OK);
    CHECK(f.live == 1);
    isosurf_volume_data_free(&v);
    CHECK(f.live == 0);
}

static void test_speed(void)
{
    for (int kk = 0; kk < ISOSURF_FIELD_COUNT; kk++) {
        isosurf_field_kind kind = (isosurf_field_kind)kk;
        isosurf_volume_data v;
        isosurf_error err = {0}, *errp = &err;
        double t0 = now_seconds();
        CHECK_OK(isosurf_field_generate(kind, 256, 1, &v, NULL, errp), errp);
        double t1 = now_seconds();
        printf("field %-9s 256^3 in %.3f s\n", isosurf_field_get_info(kind)->name, t1 - t0);
        isosurf_volume_data_free(&v);
    }
}

int main(void)
{
    test_info();
    test_values();
    test_seeded();
    test_determinism();
    test_errors();
    test_speed();
    return test_finish("test_fields");
}
