/*
 * qef.c - accumulating and solving the QEF of dual contouring (see qef.h).
 *
 * The solve follows Ju et al. 2002 (section 2.3) with the mass-point shift of
 * Lindstrom's and Schaefer's later write-ups: minimising |A x - b|^2 about the
 * mass point m keeps x near the crossings in the directions the normals do
 * not constrain. The normal equations are decomposed directly (a symmetric
 * 3x3 eigen-problem) instead of forming the SVD of A (a QR of the stacked
 * rows): A^T A's eigenvalues are the squared singular values of A, so
 * truncating sqrt(lambda) at a relative threshold is the paper's truncated
 * SVD. The squaring halves the digits left for the small singular values;
 * with unit normals and the default threshold of 0.1 (1e-2 on lambda) the
 * ones kept are far above double's rounding.
 */
#include "qef.h"

#include <math.h>
#include <string.h>

void isosurf__qef_init(qef *q) { memset(q, 0, sizeof *q); }

void isosurf__qef_add(qef *q, const double p[3], const double n[3])
{
    for (int a = 0; a < 3; a++)
        q->mass[a] += p[a];
    q->points++;
    if (!n)
        return;
    double d = n[0] * p[0] + n[1] * p[1] + n[2] * p[2];
    q->ata[0] += n[0] * n[0];
    q->ata[1] += n[0] * n[1];
    q->ata[2] += n[0] * n[2];
    q->ata[3] += n[1] * n[1];
    q->ata[4] += n[1] * n[2];
    q->ata[5] += n[2] * n[2];
    for (int a = 0; a < 3; a++)
        q->atb[a] += n[a] * d;
    q->btb += d * d;
}

/* y = A^T A x */
static void ata_times(const double s[6], const double x[3], double y[3])
{
    y[0] = s[0] * x[0] + s[1] * x[1] + s[2] * x[2];
    y[1] = s[1] * x[0] + s[3] * x[1] + s[4] * x[2];
    y[2] = s[2] * x[0] + s[4] * x[1] + s[5] * x[2];
}

void isosurf__qef_merge(qef *q, const qef *r, const double t[3])
{
    double st[3];
    ata_times(r->ata, t, st);
    q->btb += r->btb + 2.0 * (t[0] * r->atb[0] + t[1] * r->atb[1] + t[2] * r->atb[2]) +
              (t[0] * st[0] + t[1] * st[1] + t[2] * st[2]);
    for (int a = 0; a < 6; a++)
        q->ata[a] += r->ata[a];
    for (int a = 0; a < 3; a++) {
        q->atb[a] += r->atb[a] + st[a];
        q->mass[a] += r->mass[a] + (double)r->points * t[a];
    }
    q->points += r->points;
}

double isosurf__qef_error(const qef *q, const double x[3])
{
    double sx[3];
    ata_times(q->ata, x, sx);
    double e = x[0] * sx[0] + x[1] * sx[1] + x[2] * sx[2] -
               2.0 * (x[0] * q->atb[0] + x[1] * q->atb[1] + x[2] * q->atb[2]) + q->btb;
    return e > 0 ? e : 0.0; /* rounding can take a zero residual below 0 */
}

void isosurf__qef_eigen_sym3(const double ata[6], double w[3], double v[3][3])
{
    double m[3][3] = {{ata[0], ata[1], ata[2]}, {ata[1], ata[3], ata[4]}, {ata[2], ata[4], ata[5]}};
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            v[r][c] = r == c;
    /* Cyclic Jacobi: each rotation zeroes one off-diagonal entry; a 3x3
     * converges quadratically, in well under 10 sweeps to full precision. */
    for (int sweep = 0; sweep < 16; sweep++) {
        double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
        double diag = m[0][0] * m[0][0] + m[1][1] * m[1][1] + m[2][2] * m[2][2];
        if (off <= 1e-32 * diag || off == 0)
            break;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                if (m[p][q] == 0)
                    continue;
                double theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; k++) { /* m = m J (columns p, q) */
                    double mkp = m[k][p], mkq = m[k][q];
                    m[k][p] = c * mkp - s * mkq;
                    m[k][q] = s * mkp + c * mkq;
                }
                for (int k = 0; k < 3; k++) { /* m = J^T m (rows p, q) */
                    double mpk = m[p][k], mqk = m[q][k];
                    m[p][k] = c * mpk - s * mqk;
                    m[q][k] = s * mpk + c * mqk;
                }
                for (int k = 0; k < 3; k++) { /* v = v J */
                    double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    for (int a = 0; a < 3; a++)
        w[a] = m[a][a];
}

int isosurf__qef_solve(const qef *q, double threshold, double x[3])
{
    double m[3];
    for (int a = 0; a < 3; a++)
        m[a] = q->points ? q->mass[a] / (double)q->points : 0.0;
    /* r = A^T b - A^T A m: the gradient of E / 2 at m, negated */
    const double *s = q->ata;
    double r[3] = {q->atb[0] - (s[0] * m[0] + s[1] * m[1] + s[2] * m[2]),
                   q->atb[1] - (s[1] * m[0] + s[3] * m[1] + s[4] * m[2]),
                   q->atb[2] - (s[2] * m[0] + s[4] * m[1] + s[5] * m[2])};
    double w[3], v[3][3];
    isosurf__qef_eigen_sym3(q->ata, w, v);
    double wmax = fmax(fmax(w[0], w[1]), w[2]);
    double cut = threshold * threshold * wmax;
    int rank = 0;
    memcpy(x, m, sizeof m);
    for (int e = 0; e < 3; e++) {
        if (!(wmax > 0) || !(w[e] >= cut) || !(w[e] > 0))
            continue;
        rank++;
        double along = (v[0][e] * r[0] + v[1][e] * r[1] + v[2][e] * r[2]) / w[e];
        for (int a = 0; a < 3; a++)
            x[a] += v[a][e] * along;
    }
    return rank;
}
