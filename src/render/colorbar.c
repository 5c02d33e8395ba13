/*
 * colorbar.c - ISOSURF_COLOR_ATTRIBUTE for isosurf_render (render.c): a
 * vertex attribute's values (a vector's length), the colour map they go
 * through, and the colour bar drawn beside the mesh with its range written
 * in a 3x5 pixel font (digits, '-', '+', '.', 'e': what %.3g prints).
 *
 * The map is viridis (van der Walt and Smith, matplotlib 2015), dark blue
 * at the low end to yellow at the high end, perceptually uniform and
 * readable in grey; linear between nine of its samples. NaN is grey.
 */
#include "colorbar.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const double viridis[9][3] = {
    {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
    {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
    {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318}};
static const double viridis_top[3] = {0.993, 0.906, 0.144};

void isosurf__colormap(double t, double rgb[3])
{
    if (t != t) {
        rgb[0] = rgb[1] = rgb[2] = 0.6;
        return;
    }
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double x = t * 9; /* nine segments: the samples, then the top */
    int i = (int)x;
    if (i > 8)
        i = 8;
    double f = x - i;
    const double *a = viridis[i], *b = i < 8 ? viridis[i + 1] : viridis_top;
    for (int q = 0; q < 3; q++)
        rgb[q] = a[q] + f * (b[q] - a[q]);
}

isosurf_status isosurf__attribute_scalars(const isosurf_mesh *m, const char *name,
                                         const isosurf_allocator *a, float **out, double *lo,
                                         double *hi, isosurf_error *err)
{
    *out = NULL;
    const isosurf_vertex_attribute *at = NULL;
    for (size_t i = 0; name && i < m->attribute_count && !at; i++)
        if (strcmp(m->attributes[i].name, name) == 0)
            at = &m->attributes[i];
    if (!at) {
        char names[256] = "";
        for (size_t i = 0; i < m->attribute_count; i++) {
            size_t n = strlen(names);
            snprintf(names + n, sizeof names - n, "%s'%s'", n ? ", " : "",
                     m->attributes[i].name);
        }
        return isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT,
                             "render: colour by attribute '%s': the mesh has %s",
                             name ? name : "(none)", m->attribute_count ? names : "no attributes");
    }
    float *v = isosurf__alloc(a, (m->vertex_count ? m->vertex_count : 1) * sizeof *v);
    ISOSURF_RETURN_IF(!v, err, ISOSURF_ERR_NO_MEMORY, "render: out of memory");
    double l = INFINITY, h = -INFINITY;
    for (size_t i = 0; i < m->vertex_count; i++) {
        const float *x = at->values + (size_t)at->components * i;
        double s = x[0];
        if (at->components > 1) {
            s = 0;
            for (unsigned k = 0; k < at->components; k++)
                s += (double)x[k] * x[k];
            s = sqrt(s);
        }
        v[i] = (float)s;
        if (isfinite(s)) {
            l = s < l ? s : l;
            h = s > h ? s : h;
        }
    }
    if (!(l <= h))
        l = h = 0;
    *out = v;
    *lo = l;
    *hi = h;
    return ISOSURF_OK;
}

/* 3x5 glyphs, a row a nibble (bit 2 the left column). */
static const char glyph_chars[] = "0123456789-+.e";
static const uint8_t glyphs[14][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
    {0, 0, 7, 0, 0}, {0, 2, 7, 2, 0}, {0, 0, 0, 0, 2}, {0, 7, 5, 6, 7}};

static void fill(isosurf_image *img, int x0, int y0, int x1, int y1, const uint8_t rgb[3])
{
    for (int y = y0 < 0 ? 0 : y0; y < y1 && y < img->height; y++)
        for (int x = x0 < 0 ? 0 : x0; x < x1 && x < img->width; x++)
            memcpy(img->rgb + 3 * ((size_t)y * (size_t)img->width + (size_t)x), rgb, 3);
}

/* Text at (x, y), top left, `s` pixels a font pixel. */
static void text(isosurf_image *img, int x, int y, int s, const char *str)
{
    static const uint8_t black[3] = {0, 0, 0};
    for (; *str; str++, x += 4 * s) {
        const char *g = strchr(glyph_chars, *str);
        if (!g || !*str)
            continue;
        const uint8_t *rows = glyphs[g - glyph_chars];
        for (int r = 0; r < 5; r++)
            for (int c = 0; c < 3; c++)
                if (rows[r] >> (2 - c) & 1)
                    fill(img, x + c * s, y + r * s, x + (c + 1) * s, y + (r + 1) * s, black);
    }
}

int isosurf__colorbar_width(int width)
{
    return width >= 400 ? 112 : width >= 64 ? width / 4 : 0;
}

void isosurf__colorbar_draw(isosurf_image *img, int x0, double lo, double hi)
{
    int w = img->width - x0, h = img->height;
    if (w <= 0)
        return;
    int s = w >= 100 ? 2 : 1; /* font pixel */
    int bar = w / 7 > 6 ? w / 7 : 6, bx = x0 + w / 10;
    int top = h / 10 + 3 * s, bottom = h - h / 10 - 3 * s;
    if (bottom - top < 4)
        return;
    static const uint8_t black[3] = {0, 0, 0};
    fill(img, bx - 1, top - 1, bx + bar + 1, bottom + 1, black);
    for (int y = top; y < bottom; y++) {
        double rgb[3];
        isosurf__colormap((double)(bottom - 1 - y) / (double)(bottom - 1 - top > 0 ? bottom - 1 - top : 1), rgb);
        uint8_t c[3];
        for (int q = 0; q < 3; q++)
            c[q] = (uint8_t)(255.0 * rgb[q] + 0.5);
        fill(img, bx, y, bx + bar, y + 1, c);
    }
    char buf[32];
    int tx = bx + bar + 3 * s;
    snprintf(buf, sizeof buf, "%.3g", hi);
    text(img, tx, top - 2 * s, s, buf);
    snprintf(buf, sizeof buf, "%.3g", lo);
    text(img, tx, bottom - 3 * s, s, buf);
}
