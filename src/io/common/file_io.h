/*
 * file_io.h - file plumbing shared by the readers and writers in src/io:
 * whole-file reads with a size cap, and atomic output (write a temporary file
 * in the target folder, rename over the target only when everything worked).
 */
#ifndef ISOSURF_FILE_IO_H
#define ISOSURF_FILE_IO_H

#include "common.h"

#include <stdio.h>

/* An output file being written under a temporary name. */
typedef struct isosurf_atomic_file {
    FILE *fp;
    char *final_path; /* malloc'ed copies */
    char *tmp_path;   /* the temporary's name (O_TMPFILE: the name it is linked to at commit) */
    int unnamed;      /* an O_TMPFILE: no name until the commit links it */
    int failed;       /* a write failed; commit will refuse */
    int direct;       /* the target is a device or FIFO, written in place */
    int no_sync;      /* ISOSURF_WRITE_NO_SYNC: the commit does not wait for the disk */
    uint64_t written;    /* bytes handed to fp */
    uint64_t writeback;  /* bytes before this offset have been sent to the disk */
} isosurf_atomic_file;

/* Creates the output's temporary file in the folder of `path`: where the
 * file system takes O_TMPFILE, an unnamed one (a process that dies before
 * the commit leaves nothing behind), linked at the commit as
 * "<dir>/.<name>.tmpXXXXXX" and renamed at once; else that name itself. A
 * `path` that exists and is neither a regular file nor a folder (/dev/null,
 * /dev/full, /dev/stdout, a FIFO) is written in place instead: renaming over
 * a device node would replace it. `flags`: the writer's ISOSURF_WRITE_*, of
 * which the file honours ISOSURF_WRITE_NO_SYNC (no early writeback, no
 * fsync at the commit). */
isosurf_status isosurf__atomic_open(isosurf_atomic_file *f, const char *path, unsigned flags,
                                   isosurf_error *err);
/* Writes bytes; on failure records it, and returns ISOSURF_ERR_IO naming the
 * final path. */
isosurf_status isosurf__atomic_write(isosurf_atomic_file *f, const void *data, size_t size,
                                    isosurf_error *err);
/* printf into the file (same error handling as isosurf__atomic_write). */
isosurf_status isosurf__atomic_printf(isosurf_atomic_file *f, isosurf_error *err, const char *fmt,
                                     ...) ISOSURF_PRINTF(3, 4);
/* Flushes, syncs (unless ISOSURF_WRITE_NO_SYNC was among the open's
 * flags), closes and renames onto the final path. On any failure
 * the temporary file is removed, the final path is untouched, and IO is
 * returned. The struct is released either way. */
isosurf_status isosurf__atomic_commit(isosurf_atomic_file *f, isosurf_error *err);
/* Closes and removes the temporary file; the final path is untouched. */
void isosurf__atomic_abort(isosurf_atomic_file *f);

/* Reads a whole file (at most max_size bytes, else TOO_LARGE) into memory
 * allocated with `allocator`. */
isosurf_status isosurf__read_file(const char *path, size_t max_size,
                                 const isosurf_allocator *allocator, void **data, size_t *size,
                                 isosurf_error *err);

#endif /* ISOSURF_FILE_IO_H */
