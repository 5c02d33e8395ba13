/*
 * grid_geometry.c - whether a grid's world coordinates fit the mesh's float32
 * positions: finite, and distinct enough that no triangle collapses.
 *
 * A vertex lies on a grid edge, so its coordinates are bounded by the grid's
 * extent E = max|origin| + sum over axes of (n - 1) * spacing, whatever unit
 * direction the reader attaches. Three rules keep every vertex usable:
 *   E <= 1e30, so positions, areas and volumes stay finite;
 *   spacing >= 1e-18, so a triangle's area stays a normal number;
 *   spacing >= e * 2^-20 along each axis, e = |origin| + (n - 1) * spacing
 *   on that axis, so one step spans at least eight float32 ulps at the
 *   grid's far end and vertices inside an edge stay apart (for an
 *   axis-aligned grid; a rotation mixes axes afterwards).
 * A spacing of 0 counts as 1, as everywhere in the library.
 */
#include "common.h"

#include <math.h>
#include <stdio.h>

int isosurf__grid_geometry_problem(const size_t dims[3], const double spacing[3],
                                   const double origin[3], char *why, size_t why_size)
{
    double extent = 0, s[3];
    for (int a = 0; a < 3; a++)
        extent = fmax(extent, fabs(origin[a]));
    for (int a = 0; a < 3; a++) {
        s[a] = spacing[a] == 0 ? 1.0 : spacing[a];
        extent += (double)(dims[a] ? dims[a] - 1 : 0) * s[a];
    }
    if (!(extent <= ISOSURF_MAX_COORDINATE)) {
        /* Name the largest term: the field the file got wrong. */
        const char *field = "origin";
        int axis = 0;
        double worst = -1;
        for (int a = 0; a < 3; a++) {
            double step_term = (double)(dims[a] ? dims[a] - 1 : 0) * s[a];
            if (fabs(origin[a]) > worst)
                worst = fabs(origin[a]), field = "origin", axis = a;
            if (step_term > worst)
                worst = step_term, field = "spacing", axis = a;
        }
        double value = field[0] == 'o' ? origin[axis] : s[axis];
        snprintf(why, why_size,
                 "%s[%d] = %g puts world coordinates at %g, beyond %g (the mesh stores float32)",
                 field, axis, value, extent, ISOSURF_MAX_COORDINATE);
        return 1;
    }
    for (int a = 0; a < 3; a++) {
        if (dims[a] < 2)
            continue;
        if (s[a] < ISOSURF_MIN_SPACING) {
            snprintf(why, why_size,
                     "spacing[%d] = %g is below %g: triangles would have no area in float32", a,
                     s[a], ISOSURF_MIN_SPACING);
            return 1;
        }
        double axis_extent = fabs(origin[a]) + (double)(dims[a] - 1) * s[a];
        if (s[a] < ldexp(axis_extent, -20)) {
            snprintf(why, why_size,
                     "spacing[%d] = %g is too fine for coordinates as large as %g: vertices would "
                     "not be distinct in float32 (move the origin nearer 0)",
                     a, s[a], axis_extent);
            return 1;
        }
    }
    return 0;
}
