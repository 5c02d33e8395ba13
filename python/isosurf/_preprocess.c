/* _preprocess.c - volume_gaussian and volume_fill_holes (see _preprocess.h):
 * a numpy volume[z, y, x] in, a new numpy array out; the GIL is released
 * while the library works. */
#include "_common.h"
#include "_preprocess.h"

#include <string.h>

/* A new C-order numpy array (nz, ny, nx) holding `data`'s samples. */
static PyObject *array_of(const isosurf_volume_data *data)
{
    static const int types[] = {NPY_UINT8, NPY_INT8,  NPY_UINT16,  NPY_INT16,
                                NPY_UINT32, NPY_INT32, NPY_FLOAT32, NPY_FLOAT64};
    const isosurf_volume *v = &data->view;
    npy_intp shape[3] = {(npy_intp)v->dims[2], (npy_intp)v->dims[1], (npy_intp)v->dims[0]};
    PyObject *arr = PyArray_SimpleNew(3, shape, types[v->dtype]);
    if (arr)
        memcpy(PyArray_DATA((PyArrayObject *)arr), data->data, data->data_size);
    return arr;
}

static PyObject *py_volume_gaussian(PyObject *self, PyObject *args)
{
    PyObject *obj, *progress_fn = Py_None;
    double sigma;
    int threads;
    if (!PyArg_ParseTuple(args, "Odi|O", &obj, &sigma, &threads, &progress_fn) ||
        !py_threads_ok(threads) || !py_progress_ok(progress_fn))
        return NULL;
    isosurf_volume v;
    if (!py_view_of(obj, &v))
        return NULL;
    isosurf_gaussian_options o = {0};
    o.sigma = sigma;
    o.threads = threads;
    py_progress progress = {progress_fn, 0};
    o.progress = py_progress_fn(&progress);
    o.progress_user = &progress;
    isosurf_volume_data out;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_volume_gaussian(&v, &o, &out, &err);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK)
    {
        if (progress.failed && PyErr_Occurred())
            return NULL;
        return py_raise_status(&err);
    }
    PyObject *arr = array_of(&out);
    isosurf_volume_data_free(&out);
    return arr;
}

static PyObject *py_volume_fill_holes(PyObject *self, PyObject *args)
{
    PyObject *obj;
    double level;
    int invert;
    if (!PyArg_ParseTuple(args, "Odp", &obj, &level, &invert))
        return NULL;
    isosurf_volume v;
    if (!py_view_of(obj, &v))
        return NULL;
    isosurf_volume_data out;
    isosurf_error err;
    isosurf_status st;
    size_t filled = 0;
    Py_BEGIN_ALLOW_THREADS st = isosurf_volume_fill_holes(&v, level, invert, NULL, &out, &filled,
                                                          &err);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK) return py_raise_status(&err);
    PyObject *arr = array_of(&out);
    isosurf_volume_data_free(&out);
    if (!arr)
        return NULL;
    return Py_BuildValue("Nn", arr, (Py_ssize_t)filled);
}

PyMethodDef py_preprocess_methods[] = {
    {"volume_gaussian", py_volume_gaussian, METH_VARARGS,
     "volume_gaussian(volume, sigma, threads[, progress]) -> float32 array: "
     "isosurf_volume_gaussian"},
    {"volume_fill_holes", py_volume_fill_holes, METH_VARARGS,
     "volume_fill_holes(volume, level, invert) -> (array, filled): isosurf_volume_fill_holes"},
    {NULL, NULL, 0, NULL}};
