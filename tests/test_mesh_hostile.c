/*
 * test_mesh_hostile.c - the mesh readers and writers against bad input: a
 * table of corrupt files with the status and message each must give, every
 * truncation prefix and many byte mutations of valid files (each must fail
 * cleanly or give a consistent mesh), every allocation failing in turn, and
 * writes that must fail without leaving or clobbering a file.
 */
#include "test_alloc.h"
#include "test_util.h"

#include <dirent.h>
#include <stdint.h>

static isosurf_error err_, *err = &err_;

/* No ".name.tmp*" left beside a failed write. */
static int temp_files_left(const char *name)
{
    DIR *d = opendir(test_tmp_dir());
    if (!d)
        return 0;
    char prefix[256];
    snprintf(prefix, sizeof prefix, ".%s.tmp", name);
    int found = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        found |= strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    closedir(d);
    return found;
}

/* A mesh a reader returned: every buffer present, every index in range. */
static int mesh_consistent(const isosurf_mesh *m)
{
    if (!m->positions || !m->indices)
        return 0;
    for (size_t i = 0; i < 3 * m->triangle_count; i++)
        if (m->indices[i] >= m->vertex_count)
            return 0;
    return 1;
}

static int mesh_zeroed(const isosurf_mesh *m)
{
    return !m->positions && !m->normals && !m->indices && !m->vertex_count && !m->triangle_count;
}

/* Reads `path`; checks that it fails with a message and a zeroed mesh, or
 * succeeds with a consistent one. Returns the status. */
static isosurf_status read_clean(const char *path, const char *what)
{
    isosurf_mesh m;
    memset(&m, 0x5a, sizeof m); /* garbage in: the reader must reset it */
    err->status = ISOSURF_OK;
    err->message[0] = '\0';
    isosurf_status st = isosurf_read_mesh(path, ISOSURF_MESH_FORMAT_AUTO, NULL, &m, err);
    if (st == ISOSURF_OK) {
        CHECK_MSG(mesh_consistent(&m), "%s: inconsistent mesh", what);
        isosurf_mesh_free(&m);
    } else {
        CHECK_MSG(mesh_zeroed(&m), "%s: mesh not zeroed after %s", what, isosurf_status_name(st));
        CHECK_MSG(err->status == st && err->message[0] != '\0', "%s: no message for %s", what,
                  isosurf_status_name(st));
    }
    return st;
}

/* ---- the table ------------------------------------------------------------- */

typedef struct hostile_case {
    const char *name;    /* file name; its extension picks the reader */
    const char *content; /* bytes */
    size_t size;         /* 0: strlen(content) */
    isosurf_status expect;
    const char *message; /* substring of the error message */
} hostile_case;

#define PLY_XYZ "property float x\nproperty float y\nproperty float z\n"
#define PLY_FACE "element face 1\nproperty list uchar int vertex_indices\n"
#define TRI_A "0 0 0\n1 0 0\n0 1 0\n"
/* Content with NUL bytes: the literal and its size. */
#define BIN(text) text, sizeof(text) - 1
/* 13 + 64 + 3 characters make an 80-byte STL header. */
#define DOTS64 "................................................................"

static const hostile_case cases[] = {
    /* PLY header */
    {"empty.ply", "", 0, ISOSURF_ERR_FORMAT, "empty.ply: PLY header has no end_header"},
    {"magic.ply", "plyx\nformat ascii 1.0\nend_header\n", 0, ISOSURF_ERR_FORMAT, "not a PLY file"},
    {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 0\n" PLY_XYZ, 0, ISOSURF_ERR_FORMAT,
     "no end_header"},
    {"unknown_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", 0,
     ISOSURF_ERR_UNSUPPORTED, "unknown PLY format 'binary_middle_endian'"},
    {"version.ply", "ply\nformat ascii 2.0\nend_header\n", 0, ISOSURF_ERR_UNSUPPORTED,
     "version 2.0"},
    {"noformat.ply", "ply\nelement vertex 0\n" PLY_XYZ "end_header\n", 0, ISOSURF_ERR_FORMAT,
     "no format line"},
    {"novertex.ply", "ply\nformat ascii 1.0\n" PLY_FACE "end_header\n3 0 1 2\n", 0,
     ISOSURF_ERR_FORMAT, "no vertex element"},
    {"noz.ply",
     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
     "end_header\n0 0\n",
     0, ISOSURF_ERR_FORMAT, "lacks an x, y or z"},
    {"nolist.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ
     "element face 1\nproperty int count\nend_header\n" TRI_A "3\n",
     0, ISOSURF_ERR_FORMAT, "no vertex_indices list"},
    {"scalar_indices.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ
     "element face 1\nproperty int vertex_indices\nend_header\n",
     0, ISOSURF_ERR_FORMAT, "must be a list of integers"},
    {"float_indices.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ
     "element face 1\nproperty list uchar float vertex_indices\nend_header\n",
     0, ISOSURF_ERR_FORMAT, "must be a list of integers"},
    {"float_count.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ
     "element face 1\nproperty list float int vertex_indices\nend_header\n",
     0, ISOSURF_ERR_FORMAT, "count type float is not an integer"},
    {"list_x.ply",
     "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\n"
     "property float y\nproperty float z\nend_header\n",
     0, ISOSURF_ERR_FORMAT, "vertex property x is a list"},
    {"twice_x.ply",
     "ply\nformat ascii 1.0\nelement vertex 1\n" PLY_XYZ "property double x\n"
     "end_header\n",
     0, ISOSURF_ERR_FORMAT, "vertex property x appears twice"},
    {"two_vertex.ply",
     "ply\nformat ascii 1.0\nelement vertex 1\n" PLY_XYZ "element vertex 1\n"
     "end_header\n",
     0, ISOSURF_ERR_FORMAT, "a second vertex element"},
    {"orphan_property.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", 0,
     ISOSURF_ERR_FORMAT, "line 3: property before any element"},
    {"bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n", 0,
     ISOSURF_ERR_FORMAT, "unknown property type 'half'"},
    {"int64.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int64 x\nend_header\n", 0,
     ISOSURF_ERR_UNSUPPORTED, "int64 is not supported"},
    {"bad_keyword.ply", "ply\nformat ascii 1.0\nfrobnicate 3\nend_header\n", 0, ISOSURF_ERR_FORMAT,
     "unknown header keyword 'frobnicate'"},
    {"bad_count.ply", "ply\nformat ascii 1.0\nelement vertex -3\n" PLY_XYZ "end_header\n", 0,
     ISOSURF_ERR_FORMAT, "element count '-3'"},
    {"huge_count_text.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n", 0,
     ISOSURF_ERR_FORMAT, "is not a count"},
    /* PLY counts against the file size */
    {"huge.ply",
     "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n" PLY_XYZ
     "end_header\n0123456789",
     0, ISOSURF_ERR_FORMAT, "huge.ply: element vertex declares 4000000000 items"},
    {"huge_ascii.ply",
     "ply\nformat ascii 1.0\nelement vertex 4000000000\n" PLY_XYZ "end_header\n0 0 0\n", 0,
     ISOSURF_ERR_FORMAT, "declares 4000000000 items"},
    {"huge_face.ply",
     BIN("ply\nformat binary_little_endian 1.0\nelement vertex 0\n" PLY_XYZ
         "element face 3000000000\nproperty list uchar int vertex_indices\n"
         "end_header\n\003\0\0\0\0"),
     ISOSURF_ERR_FORMAT, "element face declares 3000000000"},
    {"too_many_vertices.ply",
     "ply\nformat ascii 1.0\nelement vertex 5000000000\n" PLY_XYZ "end_header\n", 0,
     ISOSURF_ERR_FORMAT, "element vertex declares 5000000000 items"},
    {"huge_other.ply",
     "ply\nformat binary_big_endian 1.0\nelement vertex 0\n" PLY_XYZ
     "element blob 1000000\nproperty double a\nend_header\n",
     0, ISOSURF_ERR_FORMAT, "element blob declares 1000000"},
    /* PLY bodies */
    {"index_range.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ PLY_FACE "end_header\n" TRI_A "3 0 1 99\n",
     0, ISOSURF_ERR_FORMAT, "index_range.ply: face 0 has index 99 but there are 3 vertices"},
    {"index_negative.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ PLY_FACE "end_header\n" TRI_A "3 0 -1 2\n",
     0, ISOSURF_ERR_FORMAT, "face 0 has index -1"},
    {"index_float.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ PLY_FACE "end_header\n" TRI_A
     "3 0 1.5 2\n",
     0, ISOSURF_ERR_FORMAT, "face 0: '1.5' is not a valid int"},
    {"count_range.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ PLY_FACE "end_header\n" TRI_A
     "300 0 1 2\n",
     0, ISOSURF_ERR_FORMAT, "'300' is not a valid uchar"},
    {"not_number.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ "end_header\n0 0 0\n1 zero 0\n0 1 0\n", 0,
     ISOSURF_ERR_FORMAT, "vertex 1: 'zero' is not a valid float"},
    {"short_ascii.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ "end_header\n0 0 0\n1 0 0\n0 1\n", 0,
     ISOSURF_ERR_FORMAT, "vertex 2: unexpected end of the file"},
    {"two_gon.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\n" PLY_XYZ PLY_FACE "end_header\n" TRI_A "2 0 1\n", 0,
     ISOSURF_ERR_FORMAT, "face 0: polygon has 2 vertices"},
    {"long_list.ply",
     BIN("ply\nformat binary_little_endian 1.0\nelement vertex 3\n" PLY_XYZ PLY_FACE "end_header\n"
         "\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0"
         "\310\0\0\0\0\1\0\0\0\2\0\0\0"),
     ISOSURF_ERR_FORMAT, "face 0: list of 200 values but only 12 bytes remain"},
    {"long_other_list.ply",
     BIN("ply\nformat binary_little_endian 1.0\nelement vertex 0\n" PLY_XYZ
         "element stuff 1\nproperty list uint double v\nend_header\n"
         "\377\377\377\377\0\0\0\0\0\0\0\0"),
     ISOSURF_ERR_FORMAT, "stuff 0: list of 4294967295 values"},
    {"negative_list.ply",
     BIN("ply\nformat binary_little_endian 1.0\nelement vertex 0\n" PLY_XYZ
         "element stuff 1\nproperty list char double v\nend_header\n"
         "\377\0\0\0\0\0\0\0\0"),
     ISOSURF_ERR_FORMAT, "list length -1 is negative"},
    /* OBJ */
    {"not_number.obj", "v 1 2 abc\n", 0, ISOSURF_ERR_FORMAT,
     "not_number.obj: line 1: vertex coordinate 'abc' is not a number"},
    {"trailing.obj", "v 1 2 3.0.0\n", 0, ISOSURF_ERR_FORMAT, "'3.0.0' is not a number"},
    {"short_v.obj", "v 1 2\n", 0, ISOSURF_ERR_FORMAT, "vertex has 2 coordinates"},
    {"short_vn.obj", "v 1 2 3\nvn 0 1\n", 0, ISOSURF_ERR_FORMAT, "line 2: normal has 2"},
    {"bad_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 0, ISOSURF_ERR_FORMAT,
     "line 4: face corner 'x' is not an index"},
    {"bad_corner2.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/a\n", 0, ISOSURF_ERR_FORMAT,
     "face corner '3/a' is not an index"},
    {"four_parts.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/1/1\n", 0, ISOSURF_ERR_FORMAT,
     "more than 3 parts"},
    {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", 0, ISOSURF_ERR_FORMAT,
     "range.obj: line 4: face has vertex index 9 but the file has 3 vertices"},
    {"negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -5\n", 0, ISOSURF_ERR_FORMAT,
     "vertex index -5 but only 3 are defined"},
    {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 0, ISOSURF_ERR_FORMAT,
     "vertex index 0 (OBJ indices start at 1)"},
    {"two_corners.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", 0, ISOSURF_ERR_FORMAT, "face has 2 vertices"},
    {"normal_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n", 0,
     ISOSURF_ERR_FORMAT, "face has normal index 2 but the file has 1 normals"},
    {"texture_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 0, ISOSURF_ERR_FORMAT,
     "texture index 1 but the file has 0 texture coordinates"},
    {"overflow.obj", "v 0 0 0\nf 1 1 99999999999999999999\n", 0, ISOSURF_ERR_FORMAT,
     "is not an index"},
    {"big_index.obj", "v 0 0 0\nf 1 1 5000000000\n", 0, ISOSURF_ERR_TOO_LARGE,
     "vertex index 5000000000 exceeds 32-bit indices"},
    {"long_token.obj",
     "v 1 2 "
     "1111111111111111111111111111111111111111111111111111111111111111111111111111111111111111"
     "111111111111111111111111111111111111111111111111111111111111111111111111\n",
     0, ISOSURF_ERR_FORMAT, "..."},
    /* STL */
    {"tiny.stl", "abc", 0, ISOSURF_ERR_FORMAT, "tiny.stl: 3 bytes are too short for a binary STL"},
    {"declares.stl",
     BIN("binary header" DOTS64 "end\350\003\0\0"
         "nnnnnnnnnnnnaaaaaaaaaaaabbbbbbbbbbbbcccccccccccc\0\0"
         "nnnnnnnnnnnnaaaaaaaaaaaabbbbbbbbbbbbcccccccccccc\0\0"
         "nnnnnnnnnnnnaaaaaaaaaaaabbbbbbbbbbbbcccccccccccc\0\0"),
     ISOSURF_ERR_FORMAT, "declares.stl: binary STL declares 1000 triangles but the file holds 3"},
    {"stray.stl",
     BIN("binary header" DOTS64 "end\001\0\0\0"
         "nnnnnnnnnnnnaaaaaaaaaaaabbbbbbbbbbbbcccccccccccc\0\0xyz"),
     ISOSURF_ERR_FORMAT, "declares 1 triangles but the file holds 1 (and 3 stray bytes)"},
    {"solid_binary.stl",
     BIN("solid binary." DOTS64 "end\002\0\0\0"
         "nnnnnnnnnnnnaaaaaaaaaaaabbbbbbbbbbbbcccccccccccc\0\0"),
     ISOSURF_ERR_FORMAT, "declares 2 triangles but the file holds 1"},
    {"no_endsolid.stl",
     "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
     "endloop\nendfacet\n",
     0, ISOSURF_ERR_FORMAT, "line 9: missing 'endsolid'"},
    {"bad_vertex.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 one\n", 0,
     ISOSURF_ERR_FORMAT, "ASCII STL line 5: 'one' is not a number"},
    {"two_vertices.stl",
     "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", 0,
     ISOSURF_ERR_FORMAT, "expected 'vertex', found 'endloop'"},
    {"junk_after.stl", "solid x\nendsolid x\ngarbage\n", 0, ISOSURF_ERR_FORMAT, "found 'garbage'"},
    {"not_stl.stl",
     "this is not an STL file at all, but it is long enough to be one if it were "
     "binary, which it is not",
     0, ISOSURF_ERR_FORMAT, "binary STL declares"},
    /* dispatch */
    {"mystery.xyz", "hello", 0, ISOSURF_ERR_UNSUPPORTED,
     "mystery.xyz: unknown mesh file extension and contents (supported: .stl, .obj, .ply, .off or .vtk)"},
};

static void test_table(void)
{
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const hostile_case *c = &cases[i];
        const char *path = test_path(c->name);
        test_write_file(path, c->content, c->size ? c->size : strlen(c->content));
        isosurf_status st = read_clean(path, c->name);
        CHECK_MSG(st == c->expect, "%s: got %s, expected %s (%s)", c->name, isosurf_status_name(st),
                  isosurf_status_name(c->expect), err->message);
        CHECK_MSG(st == ISOSURF_OK || strstr(err->message, c->message) != NULL,
                  "%s: message \"%s\" lacks \"%s\"", c->name, err->message, c->message);
    }
    isosurf_mesh m;
    CHECK(isosurf_read_mesh(test_path("does_not_exist.ply"), 0, NULL, &m, err) == ISOSURF_ERR_IO);
    CHECK(strstr(err->message, "does_not_exist.ply") != NULL && mesh_zeroed(&m));
    CHECK(isosurf_read_mesh(test_tmp_dir(), ISOSURF_MESH_FORMAT_PLY, NULL, &m, err) ==
          ISOSURF_ERR_IO);
    CHECK(isosurf_read_mesh(test_path("empty.ply"), (isosurf_mesh_format)42, NULL, &m, err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
}

/* ---- truncations and mutations of valid files ---------------------------------- */

static void make_octahedron(isosurf_mesh *m)
{
    static const float p[18] = {1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1};
    static const uint32_t t[24] = {0, 1, 2, 3, 2, 1, 0, 2, 4, 3, 4, 2,
                                   0, 5, 1, 3, 1, 5, 0, 4, 5, 3, 5, 4};
    CHECK_OK(isosurf_mesh_alloc(m, 6, 8, 1, NULL, NULL), err);
    memcpy(m->positions, p, sizeof p);
    memcpy(m->normals, p, sizeof p);
    memcpy(m->indices, t, sizeof t);
}

typedef struct sample_file {
    const char *name;
    isosurf_mesh_format format;
    unsigned flags;
} sample_file;

static const sample_file samples[] = {
    {"sample_bin.ply", ISOSURF_MESH_FORMAT_PLY, 0},
    {"sample_ascii.ply", ISOSURF_MESH_FORMAT_PLY, ISOSURF_WRITE_ASCII},
    {"sample_bin.stl", ISOSURF_MESH_FORMAT_STL, 0},
    {"sample_ascii.stl", ISOSURF_MESH_FORMAT_STL, ISOSURF_WRITE_ASCII},
    {"sample.obj", ISOSURF_MESH_FORMAT_OBJ, 0},
};

/* Every prefix: binary PLY and STL must fail (their sizes are declared);
 * any of them may succeed only with a consistent mesh. */
static void test_truncations(const isosurf_mesh *oct)
{
    for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
        const char *path = test_path(samples[s].name);
        CHECK_OK(isosurf_write_mesh(path, oct, samples[s].format, samples[s].flags, err), err);
        size_t n;
        unsigned char *full = test_read_file(path, &n);
        CHECK(full != NULL && n > 0);
        char cut[64];
        snprintf(cut, sizeof cut, "cut_%s", samples[s].name);
        const char *cut_path = test_path(cut);
        int binary = samples[s].flags == 0 && samples[s].format != ISOSURF_MESH_FORMAT_OBJ;
        size_t ok = 0;
        for (size_t len = 0; full && len < n; len++) {
            test_write_file(cut_path, full, len);
            isosurf_status st = read_clean(cut_path, cut);
            ok += st == ISOSURF_OK;
            CHECK_MSG(st == ISOSURF_OK || st == ISOSURF_ERR_FORMAT, "%s at %zu bytes: %s", cut, len,
                      err->message);
        }
        if (binary)
            CHECK_MSG(ok == 0, "%s: %zu truncations read as valid", cut, ok);
        free(full);
    }
}

static uint64_t next_random(uint64_t *state)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return *state >> 33;
}

/* Seeded random byte changes: overwrite, insert a digit, delete a byte. */
static void test_mutations(void)
{
    uint64_t seed = 12345;
    static const char digits[] = "0123456789-9 \n/";
    for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
        size_t n;
        unsigned char *full = test_read_file(test_path(samples[s].name), &n);
        if (!full)
            continue;
        unsigned char *buf = malloc(n + 8);
        char name[64];
        snprintf(name, sizeof name, "mut_%s", samples[s].name);
        const char *path = test_path(name);
        for (int round = 0; round < 400; round++) {
            memcpy(buf, full, n);
            size_t len = n;
            int edits = 1 + (int)(next_random(&seed) % 3);
            for (int e = 0; e < edits; e++) {
                size_t at = next_random(&seed) % len;
                switch (next_random(&seed) % 3) {
                case 0: buf[at] = (unsigned char)next_random(&seed); break;
                case 1:
                    memmove(buf + at + 1, buf + at, len - at);
                    buf[at] = (unsigned char)digits[next_random(&seed) % (sizeof digits - 1)];
                    len++;
                    break;
                default:
                    memmove(buf + at, buf + at + 1, len - at - 1);
                    len--;
                    break;
                }
            }
            test_write_file(path, buf, len);
            read_clean(path, name);
        }
        free(buf);
        free(full);
    }
}

/* ---- every allocation failing in turn ------------------------------------------- */

static void test_out_of_memory(const isosurf_mesh *oct)
{
    for (size_t s = 0; s < sizeof samples / sizeof samples[0]; s++) {
        const char *path = test_path(samples[s].name);
        int succeeded = 0;
        for (int k = 0; k < 200 && !succeeded; k++) {
            test_alloc f = {.budget = k, .fail_once = 1};
            isosurf_allocator a = test_alloc_allocator(&f);
            isosurf_mesh m;
            isosurf_status st = isosurf_read_mesh(path, 0, &a, &m, err);
            if (st == ISOSURF_OK) {
                succeeded = 1;
                CHECK(mesh_consistent(&m));
                isosurf_mesh_free(&m);
            } else {
                CHECK_MSG(st == ISOSURF_ERR_NO_MEMORY, "%s, failing allocation %d: %s",
                          samples[s].name, k, err->message);
                CHECK(mesh_zeroed(&m));
            }
            CHECK_MSG(f.live == 0, "%s, failing allocation %d: %ld blocks leaked", samples[s].name,
                      k, f.live);
        }
        CHECK_MSG(succeeded, "%s never read with a failing allocator", samples[s].name);
    }

    /* A writer's chunk buffer comes from the mesh's allocator. */
    test_alloc f = {.budget = 0, .fail_once = 1};
    isosurf_mesh m = *oct;
    m.allocator = test_alloc_allocator(&f);
    const char *path = test_path("oom.ply");
    remove(path);
    CHECK(isosurf_write_mesh(path, &m, 0, 0, err) == ISOSURF_ERR_NO_MEMORY);
    CHECK(!test_file_exists(path) && f.live == 0);
}

/* ---- failed writes ----------------------------------------------------------------- */

static void test_failed_writes(const isosurf_mesh *oct)
{
    /* A folder that does not exist: IO, nothing created. */
    char missing[1200];
    snprintf(missing, sizeof missing, "%s/no/such/folder/m.ply", test_tmp_dir());
    CHECK(isosurf_write_mesh(missing, oct, 0, 0, err) == ISOSURF_ERR_IO);
    CHECK(strstr(err->message, "no/such/folder/m.ply") != NULL);
    CHECK(!test_file_exists(missing));
    CHECK(isosurf_write_mesh(test_path("nofile/"), oct, ISOSURF_MESH_FORMAT_PLY, 0, err) ==
          ISOSURF_ERR_IO);

    /* An existing file survives a write that fails validation. */
    static const char keep[] = "precious contents\n";
    const char *names[] = {"keep.ply", "keep.stl", "keep.obj"};
    isosurf_mesh bad = *oct;
    uint32_t idx[24];
    memcpy(idx, oct->indices, sizeof idx);
    idx[17] = 6; /* one past the last vertex */
    bad.indices = idx;
    for (int i = 0; i < 3; i++) {
        const char *path = test_path(names[i]);
        test_write_file(path, keep, sizeof keep - 1);
        CHECK(isosurf_write_mesh(path, &bad, 0, ISOSURF_WRITE_ASCII, err) == ISOSURF_ERR_FORMAT);
        CHECK_MSG(strstr(err->message, "triangle 5 has index 6 but there are 6 vertices") != NULL,
                  "%s", err->message);
        size_t n;
        unsigned char *got = test_read_file(path, &n);
        CHECK(got && n == sizeof keep - 1 && memcmp(got, keep, n) == 0);
        free(got);
        CHECK(!temp_files_left(names[i]));
    }

    /* Extension and flag errors name the path. */
    CHECK(isosurf_write_mesh(test_path("m.gltf"), oct, 0, 0, err) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err->message, "m.gltf") && strstr(err->message, ".stl, .obj, .ply, .glb, .vtp, .gii, .off or .vtk"));
    CHECK(!test_file_exists(test_path("m.gltf")));
    CHECK(isosurf_write_mesh(test_path("noext"), oct, 0, 0, err) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(isosurf_write_mesh(test_path("m.ply"), oct, 0, ISOSURF_WRITE_GZIP, err) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(isosurf_write_mesh(test_path("m.ply"), oct, (isosurf_mesh_format)9, 0, err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);

    /* Sizes past what the formats hold (no data is touched: the counts are
     * checked first). */
    isosurf_mesh huge = *oct;
    huge.triangle_count = (size_t)UINT32_MAX + 1;
    CHECK(isosurf_write_mesh(test_path("huge_w.stl"), &huge, 0, 0, err) == ISOSURF_ERR_TOO_LARGE);
    CHECK(strstr(err->message, "huge_w.stl") != NULL);
    huge = *oct;
    huge.vertex_count = (size_t)UINT32_MAX + 1;
    CHECK(isosurf_write_mesh(test_path("huge_w.ply"), &huge, 0, 0, err) == ISOSURF_ERR_TOO_LARGE);
    CHECK(!test_file_exists(test_path("huge_w.stl")) && !test_file_exists(test_path("huge_w.ply")));

    /* An empty mesh is fine everywhere. */
    isosurf_mesh empty = {0};
    const char *empties[] = {"empty_w.stl", "empty_w.obj", "empty_w.ply"};
    for (int i = 0; i < 3; i++) {
        isosurf_mesh m;
        CHECK_OK(isosurf_write_mesh(test_path(empties[i]), &empty, 0, 0, err), err);
        CHECK_OK(isosurf_read_mesh(test_path(empties[i]), 0, NULL, &m, err), err);
        CHECK(m.vertex_count == 0 && m.triangle_count == 0);
        isosurf_mesh_free(&m);
    }
}

int main(void)
{
    isosurf_mesh oct = {0};
    make_octahedron(&oct);
    test_table();
    test_truncations(&oct);
    test_mutations();
    test_out_of_memory(&oct);
    test_failed_writes(&oct);
    isosurf_mesh_free(&oct);
    return test_finish("test_mesh_hostile");
}
