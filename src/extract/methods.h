/*
 * methods.h - the extraction methods behind isosurf_extract (extract.c).
 * Each is called with a validated view of at least 2 samples along every
 * axis, a non-NaN level and resolved options (threads >= 0).
 */
#ifndef ISOSURF_METHODS_H
#define ISOSURF_METHODS_H

#include "common.h"

/* What the dispatcher hands a method: the resolved options, and for
 * isosurf_extract_estimate_memory a request to stop after the count pass
 * (isosurf__slab_run fills `estimate` and leaves the mesh unallocated). Methods read
 * call->options and pass the call on to isosurf__slab_run. */
typedef struct extract_call {
    isosurf_extract_options options;
    isosurf_extract_estimate *estimate;
    int portable_cells; /* tests only: mc's cell loop without CPU-specific code */
    int fresh_plans;    /* tests only: mc33 works out its slow cells again in pass 2 */
    int scalar_emit;    /* tests only: pair rows, but not emit_avx512.c */
    /* The caller's stream where isosurf__slab_run calls it as slabs finish (the
     * methods whose meshes are final there, extract.c's method table), else
     * NULL and the dispatcher calls it on the finished mesh. isosurf__slab_run sets
     * *stream_begun once it has called begin. */
    const isosurf_extract_stream *slab_stream;
    int *stream_begun;
    /* isosurf_extract_part (part.c): the view is a window of a larger grid
     * and slab_run works on this part's layers only; NULL: the whole view. */
    struct extract_part *part;
} extract_call;

/* A part as slab_run sees it. The cube methods' triangles refer to their
 * own layer's vertices and the next layer's (slab_run counts layer z1
 * too); the dual methods' to their own and the previous layer's
 * (refers_back: slab_run counts layer z0 - 1 too, numbers the vertices
 * from that layer's first, and reports its vertex count as `lead`). */
typedef struct extract_part {
    isosurf_part part;
    int refers_back;
    size_t lead;
} extract_part;

typedef isosurf_status (*extract_fn)(const isosurf_volume *, double, const extract_call *,
                                     isosurf_mesh *, isosurf_error *);

/* One row of extract.c's method table. What the dispatcher and
 * isosurf_extract_part (part.c) need to know of a method is a column here,
 * never its name in code. */
typedef struct method_row {
    isosurf_method method;
    const char *name;
    extract_fn fn;
    /* Its mesh is final as isosurf__slab_run's slabs finish (nothing runs
     * after the driver unless it caps), so a stream can take it slab by
     * slab. */
    unsigned final_in_slabs : 1;
    /* It closes the mesh at the grid's faces (ISOSURF_EXTRACT_CAP). */
    unsigned caps : 1;
    /* Parts (isosurf_extract_part): its triangles refer to its own layer's
     * vertices and the previous layer's (the dual methods), not the next
     * layer's (the cube methods); see extract_part. */
    unsigned refers_back : 1;
    /* Parts: the planes below a part's first layer and beyond its last
     * that the method reads (its cells, the vertices' normals and
     * gradients); part_above 0: the method does not run in parts. */
    unsigned char part_below, part_above;
    /* Parts: whether these options make it work on the whole mesh after
     * the slab driver (NULL: never), which parts cannot. */
    int (*whole_mesh)(const isosurf_extract_options *o);
} method_row;

/* The row of `method` (ISOSURF_METHOD_DEFAULT: the default method's), or
 * NULL (extract.c). */
const method_row *isosurf__method_row(isosurf_method method);

#define ISOSURF_METHOD_FN(name)                                                                    \
    isosurf_status name(const isosurf_volume *v, double level, const extract_call *call,          \
                        isosurf_mesh *out, isosurf_error *err)

ISOSURF_METHOD_FN(isosurf__extract_mc);   /* mc.c */
ISOSURF_METHOD_FN(isosurf__extract_mc33); /* mc.c with mc33_cells.c, mc33_topology.c, mc33_plan.c */
ISOSURF_METHOD_FN(isosurf__extract_sn);   /* surface_nets.c on dual_grid.c */
ISOSURF_METHOD_FN(isosurf__extract_mt);   /* marching_tetrahedra.c */
ISOSURF_METHOD_FN(isosurf__extract_dc);   /* dual_contouring.c with qef.c, on dual_grid.c */
ISOSURF_METHOD_FN(isosurf__extract_mdc);  /* dual_contouring.c (manifold) */

#endif /* ISOSURF_METHODS_H */
