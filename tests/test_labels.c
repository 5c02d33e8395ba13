/*
 * test_labels.c - label maps (isosurf_extract_labels): every label's own
 * surface closed, manifold and oriented outward, interfaces shared (the
 * labels' signed volumes and the background's cancel to rounding), known
 * Euler characteristics and areas on synthetic maps, random maps, the
 * 116-label AAL atlas, and the errors.
 */
#include "test_util.h"

#include <stdint.h>

#define AAL_PATH "/usr/share/mricron/templates/aal.nii.gz"

/* An i32 label volume, zeroed. */
typedef struct labels_vol {
    int32_t *l;
    size_t n[3];
} labels_vol;

static labels_vol vol_new(size_t nx, size_t ny, size_t nz)
{
    labels_vol v = {calloc(nx * ny * nz, sizeof(int32_t)), {nx, ny, nz}};
    return v;
}

static int32_t *at(labels_vol *v, size_t i, size_t j, size_t k)
{
    return &v->l[i + v->n[0] * (j + v->n[1] * k)];
}

static void fill_box(labels_vol *v, const size_t lo[3], const size_t hi[3], int32_t label)
{
    for (size_t k = lo[2]; k <= hi[2]; k++)
        for (size_t j = lo[1]; j <= hi[1]; j++)
            for (size_t i = lo[0]; i <= hi[0]; i++)
                *at(v, i, j, k) = label;
}

/* What one label's surface measured. */
typedef struct label_facts {
    isosurf_mesh_report r;
    size_t triangles;
} label_facts;

/* Checks the invariants every label mesh keeps and returns, per label of
 * out->labels, its report (facts[] has room for max entries). */
/* Vertices of all the labels' own surfaces, summed by check_invariants
 * (for the report of non-manifold vertices). */
static size_t label_vertices_seen = 0;

/* isosurf_label_surfaces' surfaces are isosurf_label_surface's, byte for byte. */
typedef struct walk_check {
    const isosurf_mesh *mesh;
    const int32_t *triangle_labels;
    const char *what;
    size_t seen;
} walk_check;

static isosurf_status same_as_one(void *user, size_t index, int32_t label, isosurf_mesh *got,
                                  isosurf_error *err)
{
    walk_check *w = user;
    isosurf_mesh one;
    CHECK_OK(isosurf_label_surface(w->mesh, w->triangle_labels, label, NULL, &one, err), err);
    int same = one.vertex_count == got->vertex_count && one.triangle_count == got->triangle_count &&
               !memcmp(one.positions, got->positions, 3 * one.vertex_count * sizeof(float)) &&
               !memcmp(one.indices, got->indices, 3 * one.triangle_count * sizeof(uint32_t));
    CHECK_MSG(same, "%s: label %d (#%zu): the one-pass surface differs", w->what, (int)label,
              index);
    CHECK_MSG(index == w->seen, "%s: surface %zu handed out as #%zu", w->what, w->seen, index);
    w->seen++;
    isosurf_mesh_free(&one);
    return ISOSURF_OK;
}

static void check_invariants(const char *what, const isosurf_label_mesh *m, int32_t background,
                             label_facts *facts, size_t max, size_t *nonmanifold_vertices)
{
    isosurf_error err;
    const isosurf_mesh *mesh = &m->mesh;
    size_t degenerate = 0, equal = 0;
    for (size_t t = 0; t < mesh->triangle_count; t++) {
        equal += m->triangle_labels[2 * t] == m->triangle_labels[2 * t + 1];
        const float *p[3];
        for (int c = 0; c < 3; c++)
            p[c] = mesh->positions + 3 * (size_t)mesh->indices[3 * t + c];
        double u[3], w[3];
        for (int a = 0; a < 3; a++) {
            u[a] = (double)p[1][a] - p[0][a];
            w[a] = (double)p[2][a] - p[0][a];
        }
        double n0 = u[1] * w[2] - u[2] * w[1], n1 = u[2] * w[0] - u[0] * w[2],
               n2 = u[0] * w[1] - u[1] * w[0];
        degenerate += n0 == 0 && n1 == 0 && n2 == 0;
    }
    CHECK_MSG(equal == 0, "%s: %zu triangles with two equal labels", what, equal);
    CHECK_MSG(degenerate == 0, "%s: %zu degenerate triangles", what, degenerate);
    isosurf_mesh_report whole;
    CHECK_OK(isosurf_mesh_check(mesh, &whole, NULL, &err), &err);
    CHECK_MSG(whole.unreferenced_vertices == 0, "%s: %zu unreferenced vertices", what,
              whole.unreferenced_vertices);

    /* shared interfaces: each triangle counts in two labels' surfaces with
     * opposite windings, so the signed volumes of all surfaces (the
     * background's, winding into the objects, included) cancel; a gap or an
     * overlap between two labels would leave a residue */
    double sum = 0, scale = 0;
    size_t nmv = 0;
    for (size_t x = 0; x <= m->label_count; x++) {
        int32_t label = x < m->label_count ? m->labels[x] : background;
        isosurf_mesh s;
        CHECK_OK(isosurf_label_surface(mesh, m->triangle_labels, label, NULL, &s, &err), &err);
        isosurf_mesh_report r;
        CHECK_OK(isosurf_mesh_check(&s, &r, NULL, &err), &err);
        sum += r.volume;
        scale += fabs(r.volume);
        if (x < m->label_count) {
            CHECK_MSG(r.closed && r.boundary_edges == 0 && r.nonmanifold_edges == 0,
                      "%s: label %d: closed %d, %zu boundary, %zu non-manifold edges", what,
                      (int)label, r.closed, r.boundary_edges, r.nonmanifold_edges);
            CHECK_MSG(r.oriented && r.volume > 0, "%s: label %d: oriented %d, volume %g", what,
                      (int)label, r.oriented, r.volume);
            nmv += r.nonmanifold_vertices;
            label_vertices_seen += r.vertices;
            if (x < max) {
                facts[x].r = r;
                facts[x].triangles = s.triangle_count;
            }
        }
        isosurf_mesh_free(&s);
    }
    CHECK_MSG(fabs(sum) <= 1e-9 * (scale + 1), "%s: signed volumes sum to %g (of %g)", what, sum,
              scale);
    /* Every label at once, the background first and a label that is absent
     * (an empty surface) last. */
    int32_t *all = malloc((m->label_count + 2) * sizeof *all);
    all[0] = background;
    memcpy(all + 1, m->labels, m->label_count * sizeof *all);
    all[m->label_count + 1] = 2000000000;
    walk_check w = {mesh, m->triangle_labels, what, 0};
    CHECK_OK(isosurf_label_surfaces(mesh, m->triangle_labels, all, m->label_count + 2,
                                    same_as_one, &w, NULL, &err),
             &err);
    CHECK_MSG(w.seen == m->label_count + 2, "%s: %zu surfaces handed out", what, w.seen);
    free(all);
    if (nonmanifold_vertices)
        *nonmanifold_vertices = nmv;
}

static isosurf_label_mesh extract(labels_vol *v, const isosurf_label_options *o)
{
    isosurf_volume view;
    isosurf_volume_init(&view, v->l, ISOSURF_I32, v->n[0], v->n[1], v->n[2]);
    isosurf_label_mesh m;
    isosurf_error err;
    CHECK_OK(isosurf_extract_labels(&view, o, &m, &err), &err);
    return m;
}

static int same_mesh(const isosurf_label_mesh *a, const isosurf_label_mesh *b)
{
    return a->mesh.vertex_count == b->mesh.vertex_count &&
           a->mesh.triangle_count == b->mesh.triangle_count &&
           !memcmp(a->mesh.positions, b->mesh.positions, a->mesh.vertex_count * 12) &&
           !memcmp(a->mesh.indices, b->mesh.indices, a->mesh.triangle_count * 12) &&
           !memcmp(a->triangle_labels, b->triangle_labels, a->mesh.triangle_count * 8);
}

/* Two boxes side by side: each closed with Euler characteristic 2, the
 * interface in the plane between them, its area between the inner and the
 * outer rectangle of the contact (6 x 6 voxel faces). */
static void test_two_boxes(void)
{
    labels_vol v = vol_new(12, 10, 10);
    fill_box(&v, (size_t[]){2, 2, 2}, (size_t[]){5, 7, 7}, 1);
    fill_box(&v, (size_t[]){6, 2, 2}, (size_t[]){9, 7, 7}, 2);
    isosurf_label_mesh m = extract(&v, NULL);
    CHECK(m.label_count == 2 && m.labels[0] == 1 && m.labels[1] == 2);
    label_facts f[2];
    check_invariants("two boxes", &m, 0, f, 2, NULL);
    const double box1_volume = f[0].r.volume;
    for (int x = 0; x < 2; x++) {
        CHECK_MSG(f[x].r.euler == 2 && f[x].r.components == 1, "box %d: euler %lld", x + 1,
                  f[x].r.euler);
        /* each box holds 4 x 6 x 6 voxels; the nets cut its edges and corners */
        CHECK_MSG(f[x].r.volume > 3 * 5 * 5 && f[x].r.volume < 144, "box %d: volume %g", x + 1,
                  f[x].r.volume);
    }
    double area = 0;
    size_t interface = 0, off_plane = 0;
    for (size_t t = 0; t < m.mesh.triangle_count; t++) {
        if (m.triangle_labels[2 * t] != 2 || m.triangle_labels[2 * t + 1] != 1)
            continue;
        interface++;
        const float *p[3];
        for (int c = 0; c < 3; c++) {
            p[c] = m.mesh.positions + 3 * (size_t)m.mesh.indices[3 * t + c];
            off_plane += p[c][0] != 5.5f;
        }
        double u[3], w[3];
        for (int a = 0; a < 3; a++) {
            u[a] = (double)p[1][a] - p[0][a];
            w[a] = (double)p[2][a] - p[0][a];
        }
        double nx = u[1] * w[2] - u[2] * w[1];
        CHECK(nx > 0); /* normal from label 1 (behind, lower x) to label 2 */
        area += 0.5 * fabs(nx);
    }
    CHECK(interface > 0);
    CHECK_MSG(off_plane == 0, "%zu interface vertices off x = 5.5", off_plane);
    CHECK_MSG(area > 25 && area < 36, "interface area %g not in (25, 36)", area);
    /* the same boxes from labels-only {2}: box 1 becomes background */
    int32_t only[] = {2};
    isosurf_label_options o = {.labels = only, .label_count = 1};
    isosurf_label_mesh m2 = extract(&v, &o);
    CHECK(m2.label_count == 1 && m2.labels[0] == 2);
    check_invariants("labels-only", &m2, 0, f, 1, NULL);
    CHECK(f[0].r.euler == 2);
    isosurf_label_mesh_free(&m2);
    /* relaxed: the same triangles, the terraces and corners rounded off (less
     * volume, but every vertex stays in its cell, outside the 3 x 5 x 5 box
     * through the outer samples), the interface still between the boxes'
     * samples (x in [5, 6]) */
    isosurf_label_options r = {.relax_iterations = 10};
    isosurf_label_mesh m3 = extract(&v, &r);
    CHECK(m3.mesh.triangle_count == m.mesh.triangle_count &&
          !memcmp(m3.mesh.indices, m.mesh.indices, 12 * m.mesh.triangle_count));
    label_facts g[2];
    check_invariants("relaxed boxes", &m3, 0, g, 2, NULL);
    CHECK_MSG(g[0].r.volume < box1_volume && g[0].r.volume > 75,
              "relaxed box 1: volume %g, unrelaxed %g", g[0].r.volume, box1_volume);
    size_t outside = 0;
    for (size_t t = 0; t < m3.mesh.triangle_count; t++)
        if (m3.triangle_labels[2 * t] == 2 && m3.triangle_labels[2 * t + 1] == 1)
            for (int c = 0; c < 3; c++) {
                float x = m3.mesh.positions[3 * (size_t)m3.mesh.indices[3 * t + c]];
                outside += x < 5 || x > 6;
            }
    CHECK(outside == 0);
    isosurf_label_mesh_free(&m3);
    isosurf_label_mesh_free(&m);
    free(v.l);
}

/* Three labels meeting along a line (three boxes around the z axis of the
 * grid), a label touching the border, and a ring (Euler 0). */
static void test_shapes(void)
{
    labels_vol v = vol_new(10, 10, 6);
    fill_box(&v, (size_t[]){1, 1, 1}, (size_t[]){4, 4, 4}, 3);
    fill_box(&v, (size_t[]){5, 1, 1}, (size_t[]){8, 4, 4}, 5);
    fill_box(&v, (size_t[]){1, 5, 1}, (size_t[]){8, 8, 4}, 7);
    isosurf_label_mesh m = extract(&v, NULL);
    label_facts f[3];
    check_invariants("three labels", &m, 0, f, 3, NULL);
    CHECK(m.label_count == 3);
    for (int x = 0; x < 3; x++)
        CHECK_MSG(f[x].r.euler == 2, "three labels: label %d euler %lld", (int)m.labels[x],
                  f[x].r.euler);
    isosurf_label_mesh_free(&m);
    free(v.l);

    /* border: a label filling the whole grid but one corner voxel */
    v = vol_new(5, 4, 3);
    fill_box(&v, (size_t[]){0, 0, 0}, (size_t[]){4, 3, 2}, 9);
    *at(&v, 0, 0, 0) = 0;
    *at(&v, 2, 1, 1) = 4; /* and an inner label */
    m = extract(&v, NULL);
    check_invariants("border", &m, 0, f, 2, NULL);
    CHECK(m.label_count == 2 && f[0].r.euler == 2 && f[1].r.euler == 4);
    /* label 9 encloses label 4: a sphere with a cavity, two components */
    CHECK(f[1].r.components == 2);
    isosurf_label_mesh_free(&m);
    free(v.l);

    /* a ring with a hole through it: Euler 0, genus 1 */
    v = vol_new(9, 9, 5);
    fill_box(&v, (size_t[]){1, 1, 1}, (size_t[]){7, 7, 3}, 2);
    fill_box(&v, (size_t[]){3, 3, 0}, (size_t[]){5, 5, 4}, 0);
    m = extract(&v, NULL);
    check_invariants("ring", &m, 0, f, 1, NULL);
    CHECK_MSG(f[0].r.euler == 0 && f[0].r.genus == 1, "ring: euler %lld genus %lld",
              f[0].r.euler, f[0].r.genus);
    /* the same ring with the hole filled by another label: still genus 1 */
    fill_box(&v, (size_t[]){3, 3, 1}, (size_t[]){5, 5, 3}, 6);
    isosurf_label_mesh_free(&m);
    m = extract(&v, NULL);
    check_invariants("filled ring", &m, 0, f, 2, NULL);
    CHECK(m.label_count == 2 && f[0].r.euler == 0 && f[1].r.euler == 2);
    isosurf_label_mesh_free(&m);
    free(v.l);
}

/* 2x2x2 blocks of alternating labels: every face between blocks is a
 * checkerboard, every label still closed and manifold. */
static void test_checkerboard(void)
{
    labels_vol v = vol_new(8, 8, 8);
    for (size_t k = 0; k < 8; k++)
        for (size_t j = 0; j < 8; j++)
            for (size_t i = 0; i < 8; i++)
                *at(&v, i, j, k) = (int32_t)(((i / 2 + j / 2 + k / 2) & 1) ? 1 + (i / 4) : 0);
    isosurf_label_mesh m = extract(&v, NULL);
    label_facts f[2];
    size_t nmv = 0;
    check_invariants("checkerboard", &m, 0, f, 2, &nmv);
    CHECK(m.label_count == 2);
    /* a voxel checkerboard with two foreground labels */
    for (size_t k = 0; k < 8; k++)
        for (size_t j = 0; j < 8; j++)
            for (size_t i = 0; i < 8; i++)
                *at(&v, i, j, k) = (int32_t)(((i + j + k) & 1) ? 1 : 2 + (i + j) % 2);
    isosurf_label_mesh_free(&m);
    m = extract(&v, NULL);
    check_invariants("voxel checkerboard", &m, 0, f, 2, NULL);
    isosurf_label_mesh_free(&m);
    free(v.l);
}

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Random maps, 3 to 5 labels, small grids, sometimes a nonzero background
 * or a labels-only list: the invariants (every label's surface free of
 * non-manifold vertices among them), and the same bytes for 1 to 4 threads. */
static void test_random(void)
{
    size_t nmv_total = 0, triangles = 0, seen_before = label_vertices_seen;
    for (uint64_t seed = 1; seed <= 300; seed++) {
        uint64_t s = seed;
        size_t n[3];
        for (int a = 0; a < 3; a++)
            n[a] = 1 + splitmix(&s) % 7;
        int labels = 3 + (int)(splitmix(&s) % 3);
        labels_vol v = vol_new(n[0], n[1], n[2]);
        int smooth = splitmix(&s) % 2; /* blobs instead of independent voxels */
        for (size_t x = 0; x < n[0] * n[1] * n[2]; x++)
            v.l[x] = (int32_t)(splitmix(&s) % (uint64_t)labels) - 1;
        if (smooth)
            for (size_t x = 1; x < n[0] * n[1] * n[2]; x++)
                if (splitmix(&s) % 3)
                    v.l[x] = v.l[x - 1];
        isosurf_label_options o = {.threads = 1, .relax_iterations = (unsigned)(seed % 4)};
        int32_t only[2] = {0, 2};
        if (seed % 3 == 0)
            o.background = -1;
        if (seed % 5 == 0) {
            o.labels = only;
            o.label_count = 2;
        }
        char what[64];
        snprintf(what, sizeof what, "random seed %llu", (unsigned long long)seed);
        isosurf_label_mesh m = extract(&v, &o);
        size_t nmv = 0;
        check_invariants(what, &m, o.background, NULL, 0, &nmv);
        CHECK_MSG(nmv == 0, "%s: %zu non-manifold vertices in the labels' surfaces", what, nmv);
        nmv_total += nmv;
        triangles += m.mesh.triangle_count;
        for (int threads = 2; threads <= 4; threads++) {
            o.threads = threads;
            isosurf_label_mesh t = extract(&v, &o);
            CHECK_MSG(same_mesh(&m, &t), "%s: %d threads differ", what, threads);
            isosurf_label_mesh_free(&t);
        }
        isosurf_label_mesh_free(&m);
        free(v.l);
    }
    printf("random maps: %zu triangles, %zu non-manifold vertices of %zu over all labels\n",
           triangles, nmv_total, label_vertices_seen - seen_before);
}

/* Larger random maps (many cell layers: several slabs on each thread count;
 * voxel noise, so labels touch themselves at single vertices often): no
 * non-manifold vertex in any label's surface, the same bytes for 1 to 4
 * threads. */
static void test_random_large(void)
{
    size_t nmv_total = 0, vertices = 0;
    for (uint64_t seed = 1; seed <= 6; seed++) {
        uint64_t s = seed * 7919;
        labels_vol v = vol_new(23 + seed, 17, 40 + 3 * seed);
        int labels = 3 + (int)(seed % 4);
        size_t n = v.n[0] * v.n[1] * v.n[2];
        for (size_t x = 0; x < n; x++)
            v.l[x] = (int32_t)(splitmix(&s) % (uint64_t)labels);
        if (seed % 2)
            for (size_t x = 1; x < n; x++)
                if (splitmix(&s) % 2)
                    v.l[x] = v.l[x - 1];
        isosurf_label_options o = {.threads = 1, .relax_iterations = (unsigned)(seed % 3)};
        char what[64];
        snprintf(what, sizeof what, "large random seed %llu", (unsigned long long)seed);
        isosurf_label_mesh m = extract(&v, &o);
        size_t nmv = 0;
        size_t before = label_vertices_seen;
        check_invariants(what, &m, 0, NULL, 0, &nmv);
        CHECK_MSG(nmv == 0, "%s: %zu non-manifold vertices in the labels' surfaces", what, nmv);
        nmv_total += nmv;
        vertices += label_vertices_seen - before;
        for (int threads = 2; threads <= 4; threads++) {
            o.threads = threads;
            isosurf_label_mesh t = extract(&v, &o);
            CHECK_MSG(same_mesh(&m, &t), "%s: %d threads differ", what, threads);
            isosurf_label_mesh_free(&t);
        }
        isosurf_label_mesh_free(&m);
        free(v.l);
    }
    printf("large random maps: %zu non-manifold vertices of %zu over all labels\n", nmv_total,
           vertices);
}

/* Each sample type gives the same mesh; floats and oversized u32 labels are
 * refused with a clear message. */
static void test_types_and_errors(void)
{
    uint8_t u8[27] = {0};
    int16_t i16[27] = {0};
    u8[13] = 7;
    i16[13] = 7;
    isosurf_volume a, b;
    isosurf_volume_init(&a, u8, ISOSURF_U8, 3, 3, 3);
    isosurf_volume_init(&b, i16, ISOSURF_I16, 3, 3, 3);
    a.spacing[0] = b.spacing[0] = 2;
    a.origin[2] = b.origin[2] = -1;
    isosurf_label_mesh ma, mb;
    isosurf_error err;
    CHECK_OK(isosurf_extract_labels(&a, NULL, &ma, &err), &err);
    CHECK_OK(isosurf_extract_labels(&b, NULL, &mb, &err), &err);
    CHECK(same_mesh(&ma, &mb));
    /* world coordinates: the corner vertices sit at the mean of three edge
     * midpoints, 1/6 of a spacing from the voxel's sample (1, 1, 1), which is
     * at world (2, 1, 0) */
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (size_t x = 0; x < ma.mesh.vertex_count; x++)
        for (int c = 0; c < 3; c++) {
            float p = ma.mesh.positions[3 * x + c];
            lo[c] = p < lo[c] ? p : lo[c];
            hi[c] = p > hi[c] ? p : hi[c];
        }
    CHECK_NEAR(lo[0], 2 - 2.0 / 6, 1e-6);
    CHECK_NEAR(hi[0], 2 + 2.0 / 6, 1e-6);
    CHECK_NEAR(lo[1], 1 - 1.0 / 6, 1e-6);
    CHECK_NEAR(lo[2], 0 - 1.0 / 6, 1e-6);
    CHECK_NEAR(hi[2], 0 + 1.0 / 6, 1e-6);
    label_facts f[1];
    check_invariants("one voxel", &ma, 0, f, 1, NULL);
    /* one quad per face of the voxel, one vertex per corner cell */
    CHECK(ma.label_count == 1 && ma.labels[0] == 7 && f[0].r.euler == 2 &&
          ma.mesh.triangle_count == 12 && ma.mesh.vertex_count == 8);
    isosurf_label_mesh_free(&ma);
    isosurf_label_mesh_free(&mb);

    float fl[8] = {0};
    isosurf_volume fv;
    isosurf_volume_init(&fv, fl, ISOSURF_F32, 2, 2, 2);
    CHECK(isosurf_extract_labels(&fv, NULL, &ma, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "labels: a label map needs integer samples (u8, i8, u16, "
                                  "i16, u32, i32), not f32") == 0,
              "%s", err.message);
    CHECK(ma.mesh.positions == NULL && ma.triangle_labels == NULL);
    uint32_t big[8] = {0, 0, 0, 3000000000u, 0, 0, 0, 0};
    isosurf_volume bv;
    isosurf_volume_init(&bv, big, ISOSURF_U32, 2, 2, 2);
    CHECK(isosurf_extract_labels(&bv, NULL, &ma, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "labels: sample (1, 1, 0) has label 3000000000, above the "
                                  "largest supported label 2147483647") == 0,
              "%s", err.message);
}

/* PLY (binary and ASCII) keeps the label pairs through a write and a read;
 * the plain mesh reader still reads such a file; VTP carries them as cell
 * data; STL gets the geometry. */
static void test_files(void)
{
    labels_vol v = vol_new(6, 5, 4);
    fill_box(&v, (size_t[]){1, 1, 1}, (size_t[]){2, 3, 2}, 4);
    fill_box(&v, (size_t[]){3, 1, 1}, (size_t[]){4, 3, 2}, -3);
    isosurf_label_mesh m = extract(&v, NULL);
    CHECK(m.label_count == 2 && m.labels[0] == -3 && m.labels[1] == 4);
    isosurf_error err;
    for (int ascii = 0; ascii < 2; ascii++) {
        const char *path = test_path(ascii ? "labels_ascii.ply" : "labels.ply");
        CHECK_OK(isosurf_write_label_mesh(path, &m, ISOSURF_MESH_FORMAT_AUTO,
                                          ascii ? ISOSURF_WRITE_ASCII : 0, &err),
                 &err);
        isosurf_label_mesh back;
        CHECK_OK(isosurf_read_label_mesh(path, NULL, &back, &err), &err);
        CHECK(same_mesh(&m, &back));
        /* the file does not say which label is the background */
        CHECK(back.label_count == 3 && back.labels[0] == -3 && back.labels[1] == 0 &&
              back.labels[2] == 4);
        isosurf_label_mesh_free(&back);
        isosurf_mesh plain;
        CHECK_OK(isosurf_read_mesh(path, ISOSURF_MESH_FORMAT_AUTO, NULL, &plain, &err), &err);
        CHECK(plain.triangle_count == m.mesh.triangle_count &&
              !memcmp(plain.indices, m.mesh.indices, 12 * plain.triangle_count));
        isosurf_mesh_free(&plain);
    }
    const char *vtp = test_path("labels.vtp");
    CHECK_OK(isosurf_write_label_mesh(vtp, &m, ISOSURF_MESH_FORMAT_AUTO, 0, &err), &err);
    FILE *fp = fopen(vtp, "rb");
    char head[4096] = "";
    if (fp) {
        size_t n = fread(head, 1, sizeof head - 1, fp);
        head[n] = '\0';
        fclose(fp);
    }
    CHECK(strstr(head, "<CellData Scalars=\"label_back\">") != NULL &&
          strstr(head, "Name=\"label_front\"") != NULL);
    /* an STL holds the geometry only; reading it back gives no labels */
    const char *stl = test_path("labels.stl");
    CHECK_OK(isosurf_write_label_mesh(stl, &m, ISOSURF_MESH_FORMAT_AUTO, 0, &err), &err);
    isosurf_label_mesh back;
    CHECK_OK(isosurf_read_label_mesh(stl, NULL, &back, &err), &err);
    CHECK(back.triangle_labels == NULL && back.mesh.triangle_count == m.mesh.triangle_count);
    isosurf_label_mesh_free(&back);
    isosurf_label_mesh_free(&m);
    free(v.l);
}

/* The AAL atlas (Debian's mricron-data): all 116 labels closed and manifold,
 * interfaces shared. */
static void test_aal(void)
{
    isosurf_volume_data v;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(AAL_PATH, NULL, &v, &err);
    CHECK_MSG(st == ISOSURF_OK, "%s (install mricron-data: scripts/setup-deps)", err.message);
    if (st != ISOSURF_OK)
        return;
    isosurf_label_mesh m;
    CHECK_OK(isosurf_extract_labels(&v.view, NULL, &m, &err), &err);
    CHECK_MSG(m.label_count == 116, "AAL: %zu labels", m.label_count);
    label_facts *f = calloc(116, sizeof *f);
    size_t nmv = 0, seen_before = label_vertices_seen;
    check_invariants("AAL", &m, 0, f, 116, &nmv);
    CHECK_MSG(nmv == 0, "AAL: %zu non-manifold vertices in the labels' surfaces", nmv);
    size_t shared = 0;
    for (size_t t = 0; t < m.mesh.triangle_count; t++)
        shared += m.triangle_labels[2 * t] != 0;
    CHECK(shared > 0);
    printf("AAL: %zu vertices, %zu triangles (%zu between two labels), %zu labels, "
           "%zu non-manifold vertices of %zu over all labels\n",
           m.mesh.vertex_count, m.mesh.triangle_count, shared, m.label_count, nmv,
           label_vertices_seen - seen_before);
    free(f);
    isosurf_label_mesh_free(&m);
    isosurf_volume_data_free(&v);
}

int main(void)
{
    test_two_boxes();
    test_shapes();
    test_checkerboard();
    test_random();
    test_random_large();
    test_types_and_errors();
    test_files();
    test_aal();
    return test_finish("test_labels");
}
