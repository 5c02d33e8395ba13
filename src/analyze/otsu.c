/*
 * otsu.c - isovalue suggestion by multi-level Otsu thresholding of a
 * histogram (isosurf_otsu_levels).
 *
 * N. Otsu, "A threshold selection method from gray-level histograms", IEEE
 * Trans. Systems, Man and Cybernetics 9(1), 1979: choose thresholds that
 * maximise the between-class variance. With prefix sums P (weight) and S
 * (weighted value) over bins, the class [a, b) contributes
 * H(a, b) = (S[b] - S[a])^2 / (P[b] - P[a]) and the thresholds maximise
 * sum_c H(class c) (P.-S. Liao, T.-S. Chen, P.-C. Chung, "A fast algorithm for
 * multilevel thresholding", J. Information Science and Engineering 17, 2001).
 *
 * Deviation from Liao et al.: instead of their exhaustive search over all
 * threshold tuples (O(bins^count)), an exact dynamic program over classes,
 *   best[c][b] = max_a best[c-1][a] + H(a, b),
 * where best[c][b] is the best split of bins [0, b) into c classes. -H differs
 * from the within-class sum of squares by an additive term, and that cost of
 * weighted 1-D points obeys the quadrangle inequality, so the leftmost
 * optimal a is non-decreasing in b (X. Wu, "Optimal quantization by matrix
 * searching", J. Algorithms 12, 1991); each layer is solved by divide and
 * conquer on that monotonicity. Total O(count * bins * log bins): 1 threshold
 * is the plain O(bins) scan, and 8 thresholds on 65536 bins stay fast.
 *
 * Values are bin centres, measured from the histogram mean to limit
 * cancellation (the optimum is invariant under an affine change of values).
 * Where the optimum is flat because a threshold sits in a run of empty bins,
 * the threshold is moved to the middle of that run, so a gap between two modes
 * gets its level in the middle of the gap.
 */
#include "common.h"

#include <math.h>
#include <string.h>

typedef struct otsu_work {
    const double *P, *S; /* prefix weight and weighted value, bins + 1 each */
    const double *prev;  /* best[c - 1][.] */
    double *cur;         /* best[c][.] */
    size_t *arg;         /* argmax a of best[c][b] */
} otsu_work;

static double class_term(const double *P, const double *S, size_t a, size_t b)
{
    double w = P[b] - P[a];
    if (!(w > 0))
        return 0.0;
    double s = S[b] - S[a];
    return s * s / w;
}

/* Fills cur[b] and arg[b] for b in [b_lo, b_hi], knowing the optimal split of
 * every such b lies in [a_lo, a_hi] (and below b). */
static void solve_layer(const otsu_work *w, size_t b_lo, size_t b_hi, size_t a_lo, size_t a_hi)
{
    while (b_lo <= b_hi) {
        size_t mid = b_lo + (b_hi - b_lo) / 2;
        size_t top = a_hi < mid - 1 ? a_hi : mid - 1;
        size_t best_a = a_lo;
        double best = -INFINITY;
        for (size_t a = a_lo; a <= top; a++) {
            double value = w->prev[a] + class_term(w->P, w->S, a, mid);
            if (value > best) {
                best = value;
                best_a = a;
            }
        }
        w->cur[mid] = best;
        w->arg[mid] = best_a;
        /* Recurse on the left half, loop on the right: depth log2(bins). */
        if (mid > b_lo)
            solve_layer(w, b_lo, mid - 1, a_lo, best_a);
        b_lo = mid + 1;
        a_lo = best_a;
    }
}

/* Prefix sums with values = bin centre - mean, in bin units. Returns the
 * total weight. */
static double prefix_sums(const uint64_t *counts, size_t bins, double *P, double *S)
{
    double total = 0, moment = 0;
    for (size_t b = 0; b < bins; b++) {
        total += (double)counts[b];
        moment += (double)counts[b] * ((double)b + 0.5);
    }
    double mean = total > 0 ? moment / total : 0.0;
    P[0] = S[0] = 0;
    for (size_t b = 0; b < bins; b++) {
        P[b + 1] = P[b] + (double)counts[b];
        S[b + 1] = S[b] + (double)counts[b] * ((double)b + 0.5 - mean);
    }
    return total;
}

/* The dynamic program; writes the count class boundaries (each in
 * [1, bins - 1], strictly ascending) to th. */
static void optimal_thresholds(const double *P, const double *S, size_t bins, size_t count,
                               double *layer_a, double *layer_b, size_t *args, size_t *th)
{
    double *prev = layer_a, *cur = layer_b;
    for (size_t b = 1; b + count <= bins; b++)
        prev[b] = class_term(P, S, 0, b);
    /* Layer c: c classes over [0, b), b in [c, bins - (count + 1 - c)]. */
    for (size_t c = 2; c <= count; c++) {
        otsu_work w = {P, S, prev, cur, args + (c - 2) * (bins + 1)};
        solve_layer(&w, c, bins - (count + 1 - c), c - 1, bins);
        double *t = prev;
        prev = cur;
        cur = t;
    }
    /* The last class is [a, bins). */
    size_t best_a = count;
    double best = -INFINITY;
    for (size_t a = count; a < bins; a++) {
        double value = prev[a] + class_term(P, S, a, bins);
        if (value > best) {
            best = value;
            best_a = a;
        }
    }
    th[count - 1] = best_a;
    for (size_t c = count; c >= 2; c--)
        th[c - 2] = args[(c - 2) * (bins + 1) + th[c - 1]];
}

/* Moves each threshold that borders a run of empty bins to the run's middle
 * (the objective does not change there). The run must not reach a
 * neighbouring threshold, so levels stay strictly ascending. */
static void centre_in_gaps(const uint64_t *counts, size_t bins, const size_t *th, size_t count,
                           double *pos)
{
    for (size_t j = 0; j < count; j++) {
        size_t r0 = th[j], r1 = th[j];
        while (r0 > 0 && counts[r0 - 1] == 0)
            r0--;
        while (r1 < bins && counts[r1] == 0)
            r1++;
        size_t before = j > 0 ? th[j - 1] : 0, after = j + 1 < count ? th[j + 1] : bins;
        if (before < r0 && r1 < after)
            pos[j] = 0.5 * ((double)r0 + (double)r1);
        else
            pos[j] = (double)th[j];
    }
}

isosurf_status isosurf_otsu_levels(const uint64_t *counts, size_t bins, double lo, double hi,
                                   size_t count, double *levels, isosurf_error *err)
{
    ISOSURF_REQUIRE(counts != NULL && levels != NULL, err);
    ISOSURF_RETURN_IF(count < 1 || count > 8, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "otsu: count %zu must be 1 to 8", count);
    ISOSURF_RETURN_IF(bins < count + 1, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "otsu: %zu bins cannot hold %zu thresholds", bins, count);
    ISOSURF_RETURN_IF(!isfinite(lo) || !isfinite(hi) || hi < lo, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "otsu: range [%g, %g] must be finite with lo <= hi", lo, hi);
    size_t doubles, sizes;
    ISOSURF_RETURN_IF(!isosurf_mul_size(bins + 1, 4 * sizeof(double), &doubles) ||
                          !isosurf_mul_size((bins + 1) * (count - 1), sizeof(size_t), &sizes),
                      err, ISOSURF_ERR_TOO_LARGE, "otsu: %zu bins are too many", bins);

    /* The public call takes no allocator: scratch comes from malloc. */
    isosurf_allocator alloc = isosurf__allocator_resolve(NULL);
    double *P = isosurf__alloc(&alloc, doubles);
    size_t *args = isosurf__alloc(&alloc, sizes);
    if (!P || !args) {
        isosurf__free(&alloc, P);
        isosurf__free(&alloc, args);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "otsu: cannot allocate for %zu bins",
                            bins);
    }
    double *S = P + (bins + 1), *layer_a = S + (bins + 1), *layer_b = layer_a + (bins + 1);
    isosurf_status st = ISOSURF_OK;
    if (prefix_sums(counts, bins, P, S) > 0) {
        size_t th[8];
        double pos[8];
        optimal_thresholds(P, S, bins, count, layer_a, layer_b, args, th);
        centre_in_gaps(counts, bins, th, count, pos);
        for (size_t j = 0; j < count; j++)
            levels[j] = lo + pos[j] * (hi - lo) / (double)bins;
    } else {
        st = isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT, "otsu: the histogram is empty");
    }
    isosurf__free(&alloc, P);
    isosurf__free(&alloc, args);
    return st;
}
