/*
 * sample_store.h - writing one sample of a given dtype from a double, the
 * inverse of isosurf_volume_sample's raw read. For the code that builds
 * volumes sample by sample (tests, fuzz targets, generators).
 */
#ifndef ISOSURF_SAMPLE_STORE_H
#define ISOSURF_SAMPLE_STORE_H

#include "isosurf.h"

#include <stdint.h>
#include <string.h>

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

#endif /* ISOSURF_SAMPLE_STORE_H */
