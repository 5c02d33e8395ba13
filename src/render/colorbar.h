/* colorbar.h - colouring by a vertex attribute (colorbar.c) for render.c. */
#ifndef ISOSURF_COLORBAR_H
#define ISOSURF_COLORBAR_H

#include "common.h"

/* The colour of t in [0, 1] (clamped; NaN grey), channels in [0, 1]. */
void isosurf__colormap(double t, double rgb[3]);

/* Attribute `name` of the mesh as one float a vertex (a vector's length),
 * from `a`, and its finite range (0, 0 when none is finite). Errors:
 * INVALID_ARGUMENT (no such attribute; the message lists the mesh's),
 * NO_MEMORY. */
isosurf_status isosurf__attribute_scalars(const isosurf_mesh *m, const char *name,
                                         const isosurf_allocator *a, float **out, double *lo,
                                         double *hi, isosurf_error *err);

/* The pixels at the right of an image `width` wide that the bar takes. */
int isosurf__colorbar_width(int width);

/* The colour bar in the image's columns x0.. : the map from lo (bottom)
 * to hi (top), each end's value written beside it. */
void isosurf__colorbar_draw(isosurf_image *img, int x0, double lo, double hi);

#endif /* ISOSURF_COLORBAR_H */
