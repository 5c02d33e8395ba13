/*
 * dual_contouring.c - dual contouring (T. Ju, F. Losasso, S. Schaefer,
 * J. Warren, "Dual contouring of Hermite data", SIGGRAPH 2002) on the
 * uniform grid, with the quads and diagonals of surface nets (dual_grid.h).
 *
 * Hermite data: every crossed edge of a cell gives a crossing and a unit
 * outward normal there. Crossings come from linear interpolation of the
 * samples (kept ISOSURF_EDGE_MARGIN off the samples, as in mc), normals from
 * the central-difference gradients at the edge's two samples, interpolated
 * at the crossing. With options->dc.field (an exact field), each crossing is
 * refined by Illinois regula falsi on the field's values between the edge's
 * ends and the normal is the field's gradient there: the exact Hermite data
 * the paper assumes. (A sampled field's linear crossings are exact only where
 * the field is linear along the edge; near a box's edges and corners the
 * samples mix faces, which is why exact data matters for sharp features.)
 * Where the field's values at the ends do not bracket a root (a field that
 * disagrees with its samples), the edge keeps the sampled data.
 *
 * The vertex of a cell minimises the QEF of its Hermite data about the mass
 * point of its crossings, with singular values below options->dc.threshold
 * (default 0.1) of the largest dropped (qef.c): on a flat patch the vertex is
 * the mass point projected onto the plane, on a crease it is on the crease
 * line, at a corner on the corner. Computed in world units relative to the
 * cell's first corner, so the result does not depend on the grid's origin.
 * options->dc.clamp clamps it into its cell (shrunk by ISOSURF_EDGE_MARGIN of
 * the spacing on each side, as surface nets' relaxation), one axis at a time.
 * Its normal is the normalised mean of the cell's Hermite normals.
 *
 * Deviations from the paper: a uniform grid, as surface nets, unless
 * options->dc.adaptive_tolerance asks for the octree (dc_octree.c);
 * the QEF is solved from A^T A (qef.c), not by a QR of the rows; clamping is
 * per axis, not a constrained minimisation. A cell whose surface has several
 * pieces gets one vertex (as in surface nets), so such meshes can have
 * non-manifold vertices and edges.
 *
 * Manifold dual contouring (S. Schaefer, T. Ju, J. Warren, "Manifold dual
 * contouring", IEEE TVCG 2007), here on the uniform grid only (no octree, so
 * none of the paper's vertex clustering): one vertex per piece of each mc
 * polygon in a cell, placed by the QEF of that piece's edges alone; a
 * polygon that holds both segments of an ambiguous face is cut into two
 * pieces (mdc_components, dual_grid.h's components). The paper's finest
 * level is the dual of the mc mesh, one vertex per polygon; that dual pinches
 * where two such polygons face each other across a face, and the cut is what
 * makes the result manifold on every closed level set (isosurf.h).
 */
#include "dc_octree.h"
#include "dual_grid.h"
#include "methods.h"
#include "qef.h"

#include <math.h>
#include <string.h>

#define DC_DEFAULT_THRESHOLD 0.1
#define DC_ROOT_ITERATIONS 60

typedef struct dc_state {
    const isosurf_volume *view; /* the dtype, for samples along grid lines */
    size_t dims[3];             /* the grid's (a part's: the whole grid's) */
    double scale, offset;       /* physical value = scale * raw + offset */
    double sample_sign; /* inside is sample_sign * (physical - level) >= 0 */
    double threshold;
    int clamp;
    isosurf_field_fn field;
    void *field_user;
    double level;      /* physical level, for the field */
    double field_sign; /* inside is field_sign * (f - level) >= 0 */
} dc_state;

static int unit(double n[3])
{
    double len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(len2 > 0) || !isfinite(len2))
        return 0;
    double inv = 1.0 / sqrt(len2);
    for (int a = 0; a < 3; a++)
        n[a] *= inv;
    return 1;
}

/* field_sign * (f(x) - level) at the world point x, and the gradient. */
static double field_at(const dc_state *d, const double x[3], double g[3])
{
    return d->field_sign * (d->field(d->field_user, x, g) - d->level);
}

/*
 * Exact Hermite data on the edge from world point a along axis `axis`
 * (length h): refines *t to the field's root and writes the outward unit
 * normal. Returns 0 (leaving *t alone) when the field's end values do not
 * bracket a root or give no usable gradient.
 */
static int exact_crossing(const dc_state *d, const double a[3], int axis, double h, double *t,
                          double n[3])
{
    double x[3] = {a[0], a[1], a[2]}, g[3];
    double g0 = field_at(d, x, g);
    x[axis] = a[axis] + h;
    double g1 = field_at(d, x, g);
    if (!(isfinite(g0) && isfinite(g1)) || (g0 >= 0) == (g1 >= 0))
        return 0;
    /* Illinois: regula falsi that halves the end kept twice in a row, so
     * both ends converge (superlinearly) on a root of a piecewise-smooth f. */
    double lo = 0, hi = 1, flo = g0, fhi = g1, tm = *t;
    int kept = 0;
    for (int it = 0; it < DC_ROOT_ITERATIONS && hi - lo > 1e-13; it++) {
        tm = (lo * fhi - hi * flo) / (fhi - flo);
        if (!(tm > lo && tm < hi))
            tm = 0.5 * (lo + hi);
        x[axis] = a[axis] + tm * h;
        double fm = field_at(d, x, g);
        if (fm == 0 || !isfinite(fm))
            break;
        if ((fm >= 0) == (flo >= 0)) {
            lo = tm;
            flo = fm;
            if (kept == -1)
                fhi *= 0.5;
            kept = -1;
        } else {
            hi = tm;
            fhi = fm;
            if (kept == 1)
                flo *= 0.5;
            kept = 1;
        }
    }
    x[axis] = a[axis] + tm * h;
    field_at(d, x, g);
    for (int b = 0; b < 3; b++)
        n[b] = -d->field_sign * g[b];
    if (!unit(n))
        return 0;
    *t = tm;
    return 1;
}

/* ---- Hermite data from the samples ---- */

/* sample_sign * (f - level) at sample at[] + d * e_axis, or NaN off the grid. */
static double rel_at(const dual_ctx *c, const size_t at[3], int axis, long step)
{
    const dc_state *d = c->method;
    size_t q = at[axis];
    if (step < 0 && (size_t)(-step) > q)
        return NAN;
    q = (size_t)((long)q + step);
    if (q >= d->dims[axis])
        return NAN;
    const char *p = c->mc.base + (ptrdiff_t)at[0] * c->mc.stride[0] +
                    (ptrdiff_t)at[1] * c->mc.stride[1] + (ptrdiff_t)at[2] * c->mc.stride[2] +
                    (ptrdiff_t)step * c->mc.stride[axis];
    double raw;
    switch (d->view->dtype) { /* per sample, but only on crossed edges */
    case ISOSURF_U8: raw = *(const uint8_t *)p; break;
    case ISOSURF_I8: raw = *(const int8_t *)p; break;
    case ISOSURF_U16: { uint16_t x; memcpy(&x, p, 2); raw = x; break; }
    case ISOSURF_I16: { int16_t x; memcpy(&x, p, 2); raw = x; break; }
    case ISOSURF_U32: { uint32_t x; memcpy(&x, p, 4); raw = x; break; }
    case ISOSURF_I32: { int32_t x; memcpy(&x, p, 4); raw = x; break; }
    case ISOSURF_F32: { float x; memcpy(&x, p, 4); raw = x; break; }
    default: { double x; memcpy(&x, p, 8); raw = x; break; }
    }
    return d->sample_sign * (d->scale * raw + d->offset - d->level);
}

/* Is there a kink (a jump of the slope, as at a box's edge) in the middle of
 * a stencil? `inner`: the size of the second differences whose stencils span
 * the middle; `outer`: of those beside them. A smooth field has nearly equal
 * second differences everywhere (h^2 f''); a kink makes those that span it
 * large and the others (nearly) zero. NaN (missing samples) makes no kink. */
static int kink_between(double inner, double outer)
{
    return inner > 4.0 * outer && inner > 0;
}

/*
 * One derivative component at a sample, in sample units per cell: central
 * where the field is smooth there, one-sided (from the side whose own second
 * difference is smaller) where the central stencil straddles a kink, so that
 * a face's normal is not mixed with its neighbour's near an edge of a box.
 */
static double kink_aware_diff(const dual_ctx *c, const size_t at[3], int axis)
{
    double f0 = rel_at(c, at, axis, 0), fm = rel_at(c, at, axis, -1), fp = rel_at(c, at, axis, 1);
    if (isnan(fm) || isnan(fp)) /* the border: one-sided */
        return isnan(fp) ? f0 - fm : fp - f0;
    double fmm = rel_at(c, at, axis, -2), fpp = rel_at(c, at, axis, 2);
    double c0 = fabs(fp - 2 * f0 + fm);
    double cm = isnan(fmm) ? INFINITY : fabs(f0 - 2 * fm + fmm);
    double cp = isnan(fpp) ? INFINITY : fabs(fpp - 2 * fp + f0);
    double outer = fmin(cm, cp);
    if (!kink_between(c0, outer))
        return 0.5 * (fp - fm);
    return cm <= cp ? f0 - fm : fp - f0;
}

/* The gradient (relative value, inside positive, per world unit) at a sample. */
/* The kink-aware gradients of a cell's corners, computed once per cell on
 * demand (a corner serves up to three crossed edges). */
typedef struct corner_gradients {
    double g[8][3];
    unsigned done; /* bit q: g[q] is filled */
} corner_gradients;

static const double *corner_gradient(const dual_ctx *c, corner_gradients *cg, const size_t cell[3],
                                     int q)
{
    if (!((cg->done >> q) & 1)) {
        size_t at[3] = {cell[0] + (size_t)(q & 1), cell[1] + (size_t)((q >> 1) & 1),
                        cell[2] + (size_t)(q >> 2)};
        for (int a = 0; a < 3; a++)
            cg->g[q][a] = kink_aware_diff(c, at, a) / c->mc.spacing[a];
        cg->done |= 1u << q;
    }
    return cg->g[q];
}

/*
 * Hermite data of the edge from sample `at` (inside state f0 = r0) to at +
 * e_axis (f1) from the samples alone. Linear interpolation of f0, f1 is
 * exact where f is linear along the edge. Where the second differences say
 * the slope jumps inside the edge (kink_between), the field is taken as two
 * lines, through samples -1, 0 and through 1, 2; the root is that of the
 * line whose own side of their intersection it falls on. The normal is then
 * the gradient at the edge end on the root's side of the kink (kink-aware
 * differences), else the two ends' gradients interpolated at t.
 */
static int sampled_crossing(const dual_ctx *c, corner_gradients *cg, const size_t cell[3], int q0,
                            int axis, double *t, double n[3])
{
    int q1 = q0 | 1 << axis;
    const size_t at[3] = {cell[0] + (size_t)(q0 & 1), cell[1] + (size_t)((q0 >> 1) & 1),
                          cell[2] + (size_t)(q0 >> 2)};
    double f[6]; /* samples -2 .. 3 along the edge's line */
    for (int q = 0; q < 6; q++)
        f[q] = rel_at(c, at, axis, q - 2);
    double d2[4];
    for (int q = 0; q < 4; q++)
        d2[q] = fabs(f[q] - 2 * f[q + 1] + f[q + 2]); /* centred at q - 1 */
    int side = 0; /* -1: the crossing is on the first end's line, 1: the second's */
    double outer = fmax(isnan(d2[0]) ? 0 : d2[0], isnan(d2[3]) ? 0 : d2[3]);
    if (!isnan(d2[1]) && !isnan(d2[2]) && kink_between(d2[1] + d2[2], 2 * outer)) {
        double sa = f[2] - f[1], sb = f[4] - f[3]; /* slopes per cell, sides 0 and 1 */
        double ta = sa != 0 ? -f[2] / sa : NAN;   /* root of f0 + t sa */
        double tb = sb != 0 ? 1 - f[3] / sb : NAN; /* root of f1 + (t - 1) sb */
        double tk = sa != sb ? (f[3] - f[2] - sb) / (sa - sb) : NAN; /* where they meet */
        if (ta >= 0 && ta <= 1 && !(ta > tk)) {
            *t = ta;
            side = -1;
        } else if (tb >= 0 && tb <= 1 && !(tb < tk)) {
            *t = tb;
            side = 1;
        }
    }
    /* ISOSURF_INTERP_CUBIC away from kinks: the cubic kernel's crossing and
     * normal (cubic_kernel.h) */
    if (side == 0 && c->mc.kernel->edge_crossing)
        return c->mc.kernel->edge_crossing(&c->mc, at[0], at[1], at[2], axis, t, n);
    const double *ga = side <= 0 ? corner_gradient(c, cg, cell, q0) : NULL;
    const double *gb = side >= 0 ? corner_gradient(c, cg, cell, q1) : NULL;
    for (int q = 0; q < 3; q++) {
        double g = side < 0 ? ga[q] : side > 0 ? gb[q] : ga[q] + *t * (gb[q] - ga[q]);
        n[q] = -g; /* inside is positive: outward is down the gradient */
    }
    return unit(n);
}

/* The QEF of the Hermite data on cell (i, j, k)'s crossed edges in `edges`,
 * points relative to the cell's first corner in world units, and the sum of
 * their unit normals (dc_place; the adaptive octree, dc_octree.h). */
static void dc_cell_qef(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                        unsigned edges, qef *qp, double nsum[3])
{
    const dc_state *d = c->method;
    const double *s = c->mc.spacing;
    const size_t at[3] = {i, j, k};
    double r[8];
    qef q;
    isosurf__qef_init(&q);
    nsum[0] = nsum[1] = nsum[2] = 0;
    corner_gradients cg;
    cg.done = 0;
    c->mc.kernel->cell_values(&c->mc, i, j, k, r);
    for (int q0 = 0; q0 < 8; q0++) {
        for (int a = 0; a < 3; a++) {
            int q1 = q0 | 1 << a;
            if (q1 == q0 || ((code >> q0) & 1) == ((code >> q1) & 1))
                continue;
            /* edge 4 a + r, r from the other two coordinates (mc_table.h) */
            int lo_axis = a == 0 ? 1 : 0, hi_axis = a == 2 ? 1 : 2;
            int edge = 4 * a + ((q0 >> lo_axis) & 1) + 2 * ((q0 >> hi_axis) & 1);
            if (!((edges >> edge) & 1))
                continue;
            double t = grid_edge_clamp(r[q0] / (r[q0] - r[q1])), n[3];
            int have = 0;
            if (d->field) {
                double w[3];
                for (int b = 0; b < 3; b++)
                    w[b] = c->mc.origin[b] + (double)(at[b] + (size_t)((q0 >> b) & 1)) * s[b];
                have = exact_crossing(d, w, a, s[a], &t, n);
            }
            if (!have)
                have = sampled_crossing(c, &cg, at, q0, a, &t, n);
            /* a refined crossing is finite: the clamp keeps it off the
             * samples again */
            t = grid_edge_clamp(t);
            double x[3];
            for (int b = 0; b < 3; b++)
                x[b] = (b == a ? t : (double)((q0 >> b) & 1)) * s[b];
            isosurf__qef_add(&q, x, have ? n : NULL);
            if (have)
                for (int b = 0; b < 3; b++)
                    nsum[b] += n[b];
        }
    }
    *qp = q;
}

static void dc_place(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                     unsigned edges, double p[3], float normal[3])
{
    const dc_state *d = c->method;
    const double *s = c->mc.spacing;
    double nsum[3];
    qef q;
    dc_cell_qef(c, i, j, k, code, edges, &q, nsum);
    double y[3];
    isosurf__qef_solve(&q, d->threshold, y);
    if (!(isfinite(y[0]) && isfinite(y[1]) && isfinite(y[2])))
        for (int b = 0; b < 3; b++) /* cannot happen with finite data; be safe */
            y[b] = q.mass[b] / (double)q.points;
    for (int b = 0; b < 3; b++) {
        double v = y[b] / s[b];
        if (d->clamp) {
            if (!(v >= ISOSURF_EDGE_MARGIN))
                v = ISOSURF_EDGE_MARGIN;
            if (v > 1.0 - ISOSURF_EDGE_MARGIN)
                v = 1.0 - ISOSURF_EDGE_MARGIN;
        }
        p[b] = v;
    }
    if (!normal)
        return;
    if (unit(nsum)) {
        for (int b = 0; b < 3; b++)
            normal[b] = (float)nsum[b];
    } else { /* no usable gradient (flat, or NaN/Inf nearby): any unit vector */
        normal[0] = normal[1] = 0.0f;
        normal[2] = 1.0f;
    }
}

/*
 * Manifold dual contouring's pieces per cell. Start from the polygons of the
 * mc table (isosurf__mc_case_cycles): face-consistent, closed and manifold; the dual
 * mesh has a vertex per polygon and, per crossing, a polygon of the pieces
 * around its grid edge. That dual is manifold exactly when any two polygons
 * meet in nothing, one crossing or one segment (each vertex's link is then a
 * simple cycle and each edge lies in two triangles). Polygons of one cell
 * share nothing; polygons of two cells that share only an edge share at most
 * its crossing; polygons of face neighbours share the segments of their face
 * that both contain. So the only failure is a face with two segments (an
 * ambiguous face) lying on one polygon in each of its two cells: the dual
 * then has the edge between those two vertices twice (four triangles) and
 * both vertices pinch.
 *
 * In 36 of the 256 cases one polygon holds both segments of an ambiguous
 * face (it wraps over the two inside corners the face cuts off; the face's
 * other two corners connect through it). Such a polygon is cut in two along a
 * chord between two of its crossings, one on each of the two chains that
 * join the face's segments (each chain has an interior crossing, as two
 * edges of one face are never joined by a segment of another face), so each
 * piece holds one of the segments and no crossing of the other. Every piece
 * then meets each face in at most one segment, so no two pieces share two,
 * and a piece meets any other piece in at most one segment or one crossing:
 * the dual is manifold whatever the neighbours. This is the paper's test for
 * a manifold vertex (its patch a disk meeting the edges of each face of its
 * cell in 0 or 2 points), which the wrapping polygons, with 4 points on one
 * face, fail; the paper applies it to clustered octree cells, here it
 * decides the finest cells' vertices. The two pieces share the
 * chord's two crossings, whose dual polygons get one vertex more (a pentagon
 * where a quad was). The chord is the one that balances the two pieces'
 * sizes, then the shortest between edge midpoints, then the first.
 */

/* The face 2 * axis + side holding both edges e0 and e1, or -1. */
static int face_of_edges(int e0, int e1)
{
    int c[4];
    mc_edge_corners(e0, &c[0], &c[1]);
    mc_edge_corners(e1, &c[2], &c[3]);
    for (int a = 0; a < 3; a++) {
        int s = (c[0] >> a) & 1, same = 1;
        for (int q = 1; q < 4; q++)
            same &= ((c[q] >> a) & 1) == s;
        if (same)
            return 2 * a + s;
    }
    return -1;
}

/* Twice the midpoint of edge e, in cell units. */
static void edge_mid2(int e, int m[3])
{
    int c0, c1;
    mc_edge_corners(e, &c0, &c1);
    for (int a = 0; a < 3; a++)
        m[a] = ((c0 >> a) & 1) + ((c1 >> a) & 1);
}

/* In cycle e[0..n-1] (segment s: e[s] -> e[s+1 mod n]), two segments on one
 * face: *i < *j. Returns 0 if there are none. */
static int doubled_face(const uint8_t *e, int n, int *i, int *j)
{
    for (int s = 0; s < n; s++)
        for (int t = s + 1; t < n; t++)
            if (face_of_edges(e[s], e[(s + 1) % n]) == face_of_edges(e[t], e[(t + 1) % n])) {
                *i = s;
                *j = t;
                return 1;
            }
    return 0;
}

/* The chord x < y (positions in the cycle) that splits the cycle between
 * segments i and j: x in i+2 .. j-1, y in j+2 .. i-1+n (mod n). */
static void choose_chord(const uint8_t *e, int n, int i, int j, int *bx, int *by)
{
    long best_size = -1, best_len = 0;
    for (int x = i + 2; x <= j - 1; x++)
        for (int yy = j + 2; yy <= i - 1 + n; yy++) {
            int y = yy % n, a = yy - x + 1, b = n - (yy - x) + 1;
            long size = a > b ? a : b, len = 0;
            int p[3], q[3];
            edge_mid2(e[x], p);
            edge_mid2(e[y], q);
            for (int d = 0; d < 3; d++)
                len += (long)(p[d] - q[d]) * (p[d] - q[d]);
            if (best_size < 0 || size < best_size || (size == best_size && len < best_len)) {
                best_size = size;
                best_len = len;
                *bx = x;
                *by = y;
            }
        }
}

/* Records piece `piece` as holding segment e[s] -> e[s+1] of a cycle of
 * length n: for each end, on the side (u or v) of the segment's face. */
static void hold_segment(dual_components *parts, unsigned code, const uint8_t *e, int n, int s,
                         int piece)
{
    int face = face_of_edges(e[s], e[(s + 1) % n]);
    for (int end = 0; end < 2; end++) {
        int edge = e[(s + end) % n], axis = edge >> 2;
        int u = (axis + 1) % 3;
        parts->edges[code][piece] |= (uint16_t)(1u << edge);
        if (face >> 1 == u)
            parts->of_edge_u[code][edge] = (uint8_t)piece;
        else
            parts->of_edge_v[code][edge] = (uint8_t)piece;
    }
}

static void mdc_components(dual_components *parts)
{
    memset(parts, 0, sizeof *parts);
    for (unsigned code = 0; code < 256; code++) {
        mc_cycles cy;
        isosurf__mc_case_cycles(code, &cy);
        int pieces = 0;
        for (int q = 0; q < cy.count; q++) {
            const uint8_t *e = cy.edges[q];
            int n = cy.length[q], i, j, x = 0, y = 0;
            int split = doubled_face(e, n, &i, &j);
            if (split) {
                choose_chord(e, n, i, j, &x, &y);
                parts->two_pieces[code] |= (uint16_t)(1u << e[x] | 1u << e[y]);
            }
            /* segments x .. y-1 (cyclically) go to the second piece */
            for (int s = 0; s < n; s++) {
                int second = split && (s - x + n) % n < (y - x + n) % n;
                hold_segment(parts, code, e, n, s, pieces + second);
            }
            /* the pieces' crossings in order: the second x .. y, the first y .. x */
            int len2 = (y - x + n) % n + 1, len1 = n - len2 + 2;
            for (int t = 0; t < (split ? len1 : n); t++)
                parts->cycle[code][pieces][t] = e[(y + t) % n];
            parts->cycle_length[code][pieces] = (uint8_t)(split ? len1 : n);
            if (split) {
                for (int t = 0; t < len2; t++)
                    parts->cycle[code][pieces + 1][t] = e[(x + t) % n];
                parts->cycle_length[code][pieces + 1] = (uint8_t)len2;
            }
            pieces += 1 + split;
            ISOSURF_ASSERT(pieces <= MC_MAX_CYCLES);
        }
        parts->count[code] = (uint8_t)pieces;
    }
}

static isosurf_status extract_dual_contouring(const isosurf_volume *v, double level,
                                              const extract_call *call, int manifold,
                                              isosurf_mesh *out, isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    ISOSURF_RETURN_IF(!(o->dc.threshold >= 0 && o->dc.threshold <= 1), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract: dc.threshold = %g must be in [0, 1] (0: the default %g)",
                      o->dc.threshold, DC_DEFAULT_THRESHOLD);
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    dual_ctx *c = isosurf__calloc(&alloc, 1, sizeof *c);
    ISOSURF_RETURN_IF(!c, err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
    dual_components *parts = NULL;
    if (manifold) {
        parts = isosurf__calloc(&alloc, 1, sizeof *parts);
        if (!parts) {
            isosurf__free(&alloc, c);
            return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
        }
        mdc_components(parts);
        c->components = parts;
    }
    dc_state d = {
        .view = v,
        .dims = {v->dims[0], v->dims[1], call->part ? call->part->part.nz : v->dims[2]},
        .scale = v->value_scale == 0 ? 1.0 : v->value_scale,
        .offset = v->value_offset,
        .sample_sign = (o->flags & ISOSURF_EXTRACT_INVERT) ? -1.0 : 1.0,
        .threshold = o->dc.threshold > 0 ? o->dc.threshold : DC_DEFAULT_THRESHOLD,
        .clamp = o->dc.clamp != 0,
        .field = o->dc.field,
        .field_user = o->dc.field_user,
        .level = level,
        .field_sign = (o->flags & ISOSURF_EXTRACT_INVERT) ? -1.0 : 1.0,
    };
    c->place = dc_place;
    c->method = &d;
    isosurf_status st;
    if (!manifold && o->dc.adaptive_tolerance != 0) { /* the adaptive octree (dc_octree.h) */
        dc_octree_params p = {o->dc.adaptive_tolerance, d.threshold, d.clamp, dc_cell_qef};
        st = isosurf__dc_octree_run(c, &p, v, level, call, out, err);
    } else {
        st = isosurf__dual_grid_run(c, v, level, call, out, err);
    }
    isosurf__free(&alloc, parts);
    isosurf__free(&alloc, c);
    return st;
}

isosurf_status isosurf__extract_dc(const isosurf_volume *v, double level, const extract_call *call,
                                  isosurf_mesh *out, isosurf_error *err)
{
    return extract_dual_contouring(v, level, call, 0, out, err);
}

isosurf_status isosurf__extract_mdc(const isosurf_volume *v, double level,
                                   const extract_call *call, isosurf_mesh *out, isosurf_error *err)
{
    return extract_dual_contouring(v, level, call, 1, out, err);
}
