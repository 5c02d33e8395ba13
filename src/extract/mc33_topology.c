/*
 * mc33_topology.c - the topology of the trilinear interpolant's level set in
 * one cell: what Marching Cubes 33 (Chernyaev 1995; Lewiner et al. 2003;
 * Custodio et al. 2013, 2019) decides with its case tables and interior
 * tests, derived here from the interpolant directly.
 *
 * 1. Faces. On a face the interpolant is bilinear. With its corners in
 *    order (a, b, c, d) around the face and a, c inside, b, d outside, the
 *    inside corners join across the face iff the saddle value is inside,
 *    i.e. iff a*c - b*d >= 0 (values relative to the level; the asymptotic
 *    decider of Nielson & Hamann 1991). The product is formed from the
 *    inside pair and the outside pair whatever the cell, so the two cells
 *    sharing a face compute the same bits and decide it the same way.
 *
 * 2. Cycles. The face decisions cut each face into segments, which chain
 *    into oriented boundary cycles exactly as in mc_table.c.
 *
 * 3. Pieces. The level set inside the cell is a union of pieces, each a
 *    sphere with holes bounded by some of the cycles. A properly embedded
 *    surface splits the ball; the regions it leaves form a tree whose edges
 *    are the pieces, so a piece is fixed by the inside region and the outside
 *    region it separates. Two cycles bound the same piece iff their inside
 *    corners lie in one connected inside region of the cell AND their outside
 *    corners in one connected outside region. What is left is connectivity.
 *
 * 4. Connectivity, by a sweep in z. The slice z = t is a bilinear function
 *    with corner values linear in t, taken from the four z edges. Every
 *    component of a slice's inside contains a slice corner (a bilinear
 *    function has no interior maximum), so the inside of the cell is the
 *    union of the inside parts J_e of the four z edges (intervals of t),
 *    glued wherever two of them are joined in a common slice:
 *      - neighbours e, e' (sharing a vertical face) join iff both are inside
 *        at t = 0 or at t = 1, or their face is ambiguous and joins;
 *      - diagonal e, e' join at t = 0 / t = 1 by the bottom / top face's
 *        decision, and in between iff q(t) = r_e r_e' - r_f r_f' >= 0 for
 *        some t in J_e and J_e' (the slice's decider; f, f' the other pair).
 *        q is quadratic in t: only its vertex needs checking, the interval
 *        ends being slice corners where q < 0 or where neighbours join.
 *    The outside is handled the same way on the negated values.
 */
#include "mc33.h"
#include "mc_table.h"

#include <math.h>
#include <string.h>

/* Keeps products finite and NaN out of the deciders; NaN is outside. */
static double sanitise(double x)
{
    if (x != x)
        return -1.0;
    if (x > 1e150)
        return 1e150;
    if (x < -1e150)
        return -1e150;
    return x;
}

/* Is `x` inside under the tie rule? */
static int positive(double x, int ties) { return x > 0 || (x == 0 && ties); }

/* Union-find over the four z edges. */
static int find(int *p, int x)
{
    while (p[x] != x)
        x = p[x] = p[p[x]];
    return x;
}

static void join(int *p, int a, int b) { p[find(p, a)] = find(p, b); }

/* z edge r = x + 2y joins corner r (bottom) and r + 4 (top). Diagonal pair
 * g of the slice square (order 0, 1, 3, 2): (0, 3) with others (1, 2), and
 * (1, 2) with others (0, 3). */
static const int diagonals[2][4] = {{0, 3, 1, 2}, {1, 2, 0, 3}};

/*
 * The part of the z sweep that depends on the values, not just on the
 * signs and face decisions: bit g is set when diagonal pair g of z edges
 * joins in some slice strictly inside the cell (the slice decider q(t) >= 0
 * between their inside intervals). s[c] are the corner values (already
 * signed for this side), `pairs` this side's pairs of mc33_case (those with
 * no end wholly on the other side), face_join the per face join bits for
 * this side. Pairs already joined on the bottom or top face are not tested
 * (their bit stays 0: the join is known from face_join).
 */
static unsigned diagonal_links(const double s[8], const mc33_case_pair *pairs, int count,
                               unsigned face_join, int ties)
{
    unsigned links = 0;
    for (int n = 0; n < count; n++) {
        const mc33_case_pair *p = &pairs[n];
        if ((p->on_bottom && ((face_join >> 4) & 1)) || (p->on_top && ((face_join >> 5) & 1)))
            continue;
        int g = p->g;
        int a = diagonals[g][0], b = diagonals[g][1], o1 = diagonals[g][2], o2 = diagonals[g][3];
        /* J_a and J_b as [lo, hi] within [0, 1] */
        double lo = 0, hi = 1;
        for (int w = 0; w < 2; w++) {
            int r = w ? b : a, kind = p->end_kind[w];
            if (!kind)
                continue;
            double v0 = s[r], v1 = s[r + 4];
            double cross = v0 / (v0 - v1);
            if (!(cross >= 0 && cross <= 1))
                cross = 0.5;
            if (kind == 1)
                hi = cross < hi ? cross : hi;
            else
                lo = cross > lo ? cross : lo;
        }
        if (lo < hi) {
            /* q(t) = A t^2 + B t + C from the four z edges */
            double a0 = s[a], a1 = s[a + 4] - s[a], b0 = s[b], b1 = s[b + 4] - s[b];
            double c0 = s[o1], c1 = s[o1 + 4] - s[o1], d0 = s[o2], d1 = s[o2 + 4] - s[o2];
            double A = a1 * b1 - c1 * d1;
            double B = a0 * b1 + a1 * b0 - c0 * d1 - c1 * d0;
            double C = a0 * b0 - c0 * d0;
            if (A < 0) {
                double tv = -B / (2 * A);
                if (tv > lo && tv < hi && tv > 0 && tv < 1) {
                    double q = (A * tv + B) * tv + C;
                    if (positive(q, ties))
                        links |= 1u << g;
                }
            }
        }
    }
    return links;
}

/*
 * Components of this side of the cell ({s > 0}, or >= 0 with ties), by the
 * z sweep, from the signs (`in`), the face decisions (face_join) and the
 * diagonal links of diagonal_links. label[c] receives a component id for
 * each corner on this side, -1 for the others.
 */
static void sweep_components(unsigned in, unsigned face_join, unsigned diag_links, int label[8])
{
    int parent[4] = {0, 1, 2, 3};
    int bottom[4], top[4];
    for (int r = 0; r < 4; r++) {
        bottom[r] = (in >> r) & 1;
        top[r] = (in >> (r + 4)) & 1;
    }
    /* vertical faces between neighbouring z edges: (r, r', face bit) */
    static const int nb[4][3] = {{0, 1, 2 * 1 + 0}, /* y = 0 */
                                 {1, 3, 2 * 0 + 1}, /* x = 1 */
                                 {3, 2, 2 * 1 + 1}, /* y = 1 */
                                 {2, 0, 2 * 0 + 0}}; /* x = 0 */
    for (int n = 0; n < 4; n++) {
        int a = nb[n][0], b = nb[n][1];
        int linked = (bottom[a] && bottom[b]) || (top[a] && top[b]);
        /* one inside only at the bottom, the other only at the top: an
         * ambiguous vertical face, joined or not by its decision */
        if (!linked && ((bottom[a] && !top[a] && top[b] && !bottom[b]) ||
                        (top[a] && !bottom[a] && bottom[b] && !top[b])))
            linked = (face_join >> nb[n][2]) & 1;
        if (linked)
            join(parent, a, b);
    }
    for (int g = 0; g < 2; g++) {
        int a = diagonals[g][0], b = diagonals[g][1], o1 = diagonals[g][2], o2 = diagonals[g][3];
        int linked = (diag_links >> g) & 1;
        /* bottom face (axis 2, side 0) and top face (axis 2, side 1) */
        if (bottom[a] && bottom[b] && !bottom[o1] && !bottom[o2])
            linked |= (face_join >> 4) & 1;
        if (top[a] && top[b] && !top[o1] && !top[o2])
            linked |= (face_join >> 5) & 1;
        if (linked)
            join(parent, a, b);
    }
    for (int c = 0; c < 8; c++)
        label[c] = ((in >> c) & 1) ? find(parent, c & 3) : -1;
}

void isosurf__mc33_case_build(unsigned code, mc33_case *out)
{
    memset(out, 0, sizeof *out);
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++) {
            if (!mc_face_is_ambiguous(code, axis, side))
                continue;
            int q[4];
            mc_face_corners(axis, side, q);
            int in0 = (code >> q[0]) & 1, f = 2 * axis + side;
            uint8_t *e = out->face[out->face_count++];
            e[0] = (uint8_t)f;
            e[1] = (uint8_t)(in0 ? q[0] : q[1]); /* a, c inside */
            e[2] = (uint8_t)(in0 ? q[2] : q[3]);
            e[3] = (uint8_t)(in0 ? q[1] : q[0]); /* b, d outside */
            e[4] = (uint8_t)(in0 ? q[3] : q[2]);
            out->amb |= (uint8_t)(1u << f);
        }
    for (int sd = 0; sd < 2; sd++) {
        unsigned in = sd ? ~code & 0xffu : code;
        for (int g = 0; g < 2; g++) {
            int a = diagonals[g][0], b = diagonals[g][1], o1 = diagonals[g][2], o2 = diagonals[g][3];
            mc33_case_pair p = {(uint8_t)g, 0, 0, {0, 0}};
            int ok = 1;
            for (int w = 0; w < 2; w++) {
                int r = w ? b : a, bot = (in >> r) & 1, top = (in >> (r + 4)) & 1;
                ok &= bot || top;
                p.end_kind[w] = (uint8_t)(bot && top ? 0 : bot ? 1 : 2);
            }
            if (!ok)
                continue; /* an end wholly on the other side: never joined in a slice */
            p.on_bottom = ((in >> a) & 1) && ((in >> b) & 1) && !((in >> o1) & 1) &&
                          !((in >> o2) & 1);
            p.on_top = ((in >> (a + 4)) & 1) && ((in >> (b + 4)) & 1) &&
                       !((in >> (o1 + 4)) & 1) && !((in >> (o2 + 4)) & 1);
            out->pair[sd][out->pair_count[sd]++] = p;
        }
    }
}

unsigned isosurf__mc33_joins_for(const mc33_case *cs, const double r_in[8], int ties, double r[8])
{
    for (int c = 0; c < 8; c++)
        r[c] = sanitise(r_in[c]);
    unsigned join_in = 0;
    for (int n = 0; n < cs->face_count; n++) {
        const uint8_t *e = cs->face[n];
        if (positive(r[e[1]] * r[e[2]] - r[e[3]] * r[e[4]], ties))
            join_in |= 1u << e[0];
    }
    return join_in;
}

unsigned isosurf__mc33_links_for(const mc33_case *cs, const double r[8], unsigned join_in, int ties)
{
    double neg[8];
    for (int c = 0; c < 8; c++)
        neg[c] = -r[c];
    /* Outside joins on an ambiguous face exactly where the inside does not. */
    unsigned in_links = diagonal_links(r, cs->pair[0], cs->pair_count[0], join_in, ties);
    unsigned out_links =
        diagonal_links(neg, cs->pair[1], cs->pair_count[1], cs->amb & ~join_in, !ties);
    return in_links << 6 | out_links << 8;
}

unsigned isosurf__mc33_decisions(const double r_in[8], unsigned code, int ties)
{
    mc33_case cs;
    double r[8];
    isosurf__mc33_case_build(code, &cs);
    unsigned join_in = isosurf__mc33_joins_for(&cs, r_in, ties, r);
    return join_in | isosurf__mc33_links_for(&cs, r, join_in, ties);
}

/* The cap's decision (cap.c) is the surface's: the same face rule. */
int isosurf__mc33_face_joins(const double r_in[8], unsigned code, int axis, int side, int ties)
{
    mc33_case cs;
    double r[8];
    isosurf__mc33_case_build(code, &cs);
    return (int)((isosurf__mc33_joins_for(&cs, r_in, ties, r) >> (2 * axis + side)) & 1u);
}

void isosurf__mc33_topology_from_decisions(unsigned code, unsigned decisions, mc33_topology *t)
{
    memset(t, 0, sizeof *t);
    unsigned join_in = decisions & 63u, amb = 0;
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++)
            if (mc_face_is_ambiguous(code, axis, side))
                amb |= 1u << (2 * axis + side);
    t->code = code;
    t->face_join = join_in;
    isosurf__mc_trace_cycles(code, join_in, &t->cycles);
    int ncycles = t->cycles.count;

    for (int c = 0; c < ncycles; c++)
        t->piece_of[c] = c;
    t->piece_count = ncycles;
    if (ncycles < 2)
        return;
    int in_label[8], out_label[8];
    sweep_components(code, join_in, (decisions >> 6) & 3u, in_label);
    sweep_components(~code & 0xff, amb & ~join_in, (decisions >> 8) & 3u, out_label);

    /* A cycle's piece: (inside component, outside component) at its first
     * edge, whose two corners are one inside and one outside. */
    int key[MC_MAX_CYCLES];
    for (int c = 0; c < ncycles; c++) {
        int c0, c1;
        mc_edge_corners(t->cycles.edges[c][0], &c0, &c1);
        int inside = ((code >> c0) & 1) ? c0 : c1, outside = inside == c0 ? c1 : c0;
        key[c] = in_label[inside] * 8 + out_label[outside];
    }
    t->piece_count = 0;
    for (int c = 0; c < ncycles; c++) {
        int p = -1;
        for (int d = 0; d < c; d++)
            if (key[d] == key[c]) {
                p = t->piece_of[d];
                break;
            }
        t->piece_of[c] = p >= 0 ? p : t->piece_count++;
    }
}

void isosurf__mc33_topology_compute(const double r[8], unsigned code, int ties, mc33_topology *t)
{
    isosurf__mc33_topology_from_decisions(code, isosurf__mc33_decisions(r, code, ties), t);
}

int isosurf__mc33_case_is_simple(unsigned code)
{
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++)
            if (mc_face_is_ambiguous(code, axis, side))
                return 0;
    mc_cycles cyc;
    isosurf__mc_case_cycles(code, &cyc);
    return cyc.count <= 1;
}
