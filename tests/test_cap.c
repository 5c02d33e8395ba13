/*
 * test_cap.c - ISOSURF_EXTRACT_CAP: mc and mc33 meshes closed at the grid's
 * faces. Capped meshes are closed, manifold and oriented on fields that
 * leave the grid (gyroid, noise at many levels and seeds, a sphere cut by a
 * face, anisotropic and strided views, inverted sides), their volume is the
 * volume of f >= level inside the box (gyroid: half the box by symmetry; the
 * cut sphere: the sphere less its cap beyond the face; every sample inside:
 * the box), the uncapped mesh is the capped one's prefix, the output is the
 * same for every thread count, and other methods refuse the flag.
 */
#include "extract_util.h"
#include "mesh_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static isosurf_mesh extract_flags(const isosurf_volume *v, double level, isosurf_method m,
                                  unsigned flags, int threads)
{
    isosurf_extract_options o = {0};
    o.method = m;
    o.flags = flags;
    o.threads = threads;
    isosurf_mesh mesh;
    isosurf_error err;
    if (isosurf_extract(v, level, &o, &mesh, &err)) {
        fprintf(stderr, "extract: %s\n", err.message);
        exit(2);
    }
    return mesh;
}

#define CHECK_WATERTIGHT(r, what)                                                                  \
    CHECK_MSG((r).closed && (r).oriented && (r).nonmanifold_edges == 0 &&                         \
                  (r).nonmanifold_vertices == 0 && (r).boundary_edges == 0 &&                      \
                  (r).degenerate_triangles == 0,                                                   \
              "%s: closed %d oriented %d boundary %zu nonmanifold e/v %zu/%zu degenerate %zu",     \
              what, (r).closed, (r).oriented, (r).boundary_edges, (r).nonmanifold_edges,          \
              (r).nonmanifold_vertices, (r).degenerate_triangles)

static const isosurf_method cube_methods[2] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33};

/* The gyroid's inside is half of [-1, 1]^3 (f and -f are congruent). */
static void test_gyroid(void)
{
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 64, 0);
    for (int m = 0; m < 2; m++) {
        isosurf_mesh plain = extract_flags(&g.view, 0, cube_methods[m], 0, 1);
        isosurf_mesh cap = extract_flags(&g.view, 0, cube_methods[m], ISOSURF_EXTRACT_CAP, 1);
        isosurf_mesh cap2 = extract_flags(&g.view, 0, cube_methods[m], ISOSURF_EXTRACT_CAP, 3);
        isosurf_mesh_report r = mesh_report(&cap);
        CHECK_WATERTIGHT(r, isosurf_method_name(cube_methods[m]));
        CHECK_MSG(fabs(r.volume - 4.0) < 0.01 * 4.0, "gyroid capped volume %g, want 4",
                  r.volume);
        CHECK(meshes_identical(&cap, &cap2));
        /* The uncapped mesh comes first, unchanged. */
        CHECK(cap.vertex_count > plain.vertex_count && cap.triangle_count > plain.triangle_count);
        CHECK(memcmp(cap.positions, plain.positions, 12 * plain.vertex_count) == 0);
        CHECK(memcmp(cap.indices, plain.indices, 12 * plain.triangle_count) == 0);
        /* cap_triangles says where the caps start; each lies on one face. */
        size_t caps = 7, none = 7;
        isosurf_extract_options o = {0};
        o.method = cube_methods[m];
        o.cap_triangles = &none;
        isosurf_mesh again;
        isosurf_error err;
        CHECK_OK(isosurf_extract(&g.view, 0, &o, &again, &err), &err);
        CHECK(none == 0);
        isosurf_mesh_free(&again);
        o.flags = ISOSURF_EXTRACT_CAP;
        o.cap_triangles = &caps;
        CHECK_OK(isosurf_extract(&g.view, 0, &o, &again, &err), &err);
        CHECK(meshes_identical(&again, &cap));
        CHECK_MSG(caps == cap.triangle_count - plain.triangle_count, "cap_triangles %zu, want %zu",
                  caps, cap.triangle_count - plain.triangle_count);
        size_t off_face = 0;
        for (size_t t = cap.triangle_count - caps; t < cap.triangle_count; t++) {
            int on_one = 0;
            for (int a = 0; a < 3 && !on_one; a++)
                for (int side = -1; side <= 1; side += 2) {
                    int all = 1;
                    for (int q = 0; q < 3; q++)
                        all &= fabsf(cap.positions[3 * cap.indices[3 * t + q] + a] - side) < 1e-6f;
                    on_one |= all;
                }
            off_face += !on_one;
        }
        CHECK_MSG(off_face == 0, "%zu cap triangles off the grid's faces", off_face);
        isosurf_mesh_free(&again);
        /* Cap vertices carry the outward normal of their face. */
        for (size_t v = plain.vertex_count; v < cap.vertex_count; v++) {
            const float *n = cap.normals + 3 * v, *p = cap.positions + 3 * v;
            int ok = 0;
            for (int a = 0; a < 3; a++)
                if (fabsf(fabsf(p[a]) - 1.0f) < 1e-6f && n[a] == (p[a] > 0 ? 1.0f : -1.0f))
                    ok = 1;
            if (!ok) {
                CHECK_MSG(0, "cap vertex %zu at (%g %g %g) has normal (%g %g %g)", v, p[0], p[1],
                          p[2], n[0], n[1], n[2]);
                break;
            }
        }
        isosurf_mesh_free(&plain);
        isosurf_mesh_free(&cap);
        isosurf_mesh_free(&cap2);
    }
    isosurf_volume_data_free(&g);
}

/* A sphere of radius R centred at height c above the grid's bottom face z = 0
 * (c < R): the volume inside the box is the sphere's less the cap below z = 0. */
static void test_cut_sphere(void)
{
    const size_t nx = 61, ny = 53, nz = 47;
    const double R = 0.6, cz = 0.25, sx = 0.03, sy = 0.035, sz = 0.04;
    isosurf_volume_data d;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&d, ISOSURF_F32, nx, ny, nz, NULL, &err), &err);
    float *f = d.data;
    d.view.spacing[0] = sx, d.view.spacing[1] = sy, d.view.spacing[2] = sz;
    d.view.origin[0] = -0.9, d.view.origin[1] = -0.91, d.view.origin[2] = 0;
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                double x = -0.9 + i * sx, y = -0.91 + j * sy, z = k * sz - cz;
                f[(k * ny + j) * nx + i] = (float)(R - sqrt(x * x + y * y + z * z));
            }
    double h = R - cz; /* height of the cap below z = 0 */
    double want = 4.0 / 3.0 * M_PI * R * R * R - M_PI * h * h * (3 * R - h) / 3.0;
    for (int m = 0; m < 2; m++)
        for (int invert = 0; invert < 2; invert++) {
            unsigned flags = ISOSURF_EXTRACT_CAP | (invert ? ISOSURF_EXTRACT_INVERT : 0);
            isosurf_mesh cap = extract_flags(&d.view, 0, cube_methods[m], flags, 2);
            isosurf_mesh_report r = mesh_report(&cap);
            CHECK_WATERTIGHT(r, invert ? "cut sphere, inverted" : "cut sphere");
            double box = (nx - 1) * sx * (ny - 1) * sy * (nz - 1) * sz;
            double expect = invert ? box - want : want;
            CHECK_MSG(fabs(r.volume - expect) < 0.01 * want, "%s%s: volume %g, want %g",
                      isosurf_method_name(cube_methods[m]), invert ? " inverted" : "", r.volume,
                      expect);
            CHECK_MSG(r.euler == (invert ? 2 : 2), "euler %lld", (long long)r.euler);
            isosurf_mesh_free(&cap);
        }
    /* A flipped, strided view of the same samples closes the same way. */
    isosurf_volume v = d.view;
    v.dims[0] = 30;
    v.strides[0] = -8;
    v.strides[1] = (ptrdiff_t)(4 * nx);
    v.strides[2] = (ptrdiff_t)(4 * nx * ny);
    v.data = f + (nx - 1);
    isosurf_mesh cap = extract_flags(&v, 0, ISOSURF_METHOD_MC33, ISOSURF_EXTRACT_CAP, 2);
    isosurf_mesh_report r = mesh_report(&cap);
    CHECK_WATERTIGHT(r, "strided view");
    isosurf_mesh_free(&cap);
    isosurf_volume_data_free(&d);
}

/* Noise crosses the faces everywhere, with ambiguous squares of both kinds. */
static void test_noise(void)
{
    for (uint64_t seed = 1; seed <= 4; seed++) {
        isosurf_volume_data n = make_field(ISOSURF_FIELD_NOISE, 17 + 4 * seed, seed);
        for (int m = 0; m < 2; m++)
            for (double level = -0.3; level <= 0.31; level += 0.15) {
                isosurf_mesh cap = extract_flags(&n.view, level, cube_methods[m],
                                                 ISOSURF_EXTRACT_CAP, 1 + (int)(seed % 2));
                isosurf_mesh_report r = mesh_report(&cap);
                char what[96];
                snprintf(what, sizeof what, "noise seed %llu %s level %.2f",
                         (unsigned long long)seed, isosurf_method_name(cube_methods[m]), level);
                CHECK_WATERTIGHT(r, what);
                CHECK_MSG(r.volume > 0, "%s: volume %g", what, r.volume);
                isosurf_mesh_free(&cap);
            }
        isosurf_volume_data_free(&n);
    }
}

/* Every sample inside: the box itself; none inside: nothing. */
static void test_one_sided(void)
{
    isosurf_volume_data s = make_field(ISOSURF_FIELD_SPHERE, 20, 0);
    for (int m = 0; m < 2; m++) {
        isosurf_mesh box = extract_flags(&s.view, -10, cube_methods[m], ISOSURF_EXTRACT_CAP, 1);
        isosurf_mesh_report r = mesh_report(&box);
        CHECK_WATERTIGHT(r, "all inside");
        CHECK(r.euler == 2 && r.components == 1);
        CHECK_NEAR(r.volume, 8.0, 1e-5);
        CHECK_NEAR(r.area, 24.0, 1e-5);
        isosurf_mesh_free(&box);
        isosurf_mesh none = extract_flags(&s.view, 10, cube_methods[m], ISOSURF_EXTRACT_CAP, 1);
        CHECK(none.triangle_count == 0 && none.vertex_count == 0);
        isosurf_mesh_free(&none);
    }
    isosurf_volume_data_free(&s);
}

static void test_other_methods_refuse(void)
{
    isosurf_volume_data s = make_field(ISOSURF_FIELD_SPHERE, 12, 0);
    const isosurf_method others[] = {ISOSURF_METHOD_SN, ISOSURF_METHOD_MT, ISOSURF_METHOD_DC,
                                     ISOSURF_METHOD_MDC};
    for (size_t i = 0; i < sizeof others / sizeof others[0]; i++) {
        isosurf_extract_options o = {0};
        o.method = others[i];
        o.flags = ISOSURF_EXTRACT_CAP;
        isosurf_mesh m;
        isosurf_error err;
        CHECK(isosurf_extract(&s.view, 0, &o, &m, &err) == ISOSURF_ERR_UNSUPPORTED);
        char want[96];
        snprintf(want, sizeof want, "extract: capping works with mc and mc33, not %s",
                 isosurf_method_name(others[i]));
        CHECK_MSG(strcmp(err.message, want) == 0, "message: %s", err.message);
    }
    isosurf_volume_data_free(&s);
}

int main(void)
{
    test_gyroid();
    test_cut_sphere();
    test_noise();
    test_one_sided();
    test_other_methods_refuse();
    return test_finish("test_cap");
}
