/* alloc.c - every allocation of the library goes through these functions, so
 * a caller's allocator (and the failing allocator of the tests) sees all. */
#define _DEFAULT_SOURCE /* madvise */
#include "common.h"

#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

/*
 * Large buffers (meshes, volumes, from 2 MiB up) are mapped directly, 2 MiB-
 * aligned and rounded up to whole 2 MiB pages, and offered to the kernel as
 * transparent huge pages: a first touch then faults once per 2 MiB instead
 * of once per 4 KiB, which dominates a one-shot extraction on a VM (measured
 * here: 5 MiB of fresh 4 KiB pages 150-200 ms under load, 2 MiB-aligned
 * huge pages under 1 ms). They do not come from malloc: aligned blocks that
 * size fragment glibc's heap when it is told to keep freed memory (the
 * bench's GLIBC_TUNABLES), which then grows on every extraction.
 *
 * Every block carries a header just before the pointer saying which kind
 * it is: the mapping's start and length, or length 0 for a malloc block
 * (whose start the header is).
 */
#define HUGE_PAGE ((size_t)2 << 20)

typedef struct block_header {
    void *base;    /* the mapping's start (mapped blocks) */
    size_t mapped; /* the mapping's length; 0: the block is from malloc */
} block_header;

/* Sanitizer builds take everything from malloc, so that leak reports see
 * the large blocks too. */
#if defined(__linux__) && defined(MADV_HUGEPAGE) && defined(MAP_ANONYMOUS) &&                   \
    !defined(__SANITIZE_ADDRESS__)
#define ISOSURF_MAP_LARGE 1
#else
#define ISOSURF_MAP_LARGE 0
#endif

static void *default_alloc(void *user, size_t size)
{
    (void)user;
#if ISOSURF_MAP_LARGE
    if (size >= HUGE_PAGE && size <= SIZE_MAX / 2) {
        size_t rounded = (size + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        size_t length = rounded + HUGE_PAGE; /* room to align, header included */
        char *base = mmap(NULL, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (base != MAP_FAILED) {
            char *p = (char *)(((uintptr_t)base + sizeof(block_header) + HUGE_PAGE - 1) &
                               ~(uintptr_t)(HUGE_PAGE - 1));
            madvise(p, rounded, MADV_HUGEPAGE); /* a hint: failure is harmless */
            block_header h = {base, length};
            memcpy(p - sizeof h, &h, sizeof h);
            return p;
        }
    }
#endif
    if (size > SIZE_MAX - sizeof(block_header))
        return NULL;
    char *b = malloc(sizeof(block_header) + size); /* keeps malloc's alignment */
    if (!b)
        return NULL;
    block_header h = {b, 0};
    memcpy(b, &h, sizeof h);
    return b + sizeof h;
}

static void default_free(void *user, void *ptr)
{
    (void)user;
    block_header h;
    memcpy(&h, (char *)ptr - sizeof h, sizeof h);
#if ISOSURF_MAP_LARGE
    if (h.mapped) {
        munmap(h.base, h.mapped);
        return;
    }
#endif
    free(h.base);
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
