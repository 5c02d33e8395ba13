/*
 * test_mesh_io.c - mesh writers and readers (STL, OBJ, PLY): round trips of
 * hand-built closed meshes through every format and variant, byte-exact
 * golden output for tiny ASCII files, and hand-written files exercising the
 * readers' less common paths (big-endian doubles, extra properties, unknown
 * elements with lists, quads, negative OBJ indices, v/vt/vn corners, a binary
 * STL whose header starts with "solid", -0.0 welding).
 */
#include "test_alloc.h"
#include "test_bytes.h"
#include "test_util.h"

#include <stdint.h>

/* ---- meshes built by hand ------------------------------------------------- */

/* An octahedron, off-centre, with values that need all 9 digits. Vertex order
 * is the order of first appearance in the index list. */
static void make_octahedron(isosurf_mesh *m, int with_normals)
{
    static const float dir[6][3] = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1},
                                    {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    CHECK_OK(isosurf_mesh_alloc(m, 6, 8, with_normals, NULL, NULL), (isosurf_error *)NULL);
    for (int v = 0; v < 6; v++)
        for (int k = 0; k < 3; k++) {
            m->positions[3 * v + k] = dir[v][k] * 0.3f + (k == 0 ? 0.1f : k == 1 ? -0.7f : 1e-7f);
            if (with_normals)
                m->normals[3 * v + k] = dir[v][k];
        }
    /* Octant (sx, sy, sz) -> triangle (x, y, z), reversed when an odd number
     * of signs are negative, so every triangle winds outward. */
    int t = 0;
    for (int oct = 0; oct < 8; oct++) {
        uint32_t x = oct & 1 ? 3 : 0, y = oct & 2 ? 4 : 1, z = oct & 4 ? 5 : 2;
        int neg = (oct & 1) + ((oct >> 1) & 1) + ((oct >> 2) & 1);
        uint32_t tri[3] = {x, neg & 1 ? z : y, neg & 1 ? y : z};
        memcpy(m->indices + 3 * t++, tri, sizeof tri);
    }
}

static void make_cube(isosurf_mesh *m)
{
    CHECK_OK(isosurf_mesh_alloc(m, 8, 12, 0, NULL, NULL), (isosurf_error *)NULL);
    for (int v = 0; v < 8; v++) {
        m->positions[3 * v + 0] = (v & 1) ? 2.5f : -1.25f;
        m->positions[3 * v + 1] = (v & 2) ? 1.0f / 3.0f : -0.0f;
        m->positions[3 * v + 2] = (v & 4) ? 1e10f : 1e-30f;
    }
    static const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int q = 0; q < 6; q++) {
        const uint32_t *c = quads[q];
        uint32_t tri[6] = {c[0], c[1], c[2], c[0], c[2], c[3]};
        memcpy(m->indices + 6 * q, tri, sizeof tri);
    }
}

/* A wavy grid with many vertices, so the output crosses 64 KiB chunks. */
static void make_grid(isosurf_mesh *m, size_t n, int with_normals)
{
    CHECK_OK(isosurf_mesh_alloc(m, n * n, 2 * (n - 1) * (n - 1), with_normals, NULL, NULL),
             (isosurf_error *)NULL);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            float *p = m->positions + 3 * (j * n + i);
            p[0] = (float)i / 7.0f;
            p[1] = (float)j / 3.0f;
            p[2] = sinf((float)(i * 31 + j * 17));
            if (with_normals) {
                float *nn = m->normals + 3 * (j * n + i);
                nn[0] = 0.6f;
                nn[1] = 0.0f;
                nn[2] = -0.8f;
            }
        }
    size_t t = 0;
    for (size_t j = 0; j + 1 < n; j++)
        for (size_t i = 0; i + 1 < n; i++) {
            uint32_t a = (uint32_t)(j * n + i), b = a + 1, c = a + (uint32_t)n, d = c + 1;
            uint32_t tri[6] = {a, b, d, a, d, c};
            memcpy(m->indices + 3 * t, tri, sizeof tri);
            t += 2;
        }
}

/* ---- comparisons -------------------------------------------------------------- */

static int same_floats(const float *a, const float *b, size_t n)
{
    return n == 0 || memcmp(a, b, n * sizeof(float)) == 0;
}

/* Same vertices, triangles and (if keep_normals) normals, bit for bit. */
static void check_exact(const isosurf_mesh *orig, const isosurf_mesh *got, int keep_normals,
                        const char *what)
{
    CHECK_MSG(got->vertex_count == orig->vertex_count, "%s: %zu vertices, expected %zu", what,
              got->vertex_count, orig->vertex_count);
    CHECK_MSG(got->triangle_count == orig->triangle_count, "%s: %zu triangles, expected %zu", what,
              got->triangle_count, orig->triangle_count);
    if (got->vertex_count != orig->vertex_count || got->triangle_count != orig->triangle_count)
        return;
    CHECK_MSG(same_floats(orig->positions, got->positions, 3 * orig->vertex_count),
              "%s: positions differ", what);
    CHECK_MSG(orig->triangle_count == 0 || memcmp(orig->indices, got->indices,
                                                  3 * orig->triangle_count * sizeof(uint32_t)) == 0,
              "%s: indices differ", what);
    if (keep_normals && orig->normals) {
        CHECK_MSG(got->normals != NULL, "%s: normals lost", what);
        if (got->normals)
            CHECK_MSG(same_floats(orig->normals, got->normals, 3 * orig->vertex_count),
                      "%s: normals differ", what);
    } else {
        CHECK_MSG(got->normals == NULL, "%s: unexpected normals", what);
    }
}

/* After STL's soup + weld: as many vertices, and each triangle corner at
 * the same position bit for bit. */
static void check_welded(const isosurf_mesh *orig, const isosurf_mesh *got, const char *what)
{
    CHECK_MSG(got->vertex_count == orig->vertex_count, "%s: %zu vertices, expected %zu", what,
              got->vertex_count, orig->vertex_count);
    CHECK_MSG(got->triangle_count == orig->triangle_count, "%s: %zu triangles, expected %zu", what,
              got->triangle_count, orig->triangle_count);
    CHECK_MSG(got->normals == NULL, "%s: STL gave normals", what);
    if (got->triangle_count != orig->triangle_count)
        return;
    size_t bad = 0;
    for (size_t c = 0; c < 3 * orig->triangle_count; c++)
        if (got->indices[c] >= got->vertex_count ||
            !same_floats(orig->positions + 3 * (size_t)orig->indices[c],
                         got->positions + 3 * (size_t)got->indices[c], 3))
            bad++;
    CHECK_MSG(bad == 0, "%s: %zu corners moved", what, bad);
}

/* ---- files -------------------------------------------------------------------- */

static char *read_text(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    *n = 0;
    if (!fp)
        return NULL;
    static char buf[1 << 16];
    *n = fread(buf, 1, sizeof buf - 1, fp);
    buf[*n] = '\0';
    fclose(fp);
    return buf;
}

static void check_file_text(const char *path, const char *expected)
{
    size_t n;
    const char *got = read_text(path, &n);
    CHECK_MSG(got && n == strlen(expected) && memcmp(got, expected, n) == 0,
              "%s differs from the golden text:\n--- got ---\n%s--- expected ---\n%s", path,
              got ? got : "(missing)", expected);
}

/* Writes `orig` with (format, flags) to `name`, reads it back. */
static void round_trip(const isosurf_mesh *orig, const char *name, isosurf_mesh_format format,
                       unsigned flags, int keeps_normals, int welded)
{
    isosurf_error err_ = {0}, *err = &err_;
    isosurf_mesh got = {0};
    const char *path = test_path(name);
    CHECK_OK(isosurf_write_mesh(path, orig, format, flags, err), err);
    CHECK_OK(isosurf_read_mesh(path, ISOSURF_MESH_FORMAT_AUTO, NULL, &got, err), err);
    if (welded)
        check_welded(orig, &got, name);
    else
        check_exact(orig, &got, keeps_normals, name);
    isosurf_mesh_free(&got);
}

static void test_round_trips(void)
{
    isosurf_mesh oct = {0}, octn = {0}, cube = {0}, grid = {0}, gridn = {0};
    make_octahedron(&oct, 0);
    make_octahedron(&octn, 1);
    make_cube(&cube);
    make_grid(&grid, 120, 0);
    make_grid(&gridn, 90, 1);
    const isosurf_mesh *meshes[] = {&oct, &octn, &cube, &grid, &gridn};
    const char *names[] = {"oct", "octn", "cube", "grid", "gridn"};
    for (int i = 0; i < 5; i++) {
        const isosurf_mesh *m = meshes[i];
        char name[64];
        snprintf(name, sizeof name, "%s_bin.stl", names[i]);
        round_trip(m, name, ISOSURF_MESH_FORMAT_AUTO, 0, 0, 1);
        snprintf(name, sizeof name, "%s_ascii.STL", names[i]);
        round_trip(m, name, ISOSURF_MESH_FORMAT_AUTO, ISOSURF_WRITE_ASCII, 0, 1);
        snprintf(name, sizeof name, "%s.obj", names[i]);
        round_trip(m, name, ISOSURF_MESH_FORMAT_AUTO, 0, 1, 0);
        snprintf(name, sizeof name, "%s_bin.ply", names[i]);
        round_trip(m, name, ISOSURF_MESH_FORMAT_AUTO, 0, 1, 0);
        snprintf(name, sizeof name, "%s_ascii.Ply", names[i]);
        round_trip(m, name, ISOSURF_MESH_FORMAT_AUTO, ISOSURF_WRITE_ASCII, 1, 0);
        /* An explicit format beats the extension. */
        snprintf(name, sizeof name, "%s_ply.dat", names[i]);
        isosurf_error err_ = {0}, *err = &err_;
        isosurf_mesh got = {0};
        CHECK_OK(isosurf_write_mesh(test_path(name), m, ISOSURF_MESH_FORMAT_PLY, 0, err), err);
        CHECK_OK(isosurf_read_mesh(test_path(name), ISOSURF_MESH_FORMAT_PLY, NULL, &got, err), err);
        check_exact(m, &got, 1, name);
        isosurf_mesh_free(&got);
    }
    for (int i = 0; i < 5; i++)
        isosurf_mesh_free((isosurf_mesh *)meshes[i]);
}

/* Content sniffing when the extension says nothing. */
static void test_sniffing(void)
{
    isosurf_mesh oct = {0}, got = {0};
    isosurf_error err_ = {0}, *err = &err_;
    make_octahedron(&oct, 0);
    const char *ply = test_path("sniff_ply");
    const char *stl = test_path("sniff_stl");
    CHECK_OK(isosurf_write_mesh(ply, &oct, ISOSURF_MESH_FORMAT_PLY, 0, err), err);
    CHECK_OK(isosurf_write_mesh(stl, &oct, ISOSURF_MESH_FORMAT_STL, 0, err), err);
    CHECK_OK(isosurf_read_mesh(ply, ISOSURF_MESH_FORMAT_AUTO, NULL, &got, err), err);
    check_exact(&oct, &got, 0, "sniffed ply");
    isosurf_mesh_free(&got);
    CHECK_OK(isosurf_read_mesh(stl, ISOSURF_MESH_FORMAT_AUTO, NULL, &got, err), err);
    check_welded(&oct, &got, "sniffed stl");
    isosurf_mesh_free(&got);
    isosurf_mesh_free(&oct);
}

/* A format outside the table is an error for every writer and reader, and
 * leaves no file: no writer runs as a default. */
static void test_unknown_format(void)
{
    isosurf_mesh oct = {0}, got = {0};
    isosurf_error err = {0};
    make_octahedron(&oct, 0);
    const char *path = test_path("unknown_format.ply");
    remove(path);
    char want[1024];
    snprintf(want, sizeof want, "%s: unknown mesh format 99", path);
    CHECK(isosurf_write_mesh(path, &oct, (isosurf_mesh_format)99, 0, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, want) == 0, "write: %s", err.message);
    CHECK(!test_file_exists(path));
    int32_t labels[16] = {0};
    isosurf_label_mesh lm = {.mesh = oct, .triangle_labels = labels};
    err.message[0] = '\0';
    CHECK(isosurf_write_label_mesh(path, &lm, (isosurf_mesh_format)99, 0, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, want) == 0, "label write: %s", err.message);
    CHECK(!test_file_exists(path));
    CHECK_OK(isosurf_write_mesh(path, &oct, ISOSURF_MESH_FORMAT_PLY, 0, &err), &err);
    err.message[0] = '\0';
    CHECK(isosurf_read_mesh(path, (isosurf_mesh_format)99, NULL, &got, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, want) == 0, "read: %s", err.message);
    isosurf_mesh_free(&oct);
}

/* ---- golden output -------------------------------------------------------------- */

static void make_triangle(isosurf_mesh *m, int with_normals)
{
    static const float p[9] = {0, 0, 0, 1, 0.5f, 0, 0.1f, 1, -2.5f};
    static const float n[9] = {0, 0, 1, 0, 0, -1, 0.6f, 0.8f, 0};
    CHECK_OK(isosurf_mesh_alloc(m, 3, 1, with_normals, NULL, NULL), (isosurf_error *)NULL);
    memcpy(m->positions, p, sizeof p);
    if (with_normals)
        memcpy(m->normals, n, sizeof n);
    m->indices[0] = 0;
    m->indices[1] = 1;
    m->indices[2] = 2;
}

static void test_golden(void)
{
    isosurf_mesh tri = {0}, trin = {0};
    isosurf_error err_ = {0}, *err = &err_;
    make_triangle(&tri, 0);
    make_triangle(&trin, 1);

    CHECK_OK(isosurf_write_mesh(test_path("golden.obj"), &tri, 0, 0, err), err);
    check_file_text(test_path("golden.obj"), "# generated by isosurf\n"
                                             "v 0 0 0\n"
                                             "v 1 0.5 0\n"
                                             "v 0.100000001 1 -2.5\n"
                                             "f 1 2 3\n");
    CHECK_OK(isosurf_write_mesh(test_path("golden_n.obj"), &trin, 0, 0, err), err);
    check_file_text(test_path("golden_n.obj"), "# generated by isosurf\n"
                                               "v 0 0 0\n"
                                               "v 1 0.5 0\n"
                                               "v 0.100000001 1 -2.5\n"
                                               "vn 0 0 1\n"
                                               "vn 0 0 -1\n"
                                               "vn 0.600000024 0.800000012 0\n"
                                               "f 1//1 2//2 3//3\n");
    CHECK_OK(isosurf_write_mesh(test_path("golden.ply"), &tri, 0, ISOSURF_WRITE_ASCII, err), err);
    check_file_text(test_path("golden.ply"), "ply\n"
                                             "format ascii 1.0\n"
                                             "comment generated by isosurf\n"
                                             "element vertex 3\n"
                                             "property float x\n"
                                             "property float y\n"
                                             "property float z\n"
                                             "element face 1\n"
                                             "property list uchar uint vertex_indices\n"
                                             "end_header\n"
                                             "0 0 0\n"
                                             "1 0.5 0\n"
                                             "0.100000001 1 -2.5\n"
                                             "3 0 1 2\n");
    CHECK_OK(isosurf_write_mesh(test_path("golden_n.ply"), &trin, 0, ISOSURF_WRITE_ASCII, err),
             err);
    check_file_text(test_path("golden_n.ply"), "ply\n"
                                               "format ascii 1.0\n"
                                               "comment generated by isosurf\n"
                                               "element vertex 3\n"
                                               "property float x\n"
                                               "property float y\n"
                                               "property float z\n"
                                               "property float nx\n"
                                               "property float ny\n"
                                               "property float nz\n"
                                               "element face 1\n"
                                               "property list uchar uint vertex_indices\n"
                                               "end_header\n"
                                               "0 0 0 0 0 1\n"
                                               "1 0.5 0 0 0 -1\n"
                                               "0.100000001 1 -2.5 0.600000024 0.800000012 0\n"
                                               "3 0 1 2\n");

    /* A unit right triangle in the xy plane: facet normal +z. */
    static const float flat[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    memcpy(tri.positions, flat, sizeof flat);
    CHECK_OK(isosurf_write_mesh(test_path("golden.stl"), &tri, 0, ISOSURF_WRITE_ASCII, err), err);
    check_file_text(test_path("golden.stl"), "solid isosurf\n"
                                             "  facet normal 0 0 1\n"
                                             "    outer loop\n"
                                             "      vertex 0 0 0\n"
                                             "      vertex 1 0 0\n"
                                             "      vertex 0 1 0\n"
                                             "    endloop\n"
                                             "  endfacet\n"
                                             "endsolid isosurf\n");
    /* Binary STL: header text, count, normal, vertices, attribute. */
    CHECK_OK(isosurf_write_mesh(test_path("golden_bin.stl"), &tri, 0, 0, err), err);
    size_t n;
    const unsigned char *b = (const unsigned char *)read_text(test_path("golden_bin.stl"), &n);
    CHECK(b && n == 134);
    if (b && n == 134) {
        CHECK(memcmp(b, "isosurf binary STL", 18) == 0);
        CHECK(b[18] == 0 && b[79] == 0);
        CHECK(b[80] == 1 && b[81] == 0 && b[82] == 0 && b[83] == 0);
        float v[12];
        memcpy(v, b + 84, sizeof v); /* the test host is little endian */
        static const float expect[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
        CHECK(memcmp(v, expect, sizeof v) == 0);
        CHECK(b[132] == 0 && b[133] == 0);
    }
    /* A degenerate triangle gets a zero normal. */
    static const float line[9] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    memcpy(tri.positions, line, sizeof line);
    CHECK_OK(isosurf_write_mesh(test_path("degenerate.stl"), &tri, 0, ISOSURF_WRITE_ASCII, err),
             err);
    const char *text = read_text(test_path("degenerate.stl"), &n);
    CHECK(text && strstr(text, "facet normal 0 0 0\n") != NULL);
    isosurf_mesh_free(&tri);
    isosurf_mesh_free(&trin);
}

/* ---- hand-written files ------------------------------------------------------------ */

static isosurf_status read_bytes(const char *name, const bytes *b, isosurf_mesh *out,
                                 isosurf_error *err)
{
    test_write_file(test_path(name), b->p, b->n);
    return isosurf_read_mesh(test_path(name), ISOSURF_MESH_FORMAT_AUTO, NULL, out, err);
}

static isosurf_status read_string(const char *name, const char *text, isosurf_mesh *out,
                                  isosurf_error *err)
{
    test_write_file(test_path(name), text, strlen(text));
    return isosurf_read_mesh(test_path(name), ISOSURF_MESH_FORMAT_AUTO, NULL, out, err);
}

/* Big endian, double coordinates among other properties, an unknown element
 * with a list between vertex and face, a quad and a triangle. */
static void test_ply_big_endian_doubles(void)
{
    static const double xyz[4][3] = {{0.1, 0.2, 0.3}, {1e-3, -5, 7.25}, {1, 2, 3}, {-0.5, 0, 4}};
    bytes b = {0};
    b_str(&b, "ply\r\nformat binary_big_endian 1.0\r\ncomment hand written\n"
              "obj_info nothing\n"
              "element vertex 4\nproperty uchar flags\nproperty double x\nproperty double y\n"
              "property double z\nproperty float confidence\n"
              "element edge 2\nproperty list uchar int vertex_pair\nproperty short weight\n"
              "element face 2\nproperty uchar intensity\n"
              "property list uchar int vertex_indices\nproperty float quality\n"
              "end_header\n");
    for (int v = 0; v < 4; v++) {
        b_uint(&b, (uint8_t)(v * 40), 1, 0);
        for (int k = 0; k < 3; k++)
            b_f64(&b, xyz[v][k], 1);
        b_f32(&b, 0.5f, 1);
    }
    for (int e = 0; e < 2; e++) { /* edges: lists of 2 and 3 ints, then a short */
        b_uint(&b, (uint8_t)(2 + e), 1, 0);
        for (int i = 0; i < 2 + e; i++)
            b_uint(&b, (uint32_t)(1000 + i), 4, 1);
        b_uint(&b, (uint16_t)-7, 2, 1);
    }
    b_uint(&b, 9, 1, 0); /* quad 0 1 2 3 */
    b_uint(&b, 4, 1, 0);
    for (int i = 0; i < 4; i++)
        b_uint(&b, (uint32_t)i, 4, 1);
    b_f32(&b, 1.0f, 1);
    b_uint(&b, 9, 1, 0); /* triangle 3 2 1 */
    b_uint(&b, 3, 1, 0);
    for (int i = 3; i >= 1; i--)
        b_uint(&b, (uint32_t)i, 4, 1);
    b_f32(&b, 2.0f, 1);

    isosurf_mesh m = {0};
    isosurf_error err_ = {0}, *err = &err_;
    CHECK_OK(read_bytes("big_endian.ply", &b, &m, err), err);
    b_free(&b);
    CHECK(m.vertex_count == 4 && m.triangle_count == 3 && m.normals == NULL);
    if (m.vertex_count == 4 && m.triangle_count == 3) {
        for (int v = 0; v < 4; v++)
            for (int k = 0; k < 3; k++)
                CHECK(m.positions[3 * v + k] == (float)xyz[v][k]);
        static const uint32_t expect[9] = {0, 1, 2, 0, 2, 3, 3, 2, 1};
        CHECK(memcmp(m.indices, expect, sizeof expect) == 0);
    }
    isosurf_mesh_free(&m);
}

/* ASCII cube of quads with normals given per vertex and other names for the
 * list (vertex_index, ushort count, short indices). */
static void test_ply_quads(void)
{
    const char *text = "ply\n"
                       "format ascii 1.0\n"
                       "element vertex 8\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "property float nz\nproperty float nx\nproperty float ny\n"
                       "property uchar red\n"
                       "element face 6\n"
                       "property list ushort short vertex_index\n"
                       "end_header\n"
                       "0 0 0  -1 -1 -1 255\n1 0 0  -1 1 -1 0\n0 1 0  -1 -1 1 0\n"
                       "1 1 0  -1 1 1 0\n0 0 1  1 -1 -1 0\n1 0 1  1 1 -1 0\n"
                       "0 1 1  1 -1 1 0\n1 1 1  1 1 1 0\n"
                       "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
    isosurf_mesh m = {0};
    isosurf_error err_ = {0}, *err = &err_;
    CHECK_OK(read_string("quads.ply", text, &m, err), err);
    CHECK(m.vertex_count == 8 && m.triangle_count == 12 && m.normals != NULL);
    if (m.triangle_count == 12 && m.normals) {
        static const uint32_t first[6] = {0, 2, 3, 0, 3, 1};
        CHECK(memcmp(m.indices, first, sizeof first) == 0);
        /* Signed volume of the unit cube through the divergence theorem. */
        double vol = 0;
        for (size_t t = 0; t < 12; t++) {
            const float *a = m.positions + 3 * m.indices[3 * t];
            const float *b = m.positions + 3 * m.indices[3 * t + 1];
            const float *c = m.positions + 3 * m.indices[3 * t + 2];
            vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                    a[2] * (b[0] * c[1] - b[1] * c[0])) /
                   6.0;
        }
        CHECK_NEAR(vol, 1.0, 1e-12);
        /* nz came first in the file: vertex 4 is (0,0,1) with nz 1, nx -1, ny -1. */
        CHECK(m.normals[12] == -1 && m.normals[13] == -1 && m.normals[14] == 1);
    }
    isosurf_mesh_free(&m);

    /* Little endian with int counts and a pentagon, plus a leading element
     * without properties and one with many items. */
    bytes b = {0};
    b_str(&b, "ply\nformat binary_little_endian 1.0\nelement nothing 1000000000000\n"
              "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 1\nproperty list int uint8 vertex_indices\nend_header\n");
    for (int v = 0; v < 5; v++)
        for (int k = 0; k < 3; k++)
            b_f32(&b, (float)(v * 3 + k), 0);
    b_uint(&b, 5, 4, 0);
    for (uint8_t i = 0; i < 5; i++)
        b_uint(&b, i, 1, 0);
    CHECK_OK(read_bytes("pentagon.ply", &b, &m, err), err);
    b_free(&b);
    CHECK(m.vertex_count == 5 && m.triangle_count == 3);
    if (m.triangle_count == 3) {
        static const uint32_t fan[9] = {0, 1, 2, 0, 2, 3, 0, 3, 4};
        CHECK(memcmp(m.indices, fan, sizeof fan) == 0);
        CHECK(m.positions[14] == 14.0f);
    }
    isosurf_mesh_free(&m);

    /* A point cloud: no face element at all. */
    CHECK_OK(read_string("points.ply",
                         "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\n"
                         "property double y\nproperty double z\nend_header\n1 2 3\n4 5 6\n",
                         &m, err),
             err);
    CHECK(m.vertex_count == 2 && m.triangle_count == 0 && m.indices != NULL);
    isosurf_mesh_free(&m);
}

static void test_obj_forms(void)
{
    const char *text = "# a hand-written OBJ\n"
                       "mtllib thing.mtl\n"
                       "o thing\n"
                       "v 0 0 0\n"
                       "v 1 0 0\r\n"
                       "v 1 1 0 1.0\n"
                       "v 0 1 0 0.5 0.5 0.5\n"
                       "\n"
                       "vt 0 0\nvt 1 0\nvt 1 1\n"
                       "vn 0 0 1\n"
                       "g group\nusemtl red\ns off\n"
                       "f -4/1/1 -3/2/1 -2/3/1 -1/1/1\n" /* quad, negative, a/b/c */
                       "f 1 2 3\n"                       /* a */
                       "f 1//1 3//1 4//1 # trailing comment\n"
                       "f 1/1 2/2 3/3\n"        /* a/b */
                       "\tf  4/3   3/2 2/1  \n" /* extra whitespace */
                       "v 5 5 5\n"
                       "f -1 -2 -3\n"; /* relative to the 5 vertices */
    isosurf_mesh m = {0};
    isosurf_error err_ = {0}, *err = &err_;
    CHECK_OK(read_string("forms.obj", text, &m, err), err);
    CHECK(m.vertex_count == 5 && m.triangle_count == 7);
    CHECK(m.normals == NULL); /* some corners have no vn */
    if (m.triangle_count == 7) {
        static const uint32_t expect[21] = {0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2,
                                            3, 0, 1, 2, 3, 2, 1, 4, 3, 2};
        CHECK(memcmp(m.indices, expect, sizeof expect) == 0);
        CHECK(m.positions[12] == 5.0f && m.positions[9] == 0.0f && m.positions[10] == 1.0f);
    }
    isosurf_mesh_free(&m);

    /* One vn shared by every corner: consistent, so the mesh gets normals. */
    CHECK_OK(read_string("shared_vn.obj",
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                         "f 1//1 2//1 3//1 4//1\n",
                         &m, err),
             err);
    CHECK(m.triangle_count == 2 && m.normals != NULL);
    if (m.normals)
        for (int v = 0; v < 4; v++)
            CHECK(m.normals[3 * v] == 0 && m.normals[3 * v + 1] == 0 && m.normals[3 * v + 2] == 1);
    isosurf_mesh_free(&m);

    /* A vertex with two different normals: no per-vertex normals. */
    CHECK_OK(read_string("split_vn.obj",
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\nvn 0 1 0\n"
                         "f 1//1 2//1 3//1\nf 1//2 3//2 2//2\n",
                         &m, err),
             err);
    CHECK(m.triangle_count == 2 && m.normals == NULL);
    isosurf_mesh_free(&m);

    /* Forward references (faces before vertices) are resolved at the end. */
    CHECK_OK(read_string("forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", &m, err), err);
    CHECK(m.vertex_count == 3 && m.triangle_count == 1);
    isosurf_mesh_free(&m);

    /* An empty file is an empty mesh. */
    CHECK_OK(read_string("empty.obj", "", &m, err), err);
    CHECK(m.vertex_count == 0 && m.triangle_count == 0 && m.positions && m.indices);
    isosurf_mesh_free(&m);
}

static void test_stl_special(void)
{
    isosurf_mesh oct = {0}, m = {0};
    isosurf_error err_ = {0}, *err = &err_;
    make_octahedron(&oct, 0);

    /* A binary STL whose header starts with "solid" is still binary. */
    const char *path = test_path("solid_header.stl");
    CHECK_OK(isosurf_write_mesh(path, &oct, 0, 0, err), err);
    size_t n;
    const char *bin = read_text(path, &n);
    CHECK(bin && n == 84 + 50 * 8);
    if (bin && n == 84 + 50 * 8) {
        static unsigned char copy[84 + 50 * 8];
        memcpy(copy, bin, n);
        memcpy(copy, "solid exported by some CAD tool", 31);
        test_write_file(path, copy, n);
        CHECK_OK(isosurf_read_mesh(path, 0, NULL, &m, err), err);
        check_welded(&oct, &m, "binary with solid header");
        isosurf_mesh_free(&m);
    }

    /* ASCII with upper-case keywords, a CRLF, two solids, a nameless end. */
    CHECK_OK(read_string("two_solids.stl",
                         "SOLID first\r\n FACET NORMAL 0 0 1\n OUTER LOOP\n"
                         "VERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\nENDFACET\n"
                         "ENDSOLID first\nsolid\nfacet normal 0 0 0 outer loop vertex 0 0 0 "
                         "vertex 0 1 0 vertex -1 0 0 endloop endfacet endsolid\n",
                         &m, err),
             err);
    CHECK(m.triangle_count == 2 && m.vertex_count == 4);
    isosurf_mesh_free(&m);

    /* -0.0 and +0.0 weld into one vertex; first appearance order. */
    isosurf_mesh soup = {0};
    CHECK_OK(isosurf_mesh_alloc(&soup, 6, 2, 0, NULL, NULL), err);
    static const float p[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -0.0f, 1, 0, 1, 0, -0.0f, 1, 1, 0};
    memcpy(soup.positions, p, sizeof p);
    for (uint32_t i = 0; i < 6; i++)
        soup.indices[i] = i;
    CHECK_OK(isosurf_write_mesh(test_path("negzero.stl"), &soup, 0, 0, err), err);
    CHECK_OK(isosurf_read_mesh(test_path("negzero.stl"), 0, NULL, &m, err), err);
    CHECK(m.vertex_count == 4 && m.triangle_count == 2);
    if (m.triangle_count == 2) {
        static const uint32_t expect[6] = {0, 1, 2, 2, 1, 3};
        CHECK(memcmp(m.indices, expect, sizeof expect) == 0);
    }
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&soup);

    /* A binary STL with no triangles. */
    unsigned char empty[84] = "isosurf empty";
    test_write_file(test_path("empty.stl"), empty, sizeof empty);
    CHECK_OK(isosurf_read_mesh(test_path("empty.stl"), 0, NULL, &m, err), err);
    CHECK(m.vertex_count == 0 && m.triangle_count == 0);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&oct);
}

/* The caller's allocator owns the mesh a reader returns. */
static void test_allocator(void)
{
    isosurf_mesh oct = {0};
    isosurf_error err_ = {0}, *err = &err_;
    make_octahedron(&oct, 1);
    const char *names[] = {"alloc.stl", "alloc.obj", "alloc.ply"};
    for (int i = 0; i < 3; i++) {
        test_alloc c = {.budget = -1};
        isosurf_allocator a = test_alloc_allocator(&c);
        isosurf_mesh m = {0};
        CHECK_OK(isosurf_write_mesh(test_path(names[i]), &oct, 0, 0, err), err);
        CHECK_OK(isosurf_read_mesh(test_path(names[i]), 0, &a, &m, err), err);
        CHECK(c.calls > 0 && m.allocator.user == &c);
        isosurf_mesh_free(&m);
        CHECK_MSG(c.live == 0, "%s: %ld allocations left", names[i], c.live);
    }
    isosurf_mesh_free(&oct);
}

int main(void)
{
    test_round_trips();
    test_sniffing();
    test_unknown_format();
    test_golden();
    test_ply_big_endian_doubles();
    test_ply_quads();
    test_obj_forms();
    test_stl_special();
    test_allocator();
    return test_finish("test_mesh_io");
}
