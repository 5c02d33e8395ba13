/*
 * _common.h - what the wrappers of the _isosurf extension share (_common.c).
 *
 * numpy's C API is a table of pointers that import_array() fills once per
 * extension; every file of the extension includes numpy through this header
 * so that they all use the one table (PY_ARRAY_UNIQUE_SYMBOL), and only
 * _isosurf.c, which calls import_array(), defines it.
 */
#ifndef ISOSURF_PY_COMMON_H
#define ISOSURF_PY_COMMON_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL isosurf_py_array_api
#ifndef ISOSURF_PY_IMPORTS_ARRAY
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include "isosurf.h"

/* Raises the Python exception that fits a library status (bad files and
 * arguments ValueError, I/O OSError, memory MemoryError); returns NULL. */
PyObject *py_raise_status(const isosurf_error *err);

/* The destructor of an "isosurf.volume" capsule over a heap isosurf_volume_data. */
void py_volume_capsule_free(PyObject *capsule);

/* A numpy array over `data` (not copied) that keeps `owner` alive. Steals
 * nothing; returns a new reference or NULL. */
PyObject *py_array_over(void *data, int nd, npy_intp *shape, npy_intp *strides, int type,
                        PyObject *owner);

/* (positions, indices, normals or None) over a heap mesh, which the returned
 * arrays then own. On failure the mesh is freed. */
PyObject *py_mesh_to_arrays(isosurf_mesh *mesh);

/* An empty heap mesh for a call to fill, or NULL with MemoryError set. */
isosurf_mesh *py_new_mesh(void);

/* The end of a call that filled the heap mesh `mesh` (status `st`): its
 * arrays, or the error after freeing the struct. */
PyObject *py_mesh_result(isosurf_mesh *mesh, isosurf_status st, const isosurf_error *err);

/* 1 if `threads` is a valid thread count (0: all cores), else 0 with a
 * ValueError set. */
int py_threads_ok(int threads);

/* A view of a 3-D numpy array (volume[z, y, x]) without copying; 0 with an
 * exception set if the array cannot be one. */
int py_view_of(PyObject *obj, isosurf_volume *v);

/* Three floats from a sequence named `name` in the error; 0 with an exception. */
int py_read_triple(PyObject *seq, double out[3], const char *name);

/* A mesh view of C-contiguous (V, 3) float32 and (F, 3) uint32 arrays (and
 * optional (V, 3) float32 normals, or Py_None); 0 with an exception. */
int py_mesh_view(PyObject *pos_obj, PyObject *idx_obj, PyObject *nrm_obj, isosurf_mesh *m);

/* A Python progress callable for a library call made with the GIL released:
 * give py_progress_call and &p as the options' progress / progress_user
 * (the library calls it from the calling thread). The callable gets the
 * fraction done (0..1); a true result cancels, and so does an exception,
 * which stays set (failed = 1) for the caller to raise after the call. */
typedef struct py_progress {
    PyObject *fn; /* NULL or Py_None: no callback */
    int failed;   /* the callable raised */
} py_progress;
int py_progress_call(void *user, double fraction);
/* py_progress_call when p has a callable, else NULL (no callback at all). */
isosurf_progress_fn py_progress_fn(const py_progress *p);
/* 1 if `obj` is None or callable, else 0 with a TypeError. */
int py_progress_ok(PyObject *obj);

#endif /* ISOSURF_PY_COMMON_H */
