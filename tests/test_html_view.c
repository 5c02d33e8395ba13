/*
 * test_html_view.c - isosurf_write_html_view (issue 10's browser viewer):
 * the page embeds the positions, normals and indices exactly (base64 of
 * little-endian words, across the encoder's chunk boundary), fills every
 * field of the template, escapes the title for HTML and for the JSON inside
 * <script>, gives the same bytes twice, and refuses bad meshes and options
 * with exact messages, writing nothing. The base64 encoder is checked
 * against RFC 4648's padding on its own. tests/browser/ draws the page.
 */
#include "test_util.h"

#include "../view/base64.h"

#include <stdint.h>

static char *read_text(const char *path)
{
    size_t n;
    return (char *)test_read_file(path, &n);
}

static int b64_value(char c)
{
    if (c >= 'A' && c <= 'Z')
        return c - 'A';
    if (c >= 'a' && c <= 'z')
        return c - 'a' + 26;
    if (c >= '0' && c <= '9')
        return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
}

/* Decodes the base64 text of the <script id="isosurf-NAME"> block; returns
 * the byte count, or -1 when the block is missing or not base64. */
static long decode_block(const char *page, const char *name, uint8_t *out, size_t cap)
{
    char open_tag[128];
    snprintf(open_tag, sizeof open_tag, "id=\"isosurf-%s\">", name);
    const char *s = strstr(page, open_tag);
    if (!s)
        return -1;
    s += strlen(open_tag);
    const char *end = strstr(s, "</script>");
    if (!end || (end - s) % 4)
        return -1;
    size_t n = 0;
    for (; s < end; s += 4) {
        int v[4];
        for (int k = 0; k < 4; k++)
            v[k] = s[k] == '=' ? 0 : b64_value(s[k]);
        if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[3] < 0)
            return -1;
        uint32_t w = (uint32_t)v[0] << 18 | (uint32_t)v[1] << 12 | (uint32_t)v[2] << 6 | v[3];
        int bytes = s[2] == '=' ? 1 : s[3] == '=' ? 2 : 3;
        for (int k = 0; k < bytes; k++) {
            if (n >= cap)
                return -1;
            out[n++] = (uint8_t)(w >> (16 - 8 * k));
        }
    }
    return (long)n;
}

/* The little-endian bytes of `count` words at `words`. */
static void le_bytes(const void *words, size_t count, uint8_t *out)
{
    for (size_t i = 0; i < count; i++) {
        uint32_t w;
        memcpy(&w, (const uint8_t *)words + 4 * i, 4);
        for (int k = 0; k < 4; k++)
            out[4 * i + k] = (uint8_t)(w >> (8 * k));
    }
}

static void test_base64_padding(void)
{
    /* Words 0x64636261 ("abcd" little-endian) and 0x68676665 ("efgh"). */
    const uint32_t words[2] = {0x64636261u, 0x68676665u};
    const char *want[3] = {"", "YWJjZA==", "YWJjZGVmZ2g="};
    for (size_t n = 0; n <= 2; n++) {
        const char *path = test_path("b64.txt");
        isosurf_atomic_file f;
        isosurf_error err;
        CHECK_OK(isosurf__atomic_open(&f, path, 0, &err), &err);
        CHECK_OK(isosurf__base64_write_words(&f, words, n, &err), &err);
        CHECK_OK(isosurf__atomic_commit(&f, &err), &err);
        char *text = read_text(path);
        CHECK_MSG(text && strcmp(text, want[n]) == 0, "%zu words: '%s', want '%s'", n,
                  text ? text : "(none)", want[n]);
        CHECK(isosurf__base64_length(n) == strlen(want[n]));
        free(text);
    }
}

/* A mesh of `nv` vertices with distinct coordinates (negative, fractional,
 * tiny) and a fan of triangles; normals if asked. */
static isosurf_mesh make_mesh(size_t nv, int with_normals)
{
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_mesh_alloc(&m, nv, nv - 2, with_normals, NULL, &err)) {
        fprintf(stderr, "alloc: %s\n", err.message);
        exit(2);
    }
    for (size_t i = 0; i < 3 * nv; i++) {
        m.positions[i] = (float)((double)i * 0.37 - 100.0 + 1e-30 * (double)i);
        if (with_normals)
            m.normals[i] = (float)(i % 3 == 2 ? 1.0 : -0.0);
    }
    for (size_t t = 0; t + 2 < nv; t++) {
        m.indices[3 * t] = 0;
        m.indices[3 * t + 1] = (uint32_t)(t + 1);
        m.indices[3 * t + 2] = (uint32_t)(t + 2);
    }
    return m;
}

static void check_block(const char *page, const char *name, const void *words, size_t count)
{
    size_t nbytes = 4 * count;
    uint8_t *got = malloc(nbytes + 16), *want = malloc(nbytes + 1);
    long n = decode_block(page, name, got, nbytes + 16);
    le_bytes(words, count, want);
    CHECK_MSG(n == (long)nbytes, "%s: %ld bytes, want %zu", name, n, nbytes);
    CHECK_MSG(n == (long)nbytes && memcmp(got, want, nbytes) == 0, "%s: the bytes differ", name);
    free(got);
    free(want);
}

static void test_page_carries_the_mesh(void)
{
    /* 1100 vertices: 3300 words per array, past the encoder's 3072-word chunk. */
    isosurf_mesh m = make_mesh(1100, 1);
    isosurf_html_view_options o = {ISOSURF_VIEW_SIDE, ISOSURF_COLOR_NORMAL, "part.ply", NULL};
    const char *path = test_path("part.html");
    isosurf_error err;
    CHECK_OK(isosurf_write_html_view(path, &m, &o, &err), &err);
    char *page = read_text(path);
    CHECK(page != NULL);
    if (page) {
        check_block(page, "positions", m.positions, 3 * m.vertex_count);
        check_block(page, "normals", m.normals, 3 * m.vertex_count);
        check_block(page, "indices", m.indices, 3 * m.triangle_count);
        CHECK(strstr(page, "{\"name\": \"part.ply\", \"vertices\": 1100, \"triangles\": 1098, "
                           "\"normals\": true, \"color\": \"normal\", \"view\": \"side\"}"));
        CHECK(strstr(page, "<title>part.ply - isosurf view</title>"));
        CHECK(strstr(page, "<meta name=\"generator\" content=\"isosurf " ISOSURF_VERSION_STRING
                           "\">"));
        const char *fields[] = {"@TITLE@", "@VERSION@", "@MESH_INFO@", "@POSITIONS@",
                                "@NORMALS@", "@INDICES@", "@VIEWER_JS@"};
        for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
            CHECK_MSG(!strstr(page, fields[i]), "%s left in the page", fields[i]);
        CHECK(strstr(page, "getContext('webgl2'")); /* the viewer script is in */
        CHECK(!strstr(page, "http://") && !strstr(page, "https://"));
    }
    /* The same mesh gives the same bytes. */
    const char *again = test_path("again.html");
    CHECK_OK(isosurf_write_html_view(again, &m, &o, &err), &err);
    char *page2 = read_text(again);
    CHECK(page && page2 && strcmp(page, page2) == 0);
    free(page);
    free(page2);
    isosurf_mesh_free(&m);
}

static void test_defaults_and_escaping(void)
{
    isosurf_mesh m = make_mesh(3, 0);
    isosurf_error err;
    const char *path = test_path("plain.html");
    CHECK_OK(isosurf_write_html_view(path, &m, NULL, &err), &err);
    char *page = read_text(path);
    CHECK(page && strstr(page, "{\"name\": \"mesh\", \"vertices\": 3, \"triangles\": 1, "
                               "\"normals\": false, \"color\": \"plain\", \"view\": \"iso\"}"));
    CHECK(page && decode_block(page, "normals", NULL, 0) == 0); /* empty: the page computes them */
    free(page);

    isosurf_html_view_options o = {ISOSURF_VIEW_ISO, ISOSURF_COLOR_PLAIN,
                                   "</script><b a='1'>&\"\\\n", NULL};
    CHECK_OK(isosurf_write_html_view(path, &m, &o, &err), &err);
    page = read_text(path);
    CHECK(page && strstr(page, "<title>&lt;/script&gt;&lt;b a=&#39;1&#39;&gt;&amp;&quot;\\\n"
                               " - isosurf view</title>"));
    CHECK(page && strstr(page, "{\"name\": \"\\u003c/script\\u003e\\u003cb a='1'\\u003e\\u0026"
                               "\\\"\\\\\\u000a\", "));
    CHECK(page && !strstr(page, "</script><b"));
    free(page);

    /* An empty mesh is a page too (it draws nothing). */
    isosurf_mesh empty = {0};
    CHECK_OK(isosurf_write_html_view(test_path("empty.html"), &empty, NULL, &err), &err);
    isosurf_mesh_free(&m);
}

static void expect_error(const char *name, const isosurf_mesh *m,
                         const isosurf_html_view_options *o, isosurf_status want,
                         const char *message)
{
    const char *path = test_path(name);
    remove(path);
    isosurf_error err = {0};
    isosurf_status st = isosurf_write_html_view(path, m, o, &err);
    CHECK_MSG(st == want, "%s: %s, want %s", name, isosurf_status_name(st),
              isosurf_status_name(want));
    char full[1400];
    snprintf(full, sizeof full, "%s: %s", path, message);
    CHECK_MSG(strcmp(err.message, full) == 0, "%s: '%s', want '%s'", name, err.message, full);
    CHECK_MSG(!test_file_exists(path), "%s: a failed write left the page", name);
}

static void test_errors(void)
{
    isosurf_mesh m = make_mesh(4, 0);
    m.indices[4] = 4;
    expect_error("index.html", &m, NULL, ISOSURF_ERR_INVALID_ARGUMENT,
                 "triangle 1 has index 4 but there are 4 vertices");
    m.indices[4] = 2;
    m.positions[7] = NAN;
    expect_error("nan.html", &m, NULL, ISOSURF_ERR_INVALID_ARGUMENT,
                 "vertex 2 has a non-finite coordinate");
    m.positions[7] = 1;
    isosurf_html_view_options o = {ISOSURF_VIEW_ALL, ISOSURF_COLOR_PLAIN, NULL, NULL};
    expect_error("all.html", &m, &o, ISOSURF_ERR_INVALID_ARGUMENT,
                 "the page starts from one view (iso, front, side or top), not view 4");
    o.view = ISOSURF_VIEW_TOP;
    o.color = (isosurf_color)7;
    expect_error("colour.html", &m, &o, ISOSURF_ERR_INVALID_ARGUMENT, "unknown colour mode 7");
    /* Counts past what a browser string holds: refused before any data is read. */
    isosurf_mesh huge = m;
    huge.triangle_count = 33554431;
    expect_error("huge.html", &huge, NULL, ISOSURF_ERR_TOO_LARGE,
                 "4 vertices and 33554431 triangles are too many for a browser page (at most "
                 "33554430 each); decimate the mesh first (isosurf process --decimate)");
    isosurf_error err;
    CHECK(isosurf_write_html_view(test_path("none/x.html"), &m, NULL, &err) == ISOSURF_ERR_IO);
    isosurf_mesh_free(&m);
}

int main(void)
{
    test_base64_padding();
    test_page_carries_the_mesh();
    test_defaults_and_escaping();
    test_errors();
    return test_finish("test_html_view");
}
