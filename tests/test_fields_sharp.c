/*
 * test_fields_sharp.c - the fields with sharp features (box, csg) and
 * isosurf_field_eval: samples equal the evaluated values, gradients match
 * finite differences away from the creases, the box's faces, edges and
 * corners sit where the header says (and off the grid planes of the test
 * sizes), the info table's area and volume, and the errors.
 */
#include "test_util.h"

#include <stdint.h>

static const double box_c[3] = {0.0123, -0.0217, 0.0311};
static const double box_h[3] = {0.4571, 0.5523, 0.4933};

static double eval(isosurf_field_kind kind, uint64_t seed, double x, double y, double z,
                   double g[3])
{
    const double p[3] = {x, y, z};
    double f;
    isosurf_error err = {0};
    CHECK_OK(isosurf_field_eval(kind, seed, p, &f, g, &err), &err);
    return f;
}

/* Every sample is the evaluated value rounded to float. */
static void test_samples_match_eval(void)
{
    const size_t n = 23;
    for (int kk = 0; kk < ISOSURF_FIELD_COUNT; kk++) {
        isosurf_field_kind kind = (isosurf_field_kind)kk;
        if (kind == ISOSURF_FIELD_NOISE)
            continue;
        isosurf_volume_data v;
        isosurf_error err = {0};
        CHECK_OK(isosurf_field_generate(kind, n, 4, &v, NULL, &err), &err);
        double worst = 0;
        for (size_t k = 0; k < n; k++)
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++) {
                    double p[3] = {-1 + 2.0 * i / (n - 1), -1 + 2.0 * j / (n - 1),
                                   -1 + 2.0 * k / (n - 1)};
                    double f = eval(kind, 4, p[0], p[1], p[2], NULL);
                    double d = fabs(isosurf_volume_sample(&v.view, i, j, k) - f);
                    worst = d > worst ? d : worst;
                }
        CHECK_MSG(worst <= 1e-6 * (kind == ISOSURF_FIELD_METABALLS ? 4 : 1),
                  "%s: samples off eval by %g", isosurf_field_get_info(kind)->name, worst);
        isosurf_volume_data_free(&v);
    }
}

/* Gradients against central differences at seeded points; points within
 * 1e-4 of a crease (where the one-sided gradients differ) are skipped by
 * requiring the two one-sided differences to agree. */
static void test_gradients(void)
{
    uint64_t s = 12345;
    for (int kk = 0; kk < ISOSURF_FIELD_COUNT; kk++) {
        isosurf_field_kind kind = (isosurf_field_kind)kk;
        if (kind == ISOSURF_FIELD_NOISE)
            continue;
        size_t tested = 0, bad = 0;
        for (int t = 0; t < 2000; t++) {
            double p[3], g[3];
            for (int a = 0; a < 3; a++) {
                s = s * 6364136223846793005ull + 1442695040888963407ull;
                p[a] = (double)(s >> 11) * 0x1.0p-53 * 1.9 - 0.95;
            }
            double f0 = eval(kind, 2, p[0], p[1], p[2], g);
            const double e = 1e-6;
            int smooth = 1;
            double fd[3];
            for (int a = 0; a < 3; a++) {
                double q[3] = {p[0], p[1], p[2]};
                q[a] += e;
                double fp = eval(kind, 2, q[0], q[1], q[2], NULL);
                q[a] -= 2 * e;
                double fm = eval(kind, 2, q[0], q[1], q[2], NULL);
                double dp = (fp - f0) / e, dm = (f0 - fm) / e;
                smooth &= fabs(dp - dm) < 1e-4 * (1 + fabs(dp));
                fd[a] = (fp - fm) / (2 * e);
            }
            if (!smooth)
                continue;
            tested++;
            for (int a = 0; a < 3; a++)
                bad += fabs(fd[a] - g[a]) > 1e-5 * (1 + fabs(g[a]));
        }
        CHECK_MSG(tested > 1800 && bad == 0, "%s: %zu of %zu gradients off",
                  isosurf_field_get_info(kind)->name, bad, tested);
    }
}

static void test_box_geometry(void)
{
    double g[3];
    /* Face centres are on the level set, with the face normal as gradient
     * (pointing in: f grows inwards). */
    for (int a = 0; a < 3; a++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double p[3] = {box_c[0], box_c[1], box_c[2]};
            p[a] += sgn * box_h[a];
            double f = eval(ISOSURF_FIELD_BOX, 0, p[0], p[1], p[2], g);
            CHECK_NEAR(f, 0.0, 1e-15);
            p[a] += sgn * 0.01; /* just outside: the gradient points back in */
            f = eval(ISOSURF_FIELD_BOX, 0, p[0], p[1], p[2], g);
            CHECK_NEAR(f, -0.01, 1e-12);
            for (int b = 0; b < 3; b++)
                CHECK_NEAR(g[b], b == a ? -sgn : 0.0, 1e-12);
        }
    /* Outside a corner: minus the Euclidean distance to it. */
    double f = eval(ISOSURF_FIELD_BOX, 0, box_c[0] + box_h[0] + 0.03, box_c[1] + box_h[1] + 0.04,
                    box_c[2] - box_h[2], g);
    CHECK_NEAR(f, -0.05, 1e-12);
    CHECK_NEAR(g[0], -0.6, 1e-12);
    CHECK_NEAR(g[1], -0.8, 1e-12);
    /* The centre is half the smallest width deep. */
    CHECK_NEAR(eval(ISOSURF_FIELD_BOX, 0, box_c[0], box_c[1], box_c[2], g), box_h[0], 1e-15);

    /* No face plane within 1% of a cell of a grid plane at the test sizes
     * (else edges and corners would sit on grid planes and test nothing). */
    static const size_t sizes[] = {17, 24, 32, 33, 40, 48, 64, 65, 96, 128};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        double h = 2.0 / (double)(sizes[si] - 1);
        for (int a = 0; a < 3; a++)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                double u = (box_c[a] + sgn * box_h[a] + 1.0) / h, frac = u - floor(u);
                CHECK_MSG(frac > 0.01 && frac < 0.99, "n=%zu axis %d: face at %.4f cells",
                          sizes[si], a, u);
            }
    }

    /* csg: the sphere on the +x face; its far pole is on the level set. */
    double sx = box_c[0] + box_h[0];
    CHECK_NEAR(eval(ISOSURF_FIELD_CSG, 0, sx + 0.3, box_c[1], box_c[2], g), 0.0, 1e-15);
    CHECK_NEAR(g[0], -1.0, 1e-12);
    CHECK_NEAR(eval(ISOSURF_FIELD_CSG, 0, box_c[0], box_c[1], box_c[2], NULL), box_h[0], 1e-15);
    /* Away from the sphere, csg is the box. */
    CHECK(eval(ISOSURF_FIELD_CSG, 0, -0.9, 0.8, -0.7, NULL) ==
          eval(ISOSURF_FIELD_BOX, 0, -0.9, 0.8, -0.7, NULL));
}

static void test_info(void)
{
    const isosurf_field_info *b = isosurf_field_get_info(ISOSURF_FIELD_BOX);
    const isosurf_field_info *c = isosurf_field_get_info(ISOSURF_FIELD_CSG);
    CHECK(b && c && strcmp(b->name, "box") == 0 && strcmp(c->name, "csg") == 0);
    double a = 8 * (box_h[0] * box_h[1] + box_h[1] * box_h[2] + box_h[2] * box_h[0]);
    double v = 8 * box_h[0] * box_h[1] * box_h[2];
    CHECK_NEAR(b->area, a, 1e-12);
    CHECK_NEAR(b->volume, v, 1e-12);
    CHECK_NEAR(c->area, a + M_PI * 0.09, 1e-12);
    CHECK_NEAR(c->volume, v + 2.0 / 3.0 * M_PI * 0.027, 1e-12);
    CHECK(b->closed == 1 && c->closed == 1 && b->genus == 0 && c->genus == 0);
    CHECK(b->level == 0 && c->level == 0);
    isosurf_field_kind k;
    CHECK(isosurf_field_parse("CSG", &k) && k == ISOSURF_FIELD_CSG);
}

static void test_errors(void)
{
    isosurf_error err = {0};
    double p[3] = {0, 0, 0}, f = 1;
    CHECK(isosurf_field_eval(ISOSURF_FIELD_NOISE, 0, p, &f, NULL, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err.message, "noise") != NULL);
    CHECK(isosurf_field_eval((isosurf_field_kind)ISOSURF_FIELD_COUNT, 0, p, &f, NULL, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "unknown kind 8") != NULL);
}

int main(void)
{
    test_samples_match_eval();
    test_gradients();
    test_box_geometry();
    test_info();
    test_errors();
    return test_finish("test_fields_sharp");
}
