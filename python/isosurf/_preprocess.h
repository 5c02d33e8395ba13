/*
 * _preprocess.h - the volume pre-processing wrappers of the _isosurf
 * extension (_preprocess.c): isosurf_volume_gaussian and
 * isosurf_volume_fill_holes; their method table ends with a NULL entry.
 */
#ifndef ISOSURF_PY_PREPROCESS_H
#define ISOSURF_PY_PREPROCESS_H

#include "_common.h"

extern PyMethodDef py_preprocess_methods[];

#endif /* ISOSURF_PY_PREPROCESS_H */
