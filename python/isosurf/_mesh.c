/*
 * _mesh.c - the mesh wrappers of the _isosurf extension: check, read, write,
 * smooth, decimate and self-intersections, on (V, 3) float32 and (F, 3)
 * uint32 arrays.
 */
#include "_common.h"
#include "_mesh.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

static PyObject *py_mesh_check(PyObject *self, PyObject *args)
{
    PyObject *pos, *idx;
    if (!PyArg_ParseTuple(args, "OO", &pos, &idx))
        return NULL;
    isosurf_mesh m;
    if (!py_mesh_view(pos, idx, Py_None, &m))
        return NULL;
    isosurf_mesh_report r;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_mesh_check(&m, &r, NULL, &err);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK) return py_raise_status(&err);
    return Py_BuildValue(
        "{s:n,s:n,s:n,s:n,s:n,s:n,s:n,s:n,s:n,s:O,s:O,s:L,s:L,s:d,s:d,s:(ddd),s:(ddd)}", "vertices",
        (Py_ssize_t)r.vertices, "unreferenced_vertices", (Py_ssize_t)r.unreferenced_vertices,
        "triangles", (Py_ssize_t)r.triangles, "edges", (Py_ssize_t)r.edges, "boundary_edges",
        (Py_ssize_t)r.boundary_edges, "nonmanifold_edges", (Py_ssize_t)r.nonmanifold_edges,
        "nonmanifold_vertices", (Py_ssize_t)r.nonmanifold_vertices, "components",
        (Py_ssize_t)r.components, "degenerate_triangles", (Py_ssize_t)r.degenerate_triangles,
        "oriented", r.oriented ? Py_True : Py_False, "closed", r.closed ? Py_True : Py_False,
        "euler", (long long)r.euler, "genus", (long long)r.genus, "area", r.area, "volume",
        r.volume, "bbox_min", r.bbox_min[0], r.bbox_min[1], r.bbox_min[2], "bbox_max",
        r.bbox_max[0], r.bbox_max[1], r.bbox_max[2]);
}

static PyObject *py_write_mesh(PyObject *self, PyObject *args)
{
    PyObject *path_obj, *pos, *idx, *nrm;
    int ascii, space = 0; /* isosurf_space: the writers name RAS and LPS */
    if (!PyArg_ParseTuple(args, "O&OOOp|i", PyUnicode_FSConverter, &path_obj, &pos, &idx, &nrm,
                          &ascii, &space))
        return NULL;
    isosurf_mesh m;
    if (!py_mesh_view(pos, idx, nrm, &m)) {
        Py_DECREF(path_obj);
        return NULL;
    }
    m.space = (isosurf_space)space;
    isosurf_error err;
    isosurf_status st;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS st = isosurf_write_mesh(path, &m, ISOSURF_MESH_FORMAT_AUTO,
                                                   ascii ? ISOSURF_WRITE_ASCII : 0u, &err);
    Py_END_ALLOW_THREADS Py_DECREF(path_obj);
    if (st != ISOSURF_OK)
        return py_raise_status(&err);
    Py_RETURN_NONE;
}

static PyObject *py_read_mesh(PyObject *self, PyObject *args)
{
    PyObject *path_obj;
    if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &path_obj))
        return NULL;
    isosurf_mesh *mesh = py_new_mesh();
    if (!mesh) {
        Py_DECREF(path_obj);
        return NULL;
    }
    isosurf_error err;
    isosurf_status st;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS st = isosurf_read_mesh(path, ISOSURF_MESH_FORMAT_AUTO, NULL, mesh, &err);
    Py_END_ALLOW_THREADS Py_DECREF(path_obj);
    /* ((positions, indices, normals), space): the file's SPACE tag too */
    int space = st == ISOSURF_OK ? (int)mesh->space : 0;
    PyObject *arrays = py_mesh_result(mesh, st, &err);
    if (!arrays)
        return NULL;
    PyObject *out = Py_BuildValue("(Oi)", arrays, space);
    Py_DECREF(arrays);
    return out;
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
                              int threads, const py_progress *progress)
{
    if (!py_threads_ok(threads))
        return NULL;
    isosurf_mesh src;
    if (!py_mesh_view(pos, idx, Py_None, &src))
        return NULL;
    isosurf_mesh *mesh = py_new_mesh();
    if (!mesh)
        return NULL;
    isosurf_error err;
    isosurf_status st;
    /* The arrays stay referenced by the caller's arguments for the whole call. */
    Py_BEGIN_ALLOW_THREADS st =
        isosurf_mesh_alloc(mesh, src.vertex_count, src.triangle_count, 0, NULL, &err);
    if (st == ISOSURF_OK) {
        memcpy(mesh->positions, src.positions, src.vertex_count * 3 * sizeof(float));
        memcpy(mesh->indices, src.indices, src.triangle_count * 3 * sizeof(uint32_t));
        st = op(mesh, opt, &err);
    }
    if (st == ISOSURF_OK)
        st = isosurf_mesh_compute_normals(mesh, threads, NULL, &err);
    if (st != ISOSURF_OK)
        isosurf_mesh_free(mesh);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK && progress && progress->failed &&
                             PyErr_Occurred()) {
        free(mesh); /* the progress callable's exception */
        return NULL;
    }
    return py_mesh_result(mesh, st, &err);
}

PyDoc_STRVAR(mesh_smooth_doc,
             "mesh_smooth(vertices, faces, method, iterations, lambda, mu, max_displacement,\n"
             "            threads[, progress]) -> (vertices, faces, normals)\n\n"
             "isosurf_mesh_smooth on a copy; method 0 Taubin, 1 Laplacian; zeros mean the\n"
             "library's defaults. Normals are recomputed. progress: None or a callable\n"
             "(fraction) -> bool, called with the GIL held; true cancels.");

static PyObject *py_mesh_smooth(PyObject *self, PyObject *args)
{
    PyObject *pos, *idx;
    int method, threads;
    Py_ssize_t iterations;
    double lambda, mu, max_displacement;
    PyObject *progress_fn = Py_None;
    if (!PyArg_ParseTuple(args, "OOindddi|O", &pos, &idx, &method, &iterations, &lambda, &mu,
                          &max_displacement, &threads, &progress_fn) ||
        !py_progress_ok(progress_fn))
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
    py_progress progress = {progress_fn, 0};
    opt.progress = py_progress_fn(&progress);
    opt.progress_user = &progress;
    return process_copy(pos, idx, op_smooth, &opt, threads, &progress);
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
    /* Decimation's progress callback arrives with issue 32's decimate
     * options (meshspeed); wire it here as for smooth. */
    return process_copy(pos, idx, op_decimate, &opt, threads, NULL);
}

PyDoc_STRVAR(
    mesh_self_intersections_doc,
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
    if (!py_threads_ok(threads))
        return NULL;
    isosurf_mesh m;
    if (!py_mesh_view(pos, idx, Py_None, &m))
        return NULL;
    isosurf_self_intersection_report r;
    isosurf_error err;
    isosurf_status st;
    Py_BEGIN_ALLOW_THREADS st = isosurf_mesh_self_intersections(&m, threads, NULL, &r, &err);
    Py_END_ALLOW_THREADS if (st != ISOSURF_OK) return py_raise_status(&err);
    npy_intp shape[2] = {(npy_intp)r.example_count, 2};
    PyObject *ex = PyArray_ZEROS(2, shape, NPY_UINT32, 0);
    if (!ex)
        return NULL;
    if (r.example_count)
        memcpy(PyArray_DATA((PyArrayObject *)ex), r.examples,
               r.example_count * 2 * sizeof(uint32_t));
    return Py_BuildValue("(nN)", (Py_ssize_t)r.count, ex);
}

PyMethodDef py_mesh_methods[] = {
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
    {NULL, NULL, 0, NULL}};
