/* error.c - status names and the caller-owned error record. */
#include "common.h"

#include <stdio.h>
#include <string.h>

const char *isosurf_version(void) { return ISOSURF_VERSION_STRING; }

const char *isosurf_status_name(isosurf_status status)
{
    switch (status) {
    case ISOSURF_OK: return "ok";
    case ISOSURF_ERR_INVALID_ARGUMENT: return "invalid argument";
    case ISOSURF_ERR_NO_MEMORY: return "out of memory";
    case ISOSURF_ERR_IO: return "i/o error";
    case ISOSURF_ERR_FORMAT: return "format error";
    case ISOSURF_ERR_UNSUPPORTED: return "unsupported";
    case ISOSURF_ERR_TOO_LARGE: return "too large";
    case ISOSURF_ERR_CANCELLED: return "cancelled";
    }
    return "unknown status";
}

void isosurf__error_clear(isosurf_error *err)
{
    if (err) {
        err->status = ISOSURF_OK;
        err->message[0] = '\0';
    }
}

isosurf_status isosurf__fail(isosurf_error *err, isosurf_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}
