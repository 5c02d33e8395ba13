/*
 * sample.h - one sample of a given dtype read as a double (isosurf_volume_
 * sample, and code that reads single samples off the hot loops) and written
 * from one (tests, fuzz targets, generators). Unaligned access through
 * memcpy, host byte order.
 */
#ifndef ISOSURF_SAMPLE_H
#define ISOSURF_SAMPLE_H

#include "isosurf.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* The raw value of the sample of type t at p; NaN for an unknown t. */
static inline double isosurf_load_sample(isosurf_dtype t, const void *p)
{
    switch (t) {
    case ISOSURF_U8: return *(const uint8_t *)p;
    case ISOSURF_I8: return *(const int8_t *)p;
    case ISOSURF_U16: { uint16_t x; memcpy(&x, p, 2); return x; }
    case ISOSURF_I16: { int16_t x; memcpy(&x, p, 2); return x; }
    case ISOSURF_U32: { uint32_t x; memcpy(&x, p, 4); return x; }
    case ISOSURF_I32: { int32_t x; memcpy(&x, p, 4); return x; }
    case ISOSURF_F32: { float x; memcpy(&x, p, 4); return x; }
    case ISOSURF_F64: { double x; memcpy(&x, p, 8); return x; }
    default: return NAN;
    }
}

/* Stores v at p (any alignment, host byte order) as one sample of type t,
 * converted as C converts a double to that type: integers truncate toward
 * zero and v must lie in the type's range. An unknown t stores an f64. */
static inline void isosurf_store_sample(isosurf_dtype t, void *p, double v)
{
    switch (t) {
    case ISOSURF_U8: { uint8_t x = (uint8_t)v; memcpy(p, &x, 1); break; }
    case ISOSURF_I8: { int8_t x = (int8_t)v; memcpy(p, &x, 1); break; }
    case ISOSURF_U16: { uint16_t x = (uint16_t)v; memcpy(p, &x, 2); break; }
    case ISOSURF_I16: { int16_t x = (int16_t)v; memcpy(p, &x, 2); break; }
    case ISOSURF_U32: { uint32_t x = (uint32_t)v; memcpy(p, &x, 4); break; }
    case ISOSURF_I32: { int32_t x = (int32_t)v; memcpy(p, &x, 4); break; }
    case ISOSURF_F32: { float x = (float)v; memcpy(p, &x, 4); break; }
    default: memcpy(p, &v, 8); break;
    }
}

#endif /* ISOSURF_SAMPLE_H */
