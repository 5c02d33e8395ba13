/* mc_kernels.c - instantiates mc_kernel.h for every sample type, and the
 * per-type threshold that turns `f >= level` into one native comparison. */
#include "bit_rows.h"
#include "cubic.h"
#include "mc.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define SAMPLE_T uint8_t
#define SAMPLE_IS_INTEGER 1
#define THR u8
#define KNAME(x) x##_u8
#include "mc_kernel.h"
#define SAMPLE_T int8_t
#define SAMPLE_IS_INTEGER 1
#define THR i8
#define KNAME(x) x##_i8
#include "mc_kernel.h"
#define SAMPLE_T uint16_t
#define SAMPLE_IS_INTEGER 1
#define THR u16
#define KNAME(x) x##_u16
#include "mc_kernel.h"
#define SAMPLE_T int16_t
#define SAMPLE_IS_INTEGER 1
#define THR i16
#define KNAME(x) x##_i16
#include "mc_kernel.h"
#define SAMPLE_T uint32_t
#define SAMPLE_IS_INTEGER 1
#define THR u32
#define KNAME(x) x##_u32
#include "mc_kernel.h"
#define SAMPLE_T int32_t
#define SAMPLE_IS_INTEGER 1
#define THR i32
#define KNAME(x) x##_i32
#include "mc_kernel.h"
#define SAMPLE_T float
#define SAMPLE_IS_INTEGER 0
#define THR f32
#define KNAME(x) x##_f32
#include "mc_kernel.h"
#define SAMPLE_T double
#define SAMPLE_IS_INTEGER 0
#define THR f64
#define KNAME(x) x##_f64
#include "mc_kernel.h"

const mc_kernel isosurf__mc_kernels[ISOSURF_DTYPE_COUNT] = {
    [ISOSURF_U8] = {mask_plane_u8, mask_bits_u8,
                    edge_vertices_u8, cell_values_u8, gradient_u8, vertex_dir_u8},
    [ISOSURF_I8] = {mask_plane_i8, mask_bits_i8,
                    edge_vertices_i8, cell_values_i8, gradient_i8, vertex_dir_i8},
    [ISOSURF_U16] = {mask_plane_u16, mask_bits_u16,
                    edge_vertices_u16, cell_values_u16, gradient_u16, vertex_dir_u16},
    [ISOSURF_I16] = {mask_plane_i16, mask_bits_i16,
                    edge_vertices_i16, cell_values_i16, gradient_i16, vertex_dir_i16},
    [ISOSURF_U32] = {mask_plane_u32, mask_bits_u32,
                    edge_vertices_u32, cell_values_u32, gradient_u32, vertex_dir_u32},
    [ISOSURF_I32] = {mask_plane_i32, mask_bits_i32,
                    edge_vertices_i32, cell_values_i32, gradient_i32, vertex_dir_i32},
    [ISOSURF_F32] = {mask_plane_f32, mask_bits_f32,
                    edge_vertices_f32, cell_values_f32, gradient_f32, vertex_dir_f32},
    [ISOSURF_F64] = {mask_plane_f64, mask_bits_f64,
                    edge_vertices_f64, cell_values_f64, gradient_f64, vertex_dir_f64},
};

/* The same with cubic edge placement (ISOSURF_INTERP_CUBIC, cubic_kernel.h):
 * the masks and cell values are the linear kernels'. */
const mc_kernel isosurf__mc_cubic_kernels[ISOSURF_DTYPE_COUNT] = {
    [ISOSURF_U8] = {mask_plane_u8, mask_bits_u8, cubic_edge_vertices_u8, cell_values_u8,
                    cubic_gradient_u8, cubic_vertex_dir_u8, cubic_edge_crossing_u8},
    [ISOSURF_I8] = {mask_plane_i8, mask_bits_i8, cubic_edge_vertices_i8, cell_values_i8,
                    cubic_gradient_i8, cubic_vertex_dir_i8, cubic_edge_crossing_i8},
    [ISOSURF_U16] = {mask_plane_u16, mask_bits_u16, cubic_edge_vertices_u16, cell_values_u16,
                    cubic_gradient_u16, cubic_vertex_dir_u16, cubic_edge_crossing_u16},
    [ISOSURF_I16] = {mask_plane_i16, mask_bits_i16, cubic_edge_vertices_i16, cell_values_i16,
                    cubic_gradient_i16, cubic_vertex_dir_i16, cubic_edge_crossing_i16},
    [ISOSURF_U32] = {mask_plane_u32, mask_bits_u32, cubic_edge_vertices_u32, cell_values_u32,
                    cubic_gradient_u32, cubic_vertex_dir_u32, cubic_edge_crossing_u32},
    [ISOSURF_I32] = {mask_plane_i32, mask_bits_i32, cubic_edge_vertices_i32, cell_values_i32,
                    cubic_gradient_i32, cubic_vertex_dir_i32, cubic_edge_crossing_i32},
    [ISOSURF_F32] = {mask_plane_f32, mask_bits_f32, cubic_edge_vertices_f32, cell_values_f32,
                    cubic_gradient_f32, cubic_vertex_dir_f32, cubic_edge_crossing_f32},
    [ISOSURF_F64] = {mask_plane_f64, mask_bits_f64, cubic_edge_vertices_f64, cell_values_f64,
                    cubic_gradient_f64, cubic_vertex_dir_f64, cubic_edge_crossing_f64},
};

/*
 * Integer samples: v >= L  <=>  v >= ceil(L);   v > L  <=>  v >= floor(L) + 1;
 *                  v <= L  <=>  v <= floor(L);  v < L  <=>  v <= ceil(L) - 1.
 * Returns 0 and the threshold in *t, or nonzero if every value in [lo, hi]
 * falls on one side.
 */
static int int_threshold(double level, int low, int strict, double lo, double hi, double *t)
{
    double v;
    if (!low)
        v = strict ? floor(level) + 1 : ceil(level);
    else
        v = strict ? ceil(level) - 1 : floor(level);
    if (!low && (v > hi || v <= lo))
        return 1;
    if (low && (v < lo || v >= hi))
        return 1;
    *t = v;
    return 0;
}

/* Float samples: the nearest representable threshold on the correct side,
 * so the native comparison equals the exact one against `level`. */
static float float_threshold(double level, int low, int strict)
{
    float f = (float)level;
    if (!low) {
        if (strict ? (double)f <= level : (double)f < level)
            f = nextafterf(f, INFINITY);
    } else {
        if (strict ? (double)f >= level : (double)f > level)
            f = nextafterf(f, -INFINITY);
    }
    return f;
}

static double double_threshold(double level, int low, int strict)
{
    if (!strict)
        return level;
    return nextafter(level, low ? -INFINITY : INFINITY);
}

int isosurf__mc_set_threshold(mc_ctx *ctx, isosurf_dtype dtype, double raw_level, int low, int strict)
{
    double t = 0;
    ctx->flip = low;
    switch (dtype) {
    case ISOSURF_U8:
        if (int_threshold(raw_level, low, strict, 0, UINT8_MAX, &t)) return 1;
        ctx->thr.u8 = (uint8_t)t;
        return 0;
    case ISOSURF_I8:
        if (int_threshold(raw_level, low, strict, INT8_MIN, INT8_MAX, &t)) return 1;
        ctx->thr.i8 = (int8_t)t;
        return 0;
    case ISOSURF_U16:
        if (int_threshold(raw_level, low, strict, 0, UINT16_MAX, &t)) return 1;
        ctx->thr.u16 = (uint16_t)t;
        return 0;
    case ISOSURF_I16:
        if (int_threshold(raw_level, low, strict, INT16_MIN, INT16_MAX, &t)) return 1;
        ctx->thr.i16 = (int16_t)t;
        return 0;
    case ISOSURF_U32:
        if (int_threshold(raw_level, low, strict, 0, UINT32_MAX, &t)) return 1;
        ctx->thr.u32 = (uint32_t)t;
        return 0;
    case ISOSURF_I32:
        if (int_threshold(raw_level, low, strict, INT32_MIN, INT32_MAX, &t)) return 1;
        ctx->thr.i32 = (int32_t)t;
        return 0;
    case ISOSURF_F32:
        ctx->thr.f32 = float_threshold(raw_level, low, strict);
        return 0;
    case ISOSURF_F64:
        ctx->thr.f64 = double_threshold(raw_level, low, strict);
        return 0;
    }
    return 1;
}
