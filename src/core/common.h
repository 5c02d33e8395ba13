/*
 * common.h - internal helpers shared by every part of libisosurf: branch
 * hints, error reporting, allocation through the caller's allocator, overflow
 * checked size arithmetic. Never installed; users include isosurf.h only.
 */
#ifndef ISOSURF_COMMON_H
#define ISOSURF_COMMON_H

#include "isosurf.h"

#include <assert.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__) || defined(__clang__)
#define likely(x) __builtin_expect(!!(x), 1)
#define unlikely(x) __builtin_expect(!!(x), 0)
#define ISOSURF_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define likely(x) (x)
#define unlikely(x) (x)
#define ISOSURF_PRINTF(fmt, args)
#endif

#define ISOSURF_ASSERT(cond) assert(cond)

/* The byte-mask loops of extraction are compiled twice, for AVX2 and for the
 * x86-64 baseline, and the dynamic loader picks one by CPUID (function
 * multiversioning). The clones differ in instruction selection only: no FMA
 * contraction and no reassociation, so their output is bit-identical and a
 * mesh is the same bytes on every x86-64 machine. Off for sanitizer builds
 * and other targets. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) &&                          \
    !defined(ISOSURF_NO_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define ISOSURF_HOT __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define ISOSURF_HOT
#endif

/* For small helpers of the hot loops whose inlining must not depend on the
 * compiler's unit-growth budget (it changes when unrelated code is added). */
#if defined(__GNUC__) || defined(__clang__)
#define ISOSURF_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define ISOSURF_ALWAYS_INLINE inline
#endif

/* Records `status` and a printf-style message in `err` (if not NULL) and
 * returns `status`, so error paths read `return isosurf__fail(err, ...)`. */
isosurf_status isosurf__fail(isosurf_error *err, isosurf_status status, const char *fmt, ...)
    ISOSURF_PRINTF(3, 4);

/* Clears `err` to ISOSURF_OK with an empty message. */
void isosurf__error_clear(isosurf_error *err);

/* Returns from the enclosing function with an error if `cond` holds. */
#define ISOSURF_RETURN_IF(cond, err, status, ...)                                                  \
    do {                                                                                           \
        if (unlikely(cond))                                                                        \
            return isosurf__fail((err), (status), __VA_ARGS__);                                     \
    } while (0)

/* A contract violation (NULL where a pointer is required): asserts in debug
 * builds, returns ISOSURF_ERR_INVALID_ARGUMENT in release builds. */
#define ISOSURF_REQUIRE(cond, err)                                                                 \
    do {                                                                                           \
        if (unlikely(!(cond))) {                                                                   \
            assert(!"contract violated: " #cond);                                                 \
            return isosurf__fail((err), ISOSURF_ERR_INVALID_ARGUMENT, "%s: %s", __func__,           \
                                "invalid argument: " #cond);                                       \
        }                                                                                          \
    } while (0)

/* 1 with a phrase in `why` when world coordinates of a grid with these dims,
 * spacing and origin would not be finite or distinct in float32
 * (grid_geometry.c), else 0. */
int isosurf__grid_geometry_problem(const size_t dims[3], const double spacing[3],
                                   const double origin[3], char *why, size_t why_size);

/* The allocator actually used: the caller's, completed with malloc/free. */
isosurf_allocator isosurf__allocator_resolve(const isosurf_allocator *allocator);

/* isosurf_mesh_alloc with room for spare_vertices and spare_triangles more
 * past the counts (not counted in them): scratch a writer may overrun
 * before it checks (the extraction's emit pass, slab.h). */
isosurf_status isosurf__mesh_alloc_spare(isosurf_mesh *out, size_t vertex_count,
                                         size_t triangle_count, int with_normals,
                                         const isosurf_allocator *allocator, size_t spare_vertices,
                                         size_t spare_triangles, isosurf_error *err);

/* Allocation through a resolved allocator. A zero size allocates 1 byte so
 * that NULL always means failure. */
void *isosurf__alloc(const isosurf_allocator *allocator, size_t size);
void *isosurf__calloc(const isosurf_allocator *allocator, size_t count, size_t size);
void isosurf__free(const isosurf_allocator *allocator, void *ptr);

/* Overflow-checked arithmetic: return false on overflow. */
static inline bool isosurf_mul_size(size_t a, size_t b, size_t *out)
{
#if defined(__GNUC__) || defined(__clang__)
    return !__builtin_mul_overflow(a, b, out);
#else
    if (a != 0 && b > SIZE_MAX / a)
        return false;
    *out = a * b;
    return true;
#endif
}

static inline bool isosurf_add_size(size_t a, size_t b, size_t *out)
{
    if (b > SIZE_MAX - a)
        return false;
    *out = a + b;
    return true;
}

/* a + b, or SIZE_MAX when that overflows (sizes that only grow toward a limit). */
static inline size_t isosurf_add_size_sat(size_t a, size_t b)
{
    return b > SIZE_MAX - a ? SIZE_MAX : a + b;
}

/* isosurf_volume_data_alloc with the dims, spacing, origin and value
 * mapping of `like` (zeroed samples of type dtype). */
isosurf_status isosurf__volume_data_alloc_like(isosurf_volume_data *out, isosurf_dtype dtype,
                                              const isosurf_volume *like,
                                              const isosurf_allocator *allocator,
                                              isosurf_error *err);

#endif /* ISOSURF_COMMON_H */
