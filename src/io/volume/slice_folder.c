/*
 * slice_folder.c - lists a folder of slice files in natural order (see
 * slice_folder.h). POSIX opendir/readdir; the order never depends on the
 * order readdir returns.
 */
#include "slice_folder.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

int isosurf__is_directory(const char *path)
{
    struct stat st;
    return path && stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int natural_order(const char *a, const char *b)
{
    while (*a && *b) {
        if (is_digit(*a) && is_digit(*b)) {
            while (*a == '0' && is_digit(a[1]))
                a++;
            while (*b == '0' && is_digit(b[1]))
                b++;
            size_t na = 0, nb = 0;
            while (is_digit(a[na]))
                na++;
            while (is_digit(b[nb]))
                nb++;
            if (na != nb)
                return na < nb ? -1 : 1;
            int c = memcmp(a, b, na);
            if (c)
                return c < 0 ? -1 : 1;
            a += na;
            b += nb;
            continue;
        }
        if (*a != *b)
            return (unsigned char)*a < (unsigned char)*b ? -1 : 1;
        a++;
        b++;
    }
    return *a ? 1 : *b ? -1 : 0;
}

int isosurf__natural_compare(const char *a, const char *b)
{
    int c = natural_order(a, b);
    return c ? c : strcmp(a, b);
}

static int compare_paths(const void *x, const void *y)
{
    const char *a = *(const char *const *)x, *b = *(const char *const *)y;
    const char *sa = strrchr(a, '/'), *sb = strrchr(b, '/');
    return isosurf__natural_compare(sa ? sa + 1 : a, sb ? sb + 1 : b);
}

void isosurf__slice_list_free(isosurf_slice_list *list)
{
    if (!list)
        return;
    for (size_t i = 0; i < list->count; i++)
        isosurf__free(&list->allocator, list->paths[i]);
    isosurf__free(&list->allocator, list->paths);
    memset(list, 0, sizeof *list);
}

/* Appends "folder/name" to the list, growing it by doubling. */
static isosurf_status add_path(isosurf_slice_list *l, size_t *cap, const char *folder,
                               const char *name, isosurf_error *err)
{
    if (l->count == *cap) {
        size_t n = *cap ? *cap * 2 : 64;
        char **p = isosurf__alloc(&l->allocator, n * sizeof *p);
        ISOSURF_RETURN_IF(!p, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory listing the folder",
                          folder);
        if (l->count)
            memcpy(p, l->paths, l->count * sizeof *p);
        isosurf__free(&l->allocator, l->paths);
        l->paths = p;
        *cap = n;
    }
    size_t len = strlen(folder) + 1 + strlen(name) + 1;
    char *s = isosurf__alloc(&l->allocator, len);
    ISOSURF_RETURN_IF(!s, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory listing the folder",
                      folder);
    size_t fl = strlen(folder);
    snprintf(s, len, "%s%s%s", folder, fl && folder[fl - 1] == '/' ? "" : "/", name);
    l->paths[l->count++] = s;
    return ISOSURF_OK;
}

isosurf_status isosurf__slice_folder_list(const char *folder, const isosurf_allocator *allocator,
                                         isosurf_slice_list *out, isosurf_error *err)
{
    memset(out, 0, sizeof *out);
    out->allocator = isosurf__allocator_resolve(allocator);
    DIR *d = opendir(folder);
    ISOSURF_RETURN_IF(!d, err, ISOSURF_ERR_IO, "%s: cannot open the folder: %s", folder,
                      strerror(errno));
    size_t cap = 0;
    isosurf_status st = ISOSURF_OK;
    struct dirent *e;
    while (!st && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strcasecmp(e->d_name, "DICOMDIR") == 0)
            continue;
        if (out->count >= ISOSURF_SLICE_FOLDER_MAX) {
            st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "%s: more than %u files in the folder",
                              folder, ISOSURF_SLICE_FOLDER_MAX);
            break;
        }
        st = add_path(out, &cap, folder, e->d_name, err);
        if (st)
            break;
        struct stat sb;
        const char *entry = out->paths[out->count - 1];
        /* Subfolders are left out; a FIFO or device is refused, never
         * opened (it could block or never end). */
        if (stat(entry, &sb) != 0) {
            st = isosurf__fail(err, ISOSURF_ERR_IO, "%s: cannot read it: %s", entry,
                              strerror(errno));
        } else if (S_ISDIR(sb.st_mode)) {
            isosurf__free(&out->allocator, out->paths[--out->count]);
        } else if (!S_ISREG(sb.st_mode)) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                              "%s: not a regular file (%s): a slice folder holds only files",
                              entry, S_ISFIFO(sb.st_mode)   ? "a FIFO"
                                     : S_ISCHR(sb.st_mode) ? "a character device"
                                     : S_ISBLK(sb.st_mode) ? "a block device"
                                     : S_ISSOCK(sb.st_mode) ? "a socket"
                                                           : "a special file");
        }
    }
    closedir(d);
    if (!st && out->count == 0)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                          "%s: the folder has no slice files (hidden files, DICOMDIR and "
                          "subfolders are not read)",
                          folder);
    if (st) {
        isosurf__slice_list_free(out);
        return st;
    }
    qsort(out->paths, out->count, sizeof *out->paths, compare_paths);
    return ISOSURF_OK;
}
