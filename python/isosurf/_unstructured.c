/*
 * _unstructured.c - isosurf.extract_unstructured and isosurf.load_unstructured's
 * C side (_unstructured.h). Inputs are C-contiguous buffers that __init__.py
 * made (float64 points and values, uint8 types, int64 offsets and
 * connectivity); each length is checked here against the counts before the
 * library reads them. Outputs are bytes, which __init__.py views with numpy.
 */
#include "_unstructured.h"
#include "isosurf.h"

#include <string.h>

static PyObject *raise_error(const isosurf_error *err)
{
    PyObject *type = err->status == ISOSURF_ERR_IO          ? PyExc_OSError
                     : err->status == ISOSURF_ERR_NO_MEMORY ? PyExc_MemoryError
                                                            : PyExc_ValueError;
    PyErr_SetString(type, err->message[0] ? err->message : isosurf_status_name(err->status));
    return NULL;
}

PyObject *py_extract_unstructured(PyObject *self, PyObject *args)
{
    (void)self;
    Py_buffer pts, typ, off, conn, val;
    double level;
    int invert, threads, normals;
    if (!PyArg_ParseTuple(args, "y*y*y*y*y*dpip", &pts, &typ, &off, &conn, &val, &level, &invert,
                          &threads, &normals))
        return NULL;
    PyObject *result = NULL;
    size_t points = (size_t)pts.len / (3 * sizeof(double)), cells = (size_t)typ.len;
    if ((size_t)pts.len != points * 3 * sizeof(double) ||
        (size_t)off.len != (cells + 1) * sizeof(int64_t) || conn.len % sizeof(int64_t) ||
        (size_t)val.len != points * sizeof(double)) {
        PyErr_SetString(PyExc_ValueError, "extract_unstructured: buffer sizes do not agree");
        goto done;
    }
    const int64_t *o = off.buf;
    if (o[0] != 0 || (size_t)o[cells] != (size_t)conn.len / sizeof(int64_t)) {
        PyErr_SetString(
            PyExc_ValueError,
            "extract_unstructured: offsets must run from 0 to the connectivity's length");
        goto done;
    }
    isosurf_unstructured_grid g = {pts.buf, points, typ.buf, off.buf, conn.buf, cells};
    isosurf_extract_options opt;
    memset(&opt, 0, sizeof opt);
    opt.threads = threads;
    opt.flags = (invert ? ISOSURF_EXTRACT_INVERT : 0) | (normals ? 0 : ISOSURF_EXTRACT_NO_NORMALS);
    isosurf_mesh m;
    isosurf_error err = {0};
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_extract_unstructured(&g, val.buf, level, &opt, &m, &err);
    Py_END_ALLOW_THREADS if (st)
    {
        raise_error(&err);
        goto done;
    }
    result = Py_BuildValue("(y#y#N)", (const char *)m.positions, (Py_ssize_t)(12 * m.vertex_count),
                           (const char *)m.indices, (Py_ssize_t)(12 * m.triangle_count),
                           m.normals ? PyBytes_FromStringAndSize((const char *)m.normals,
                                                                 (Py_ssize_t)(12 * m.vertex_count))
                                     : Py_NewRef(Py_None));
    isosurf_mesh_free(&m);
done:
    PyBuffer_Release(&pts);
    PyBuffer_Release(&typ);
    PyBuffer_Release(&off);
    PyBuffer_Release(&conn);
    PyBuffer_Release(&val);
    return result;
}

PyObject *py_read_unstructured(PyObject *self, PyObject *args)
{
    (void)self;
    const char *path;
    if (!PyArg_ParseTuple(args, "s", &path))
        return NULL;
    isosurf_unstructured_data d;
    isosurf_error err = {0};
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_read_unstructured(path, NULL, &d, &err);
    Py_END_ALLOW_THREADS if (st)
    {
        isosurf_unstructured_data_free(&d);
        return raise_error(&err);
    }
    const isosurf_unstructured_grid *g = &d.grid;
    PyObject *arrays = PyList_New(0);
    for (size_t k = 0; arrays && k < d.array_count; k++) {
        const isosurf_unstructured_array *A = &d.arrays[k];
        PyObject *item = Py_BuildValue(
            "(sniy#)", A->name, (Py_ssize_t)A->components, A->cell_data, (const char *)A->data,
            (Py_ssize_t)(A->tuple_count * A->components * sizeof(double)));
        if (!item || PyList_Append(arrays, item) < 0)
            Py_CLEAR(arrays);
        Py_XDECREF(item);
    }
    PyObject *result =
        arrays ? Py_BuildValue("(y#y#y#y#sN)", (const char *)d.points,
                               (Py_ssize_t)(3 * g->point_count * sizeof(double)),
                               (const char *)d.cell_types, (Py_ssize_t)g->cell_count,
                               (const char *)d.offsets,
                               (Py_ssize_t)((g->cell_count + 1) * sizeof(int64_t)),
                               (const char *)d.connectivity,
                               (Py_ssize_t)((size_t)d.offsets[g->cell_count] * sizeof(int64_t)),
                               d.format, arrays)
               : NULL;
    isosurf_unstructured_data_free(&d);
    return result;
}
