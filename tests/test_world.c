/*
 * test_world.c - world coordinates (isosurf_mesh_to_world and the readers'
 * orientation) on an oblique, anisotropic volume with a known answer.
 *
 * A sphere of radius 7.5 around a world point c is sampled (f = r - |p - c|)
 * on a grid rotated 30 degrees about z and 20 degrees about x, spacing
 * (0.7, 1.1, 1.9), origin O != 0, and written byte by byte (not with the
 * library's writers) as NIfTI-1 with an sform, NIfTI-1 with a qform only,
 * NIfTI-2 with an sform, NRRD in RAS, LPS and LAS, MetaImage (LPS,
 * TransformMatrix) and VTK XML ImageData (Direction). For every file: the
 * space, direction, spacing and origin read back; the world mesh has every
 * vertex within the discretisation error of the analytic sphere around c
 * (in the output's convention), is closed and oriented outward (enclosed
 * volume ~ 4/3 pi r^3, normals pointing away from c), keeps the index
 * frame's area and volume, and equals the first file's mesh vertex by
 * vertex within float rounding (LPS output of RAS and LPS inputs alike). A
 * mirrored grid (qform with qfac -1: det D < 0) keeps outward winding.
 * Files without orientation keep their bytes. Bad directions (NaN,
 * singular, zero columns, a quaternion past unit length) are FORMAT errors
 * naming the file and the field.
 */
#include "test_bytes.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NX 40
#define NY 30
#define NZ 22
#define RADIUS 7.5

static const double SP[3] = {0.7, 1.1, 1.9};
static const double ORG[3] = {12.5, -7.25, 30.0};
static const double CENTRE_INDEX[3] = {19.3, 14.6, 10.7};

typedef struct geometry {
    double d[3][3];  /* direction, columns = index axes (RAS) */
    double o[3];     /* world point of sample (0, 0, 0), RAS */
} geometry;

static double R[3][3];  /* Rz(30) Rx(20) */
static double CENTRE[3]; /* the sphere's centre, RAS */

static void make_rotation(void)
{
    double a = 30 * M_PI / 180, b = 20 * M_PI / 180;
    double rz[3][3] = {{cos(a), -sin(a), 0}, {sin(a), cos(a), 0}, {0, 0, 1}};
    double rx[3][3] = {{1, 0, 0}, {0, cos(b), -sin(b)}, {0, sin(b), cos(b)}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            R[i][j] = 0;
            for (int k = 0; k < 3; k++)
                R[i][j] += rz[i][k] * rx[k][j];
        }
    for (int r = 0; r < 3; r++) {
        CENTRE[r] = ORG[r];
        for (int c = 0; c < 3; c++)
            CENTRE[r] += R[r][c] * CENTRE_INDEX[c] * SP[c];
    }
}

static void world_of(const geometry *g, double i, double j, double k, double p[3])
{
    double u[3] = {i * SP[0], j * SP[1], k * SP[2]};
    for (int r = 0; r < 3; r++)
        p[r] = g->o[r] + g->d[r][0] * u[0] + g->d[r][1] * u[1] + g->d[r][2] * u[2];
}

/* The samples, x fastest, f32. */
static float *sample_sphere(const geometry *g)
{
    float *f = malloc(sizeof *f * NX * NY * NZ);
    for (int k = 0; k < NZ; k++)
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++) {
                double p[3];
                world_of(g, i, j, k, p);
                double dx = p[0] - CENTRE[0], dy = p[1] - CENTRE[1], dz = p[2] - CENTRE[2];
                f[i + NX * (j + NY * k)] = (float)(RADIUS - sqrt(dx * dx + dy * dy + dz * dz));
            }
    return f;
}

static void put_samples(bytes *b, const float *f)
{
    for (size_t n = 0; n < (size_t)NX * NY * NZ; n++)
        b_f32(b, f[n], 0);
}

/* ---- files --------------------------------------------------------------- */

static bytes nifti1_base(const float pixdim0)
{
    const int dim[8] = {3, NX, NY, NZ, 1, 1, 1, 1};
    const float pixdim[8] = {pixdim0, (float)SP[0], (float)SP[1], (float)SP[2], 0, 0, 0, 0};
    return b_nifti1_header(0, 16, 32, dim, pixdim, 352); /* float32 */
}

/* srow = [D diag(SP) | O]; `poison` (if not NULL) overrides srow_y[0]. */
static void write_nifti_sform(const char *path, const geometry *g, const float *f,
                              const double *poison, int singular)
{
    bytes b = nifti1_base(1);
    b_set_uint(&b, 254, 1, 2, 0); /* sform_code: scanner anatomical */
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            int cc = singular && c == 2 ? 0 : c; /* the third column = the first */
            b_set_f32(&b, 280 + 16 * (size_t)r + 4 * (size_t)c,
                      (float)(g->d[r][cc] * SP[cc]), 0);
        }
        b_set_f32(&b, 280 + 16 * (size_t)r + 12, (float)g->o[r], 0);
    }
    if (poison)
        b_set_f32(&b, 296, (float)*poison, 0);
    put_samples(&b, f);
    test_write_file(path, b.p, b.n);
    b_free(&b);
}

/* The quaternion (b, c, d) of a rotation with trace > -1. */
static void quaternion(const double r[3][3], double q[3])
{
    double a = 0.5 * sqrt(1 + r[0][0] + r[1][1] + r[2][2]);
    q[0] = (r[2][1] - r[1][2]) / (4 * a);
    q[1] = (r[0][2] - r[2][0]) / (4 * a);
    q[2] = (r[1][0] - r[0][1]) / (4 * a);
}

static void write_nifti_qform(const char *path, const double o[3], float qfac, const float *f,
                              const double *quat_override)
{
    bytes b = nifti1_base(qfac);
    b_set_uint(&b, 252, 1, 2, 0); /* qform_code */
    double q[3];
    quaternion(R, q);
    if (quat_override)
        memcpy(q, quat_override, sizeof q);
    for (int c = 0; c < 3; c++) {
        b_set_f32(&b, 256 + 4 * (size_t)c, (float)q[c], 0);
        b_set_f32(&b, 268 + 4 * (size_t)c, (float)o[c], 0);
    }
    put_samples(&b, f);
    test_write_file(path, b.p, b.n);
    b_free(&b);
}

static void write_nifti2_sform(const char *path, const geometry *g, const float *f)
{
    const int64_t dim[8] = {3, NX, NY, NZ, 1, 1, 1, 1};
    const double pixdim[8] = {1, SP[0], SP[1], SP[2], 0, 0, 0, 0};
    bytes b = b_nifti2_header(0, 16, 32, dim, pixdim);
    b_set_uint(&b, 348, 1, 4, 0); /* sform_code */
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            b_set_f64(&b, 400 + 32 * (size_t)r + 8 * (size_t)c, g->d[r][c] * SP[c], 0);
        b_set_f64(&b, 400 + 32 * (size_t)r + 24, g->o[r], 0);
    }
    put_samples(&b, f);
    test_write_file(path, b.p, b.n);
    b_free(&b);
}

/* `sx`, `sy`: signs that take RAS to the file's space (LPS: -1 -1; LAS: -1 1). */
static void write_nrrd(const char *path, const char *space, int sx, int sy, const geometry *g,
                       const float *f, const char *directions_override)
{
    double m[3] = {sx, sy, 1};
    char dirs[512], head[1024];
    snprintf(dirs, sizeof dirs, "(%.17g,%.17g,%.17g) (%.17g,%.17g,%.17g) (%.17g,%.17g,%.17g)",
             m[0] * g->d[0][0] * SP[0], m[1] * g->d[1][0] * SP[0], g->d[2][0] * SP[0],
             m[0] * g->d[0][1] * SP[1], m[1] * g->d[1][1] * SP[1], g->d[2][1] * SP[1],
             m[0] * g->d[0][2] * SP[2], m[1] * g->d[1][2] * SP[2], g->d[2][2] * SP[2]);
    snprintf(head, sizeof head,
             "NRRD0004\ntype: float\ndimension: 3\nspace: %s\nsizes: %d %d %d\n"
             "space directions: %s\nspace origin: (%.17g,%.17g,%.17g)\nendian: little\n"
             "encoding: raw\n\n",
             space, NX, NY, NZ, directions_override ? directions_override : dirs,
             m[0] * g->o[0], m[1] * g->o[1], g->o[2]);
    bytes b = {0};
    b_str(&b, head);
    put_samples(&b, f);
    test_write_file(path, b.p, b.n);
    b_free(&b);
}

/* LPS; TransformMatrix lists axis 0's world vector first (as ITK writes it). */
static void write_mha(const char *path, const geometry *g, const float *f,
                      const char *matrix_override)
{
    char m[512], head[1024];
    snprintf(m, sizeof m, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
             -g->d[0][0], -g->d[1][0], g->d[2][0], -g->d[0][1], -g->d[1][1], g->d[2][1],
             -g->d[0][2], -g->d[1][2], g->d[2][2]);
    snprintf(head, sizeof head,
             "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
             "TransformMatrix = %s\nOffset = %.17g %.17g %.17g\n"
             "AnatomicalOrientation = RAI\nElementSpacing = %.17g %.17g %.17g\n"
             "DimSize = %d %d %d\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n",
             matrix_override ? matrix_override : m, -g->o[0], -g->o[1], g->o[2], SP[0], SP[1],
             SP[2], NX, NY, NZ);
    bytes b = {0};
    b_str(&b, head);
    put_samples(&b, f);
    test_write_file(path, b.p, b.n);
    b_free(&b);
}

/* Direction row major, of the LPS geometry; ascii samples. */
static void write_vti(const char *path, const geometry *g, const float *f)
{
    char head[1024];
    double s[3] = {-1, -1, 1};
    snprintf(head, sizeof head,
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
             "byte_order=\"LittleEndian\">\n"
             "  <ImageData WholeExtent=\"0 %d 0 %d 0 %d\" Origin=\"%.17g %.17g %.17g\" "
             "Spacing=\"%.17g %.17g %.17g\" Direction=\"%.17g %.17g %.17g %.17g %.17g %.17g "
             "%.17g %.17g %.17g\">\n"
             "  <Piece Extent=\"0 %d 0 %d 0 %d\"><PointData Scalars=\"f\">\n"
             "  <DataArray type=\"Float32\" Name=\"f\" format=\"ascii\">\n",
             NX - 1, NY - 1, NZ - 1, -g->o[0], -g->o[1], g->o[2], SP[0], SP[1], SP[2],
             s[0] * g->d[0][0], s[0] * g->d[0][1], s[0] * g->d[0][2], s[1] * g->d[1][0],
             s[1] * g->d[1][1], s[1] * g->d[1][2], g->d[2][0], g->d[2][1], g->d[2][2], NX - 1,
             NY - 1, NZ - 1);
    bytes b = {0};
    b_str(&b, head);
    char num[32];
    for (size_t n = 0; n < (size_t)NX * NY * NZ; n++) {
        snprintf(num, sizeof num, "%.9g\n", f[n]);
        b_str(&b, num);
    }
    b_str(&b, "  </DataArray></PointData></Piece></ImageData></VTKFile>\n");
    test_write_file(path, b.p, b.n);
    b_free(&b);
}

/* ---- checks -------------------------------------------------------------- */

static double max_sphere_error, min_normal_dot;

/* Every vertex on the sphere around `centre`; normals point away from it;
 * closed, oriented, positive volume near the analytic one; returns the
 * report. */
static isosurf_mesh_report check_sphere(const char *what, const isosurf_mesh *m,
                                        const double centre[3])
{
    isosurf_error err;
    isosurf_mesh_report rep;
    memset(&rep, 0, sizeof rep);
    CHECK_OK(isosurf_mesh_check(m, &rep, NULL, &err), &err);
    CHECK_MSG(m->vertex_count > 500, "%s: %zu vertices", what, m->vertex_count);
    double worst = 0, worst_dot = 1;
    for (size_t v = 0; v < m->vertex_count; v++) {
        const float *p = m->positions + 3 * v;
        double d[3] = {p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]};
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        worst = fmax(worst, fabs(len - RADIUS));
        if (m->normals) {
            const float *n = m->normals + 3 * v;
            worst_dot = fmin(worst_dot, (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / len);
        }
    }
    max_sphere_error = fmax(max_sphere_error, worst);
    min_normal_dot = fmin(min_normal_dot, worst_dot);
    /* Linear interpolation of a distance field along edges of up to 1.9:
     * the crossing is off by at most h^2 / (8 r) ~ 0.06. */
    CHECK_MSG(worst < 0.1, "%s: a vertex is %g off the sphere", what, worst);
    CHECK_MSG(worst_dot > 0.95, "%s: a normal is %g from outward", what, worst_dot);
    double ball = 4.0 / 3.0 * M_PI * RADIUS * RADIUS * RADIUS;
    CHECK_MSG(rep.closed && rep.oriented && rep.nonmanifold_edges == 0, "%s: closed %d oriented %d",
              what, rep.closed, rep.oriented);
    CHECK_MSG(fabs(rep.volume - ball) < 0.02 * ball, "%s: volume %g, ball %g", what, rep.volume,
              ball);
    return rep;
}

static void check_near_vertices(const char *what, const isosurf_mesh *a, const isosurf_mesh *b)
{
    CHECK_MSG(a->vertex_count == b->vertex_count && a->triangle_count == b->triangle_count,
              "%s: %zu/%zu vertices, %zu/%zu triangles", what, a->vertex_count, b->vertex_count,
              a->triangle_count, b->triangle_count);
    if (a->vertex_count != b->vertex_count || a->triangle_count != b->triangle_count)
        return;
    double worst = 0;
    for (size_t i = 0; i < 3 * a->vertex_count; i++)
        worst = fmax(worst, fabs((double)a->positions[i] - b->positions[i]));
    CHECK_MSG(worst < 2e-4, "%s: vertices differ by %g", what, worst);
    CHECK_MSG(memcmp(a->indices, b->indices, 12 * a->triangle_count) == 0,
              "%s: triangles differ", what);
}

typedef struct world_case {
    const char *file;
    int space;              /* read back */
    int lps;                /* the file's numbers are LPS (direction and origin negated in x, y) */
} world_case;

/* Reads a file of the base geometry and checks what it says and what the
 * world mesh is; `ref` (NULL the first time) is the first file's LPS mesh. */
static void check_case(const world_case *wc, const geometry *g, isosurf_mesh *ref)
{
    const char *path = test_path(wc->file);
    isosurf_error err;
    isosurf_volume_data vol;
    isosurf_status st = isosurf_read_volume(path, NULL, &vol, &err);
    CHECK_MSG(st == ISOSURF_OK, "%s: %s", wc->file, err.message);
    if (st)
        return;
    CHECK_MSG((int)vol.space == wc->space, "%s: space %d, want %d", wc->file, vol.space, wc->space);
    double flip = wc->lps ? -1 : 1;
    for (int r = 0; r < 3; r++) {
        double m = r < 2 ? flip : 1;
        CHECK_MSG(fabs(vol.view.origin[r] - m * g->o[r]) < 1e-5, "%s: origin[%d] %.9g", wc->file,
                  r, vol.view.origin[r]);
        CHECK_MSG(fabs(vol.view.spacing[r] - SP[r]) < 1e-6, "%s: spacing[%d] %.9g", wc->file, r,
                  vol.view.spacing[r]);
        for (int c = 0; c < 3; c++)
            CHECK_MSG(fabs(vol.direction[r][c] - m * g->d[r][c]) < 1e-6,
                      "%s: direction[%d][%d] %.9g, want %.9g", wc->file, r, c,
                      vol.direction[r][c], m * g->d[r][c]);
    }
    /* The affine takes (i, j, k, 1) to the world point of the sample. */
    double aff[4][4], p[3];
    isosurf_space s = isosurf_volume_world_affine(&vol, ISOSURF_SPACE_LPS, aff);
    CHECK(s == (wc->space == ISOSURF_SPACE_OTHER ? ISOSURF_SPACE_OTHER : ISOSURF_SPACE_LPS));
    world_of(g, 3, 5, 7, p);
    for (int r = 0; r < 3; r++) {
        double w = aff[r][0] * 3 + aff[r][1] * 5 + aff[r][2] * 7 + aff[r][3];
        CHECK_MSG(fabs(w - (r < 2 ? -p[r] : p[r])) < 1e-4, "%s: affine row %d gives %.9g",
                  wc->file, r, w);
    }

    isosurf_extract_options opt = {0};
    isosurf_mesh index, world;
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &index, &err), &err);
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &world, &err), &err);
    CHECK_OK(isosurf_mesh_to_world(&world, &vol, ISOSURF_SPACE_LPS, &err), &err);
    CHECK((int)world.space == (int)s);
    double lps_centre[3] = {-CENTRE[0], -CENTRE[1], CENTRE[2]};
    char what[128];
    snprintf(what, sizeof what, "%s (LPS)", wc->file);
    isosurf_mesh_report w = check_sphere(what, &world, lps_centre);
    isosurf_mesh_report i;
    CHECK_OK(isosurf_mesh_check(&index, &i, NULL, &err), &err);
    /* A rotation keeps area and volume (float rounding apart). */
    CHECK_MSG(fabs(w.area - i.area) < 1e-5 * i.area && fabs(w.volume - i.volume) < 1e-5 * i.volume,
              "%s: area %.9g vs %.9g, volume %.9g vs %.9g", wc->file, w.area, i.area, w.volume,
              i.volume);
    if (ref->vertex_count == 0) {
        *ref = world;
        world.positions = NULL, world.normals = NULL, world.indices = NULL;
        memset(&world, 0, sizeof world);
    } else {
        check_near_vertices(wc->file, ref, &world);
    }
    /* And in RAS (unless the file names no convention). */
    if (wc->space != ISOSURF_SPACE_OTHER) {
        isosurf_mesh ras;
        CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &ras, &err), &err);
        CHECK_OK(isosurf_mesh_to_world(&ras, &vol, ISOSURF_SPACE_RAS, &err), &err);
        CHECK(ras.space == ISOSURF_SPACE_RAS);
        snprintf(what, sizeof what, "%s (RAS)", wc->file);
        check_sphere(what, &ras, CENTRE);
        /* A second call is refused: the mesh is in world space already. */
        CHECK(isosurf_mesh_to_world(&ras, &vol, ISOSURF_SPACE_RAS, &err) ==
              ISOSURF_ERR_INVALID_ARGUMENT);
        isosurf_mesh_free(&ras);
    }
    isosurf_mesh_free(&index);
    isosurf_mesh_free(&world);
    isosurf_volume_data_free(&vol);
}

/* qfac -1: the grid mirrored along k (det D < 0), the same sphere. */
static void check_mirrored(const float *base)
{
    geometry g;
    memcpy(g.d, R, sizeof R);
    for (int r = 0; r < 3; r++) {
        g.d[r][2] = -R[r][2];
        g.o[r] = ORG[r] + R[r][2] * (NZ - 1) * SP[2];
    }
    float *f = malloc(sizeof *f * NX * NY * NZ);
    for (int k = 0; k < NZ; k++)
        memcpy(f + (size_t)NX * NY * k, base + (size_t)NX * NY * (NZ - 1 - k),
               sizeof *f * NX * NY);
    const char *path = test_path("qfac.nii");
    write_nifti_qform(path, g.o, -1, f, NULL);
    free(f);
    isosurf_error err;
    isosurf_volume_data vol;
    CHECK_OK(isosurf_read_volume(path, NULL, &vol, &err), &err);
    if (!vol.data)
        return;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            CHECK_MSG(fabs(vol.direction[r][c] - g.d[r][c]) < 1e-6, "qfac: direction[%d][%d]", r,
                      c);
    isosurf_extract_options opt = {0};
    isosurf_mesh index, world;
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &index, &err), &err);
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &world, &err), &err);
    CHECK_OK(isosurf_mesh_to_world(&world, &vol, ISOSURF_SPACE_RAS, &err), &err);
    isosurf_mesh_report w = check_sphere("qfac -1 (RAS)", &world, CENTRE);
    isosurf_mesh_report i;
    CHECK_OK(isosurf_mesh_check(&index, &i, NULL, &err), &err);
    CHECK_MSG(i.volume > 0 && w.volume > 0 && fabs(w.volume - i.volume) < 1e-5 * i.volume,
              "qfac -1: volume %g in the index frame, %g in the world", i.volume, w.volume);
    /* Every triangle's winding was reversed (b and c swapped). */
    int reversed = 1;
    for (size_t t = 0; t < index.triangle_count && reversed; t++)
        reversed = index.indices[3 * t] == world.indices[3 * t] &&
                   index.indices[3 * t + 1] == world.indices[3 * t + 2] &&
                   index.indices[3 * t + 2] == world.indices[3 * t + 1];
    CHECK_MSG(reversed, "qfac -1: the winding was not reversed triangle by triangle");
    isosurf_mesh_free(&index);
    isosurf_mesh_free(&world);
    isosurf_volume_data_free(&vol);
}

/* A volume without orientation: the mesh keeps its bytes. */
static void check_identity(void)
{
    isosurf_error err;
    isosurf_volume_data vol;
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_TORUS, 24, 0, &vol, NULL, &err), &err);
    CHECK(vol.space == ISOSURF_SPACE_UNKNOWN);
    isosurf_extract_options opt = {0};
    isosurf_mesh a, b;
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &a, &err), &err);
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &b, &err), &err);
    CHECK_OK(isosurf_mesh_to_world(&b, &vol, ISOSURF_SPACE_LPS, &err), &err);
    CHECK(b.space == ISOSURF_SPACE_UNKNOWN);
    CHECK(memcmp(a.positions, b.positions, 12 * a.vertex_count) == 0 &&
          memcmp(a.normals, b.normals, 12 * a.vertex_count) == 0 &&
          memcmp(a.indices, b.indices, 12 * a.triangle_count) == 0);
    /* A space with a zeroed direction is the caller's error. */
    vol.space = ISOSURF_SPACE_RAS;
    isosurf_mesh_free(&b);
    CHECK_OK(isosurf_extract(&vol.view, 0.0, &opt, &b, &err), &err);
    CHECK(isosurf_mesh_to_world(&b, &vol, ISOSURF_SPACE_LPS, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(isosurf_mesh_to_world(&b, &vol, (isosurf_space)7, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);
    isosurf_volume_data_free(&vol);
}

static void expect_format_error(const char *path, const char *field, const char *why)
{
    isosurf_error err;
    isosurf_volume_data vol;
    isosurf_status st = isosurf_read_volume(path, NULL, &vol, &err);
    CHECK_MSG(st == ISOSURF_ERR_FORMAT, "%s: status %d (%s)", path, (int)st,
              st ? err.message : "ok");
    if (st == ISOSURF_ERR_FORMAT)
        CHECK_MSG(strstr(err.message, path) && strstr(err.message, field) &&
                      strstr(err.message, why),
                  "%s: message '%s' should name the file, '%s' and '%s'", path, err.message,
                  field, why);
    else if (st == ISOSURF_OK)
        isosurf_volume_data_free(&vol);
}

static void check_bad_directions(const geometry *g, const float *f)
{
    double nan = NAN;
    write_nifti_sform(test_path("nan_sform.nii"), g, f, &nan, 0);
    expect_format_error(test_path("nan_sform.nii"), "sform", "not finite");
    write_nifti_sform(test_path("singular_sform.nii"), g, f, NULL, 1);
    expect_format_error(test_path("singular_sform.nii"), "sform", "singular");
    double big[3] = {0.9, 0.5, 0.5};
    write_nifti_qform(test_path("bad_quaternion.nii"), g->o, 1, f, big);
    expect_format_error(test_path("bad_quaternion.nii"), "qform", "exceeds 1");
    write_nrrd(test_path("singular.nrrd"), "RAS", 1, 1, g, f, "(1,0,0) (2,0,0) (0,0,1)");
    expect_format_error(test_path("singular.nrrd"), "space directions", "singular");
    write_mha(test_path("zero_axis.mha"), g, f, "1 0 0 0 0 0 0 0 1");
    expect_format_error(test_path("zero_axis.mha"), "TransformMatrix", "zero vector");
    write_mha(test_path("nan_axis.mha"), g, f, "1 0 0 0 nan 0 0 0 1");
    expect_format_error(test_path("nan_axis.mha"), "TransformMatrix", "not finite");
}

int main(void)
{
    make_rotation();
    min_normal_dot = 1;
    geometry g;
    memcpy(g.d, R, sizeof R);
    memcpy(g.o, ORG, sizeof ORG);
    float *f = sample_sphere(&g);
    write_nifti_sform(test_path("sform.nii"), &g, f, NULL, 0);
    write_nifti_qform(test_path("qform.nii"), g.o, 1, f, NULL);
    write_nifti2_sform(test_path("sform2.nii"), &g, f);
    write_nrrd(test_path("ras.nrrd"), "right-anterior-superior", 1, 1, &g, f, NULL);
    write_nrrd(test_path("lps.nrrd"), "LPS", -1, -1, &g, f, NULL);
    write_nrrd(test_path("las.nrrd"), "left-anterior-superior", -1, 1, &g, f, NULL);
    write_mha(test_path("oblique.mha"), &g, f, NULL);
    write_vti(test_path("oblique.vti"), &g, f);
    static const world_case cases[] = {
        {"sform.nii", ISOSURF_SPACE_RAS, 0},  {"qform.nii", ISOSURF_SPACE_RAS, 0},
        {"sform2.nii", ISOSURF_SPACE_RAS, 0}, {"ras.nrrd", ISOSURF_SPACE_RAS, 0},
        {"lps.nrrd", ISOSURF_SPACE_LPS, 1},   {"las.nrrd", ISOSURF_SPACE_RAS, 0},
        {"oblique.mha", ISOSURF_SPACE_LPS, 1}, {"oblique.vti", ISOSURF_SPACE_OTHER, 1},
    };
    isosurf_mesh ref = {0};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        check_case(&cases[c], &g, &ref);
    isosurf_mesh_free(&ref);
    check_mirrored(f);
    check_identity();
    check_bad_directions(&g, f);
    free(f);
    printf("largest vertex distance from the sphere %.4g (radius %g, spacing up to %g); "
           "smallest normal . radial %.6f\n",
           max_sphere_error, RADIUS, SP[2], min_normal_dot);
    return test_finish("test_world");
}
