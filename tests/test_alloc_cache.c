/*
 * test_alloc_cache.c - the default allocator's large blocks (alloc.c): a
 * freed mapping is reused by the next large block it fits (at least the
 * request, at most twice it), never by one it is too small or too big for,
 * and blocks taken and given back by several threads at once never overlap
 * (each thread's pattern survives), and a dozen blocks freed together are
 * all kept (an extraction frees its mesh and every thread's scratch at
 * once). The cache's switch (isosurf_set_mapping_cache,
 * isosurf_release_cached_memory): switched off, a freed large block is
 * unmapped at once; switched on, it is kept and reused; a lower limit
 * unmaps the largest kept blocks first. Sanitizer builds take every block
 * from malloc, so there only the integrity half runs.
 */
#define _DEFAULT_SOURCE /* mincore */
#include "test_util.h"

#include <isosurf.h>

#include <errno.h>
#include <pthread.h>
#include <stdint.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

#include "common.h"

#define MIB ((size_t)1 << 20)

#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
#define MAPS_LARGE 1
#else
#define MAPS_LARGE 0
#endif

static isosurf_allocator a;

static void test_reuse(void)
{
    char *small = isosurf__alloc(&a, 3 * MIB);
    CHECK(small != NULL);
    memset(small, 0x11, 3 * MIB);
    isosurf__free(&a, small);
    char *again = isosurf__alloc(&a, 3 * MIB);
    CHECK(again != NULL);
    if (MAPS_LARGE)
        CHECK_MSG(again == small, "a freed 3 MiB block was not reused for 3 MiB");
    memset(again, 0x22, 3 * MIB);

    char *big = isosurf__alloc(&a, 64 * MIB); /* the 3 MiB one is in use */
    CHECK(big != NULL);
    memset(big, 0x33, 64 * MIB);
    isosurf__free(&a, again);
    isosurf__free(&a, big);

    char *mid = isosurf__alloc(&a, 40 * MIB); /* fits the 64 MiB one, not the 3 */
    CHECK(mid != NULL);
    if (MAPS_LARGE)
        CHECK_MSG(mid == big, "40 MiB did not reuse the freed 64 MiB block");
    memset(mid, 0x44, 40 * MIB);
    char *ten = isosurf__alloc(&a, 10 * MIB); /* the 3 is too small, the 64 in use */
    CHECK(ten != NULL && ten != mid && ten != small);
    memset(ten, 0x55, 10 * MIB);
    CHECK(mid[0] == 0x44 && mid[40 * MIB - 1] == 0x44);
    isosurf__free(&a, ten);
    isosurf__free(&a, mid);

    char *tiny = isosurf__alloc(&a, 2 * MIB + 1); /* far under the 64 MiB one */
    CHECK(tiny != NULL && tiny != big);
    memset(tiny, 0x66, 2 * MIB + 1);
    isosurf__free(&a, tiny);
}

/* Runs first, while nothing is kept: twelve blocks freed one after another
 * all come back, with their bytes, for the next twelve requests of their
 * size (a fresh mapping reads as zeros; an address alone proves nothing, as
 * the kernel hands an unmapped range out again). */
static void test_many_kept(void)
{
    enum { BLOCKS = 12 };
    char *block[BLOCKS];
    for (int i = 0; i < BLOCKS; i++) {
        block[i] = isosurf__alloc(&a, 3 * MIB);
        CHECK(block[i] != NULL);
        if (block[i])
            block[i][0] = 1; /* one page touched */
    }
    for (int i = 0; i < BLOCKS; i++)
        isosurf__free(&a, block[i]);
    int reused = 0;
    for (int i = 0; i < BLOCKS; i++) {
        block[i] = isosurf__alloc(&a, 3 * MIB);
        CHECK(block[i] != NULL);
        reused += block[i] && block[i][0] == 1;
    }
    if (MAPS_LARGE)
        CHECK_MSG(reused == BLOCKS, "%d of %d freed blocks were kept", reused, (int)BLOCKS);
    for (int i = 0; i < BLOCKS; i++)
        isosurf__free(&a, block[i]);
}

/* 1 if the page holding p is mapped in this process (mincore fails with
 * ENOMEM on an unmapped range). */
static int is_mapped(const void *p)
{
#ifdef __linux__
    unsigned char vec;
    uintptr_t page = (uintptr_t)p & ~(uintptr_t)4095;
    if (mincore((void *)page, 4096, &vec) == 0)
        return 1;
    return errno == ENOMEM ? 0 : -1;
#else
    (void)p;
    return 1;
#endif
}

static void test_switch(void)
{
    size_t previous = isosurf_set_mapping_cache(0); /* off: also empties the cache */
    if (MAPS_LARGE)
        CHECK_MSG(previous == (size_t)1 << 30, "the default limit is %zu, not 1 GiB", previous);
    char *off = isosurf__alloc(&a, 3 * MIB);
    CHECK(off != NULL);
    memset(off, 0x77, 3 * MIB);
    isosurf__free(&a, off);
    if (MAPS_LARGE)
        CHECK_MSG(is_mapped(off) == 0, "with the cache off a freed 3 MiB block stays mapped");

    CHECK(isosurf_set_mapping_cache(previous) == 0); /* the limit was 0 */
    char *on = isosurf__alloc(&a, 3 * MIB);
    CHECK(on != NULL);
    memset(on, 0x77, 3 * MIB);
    isosurf__free(&a, on);
    if (MAPS_LARGE)
        CHECK_MSG(is_mapped(on) == 1, "with the cache on a freed 3 MiB block was unmapped");
    char *again = isosurf__alloc(&a, 3 * MIB);
    CHECK(again != NULL);
    if (MAPS_LARGE)
        CHECK_MSG(again == on && again[0] == 0x77, "the kept 3 MiB block was not reused");
    isosurf__free(&a, again);
    size_t released = isosurf_release_cached_memory();
    if (MAPS_LARGE) {
        CHECK_MSG(released >= 3 * MIB, "released %zu bytes, not the kept 3 MiB block", released);
        CHECK_MSG(is_mapped(again) == 0, "a released block stays mapped");
    }
    CHECK(isosurf_release_cached_memory() == 0);

    /* A lower limit unmaps the largest kept blocks first. */
    char *small = isosurf__alloc(&a, 3 * MIB), *big = isosurf__alloc(&a, 10 * MIB);
    CHECK(small != NULL && big != NULL);
    small[0] = big[0] = 1;
    isosurf__free(&a, small);
    isosurf__free(&a, big);
    CHECK(isosurf_set_mapping_cache(8 * MIB) == (MAPS_LARGE ? previous : 0));
    if (MAPS_LARGE)
        CHECK_MSG(is_mapped(big) == 0 && is_mapped(small) == 1,
                  "an 8 MiB limit did not keep the 3 MiB block and unmap the 10 MiB one");
    isosurf_set_mapping_cache(previous);
}

typedef struct worker_arg {
    unsigned id;
    int bad;
} worker_arg;

static void *worker(void *p)
{
    worker_arg *w = p;
    uint32_t x = 2463534242u * (w->id + 1);
    for (int it = 0; it < 60; it++) {
        x ^= x << 13, x ^= x >> 17, x ^= x << 5;
        size_t n = (2 + x % 24) * MIB + x % 4096;
        unsigned char *b = isosurf__alloc(&a, n);
        if (!b) {
            w->bad = 1;
            break;
        }
        unsigned char tag = (unsigned char)(w->id * 16 + it % 16);
        b[0] = b[n / 2] = b[n - 1] = tag;
        for (volatile int spin = 0; spin < 1000; spin++)
            ;
        w->bad |= b[0] != tag || b[n / 2] != tag || b[n - 1] != tag;
        isosurf__free(&a, b);
    }
    return NULL;
}

static void test_threads(void)
{
    enum { THREADS = 4 };
    pthread_t t[THREADS];
    worker_arg w[THREADS];
    for (unsigned i = 0; i < THREADS; i++) {
        w[i] = (worker_arg){i, 0};
        CHECK(pthread_create(&t[i], NULL, worker, &w[i]) == 0);
    }
    for (unsigned i = 0; i < THREADS; i++) {
        pthread_join(t[i], NULL);
        CHECK_MSG(!w[i].bad, "thread %u: a block it held was changed or not given", i);
    }
}

int main(void)
{
    a = isosurf__allocator_resolve(NULL);
    test_many_kept();
    test_reuse();
    test_threads();
    test_switch();
    return test_finish("test_alloc_cache");
}
