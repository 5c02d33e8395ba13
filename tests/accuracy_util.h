/*
 * accuracy_util.h - how far an extracted mesh is from the exact level set
 * of an analytic field, for test_cubic_accuracy.c and bench/accuracy.c
 * (ISOSURF_INTERP_CUBIC against linear, issue 31).
 *
 * Fields, sampled in double on n^3 grids over [-1, 1]^3 (the gen: frame,
 * spacing 2 / (n - 1), origin -1), object = high values:
 *   blob    a Gaussian exp(-|p - c|^2 / (2 s^2)), s = 0.35, centre off the
 *           grid's symmetry; level 0.5: a sphere of radius s sqrt(2 ln 2)
 *   torus   gen:torus (0.25 - distance to the circle R = 0.55), level 0
 *   gyroid  gen:gyroid, level 0 (reaches the border: no area or volume)
 * Vertex error: the distance to the level set by Newton projection along
 * the exact gradient; normal error: the angle to the exact outward normal
 * at the projected point.
 */
#ifndef ISOSURF_ACCURACY_UTIL_H
#define ISOSURF_ACCURACY_UTIL_H

#include <isosurf.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ACC_PI 3.14159265358979323846

typedef enum acc_field { ACC_BLOB, ACC_TORUS, ACC_GYROID, ACC_FIELD_COUNT } acc_field;

static const char *const acc_field_names[ACC_FIELD_COUNT] = {"blob", "torus", "gyroid"};

#define ACC_BLOB_S 0.35
static const double acc_blob_centre[3] = {0.0317, -0.0471, 0.0229};

static double acc_level(acc_field f)
{
    return f == ACC_BLOB ? 0.5 : 0.0;
}

/* The exact value and gradient at p. */
static double acc_eval(acc_field f, const double p[3], double g[3])
{
    if (f == ACC_BLOB) {
        double d[3], r2 = 0, inv = 1.0 / (2.0 * ACC_BLOB_S * ACC_BLOB_S);
        for (int a = 0; a < 3; a++) {
            d[a] = p[a] - acc_blob_centre[a];
            r2 += d[a] * d[a];
        }
        double e = exp(-r2 * inv);
        for (int a = 0; a < 3; a++)
            g[a] = -2.0 * inv * d[a] * e;
        return e;
    }
    double v;
    isosurf_field_eval(f == ACC_TORUS ? ISOSURF_FIELD_TORUS : ISOSURF_FIELD_GYROID, 0, p, &v, g,
                       NULL);
    return v;
}

/* Exact area and enclosed volume at the level; NaN for the gyroid. */
static void acc_exact_measures(acc_field f, double *area, double *volume)
{
    if (f == ACC_BLOB) {
        double r = ACC_BLOB_S * sqrt(2.0 * log(2.0));
        *area = 4.0 * ACC_PI * r * r;
        *volume = 4.0 / 3.0 * ACC_PI * r * r * r;
    } else if (f == ACC_TORUS) {
        *area = 4.0 * ACC_PI * ACC_PI * 0.55 * 0.25;
        *volume = 2.0 * ACC_PI * ACC_PI * 0.55 * 0.25 * 0.25;
    } else {
        *area = *volume = NAN;
    }
}

/* The field on an n^3 f64 grid (free with isosurf_volume_data_free). */
static isosurf_volume_data acc_sample(acc_field f, size_t n)
{
    isosurf_volume_data v;
    isosurf_error err;
    if (isosurf_volume_data_alloc(&v, ISOSURF_F64, n, n, n, NULL, &err)) {
        fprintf(stderr, "acc_sample: %s\n", err.message);
        exit(2);
    }
    double h = 2.0 / (double)(n - 1), *d = v.data;
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                double p[3] = {-1.0 + (double)i * h, -1.0 + (double)j * h, -1.0 + (double)k * h}, g[3];
                d[(k * n + j) * n + i] = acc_eval(f, p, g);
            }
    for (int a = 0; a < 3; a++) {
        v.view.spacing[a] = h;
        v.view.origin[a] = -1.0;
    }
    return v;
}

typedef struct acc_errors {
    double max_dist, mean_dist;   /* world units */
    double max_dist_free;         /* over the vertices not held at ISOSURF_EDGE_MARGIN */
    double max_angle, mean_angle; /* degrees (NaN without normals) */
    double area_error, volume_error; /* relative, absolute value (NaN: unknown) */
    size_t vertices, triangles;
} acc_errors;

/* Projects x onto the level set along the exact gradient; the distance. */
static double acc_project(acc_field f, const double x0[3], double level, double normal[3])
{
    double x[3] = {x0[0], x0[1], x0[2]}, g[3];
    for (int it = 0; it < 50; it++) {
        double v = acc_eval(f, x, g) - level, g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if (!(g2 > 0))
            break;
        double s = v / g2, step2 = 0;
        for (int a = 0; a < 3; a++) {
            x[a] -= s * g[a];
            step2 += s * g[a] * s * g[a];
        }
        if (step2 < 1e-32)
            break;
    }
    acc_eval(f, x, g);
    double len = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int a = 0; a < 3; a++)
        normal[a] = len > 0 ? -g[a] / len : 0.0; /* outward: down the field */
    double d2 = 0;
    for (int a = 0; a < 3; a++)
        d2 += (x[a] - x0[a]) * (x[a] - x0[a]);
    return sqrt(d2);
}

/* The errors of mesh m extracted from the field's n^3 grid. */
static acc_errors acc_measure(acc_field f, const isosurf_mesh *m, size_t n)
{
    const double h = 2.0 / (double)(n - 1);
    acc_errors e;
    memset(&e, 0, sizeof e);
    double level = acc_level(f), sum_d = 0, sum_a = 0;
    for (size_t v = 0; v < m->vertex_count; v++) {
        double x[3], nx[3];
        for (int a = 0; a < 3; a++)
            x[a] = m->positions[3 * v + (size_t)a];
        double d = acc_project(f, x, level, nx);
        sum_d += d;
        if (d > e.max_dist)
            e.max_dist = d;
        /* a vertex on a grid edge (mc, mc33, mt) within 1.5 margins of a
         * sample was (or may have been) moved there by the clamp */
        double off = 0.5;
        for (int a = 0; a < 3; a++) {
            double u = (x[a] + 1.0) / h, r = fabs(u - floor(u + 0.5));
            if (r > 1e-4 && r < off)
                off = r;
        }
        if (off > 1.5 * ISOSURF_EDGE_MARGIN && d > e.max_dist_free)
            e.max_dist_free = d;
        if (m->normals) {
            /* atan2 of the cross and dot products: acos of a dot product
             * near 1 would see the float normals' rounding (1e-4 rad) */
            const float *nm = m->normals + 3 * v;
            double cr[3] = {nx[1] * nm[2] - nx[2] * nm[1], nx[2] * nm[0] - nx[0] * nm[2],
                            nx[0] * nm[1] - nx[1] * nm[0]};
            double dot = nx[0] * nm[0] + nx[1] * nm[1] + nx[2] * nm[2];
            double ang = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), dot) * 180.0 /
                         ACC_PI;
            sum_a += ang;
            if (ang > e.max_angle)
                e.max_angle = ang;
        }
    }
    double nv = m->vertex_count ? (double)m->vertex_count : 1.0;
    e.mean_dist = sum_d / nv;
    e.mean_angle = m->normals ? sum_a / nv : NAN;
    if (!m->normals)
        e.max_angle = NAN;
    double area, volume;
    acc_exact_measures(f, &area, &volume);
    isosurf_mesh_report r;
    isosurf_error err;
    e.area_error = e.volume_error = NAN;
    if (area == area && isosurf_mesh_check(m, &r, NULL, &err) == ISOSURF_OK) {
        e.area_error = fabs(r.area - area) / area;
        e.volume_error = fabs(r.volume - volume) / volume;
    }
    e.vertices = m->vertex_count;
    e.triangles = m->triangle_count;
    return e;
}

/* Extracts field f at n with `method` and `interp` and measures it. */
static acc_errors acc_run(acc_field f, size_t n, isosurf_method method, isosurf_interp interp,
                          int threads)
{
    isosurf_volume_data v = acc_sample(f, n);
    isosurf_extract_options o = {0};
    o.method = method;
    o.interp = interp;
    o.threads = threads;
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_extract(&v.view, acc_level(f), &o, &m, &err) != ISOSURF_OK) {
        fprintf(stderr, "acc_run: %s\n", err.message);
        exit(2);
    }
    acc_errors e = acc_measure(f, &m, n);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&v);
    return e;
}

/* The least-squares slope of log(err) against log(h), h = 2 / (n - 1):
 * the order of convergence. */
static double acc_order(const size_t *n, const double *err, int count)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int q = 0; q < count; q++) {
        double x = log(2.0 / (double)(n[q] - 1)), y = log(err[q]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (count * sxy - sx * sy) / (count * sxx - sx * sx);
}

#endif /* ISOSURF_ACCURACY_UTIL_H */
