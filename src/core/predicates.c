/*
 * predicates.c - the exact stage of the orientation signs (predicates.h).
 *
 * The determinant is written as a list of doubles whose exact sum it is:
 * each coordinate difference x - y is hi + lo (Knuth's two-sum), each
 * product of two doubles p + e with e = fma(x, y, -p), so a product of
 * three differences is at most 2 * 2 * 2 * 4 = 32 doubles. The list is
 * summed exactly into a nonoverlapping expansion of increasing magnitude
 * (Shewchuk's grow-expansion with zero elimination); its last component
 * has the sign of the sum. Only the rare inputs the filter cannot decide
 * come here, so nothing is adaptive; round-to-nearest double arithmetic
 * without excess precision is assumed (SSE2, the default on x86-64 and
 * aarch64; the library is built with -std=c11, so gcc does not contract
 * the two-sums into fused operations).
 */
#include "predicates.h"

#include <math.h>

#define MAX_TERMS 200

static void two_diff(double a, double b, double out[2])
{
    double x = a - b, bv = a - x, av = x + bv;
    out[0] = x;
    out[1] = (a - av) + (bv - b);
}

/* Sign of the exact sum of x[0..n). */
static int exact_sum_sign(const double *x, int n)
{
    double e[MAX_TERMS + 1];
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (x[i] == 0)
            continue;
        double q = x[i];
        int k = 0;
        for (int j = 0; j < m; j++) {
            double s = q + e[j], bv = s - q, av = s - bv;
            double h = (q - av) + (e[j] - bv);
            q = s;
            if (h != 0)
                e[k++] = h;
        }
        if (q != 0 || k == 0)
            e[k++] = q;
        m = k;
    }
    if (m == 0)
        return 0;
    return (e[m - 1] > 0) - (e[m - 1] < 0);
}

/* Appends the terms of sgn * x * y * z (each a two-component value). */
static int prod3(const double x[2], const double y[2], const double z[2], double sgn, double *out)
{
    int n = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            if (x[i] == 0 || y[j] == 0)
                continue;
            double p = x[i] * y[j], e = fma(x[i], y[j], -p);
            for (int k = 0; k < 2; k++) {
                if (z[k] == 0)
                    continue;
                double pz = p * z[k], ez = e * z[k];
                out[n++] = sgn * pz;
                out[n++] = sgn * fma(p, z[k], -pz);
                out[n++] = sgn * ez;
                out[n++] = sgn * fma(e, z[k], -ez);
            }
        }
    return n;
}

int isosurf__orient3d_exact(const double a[3], const double b[3], const double c[3],
                            const double d[3])
{
    double u[3][2], v[3][2], w[3][2];
    for (int k = 0; k < 3; k++) {
        two_diff(b[k], a[k], u[k]);
        two_diff(c[k], a[k], v[k]);
        two_diff(d[k], a[k], w[k]);
    }
    double t[6 * 32];
    int n = 0;
    n += prod3(u[0], v[1], w[2], 1, t + n);
    n += prod3(u[0], v[2], w[1], -1, t + n);
    n += prod3(u[1], v[2], w[0], 1, t + n);
    n += prod3(u[1], v[0], w[2], -1, t + n);
    n += prod3(u[2], v[0], w[1], 1, t + n);
    n += prod3(u[2], v[1], w[0], -1, t + n);
    return exact_sum_sign(t, n);
}

int isosurf__orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy)
{
    double u[2][2], v[2][2];
    two_diff(bx, ax, u[0]);
    two_diff(by, ay, u[1]);
    two_diff(cx, ax, v[0]);
    two_diff(cy, ay, v[1]);
    double t[16];
    int n = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double p = u[0][i] * v[1][j], q = u[1][i] * v[0][j];
            t[n++] = p;
            t[n++] = fma(u[0][i], v[1][j], -p);
            t[n++] = -q;
            t[n++] = -fma(u[1][i], v[0][j], -q);
        }
    return exact_sum_sign(t, n);
}
