/*
 * test_write_sync.c - the writers' commit waits for the disk, unless
 * ISOSURF_WRITE_NO_SYNC.
 *
 * Read back through cachestat(2) (Linux 6.5), which counts a file's pages
 * in the page cache that are dirty or under writeback: none may be left
 * when a default commit returns (isosurf_write_mesh, isosurf_mesh_stream,
 * isosurf_write_volume, isosurf_write_label_mesh), and some are right after
 * a NO_SYNC one, whose file is byte for byte the default's. The page
 * checks are skipped, saying so, where the kernel lacks cachestat or the
 * folder is on tmpfs (whose pages are never written back).
 */
#define _GNU_SOURCE
#include "extract_util.h"

#include <isosurf.h>

#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <sys/vfs.h>
#include <unistd.h>

#ifndef __NR_cachestat
#define __NR_cachestat 451 /* the same number on every architecture */
#endif
#define TMPFS_MAGIC_NUMBER 0x01021994

typedef struct cache_range {
    uint64_t off, len;
} cache_range;

typedef struct cache_stat {
    uint64_t nr_cache, nr_dirty, nr_writeback, nr_evicted, nr_recently_evicted;
} cache_stat;

/* The file's pages not yet on the disk (dirty or under writeback); -1 if
 * the kernel cannot tell. */
static long pages_unwritten(const char *path)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return -1;
    cache_range range = {0, 0}; /* len 0: to the end */
    cache_stat cs;
    long r = syscall(__NR_cachestat, fd, &range, &cs, 0) == 0
                 ? (long)(cs.nr_dirty + cs.nr_writeback)
                 : -1;
    close(fd);
    return r;
}

static int pages_checkable(const char *folder_file)
{
    struct statfs fs;
    const char *probe = test_path("probe.bin");
    FILE *fp = fopen(probe, "wb");
    CHECK(fp != NULL && fputs("x", fp) >= 0 && fclose(fp) == 0);
    int ok = pages_unwritten(probe) >= 0 && statfs(probe, &fs) == 0 &&
             (unsigned long)fs.f_type != TMPFS_MAGIC_NUMBER;
    unlink(probe);
    if (!ok)
        printf("test_write_sync: no cachestat(2) or a tmpfs folder (%s): page checks skipped\n",
               folder_file);
    return ok;
}

/* After a default commit nothing is left to write; after NO_SYNC's,
 * something is (the same bytes). Every file is new: ext4 starts writing
 * back a file renamed over another at once (auto_da_alloc), which would
 * hide a missing sync. */
static void check_pages(int checkable, const char *synced, const char *unsynced,
                        const char *what)
{
    CHECK_MSG(test_same_file(synced, unsynced), "%s: NO_SYNC wrote other bytes", what);
    if (!checkable)
        return;
    long left = pages_unwritten(synced), pending = pages_unwritten(unsynced);
    CHECK_MSG(left == 0, "%s: %ld pages not on the disk after the commit", what, left);
    CHECK_MSG(pending > 0, "%s: NO_SYNC's file was all on the disk at once (%ld pages)", what,
              pending);
}

static void stream_to(const char *path, const isosurf_volume *v, unsigned write_flags)
{
    isosurf_error err;
    isosurf_mesh_stream *s;
    CHECK_OK(isosurf_mesh_stream_open(path, ISOSURF_MESH_FORMAT_PLY, write_flags, &s, &err),
             &err);
    isosurf_extract_stream hooks = isosurf_mesh_stream_hooks(s);
    isosurf_extract_options o = {0};
    o.method = ISOSURF_METHOD_MC;
    o.threads = 2;
    o.stream = &hooks;
    isosurf_mesh m;
    CHECK_OK(isosurf_extract(v, 0.0, &o, &m, &err), &err);
    CHECK_OK(isosurf_mesh_stream_commit(s, &err), &err);
    isosurf_mesh_free(&m);
}

int main(void)
{
    const char *a = test_path("synced.ply"), *b = test_path("unsynced.ply");
    int checkable = pages_checkable(a);
    isosurf_error err;
    /* About 7 MB of PLY: many pages, written in several chunks. */
    isosurf_volume_data gyroid = make_field(ISOSURF_FIELD_GYROID, 96, 7);
    isosurf_extract_options o = {0};
    o.method = ISOSURF_METHOD_MC;
    isosurf_mesh m;
    CHECK_OK(isosurf_extract(&gyroid.view, 0.0, &o, &m, &err), &err);

    unlink(a);
    CHECK_OK(isosurf_write_mesh(a, &m, ISOSURF_MESH_FORMAT_AUTO, 0, &err), &err);
    unlink(b);
    CHECK_OK(isosurf_write_mesh(b, &m, ISOSURF_MESH_FORMAT_AUTO, ISOSURF_WRITE_NO_SYNC, &err),
             &err);
    check_pages(checkable, a, b, "isosurf_write_mesh");

    unlink(a);
    stream_to(a, &gyroid.view, 0);
    unlink(b);
    stream_to(b, &gyroid.view, ISOSURF_WRITE_NO_SYNC);
    check_pages(checkable, a, b, "isosurf_mesh_stream");
    /* The stream gives the whole-mesh writer's bytes with NO_SYNC too. */
    const char *c = test_path("whole.ply");
    CHECK_OK(isosurf_write_mesh(c, &m, ISOSURF_MESH_FORMAT_AUTO, 0, &err), &err);
    CHECK_MSG(test_same_file(b, c), "isosurf_mesh_stream with NO_SYNC: not the whole-mesh bytes");

    const char *va = test_path("synced.nii"), *vb = test_path("unsynced.nii");
    unlink(va);
    CHECK_OK(isosurf_write_volume(va, &gyroid.view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err), &err);
    unlink(vb);
    CHECK_OK(isosurf_write_volume(vb, &gyroid.view, ISOSURF_VOLUME_FORMAT_AUTO,
                                  ISOSURF_WRITE_NO_SYNC, &err),
             &err);
    check_pages(checkable, va, vb, "isosurf_write_volume");

    isosurf_volume_data labels;
    CHECK_OK(isosurf_volume_data_alloc(&labels, ISOSURF_U8, 48, 48, 48, NULL, &err), &err);
    unsigned char *l = labels.data;
    for (size_t k = 0; k < 48; k++)
        for (size_t j = 0; j < 48; j++)
            for (size_t i = 0; i < 48; i++)
                l[(k * 48 + j) * 48 + i] = (unsigned char)(((i / 12) + (j / 12) + (k / 12)) % 3);
    isosurf_label_mesh lm;
    isosurf_label_options lo = {0};
    CHECK_OK(isosurf_extract_labels(&labels.view, &lo, &lm, &err), &err);
    unlink(a);
    CHECK_OK(isosurf_write_label_mesh(a, &lm, ISOSURF_MESH_FORMAT_AUTO, 0, &err), &err);
    unlink(b);
    CHECK_OK(isosurf_write_label_mesh(b, &lm, ISOSURF_MESH_FORMAT_AUTO, ISOSURF_WRITE_NO_SYNC,
                                      &err),
             &err);
    check_pages(checkable, a, b, "isosurf_write_label_mesh");

    isosurf_label_mesh_free(&lm);
    isosurf_volume_data_free(&labels);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&gyroid);
    return test_finish("test_write_sync");
}
