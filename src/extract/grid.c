/* grid.c - the set-up of the grid context (grid.h) that every grid method
 * runs on, and the cell normal that the methods with vertices inside cells
 * share (mc33's interior vertices, surface nets). */
#include "mc.h"

#include <math.h>

/* The threshold of type `dtype` as a double (every type converts exactly). */
static double threshold_value(const mc_threshold *t, isosurf_dtype dtype)
{
    switch (dtype) {
    case ISOSURF_U8: return t->u8;
    case ISOSURF_I8: return t->i8;
    case ISOSURF_U16: return t->u16;
    case ISOSURF_I16: return t->i16;
    case ISOSURF_U32: return t->u32;
    case ISOSURF_I32: return t->i32;
    case ISOSURF_F32: return t->f32;
    default: return t->f64;
    }
}

static size_t magnitude(ptrdiff_t s)
{
    return s < 0 ? (size_t)0 - (size_t)s : (size_t)s;
}

/*
 * isosurf__grid_setup (grid.h): the grid, the level in raw units, the side convention
 * and the per-type kernel. Physical value = scale * raw + offset; inside is
 * physical >= level, or physical < level when inverted; in raw units a
 * negative scale turns the comparison around. Returns nonzero when every
 * sample lies on one side (the mesh is empty). The view is valid and has at
 * least 2 samples along every axis.
 */
int isosurf__grid_setup(mc_ctx *c, const isosurf_volume *v, double level, const isosurf_extract_options *o)
{
    size_t nx = v->dims[0], ny = v->dims[1], nz = v->dims[2];
    size_t size = isosurf_dtype_size(v->dtype);
    int contiguous = !v->strides[0] && !v->strides[1] && !v->strides[2];
    c->base = v->data;
    c->dtype = v->dtype;
    c->avx2 = isosurf__mc_cpu_has_avx2();
    c->stride[0] = contiguous ? (ptrdiff_t)size : v->strides[0];
    c->stride[1] = contiguous ? (ptrdiff_t)(size * nx) : v->strides[1];
    c->stride[2] = contiguous ? (ptrdiff_t)(size * nx * ny) : v->strides[2];
    /* A dense block, its axes flipped or not (as readers leave a file's
     * orientation): its bytes end past the highest sample. */
    c->end = NULL;
    if (magnitude(c->stride[0]) == size && magnitude(c->stride[1]) == size * nx &&
        magnitude(c->stride[2]) == size * nx * ny) {
        const char *top = c->base;
        const size_t n[3] = {nx, ny, nz};
        for (int a = 0; a < 3; a++)
            if (c->stride[a] > 0)
                top += (ptrdiff_t)(n[a] - 1) * c->stride[a];
        c->end = top + size;
    }
    c->nx = nx;
    c->ny = ny;
    c->nz = nz;
    for (int a = 0; a < 3; a++) {
        c->spacing[a] = v->spacing[a] == 0 ? 1.0 : v->spacing[a];
        c->inv_spacing[a] = 1.0 / c->spacing[a];
        c->origin[a] = v->origin[a];
    }
    double scale = v->value_scale == 0 ? 1.0 : v->value_scale;
    int invert = (o->flags & ISOSURF_EXTRACT_INVERT) != 0;
    int low = (scale < 0) != invert; /* inside is raw below the level */
    c->level = (level - v->value_offset) / scale;
    c->normal_sign = low ? 1.0 : -1.0;
    c->with_normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
    c->ties_inside = !invert;
    c->kernel = o->interp == ISOSURF_INTERP_CUBIC ? &isosurf__mc_cubic_kernels[v->dtype]
                                                  : &isosurf__mc_kernels[v->dtype];
    c->index = o->index;
    c->band_class = c->slab_class = NULL; /* mc and mc33 fill them */
    if (!isfinite(c->level) || isosurf__mc_set_threshold(c, v->dtype, c->level, low, invert))
        return 1;
    c->thr_value = threshold_value(&c->thr, v->dtype);
    return 0;
}

void isosurf__grid_cell_normal(const mc_ctx *c, size_t i, size_t j, size_t k, const double p[3],
                      float out[3])
{
    double n[3] = {0, 0, 0}, len2 = 0;
    for (int q = 0; q < 8; q++) {
        double g[3], w = 1;
        for (int a = 0; a < 3; a++)
            w *= ((q >> a) & 1) ? p[a] : 1 - p[a];
        c->kernel->gradient(c, i + (q & 1), j + ((q >> 1) & 1), k + (q >> 2), g);
        for (int a = 0; a < 3; a++)
            n[a] += w * c->normal_sign * g[a];
    }
    for (int a = 0; a < 3; a++)
        len2 += n[a] * n[a];
    if (len2 > 0 && isfinite(len2)) {
        double inv = 1.0 / sqrt(len2);
        for (int a = 0; a < 3; a++)
            out[a] = (float)(n[a] * inv);
    } else { /* no usable gradient: any unit vector */
        out[0] = out[1] = 0.0f;
        out[2] = 1.0f;
    }
}
