/*
 * _unstructured.h - the wrappers of the unstructured grid API
 * (isosurf_extract_unstructured, isosurf_read_unstructured) in the _isosurf
 * extension: flat buffers in, bytes out, so that the numpy side (shapes,
 * dtypes, meshio's cell blocks) stays in __init__.py.
 */
#ifndef ISOSURF_PY_UNSTRUCTURED_H
#define ISOSURF_PY_UNSTRUCTURED_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>

PyObject *py_extract_unstructured(PyObject *self, PyObject *args);
PyObject *py_read_unstructured(PyObject *self, PyObject *args);

#define PY_UNSTRUCTURED_METHODS                                                                    \
    {"extract_unstructured", py_extract_unstructured, METH_VARARGS,                                \
     "extract_unstructured(points, types, offsets, connectivity, values, level, invert, "          \
     "threads, normals) -> (positions, indices, normals or None) as bytes"},                       \
    {                                                                                              \
        "read_unstructured", py_read_unstructured, METH_VARARGS,                                   \
            "read_unstructured(path) -> (points, types, offsets, connectivity, format, arrays)"    \
    }

#endif /* ISOSURF_PY_UNSTRUCTURED_H */
