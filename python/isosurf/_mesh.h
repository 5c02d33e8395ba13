/*
 * _mesh.h - the mesh wrappers of the _isosurf extension (_mesh.c): their
 * entries in the module's method table, ended by a NULL entry.
 */
#ifndef ISOSURF_PY_MESH_H
#define ISOSURF_PY_MESH_H

#include "_common.h"

extern PyMethodDef py_mesh_methods[];

#endif /* ISOSURF_PY_MESH_H */
