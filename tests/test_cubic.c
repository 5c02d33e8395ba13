/*
 * test_cubic.c - ISOSURF_INTERP_CUBIC (issue 31) moves vertices and
 * normals only: for mc, mc33 and mt the cubic mesh has the linear mesh's
 * vertex count and triangles, index for index, each vertex on the linear
 * vertex's edge, and the same closedness, manifoldness, Euler number and no
 * zero-area triangle or self-intersection where the linear mesh has none;
 * for sn, dc and mdc the same counts and topology. On the gen: fields, seeded
 * noise, random {0, 1, 2} grids (samples at the level everywhere),
 * quantised u8 data, NaN and Inf samples, strided views and caps. Also:
 * output identical for every thread count, vertices of a field that is cubic
 * along every grid line on its level set (the interpolant is then exact, at
 * the border too), a linear field's vertices where linear puts them, and a
 * bad interp value rejected. Accuracy is test_cubic_accuracy.c's.
 */
#include "extract_util.h"

static const isosurf_method all_methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33,
                                             ISOSURF_METHOD_MT, ISOSURF_METHOD_SN,
                                             ISOSURF_METHOD_DC, ISOSURF_METHOD_MDC};

static int grid_method(isosurf_method m)
{
    return m == ISOSURF_METHOD_MC || m == ISOSURF_METHOD_MC33 || m == ISOSURF_METHOD_MT;
}

static isosurf_mesh extract_with(const isosurf_volume *v, double level, isosurf_method method,
                                 isosurf_interp interp, unsigned flags, int threads)
{
    isosurf_extract_options o = {0};
    o.method = method;
    o.interp = interp;
    o.flags = flags;
    o.threads = threads;
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_extract(v, level, &o, &m, &err) != ISOSURF_OK) {
        fprintf(stderr, "extract_with: %s\n", err.message);
        exit(2);
    }
    return m;
}

static isosurf_mesh_report report_of(const isosurf_mesh *m)
{
    isosurf_mesh_report r;
    isosurf_error err;
    if (isosurf_mesh_check(m, &r, NULL, &err) != ISOSURF_OK) {
        fprintf(stderr, "report_of: %s\n", err.message);
        exit(2);
    }
    return r;
}

static size_t self_intersections(const isosurf_mesh *m)
{
    isosurf_self_intersection_report r;
    isosurf_error err;
    CHECK_OK(isosurf_mesh_self_intersections(m, 0, NULL, &r, &err), &err);
    return r.count;
}

/* Each cubic vertex is on the linear vertex's edge: every coordinate is
 * the linear one or within one spacing of it, and finite. */
static int on_same_edges(const isosurf_mesh *lin, const isosurf_mesh *cub, const double h[3],
                         size_t *moved)
{
    for (size_t q = 0; q < 3 * lin->vertex_count; q++) {
        float a = lin->positions[q], b = cub->positions[q];
        if (!isfinite(b) || fabs((double)a - (double)b) > h[q % 3] * (1 + 1e-6))
            return 0;
        *moved += a != b;
    }
    return 1;
}

/* The linear and the cubic mesh of one input, for every method. */
static void compare_methods(const char *what, const isosurf_volume *v, double level,
                            unsigned flags)
{
    double h[3];
    for (int a = 0; a < 3; a++)
        h[a] = v->spacing[a] == 0 ? 1.0 : fabs(v->spacing[a]);
    for (int mi = 0; mi < 6; mi++) {
        isosurf_method m = all_methods[mi];
        if ((flags & ISOSURF_EXTRACT_CAP) && m != ISOSURF_METHOD_MC && m != ISOSURF_METHOD_MC33)
            continue;
        const char *name = isosurf_method_name(m);
        isosurf_mesh lin = extract_with(v, level, m, ISOSURF_INTERP_LINEAR, flags, 1);
        isosurf_mesh cub = extract_with(v, level, m, ISOSURF_INTERP_CUBIC, flags, 1);
        CHECK_MSG(lin.vertex_count == cub.vertex_count && lin.triangle_count == cub.triangle_count,
                  "%s %s: %zu/%zu vertices, %zu/%zu triangles", what, name, cub.vertex_count,
                  lin.vertex_count, cub.triangle_count, lin.triangle_count);
        if (lin.vertex_count != cub.vertex_count || lin.triangle_count != cub.triangle_count)
            goto next;
        isosurf_mesh_report rl = report_of(&lin), rc = report_of(&cub);
        CHECK_MSG(rl.closed == rc.closed && rl.oriented == rc.oriented &&
                      rl.boundary_edges == rc.boundary_edges &&
                      rl.nonmanifold_edges == rc.nonmanifold_edges &&
                      rl.nonmanifold_vertices == rc.nonmanifold_vertices &&
                      rl.euler == rc.euler && rl.components == rc.components,
                  "%s %s: topology differs (closed %d/%d euler %lld/%lld nm-edges %zu/%zu)", what,
                  name, rc.closed, rl.closed, rc.euler, rl.euler, rc.nonmanifold_edges,
                  rl.nonmanifold_edges);
        if (m == ISOSURF_METHOD_DC || m == ISOSURF_METHOD_MDC)
            goto next; /* their vertices leave cells; zero-area triangles possible */
        CHECK_MSG(rc.degenerate_triangles == 0, "%s %s: %zu zero-area triangles", what, name,
                  rc.degenerate_triangles);
        if (!grid_method(m))
            goto next; /* sn: the split diagonals follow the vertices */
        CHECK_MSG(memcmp(lin.indices, cub.indices, 3 * lin.triangle_count * sizeof(uint32_t)) == 0,
                  "%s %s: triangles differ", what, name);
        size_t moved = 0;
        CHECK_MSG(on_same_edges(&lin, &cub, h, &moved), "%s %s: a vertex left its edge", what,
                  name);
        if (lin.vertex_count > 100)
            CHECK_MSG(moved > 0, "%s %s: cubic moved no vertex", what, name);
        if (lin.vertex_count < 40000 && self_intersections(&lin) == 0)
            CHECK_MSG(self_intersections(&cub) == 0, "%s %s: cubic self-intersects", what, name);
    next:
        isosurf_mesh_free(&lin);
        isosurf_mesh_free(&cub);
    }
}

static void check_fields(void)
{
    static const struct {
        isosurf_field_kind kind;
        size_t n;
    } fields[] = {{ISOSURF_FIELD_SPHERE, 20},    {ISOSURF_FIELD_TORUS, 24},
                  {ISOSURF_FIELD_GYROID, 24},    {ISOSURF_FIELD_METABALLS, 26},
                  {ISOSURF_FIELD_NOISE, 19},     {ISOSURF_FIELD_SADDLE, 12},
                  {ISOSURF_FIELD_BOX, 17}};
    for (size_t q = 0; q < sizeof fields / sizeof fields[0]; q++) {
        isosurf_volume_data d = make_field(fields[q].kind, fields[q].n, 3);
        const isosurf_field_info *info = isosurf_field_get_info(fields[q].kind);
        compare_methods(info->name, &d.view, info->level, 0);
        if (!info->closed) {
            char what[64];
            snprintf(what, sizeof what, "%s capped", info->name);
            compare_methods(what, &d.view, info->level, ISOSURF_EXTRACT_CAP);
        }
        isosurf_volume_data_free(&d);
    }
    /* closed meshes stay closed, manifold and without zero-area triangles */
    isosurf_volume_data t = make_field(ISOSURF_FIELD_TORUS, 28, 0);
    for (int mi = 0; mi < 3; mi++) {
        isosurf_mesh m = extract_with(&t.view, 0.0, all_methods[mi], ISOSURF_INTERP_CUBIC, 0, 0);
        isosurf_mesh_report r = report_of(&m);
        CHECK_CLOSED_MANIFOLD(r, isosurf_method_name(all_methods[mi]));
        CHECK(r.genus == 1);
        isosurf_mesh_free(&m);
    }
    isosurf_volume_data_free(&t);
}

/* Random {0, 1, 2} grids: about a third of the samples exactly at the
 * level, so crossings at the samples (the margin) and plateaus everywhere;
 * quantised u8 data; NaN and Inf samples; a strided view. */
static void check_hard_inputs(void)
{
    uint64_t s = 31;
    for (int trial = 0; trial < 8; trial++) {
        isosurf_volume_data t = make_ternary(&s, trial);
        char what[64];
        snprintf(what, sizeof what, "ternary %d", trial);
        compare_methods(what, &t.view, 1.0, 0);
        isosurf_volume_data_free(&t);
    }
    /* a sphere quantised to u8 */
    size_t n = 21;
    isosurf_volume_data q;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&q, ISOSURF_U8, n, n, n, NULL, &err), &err);
    uint8_t *d = q.data;
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                double x = (double)i - 10.2, y = (double)j - 9.7, z = (double)k - 10.1;
                double r = sqrt(x * x + y * y + z * z);
                d[(k * n + j) * n + i] = (uint8_t)(r > 9.5 ? 0 : 255.0 * (1.0 - r / 9.5));
            }
    compare_methods("u8 sphere", &q.view, 100.0, 0);
    isosurf_volume_data_free(&q);

    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 22, 0);
    sprinkle_nan_inf(&f);
    compare_methods("sphere with NaN and Inf", &f.view, 0.0, 0);
    isosurf_volume_data_free(&f);

    /* every other sample of a gyroid, through strides, spacing not 1 */
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 41, 0);
    isosurf_volume sv = g.view;
    for (int a = 0; a < 3; a++)
        sv.dims[a] = 21;
    sv.strides[0] = 2 * (ptrdiff_t)sizeof(float);
    sv.strides[1] = 2 * (ptrdiff_t)(41 * sizeof(float));
    sv.strides[2] = 2 * (ptrdiff_t)(41 * 41 * sizeof(float));
    sv.spacing[0] = 0.5;
    sv.spacing[1] = 1.25;
    sv.spacing[2] = 2.0;
    compare_methods("strided gyroid", &sv, 0.1, 0);
    isosurf_volume_data_free(&g);

    /* three samples along z: quadratic there; two along y: linear */
    isosurf_volume_data thin = make_field(ISOSURF_FIELD_NOISE, 9, 4);
    thin.view.dims[1] = 2;
    thin.view.dims[2] = 3;
    thin.view.strides[0] = (ptrdiff_t)sizeof(float);
    thin.view.strides[1] = (ptrdiff_t)(9 * sizeof(float));
    thin.view.strides[2] = (ptrdiff_t)(81 * sizeof(float));
    compare_methods("thin noise", &thin.view, 0.0, 0);
    isosurf_volume_data_free(&thin);
}

static void check_threads(void)
{
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 33, 0);
    isosurf_volume_data n = make_field(ISOSURF_FIELD_NOISE, 29, 5);
    for (int mi = 0; mi < 6; mi++) {
        isosurf_extract_options o = {0};
        o.method = all_methods[mi];
        o.interp = ISOSURF_INTERP_CUBIC;
        char what[64];
        snprintf(what, sizeof what, "cubic %s", isosurf_method_name(o.method));
        check_threads_identical(&g.view, 0.0, &o, 4, what);
        check_threads_identical(&n.view, 0.05, &o, 3, what);
    }
    isosurf_volume_data_free(&g);
    isosurf_volume_data_free(&n);
}

/* f = x^3 + 0.5 y^3 - 0.25 z^3 + 0.3 x y: a cubic along every grid line,
 * so the interpolant through any four samples of a line is exact, and the
 * derivative stencils too: vertices on the level set, normals the exact
 * ones, up to rounding; border edges included. */
static double cubic_field(const double p[3], double g[3])
{
    double x = p[0], y = p[1], z = p[2];
    g[0] = 3 * x * x + 0.3 * y;
    g[1] = 1.5 * y * y + 0.3 * x;
    g[2] = -0.75 * z * z;
    return x * x * x + 0.5 * y * y * y - 0.25 * z * z * z + 0.3 * x * y;
}

static void check_exact_on_cubics(void)
{
    size_t n = 13;
    isosurf_volume_data d;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&d, ISOSURF_F64, n, n, n, NULL, &err), &err);
    double *f = d.data, h = 0.17, o = -1.02;
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                double p[3] = {o + (double)i * h, o + (double)j * h, o + (double)k * h}, g[3];
                f[(k * n + j) * n + i] = cubic_field(p, g);
            }
    for (int a = 0; a < 3; a++) {
        d.view.spacing[a] = h;
        d.view.origin[a] = o;
    }
    const double level = 0.05;
    for (int mi = 0; mi < 2; mi++) { /* mc, mc33: grid edges only */
        isosurf_mesh lin = extract_with(&d.view, level, all_methods[mi], ISOSURF_INTERP_LINEAR, 0, 1);
        isosurf_mesh cub = extract_with(&d.view, level, all_methods[mi], ISOSURF_INTERP_CUBIC, 0, 1);
        double worst_lin = 0, worst = 0, worst_angle = 0;
        for (size_t v = 0; v < cub.vertex_count; v++) {
            double p[3], pl[3], g[3], gl[3];
            for (int a = 0; a < 3; a++) {
                p[a] = cub.positions[3 * v + (size_t)a];
                pl[a] = lin.positions[3 * v + (size_t)a];
            }
            double r = fabs(cubic_field(p, g) - level), gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            double rl = fabs(cubic_field(pl, gl) - level);
            if (gn < 0.05)
                continue; /* near a critical point the distance is ill-conditioned */
            worst = fmax(worst, r / gn);
            worst_lin = fmax(worst_lin, rl / gn);
            double dot = 0;
            for (int a = 0; a < 3; a++)
                dot += -g[a] / gn * cub.normals[3 * v + (size_t)a];
            worst_angle = fmax(worst_angle, acos(fmin(1.0, dot)));
        }
        /* float positions: about 1e-7 of the coordinates */
        CHECK_MSG(worst < 2e-6, "%s: cubic vertex %.3g off a cubic's level set (linear %.3g)",
                  isosurf_method_name(all_methods[mi]), worst, worst_lin);
        CHECK_MSG(worst_lin > 1e-3, "linear %.3g: the field is not curved enough to tell", worst_lin);
        CHECK_MSG(worst_angle < 2e-3, "%s: cubic normal %.3g rad off",
                  isosurf_method_name(all_methods[mi]), worst_angle);
        isosurf_mesh_free(&lin);
        isosurf_mesh_free(&cub);
    }
    /* a linear field: the cubic's root is the line's */
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                f[(k * n + j) * n + i] = 0.3 * (double)i - 0.7 * (double)j + 0.45 * (double)k;
    for (int mi = 0; mi < 3; mi++) {
        isosurf_mesh lin = extract_with(&d.view, 0.4, all_methods[mi], ISOSURF_INTERP_LINEAR, 0, 1);
        isosurf_mesh cub = extract_with(&d.view, 0.4, all_methods[mi], ISOSURF_INTERP_CUBIC, 0, 1);
        CHECK(lin.vertex_count == cub.vertex_count && lin.vertex_count > 0);
        double worst = 0, worst_n = 0;
        for (size_t q = 0; q < 3 * lin.vertex_count && lin.vertex_count == cub.vertex_count; q++) {
            worst = fmax(worst, fabs((double)lin.positions[q] - (double)cub.positions[q]));
            worst_n = fmax(worst_n, fabs((double)lin.normals[q] - (double)cub.normals[q]));
        }
        CHECK_MSG(worst < 1e-6 && worst_n < 1e-6, "%s: linear field: vertices %.3g, normals %.3g apart",
                  isosurf_method_name(all_methods[mi]), worst, worst_n);
        isosurf_mesh_free(&lin);
        isosurf_mesh_free(&cub);
    }
    isosurf_volume_data_free(&d);
}

static void check_errors(void)
{
    isosurf_volume_data d = make_field(ISOSURF_FIELD_SPHERE, 8, 0);
    isosurf_extract_options o = {0};
    o.interp = (isosurf_interp)2;
    isosurf_mesh m;
    isosurf_error err;
    CHECK(isosurf_extract(&d.view, 0.0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "interp") != NULL);
    CHECK(m.positions == NULL);
    isosurf_part part = {8, 0, 0, 7, 0};
    CHECK(isosurf_extract_part(&d.view, 0.0, &o, &part, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    /* the estimate's counts are the linear ones */
    o.interp = ISOSURF_INTERP_CUBIC;
    isosurf_extract_estimate e;
    CHECK_OK(isosurf_extract_estimate_memory(&d.view, 0.0, &o, &e, &err), &err);
    CHECK_OK(isosurf_extract(&d.view, 0.0, &o, &m, &err), &err);
    CHECK(e.vertices == m.vertex_count && e.triangles == m.triangle_count);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&d);
}

int main(void)
{
    check_errors();
    check_exact_on_cubics();
    check_fields();
    check_hard_inputs();
    check_threads();
    return test_finish("test_cubic");
}
