/*
 * cubic_kernel.h - the per-sample-type half of cubic edge placement
 * (ISOSURF_INTERP_CUBIC): included by mc_kernel.h at its end, once per type,
 * with its SAMPLE_T and KNAME; the arithmetic is cubic.c's. These functions
 * fill the cubic kernels (isosurf__mc_cubic_kernels, mc_kernels.c), which
 * isosurf__grid_setup picks instead of the linear ones, so the linear
 * kernels do not test for the option anywhere.
 *
 * A crossed grid edge's vertex: the root of the interpolant through the
 * samples -1 .. 2 of its line (cubic_window_of at the border) nearest the
 * linear root, clamped as the linear one (grid_edge_clamp). Its gradient:
 * along the edge, the interpolant's derivative there; across it, the
 * fourth-order central differences (cubic_slope_window at the border) at
 * the window's samples, interpolated with the same Lagrange weights. Reads
 * samples up to two planes from the edge's own: part.c's plane rule counts
 * them. Marching tetrahedra's diagonal edges: the root along the diagonal
 * line, the gradient blended linearly between the ends' fourth-order
 * gradients (their lines are not grid lines).
 */

/* The derivative along `axis` at sample `at` (at p), per world unit. */
static inline double KNAME(cubic_slope)(const mc_ctx *c, const char *p, int axis,
                                        const size_t at[3])
{
    const size_t n[3] = {c->nx, c->ny, c->nz};
    cubic_window w = cubic_slope_window(at[axis], n[axis]);
    double f[5];
    const ptrdiff_t s = c->stride[axis];
    for (int q = 0; q < w.count; q++)
        f[q] = (double)KNAME(load)(p + (ptrdiff_t)(w.first + q) * s);
    return isosurf__cubic_node_slope(f, w) * c->inv_spacing[axis];
}

/* Fourth-order gradient at sample (i, j, k), raw units per world unit. */
static void KNAME(cubic_gradient)(const mc_ctx *c, size_t i, size_t j, size_t k, double g[3])
{
    const size_t at[3] = {i, j, k};
    const char *p = c->base + (ptrdiff_t)i * c->stride[0] + (ptrdiff_t)j * c->stride[1] +
                    (ptrdiff_t)k * c->stride[2];
    /* two samples from every border (i - 2 wraps below 2): the central
     * stencil inline, as isosurf__cubic_node_slope computes it */
    if (likely(i - 2 < c->nx - 4 && j - 2 < c->ny - 4 && k - 2 < c->nz - 4)) {
        for (int a = 0; a < 3; a++) {
            const ptrdiff_t s = c->stride[a];
            double f0 = (double)KNAME(load)(p - 2 * s), f1 = (double)KNAME(load)(p - s);
            double f3 = (double)KNAME(load)(p + s), f4 = (double)KNAME(load)(p + 2 * s);
            g[a] = (f0 - 8.0 * f1 + 8.0 * f3 - f4) * (1.0 / 12.0) * c->inv_spacing[a];
        }
        return;
    }
    for (int a = 0; a < 3; a++)
        g[a] = KNAME(cubic_slope)(c, p, a, at);
}

/* The samples minus the level of the window of the line from node 0 at p,
 * `step` bytes a node, `back` nodes before it and `ahead` after it. */
static inline cubic_window KNAME(cubic_line)(const mc_ctx *c, const char *p, ptrdiff_t step,
                                             size_t back, size_t ahead, double g[4])
{
    cubic_window w = cubic_window_of(back, ahead);
    for (int q = 0; q < w.count; q++)
        g[q] = (double)KNAME(load)(p + (ptrdiff_t)(w.first + q) * step) - c->level;
    return w;
}

/* The crossing of the grid edge (i, j, k) -> +axis: *t (clamped) and, when
 * g is not NULL, the gradient there (raw units per world unit); *a gets
 * the first sample. */
static void KNAME(cubic_grid_point)(const mc_ctx *c, size_t i, size_t j, size_t k, int axis,
                                    double *t, double *g, double *a)
{
    const size_t at[3] = {i, j, k};
    const size_t n[3] = {c->nx, c->ny, c->nz};
    const char *p = c->base + (ptrdiff_t)i * c->stride[0] + (ptrdiff_t)j * c->stride[1] +
                    (ptrdiff_t)k * c->stride[2];
    const ptrdiff_t step = c->stride[axis];
    double v[4];
    cubic_window w = KNAME(cubic_line)(c, p, step, at[axis], n[axis] - 1 - at[axis], v);
    double a0 = v[-w.first] + c->level, b0 = v[1 - w.first] + c->level;
    *a = a0;
    /* the linear root, as vertex_at computes it */
    double lin = (c->level - a0) / (b0 - a0), slope;
    double u = isosurf__cubic_root(v, w, lin, &slope);
    *t = grid_edge_clamp(u);
    if (!g)
        return;
    double weight[4];
    isosurf__cubic_weights(w, *t, weight);
    g[axis] = slope * c->inv_spacing[axis];
    for (int o = 0; o < 3; o++) {
        if (o == axis)
            continue;
        double sum = 0;
        for (int q = 0; q < w.count; q++) {
            size_t node[3] = {at[0], at[1], at[2]};
            node[axis] = at[axis] + (size_t)(ptrdiff_t)(w.first + q);
            sum += weight[q] * KNAME(cubic_slope)(c, p + (ptrdiff_t)(w.first + q) * step, o, node);
        }
        g[o] = sum;
    }
}

/* The outward unit normal from gradient g (raw units) of the edge along d
 * from a sample of value a: as edge_normal, and its fallback. */
static inline void KNAME(cubic_normal)(const mc_ctx *c, const double g[3], const size_t d[3],
                                       double a, float *nout)
{
    double n[3], len2 = 0;
    for (int q = 0; q < 3; q++) {
        n[q] = c->normal_sign * g[q];
        len2 += n[q] * n[q];
    }
    if (len2 > 0 && isfinite(len2)) {
        double inv = 1.0 / sqrt(len2);
        for (int q = 0; q < 3; q++)
            nout[q] = (float)(n[q] * inv);
    } else {
        int first_inside = c->flip ? a <= c->thr_value : a >= c->thr_value;
        float u = (float)(1.0 / sqrt((double)(d[0] + d[1] + d[2])));
        for (int q = 0; q < 3; q++)
            nout[q] = d[q] ? (first_inside ? u : -u) : 0.0f;
    }
}

/* Vertex `v` of the edge from (i, j, k) along d (dir as vertex_at), by the
 * robust route. */
static void KNAME(cubic_vertex_robust)(const mc_ctx *c, size_t i, size_t j, size_t k,
                                       unsigned dir, size_t v, isosurf_mesh *mesh)
{
    const size_t d[3] = {dir & 1u, (dir >> 1) & 1u, (dir >> 2) & 1u};
    double t, a, g[3];
    double *gp = c->with_normals ? g : NULL;
    if (dir == 1u || dir == 2u || dir == 4u) {
        KNAME(cubic_grid_point)(c, i, j, k, dir == 1u ? 0 : dir == 2u ? 1 : 2, &t, gp, &a);
    } else {
        /* a diagonal: its line's samples, as far as every axis it moves
         * along allows */
        const size_t at[3] = {i, j, k}, n[3] = {c->nx, c->ny, c->nz};
        size_t back = SIZE_MAX, ahead = SIZE_MAX;
        for (int q = 0; q < 3; q++)
            if (d[q]) {
                back = at[q] < back ? at[q] : back;
                ahead = n[q] - 1 - at[q] < ahead ? n[q] - 1 - at[q] : ahead;
            }
        const char *p = c->base + (ptrdiff_t)i * c->stride[0] + (ptrdiff_t)j * c->stride[1] +
                        (ptrdiff_t)k * c->stride[2];
        ptrdiff_t step = (ptrdiff_t)d[0] * c->stride[0] + (ptrdiff_t)d[1] * c->stride[1] +
                         (ptrdiff_t)d[2] * c->stride[2];
        double val[4], slope;
        cubic_window w = KNAME(cubic_line)(c, p, step, back, ahead, val);
        a = val[-w.first] + c->level;
        double b = val[1 - w.first] + c->level;
        t = grid_edge_clamp(isosurf__cubic_root(val, w, (c->level - a) / (b - a), &slope));
        if (gp) {
            double g0[3], g1[3];
            KNAME(cubic_gradient)(c, i, j, k, g0);
            KNAME(cubic_gradient)(c, i + d[0], j + d[1], k + d[2], g1);
            for (int q = 0; q < 3; q++)
                g[q] = g0[q] + t * (g1[q] - g0[q]);
        }
    }
    const ptrdiff_t at[3] = {(ptrdiff_t)i, (ptrdiff_t)j, (ptrdiff_t)k};
    float *out = mesh->positions + 3 * v;
    for (int q = 0; q < 3; q++)
        out[q] = (float)(c->origin[q] + ((double)at[q] + (d[q] ? t : 0.0)) * c->spacing[q]);
    if (gp)
        KNAME(cubic_normal)(c, g, d, a, mesh->normals + 3 * v);
}

/*
 * The vertices of the crossed grid edges (is[q], js[q], k) -> +axis into
 * slots first + q (edge_vertices' contract), MC_EDGE_BATCH at a time as the
 * linear batch does: a gather loop loads each inner edge's line samples -1
 * .. 2 and, with normals, the fourth-order differences across the line at
 * those four samples; the arithmetic then runs as loops over the batch
 * without branches (vector code): the cubic's coefficients, four Newton
 * steps from the linear root, the check that the cubic is monotone on the
 * edge (its one root is then the one nearest the linear root) and that the
 * steps converged, the position and the normal. Edges near the border
 * (one-sided windows) and the few that fail the check take
 * cubic_vertex_robust, whose answer is the same root: the batch is a faster
 * route to it, and each edge takes one route whatever batch it is in.
 */
static void KNAME(cubic_batch)(const mc_ctx *c, int axis, size_t k, const uint32_t *is,
                               const uint32_t *js, size_t first, size_t n, isosurf_mesh *mesh)
{
    double v[4][MC_EDGE_BATCH], dx[2][4][MC_EDGE_BATCH];
    uint8_t slow[MC_EDGE_BATCH], inner[MC_EDGE_BATCH];
    const int with_normals = c->with_normals;
    const int o0 = axis == 0 ? 1 : 0, o1 = axis == 2 ? 1 : 2;
    const size_t n3[3] = {c->nx, c->ny, c->nz};
    const ptrdiff_t step = c->stride[axis], so[2] = {c->stride[o0], c->stride[o1]};
    const char *plane = c->base + (ptrdiff_t)k * c->stride[2];
    const double level = c->level;
    /* inner: samples -1 .. 2 along the axis, and -2 .. 2 across it (with
     * normals) at each of them */
    const size_t lo_o = with_normals ? 2 : 0;
    for (size_t q = 0; q < n; q++) {
        const size_t at[3] = {is[q], js[q], k};
        int in = at[axis] >= 1 && at[axis] + 2 < n3[axis] && at[o0] >= lo_o &&
                 at[o0] + lo_o < n3[o0] && at[o1] >= lo_o && at[o1] + lo_o < n3[o1];
        inner[q] = (uint8_t)in;
        if (!in) {
            for (int r = 0; r < 4; r++)
                v[r][q] = 0;
            continue;
        }
        const char *p = plane + (ptrdiff_t)js[q] * c->stride[1] + (ptrdiff_t)is[q] * c->stride[0];
        for (int r = 0; r < 4; r++)
            v[r][q] = (double)KNAME(load)(p + (ptrdiff_t)(r - 1) * step) - level;
        if (!with_normals)
            continue;
        for (int r = 0; r < 4; r++) {
            const char *pr = p + (ptrdiff_t)(r - 1) * step;
            for (int o = 0; o < 2; o++) {
                ptrdiff_t s = so[o];
                dx[o][r][q] = ((double)KNAME(load)(pr - 2 * s) - (double)KNAME(load)(pr + 2 * s)) +
                              8.0 * ((double)KNAME(load)(pr + s) - (double)KNAME(load)(pr - s));
            }
        }
    }
    double t[MC_EDGE_BATCH], slope[MC_EDGE_BATCH], fail[MC_EDGE_BATCH];
    isosurf__cubic_batch_roots((const double(*)[CUBIC_BATCH])v, n, t, slope, fail);
    for (size_t q = 0; q < n; q++) {
        slow[q] = (uint8_t)(!inner[q] | (fail[q] != 0));
        t[q] = grid_edge_clamp(t[q]);
    }
    const ptrdiff_t at_k = (ptrdiff_t)k;
    float *pos = mesh->positions + 3 * first;
    for (size_t q = 0; q < n; q++) {
        const double at[3] = {(double)is[q], (double)js[q], (double)at_k};
        float *pq = pos + 3 * q;
        for (int a = 0; a < 3; a++)
            pq[a] = (float)(c->origin[a] + (at[a] + (a == axis ? t[q] : 0.0)) * c->spacing[a]);
    }
    if (with_normals) {
        double g[3][MC_EDGE_BATCH];
        const double scale[3] = {c->inv_spacing[axis] * c->normal_sign,
                                 c->inv_spacing[o0] / 12.0 * c->normal_sign,
                                 c->inv_spacing[o1] / 12.0 * c->normal_sign};
        isosurf__cubic_batch_normals((const double(*)[4][CUBIC_BATCH])dx, t, slope, n, scale, g,
                                     fail);
        float *nrm = mesh->normals + 3 * first;
        for (size_t q = 0; q < n; q++) {
            slow[q] |= (uint8_t)(fail[q] != 0);
            float *nq = nrm + 3 * q;
            nq[axis] = (float)g[0][q];
            nq[o0] = (float)g[1][q];
            nq[o1] = (float)g[2][q];
        }
    }
    const unsigned dir = 1u << axis;
    for (size_t q = 0; q < n; q++)
        if (slow[q])
            KNAME(cubic_vertex_robust)(c, is[q], js[q], k, dir, first + q, mesh);
}

/* Vertex `v` of the edge from (i, j, k) along d (marching tetrahedra): a
 * grid edge as mc's (a batch of one), a diagonal by the robust route. */
static void KNAME(cubic_vertex_dir)(const mc_ctx *c, size_t i, size_t j, size_t k, unsigned dir,
                                    size_t v, isosurf_mesh *mesh)
{
    if (dir == 1u || dir == 2u || dir == 4u) {
        const uint32_t i32 = (uint32_t)i, j32 = (uint32_t)j;
        KNAME(cubic_batch)(c, dir == 1u ? 0 : dir == 2u ? 1 : 2, k, &i32, &j32, v, 1, mesh);
    } else {
        KNAME(cubic_vertex_robust)(c, i, j, k, dir, v, mesh);
    }
}

static void KNAME(cubic_edge_vertices)(const mc_ctx *c, int axis, size_t k, const uint32_t *is,
                                       const uint32_t *js, size_t first, size_t n,
                                       isosurf_mesh *mesh)
{
    for (size_t q = 0; q < n; q += MC_EDGE_BATCH) {
        size_t m = n - q < MC_EDGE_BATCH ? n - q : MC_EDGE_BATCH;
        KNAME(cubic_batch)(c, axis, k, is + q, js + q, first + q, m, mesh);
    }
}

/* The dual methods' crossing of a grid edge: *t (clamped) and the outward
 * unit normal; returns 0 where the gradient gives none (or n is NULL: the
 * crossing only). */
static int KNAME(cubic_edge_crossing)(const mc_ctx *c, size_t i, size_t j, size_t k, int axis,
                                      double *t, double n[3])
{
    double g[3], a, len2 = 0;
    if (!n) { /* the crossing only (surface nets) */
        KNAME(cubic_grid_point)(c, i, j, k, axis, t, NULL, &a);
        return 0;
    }
    KNAME(cubic_grid_point)(c, i, j, k, axis, t, g, &a);
    for (int q = 0; q < 3; q++) {
        n[q] = c->normal_sign * g[q];
        len2 += n[q] * n[q];
    }
    if (!(len2 > 0) || !isfinite(len2))
        return 0;
    double inv = 1.0 / sqrt(len2);
    for (int q = 0; q < 3; q++)
        n[q] *= inv;
    return 1;
}
