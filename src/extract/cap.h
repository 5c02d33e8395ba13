/*
 * cap.h - closing mc and mc33 meshes at the grid's faces (cap.c).
 */
#ifndef ISOSURF_CAP_H
#define ISOSURF_CAP_H

#include "mc.h"

/* Appends the caps of `mesh`, extracted by mc or mc33 with context `c`
 * (c->topological tells which), replacing it by a mesh with the new
 * vertices after its own and the cap triangles after its own. */
isosurf_status isosurf__mc_cap_mesh(const mc_ctx *c, isosurf_mesh *mesh, const isosurf_allocator *a,
                           isosurf_error *err);

#endif /* ISOSURF_CAP_H */
