/* outputs.c - pending output files, renamed into place together (outputs.h). */
#include "outputs.h"

#include "args.h"
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct pending_file {
    char *final, *pending;
} pending_file;

static pending_file *files;
static size_t file_count, file_cap;

static char *copy(const char *s)
{
    size_t n = strlen(s) + 1;
    char *c = malloc(n);
    return c ? memcpy(c, s, n) : NULL;
}

/* The folder part of `path` ("." for a bare name), in buf. */
static const char *folder_of(const char *path, char *buf, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return ".";
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    if (n >= size)
        n = size - 1;
    memcpy(buf, path, n);
    buf[n] = '\0';
    return buf;
}

int cli_output_check_folder(const char *final)
{
    struct stat st;
    if (stat(final, &st) == 0 && !S_ISREG(st.st_mode))
        return 0; /* a FIFO, device or folder: the writer says what it makes of it */
    char buf[4096];
    const char *dir = folder_of(final, buf, sizeof buf);
    if (stat(dir, &st) != 0)
        return cli_fail("%s: cannot create: %s", final, strerror(errno));
    if (!S_ISDIR(st.st_mode))
        return cli_fail("%s: cannot create: %s is not a folder", final, dir);
    if (access(dir, W_OK | X_OK) != 0)
        return cli_fail("%s: cannot create: %s", final, strerror(errno));
    return 0;
}

const char *cli_output_pending(const char *final)
{
    struct stat st;
    if (stat(final, &st) == 0 && !S_ISREG(st.st_mode))
        return final;
    if (file_count == file_cap) {
        size_t cap = file_cap ? 2 * file_cap : 8;
        pending_file *p = realloc(files, cap * sizeof *p);
        if (!p) {
            cli_fail("%s: out of memory", final);
            return NULL;
        }
        files = p;
        file_cap = cap;
    }
    /* ".NAME.tmp-PID-N" beside it: the writer makes it (atomically, as any
     * output), so it exists only once complete. */
    const char *slash = strrchr(final, '/');
    size_t dir_len = slash ? (size_t)(slash - final) + 1 : 0;
    size_t size = strlen(final) + 48;
    char *pending = malloc(size);
    char *final_copy = copy(final);
    if (!pending || !final_copy) {
        free(pending);
        free(final_copy);
        cli_fail("%s: out of memory", final);
        return NULL;
    }
    for (unsigned n = (unsigned)file_count;; n++) {
        snprintf(pending, size, "%.*s.%s.tmp-%ld-%u", (int)dir_len, final, final + dir_len,
                 (long)getpid(), n);
        if (lstat(pending, &st) != 0)
            break;
    }
    files[file_count++] = (pending_file){final_copy, pending};
    return pending;
}

static void forget_all(int remove_files)
{
    for (size_t i = 0; i < file_count; i++) {
        if (remove_files)
            unlink(files[i].pending);
        free(files[i].final);
        free(files[i].pending);
    }
    free(files);
    files = NULL;
    file_count = file_cap = 0;
}

int cli_outputs_finish(int rc)
{
    for (size_t i = 0; rc == 0 && i < file_count; i++) {
        struct stat st;
        /* A name whose writer was never reached has no file. */
        if (lstat(files[i].pending, &st) != 0)
            continue;
        if (rename(files[i].pending, files[i].final) != 0)
            rc = cli_fail("%s: write failed: %s", files[i].final, strerror(errno));
    }
    forget_all(1);
    return rc;
}

void cli_outputs_remove_pending_now(void)
{
    for (size_t i = 0; i < file_count; i++)
        unlink(files[i].pending);
}

const char *cli_outputs_final_names(const char *message, char *buf, size_t size)
{
    snprintf(buf, size, "%s", message);
    for (size_t i = 0; i < file_count; i++) {
        char *at;
        size_t pl = strlen(files[i].pending), fl = strlen(files[i].final);
        while ((at = strstr(buf, files[i].pending)) != NULL) {
            size_t tail = strlen(at + pl) + 1;
            if ((size_t)(at - buf) + fl + tail > size)
                break;
            memmove(at + fl, at + pl, tail);
            memcpy(at, files[i].final, fl);
        }
    }
    return buf;
}
