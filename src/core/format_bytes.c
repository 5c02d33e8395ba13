/* format_bytes.c - byte counts in binary units for messages
 * (isosurf_format_bytes). */
#include "common.h"

#include <stdio.h>

const char *isosurf_format_bytes(size_t bytes, char buf[32])
{
    static const char *const unit[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = (double)bytes;
    int u = 0;
    while (v >= 1024.0 && u < 6) {
        v /= 1024.0;
        u++;
    }
    if (u == 0)
        snprintf(buf, 32, "%zu bytes", bytes);
    else
        snprintf(buf, 32, "%.1f %s", v, unit[u]);
    return buf;
}
