/*
 * _isosurf.c - the CPython extension under the isosurf package: thin wrappers
 * over the public API (include/isosurf.h), numpy arrays in and out.
 *
 * Axis order: a numpy volume is indexed volume[z, y, x] (C order means x is
 * fastest, the library's convention), so numpy axis 2 is the library's x.
 * Strides are passed as they are (byte strides, reversed to x, y, z), so any
 * view is read without a copy. Arrays returned here own the library's buffers
 * through a capsule base object: no copy on the way out either.
 *
 * The Python layer (__init__.py) checks dtypes, shapes and keyword values and
 * builds the user-facing objects; this file trusts only what it checks itself
 * (array types, dtypes, shapes, byte order), so a wrong call raises instead of
 * crashing.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "isosurf.h"
#include "_cell_values.h"
#include "_unstructured.h"
#include "index_check.h"

/* ------------------------------------------------------------------------ */
/* Errors                                                                    */
/* ------------------------------------------------------------------------ */

/* Raises the Python exception that fits a library status, with its message:
 * bad files and arguments are ValueError, I/O is OSError. */
static PyObject *raise_status(const isosurf_error *err)
{
    PyObject *type = PyExc_ValueError;
    switch (err->status) {
    case ISOSURF_ERR_IO: type = PyExc_OSError; break;
    case ISOSURF_ERR_NO_MEMORY: type = PyExc_MemoryError; break;
    case ISOSURF_ERR_UNSUPPORTED: type = PyExc_ValueError; break;
    default: break;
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

static void volume_capsule_free(PyObject *capsule)
{
    isosurf_volume_data *vol = PyCapsule_GetPointer(capsule, "isosurf.volume");
    isosurf_volume_data_free(vol);
    free(vol);
}

/* A numpy array over `data` (not copied) that keeps `owner` alive. Steals
 * nothing; returns a new reference or NULL. */
static PyObject *array_over(void *data, int nd, npy_intp *shape, npy_intp *strides, int type,
                            PyObject *owner)
{
    PyObject *arr = PyArray_New(&PyArray_Type, nd, shape, type, strides, data, 0,
                                NPY_ARRAY_CARRAY, NULL);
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
static PyObject *mesh_to_arrays(isosurf_mesh *mesh)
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
    PyObject *p = array_over(mesh->positions, 2, vshape, NULL, NPY_FLOAT32, owner);
    PyObject *f = mesh->triangle_count && mesh->indices
                      ? array_over(mesh->indices, 2, fshape, NULL, NPY_UINT32, owner)
                      : PyArray_ZEROS(2, fshape, NPY_UINT32, 0);
    PyObject *n = mesh->normals ? array_over(mesh->normals, 2, vshape, NULL, NPY_FLOAT32, owner)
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

/* An empty heap mesh for a call to fill (mesh_result hands it on), or NULL
 * with MemoryError set. */
static isosurf_mesh *new_mesh(void)
{
    isosurf_mesh *mesh = calloc(1, sizeof *mesh);
    if (!mesh)
        PyErr_NoMemory();
    return mesh;
}

/* The end of a call that filled the heap mesh `mesh` (status `st`): its
 * arrays, or the error after freeing the struct (the library has already
 * freed the mesh's buffers on failure). */
static PyObject *mesh_result(isosurf_mesh *mesh, isosurf_status st, const isosurf_error *err)
{
    if (st != ISOSURF_OK) {
        free(mesh);
        return raise_status(err);
    }
    return mesh_to_arrays(mesh);
}

/* 1 if `threads` is a valid thread count (0: all cores), else 0 with a
 * ValueError set. */
static int threads_ok(int threads)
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
    case NPY_UINT8: *out = ISOSURF_U8; return 1;
    case NPY_INT8: *out = ISOSURF_I8; return 1;
    case NPY_UINT16: *out = ISOSURF_U16; return 1;
    case NPY_INT16: *out = ISOSURF_I16; return 1;
    case NPY_FLOAT32: *out = ISOSURF_F32; return 1;
    case NPY_FLOAT64: *out = ISOSURF_F64; return 1;
    default: break;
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
static int view_of(PyObject *obj, isosurf_volume *v)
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

static int read_triple(PyObject *seq, double out[3], const char *name)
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

/* ------------------------------------------------------------------------ */
/* extract                                                                   */
/* ------------------------------------------------------------------------ */

PyDoc_STRVAR(extract_doc,
             "extract(volume, level, method, spacing_xyz, origin_xyz, value_scale, value_offset,\n"
             "        invert, threads, normals[, index, cap, world, interp])\n"
             "  -> (positions, indices, normals or None)\n\n"
             "isosurf_extract on a volume[z, y, x] array; spacing and origin in x, y, z order.\n"
             "world: None, or (space, direction rows (9 numbers), target): the mesh is then\n"
             "mapped by isosurf_mesh_to_world (spaces as isosurf_space values).");

#define INDEX_CAPSULE "isosurf_volume_index"

static void free_index_capsule(PyObject *capsule)
{
    isosurf_volume_index_free(PyCapsule_GetPointer(capsule, INDEX_CAPSULE));
}

PyDoc_STRVAR(volume_index_doc,
             "volume_index(volume, threads) -> capsule\n\n"
             "isosurf_volume_index_build on a volume[z, y, x] array; the caller keeps the\n"
             "array alive and unchanged while the index is used.");

static PyObject *py_volume_index(PyObject *self, PyObject *args)
{
    PyObject *vol_obj;
    int threads;
    if (!PyArg_ParseTuple(args, "Oi", &vol_obj, &threads))
        return NULL;
    isosurf_volume v;
    if (!view_of(vol_obj, &v))
        return NULL;
    if (!threads_ok(threads))
        return NULL;
    isosurf_volume_index *index = NULL;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_volume_index_build(&v, threads, NULL, &index, &err);
    Py_END_ALLOW_THREADS
    if (st != ISOSURF_OK)
        return raise_status(&err);
    PyObject *capsule = PyCapsule_New(index, INDEX_CAPSULE, free_index_capsule);
    if (!capsule)
        isosurf_volume_index_free(index);
    return capsule;
}

static PyObject *py_volume_index_range(PyObject *self, PyObject *args)
{
    PyObject *capsule;
    if (!PyArg_ParseTuple(args, "O", &capsule))
        return NULL;
    isosurf_volume_index *index = PyCapsule_GetPointer(capsule, INDEX_CAPSULE);
    if (!index)
        return NULL;
    double lo, hi;
    isosurf_volume_index_range(index, &lo, &hi);
    return Py_BuildValue("(ddn)", lo, hi, (Py_ssize_t)isosurf_volume_index_bytes(index));
}

/* An isosurf_extractor (issue 30) over the array and geometry of
 * isosurf.Extractor, which keeps the array referenced. */
#define EXTRACTOR_CAPSULE "isosurf_extractor"

static void free_extractor_capsule(PyObject *capsule)
{
    isosurf_extractor_free(PyCapsule_GetPointer(capsule, EXTRACTOR_CAPSULE));
}

static PyObject *py_extractor_new(PyObject *self, PyObject *args)
{
    PyObject *vol_obj, *spacing_obj, *origin_obj;
    double scale, offset;
    int threads;
    if (!PyArg_ParseTuple(args, "OOOddi", &vol_obj, &spacing_obj, &origin_obj, &scale, &offset,
                          &threads))
        return NULL;
    isosurf_volume v;
    if (!view_of(vol_obj, &v) || !read_triple(spacing_obj, v.spacing, "spacing") ||
        !read_triple(origin_obj, v.origin, "origin") || !threads_ok(threads))
        return NULL;
    v.value_scale = scale;
    v.value_offset = offset;
    isosurf_extract_options o = {.threads = threads};
    isosurf_extractor *x = NULL;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_extractor_new(&v, &o, &x, &err);
    Py_END_ALLOW_THREADS
    if (st != ISOSURF_OK)
        return raise_status(&err);
    double lo, hi;
    isosurf_extractor_range(x, &lo, &hi);
    PyObject *capsule = PyCapsule_New(x, EXTRACTOR_CAPSULE, free_extractor_capsule);
    if (!capsule) {
        isosurf_extractor_free(x);
        return NULL;
    }
    return Py_BuildValue("(Ndd)", capsule, lo, hi);
}

static PyObject *py_extract(PyObject *self, PyObject *args)
{
    PyObject *vol_obj, *spacing_obj, *origin_obj, *index_obj = Py_None, *world_obj = Py_None;
    double level, scale, offset;
    const char *method_name;
    int invert, threads, normals, cap = 0, interp = 0;
    if (!PyArg_ParseTuple(args, "OdsOOddpip|OpOi", &vol_obj, &level, &method_name, &spacing_obj,
                          &origin_obj, &scale, &offset, &invert, &threads, &normals, &index_obj,
                          &cap, &world_obj, &interp))
        return NULL;
    isosurf_volume_data world = {0};
    int target = 0, space = 0;
    double *d = &world.direction[0][0];
    if (world_obj != Py_None &&
        !PyArg_ParseTuple(world_obj, "i(ddddddddd)i", &space, d, d + 1, d + 2, d + 3,
                          d + 4, d + 5, d + 6, d + 7, d + 8, &target))
        return NULL;
    world.space = (isosurf_space)space;
    isosurf_volume v;
    if (!view_of(vol_obj, &v) || !read_triple(spacing_obj, v.spacing, "spacing") ||
        !read_triple(origin_obj, v.origin, "origin"))
        return NULL;
    v.value_scale = scale;
    v.value_offset = offset;
    isosurf_extract_options opt = {0};
    if (!isosurf_method_parse(method_name, &opt.method)) {
        PyErr_Format(PyExc_ValueError, "method: unknown method '%s' (mc33, mc, sn or mt)",
                     method_name);
        return NULL;
    }
    if (!threads_ok(threads))
        return NULL;
    opt.threads = threads;
    opt.interp = (isosurf_interp)interp;
    opt.flags = (invert ? ISOSURF_EXTRACT_INVERT : 0u) | (normals ? 0u : ISOSURF_EXTRACT_NO_NORMALS) |
                (cap ? ISOSURF_EXTRACT_CAP : 0u);
    /* index_obj: a volume index, or an extractor (which has its own) */
    const isosurf_extractor *ex = NULL;
    if (index_obj != Py_None && PyCapsule_IsValid(index_obj, EXTRACTOR_CAPSULE))
        ex = PyCapsule_GetPointer(index_obj, EXTRACTOR_CAPSULE);
    else if (index_obj != Py_None &&
             !(opt.index = PyCapsule_GetPointer(index_obj, INDEX_CAPSULE)))
        return NULL;

    isosurf_mesh *mesh = new_mesh();
    if (!mesh)
        return NULL;
    isosurf_error err;
    isosurf_status st;
    /* The array stays referenced by the caller's arguments for the whole call. */
    Py_BEGIN_ALLOW_THREADS
    st = ex ? isosurf_extractor_extract_with(ex, level, &opt, mesh, &err)
            : isosurf_extract(&v, level, &opt, mesh, &err);
    if (st == ISOSURF_OK && world_obj != Py_None) {
        world.view = v;
        st = isosurf_mesh_to_world(mesh, &world, (isosurf_space)target, &err);
        if (st != ISOSURF_OK)
            isosurf_mesh_free(mesh);
    }
    Py_END_ALLOW_THREADS
    return mesh_result(mesh, st, &err);
}

/* ------------------------------------------------------------------------ */
/* Meshes from arrays: check, write                                          */
/* ------------------------------------------------------------------------ */

/* A mesh view of C-contiguous (V, 3) float32 and (F, 3) uint32 arrays (and
 * optional (V, 3) float32 normals); the Python layer makes them so. */
static int mesh_view(PyObject *pos_obj, PyObject *idx_obj, PyObject *nrm_obj, isosurf_mesh *m)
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
        PyErr_SetString(PyExc_ValueError, "mesh: vertices must be a C-contiguous (N, 3) float32 array");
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
            PyErr_SetString(PyExc_ValueError,
                            "mesh: normals must be a C-contiguous float32 array shaped like vertices");
            return 0;
        }
        m->normals = PyArray_DATA(n);
    }
    return 1;
}

static PyObject *py_mesh_check(PyObject *self, PyObject *args)
{
    PyObject *pos, *idx;
    if (!PyArg_ParseTuple(args, "OO", &pos, &idx))
        return NULL;
    isosurf_mesh m;
    if (!mesh_view(pos, idx, Py_None, &m))
        return NULL;
    isosurf_mesh_report r;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_mesh_check(&m, &r, NULL, &err);
    Py_END_ALLOW_THREADS
    if (st != ISOSURF_OK)
        return raise_status(&err);
    return Py_BuildValue(
        "{s:n,s:n,s:n,s:n,s:n,s:n,s:n,s:n,s:n,s:O,s:O,s:L,s:L,s:d,s:d,s:(ddd),s:(ddd)}",
        "vertices", (Py_ssize_t)r.vertices, "unreferenced_vertices",
        (Py_ssize_t)r.unreferenced_vertices, "triangles", (Py_ssize_t)r.triangles, "edges",
        (Py_ssize_t)r.edges, "boundary_edges", (Py_ssize_t)r.boundary_edges, "nonmanifold_edges",
        (Py_ssize_t)r.nonmanifold_edges, "nonmanifold_vertices",
        (Py_ssize_t)r.nonmanifold_vertices, "components", (Py_ssize_t)r.components,
        "degenerate_triangles", (Py_ssize_t)r.degenerate_triangles, "oriented",
        r.oriented ? Py_True : Py_False, "closed", r.closed ? Py_True : Py_False, "euler",
        (long long)r.euler, "genus", (long long)r.genus, "area", r.area, "volume", r.volume,
        "bbox_min", r.bbox_min[0], r.bbox_min[1], r.bbox_min[2], "bbox_max", r.bbox_max[0],
        r.bbox_max[1], r.bbox_max[2]);
}

static PyObject *py_write_mesh(PyObject *self, PyObject *args)
{
    PyObject *path_obj, *pos, *idx, *nrm;
    int ascii;
    if (!PyArg_ParseTuple(args, "O&OOOp", PyUnicode_FSConverter, &path_obj, &pos, &idx, &nrm,
                          &ascii))
        return NULL;
    isosurf_mesh m;
    if (!mesh_view(pos, idx, nrm, &m)) {
        Py_DECREF(path_obj);
        return NULL;
    }
    isosurf_error err;
    isosurf_status st;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_write_mesh(path, &m, ISOSURF_MESH_FORMAT_AUTO, ascii ? ISOSURF_WRITE_ASCII : 0u,
                            &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path_obj);
    if (st != ISOSURF_OK)
        return raise_status(&err);
    Py_RETURN_NONE;
}

static PyObject *py_read_mesh(PyObject *self, PyObject *args)
{
    PyObject *path_obj;
    if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &path_obj))
        return NULL;
    isosurf_mesh *mesh = new_mesh();
    if (!mesh) {
        Py_DECREF(path_obj);
        return NULL;
    }
    isosurf_error err;
    isosurf_status st;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_read_mesh(path, ISOSURF_MESH_FORMAT_AUTO, NULL, mesh, &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path_obj);
    return mesh_result(mesh, st, &err);
}

/* ------------------------------------------------------------------------ */
/* Mesh processing: smooth, decimate (on a copy), self-intersections         */
/* ------------------------------------------------------------------------ */

/* One in-place library operation on the copy; `opt` is its options struct. */
typedef isosurf_status (*mesh_op)(isosurf_mesh *mesh, const void *opt, isosurf_error *err);

static isosurf_status op_smooth(isosurf_mesh *mesh, const void *opt, isosurf_error *err)
{
    return isosurf_mesh_smooth(mesh, opt, err);
}

static isosurf_status op_decimate(isosurf_mesh *mesh, const void *opt, isosurf_error *err)
{
    return isosurf_mesh_decimate(mesh, opt, err);
}

/* Copies the caller's arrays into a new library mesh (without normals, so
 * the operation does not update them), runs `op` on it and recomputes the
 * normals with `threads`; returns (positions, indices, normals) over the
 * new mesh. The caller's arrays, and any numpy view of an older mesh, are
 * never touched: the result is always a new buffer. */
static PyObject *process_copy(PyObject *pos, PyObject *idx, mesh_op op, const void *opt,
                              int threads)
{
    if (!threads_ok(threads))
        return NULL;
    isosurf_mesh src;
    if (!mesh_view(pos, idx, Py_None, &src))
        return NULL;
    isosurf_mesh *mesh = new_mesh();
    if (!mesh)
        return NULL;
    isosurf_error err;
    isosurf_status st;
    /* The arrays stay referenced by the caller's arguments for the whole call. */
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_mesh_alloc(mesh, src.vertex_count, src.triangle_count, 0, NULL, &err);
    if (st == ISOSURF_OK) {
        memcpy(mesh->positions, src.positions, src.vertex_count * 3 * sizeof(float));
        memcpy(mesh->indices, src.indices, src.triangle_count * 3 * sizeof(uint32_t));
        st = op(mesh, opt, &err);
    }
    if (st == ISOSURF_OK)
        st = isosurf_mesh_compute_normals(mesh, threads, NULL, &err);
    if (st != ISOSURF_OK)
        isosurf_mesh_free(mesh);
    Py_END_ALLOW_THREADS
    return mesh_result(mesh, st, &err);
}

PyDoc_STRVAR(mesh_smooth_doc,
             "mesh_smooth(vertices, faces, method, iterations, lambda, mu, max_displacement,\n"
             "            threads) -> (vertices, faces, normals)\n\n"
             "isosurf_mesh_smooth on a copy; method 0 Taubin, 1 Laplacian; zeros mean the\n"
             "library's defaults. Normals are recomputed.");

static PyObject *py_mesh_smooth(PyObject *self, PyObject *args)
{
    PyObject *pos, *idx;
    int method, threads;
    Py_ssize_t iterations;
    double lambda, mu, max_displacement;
    if (!PyArg_ParseTuple(args, "OOindddi", &pos, &idx, &method, &iterations, &lambda, &mu,
                          &max_displacement, &threads))
        return NULL;
    if (iterations < 0 || (size_t)iterations > UINT_MAX) {
        PyErr_Format(PyExc_ValueError, "smooth: iterations %zd is not in [1, %u]", iterations,
                     UINT_MAX);
        return NULL;
    }
    isosurf_smooth_options opt = {0};
    opt.method = (isosurf_smooth_method)method;
    opt.iterations = (unsigned)iterations;
    opt.lambda = lambda;
    opt.mu = mu;
    opt.max_displacement = max_displacement;
    opt.threads = threads;
    return process_copy(pos, idx, op_smooth, &opt, threads);
}

PyDoc_STRVAR(mesh_decimate_doc,
             "mesh_decimate(vertices, faces, target_ratio, target_triangles, max_error, threads,\n"
             "              collapse_boundary)\n"
             "  -> (vertices, faces, normals)\n\n"
             "isosurf_mesh_decimate on a copy (serial); zeros mean unset. Normals are\n"
             "recomputed with `threads`.");

static PyObject *py_mesh_decimate(PyObject *self, PyObject *args)
{
    PyObject *pos, *idx;
    double ratio, max_error;
    Py_ssize_t triangles;
    int threads, collapse_boundary;
    if (!PyArg_ParseTuple(args, "OOdndip", &pos, &idx, &ratio, &triangles, &max_error, &threads,
                          &collapse_boundary))
        return NULL;
    if (triangles < 0) {
        PyErr_Format(PyExc_ValueError, "decimate: target_triangles %zd is negative", triangles);
        return NULL;
    }
    isosurf_decimate_options opt = {0};
    opt.target_ratio = ratio;
    opt.target_triangles = (size_t)triangles;
    opt.max_error = max_error;
    opt.collapse_boundary = collapse_boundary;
    return process_copy(pos, idx, op_decimate, &opt, threads);
}

PyDoc_STRVAR(mesh_self_intersections_doc,
             "mesh_self_intersections(vertices, faces, threads) -> (count, examples (K, 2) uint32)\n\n"
             "isosurf_mesh_self_intersections: pairs of triangles that intersect beyond what\n"
             "they share (CGAL's rule, exact predicates); examples are the smallest pairs\n"
             "(a < b) in lexicographic order.");

static PyObject *py_mesh_self_intersections(PyObject *self, PyObject *args)
{
    PyObject *pos, *idx;
    int threads;
    if (!PyArg_ParseTuple(args, "OOi", &pos, &idx, &threads))
        return NULL;
    if (!threads_ok(threads))
        return NULL;
    isosurf_mesh m;
    if (!mesh_view(pos, idx, Py_None, &m))
        return NULL;
    isosurf_self_intersection_report r;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_mesh_self_intersections(&m, threads, NULL, &r, &err);
    Py_END_ALLOW_THREADS
    if (st != ISOSURF_OK)
        return raise_status(&err);
    npy_intp shape[2] = {(npy_intp)r.example_count, 2};
    PyObject *ex = PyArray_ZEROS(2, shape, NPY_UINT32, 0);
    if (!ex)
        return NULL;
    if (r.example_count)
        memcpy(PyArray_DATA((PyArrayObject *)ex), r.examples,
               r.example_count * 2 * sizeof(uint32_t));
    return Py_BuildValue("(nN)", (Py_ssize_t)r.count, ex);
}

/* ------------------------------------------------------------------------ */
/* Volume files                                                              */
/* ------------------------------------------------------------------------ */

static int numpy_type_of(isosurf_dtype d)
{
    switch (d) {
    case ISOSURF_U8: return NPY_UINT8;
    case ISOSURF_I8: return NPY_INT8;
    case ISOSURF_U16: return NPY_UINT16;
    case ISOSURF_I16: return NPY_INT16;
    case ISOSURF_U32: return NPY_UINT32;
    case ISOSURF_I32: return NPY_INT32;
    case ISOSURF_F32: return NPY_FLOAT32;
    case ISOSURF_F64: return NPY_FLOAT64;
    }
    return -1;
}

PyDoc_STRVAR(read_volume_doc,
             "read_volume(path, raw_dims_xyz or None, raw_dtype or None, big_endian, offset)\n"
             "  -> (array[z, y, x], spacing_xyz, origin_xyz, value_scale, value_offset,\n"
             "      space (isosurf_space), direction (3 rows of 3: column a is axis a's\n"
             "      world vector))");

static PyObject *py_read_volume(PyObject *self, PyObject *args)
{
    PyObject *path_obj, *dims_obj;
    const char *dtype_name;
    int big_endian;
    unsigned long long offset;
    if (!PyArg_ParseTuple(args, "O&OzpK", PyUnicode_FSConverter, &path_obj, &dims_obj,
                          &dtype_name, &big_endian, &offset))
        return NULL;
    isosurf_read_options ro = {0};
    if (dims_obj != Py_None) {
        double d[3];
        if (!read_triple(dims_obj, d, "dims")) {
            Py_DECREF(path_obj);
            return NULL;
        }
        for (int a = 0; a < 3; a++) {
            if (!(d[a] >= 1 && d[a] <= 1e15 && d[a] == floor(d[a]))) {
                Py_DECREF(path_obj);
                PyErr_SetString(PyExc_ValueError, "dims must be three positive integers");
                return NULL;
            }
            ro.raw_dims[a] = (size_t)d[a];
        }
        ro.raw_dtype = ISOSURF_F32;
        if (dtype_name && !isosurf_dtype_parse(dtype_name, &ro.raw_dtype)) {
            Py_DECREF(path_obj);
            PyErr_Format(PyExc_ValueError, "dtype: unknown sample type '%s'", dtype_name);
            return NULL;
        }
        ro.raw_big_endian = big_endian;
        ro.raw_offset = offset;
    }
    isosurf_volume_data *vol = calloc(1, sizeof *vol);
    if (!vol) {
        Py_DECREF(path_obj);
        return PyErr_NoMemory();
    }
    isosurf_error err;
    isosurf_status st;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS
    st = isosurf_read_volume(path, &ro, vol, &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path_obj);
    if (st != ISOSURF_OK) {
        free(vol);
        return raise_status(&err);
    }
    const isosurf_volume *v = &vol->view;
    /* Readers return contiguous samples, x fastest; strides are taken from
     * the view anyway, reversed into numpy's z, y, x order. */
    size_t size = isosurf_dtype_size(v->dtype);
    npy_intp shape[3] = {(npy_intp)v->dims[2], (npy_intp)v->dims[1], (npy_intp)v->dims[0]};
    npy_intp strides[3];
    for (int a = 0; a < 3; a++)
        strides[2 - a] = v->strides[0] == 0 && v->strides[1] == 0 && v->strides[2] == 0
                             ? (npy_intp)(size * (a == 0 ? 1 : a == 1 ? v->dims[0]
                                                                         : v->dims[0] * v->dims[1]))
                             : (npy_intp)v->strides[a];
    double spacing[3], origin[3], scale = v->value_scale == 0 ? 1.0 : v->value_scale,
                                     offs = v->value_offset;
    for (int a = 0; a < 3; a++) {
        spacing[a] = v->spacing[a] == 0 ? 1.0 : v->spacing[a];
        origin[a] = v->origin[a];
    }
    PyObject *owner = PyCapsule_New(vol, "isosurf.volume", volume_capsule_free);
    if (!owner) {
        isosurf_volume_data_free(vol);
        free(vol);
        return NULL;
    }
    PyObject *arr = array_over((void *)v->data, 3, shape, strides, numpy_type_of(v->dtype), owner);
    Py_DECREF(owner);
    if (!arr)
        return NULL;
    const double(*dir)[3] = vol->direction;
    return Py_BuildValue("(N(ddd)(ddd)ddi((ddd)(ddd)(ddd)))", arr, spacing[0], spacing[1],
                         spacing[2], origin[0], origin[1], origin[2], scale, offs, (int)vol->space,
                         dir[0][0], dir[0][1], dir[0][2], dir[1][0], dir[1][1], dir[1][2],
                         dir[2][0], dir[2][1], dir[2][2]);
}

/* ------------------------------------------------------------------------ */
/* marching_cubes helper: skimage's per-vertex values and its mask           */
/* ------------------------------------------------------------------------ */

PyDoc_STRVAR(cell_values_doc,
             "cell_values(volume, level, positions, indices, mask or None, threads)\n"
             "  -> (values float32 (V,), keep bool (F,) or None)\n\n"
             "positions are in index units of volume (spacing 1, origin 0), x, y, z order.\n"
             "Each triangle lies in one cell (the floor of its centroid). values[v] is the\n"
             "largest range max(0, max(c - level)) - min(0, min(c - level)) over the corners c\n"
             "of the cells of the kept triangles that use v (skimage's 'values'). A triangle\n"
             "is kept when mask is None or mask is true at its cell's far corner (i+1, j+1,\n"
             "k+1), which is the corner skimage's masked loop tests.");

static PyObject *py_cell_values(PyObject *self, PyObject *args)
{
    PyObject *vol_obj, *pos_obj, *idx_obj, *mask_obj;
    double level;
    int threads;
    if (!PyArg_ParseTuple(args, "OdOOOi", &vol_obj, &level, &pos_obj, &idx_obj, &mask_obj,
                          &threads))
        return NULL;
    isosurf_volume v;
    isosurf_mesh m;
    if (!view_of(vol_obj, &v) || !mesh_view(pos_obj, idx_obj, Py_None, &m))
        return NULL;
    isosurf_error err;
    if (isosurf__check_indices(&m, ISOSURF_ERR_FORMAT, "mesh", &err))
        return raise_status(&err);
    isosurf_volume mv;
    if (mask_obj != Py_None) {
        if (!view_of(mask_obj, &mv))
            return NULL;
        if (mv.dtype != ISOSURF_U8 || PyArray_TYPE((PyArrayObject *)mask_obj) != NPY_BOOL ||
            memcmp(mv.dims, v.dims, sizeof v.dims) != 0) {
            PyErr_SetString(PyExc_ValueError, "mask must be a bool array shaped like volume");
            return NULL;
        }
    }
    if (v.dims[0] < 2 || v.dims[1] < 2 || v.dims[2] < 2) {
        PyErr_SetString(PyExc_ValueError, "volume must be at least 2x2x2");
        return NULL;
    }
    npy_intp vn = (npy_intp)m.vertex_count, fn = (npy_intp)m.triangle_count;
    PyObject *values = PyArray_ZEROS(1, &vn, NPY_FLOAT32, 0);
    PyObject *keep = mask_obj != Py_None ? PyArray_ZEROS(1, &fn, NPY_BOOL, 0) : Py_NewRef(Py_None);
    if (!values || !keep) {
        Py_XDECREF(values);
        Py_XDECREF(keep);
        return NULL;
    }
    float *val = PyArray_DATA((PyArrayObject *)values);
    npy_bool *kp = keep != Py_None ? PyArray_DATA((PyArrayObject *)keep) : NULL;

    Py_BEGIN_ALLOW_THREADS
    cell_values_compute(&v, kp ? &mv : NULL, &m, level, val, kp, threads);
    Py_END_ALLOW_THREADS

    return Py_BuildValue("(NN)", values, keep);
}

static PyObject *py_version(PyObject *self, PyObject *args)
{
    return PyUnicode_FromString(isosurf_version());
}

static PyMethodDef methods[] = {
    {"extract", py_extract, METH_VARARGS, extract_doc},
    {"volume_index", py_volume_index, METH_VARARGS, volume_index_doc},
    {"extractor_new", py_extractor_new, METH_VARARGS,
     "extractor_new(array, spacing, origin, scale, offset, threads) -> (capsule, min, max)"},
    {"volume_index_range", py_volume_index_range, METH_VARARGS,
     "volume_index_range(capsule) -> (min, max, bytes)"},
    {"mesh_check", py_mesh_check, METH_VARARGS,
     "mesh_check(vertices, faces) -> dict of isosurf_mesh_report"},
    {"write_mesh", py_write_mesh, METH_VARARGS,
     "write_mesh(path, vertices, faces, normals or None, ascii); format from the extension"},
    {"read_mesh", py_read_mesh, METH_VARARGS,
     "read_mesh(path) -> (vertices, faces, normals or None)"},
    {"mesh_smooth", py_mesh_smooth, METH_VARARGS, mesh_smooth_doc},
    {"mesh_decimate", py_mesh_decimate, METH_VARARGS, mesh_decimate_doc},
    {"mesh_self_intersections", py_mesh_self_intersections, METH_VARARGS,
     mesh_self_intersections_doc},
    {"read_volume", py_read_volume, METH_VARARGS, read_volume_doc},
    {"cell_values", py_cell_values, METH_VARARGS, cell_values_doc},
    {"version", py_version, METH_NOARGS, "the C library's version string"},
    PY_UNSTRUCTURED_METHODS,
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_isosurf",
                                    "C extension of the isosurf package (see isosurf)", -1,
                                    methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__isosurf(void)
{
    import_array();
    return PyModule_Create(&module);
}
