/* msh.c - Gmsh .msh 4.1 (placeholder). */
#include "unstructured_formats.h"

isosurf_status isosurf__msh_read(const char *path, isosurf_unstructured_data *out,
                                 isosurf_error *err)
{
    (void)out;
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED, "%s: Gmsh files are not read yet", path);
}
