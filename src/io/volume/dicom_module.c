/*
 * dicom_module.c - isosurf__dicom_read_header and _read_pixels
 * (dicom_adapter.h) through libisosurf_dicom.so, the module that holds
 * dicom_adapter.cpp and links DCMTK, loaded on the first call.
 *
 * The module is the first of: $ISOSURF_DICOM_MODULE; libisosurf_dicom.so
 * in the folder of the running program (/proc/self/exe); the installed
 * module relative to that folder (ISOSURF_DICOM_MODULE_RELATIVE, e.g.
 * ../lib/isosurf/libisosurf_dicom.so for an installed CLI); the path the
 * build gave it (ISOSURF_DICOM_MODULE_PATH); the installed module at the
 * configured prefix (ISOSURF_DICOM_MODULE_INSTALLED, for other programs
 * linking an installed libisosurf). The three after $ISOSURF_DICOM_MODULE
 * count only where the file exists. A module that does not load
 * makes every DICOM read UNSUPPORTED, with the reason. Builds that link
 * dicom_adapter.cpp into the program instead (the fuzz targets, for their
 * coverage) define ISOSURF_DICOM_STATIC.
 */
#define _GNU_SOURCE /* readlink */
#include "dicom_adapter.h"

#ifdef ISOSURF_HAVE_DICOM

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>
#include <unistd.h>

#define MODULE_FILE "libisosurf_dicom.so"

static once_flag load_once = ONCE_FLAG_INIT;
static const isosurf_dicom_module_api *module_api;
static char load_error[512];

#ifndef ISOSURF_DICOM_STATIC
#include <dlfcn.h>

/* `name` in the folder of the running program, or "" when /proc says
 * nothing. */
static void beside_program(char *path, size_t size, const char *name)
{
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    path[0] = '\0';
    if (n <= 0)
        return;
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash)
        return;
    slash[1] = '\0';
    snprintf(path, size, "%s%s", exe, name);
}

/* Opens `path` and takes its table; 1 on success, else the reason in
 * load_error. */
static int try_load(const char *path)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *why = dlerror();
        snprintf(load_error, sizeof load_error, "%s", why ? why : path);
        return 0;
    }
    const isosurf_dicom_module_api *(*get)(void) = NULL;
    *(void **)&get = dlsym(h, ISOSURF_DICOM_MODULE_SYMBOL);
    const isosurf_dicom_module_api *api = get ? get() : NULL;
    if (!api || api->version != ISOSURF_DICOM_MODULE_VERSION ||
        api->header_size != sizeof(isosurf_dicom_header)) {
        snprintf(load_error, sizeof load_error, "%s: not a DICOM module of this isosurf", path);
        dlclose(h);
        return 0;
    }
    module_api = api; /* kept loaded for the rest of the process */
    return 1;
}

#endif

static void load_module(void)
{
#ifdef ISOSURF_DICOM_STATIC
    module_api = isosurf_dicom_module();
#else
    const char *env = getenv("ISOSURF_DICOM_MODULE");
    if (env && *env) {
        try_load(env); /* named: no other is tried */
        return;
    }
    char path[4200];
    beside_program(path, sizeof path, MODULE_FILE);
    if (path[0] && access(path, F_OK) == 0 && try_load(path))
        return;
#ifdef ISOSURF_DICOM_MODULE_RELATIVE
    beside_program(path, sizeof path, ISOSURF_DICOM_MODULE_RELATIVE);
    if (path[0] && access(path, F_OK) == 0 && try_load(path))
        return;
#endif
#ifdef ISOSURF_DICOM_MODULE_INSTALLED
    if (access(ISOSURF_DICOM_MODULE_PATH, F_OK) != 0 &&
        access(ISOSURF_DICOM_MODULE_INSTALLED, F_OK) == 0 && try_load(ISOSURF_DICOM_MODULE_INSTALLED))
        return;
#endif
    try_load(ISOSURF_DICOM_MODULE_PATH);
#endif
}

static const isosurf_dicom_module_api *module(char *msg, size_t msg_size)
{
    call_once(&load_once, load_module);
    if (!module_api && msg && msg_size)
        snprintf(msg, msg_size, "DICOM support did not load (%s)", load_error);
    return module_api;
}

int isosurf__dicom_module_loaded(void)
{
    return module_api != NULL;
}

isosurf_status isosurf__dicom_read_header(const char *path, isosurf_dicom_header *header,
                                         char *msg, size_t msg_size)
{
    const isosurf_dicom_module_api *api = module(msg, msg_size);
    return api ? api->read_header(path, header, msg, msg_size) : ISOSURF_ERR_UNSUPPORTED;
}

isosurf_status isosurf__dicom_read_pixels(const char *path, void *dst, size_t dst_size, char *msg,
                                         size_t msg_size)
{
    const isosurf_dicom_module_api *api = module(msg, msg_size);
    return api ? api->read_pixels(path, dst, dst_size, msg, msg_size) : ISOSURF_ERR_UNSUPPORTED;
}

#endif /* ISOSURF_HAVE_DICOM */
