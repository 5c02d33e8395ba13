/*
 * test_volume_view.c - isosurf_write_html_volume_view: the page holds the
 * volume's description, its compressed samples (inflated back here with
 * zlib: the very bytes of the view, strided views packed), the marks and the
 * WebAssembly module; the cap, the methods and the levels it refuses, with
 * nothing written; UNSUPPORTED where the library has no module.
 */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

extern const size_t isosurf__view_wasm_size;

/* The text between `open` and the next '<' of the page. */
static char *between(const char *page, const char *open)
{
    const char *a = strstr(page, open);
    if (!a)
        return NULL;
    a += strlen(open);
    const char *b = strchr(a, '<');
    char *s = malloc((size_t)(b - a) + 1);
    memcpy(s, a, (size_t)(b - a));
    s[b - a] = 0;
    return s;
}

static size_t unbase64(const char *in, unsigned char *out)
{
    static const char *abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t n = 0;
    unsigned acc = 0;
    int bits = 0;
    for (; *in && *in != '='; in++) {
        const char *p = strchr(abc, *in);
        if (!p)
            continue;
        acc = (acc << 6) | (unsigned)(p - abc);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out[n++] = (unsigned char)(acc >> bits);
        }
    }
    return n;
}

int main(void)
{
    isosurf_volume_data d;
    isosurf_error err = {0};
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_SPHERE, 20, 0, &d, NULL, &err), &err);
    const char *path = test_path("sphere.html");
    isosurf_html_level_mark marks[2] = {{"otsu", 0.1}, {"<b>", -0.2}};
    isosurf_html_volume_options o = {.title = "sphere", .marks = marks, .mark_count = 2};
    isosurf_status st = isosurf_write_html_volume_view(path, &d, &o, &err);
    if (isosurf__view_wasm_size == 0) {
        CHECK(st == ISOSURF_ERR_UNSUPPORTED && strstr(err.message, "emscripten"));
        CHECK(!test_file_exists(path));
        isosurf_volume_data_free(&d);
        return test_finish("test_volume_view");
    }
    CHECK_OK(st, &err);
    size_t n = 0;
    char *page = (char *)test_read_file(path, &n);
    CHECK(page && strstr(page, "IsosurfWasm") && strstr(page, "window.isosurfViewer"));
    char *info = between(page, "id=\"isosurf-volume-info\">");
    CHECK(info && strstr(info, "\"dims\": [20, 20, 20]") && strstr(info, "\"dtype_name\": \"f32\""));
    CHECK(info && strstr(info, "\"method\": \"mc33\"") && strstr(info, "\"level\": 0.10000000000000001"));
    CHECK(info && strstr(info, "\\u003cb\\u003e")); /* a mark's name cannot end the script */
    char *b64 = between(page, "id=\"isosurf-volume\">");
    unsigned char *z = malloc(strlen(b64));
    size_t zn = unbase64(b64, z);
    uLongf raw = 20 * 20 * 20 * 4 + 16;
    unsigned char *samples = malloc(raw);
    CHECK(uncompress(samples, &raw, z, (uLong)zn) == Z_OK && raw == 20 * 20 * 20 * 4);
    CHECK(memcmp(samples, d.view.data, 20 * 20 * 20 * 4) == 0);
    free(info), free(b64), free(z), free(page);

    /* a strided view (every second sample) is packed contiguously */
    isosurf_volume_data s = d;
    s.view.dims[0] = s.view.dims[1] = s.view.dims[2] = 10;
    s.view.strides[0] = 2 * 4, s.view.strides[1] = 2 * 4 * 20, s.view.strides[2] = 2 * 4 * 400;
    CHECK_OK(isosurf_write_html_volume_view(path, &s, NULL, &err), &err);
    page = (char *)test_read_file(path, &n);
    b64 = between(page, "id=\"isosurf-volume\">");
    z = malloc(strlen(b64));
    zn = unbase64(b64, z);
    raw = 4000 + 16;
    CHECK(uncompress(samples, &raw, z, (uLong)zn) == Z_OK && raw == 4000);
    const float *f = d.view.data, *g = (const float *)samples;
    int same = 1;
    for (size_t k = 0; k < 10; k++)
        for (size_t j = 0; j < 10; j++)
            for (size_t i = 0; i < 10; i++)
                same &= memcmp(&g[(k * 10 + j) * 10 + i], &f[(2 * k * 20 + 2 * j) * 20 + 2 * i], 4) == 0;
    CHECK(same);
    free(b64), free(z), free(page), free(samples);

    /* refusals: nothing written */
    const char *refused = test_path("refused.html");
    o = (isosurf_html_volume_options){.max_samples = 7999};
    CHECK(isosurf_write_html_volume_view(refused, &d, &o, &err) == ISOSURF_ERR_TOO_LARGE);
    CHECK(strstr(err.message, "8000 samples (20 x 20 x 20), more than the page's cap of 7999"));
    o = (isosurf_html_volume_options){.max_samples = ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES + 1};
    CHECK(isosurf_write_html_volume_view(refused, &d, &o, &err) == ISOSURF_ERR_TOO_LARGE);
    o = (isosurf_html_volume_options){.method = ISOSURF_METHOD_MT};
    CHECK(isosurf_write_html_volume_view(refused, &d, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "mc33, mc or sn, not mt"));
    o = (isosurf_html_volume_options){.have_level = 1, .level = NAN};
    CHECK(isosurf_write_html_volume_view(refused, &d, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(!test_file_exists(refused));
    isosurf_volume_data_free(&d);
    return test_finish("test_volume_view");
}
