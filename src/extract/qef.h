/*
 * qef.h - the quadratic error function of dual contouring (Ju, Losasso,
 * Schaefer & Warren, "Dual contouring of Hermite data", SIGGRAPH 2002):
 * E(x) = sum_i (n_i . (x - p_i))^2 over a cell's Hermite samples (crossing
 * p_i, unit normal n_i), kept as A^T A, A^T b, b^T b and the mass point, and
 * minimised by a truncated pseudo-inverse about the mass point. Those sums
 * add: the QEF of a block of cells is the sum of its cells' (isosurf__qef_merge), as
 * the adaptive octree of dc_octree.c uses.
 */
#ifndef ISOSURF_QEF_H
#define ISOSURF_QEF_H

#include <stddef.h>

typedef struct qef {
    double ata[6];   /* A^T A: xx, xy, xz, yy, yz, zz */
    double atb[3];   /* A^T b, b_i = n_i . p_i */
    double btb;      /* b^T b */
    double mass[3];  /* sum of the points */
    size_t points;   /* points added (planes or not) */
} qef;

void isosurf__qef_init(qef *q);
/* Adds crossing p with unit normal n (the plane through p with normal n).
 * n NULL: the point only counts towards the mass point. */
void isosurf__qef_add(qef *q, const double p[3], const double n[3]);

/* Adds r to q, r's points moved by t (r's frame has its origin at t in q's):
 * A^T b gains A^T A t, b^T b gains 2 t . A^T b + t^T A^T A t. */
void isosurf__qef_merge(qef *q, const qef *r, const double t[3]);

/* E(x) = x^T A^T A x - 2 x . A^T b + b^T b, at least 0: the sum of the
 * squared distances from x to the planes. */
double isosurf__qef_error(const qef *q, const double x[3]);

/*
 * Writes the minimiser of E nearest the mass point m (points > 0):
 *   x = m + V S^+ V^T (A^T b - A^T A m),  A^T A = V S V^T,
 * where S^+ inverts the eigenvalues lambda whose singular value sqrt(lambda)
 * is at least `threshold` times the largest one and zeroes the rest (so a
 * flat patch puts x at m projected onto the plane, a crease on the crease
 * line nearest m, a corner at the corner). Returns the rank used (0..3).
 */
int isosurf__qef_solve(const qef *q, double threshold, double x[3]);

/* The eigen-decomposition of a symmetric 3x3 matrix (ata layout) by cyclic
 * Jacobi rotations: eigenvalues in w, eigenvectors in the columns of v
 * (v[row][col]). Exposed for the tests. */
void isosurf__qef_eigen_sym3(const double ata[6], double w[3], double v[3][3]);

#endif /* ISOSURF_QEF_H */
