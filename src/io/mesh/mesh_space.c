/*
 * mesh_space.c - the world convention a mesh file names, as Slicer writes
 * it and isosurf's writers write it (isosurf_mesh_space_tag): "SPACE=RAS"
 * or "SPACE=LPS" in an STL header or solid name, a PLY comment, an OBJ
 * comment. Files that name none read as ISOSURF_SPACE_UNKNOWN.
 */
#include "mesh_formats.h"

int isosurf__mesh_space_scan(const char *text, size_t len)
{
    static const char key[] = "SPACE=";
    const size_t k = sizeof key - 1;
    for (size_t i = 0; i + k + 3 <= len; i++) {
        if (memcmp(text + i, key, k) != 0)
            continue;
        const char *v = text + i + k;
        /* the value ends the token: "SPACE=RASX" names no convention */
        int ends = i + k + 3 == len || v[3] == ' ' || v[3] == '\t' || v[3] == '\r' ||
                   v[3] == '\n' || v[3] == '\0' || v[3] == ';' || v[3] == ',';
        if (ends && memcmp(v, "RAS", 3) == 0)
            return ISOSURF_SPACE_RAS;
        if (ends && memcmp(v, "LPS", 3) == 0)
            return ISOSURF_SPACE_LPS;
    }
    return ISOSURF_SPACE_UNKNOWN;
}
