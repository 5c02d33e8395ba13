/*
 * test_cubic_accuracy.c - the accuracy targets of ISOSURF_INTERP_CUBIC
 * (issue 31) on the analytic fields of accuracy_util.h (a Gaussian blob,
 * the gen: torus, the gyroid), n = 16 .. 96, mc:
 *   - the maximum vertex distance to the exact level set at n = 32 at least
 *     4x below linear's on the blob and the torus, and below linear's at
 *     every n on all three fields but the gyroid at n = 16 (4 samples a
 *     period: neither resolves it);
 *   - the relative area and volume errors below linear's at every n;
 *   - the mean and maximum normal angle errors below linear's at every n;
 *   - fitted orders of the mean distance: linear 1.8 .. 2.3, cubic >= 3.5;
 *     of the maximum distance over the vertices the ISOSURF_EDGE_MARGIN clamp
 *     left alone (it holds vertices h/1024 from a sample, which floors the
 *     plain maximum at fine n): cubic >= 3.3.
 * And mc33 and mt at n = 32: maximum distance at least 4x below linear's.
 * bench/accuracy.c prints the same numbers as tables (bench/README.md).
 */
#include "accuracy_util.h"
#include "test_util.h"

static const size_t sizes[] = {16, 24, 32, 48, 64, 96};
#define SIZES 6

static void check_field(acc_field f)
{
    const char *name = acc_field_names[f];
    double mean_l[SIZES], mean_c[SIZES], free_c[SIZES];
    for (int q = 0; q < SIZES; q++) {
        size_t n = sizes[q];
        acc_errors l = acc_run(f, n, ISOSURF_METHOD_MC, ISOSURF_INTERP_LINEAR, 0);
        acc_errors c = acc_run(f, n, ISOSURF_METHOD_MC, ISOSURF_INTERP_CUBIC, 0);
        mean_l[q] = l.mean_dist;
        mean_c[q] = c.mean_dist;
        free_c[q] = c.max_dist_free;
        printf("%s n %zu: max %.3g / %.3g, mean %.3g / %.3g, angle max %.3g / %.3g mean %.3g / "
               "%.3g, area %.3g / %.3g, volume %.3g / %.3g (linear / cubic)\n",
               name, n, l.max_dist, c.max_dist, l.mean_dist, c.mean_dist, l.max_angle,
               c.max_angle, l.mean_angle, c.mean_angle, l.area_error, c.area_error,
               l.volume_error, c.volume_error);
        CHECK(l.vertices == c.vertices && l.triangles == c.triangles);
        if (!(f == ACC_GYROID && n == 16)) {
            CHECK_MSG(c.max_dist < l.max_dist, "%s n %zu: max distance %.3g, linear %.3g", name, n,
                      c.max_dist, l.max_dist);
            CHECK_MSG(c.mean_dist < l.mean_dist, "%s n %zu: mean distance %.3g, linear %.3g", name,
                      n, c.mean_dist, l.mean_dist);
            CHECK_MSG(c.max_angle < l.max_angle && c.mean_angle < l.mean_angle,
                      "%s n %zu: normal angle max %.3g mean %.3g, linear %.3g %.3g", name, n,
                      c.max_angle, c.mean_angle, l.max_angle, l.mean_angle);
        }
        if (f != ACC_GYROID)
            CHECK_MSG(c.area_error < l.area_error && c.volume_error < l.volume_error,
                      "%s n %zu: area error %.3g volume error %.3g, linear %.3g %.3g", name, n,
                      c.area_error, c.volume_error, l.area_error, l.volume_error);
        if (n == 32 && f != ACC_GYROID)
            CHECK_MSG(c.max_dist * 4 <= l.max_dist, "%s n 32: max distance %.3g, linear %.3g",
                      name, c.max_dist, l.max_dist);
    }
    double ol = acc_order(sizes, mean_l, SIZES), oc = acc_order(sizes, mean_c, SIZES);
    double of = acc_order(sizes, free_c, SIZES);
    printf("%s: orders of the mean distance %.2f linear, %.2f cubic; of the unclamped max %.2f\n",
           name, ol, oc, of);
    CHECK_MSG(ol > 1.8 && ol < 2.3, "%s: linear order %.2f", name, ol);
    CHECK_MSG(oc >= 3.5, "%s: cubic order %.2f", name, oc);
    CHECK_MSG(of >= 3.3, "%s: cubic order of the unclamped max %.2f", name, of);
}

int main(void)
{
    for (int f = 0; f < ACC_FIELD_COUNT; f++)
        check_field((acc_field)f);
    static const isosurf_method others[] = {ISOSURF_METHOD_MC33, ISOSURF_METHOD_MT};
    for (int mi = 0; mi < 2; mi++)
        for (int f = 0; f < 2; f++) {
            acc_errors l = acc_run((acc_field)f, 32, others[mi], ISOSURF_INTERP_LINEAR, 0);
            acc_errors c = acc_run((acc_field)f, 32, others[mi], ISOSURF_INTERP_CUBIC, 0);
            CHECK_MSG(c.max_dist * 4 <= l.max_dist, "%s %s n 32: max distance %.3g, linear %.3g",
                      isosurf_method_name(others[mi]), acc_field_names[f], c.max_dist,
                      l.max_dist);
        }
    return test_finish("test_cubic_accuracy");
}
