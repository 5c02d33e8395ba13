/*
 * test_alloc_cache.c - the default allocator's large blocks (alloc.c): a
 * freed mapping is reused by the next large block it fits (at least the
 * request, at most twice it), never by one it is too small or too big for,
 * and blocks taken and given back by several threads at once never overlap
 * (each thread's pattern survives), and a dozen blocks freed together are
 * all kept (an extraction frees its mesh and every thread's scratch at
 * once). Sanitizer builds take every block from
 * malloc, so there only the integrity half runs.
 */
#include "test_util.h"

#include <isosurf.h>

#include <pthread.h>
#include <stdint.h>
#include <string.h>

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
    char *small = isosurf_alloc(&a, 3 * MIB);
    CHECK(small != NULL);
    memset(small, 0x11, 3 * MIB);
    isosurf_free(&a, small);
    char *again = isosurf_alloc(&a, 3 * MIB);
    CHECK(again != NULL);
    if (MAPS_LARGE)
        CHECK_MSG(again == small, "a freed 3 MiB block was not reused for 3 MiB");
    memset(again, 0x22, 3 * MIB);

    char *big = isosurf_alloc(&a, 64 * MIB); /* the 3 MiB one is in use */
    CHECK(big != NULL);
    memset(big, 0x33, 64 * MIB);
    isosurf_free(&a, again);
    isosurf_free(&a, big);

    char *mid = isosurf_alloc(&a, 40 * MIB); /* fits the 64 MiB one, not the 3 */
    CHECK(mid != NULL);
    if (MAPS_LARGE)
        CHECK_MSG(mid == big, "40 MiB did not reuse the freed 64 MiB block");
    memset(mid, 0x44, 40 * MIB);
    char *ten = isosurf_alloc(&a, 10 * MIB); /* the 3 is too small, the 64 in use */
    CHECK(ten != NULL && ten != mid && ten != small);
    memset(ten, 0x55, 10 * MIB);
    CHECK(mid[0] == 0x44 && mid[40 * MIB - 1] == 0x44);
    isosurf_free(&a, ten);
    isosurf_free(&a, mid);

    char *tiny = isosurf_alloc(&a, 2 * MIB + 1); /* far under the 64 MiB one */
    CHECK(tiny != NULL && tiny != big);
    memset(tiny, 0x66, 2 * MIB + 1);
    isosurf_free(&a, tiny);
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
        block[i] = isosurf_alloc(&a, 3 * MIB);
        CHECK(block[i] != NULL);
        if (block[i])
            block[i][0] = 1; /* one page touched */
    }
    for (int i = 0; i < BLOCKS; i++)
        isosurf_free(&a, block[i]);
    int reused = 0;
    for (int i = 0; i < BLOCKS; i++) {
        block[i] = isosurf_alloc(&a, 3 * MIB);
        CHECK(block[i] != NULL);
        reused += block[i] && block[i][0] == 1;
    }
    if (MAPS_LARGE)
        CHECK_MSG(reused == BLOCKS, "%d of %d freed blocks were kept", reused, (int)BLOCKS);
    for (int i = 0; i < BLOCKS; i++)
        isosurf_free(&a, block[i]);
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
        unsigned char *b = isosurf_alloc(&a, n);
        if (!b) {
            w->bad = 1;
            break;
        }
        unsigned char tag = (unsigned char)(w->id * 16 + it % 16);
        b[0] = b[n / 2] = b[n - 1] = tag;
        for (volatile int spin = 0; spin < 1000; spin++)
            ;
        w->bad |= b[0] != tag || b[n / 2] != tag || b[n - 1] != tag;
        isosurf_free(&a, b);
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
    a = isosurf_allocator_resolve(NULL);
    test_many_kept();
    test_reuse();
    test_threads();
    return test_finish("test_alloc_cache");
}
