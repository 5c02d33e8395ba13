/*
 * accuracy.c - linear against cubic edge placement (ISOSURF_INTERP_CUBIC,
 * issue 31) on analytic fields: the markdown tables of bench/README.md.
 *   accuracy [METHOD]   (default mc)
 * Per field and n = 16 .. 96: the max and mean vertex distance to the exact
 * level set (in units of the spacing h), the max and mean normal angle
 * error (degrees), the relative area and volume errors; then the fitted
 * orders of convergence. The fields and the measures: tests/accuracy_util.h.
 */
#include "../tests/accuracy_util.h"

static const size_t sizes[] = {16, 24, 32, 48, 64, 96};
#define SIZES (sizeof sizes / sizeof sizes[0])

int main(int argc, char **argv)
{
    isosurf_method method = ISOSURF_METHOD_MC;
    if (argc > 1 && !isosurf_method_parse(argv[1], &method)) {
        fprintf(stderr, "accuracy: unknown method '%s'\n", argv[1]);
        return 2;
    }
    printf("Method %s. Distances in world units ([-1, 1]^3 grid, h = 2 / (n - 1)).\n\n",
           isosurf_method_name(method));
    for (int f = 0; f < ACC_FIELD_COUNT; f++) {
        printf("**%s**\n\n", acc_field_names[f]);
        printf("| n | max dist lin | max dist cub | ratio | max dist cub, unclamped | "
               "mean dist lin | mean dist cub | max angle lin | max angle cub | mean angle lin | mean angle cub | "
               "area err lin | area err cub | volume err lin | volume err cub |\n");
        printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        double e[2][5][SIZES];
        for (size_t q = 0; q < SIZES; q++) {
            acc_errors r[2];
            for (int c = 0; c < 2; c++) {
                r[c] = acc_run((acc_field)f, sizes[q], method, (isosurf_interp)c, 0);
                e[c][0][q] = r[c].max_dist;
                e[c][1][q] = r[c].mean_dist;
                e[c][2][q] = r[c].max_angle;
                e[c][3][q] = r[c].mean_angle;
                e[c][4][q] = r[c].max_dist_free;
            }
            printf("| %zu | %.3g | %.3g | %.1f | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | "
                   "%.2g | %.2g | %.2g | %.2g |\n",
                   sizes[q], r[0].max_dist, r[1].max_dist, r[0].max_dist / r[1].max_dist,
                   r[1].max_dist_free,
                   r[0].mean_dist, r[1].mean_dist, r[0].max_angle, r[1].max_angle,
                   r[0].mean_angle, r[1].mean_angle, r[0].area_error, r[1].area_error,
                   r[0].volume_error, r[1].volume_error);
        }
        printf("\nFitted orders (all n): max dist %.2f linear, %.2f cubic (%.2f unclamped); "
               "mean dist %.2f, %.2f; max angle %.2f, %.2f; mean angle %.2f, %.2f.\n\n",
               acc_order(sizes, e[0][0], SIZES), acc_order(sizes, e[1][0], SIZES),
               acc_order(sizes, e[1][4], SIZES),
               acc_order(sizes, e[0][1], SIZES), acc_order(sizes, e[1][1], SIZES),
               acc_order(sizes, e[0][2], SIZES), acc_order(sizes, e[1][2], SIZES),
               acc_order(sizes, e[0][3], SIZES), acc_order(sizes, e[1][3], SIZES));
    }
    return 0;
}
