/* alloc.c - every allocation of the library goes through these functions, so
 * a caller's allocator (and the failing allocator of the tests) sees all. */
#define _DEFAULT_SOURCE /* madvise */
#include "common.h"

#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

/* Large buffers (meshes, volumes, from 2 MiB up) are offered to the kernel
 * as transparent huge pages: a first touch then faults once per 2 MiB
 * instead of once per 4 KiB, which dominates a one-shot extraction on a VM
 * (measured here: 5 MiB of fresh 4 KiB pages 150-200 ms under load, the
 * same as 2 MiB-aligned huge pages under 1 ms). The block is 2 MiB-aligned
 * and rounded up to whole huge pages so that all of it qualifies; it comes
 * from posix_memalign, so free() and glibc's reuse of freed blocks work as
 * usual. At most one partly used huge page per block is the cost. */
#define HUGE_PAGE ((size_t)2 << 20)

static void *default_alloc(void *user, size_t size)
{
    (void)user;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (size >= HUGE_PAGE && size <= SIZE_MAX - HUGE_PAGE) {
        size_t rounded = (size + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        void *p = NULL;
        if (posix_memalign(&p, HUGE_PAGE, rounded) == 0) {
            madvise(p, rounded, MADV_HUGEPAGE); /* a hint: failure is harmless */
            return p;
        }
    }
#endif
    return malloc(size);
}

static void default_free(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

isosurf_allocator isosurf_allocator_resolve(const isosurf_allocator *allocator)
{
    isosurf_allocator a = {default_alloc, default_free, NULL};
    if (allocator && allocator->alloc && allocator->free)
        a = *allocator;
    return a;
}

void *isosurf_alloc(const isosurf_allocator *allocator, size_t size)
{
    return allocator->alloc(allocator->user, size ? size : 1);
}

void *isosurf_calloc(const isosurf_allocator *allocator, size_t count, size_t size)
{
    size_t bytes;
    if (!isosurf_mul_size(count, size, &bytes))
        return NULL;
    void *p = isosurf_alloc(allocator, bytes);
    if (p)
        memset(p, 0, bytes);
    return p;
}

void isosurf_free(const isosurf_allocator *allocator, void *ptr)
{
    if (ptr)
        allocator->free(allocator->user, ptr);
}
