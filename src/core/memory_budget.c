/*
 * memory_budget.c - an allocator that keeps a byte limit over the default
 * allocator (isosurf.h: isosurf_memory_budget). Each block carries a
 * 64-byte header with its size, so a free knows what it gives back and the
 * caller's data keeps 64-byte alignment.
 */
#include "common.h"

#include <string.h>

#define BUDGET_HEADER 64

static void *budget_alloc(void *user, size_t size)
{
    isosurf_memory_budget *b = user;
    if (size > SIZE_MAX - BUDGET_HEADER)
        return NULL;
    size_t total = size + BUDGET_HEADER;
    size_t used = __atomic_add_fetch(&b->used, total, __ATOMIC_RELAXED);
    if (b->limit && used > b->limit) {
        __atomic_sub_fetch(&b->used, total, __ATOMIC_RELAXED);
        size_t none = 0;
        if (__atomic_compare_exchange_n(&b->refused, &none, size, 0, __ATOMIC_RELAXED,
                                        __ATOMIC_RELAXED))
            __atomic_store_n(&b->refused_used, used - total, __ATOMIC_RELAXED);
        return NULL;
    }
    size_t peak = __atomic_load_n(&b->peak, __ATOMIC_RELAXED);
    while (used > peak &&
           !__atomic_compare_exchange_n(&b->peak, &peak, used, 1, __ATOMIC_RELAXED,
                                        __ATOMIC_RELAXED)) {
    }
    isosurf_allocator base = isosurf__allocator_resolve(NULL);
    char *p = isosurf__alloc(&base, total);
    if (!p) {
        __atomic_sub_fetch(&b->used, total, __ATOMIC_RELAXED);
        return NULL;
    }
    memcpy(p, &total, sizeof total);
    return p + BUDGET_HEADER;
}

static void budget_free(void *user, void *ptr)
{
    if (!ptr)
        return;
    isosurf_memory_budget *b = user;
    char *p = (char *)ptr - BUDGET_HEADER;
    size_t total;
    memcpy(&total, p, sizeof total);
    __atomic_sub_fetch(&b->used, total, __ATOMIC_RELAXED);
    isosurf_allocator base = isosurf__allocator_resolve(NULL);
    isosurf__free(&base, p);
}

void isosurf_memory_budget_init(isosurf_memory_budget *budget, size_t limit)
{
    memset(budget, 0, sizeof *budget);
    budget->allocator = (isosurf_allocator){budget_alloc, budget_free, budget};
    budget->limit = limit;
}
