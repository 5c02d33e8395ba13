/*
 * test_slab_plan.c - the slab split of the grid methods' driver
 * (isosurf__slab_plan, src/extract/slab.c): the slabs tile the layers in order; one
 * thread gets up to four equal slabs; several get guided slabs, each about
 * 1/(2T) of the work still left but at least 1/(16T) of the whole and two
 * layers, so there are at most 16T + 1 of them and the last ones are small;
 * with a cap (max_share, for a stream that writes slabs as they finish)
 * none is more than that share of the whole. Checked for 1-8 threads,
 * 1-300 layers, equal, random and spiky weights, with and without the cap.
 * (That the split never changes the output is checked by every method's
 * thread-count identity tests.)
 */
#include "slab.h"
#include "test_util.h"

#include <stdint.h>

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;

static double rng_unit(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

static double weight_of(const double *w, size_t k)
{
    return w ? w[k] : 1.0;
}

static void check_plan(const double *w, size_t layers, int threads, double cap, const char *what)
{
    size_t *bounds = malloc((layers + 1) * sizeof *bounds);
    size_t n = isosurf__slab_plan(w, layers, threads, cap, bounds);

    /* The slabs tile [0, layers) in order. */
    CHECK_MSG(n >= 1 && n <= layers, "%s: %zu layers, %d threads: %zu slabs", what, layers, threads,
              n);
    CHECK(bounds[0] == 0);
    CHECK_MSG(bounds[n] == layers, "%s: the last slab ends at %zu of %zu", what, bounds[n], layers);
    for (size_t s = 0; s < n; s++)
        CHECK_MSG(bounds[s] < bounds[s + 1], "%s: slab %zu is empty", what, s);

    if (threads <= 1) {
        size_t size = (layers + 3) / 4 < 4 ? 4 : (layers + 3) / 4;
        if (cap > 0 && (double)size > cap * (double)layers)
            size = cap * (double)layers > 4 ? (size_t)(cap * (double)layers) : 4;
        CHECK_MSG(n == (layers + size - 1) / size, "%s: %zu serial slabs", what, n);
        for (size_t s = 0; s + 1 < n; s++)
            CHECK(bounds[s + 1] - bounds[s] == size);
        free(bounds);
        return;
    }

    double total = 0, heaviest = 0;
    for (size_t k = 0; k < layers; k++) {
        total += weight_of(w, k);
        if (weight_of(w, k) > heaviest)
            heaviest = weight_of(w, k);
    }
    double least = total / (16.0 * threads), left = total;
    if (cap == 0)
        CHECK_MSG(n <= (size_t)(16 * threads + 1), "%s: %zu slabs for %d threads", what, n,
                  threads);
    for (size_t s = 0; s < n; s++) {
        double got = 0;
        for (size_t k = bounds[s]; k < bounds[s + 1]; k++)
            got += weight_of(w, k);
        double want = left / (2.0 * threads) > least ? left / (2.0 * threads) : least;
        if (cap > 0 && want > cap * total)
            want = cap * total;
        size_t thick = bounds[s + 1] - bounds[s];
        if (layers >= 2)
            CHECK_MSG(thick >= 2, "%s: slab %zu has %zu layer", what, s, thick);
        /* Each slab but the last reaches its share; none overshoots it by
         * more than three layers: the layer that reaches it (or the second
         * of the two-layer minimum) and a merged one-layer remainder. */
        if (s + 1 < n)
            CHECK_MSG(got >= want * (1 - 1e-12), "%s: slab %zu has %g of its share %g", what, s,
                      got, want);
        CHECK_MSG(got <= want + 3 * heaviest * (1 + 1e-12),
                  "%s: slab %zu has %g, its share %g (heaviest layer %g)", what, s, got, want,
                  heaviest);
        left -= got;
    }
    free(bounds);
}

int main(void)
{
    enum { MAX_LAYERS = 300 };
    double *w = malloc(MAX_LAYERS * sizeof *w);
    for (int threads = 1; threads <= 8; threads++) {
        for (size_t layers = 1; layers <= MAX_LAYERS; layers++) {
            for (int capped = 0; capped < 2; capped++) {
                double cap = capped ? 1.0 / (8.0 * threads) : 0;
                check_plan(NULL, layers, threads, cap, "equal");
                for (size_t k = 0; k < layers; k++)
                    w[k] = 0.1 + 10 * rng_unit();
                check_plan(w, layers, threads, cap, "random");
                /* One heavy layer among light ones, as a small object in a
                 * big volume: the slab holding it is thin. */
                for (size_t k = 0; k < layers; k++)
                    w[k] = k == layers / 3 ? 1000.0 : 1.0;
                check_plan(w, layers, threads, cap, "spike");
            }
        }
    }

    /* The guided split on a 255-layer pass with 2 threads: a quarter of the
     * work first, then smaller slabs, the last ones 1/32 of it. */
    size_t bounds[256];
    size_t n = isosurf__slab_plan(NULL, 255, 2, 0, bounds);
    CHECK_MSG(bounds[1] == 64, "the first of 255 equal layers' slabs ends at %zu", bounds[1]);
    CHECK_MSG(n > 8 && n <= 33, "%zu slabs for 255 layers and 2 threads", n);
    CHECK_MSG(bounds[n] - bounds[n - 1] <= 9, "the last slab has %zu layers",
              bounds[n] - bounds[n - 1]);
    /* Capped at 1/16: the first slab is 16 layers, not 64. */
    n = isosurf__slab_plan(NULL, 255, 2, 1.0 / 16, bounds);
    CHECK_MSG(bounds[1] == 16, "capped: the first slab ends at %zu", bounds[1]);
    CHECK_MSG(n >= 16, "capped: %zu slabs for 255 layers", n);
    free(w);
    return test_finish("test_slab_plan");
}
