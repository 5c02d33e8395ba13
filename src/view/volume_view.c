/*
 * volume_view.c - isosurf_write_html_volume_view: the page of a volume, on
 * which the browser re-extracts the isosurface as a level slider moves
 * (issue 30).
 *
 * The page is the template src/view/volume_view.html with its @NAME@ fields
 * filled (view_page.h): a JSON object about the volume (grid, sample type,
 * geometry, world box, value range, histogram, suggested levels, first
 * level and method), the samples as base64 of their zlib (RFC 1950)
 * compression, which the page inflates with the browser's
 * DecompressionStream('deflate'), the extraction core compiled to
 * WebAssembly with emcc (wasm/, embedded as one script with the module in
 * it: -sSINGLE_FILE), and the scripts viewer.js and volume_view.js. The
 * samples keep their type, so the page extracts from the very values the
 * CLI does and its meshes are the CLI's.
 */
#include "../io/common/out_buffer.h"
#include "base64.h"
#include "view_page.h"

#include <math.h>
#include <string.h>
#include <zlib.h>

/* view_assets.c (embed.cmake) and view_wasm.c (wasm/wasm.cmake: empty where
 * emcc was not found). */
extern const unsigned char isosurf__view_volume_template[];
extern const size_t isosurf__view_volume_template_size;
extern const unsigned char isosurf__view_script[];
extern const size_t isosurf__view_script_size;
extern const unsigned char isosurf__view_volume_script[];
extern const size_t isosurf__view_volume_script_size;
extern const unsigned char isosurf__view_wasm[];
extern const size_t isosurf__view_wasm_size;

static const char *const view_names[] = {"iso", "front", "side", "top"};

typedef struct volume_page {
    const isosurf_volume_data *volume;
    const isosurf_html_volume_options *options;
    const char *title;
    double min, max, level;  /* physical value range; the first level */
    double lo[3], hi[3];     /* the world box (LPS) of the samples */
    const unsigned char *zdata; /* the compressed samples */
    size_t zsize;
} volume_page;

/* A double for JSON: finite values round-trip; others (never written for
 * values the page needs) as null. */
static isosurf_status json_double(isosurf_atomic_file *f, double v, isosurf_error *err)
{
    return isfinite(v) ? isosurf__atomic_printf(f, err, "%.17g", v)
                       : isosurf__atomic_write(f, "null", 4, err);
}

static isosurf_status write_doubles(isosurf_atomic_file *f, const double *v, size_t n,
                                    isosurf_error *err)
{
    isosurf_status st = isosurf__atomic_write(f, "[", 1, err);
    for (size_t i = 0; !st && i < n; i++) {
        if (i)
            st = isosurf__atomic_write(f, ", ", 2, err);
        if (!st)
            st = json_double(f, v[i], err);
    }
    return st ? st : isosurf__atomic_write(f, "]", 1, err);
}

static isosurf_status write_volume_info(isosurf_atomic_file *f, const volume_page *p,
                                        isosurf_error *err)
{
    const isosurf_volume_data *d = p->volume;
    const isosurf_volume *v = &d->view;
    const isosurf_html_volume_options *o = p->options;
    /* iso_volume's geometry (wasm/isosurf_wasm.c) */
    double geometry[18] = {v->spacing[0], v->spacing[1], v->spacing[2], v->origin[0],
                           v->origin[1],  v->origin[2],  v->value_scale, v->value_offset,
                           (double)d->space};
    memcpy(geometry + 9, d->direction, sizeof d->direction);
    isosurf_method m = o->method ? o->method : ISOSURF_METHOD_MC33;
    isosurf_status st = isosurf__atomic_write(f, "{\"name\": ", 9, err);
    if (!st)
        st = isosurf__view_json_string(f, p->title, err);
    if (!st)
        st = isosurf__atomic_printf(f, err,
                                    ", \"dims\": [%zu, %zu, %zu], \"dtype\": %d, \"dtype_name\": "
                                    "\"%s\", \"method\": \"%s\", \"view\": \"%s\", "
                                    "\"compressed_bytes\": %zu, \"geometry\": ",
                                    v->dims[0], v->dims[1], v->dims[2], (int)v->dtype,
                                    isosurf_dtype_name(v->dtype), isosurf_method_name(m),
                                    view_names[o->view], p->zsize);
    if (!st)
        st = write_doubles(f, geometry, 18, err);
    double range[2] = {p->min, p->max};
    if (!st && !(st = isosurf__atomic_write(f, ", \"range\": ", 11, err)))
        st = write_doubles(f, range, 2, err);
    if (!st && !(st = isosurf__atomic_write(f, ", \"bounds\": [", 13, err)) &&
        !(st = write_doubles(f, p->lo, 3, err)) && !(st = isosurf__atomic_write(f, ", ", 2, err)) &&
        !(st = write_doubles(f, p->hi, 3, err)))
        st = isosurf__atomic_write(f, "]", 1, err);
    if (!st && !(st = isosurf__atomic_write(f, ", \"level\": ", 11, err)))
        st = json_double(f, p->level, err);
    if (!st && o->histogram) {
        double hr[2] = {o->histogram_min, o->histogram_max};
        st = isosurf__atomic_write(f, ", \"histogram\": {\"range\": ", 25, err);
        if (!st)
            st = write_doubles(f, hr, 2, err);
        if (!st)
            st = isosurf__atomic_write(f, ", \"counts\": [", 13, err);
        for (size_t b = 0; !st && b < o->histogram_bins; b++)
            st = isosurf__atomic_printf(f, err, "%s%llu", b ? ", " : "",
                                        (unsigned long long)o->histogram[b]);
        if (!st)
            st = isosurf__atomic_write(f, "]}", 2, err);
    }
    if (!st)
        st = isosurf__atomic_write(f, ", \"marks\": [", 12, err);
    for (size_t i = 0; !st && i < o->mark_count; i++) {
        st = isosurf__atomic_write(f, i ? ", {\"name\": " : "{\"name\": ", i ? 11 : 9, err);
        if (!st)
            st = isosurf__view_json_string(f, o->marks[i].name ? o->marks[i].name : "", err);
        if (!st)
            st = isosurf__atomic_write(f, ", \"level\": ", 11, err);
        if (!st)
            st = json_double(f, o->marks[i].level, err);
        if (!st)
            st = isosurf__atomic_write(f, "}", 1, err);
    }
    return st ? st : isosurf__atomic_write(f, "]}", 2, err);
}

static isosurf_status write_field(isosurf_atomic_file *f, const char *name, size_t len, void *user,
                                  int *known, isosurf_error *err)
{
    const volume_page *p = user;
#define IS(field) (len == sizeof field - 1 && memcmp(name, field, len) == 0)
    if (IS("TITLE"))
        return isosurf__view_html_text(f, p->title, err);
    if (IS("VERSION"))
        return isosurf__view_html_text(f, isosurf_version(), err);
    if (IS("VOLUME_INFO"))
        return write_volume_info(f, p, err);
    if (IS("VOLUME"))
        return isosurf__base64_write_bytes(f, p->zdata, p->zsize, err);
    if (IS("WASM_JS"))
        return isosurf__atomic_write(f, isosurf__view_wasm, isosurf__view_wasm_size, err);
    if (IS("VIEWER_JS"))
        return isosurf__atomic_write(f, isosurf__view_script, isosurf__view_script_size, err);
    if (IS("VOLUME_JS"))
        return isosurf__atomic_write(f, isosurf__view_volume_script,
                                     isosurf__view_volume_script_size, err);
#undef IS
    *known = 0;
    return ISOSURF_OK;
}

/* The samples contiguous, x fastest, little-endian, into `out` (`bytes`). */
static void pack_samples(const isosurf_volume *v, unsigned char *out)
{
    size_t size = isosurf_dtype_size(v->dtype);
    ptrdiff_t s[3] = {v->strides[0], v->strides[1], v->strides[2]};
    if (!s[0] && !s[1] && !s[2]) {
        s[0] = (ptrdiff_t)size;
        s[1] = s[0] * (ptrdiff_t)v->dims[0];
        s[2] = s[1] * (ptrdiff_t)v->dims[1];
    }
    int swap = !isosurf_host_little_endian();
    const char *base = v->data;
    for (size_t k = 0; k < v->dims[2]; k++)
        for (size_t j = 0; j < v->dims[1]; j++)
            for (size_t i = 0; i < v->dims[0]; i++, out += size) {
                const char *at = base + (ptrdiff_t)i * s[0] + (ptrdiff_t)j * s[1] +
                                 (ptrdiff_t)k * s[2];
                for (size_t b = 0; b < size; b++)
                    out[b] = (unsigned char)at[swap ? size - 1 - b : b];
            }
}

/* The world box (LPS, as the page's meshes) of the samples' grid. */
static void world_box(const isosurf_volume_data *d, double lo[3], double hi[3])
{
    double m[4][4];
    isosurf_volume_world_affine(d, ISOSURF_SPACE_LPS, m);
    for (int r = 0; r < 3; r++) {
        lo[r] = hi[r] = m[r][3];
        for (int c = 0; c < 3; c++) {
            double e = m[r][c] * (double)(d->view.dims[c] - 1);
            lo[r] += e < 0 ? e : 0;
            hi[r] += e > 0 ? e : 0;
        }
    }
}

isosurf_status isosurf_write_html_volume_view(const char *path, const isosurf_volume_data *volume,
                                              const isosurf_html_volume_options *options,
                                              isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL, err);
    ISOSURF_REQUIRE(volume != NULL, err);
    isosurf_html_volume_options o = {0};
    if (options)
        o = *options;
    ISOSURF_REQUIRE(o.histogram == NULL || o.histogram_bins > 0, err);
    ISOSURF_REQUIRE(o.marks != NULL || o.mark_count == 0, err);
    ISOSURF_RETURN_IF(isosurf__view_wasm_size == 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: this isosurf was built without emscripten (emcc), so it has no "
                      "WebAssembly extractor for the page of a volume; install emscripten and "
                      "rebuild",
                      path);
    const isosurf_volume *v = &volume->view;
    isosurf_status st = isosurf_volume_validate(v, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(o.view < ISOSURF_VIEW_ISO || o.view > ISOSURF_VIEW_TOP, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: the page starts from one view (iso, front, side or top), not view %d",
                      path, (int)o.view);
    ISOSURF_RETURN_IF(o.method != ISOSURF_METHOD_DEFAULT && o.method != ISOSURF_METHOD_MC &&
                          o.method != ISOSURF_METHOD_MC33 && o.method != ISOSURF_METHOD_SN,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: the page extracts with mc33, mc or sn, not %s", path,
                      isosurf_method_name(o.method) ? isosurf_method_name(o.method) : "?");
    size_t cap = o.max_samples ? o.max_samples : ISOSURF_HTML_VOLUME_MAX_SAMPLES;
    ISOSURF_RETURN_IF(cap > ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: a page holds at most %zu samples (the browser's WebAssembly memory "
                      "is 4 GiB), not %zu",
                      path, ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES, cap);
    size_t samples = v->dims[0] * v->dims[1] * v->dims[2]; /* validated: no overflow */
    ISOSURF_RETURN_IF(samples > cap, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: the volume has %zu samples (%zu x %zu x %zu), more than the page's "
                      "cap of %zu",
                      path, samples, v->dims[0], v->dims[1], v->dims[2], cap);
    for (size_t i = 0; i < o.mark_count; i++)
        ISOSURF_RETURN_IF(!isfinite(o.marks[i].level), err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: suggested level %zu is not finite", path, i);
    ISOSURF_RETURN_IF(o.have_level && !isfinite(o.level), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: the first level is not finite", path);
    isosurf_volume_stats stats;
    if ((st = isosurf_volume_stats_compute(v, &stats, err)) != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(stats.count == 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: the volume has no finite samples: no level to show", path);
    volume_page page = {.volume = volume, .options = &o, .title = o.title ? o.title : "volume",
                        .min = stats.min, .max = stats.max};
    page.level = o.have_level ? o.level
                 : o.mark_count ? o.marks[0].level
                                : 0.5 * (stats.min + stats.max);
    world_box(volume, page.lo, page.hi);

    isosurf_allocator a = isosurf__allocator_resolve(NULL);
    size_t bytes = samples * isosurf_dtype_size(v->dtype);
    uLongf zsize = compressBound((uLong)bytes);
    ISOSURF_RETURN_IF((size_t)(uLong)bytes != bytes, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu bytes of samples are too many for zlib here", path, bytes);
    unsigned char *raw = isosurf__alloc(&a, bytes ? bytes : 1);
    unsigned char *z = isosurf__alloc(&a, zsize);
    if (!raw || !z) {
        isosurf__free(&a, raw);
        isosurf__free(&a, z);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu bytes", path,
                            bytes + (size_t)zsize);
    }
    pack_samples(v, raw);
    int zst = compress2(z, &zsize, raw, (uLong)bytes, 6);
    isosurf__free(&a, raw);
    if (zst != Z_OK) {
        isosurf__free(&a, z);
        return isosurf__fail(err, zst == Z_MEM_ERROR ? ISOSURF_ERR_NO_MEMORY : ISOSURF_ERR_IO,
                            "%s: compressing the samples failed (zlib %d)", path, zst);
    }
    page.zdata = z;
    page.zsize = (size_t)zsize;
    st = isosurf__view_write_page(path, isosurf__view_volume_template,
                                  isosurf__view_volume_template_size, write_field, &page, err);
    isosurf__free(&a, z);
    return st;
}
