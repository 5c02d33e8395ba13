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
 *
 * The wrappers are spread by subject: this file (extraction, volume files,
 * the module), _mesh.c (mesh files and processing), _unstructured.c,
 * _cell_values.c (marching_cubes' values), _common.c (what they share).
 */
#define ISOSURF_PY_IMPORTS_ARRAY /* this file calls import_array() */
#include "_common.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "_cell_values.h"
#include "_mesh.h"
#include "_preprocess.h"
#include "_unstructured.h"
#include "index_check.h"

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
    if (!py_view_of(vol_obj, &v))
        return NULL;
    if (!py_threads_ok(threads))
        return NULL;
    isosurf_volume_index *index = NULL;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_volume_index_build(&v, threads, NULL, &index, &err);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK) return py_raise_status(&err);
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
    if (!py_view_of(vol_obj, &v) || !py_read_triple(spacing_obj, v.spacing, "spacing") ||
        !py_read_triple(origin_obj, v.origin, "origin") || !py_threads_ok(threads))
        return NULL;
    v.value_scale = scale;
    v.value_offset = offset;
    isosurf_extract_options o = {.threads = threads};
    isosurf_extractor *x = NULL;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_extractor_new(&v, &o, &x, &err);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK) return py_raise_status(&err);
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
        !PyArg_ParseTuple(world_obj, "i(ddddddddd)i", &space, d, d + 1, d + 2, d + 3, d + 4, d + 5,
                          d + 6, d + 7, d + 8, &target))
        return NULL;
    world.space = (isosurf_space)space;
    isosurf_volume v;
    if (!py_view_of(vol_obj, &v) || !py_read_triple(spacing_obj, v.spacing, "spacing") ||
        !py_read_triple(origin_obj, v.origin, "origin"))
        return NULL;
    v.value_scale = scale;
    v.value_offset = offset;
    isosurf_extract_options opt = {0};
    if (!isosurf_method_parse(method_name, &opt.method)) {
        PyErr_Format(PyExc_ValueError, "method: unknown method '%s' (mc33, mc, sn or mt)",
                     method_name);
        return NULL;
    }
    if (!py_threads_ok(threads))
        return NULL;
    opt.threads = threads;
    opt.interp = (isosurf_interp)interp;
    opt.flags = (invert ? ISOSURF_EXTRACT_INVERT : 0u) |
                (normals ? 0u : ISOSURF_EXTRACT_NO_NORMALS) | (cap ? ISOSURF_EXTRACT_CAP : 0u);
    /* index_obj: a volume index, or an extractor (which has its own) */
    const isosurf_extractor *ex = NULL;
    if (index_obj != Py_None && PyCapsule_IsValid(index_obj, EXTRACTOR_CAPSULE))
        ex = PyCapsule_GetPointer(index_obj, EXTRACTOR_CAPSULE);
    else if (index_obj != Py_None && !(opt.index = PyCapsule_GetPointer(index_obj, INDEX_CAPSULE)))
        return NULL;

    isosurf_mesh *mesh = py_new_mesh();
    if (!mesh)
        return NULL;
    isosurf_error err;
    isosurf_status st;
    /* The array stays referenced by the caller's arguments for the whole call. */
    Py_BEGIN_ALLOW_THREADS st = ex ? isosurf_extractor_extract_with(ex, level, &opt, mesh, &err)
                                   : isosurf_extract(&v, level, &opt, mesh, &err);
    if (st == ISOSURF_OK && world_obj != Py_None) {
        world.view = v;
        st = isosurf_mesh_to_world(mesh, &world, (isosurf_space)target, &err);
        if (st != ISOSURF_OK)
            isosurf_mesh_free(mesh);
    }
    Py_END_ALLOW_THREADS return py_mesh_result(mesh, st, &err);
}

/* ------------------------------------------------------------------------ */
/* Volume files                                                              */
/* ------------------------------------------------------------------------ */

static int numpy_type_of(isosurf_dtype d)
{
    switch (d) {
    case ISOSURF_U8:
        return NPY_UINT8;
    case ISOSURF_I8:
        return NPY_INT8;
    case ISOSURF_U16:
        return NPY_UINT16;
    case ISOSURF_I16:
        return NPY_INT16;
    case ISOSURF_U32:
        return NPY_UINT32;
    case ISOSURF_I32:
        return NPY_INT32;
    case ISOSURF_F32:
        return NPY_FLOAT32;
    case ISOSURF_F64:
        return NPY_FLOAT64;
    }
    return -1;
}

PyDoc_STRVAR(read_volume_doc,
             "read_volume(path, raw_dims_xyz or None, raw_dtype or None, big_endian, offset,\n"
             "            time=-1 (a 4-D input's step; -1: none))\n"
             "  -> (array[z, y, x], spacing_xyz, origin_xyz, value_scale, value_offset,\n"
             "      space (isosurf_space), direction (3 rows of 3: column a is axis a's\n"
             "      world vector))");

static PyObject *py_read_volume(PyObject *self, PyObject *args)
{
    PyObject *path_obj, *dims_obj;
    const char *dtype_name;
    int big_endian;
    unsigned long long offset;
    long long time = -1;
    if (!PyArg_ParseTuple(args, "O&OzpK|L", PyUnicode_FSConverter, &path_obj, &dims_obj,
                          &dtype_name, &big_endian, &offset, &time))
        return NULL;
    isosurf_read_options ro = {0};
    if (time >= 0) {
        ro.flags |= ISOSURF_READ_TIME;
        ro.time = (size_t)time;
    }
    if (dims_obj != Py_None) {
        double d[3];
        if (!py_read_triple(dims_obj, d, "dims")) {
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
    Py_BEGIN_ALLOW_THREADS st = isosurf_read_volume(path, &ro, vol, &err);
    Py_END_ALLOW_THREADS Py_DECREF(path_obj);
    if (st != ISOSURF_OK) {
        free(vol);
        return py_raise_status(&err);
    }
    const isosurf_volume *v = &vol->view;
    /* Readers return contiguous samples, x fastest; strides are taken from
     * the view anyway, reversed into numpy's z, y, x order. */
    size_t size = isosurf_dtype_size(v->dtype);
    npy_intp shape[3] = {(npy_intp)v->dims[2], (npy_intp)v->dims[1], (npy_intp)v->dims[0]};
    npy_intp strides[3];
    for (int a = 0; a < 3; a++)
        strides[2 - a] = v->strides[0] == 0 && v->strides[1] == 0 && v->strides[2] == 0
                             ? (npy_intp)(size * (a == 0   ? 1
                                                  : a == 1 ? v->dims[0]
                                                           : v->dims[0] * v->dims[1]))
                             : (npy_intp)v->strides[a];
    double spacing[3], origin[3], scale = v->value_scale == 0 ? 1.0 : v->value_scale,
                                  offs = v->value_offset;
    for (int a = 0; a < 3; a++) {
        spacing[a] = v->spacing[a] == 0 ? 1.0 : v->spacing[a];
        origin[a] = v->origin[a];
    }
    PyObject *owner = PyCapsule_New(vol, "isosurf.volume", py_volume_capsule_free);
    if (!owner) {
        isosurf_volume_data_free(vol);
        free(vol);
        return NULL;
    }
    PyObject *arr =
        py_array_over((void *)v->data, 3, shape, strides, numpy_type_of(v->dtype), owner);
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
    if (!py_view_of(vol_obj, &v) || !py_mesh_view(pos_obj, idx_obj, Py_None, &m))
        return NULL;
    isosurf_error err;
    if (isosurf__check_indices(&m, ISOSURF_ERR_FORMAT, "mesh", &err))
        return py_raise_status(&err);
    isosurf_volume mv;
    if (mask_obj != Py_None) {
        if (!py_view_of(mask_obj, &mv))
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

    Py_BEGIN_ALLOW_THREADS cell_values_compute(&v, kp ? &mv : NULL, &m, level, val, kp, threads);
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
    {"read_volume", py_read_volume, METH_VARARGS, read_volume_doc},
    {"cell_values", py_cell_values, METH_VARARGS, cell_values_doc},
    {"version", py_version, METH_NOARGS, "the C library's version string"},
    PY_UNSTRUCTURED_METHODS,
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT,
                                    "_isosurf",
                                    "C extension of the isosurf package (see isosurf)",
                                    -1,
                                    methods,
                                    NULL,
                                    NULL,
                                    NULL,
                                    NULL};

PyMODINIT_FUNC PyInit__isosurf(void)
{
    import_array();
    PyObject *m = PyModule_Create(&module);
    if (m && PyModule_AddFunctions(m, py_mesh_methods) < 0)
        Py_CLEAR(m);
    if (m && PyModule_AddFunctions(m, py_preprocess_methods) < 0)
        Py_CLEAR(m);
    return m;
}
