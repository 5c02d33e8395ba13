/* dl_symbols.c - see dl_symbols.h. */
#include "dl_symbols.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <threads.h>

int isosurf__dl_take(void *lib, const char *soname, const char *name, void *slot, char *why,
                     size_t why_size)
{
    void *f = dlsym(lib, name);
    if (!f)
        snprintf(why, why_size, "%s has no %s", soname, name);
    else
        *(void **)slot = f;
    return f != NULL;
}

static once_flag hdf_once = ONCE_FLAG_INIT;
static mtx_t hdf_mutex;

static void hdf_init(void)
{
    if (mtx_init(&hdf_mutex, mtx_plain) != thrd_success)
        abort(); /* cannot happen for a plain mutex on Linux */
}

void isosurf__hdf_lock(void)
{
    call_once(&hdf_once, hdf_init);
    mtx_lock(&hdf_mutex);
}

void isosurf__hdf_unlock(void)
{
    mtx_unlock(&hdf_mutex);
}
