/* alloc.c - every allocation of the library goes through these functions, so
 * a caller's allocator (and the failing allocator of the tests) sees all. */
#define _DEFAULT_SOURCE /* madvise */
#include "common.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

/*
 * Large buffers (meshes, volumes, from 2 MiB up) are mapped directly, 2 MiB-
 * aligned and rounded up to whole 2 MiB pages, and offered to the kernel as
 * transparent huge pages: a first touch then faults once per 2 MiB instead
 * of once per 4 KiB, and on a VM those faults dominate a one-shot
 * extraction. They do not come from malloc: aligned blocks that size
 * fragment glibc's heap when it is told to keep freed memory (the bench's
 * GLIBC_TUNABLES), which then grows on every extraction.
 *
 * Every block carries a header just before the pointer saying which kind
 * it is: the mapping's start and length, or length 0 for a malloc block
 * (whose start the header is).
 *
 * A freed mapping is kept for the next large block that fits it (at most
 * MAP_CACHE_SLOTS of them, map_cache_limit bytes in all, 1 GiB unless the
 * caller sets another limit with isosurf_set_mapping_cache): a level
 * slider, a Python loop or a viewer re-extracting then writes its mesh
 * into pages that are already faulted in, instead of the kernel zeroing
 * fresh ones on every extraction. A request takes the smallest kept
 * mapping at least its size and at most twice it. An extraction frees
 * several such blocks at once (the mesh's arrays, and per thread its
 * scratch: six for mc33 at two threads), so the slots are many and the
 * bytes are capped. This cache is the library's only process-wide state;
 * a spin lock guards it (every use is a short scan of the slots).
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

#if ISOSURF_MAP_LARGE
#define MAP_CACHE_SLOTS 64
#define MAP_CACHE_DEFAULT_BYTES ((size_t)1 << 30)

static struct {
    char *base;
    size_t length;
} map_cache[MAP_CACHE_SLOTS];
static size_t map_cache_bytes;
static size_t map_cache_limit = MAP_CACHE_DEFAULT_BYTES; /* guarded by the lock */
static atomic_flag map_cache_lock = ATOMIC_FLAG_INIT;

static void map_cache_enter(void)
{
    while (atomic_flag_test_and_set_explicit(&map_cache_lock, memory_order_acquire))
        ;
}

static void map_cache_leave(void)
{
    atomic_flag_clear_explicit(&map_cache_lock, memory_order_release);
}

/* A kept mapping of `length` to `2 * length` bytes, taken out of the cache,
 * or NULL. */
static char *map_cache_take(size_t length, size_t *got)
{
    char *base = NULL;
    map_cache_enter();
    int best = -1;
    for (int i = 0; i < MAP_CACHE_SLOTS; i++)
        if (map_cache[i].base && map_cache[i].length >= length &&
            map_cache[i].length / 2 <= length &&
            (best < 0 || map_cache[i].length < map_cache[best].length))
            best = i;
    if (best >= 0) {
        base = map_cache[best].base;
        *got = map_cache[best].length;
        map_cache[best].base = NULL;
        map_cache_bytes -= *got;
    }
    map_cache_leave();
    return base;
}

/* Keeps a freed mapping if there is room; returns 0 if it must be unmapped. */
static int map_cache_put(char *base, size_t length)
{
    int kept = 0;
    map_cache_enter();
    if (length <= map_cache_limit - map_cache_bytes)
        for (int i = 0; i < MAP_CACHE_SLOTS && !kept; i++)
            if (!map_cache[i].base) {
                map_cache[i].base = base;
                map_cache[i].length = length;
                map_cache_bytes += length;
                kept = 1;
            }
    map_cache_leave();
    return kept;
}

/* With set_limit, sets the limit to `limit` (*previous gets the old one);
 * then unmaps kept mappings, largest first, until the kept bytes are within
 * the limit (with all: until none is kept). Returns the bytes unmapped.
 * The unmapping runs outside the lock. */
static size_t map_cache_trim(int set_limit, size_t limit, int all, size_t *previous)
{
    struct {
        char *base;
        size_t length;
    } drop[MAP_CACHE_SLOTS];
    int drops = 0;
    map_cache_enter();
    *previous = map_cache_limit;
    if (set_limit)
        map_cache_limit = limit;
    while (map_cache_bytes > (all ? 0 : map_cache_limit)) {
        int big = -1;
        for (int i = 0; i < MAP_CACHE_SLOTS; i++)
            if (map_cache[i].base && (big < 0 || map_cache[i].length > map_cache[big].length))
                big = i;
        drop[drops].base = map_cache[big].base;
        drop[drops++].length = map_cache[big].length;
        map_cache_bytes -= map_cache[big].length;
        map_cache[big].base = NULL;
    }
    map_cache_leave();
    size_t released = 0;
    for (int i = 0; i < drops; i++) {
        munmap(drop[i].base, drop[i].length);
        released += drop[i].length;
    }
    return released;
}
#endif

size_t isosurf_set_mapping_cache(size_t max_bytes)
{
#if ISOSURF_MAP_LARGE
    size_t previous;
    map_cache_trim(1, max_bytes, 0, &previous);
    return previous;
#else
    (void)max_bytes;
    return 0;
#endif
}

size_t isosurf_release_cached_memory(void)
{
#if ISOSURF_MAP_LARGE
    size_t limit;
    return map_cache_trim(0, 0, 1, &limit);
#else
    return 0;
#endif
}

static void *default_alloc(void *user, size_t size)
{
    (void)user;
#if ISOSURF_MAP_LARGE
    if (size >= HUGE_PAGE && size <= SIZE_MAX / 2) {
        size_t rounded = (size + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        size_t length = rounded + HUGE_PAGE; /* room to align, header included */
        char *base = map_cache_take(length, &length);
        if (!base)
            base = mmap(NULL, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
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
        if (!map_cache_put(h.base, h.mapped))
            munmap(h.base, h.mapped);
        return;
    }
#endif
    free(h.base);
}

isosurf_allocator isosurf__allocator_resolve(const isosurf_allocator *allocator)
{
    isosurf_allocator a = {default_alloc, default_free, NULL};
    if (allocator && allocator->alloc && allocator->free)
        a = *allocator;
    return a;
}

void *isosurf__alloc(const isosurf_allocator *allocator, size_t size)
{
    return allocator->alloc(allocator->user, size ? size : 1);
}

void *isosurf__calloc(const isosurf_allocator *allocator, size_t count, size_t size)
{
    size_t bytes;
    if (!isosurf_mul_size(count, size, &bytes))
        return NULL;
    void *p = isosurf__alloc(allocator, bytes);
    if (p)
        memset(p, 0, bytes);
    return p;
}

void isosurf__free(const isosurf_allocator *allocator, void *ptr)
{
    if (ptr)
        allocator->free(allocator->user, ptr);
}
