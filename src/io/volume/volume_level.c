/*
 * volume_level.c - isosurf_read_volume_level: the "isosurf level:=LEVEL"
 * key/value pair that isosurf_write_volume_level puts into a NRRD header
 * (`isosurf field` stores its field's natural level there). The header is
 * text up to the first empty line; only its first 64 KiB are looked at.
 */
#include "volume_formats.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LEVEL_HEADER_MAX ((size_t)64 << 10)

int isosurf_read_volume_level(const char *path, double *level)
{
    if (!path || !level)
        return 0;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    static const char key[] = "isosurf level:=";
    char line[512];
    size_t seen = 0;
    int found = 0, first = 1;
    while (!found && seen < LEVEL_HEADER_MAX && fgets(line, sizeof line, fp)) {
        size_t len = strlen(line);
        seen += len;
        if (first && strncmp(line, "NRRD000", 7) != 0)
            break; /* not a NRRD file */
        first = 0;
        if (line[0] == '\n' || line[0] == '\r')
            break; /* the end of the header */
        if (strncmp(line, key, sizeof key - 1) != 0)
            continue;
        char *end = NULL;
        double v = strtod(line + sizeof key - 1, &end);
        if (end != line + sizeof key - 1 && (*end == '\n' || *end == '\r' || !*end)) {
            *level = v;
            found = 1;
        }
        break;
    }
    fclose(fp);
    return found;
}
