/*
 * orientation.c - the one check every reader's direction matrix passes
 * before it reaches an isosurf_volume_data (see isosurf_read_volume):
 * finite, nonzero columns, normalised, and a determinant away from zero so
 * that isosurf_mesh_to_world can invert it for the normals.
 */
#include "volume_formats.h"

#include <math.h>
#include <string.h>

/* A matrix of unit columns has |det| <= 1; below this it is as good as
 * singular (axes within about 0.06 degrees of a plane). */
#define ORIENT_MIN_DET 1e-6

isosurf_status isosurf__vol_orient(const char *path, const char *field, isosurf_vol_layout *L,
                                  int space, const double col[3][3], int spacing_from_norms,
                                  isosurf_error *err)
{
    double d[3][3];
    for (int a = 0; a < 3; a++) {
        const double *c = col[a];
        double n = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        ISOSURF_RETURN_IF(!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]) || !isfinite(n),
                          err, ISOSURF_ERR_FORMAT,
                          "%s: %s: the direction of axis %d (%g, %g, %g) is not finite", path,
                          field, a, c[0], c[1], c[2]);
        ISOSURF_RETURN_IF(!(n > 0), err, ISOSURF_ERR_FORMAT,
                          "%s: %s: the direction of axis %d is the zero vector", path, field, a);
        for (int r = 0; r < 3; r++)
            d[r][a] = c[r] / n;
        if (spacing_from_norms)
            L->spacing[a] = n;
    }
    double det = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
                 d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                 d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
    ISOSURF_RETURN_IF(!(fabs(det) > ORIENT_MIN_DET), err, ISOSURF_ERR_FORMAT,
                      "%s: %s: the direction matrix is singular (determinant %g of the "
                      "normalised axes)",
                      path, field, det);
    memcpy(L->direction, d, sizeof d);
    L->space = space;
    return ISOSURF_OK;
}

void isosurf__vol_direct(const isosurf_vol_layout *L, const double v[3], double out[3])
{
    for (int r = 0; r < 3; r++)
        out[r] = L->space ? L->direction[r][0] * v[0] + L->direction[r][1] * v[1] +
                                L->direction[r][2] * v[2]
                          : v[r];
}
