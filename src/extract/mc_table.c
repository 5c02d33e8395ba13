/*
 * mc_table.c - marching-cubes case table (Lorensen & Cline 1987), generated
 * from a rule on the cube faces instead of pasted from a 256-row listing.
 *
 * Why a face rule: the original table builds its 256 cases from 15 base cases
 * by rotation and complement; complement flips the choice on ambiguous faces
 * (two diagonal corners inside, two outside), so two cells sharing such a face
 * can disagree and leave a hole. Here every face is cut by one rule that
 * depends on that face's four corners only: each maximal run of inside corners
 * along the face's boundary is cut off by one segment. On an ambiguous face
 * that separates the two inside corners. Neighbouring cells see the same four
 * corners, so they cut the shared face the same way and the surface closes.
 * The rule is invariant under every rotation and reflection of the cube, so
 * the table has the cube's full symmetry (tests/test_mc_table.c checks this).
 *
 * Orientation: walk each face's corners counter-clockwise seen from outside
 * the cube. Each segment runs from the edge where the walk enters an inside
 * run to the edge where it leaves it. Every crossed edge is entered on one of
 * its two faces and left on the other, so the segments chain into directed
 * cycles, and each cycle, triangulated in its own order, winds
 * counter-clockwise seen from the outside (f < level) side.
 *
 * Triangulation: each cycle is split into triangles without any diagonal that
 * lies in a cube face (see isosurf__mc_triangulate_polygon()), so no triangle edge can coincide
 * with one of the neighbouring cell.
 *
 * No two triangles of a cell cross (issue 28): with the first triangulation
 * found, the hexagon of cases 229 and 230 (five inside corners) folds three
 * of its five triangles through each other for about one value set in ten;
 * those two cases take instead the triangulation of their first rotated
 * image that is not one of them, rotated back (use_rotated_image). Every
 * case's triangles are tested against each other with exact predicates for
 * random edge crossings anywhere in the clamped range [margin, 1 - margin]
 * of each crossed edge, linearly interpolated or not
 * (tests/test_mc_cell_intersections.c): 0 crossing pairs; that is sampling,
 * not a proof.
 */
#include "mc_table.h"

#include <string.h>

/* Corner coordinate along axis a. */
static int corner_bit(int corner, int axis) { return (corner >> axis) & 1; }

int isosurf__mc_edge_between(int ca, int cb)
{
    int diff = ca ^ cb, axis = diff == 1 ? 0 : diff == 2 ? 1 : 2;
    int low = ca & cb, r = 0, n = 0;
    for (int a = 0; a < 3; a++) {
        if (a == axis)
            continue;
        r |= corner_bit(low, a) << n++;
    }
    return 4 * axis + r;
}

void isosurf__mc_trace_cycles(unsigned code, unsigned join, mc_cycles *out)
{
    int next[12];
    for (int e = 0; e < 12; e++)
        next[e] = -1;

    for (int axis = 0; axis < 3; axis++) {
        for (int side = 0; side < 2; side++) {
            int q[4];
            mc_face_corners(axis, side, q);
            int joined = ((join >> (2 * axis + side)) & 1) && mc_face_is_ambiguous(code, axis, side);
            for (int s = 0; s < 4; s++) {
                int prev = q[(s + 3) % 4], cur = q[s];
                int prev_in = (code >> prev) & 1, cur_in = (code >> cur) & 1;
                if (!joined) {
                    /* s starts an inside run: its entering edge leads to its
                     * leaving edge */
                    if (prev_in || !cur_in)
                        continue;
                    int enter = isosurf__mc_edge_between(prev, cur);
                    int t = s;
                    while ((code >> q[(t + 1) % 4]) & 1)
                        t = (t + 1) % 4;
                    next[enter] = isosurf__mc_edge_between(q[t], q[(t + 1) % 4]);
                } else {
                    /* an outside corner s is cut off instead: the edge that
                     * enters the inside after it leads to the one that left
                     * the inside before it */
                    if (!prev_in || cur_in)
                        continue;
                    next[isosurf__mc_edge_between(cur, q[(s + 1) % 4])] = isosurf__mc_edge_between(prev, cur);
                }
            }
        }
    }

    /* Chain the segments into cycles, starting each at its lowest edge. */
    memset(out, 0, sizeof *out);
    int seen = 0;
    for (int e = 0; e < 12; e++) {
        if (next[e] < 0 || (seen >> e) & 1)
            continue;
        int c = out->count++;
        int len = 0, x = e;
        do {
            seen |= 1 << x;
            out->edges[c][len++] = (uint8_t)x;
            x = next[x];
        } while (x != e && x >= 0 && len < 12);
        out->length[c] = len;
    }
}

void isosurf__mc_case_cycles(unsigned code, mc_cycles *out) { isosurf__mc_trace_cycles(code, 0, out); }

/* Do edges a and b lie on a common cube face? */
int isosurf__mc_edges_share_face(int a, int b)
{
    int a0, a1, b0, b1;
    mc_edge_corners(a, &a0, &a1);
    mc_edge_corners(b, &b0, &b1);
    for (int axis = 0; axis < 3; axis++) {
        int s = corner_bit(a0, axis);
        if (corner_bit(a1, axis) == s && corner_bit(b0, axis) == s && corner_bit(b1, axis) == s)
            return 1;
    }
    return 0;
}

/*
 * Triangulates one polygon without diagonals that lie in a cube face. Such a
 * diagonal joins two vertices of an ambiguous face that the polygon visits
 * twice; the neighbouring cell may use the very same segment, and four
 * triangles would then share one edge. ok[i][j] says whether the polygon
 * vertices i..j (a sub-chain closed by the chord i-j) can be triangulated;
 * apex[i][j] records the choice. Polygons have at most 12 vertices.
 */
int isosurf__mc_triangulate_polygon(const uint8_t *p, int m, uint8_t *out)
{
    int ok[12][12] = {{0}}, apex[12][12] = {{0}};
    for (int i = 0; i + 1 < m; i++)
        ok[i][i + 1] = 1;
    for (int len = 2; len < m; len++) {
        for (int i = 0; i + len < m; i++) {
            int j = i + len;
            /* the chord i-j is a diagonal unless it closes the polygon */
            if (!(i == 0 && j == m - 1) && isosurf__mc_edges_share_face(p[i], p[j]))
                continue;
            for (int k = i + 1; k < j && !ok[i][j]; k++) {
                if (ok[i][k] && ok[k][j]) {
                    ok[i][j] = 1;
                    apex[i][j] = k;
                }
            }
        }
    }
    if (!ok[0][m - 1])
        return -1;
    /* Emit triangles (i, k, j) depth first, keeping the cycle's winding. */
    int stack[24][2], top = 0, n = 0;
    stack[top][0] = 0;
    stack[top++][1] = m - 1;
    while (top) {
        int i = stack[--top][0], j = stack[top][1];
        if (j - i < 2)
            continue;
        int k = apex[i][j];
        out[3 * n] = p[i];
        out[3 * n + 1] = p[k];
        out[3 * n + 2] = p[j];
        n++;
        stack[top][0] = i;
        stack[top++][1] = k;
        stack[top][0] = k;
        stack[top++][1] = j;
    }
    return n;
}

/* The cases whose first triangulation can cross itself (see the top). */
static int folds(unsigned code)
{
    return code == 229 || code == 230;
}

static int rotate_corner(int c, const int perm[3], int flip)
{
    int q[3];
    for (int a = 0; a < 3; a++)
        q[perm[a]] = corner_bit(c, a) ^ ((flip >> a) & 1);
    return q[0] | q[1] << 1 | q[2] << 2;
}

/* Gives `code` the triangles of its image under the first rotation of the
 * cube (permutations and flips of the axes with determinant +1, in a fixed
 * order) whose image does not fold, mapped back to code's edges. A rotation
 * keeps the winding, the crossed edges and the faces (so no face diagonal
 * appears), and the geometry is congruent. */
static void use_rotated_image(mc_table *table, unsigned code)
{
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    static const int odd[6] = {0, 1, 1, 0, 0, 1};
    for (int p = 0; p < 6; p++)
        for (int flip = 0; flip < 8; flip++) {
            int mirror = odd[p] ^ (flip & 1) ^ ((flip >> 1) & 1) ^ ((flip >> 2) & 1);
            if (mirror || (p == 0 && flip == 0))
                continue;
            unsigned image = 0;
            for (int c = 0; c < 8; c++)
                if ((code >> c) & 1)
                    image |= 1u << rotate_corner(c, perms[p], flip);
            if (folds(image))
                continue;
            int back[12]; /* image's edge -> code's edge */
            for (int e = 0; e < 12; e++) {
                int c0, c1;
                mc_edge_corners(e, &c0, &c1);
                back[isosurf__mc_edge_between(rotate_corner(c0, perms[p], flip),
                                              rotate_corner(c1, perms[p], flip))] = e;
            }
            int n = table->triangle_count[image];
            for (int v = 0; v < 3 * n; v++)
                table->triangles[code][v] = (uint8_t)back[table->triangles[image][v]];
            table->triangle_count[code] = (uint8_t)n;
            return;
        }
}

void isosurf__mc_table_build(mc_table *table)
{
    memset(table, 0, sizeof *table);
    for (unsigned code = 0; code < 256; code++) {
        mc_cycles cyc;
        isosurf__mc_case_cycles(code, &cyc);
        int n = 0;
        uint16_t crossed = 0;
        for (int c = 0; c < cyc.count; c++) {
            for (int i = 0; i < cyc.length[c]; i++)
                crossed |= (uint16_t)(1u << cyc.edges[c][i]);
            int got = isosurf__mc_triangulate_polygon(cyc.edges[c], cyc.length[c], table->triangles[code] + 3 * n);
            n += got > 0 ? got : 0; /* got < 0 cannot happen: tests check every case */
        }
        table->triangle_count[code] = (uint8_t)n;
        table->crossed_edges[code] = crossed;
    }
    for (unsigned code = 0; code < 256; code++)
        if (folds(code))
            use_rotated_image(table, code);
}
