/*
 * render.c - isosurf_render: a small z-buffer rasterizer for previews.
 *
 * Orthographic camera looking along `dir` with `up` (the view's), framed so
 * the projected bounding box fills the image less a 5% margin. Triangles are
 * rasterized at twice the resolution with edge functions and the top-left
 * fill rule (a pixel centre on a shared edge belongs to exactly one of the
 * two triangles), depth-tested (nearer wins; an equal depth keeps the
 * earlier triangle, so the result does not depend on anything but the mesh
 * order). Only the visible samples are then shaded: colours computed at
 * the vertices (Lambert with a headlight, two-sided, plus ambient) and
 * interpolated across the triangle (Gouraud), averaged 2x2 into the output.
 */
#include "colorbar.h"
#include "common.h"
#include "index_check.h"
#include "vec3.h"

#include <math.h>
#include <string.h>

#define SUPERSAMPLE 2
#define AMBIENT 0.25
#define MARGIN 0.05

typedef struct camera {
    double dir[3], right[3], up[3];
} camera;

/* `dir` points from the eye into the scene. */
static camera camera_for(isosurf_view view)
{
    static const double dirs[4][3] = {{-1, 1, -1}, {0, 1, 0}, {-1, 0, 0}, {0, 0, -1}};
    static const double ups[4][3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}};
    camera c;
    memcpy(c.dir, dirs[view], sizeof c.dir);
    vec3_normalise(c.dir);
    double up[3];
    memcpy(up, ups[view], sizeof up);
    vec3_cross(c.dir, up, c.right);
    vec3_normalise(c.right);
    vec3_cross(c.right, c.dir, c.up);
    vec3_normalise(c.up);
    return c;
}

typedef struct raster {
    int w, h;       /* supersampled size */
    float *depth;   /* w * h */
    uint32_t *tri;  /* w * h: the visible triangle, or NO_TRIANGLE */
    double *xyz;    /* 3 per mesh vertex (vertex_cache) */
    float *vrgb;    /* 3 per mesh vertex */
} raster;

#define NO_TRIANGLE UINT32_MAX

/* The pixel a world point lands on (supersampled units) and its depth. */
typedef struct projection {
    camera cam;
    double centre_world[3];
    double scale;     /* supersampled pixels per world unit */
    double cx, cy;    /* supersampled pixel of the centre */
    const int32_t *labels; /* ISOSURF_COLOR_LABEL: the triangles' label pairs */
    const float *values;   /* ISOSURF_COLOR_ATTRIBUTE: one a vertex */
    double vlo, vspan;     /* their range: t = (value - vlo) / vspan */
} projection;

static void project(const projection *p, const float *v, double out[3])
{
    double d[3] = {v[0] - p->centre_world[0], v[1] - p->centre_world[1],
                   v[2] - p->centre_world[2]};
    out[0] = p->cx + p->scale * vec3_dot(d, p->cam.right);
    out[1] = p->cy - p->scale * vec3_dot(d, p->cam.up);
    out[2] = vec3_dot(d, p->cam.dir);
}

static projection frame(const isosurf_mesh *m, camera cam, int w, int h)
{
    projection p = {cam, {0, 0, 0}, 1.0, w / 2.0, h / 2.0, NULL, NULL, 0, 0};
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t v = 0; v < m->vertex_count; v++)
        for (int a = 0; a < 3; a++) {
            double x = m->positions[3 * v + a];
            lo[a] = x < lo[a] ? x : lo[a];
            hi[a] = x > hi[a] ? x : hi[a];
        }
    if (m->vertex_count == 0)
        return p;
    for (int a = 0; a < 3; a++)
        p.centre_world[a] = 0.5 * (lo[a] + hi[a]);
    double ex = 0, ey = 0; /* half extents of the projected box */
    for (int corner = 0; corner < 8; corner++) {
        double d[3];
        for (int a = 0; a < 3; a++)
            d[a] = ((corner >> a) & 1 ? hi[a] : lo[a]) - p.centre_world[a];
        ex = fmax(ex, fabs(vec3_dot(d, cam.right)));
        ey = fmax(ey, fabs(vec3_dot(d, cam.up)));
    }
    double sx = ex > 0 ? (1 - 2 * MARGIN) * w / (2 * ex) : INFINITY;
    double sy = ey > 0 ? (1 - 2 * MARGIN) * h / (2 * ey) : INFINITY;
    p.scale = fmin(sx, sy);
    if (!isfinite(p.scale))
        p.scale = 1.0;
    return p;
}

/* Edge function: twice the signed area of (a, b, p); > 0 left of a->b in
 * pixel coordinates (y down), which is clockwise on screen. */
static double edge(const double a[3], const double b[3], double px, double py)
{
    return (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
}

/* Top-left rule for edges of a positively oriented triangle. */
static int top_left(const double a[3], const double b[3])
{
    double dx = b[0] - a[0], dy = b[1] - a[1];
    return (dy == 0 && dx < 0) || dy > 0;
}

static void base_colour(const projection *p, isosurf_color mode, const double n[3],
                        double value, double rgb[3])
{
    if (mode == ISOSURF_COLOR_ATTRIBUTE) {
        isosurf__colormap(p->vspan > 0 ? (value - p->vlo) / p->vspan : 0.5, rgb);
        return;
    }
    if (mode == ISOSURF_COLOR_NORMAL) {
        for (int a = 0; a < 3; a++)
            rgb[a] = 0.5 + 0.5 * n[a];
        return;
    }
    rgb[0] = 0.80;
    rgb[1] = 0.82;
    rgb[2] = 0.90;
}

void isosurf_label_color(int32_t label, uint8_t rgb[3])
{
    double h = 0.1 + 0.6180339887498949 * (double)label;
    h = 6.0 * (h - floor(h));
    const double s = 0.6, v = 0.95;
    int sector = (int)h % 6;
    double f = h - floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double c[3];
    switch (sector) {
    case 0: c[0] = v, c[1] = t, c[2] = p; break;
    case 1: c[0] = q, c[1] = v, c[2] = p; break;
    case 2: c[0] = p, c[1] = v, c[2] = t; break;
    case 3: c[0] = p, c[1] = q, c[2] = v; break;
    case 4: c[0] = t, c[1] = p, c[2] = v; break;
    default: c[0] = v, c[1] = p, c[2] = q; break;
    }
    for (int a = 0; a < 3; a++)
        rgb[a] = (uint8_t)(255.0 * c[a] + 0.5);
}

/* The shaded colour of a vertex (Gouraud: colours are interpolated). */
static void vertex_colour(const projection *p, isosurf_color mode, const double n[3],
                          double value, float out[3])
{
    double lambert = fabs(vec3_dot(n, p->cam.dir));
    double shade = AMBIENT + (1 - AMBIENT) * lambert, rgb[3];
    base_colour(p, mode, n, value, rgb);
    for (int q = 0; q < 3; q++)
        out[q] = (float)(255.0 * shade * rgb[q]);
}

/* Per vertex, once per view: its pixel (supersampled) and depth, and its
 * shaded colour; with no vertex normals the colours come per triangle. */
typedef struct vertex_cache {
    double *xyz;  /* 3 per vertex */
    float *rgb;   /* 3 per vertex; NULL without normals */
} vertex_cache;

static void cache_vertices(const projection *p, const isosurf_mesh *m, isosurf_color mode,
                           vertex_cache *vc)
{
    for (size_t v = 0; v < m->vertex_count; v++) {
        project(p, m->positions + 3 * v, vc->xyz + 3 * v);
        if (vc->rgb) {
            const float *f = m->normals + 3 * v;
            double n[3] = {f[0], f[1], f[2]};
            vertex_colour(p, mode, n, p->values ? p->values[v] : 0, vc->rgb + 3 * v);
        }
    }
}

/* Rasterizes triangle t into depth and triangle ids (shading comes later,
 * once per visible sample: shade_sample). */
static void draw_triangle(raster *r, const isosurf_mesh *m, const vertex_cache *vc, size_t t)
{
    const uint32_t *idx = m->indices + 3 * t;
    const double *a = vc->xyz + 3 * idx[0], *b = vc->xyz + 3 * idx[1], *c = vc->xyz + 3 * idx[2];
    double area = edge(a, b, c[0], c[1]);
    if (!(fabs(area) > 0))
        return;
    if (area < 0) { /* make it positive: swap two corners */
        const double *tmp = b;
        b = c;
        c = tmp;
        area = -area;
    }
    double fx0 = fmin(a[0], fmin(b[0], c[0])), fx1 = fmax(a[0], fmax(b[0], c[0]));
    double fy0 = fmin(a[1], fmin(b[1], c[1])), fy1 = fmax(a[1], fmax(b[1], c[1]));
    if (fx1 < 0 || fy1 < 0 || fx0 > r->w || fy0 > r->h)
        return;
    int x0 = fx0 < 0 ? 0 : (int)fx0, y0 = fy0 < 0 ? 0 : (int)fy0;
    int x1 = fx1 >= r->w - 1 ? r->w - 1 : (int)fx1, y1 = fy1 >= r->h - 1 ? r->h - 1 : (int)fy1;
    /* Edge functions stepped along rows: w_i(x + 1) = w_i(x) + dx_i; depth
     * likewise. Edges the top-left rule gives this triangle test >= 0, the
     * others > 0 (the bias is the smallest positive double). */
    double b0 = top_left(b, c) ? 0 : 4.9e-324, b1 = top_left(c, a) ? 0 : 4.9e-324,
           b2 = top_left(a, b) ? 0 : 4.9e-324;
    double dx0 = -(c[1] - b[1]), dx1 = -(a[1] - c[1]), dx2 = -(b[1] - a[1]);
    double inv = 1.0 / area;
    double dz = (dx0 * a[2] + dx1 * b[2] + dx2 * c[2]) * inv;
    uint32_t id = (uint32_t)t;
    for (int y = y0; y <= y1; y++) {
        double py = y + 0.5, px = x0 + 0.5;
        double w0 = edge(b, c, px, py), w1 = edge(c, a, px, py), w2 = edge(a, b, px, py);
        double z = (w0 * a[2] + w1 * b[2] + w2 * c[2]) * inv;
        size_t at = (size_t)y * (size_t)r->w + (size_t)x0;
        for (int x = x0; x <= x1; x++, at++, w0 += dx0, w1 += dx1, w2 += dx2, z += dz) {
            if (w0 < b0 || w1 < b1 || w2 < b2)
                continue;
            float zf = (float)z;
            if (zf < r->depth[at]) {
                r->depth[at] = zf;
                r->tri[at] = id;
            }
        }
    }
}

/* The colour of a sample of triangle t at supersampled pixel (px, py). */
static void shade_sample(const projection *p, const isosurf_mesh *m, const vertex_cache *vc,
                         isosurf_color mode, uint32_t t, double px, double py, double rgb[3])
{
    const uint32_t *idx = m->indices + 3 * t;
    if (mode == ISOSURF_COLOR_LABEL) { /* flat: the label's colour, face normal shading */
        const float *p0 = m->positions + 3 * idx[0], *p1 = m->positions + 3 * idx[1],
                    *p2 = m->positions + 3 * idx[2];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]}, n[3];
        vec3_cross(e1, e2, n);
        vec3_normalise(n);
        double shade = AMBIENT + (1 - AMBIENT) * fabs(vec3_dot(n, p->cam.dir));
        uint8_t c[3];
        isosurf_label_color(p->labels[2 * (size_t)t + 1], c);
        for (int q = 0; q < 3; q++)
            rgb[q] = shade * c[q];
        return;
    }
    if (!vc->rgb) { /* the face normal */
        const float *p0 = m->positions + 3 * idx[0], *p1 = m->positions + 3 * idx[1],
                    *p2 = m->positions + 3 * idx[2];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]}, n[3];
        float col[3];
        vec3_cross(e1, e2, n);
        vec3_normalise(n);
        double value = p->values ? ((double)p->values[idx[0]] + p->values[idx[1]] +
                                    p->values[idx[2]]) / 3
                                 : 0;
        vertex_colour(p, mode, n, value, col);
        for (int q = 0; q < 3; q++)
            rgb[q] = col[q];
        return;
    }
    const double *a = vc->xyz + 3 * idx[0], *b = vc->xyz + 3 * idx[1], *c = vc->xyz + 3 * idx[2];
    double inv = 1.0 / edge(a, b, c[0], c[1]);
    double l0 = edge(b, c, px, py) * inv, l1 = edge(c, a, px, py) * inv;
    double l2 = 1.0 - l0 - l1;
    const float *c0 = vc->rgb + 3 * idx[0], *c1 = vc->rgb + 3 * idx[1], *c2 = vc->rgb + 3 * idx[2];
    for (int q = 0; q < 3; q++)
        rgb[q] = l0 * c0[q] + l1 * c1[q] + l2 * c2[q];
}

/* Renders one view into the w x h block of `out` at (ox, oy). */
static void render_view(const isosurf_mesh *m, const projection *colours, isosurf_view view,
                        isosurf_color mode, raster *r, isosurf_image *out, int ox, int oy, int w,
                        int h)
{
    r->w = SUPERSAMPLE * w;
    r->h = SUPERSAMPLE * h;
    size_t n = (size_t)r->w * (size_t)r->h;
    for (size_t i = 0; i < n; i++) {
        r->depth[i] = INFINITY;
        r->tri[i] = NO_TRIANGLE;
    }
    projection p = frame(m, camera_for(view), r->w, r->h);
    p.labels = colours->labels;
    p.values = colours->values;
    p.vlo = colours->vlo;
    p.vspan = colours->vspan;
    vertex_cache vc = {r->xyz, m->normals ? r->vrgb : NULL};
    cache_vertices(&p, m, mode, &vc);
    for (size_t t = 0; t < m->triangle_count; t++)
        draw_triangle(r, m, &vc, t);
    /* Shade the visible samples and average each 2x2 block. */
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double sum[3] = {0, 0, 0};
            for (int dy = 0; dy < SUPERSAMPLE; dy++)
                for (int dx = 0; dx < SUPERSAMPLE; dx++) {
                    int sx = SUPERSAMPLE * x + dx, sy = SUPERSAMPLE * y + dy;
                    uint32_t t = r->tri[(size_t)sy * (size_t)r->w + (size_t)sx];
                    double rgb[3] = {255, 255, 255};
                    if (t != NO_TRIANGLE)
                        shade_sample(&p, m, &vc, mode, t, sx + 0.5, sy + 0.5, rgb);
                    for (int q = 0; q < 3; q++)
                        sum[q] += rgb[q];
                }
            uint8_t *o = out->rgb + 3 * ((size_t)(oy + y) * (size_t)out->width + (size_t)(ox + x));
            for (int q = 0; q < 3; q++) {
                double v = sum[q] / (SUPERSAMPLE * SUPERSAMPLE);
                o[q] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v + 0.5);
            }
        }
    out->scale = p.scale / SUPERSAMPLE;
    out->center[0] = ox + p.cx / SUPERSAMPLE;
    out->center[1] = oy + p.cy / SUPERSAMPLE;
}

isosurf_status isosurf_render(const isosurf_mesh *mesh, const isosurf_render_options *options,
                              isosurf_image *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_REQUIRE(mesh != NULL, err);
    ISOSURF_REQUIRE(mesh->positions != NULL || mesh->vertex_count == 0, err);
    ISOSURF_REQUIRE(mesh->indices != NULL || mesh->triangle_count == 0, err);
    isosurf_render_options o = {0};
    if (options)
        o = *options;
    int w = o.width ? o.width : 1024, h = o.height ? o.height : 768;
    ISOSURF_RETURN_IF(w < 16 || h < 16 || w > 16384 || h > 16384, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "render: size %d x %d must be within 16..16384 each way", w, h);
    ISOSURF_RETURN_IF(o.view < ISOSURF_VIEW_ISO || o.view > ISOSURF_VIEW_ALL, err,
                      ISOSURF_ERR_INVALID_ARGUMENT, "render: unknown view %d", (int)o.view);
    ISOSURF_RETURN_IF(o.color != ISOSURF_COLOR_PLAIN && o.color != ISOSURF_COLOR_NORMAL &&
                          o.color != ISOSURF_COLOR_LABEL && o.color != ISOSURF_COLOR_ATTRIBUTE,
                      err, ISOSURF_ERR_INVALID_ARGUMENT, "render: unknown colour mode %d",
                      (int)o.color);
    ISOSURF_RETURN_IF(o.color == ISOSURF_COLOR_LABEL && !o.triangle_labels &&
                          mesh->triangle_count > 0,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "render: colour by label needs the triangles' labels (a label mesh: "
                      "extract --labels, or a PLY with label_front and label_back)");
    isosurf_status valid =
        isosurf__check_indices(mesh, ISOSURF_ERR_INVALID_ARGUMENT, "render", err);
    if (valid != ISOSURF_OK)
        return valid;
    isosurf_allocator a = isosurf__allocator_resolve(o.allocator);
    projection colours = {0};
    colours.labels = o.triangle_labels;
    double lo = 0, hi = 0;
    float *values = NULL;
    int bar = 0; /* the colour bar's columns at the right */
    if (o.color == ISOSURF_COLOR_ATTRIBUTE) {
        isosurf_status st =
            isosurf__attribute_scalars(mesh, o.color_attribute, &a, &values, &lo, &hi, err);
        if (st != ISOSURF_OK)
            return st;
        colours.values = values;
        colours.vlo = lo;
        colours.vspan = hi - lo;
        bar = isosurf__colorbar_width(w);
    }
    int sheet = o.view == ISOSURF_VIEW_ALL;
    int vw = sheet ? (w - bar) / 2 : w - bar, vh = sheet ? h / 2 : h;
    size_t samples = (size_t)(SUPERSAMPLE * vw) * (size_t)(SUPERSAMPLE * vh);
    size_t nv = mesh->vertex_count ? mesh->vertex_count : 1;
    raster r = {0, 0, isosurf__alloc(&a, samples * sizeof(float)),
                isosurf__alloc(&a, samples * sizeof(uint32_t)),
                isosurf__calloc(&a, 3 * nv, sizeof(double)), isosurf__calloc(&a, 3 * nv, sizeof(float))};
    out->rgb = isosurf__alloc(&a, 3 * (size_t)w * (size_t)h);
    if (!r.depth || !r.tri || !r.xyz || !r.vrgb || !out->rgb) {
        isosurf__free(&a, r.depth);
        isosurf__free(&a, r.tri);
        isosurf__free(&a, r.xyz);
        isosurf__free(&a, r.vrgb);
        isosurf__free(&a, out->rgb);
        isosurf__free(&a, values);
        memset(out, 0, sizeof *out);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "render: cannot allocate %d x %d", w, h);
    }
    memset(out->rgb, 255, 3 * (size_t)w * (size_t)h);
    out->width = w;
    out->height = h;
    out->allocator = a;
    if (sheet) {
        static const isosurf_view views[4] = {ISOSURF_VIEW_ISO, ISOSURF_VIEW_FRONT,
                                              ISOSURF_VIEW_SIDE, ISOSURF_VIEW_TOP};
        for (int v = 0; v < 4; v++)
            render_view(mesh, &colours, views[v], o.color, &r, out, (v % 2) * vw,
                        (v / 2) * vh, vw, vh);
    } else {
        render_view(mesh, &colours, o.view, o.color, &r, out, 0, 0, vw, h);
    }
    if (o.color == ISOSURF_COLOR_ATTRIBUTE) {
        isosurf__colorbar_draw(out, w - bar, lo, hi);
        out->color_min = lo;
        out->color_max = hi;
    }
    isosurf__free(&a, values);
    isosurf__free(&a, r.depth);
    isosurf__free(&a, r.tri);
    isosurf__free(&a, r.xyz);
    isosurf__free(&a, r.vrgb);
    return ISOSURF_OK;
}

void isosurf_image_free(isosurf_image *image)
{
    if (!image)
        return;
    if (image->rgb)
        isosurf__free(&image->allocator, image->rgb);
    memset(image, 0, sizeof *image);
}
