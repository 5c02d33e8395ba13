/*
 * unstructured_cells.c - the surface inside one cell of an unstructured grid
 * (unstructured_cells.h).
 *
 * Tetrahedra: marching tetrahedra (Doi & Koide 1991): a triangle where one
 * or three corners are inside, a quad split into two triangles where two
 * are, every vertex on a crossed edge.
 *
 * Hexahedra: mc33 as the grid method does it (mc.c with mc33_cells.c): the
 * marching-cubes table for the cases it is right for
 * (isosurf__mc33_case_is_simple), the topology of the trilinear interpolant
 * (mc33_topology.c) and its triangles (mc33_plan.c) for the others. The
 * hexahedron's corners are put in marching cubes' order, so a cell of a
 * regular grid gets the triangles, in their order, that mc33 gives the grid
 * cell. mc33's geometry (short diagonals, interior vertices) is worked out
 * in the cell's local coordinates, with the mean length of its edges along
 * each local axis as the spacing; interior vertices are mapped to the world
 * trilinearly.
 *
 * Wedges and pyramids: hexahedra with collapsed edges (corner tables below).
 * A collapsed edge joins a point to itself and is never crossed; the face
 * of a wedge that collapses onto one edge holds no surface but a segment
 * between two copies of one edge's vertex, dropped. Each boundary cycle of
 * the cell (isosurf__mc_trace_cycles, with mc33's asymptotic decider on
 * ambiguous quadrilateral faces) is one disk, triangulated without
 * diagonals in a face where that is possible (isosurf__mc_triangulate_polygon),
 * else fanned. The deviation from the "split by a rule on global
 * node ids": a split of a quadrilateral face into two triangles cuts the
 * face unlike a hexahedron beside it (two adjacent inside corners give a
 * vertex on the diagonal that the hexahedron does not have), so a wedge or
 * pyramid next to a hexahedron would leave a crack; deciding the quadrilateral
 * faces as the hexahedra do keeps every shared face alike, and triangular
 * faces are cut alike by any rule.
 */
#include "unstructured_cells.h"
#include "../extract/grid.h"

#include <math.h>
#include <string.h>

const uint8_t isosurf__tet_edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/* The file's node of each marching-cubes corner, per type. */
static const uint8_t hex_corners[8] = {0, 1, 3, 2, 4, 5, 7, 6};
static const uint8_t wedge_corners[8] = {0, 2, 1, 1, 3, 5, 4, 4};
static const uint8_t pyramid_corners[8] = {0, 1, 3, 2, 4, 4, 4, 4};

int isosurf__ucell_node_count(unsigned type)
{
    switch (type) {
    case ISOSURF_CELL_TETRA:
        return 4;
    case ISOSURF_CELL_HEXAHEDRON:
        return 8;
    case ISOSURF_CELL_WEDGE:
        return 6;
    case ISOSURF_CELL_PYRAMID:
        return 5;
    default:
        return 0;
    }
}

const char *isosurf__ucell_type_name(unsigned type)
{
    switch (type) {
    case ISOSURF_CELL_TETRA:
        return "tetra";
    case ISOSURF_CELL_HEXAHEDRON:
        return "hexahedron";
    case ISOSURF_CELL_WEDGE:
        return "wedge";
    case ISOSURF_CELL_PYRAMID:
        return "pyramid";
    default:
        return "unknown";
    }
}

static int tet_edge(int a, int b)
{
    for (int e = 0; e < 6; e++)
        if ((isosurf__tet_edges[e][0] == a && isosurf__tet_edges[e][1] == b) ||
            (isosurf__tet_edges[e][0] == b && isosurf__tet_edges[e][1] == a))
            return e;
    return 0;
}

/* The first even permutation of (0, 1, 2, 3) that starts with `lead`
 * (n of them): it keeps the tetrahedron's orientation. */
static void even_permutation(const int *lead, int n, int out[4])
{
    static const int perms[12][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 0, 3, 2},
                                     {1, 2, 0, 3}, {1, 3, 2, 0}, {2, 0, 1, 3}, {2, 1, 3, 0},
                                     {2, 3, 0, 1}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 2, 1, 0}};
    for (int p = 0; p < 12; p++) {
        int ok = 1;
        for (int i = 0; i < n; i++)
            ok &= perms[p][i] == lead[i];
        if (ok) {
            memcpy(out, perms[p], sizeof perms[p]);
            return;
        }
    }
}

/*
 * The tetrahedron's cases. For a positive tetrahedron (a, b, c, d) the
 * triangle of the edges ab, ac, ad faces away from a, and the quad of ac,
 * ad, bd, bc away from the edge ab: outward when a (and b) is the inside.
 */
static void tet_table_build(ucell_tables *t)
{
    for (unsigned code = 0; code < 16; code++) {
        int in[4], out[4], ni = 0, no = 0;
        for (int q = 0; q < 4; q++) {
            if ((code >> q) & 1)
                in[ni++] = q;
            else
                out[no++] = q;
        }
        uint8_t *tri = t->tet_triangles[code];
        t->tet_count[code] = 0;
        if (ni == 1 || ni == 3) {
            int lone = ni == 1 ? in[0] : out[0], p[4];
            even_permutation(&lone, 1, p);
            int e1 = tet_edge(p[0], p[1]), e2 = tet_edge(p[0], p[2]), e3 = tet_edge(p[0], p[3]);
            tri[0] = (uint8_t)e1;
            tri[1] = (uint8_t)(ni == 1 ? e2 : e3);
            tri[2] = (uint8_t)(ni == 1 ? e3 : e2);
            t->tet_count[code] = 1;
        } else if (ni == 2) {
            int p[4];
            even_permutation(in, 2, p); /* every ordered pair leads one even permutation */
            int ac = tet_edge(p[0], p[2]), ad = tet_edge(p[0], p[3]), bd = tet_edge(p[1], p[3]),
                bc = tet_edge(p[1], p[2]);
            const int q[6] = {ac, ad, bd, ac, bd, bc};
            for (int i = 0; i < 6; i++)
                tri[i] = (uint8_t)q[i];
            t->tet_count[code] = 2;
        }
    }
}

void isosurf__ucell_tables_build(ucell_tables *t)
{
    isosurf__mc_table_build(&t->table);
    for (unsigned code = 0; code < 256; code++) {
        t->simple[code] = (uint8_t)isosurf__mc33_case_is_simple(code);
        isosurf__mc33_case_build(code, &t->cases[code]);
    }
    tet_table_build(t);
}

static int inside(double v, double level, int invert)
{
    return invert ? v < level : v >= level;
}

void isosurf__ucell_load(const isosurf_unstructured_grid *g, const double *values, size_t c,
                         double level, int invert, ucell *cell)
{
    const int64_t *n = g->connectivity + g->offsets[c];
    unsigned type = g->cell_types[c];
    const uint8_t *map = type == ISOSURF_CELL_HEXAHEDRON ? hex_corners
                         : type == ISOSURF_CELL_WEDGE    ? wedge_corners
                                                         : pyramid_corners;
    int corners = type == ISOSURF_CELL_TETRA ? 4 : 8;
    cell->is_tet = type == ISOSURF_CELL_TETRA;
    cell->code = 0;
    for (int q = 0; q < corners; q++) {
        int64_t p = cell->is_tet ? n[q] : n[map[q]];
        cell->node[q] = p;
        if (values) {
            cell->value[q] = values[p];
            cell->code |= (unsigned)inside(cell->value[q], level, invert) << q;
        }
    }
}

void isosurf__ucell_edge_corners(const ucell *cell, int e, int *c0, int *c1)
{
    if (cell->is_tet) {
        *c0 = isosurf__tet_edges[e][0];
        *c1 = isosurf__tet_edges[e][1];
    } else {
        mc_edge_corners(e, c0, c1);
    }
}

void isosurf__ucell_edge_nodes(const ucell *cell, int e, int64_t *a, int64_t *b)
{
    int c0, c1;
    isosurf__ucell_edge_corners(cell, e, &c0, &c1);
    *a = cell->node[c0];
    *b = cell->node[c1];
}

static int same_edge(const ucell *cell, int e, int f)
{
    int64_t a, b, c, d;
    isosurf__ucell_edge_nodes(cell, e, &a, &b);
    isosurf__ucell_edge_nodes(cell, f, &c, &d);
    return (a == c && b == d) || (a == d && b == c);
}

/* mc33's cell, as mc33_cells.c's isosurf__mc33_cell_plan works it out. */
static void hex_plan(const isosurf_unstructured_grid *g, const ucell *cell, const double r[8],
                     int ties, ucell_plan *plan)
{
    double pos[12][3], spacing[3] = {0, 0, 0};
    for (int q = 0; q < 12; q++) {
        int c0, c1;
        mc_edge_corners(q, &c0, &c1);
        double t = grid_edge_clamp(r[c0] / (r[c0] - r[c1]));
        for (int a = 0; a < 3; a++)
            pos[q][a] = (double)((c0 >> a) & 1);
        pos[q][q >> 2] = t;
        const double *p0 = g->points + 3 * cell->node[c0], *p1 = g->points + 3 * cell->node[c1];
        double len2 = 0;
        for (int a = 0; a < 3; a++)
            len2 += (p1[a] - p0[a]) * (p1[a] - p0[a]);
        spacing[q >> 2] += 0.25 * sqrt(len2);
    }
    for (int a = 0; a < 3; a++)
        if (!(spacing[a] > 0))
            spacing[a] = 1;
    mc33_topology topo;
    mc33_plan mp;
    isosurf__mc33_topology_compute(r, cell->code, ties, &topo);
    isosurf__mc33_plan_build_checked(&topo, r, pos, spacing, NULL, &mp); /* issue 28 */
    plan->triangle_count = mp.triangle_count;
    memcpy(plan->triangles, mp.triangles, 3 * (size_t)mp.triangle_count);
    plan->interior_count = mp.interior_count;
    memcpy(plan->interior, mp.interior, sizeof(double) * 3 * (size_t)mp.interior_count);
}

/* A wedge's or pyramid's cycles, each one disk. */
static void collapsed_plan(const ucell_tables *t, const ucell *cell, const double r[8], int ties,
                           ucell_plan *plan)
{
    double rs[8];
    unsigned joins = isosurf__mc33_joins_for(&t->cases[cell->code], r, ties, rs);
    mc_cycles cyc;
    isosurf__mc_trace_cycles(cell->code, joins, &cyc);
    for (int k = 0; k < cyc.count; k++) {
        uint8_t poly[12];
        int m = 0;
        for (int i = 0; i < cyc.length[k]; i++) {
            int e = cyc.edges[k][i];
            if (m && same_edge(cell, poly[m - 1], e))
                continue;
            poly[m++] = (uint8_t)e;
        }
        while (m > 1 && same_edge(cell, poly[m - 1], poly[0]))
            m--;
        if (m < 3)
            continue;
        uint8_t tri[3 * 10];
        int n = isosurf__mc_triangulate_polygon(poly, m, tri);
        if (n < 0) { /* a fan from the first vertex */
            n = m - 2;
            for (int i = 0; i < n; i++) {
                tri[3 * i] = poly[0];
                tri[3 * i + 1] = poly[i + 1];
                tri[3 * i + 2] = poly[i + 2];
            }
        }
        for (int i = 0; i < n && plan->triangle_count < UCELL_MAX_TRIANGLES; i++) {
            memcpy(plan->triangles[plan->triangle_count], tri + 3 * i, 3);
            plan->triangle_count++;
        }
    }
}

void isosurf__ucell_plan(const ucell_tables *t, const isosurf_unstructured_grid *g,
                         const ucell *cell, double level, int invert, ucell_plan *plan)
{
    plan->triangle_count = 0;
    plan->interior_count = 0;
    unsigned code = cell->code;
    if (cell->is_tet) {
        plan->triangle_count = t->tet_count[code];
        memcpy(plan->triangles, t->tet_triangles[code], 3 * (size_t)plan->triangle_count);
        return;
    }
    if (code == 0 || code == 255)
        return;
    int collapsed = 0;
    for (int e = 0; e < 12 && !collapsed; e++) {
        int c0, c1;
        mc_edge_corners(e, &c0, &c1);
        collapsed = cell->node[c0] == cell->node[c1];
    }
    if (!collapsed && t->simple[code]) {
        plan->triangle_count = t->table.triangle_count[code];
        memcpy(plan->triangles, t->table.triangles[code], 3 * (size_t)plan->triangle_count);
        return;
    }
    double r[8], sign = invert ? -1.0 : 1.0;
    for (int q = 0; q < 8; q++)
        r[q] = sign * (cell->value[q] - level);
    if (collapsed)
        collapsed_plan(t, cell, r, !invert, plan);
    else
        hex_plan(g, cell, r, !invert, plan);
}

void isosurf__ucell_interior_mix(const double *data, unsigned comps, const ucell *cell,
                                 const double p[3], double *out)
{
    for (unsigned k = 0; k < comps; k++)
        out[k] = 0;
    for (int c = 0; c < 8; c++) {
        double w = 1;
        for (int a = 0; a < 3; a++)
            w *= ((c >> a) & 1) ? p[a] : 1 - p[a];
        const double *x = data + (size_t)comps * (size_t)cell->node[c];
        for (unsigned k = 0; k < comps; k++)
            out[k] += w * x[k];
    }
}

void isosurf__ucell_interior_point(const isosurf_unstructured_grid *g, const ucell *cell,
                                   const double p[3], double out[3])
{
    isosurf__ucell_interior_mix(g->points, 3, cell, p, out);
}
