/* vtk_unstructured.c - legacy VTK UNSTRUCTURED_GRID files (placeholder). */
#include "unstructured_formats.h"

int isosurf__vtk_ugrid_sniff(const char *path) { (void)path; return 0; }

isosurf_status isosurf__vtk_ugrid_read(const char *path, isosurf_unstructured_data *out,
                                       isosurf_error *err)
{
    (void)out;
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED, "%s: legacy VTK unstructured grids are not read yet", path);
}
