/*
 * volume_map.c - samples mapped from their file in place (ISOSURF_READ_MAP).
 *
 * A raw read of a large volume costs twice: the copy out of the page cache,
 * and, before it, the kernel zeroing every fresh page of the destination
 * (on a large volume, more than the copy; bench/README.md). Mapping the
 * file's pages costs neither.
 *
 * The mapping is made read-only with MAP_POPULATE, so its page tables are
 * filled in one call (a private writable mapping would be populated by
 * copying every page), and then made writable: a write into it copies that
 * page only, and never reaches the file.
 *
 * The mapping's address is chosen congruent to its file offset modulo 2 MiB,
 * so that the page cache's 2 MiB folios (what readahead and large writes
 * make) are mapped whole, one page-table entry each. Mapped 4 KiB at a time,
 * every page costs a fault of the hypervisor's on first touch on a VM with
 * shadow page tables (bench/README.md).
 */
#define _DEFAULT_SOURCE /* MAP_POPULATE, madvise */
#include "volume_formats.h"

#include <stdint.h>
#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#include <unistd.h>
#define ISOSURF_HAVE_MMAP 1
#else
#define ISOSURF_HAVE_MMAP 0
#endif

#ifndef MAP_POPULATE
#define MAP_POPULATE 0
#endif

#define HUGE_ALIGN ((uintptr_t)2 << 20)

/* mmap of `length` bytes of fd from `base` at an address congruent to base
 * modulo HUGE_ALIGN: a reserved range HUGE_ALIGN longer, the file mapped
 * over it, the rest unmapped. Small mappings are placed where mmap puts
 * them. */
static void *map_huge_aligned(int fd, uint64_t base, size_t length, size_t page)
{
    int flags = MAP_PRIVATE | MAP_POPULATE;
    size_t pages = length + (page - length % page) % page;
    if (length < HUGE_ALIGN || pages < length || pages > SIZE_MAX - HUGE_ALIGN)
        return mmap(NULL, length, PROT_READ, flags, fd, (off_t)base);
    size_t reserved = pages + HUGE_ALIGN;
    char *area = mmap(NULL, reserved, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (area == MAP_FAILED)
        return mmap(NULL, length, PROT_READ, flags, fd, (off_t)base);
    uintptr_t from = (uintptr_t)area, phase = (uintptr_t)(base % HUGE_ALIGN);
    uintptr_t at = ((from - phase + HUGE_ALIGN - 1) & ~(HUGE_ALIGN - 1)) + phase;
    void *map = mmap((void *)at, length, PROT_READ, flags | MAP_FIXED, fd, (off_t)base);
    if (map == MAP_FAILED) {
        munmap(area, reserved);
        return mmap(NULL, length, PROT_READ, flags, fd, (off_t)base);
    }
    if (at > from)
        munmap(area, at - from);
    if (from + reserved > at + pages)
        munmap((void *)(at + pages), from + reserved - (at + pages));
    return map;
}

int isosurf__vol_map(FILE *fp, uint64_t start, size_t bytes, isosurf_volume_data *out)
{
#if ISOSURF_HAVE_MMAP
    long page = sysconf(_SC_PAGESIZE);
    if (page <= 0 || bytes == 0 || start > (uint64_t)INT64_MAX)
        return 0;
    uint64_t base = start - start % (uint64_t)page;
    size_t lead = (size_t)(start - base);
    if (bytes > SIZE_MAX - lead)
        return 0;
    size_t length = lead + bytes;
    void *map = map_huge_aligned(fileno(fp), base, length, (size_t)page);
    if (map == MAP_FAILED)
        return 0;
    if (mprotect(map, length, PROT_READ | PROT_WRITE) != 0) {
        munmap(map, length);
        return 0;
    }
    out->mapping = map;
    out->mapping_size = length;
    out->data = (char *)map + lead;
    out->data_size = bytes;
    return 1;
#else
    (void)fp, (void)start, (void)bytes, (void)out;
    return 0;
#endif
}
