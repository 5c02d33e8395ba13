/*
 * bench_write_paths.c - how fast this machine's file system takes a mesh-sized
 * output, durably, by the ways a writer could hand it over (issue 4's end to
 * end target: the CLI's write and fsync of a 512^3 gyroid's PLY, 192 MB,
 * take longer than its extraction).
 *
 *   bench_write_paths DIR [MIB] [ROUNDS]
 *
 * Writes MIB (192) MiB to DIR/bench_write_paths.tmp ROUNDS (4) times by
 * each way, alternating, and prints each run and the medians. Each way
 * copies the same resident buffer in 1 MiB steps, asks for writeback every
 * 8 MiB (sync_file_range, as src/io/file_io.c does) and ends with fsync:
 *   write     write(2) of each step (what the mesh writers do today)
 *   map       ftruncate, a shared mapping, memcpy into it
 *   map-huge  the same with madvise(MADV_HUGEPAGE) on the mapping
 *   falloc    fallocate instead of ftruncate, then as map-huge
 * A shared mapping of a sparse file raises SIGBUS, not an error, if the
 * disk fills while it is written; fallocate first would make that an error
 * up front, which is why it is measured too.
 */
#define _GNU_SOURCE
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#define STEP ((size_t)1 << 20)
#define WRITEBACK ((size_t)8 << 20)
#define MAX_ROUNDS 64

enum { WAY_WRITE, WAY_MAP, WAY_MAP_HUGE, WAY_FALLOC, WAYS };
static const char *const way_name[WAYS] = {"write", "map", "map-huge", "falloc"};

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One durable write of n bytes of src to path by `way`: the seconds to
 * hand the bytes over and to fsync them, or -1 with a message. */
static int write_once(const char *path, int way, const char *src, size_t n, double *copy,
                      double *sync)
{
    unlink(path);
    double t0 = now();
    int fd = open(path, O_RDWR | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
        perror(path);
        return -1;
    }
    char *map = NULL;
    if (way != WAY_WRITE) {
        int sized = way == WAY_FALLOC ? fallocate(fd, 0, 0, (off_t)n) : ftruncate(fd, (off_t)n);
        map = sized ? MAP_FAILED : mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        if (map == MAP_FAILED) {
            perror(way_name[way]);
            close(fd);
            return -1;
        }
        if (way >= WAY_MAP_HUGE)
            madvise(map, n, MADV_HUGEPAGE);
    }
    for (size_t at = 0; at < n; at += STEP) {
        size_t len = n - at < STEP ? n - at : STEP;
        if (map) {
            memcpy(map + at, src + at, len);
        } else if (write(fd, src + at, len) != (ssize_t)len) {
            perror("write");
            close(fd);
            return -1;
        }
        if ((at + len) % WRITEBACK == 0)
            sync_file_range(fd, (off_t)(at + len - WRITEBACK), (off_t)WRITEBACK,
                            SYNC_FILE_RANGE_WRITE);
    }
    if (map)
        munmap(map, n);
    double t1 = now();
    int failed = fsync(fd) != 0;
    double t2 = now();
    close(fd);
    unlink(path);
    if (failed) {
        perror("fsync");
        return -1;
    }
    *copy = t1 - t0;
    *sync = t2 - t1;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 4) {
        fprintf(stderr, "usage: bench_write_paths DIR [MIB] [ROUNDS]\n");
        return 1;
    }
    size_t mib = argc > 2 ? strtoul(argv[2], NULL, 10) : 192;
    int rounds = argc > 3 ? atoi(argv[3]) : 4;
    if (mib == 0 || rounds < 1 || rounds > MAX_ROUNDS) {
        fprintf(stderr, "bench_write_paths: MIB must be positive, ROUNDS 1-%d\n", MAX_ROUNDS);
        return 1;
    }
    size_t n = mib << 20;
    char path[4096];
    snprintf(path, sizeof path, "%s/bench_write_paths.tmp", argv[1]);
    char *src = malloc(n);
    if (!src) {
        fprintf(stderr, "bench_write_paths: cannot allocate %zu MiB\n", mib);
        return 1;
    }
    for (size_t i = 0; i < n; i++)
        src[i] = (char)(i * 2654435761u >> 24);
    double total[WAYS][MAX_ROUNDS];
    for (int r = 0; r < rounds; r++)
        for (int way = 0; way < WAYS; way++) {
            double copy, sync;
            if (write_once(path, way, src, n, &copy, &sync))
                return 1;
            total[way][r] = copy + sync;
            printf("%-9s round %d: hand-over %.3f s, fsync %.3f s, total %.3f s\n",
                   way_name[way], r + 1, copy, sync, copy + sync);
        }
    printf("medians of %d (%zu MiB to %s):\n", rounds, mib, argv[1]);
    for (int way = 0; way < WAYS; way++) {
        qsort(total[way], (size_t)rounds, sizeof(double), cmp_double);
        double med = rounds % 2 ? total[way][rounds / 2]
                                : 0.5 * (total[way][rounds / 2 - 1] + total[way][rounds / 2]);
        printf("  %-9s %.3f s\n", way_name[way], med);
    }
    free(src);
    return 0;
}
