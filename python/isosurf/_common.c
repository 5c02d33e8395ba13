/*
 * _common.c - what the wrappers of the _isosurf extension share: library
 * statuses as Python exceptions, numpy arrays over library buffers (owned
 * through capsules), and views of numpy arrays as library volumes and meshes.
 */
#include "_common.h"

#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Errors                                                                    */
/* ------------------------------------------------------------------------ */

/* Raises the Python exception that fits a library status, with its message:
 * bad files and arguments are ValueError, I/O is OSError. */
PyObject *py_raise_status(const isosurf_error *err)
{
    PyObject *type = PyExc_ValueError;
    switch (err->status) {
    case ISOSURF_ERR_IO:
        type = PyExc_OSError;
        break;
    case ISOSURF_ERR_NO_MEMORY:
        type = PyExc_MemoryError;
        break;
    case ISOSURF_ERR_UNSUPPORTED:
        type = PyExc_ValueError;
        break;
    default:
        break;
    }
    PyErr_SetString(type, err->message[0] ? err->message : isosurf_status_name(err->status));
    return NULL;
}

/* ------------------------------------------------------------------------ */
/* Ownership: capsules that free library objects                             */
/* ------------------------------------------------------------------------ */

static void mesh_capsule_free(PyObject *capsule)
{
    isosurf_mesh *mesh = PyCapsule_GetPointer(capsule, "isosurf.mesh");
    isosurf_mesh_free(mesh);
    free(mesh);
}

void py_volume_capsule_free(PyObject *capsule)
{
    isosurf_volume_data *vol = PyCapsule_GetPointer(capsule, "isosurf.volume");
    isosurf_volume_data_free(vol);
    free(vol);
}

/* A numpy array over `data` (not copied) that keeps `owner` alive. Steals
 * nothing; returns a new reference or NULL. */
PyObject *py_array_over(void *data, int nd, npy_intp *shape, npy_intp *strides, int type,
                        PyObject *owner)
{
    PyObject *arr =
        PyArray_New(&PyArray_Type, nd, shape, type, strides, data, 0, NPY_ARRAY_CARRAY, NULL);
    if (!arr)
        return NULL;
    Py_INCREF(owner);
    if (PyArray_SetBaseObject((PyArrayObject *)arr, owner) < 0) {
        Py_DECREF(arr);
        return NULL;
    }
    return arr;
}

/* (positions, indices, normals or None) over a heap mesh, which the returned
 * arrays then own. On failure the mesh is freed. */
PyObject *py_mesh_to_arrays(isosurf_mesh *mesh)
{
    npy_intp vshape[2] = {(npy_intp)mesh->vertex_count, 3};
    npy_intp fshape[2] = {(npy_intp)mesh->triangle_count, 3};
    if (mesh->vertex_count == 0 || !mesh->positions) {
        /* Nothing to share: plain empty arrays (the library may hand back
         * NULL buffers for an empty mesh). */
        int had_normals = mesh->normals != NULL;
        isosurf_mesh_free(mesh);
        free(mesh);
        vshape[0] = 0;
        fshape[0] = 0;
        PyObject *p = PyArray_ZEROS(2, vshape, NPY_FLOAT32, 0);
        PyObject *f = PyArray_ZEROS(2, fshape, NPY_UINT32, 0);
        PyObject *n = had_normals ? PyArray_ZEROS(2, vshape, NPY_FLOAT32, 0) : Py_NewRef(Py_None);
        if (!p || !f || !n) {
            Py_XDECREF(p);
            Py_XDECREF(f);
            Py_XDECREF(n);
            return NULL;
        }
        return Py_BuildValue("(NNN)", p, f, n);
    }
    PyObject *owner = PyCapsule_New(mesh, "isosurf.mesh", mesh_capsule_free);
    if (!owner) {
        isosurf_mesh_free(mesh);
        free(mesh);
        return NULL;
    }
    PyObject *p = py_array_over(mesh->positions, 2, vshape, NULL, NPY_FLOAT32, owner);
    PyObject *f = mesh->triangle_count && mesh->indices
                      ? py_array_over(mesh->indices, 2, fshape, NULL, NPY_UINT32, owner)
                      : PyArray_ZEROS(2, fshape, NPY_UINT32, 0);
    PyObject *n = mesh->normals ? py_array_over(mesh->normals, 2, vshape, NULL, NPY_FLOAT32, owner)
                                : Py_NewRef(Py_None);
    Py_DECREF(owner);
    if (!p || !f || !n) {
        Py_XDECREF(p);
        Py_XDECREF(f);
        Py_XDECREF(n);
        return NULL;
    }
    return Py_BuildValue("(NNN)", p, f, n);
}

/* An empty heap mesh for a call to fill (py_mesh_result hands it on), or NULL
 * with MemoryError set. */
isosurf_mesh *py_new_mesh(void)
{
    isosurf_mesh *mesh = calloc(1, sizeof *mesh);
    if (!mesh)
        PyErr_NoMemory();
    return mesh;
}

/* The end of a call that filled the heap mesh `mesh` (status `st`): its
 * arrays, or the error after freeing the struct (the library has already
 * freed the mesh's buffers on failure). */
PyObject *py_mesh_result(isosurf_mesh *mesh, isosurf_status st, const isosurf_error *err)
{
    if (st != ISOSURF_OK) {
        free(mesh);
        return py_raise_status(err);
    }
    return py_mesh_to_arrays(mesh);
}

int py_progress_call(void *user, double fraction)
{
    py_progress *p = user;
    if (!p || !p->fn || p->fn == Py_None || p->failed)
        return p && p->failed;
    PyGILState_STATE g = PyGILState_Ensure();
    PyObject *r = PyObject_CallFunction(p->fn, "d", fraction);
    int cancel = 1;
    if (!r) {
        p->failed = 1; /* the exception stays set for the caller */
    } else {
        cancel = PyObject_IsTrue(r);
        Py_DECREF(r);
        if (cancel < 0) {
            p->failed = 1;
            cancel = 1;
        }
    }
    PyGILState_Release(g);
    return cancel;
}

isosurf_progress_fn py_progress_fn(const py_progress *p)
{
    return p->fn && p->fn != Py_None ? py_progress_call : NULL;
}

int py_progress_ok(PyObject *obj)
{
    if (!obj || obj == Py_None || PyCallable_Check(obj))
        return 1;
    PyErr_SetString(PyExc_TypeError, "progress must be a callable (fraction) -> bool, or None");
    return 0;
}

/* 1 if `threads` is a valid thread count (0: all cores), else 0 with a
 * ValueError set. */
int py_threads_ok(int threads)
{
    if (threads >= 0 && threads <= ISOSURF_MAX_THREADS)
        return 1;
    PyErr_Format(PyExc_ValueError, "threads must be in 0..%d (0: all cores), got %d",
                 ISOSURF_MAX_THREADS, threads);
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Volumes                                                                   */
/* ------------------------------------------------------------------------ */

/* The library dtype of a numpy dtype; 0 and a TypeError if unsupported.
 * numpy's bool is one byte holding 0 or 1, so it is read as u8. */
static int dtype_of(PyArrayObject *arr, isosurf_dtype *out)
{
    PyArray_Descr *d = PyArray_DESCR(arr);
    if (PyArray_ISBYTESWAPPED(arr)) {
        PyErr_Format(PyExc_TypeError,
                     "volume: byte-swapped dtype %R is not supported; use "
                     "volume.astype(volume.dtype.newbyteorder('='))",
                     (PyObject *)d);
        return 0;
    }
    switch (d->type_num) {
    case NPY_BOOL:
    case NPY_UINT8:
        *out = ISOSURF_U8;
        return 1;
    case NPY_INT8:
        *out = ISOSURF_I8;
        return 1;
    case NPY_UINT16:
        *out = ISOSURF_U16;
        return 1;
    case NPY_INT16:
        *out = ISOSURF_I16;
        return 1;
    case NPY_FLOAT32:
        *out = ISOSURF_F32;
        return 1;
    case NPY_FLOAT64:
        *out = ISOSURF_F64;
        return 1;
    default:
        break;
    }
    /* int, long and long long may each be the 32-bit type: go by size. */
    if (PyTypeNum_ISINTEGER(d->type_num) && d->elsize == 4) {
        *out = PyTypeNum_ISUNSIGNED(d->type_num) ? ISOSURF_U32 : ISOSURF_I32;
        return 1;
    }
    PyErr_Format(PyExc_TypeError,
                 "volume: dtype %R is not supported (uint8, int8, uint16, int16, uint32, "
                 "int32, float32, float64 or bool); convert it with volume.astype(...)",
                 (PyObject *)d);
    return 0;
}

/* Fills a view of a 3-D numpy array (volume[z, y, x]) without copying. */
int py_view_of(PyObject *obj, isosurf_volume *v)
{
    if (!PyArray_Check(obj)) {
        PyErr_SetString(PyExc_TypeError, "volume: expected a numpy array");
        return 0;
    }
    PyArrayObject *arr = (PyArrayObject *)obj;
    if (PyArray_NDIM(arr) != 3) {
        PyErr_Format(PyExc_ValueError, "volume: expected a 3-D array, got %d dimensions",
                     PyArray_NDIM(arr));
        return 0;
    }
    if (!PyArray_ISALIGNED(arr)) {
        PyErr_SetString(PyExc_ValueError, "volume: array is not aligned");
        return 0;
    }
    memset(v, 0, sizeof *v);
    if (!dtype_of(arr, &v->dtype))
        return 0;
    npy_intp *shape = PyArray_SHAPE(arr), *st = PyArray_STRIDES(arr);
    for (int a = 0; a < 3; a++) {
        if (shape[a] < 1) {
            PyErr_SetString(PyExc_ValueError, "volume: every axis must have at least one sample");
            return 0;
        }
        /* Library axis a is numpy axis 2 - a. A stride of an axis of length 1
         * is never used; give it the sample size so that all-zero strides
         * (which mean "contiguous" to the library) cannot arise by accident. */
        ptrdiff_t s = (ptrdiff_t)st[2 - a];
        if (shape[2 - a] == 1)
            s = (ptrdiff_t)PyArray_ITEMSIZE(arr);
        else if (s == 0) {
            PyErr_SetString(PyExc_ValueError,
                            "volume: zero stride (a broadcast array); pass a copy");
            return 0;
        }
        v->dims[a] = (size_t)shape[2 - a];
        v->strides[a] = s;
        v->spacing[a] = 1.0;
    }
    v->data = PyArray_DATA(arr);
    v->value_scale = 1.0;
    return 1;
}

int py_read_triple(PyObject *seq, double out[3], const char *name)
{
    PyObject *fast = PySequence_Fast(seq, name);
    if (!fast)
        return 0;
    if (PySequence_Fast_GET_SIZE(fast) != 3) {
        Py_DECREF(fast);
        PyErr_Format(PyExc_ValueError, "%s must have three values", name);
        return 0;
    }
    for (int i = 0; i < 3; i++) {
        out[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(fast, i));
        if (out[i] == -1.0 && PyErr_Occurred()) {
            Py_DECREF(fast);
            return 0;
        }
    }
    Py_DECREF(fast);
    return 1;
}

/* A mesh view of C-contiguous (V, 3) float32 and (F, 3) uint32 arrays (and
 * optional (V, 3) float32 normals); the Python layer makes them so. */
int py_mesh_view(PyObject *pos_obj, PyObject *idx_obj, PyObject *nrm_obj, isosurf_mesh *m)
{
    memset(m, 0, sizeof *m);
    if (!PyArray_Check(pos_obj) || !PyArray_Check(idx_obj) ||
        (nrm_obj != Py_None && !PyArray_Check(nrm_obj))) {
        PyErr_SetString(PyExc_TypeError, "mesh: expected numpy arrays");
        return 0;
    }
    PyArrayObject *p = (PyArrayObject *)pos_obj, *f = (PyArrayObject *)idx_obj;
    if (PyArray_TYPE(p) != NPY_FLOAT32 || PyArray_NDIM(p) != 2 || PyArray_DIM(p, 1) != 3 ||
        !PyArray_IS_C_CONTIGUOUS(p) || PyArray_ISBYTESWAPPED(p)) {
        PyErr_SetString(PyExc_ValueError,
                        "mesh: vertices must be a C-contiguous (N, 3) float32 array");
        return 0;
    }
    if (PyArray_TYPE(f) != NPY_UINT32 || PyArray_NDIM(f) != 2 || PyArray_DIM(f, 1) != 3 ||
        !PyArray_IS_C_CONTIGUOUS(f) || PyArray_ISBYTESWAPPED(f)) {
        PyErr_SetString(PyExc_ValueError, "mesh: faces must be a C-contiguous (M, 3) uint32 array");
        return 0;
    }
    m->positions = PyArray_DATA(p);
    m->indices = PyArray_DATA(f);
    m->vertex_count = (size_t)PyArray_DIM(p, 0);
    m->triangle_count = (size_t)PyArray_DIM(f, 0);
    if (nrm_obj != Py_None) {
        PyArrayObject *n = (PyArrayObject *)nrm_obj;
        if (PyArray_TYPE(n) != NPY_FLOAT32 || PyArray_NDIM(n) != 2 || PyArray_DIM(n, 1) != 3 ||
            PyArray_DIM(n, 0) != PyArray_DIM(p, 0) || !PyArray_IS_C_CONTIGUOUS(n) ||
            PyArray_ISBYTESWAPPED(n)) {
            PyErr_SetString(
                PyExc_ValueError,
                "mesh: normals must be a C-contiguous float32 array shaped like vertices");
            return 0;
        }
        m->normals = PyArray_DATA(n);
    }
    return 1;
}
