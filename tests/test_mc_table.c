/*
 * test_mc_table.c - checks the generated marching-cubes table case by case:
 * triangles only on crossed edges, every crossed edge used, each case's
 * triangles forming closed, consistently oriented disks whose boundary runs
 * on the cube faces, face consistency between neighbouring cells, invariance
 * under the 48 symmetries of the cube, and outward winding.
 */
#include "mc_table.h"
#include "test_util.h"

/* Corner coordinates. */
static void corner_xyz(int c, int p[3])
{
    p[0] = c & 1;
    p[1] = (c >> 1) & 1;
    p[2] = (c >> 2) & 1;
}

static int is_crossed(unsigned code, int e)
{
    int c0, c1;
    mc_edge_corners(e, &c0, &c1);
    return ((code >> c0) & 1) != ((code >> c1) & 1);
}

static int shares_face(int a, int b)
{
    int a0, a1, b0, b1, p[4][3];
    mc_edge_corners(a, &a0, &a1);
    mc_edge_corners(b, &b0, &b1);
    corner_xyz(a0, p[0]);
    corner_xyz(a1, p[1]);
    corner_xyz(b0, p[2]);
    corner_xyz(b1, p[3]);
    for (int ax = 0; ax < 3; ax++)
        if (p[0][ax] == p[1][ax] && p[1][ax] == p[2][ax] && p[2][ax] == p[3][ax])
            return 1;
    return 0;
}

/* Per case: used edges == crossed edges; within the case every interior
 * (edge, edge) segment is used once in each direction, and the remaining
 * boundary segments lie on cube faces, each used once. */
static void check_case_structure(const mc_table *t)
{
    for (unsigned code = 0; code < 256; code++) {
        uint16_t used = 0;
        int dir[12][12] = {{0}};
        for (int q = 0; q < t->triangle_count[code]; q++) {
            const uint8_t *tri = t->triangles[code] + 3 * q;
            CHECK(tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2]);
            for (int s = 0; s < 3; s++) {
                used |= (uint16_t)(1u << tri[s]);
                dir[tri[s]][tri[(s + 1) % 3]]++;
            }
        }
        for (int e = 0; e < 12; e++) {
            CHECK_MSG(((used >> e) & 1) == is_crossed(code, e), "case %u edge %d", code, e);
            CHECK(((t->crossed_edges[code] >> e) & 1) == is_crossed(code, e));
        }
        for (int a = 0; a < 12; a++) {
            for (int b = 0; b < 12; b++) {
                CHECK_MSG(dir[a][b] <= 1, "case %u: segment %d->%d used twice", code, a, b);
                if (dir[a][b] && !dir[b][a]) {
                    /* A boundary segment: its two edges share a cube face. */
                    int a0, a1, b0, b1;
                    mc_edge_corners(a, &a0, &a1);
                    mc_edge_corners(b, &b0, &b1);
                    int common = ~(a0 ^ a1 ^ b0 ^ b1) & 7, same = 0;
                    for (int ax = 0; ax < 3; ax++) {
                        int pa0[3], pb0[3], pa1[3], pb1[3];
                        corner_xyz(a0, pa0);
                        corner_xyz(a1, pa1);
                        corner_xyz(b0, pb0);
                        corner_xyz(b1, pb1);
                        if (pa0[ax] == pa1[ax] && pb0[ax] == pb1[ax] && pa0[ax] == pb0[ax])
                            same = 1;
                    }
                    (void)common;
                    CHECK_MSG(same, "case %u: boundary segment %d->%d not on a face", code, a, b);
                } else if (dir[a][b] && a < b && shares_face(a, b)) {
                    /* An interior diagonal in a cube face could coincide with
                     * the neighbour's: four triangles on one edge. */
                    CHECK_MSG(0, "case %u: diagonal %d-%d lies in a cube face", code, a, b);
                }
            }
        }
        /* Each crossed edge has exactly one outgoing and one incoming
         * boundary segment: the boundary is a union of cycles. */
        for (int a = 0; a < 12; a++) {
            if (!is_crossed(code, a))
                continue;
            int out = 0, in = 0;
            for (int b = 0; b < 12; b++) {
                out += dir[a][b] && !dir[b][a];
                in += dir[b][a] && !dir[a][b];
            }
            CHECK_MSG(out == 1 && in == 1, "case %u edge %d: %d out, %d in", code, a, out, in);
        }
    }
}

/* Two cells sharing a face: for every pair of cases that agree on the four
 * shared corners, the boundary segments on the shared face must be the same
 * segments traversed in opposite directions (no crack, consistent winding). */
static void face_segments(const mc_table *t, unsigned code, int axis, int side, int seg[12][12])
{
    memset(seg, 0, sizeof(int) * 144);
    int dir[12][12] = {{0}};
    for (int q = 0; q < t->triangle_count[code]; q++) {
        const uint8_t *tri = t->triangles[code] + 3 * q;
        for (int s = 0; s < 3; s++)
            dir[tri[s]][tri[(s + 1) % 3]]++;
    }
    for (int a = 0; a < 12; a++)
        for (int b = 0; b < 12; b++) {
            if (!dir[a][b] || dir[b][a])
                continue;
            int a0, a1, b0, b1, pa0[3], pa1[3], pb0[3], pb1[3];
            mc_edge_corners(a, &a0, &a1);
            mc_edge_corners(b, &b0, &b1);
            corner_xyz(a0, pa0);
            corner_xyz(a1, pa1);
            corner_xyz(b0, pb0);
            corner_xyz(b1, pb1);
            if (pa0[axis] == side && pa1[axis] == side && pb0[axis] == side && pb1[axis] == side)
                seg[a][b] = 1;
        }
}

/* Edge e of the cell below/left, seen from the neighbour across `axis`. */
static int shift_edge(int e, int axis)
{
    int c0, c1;
    mc_edge_corners(e, &c0, &c1);
    c0 ^= 1 << axis;
    c1 ^= 1 << axis;
    for (int f = 0; f < 12; f++) {
        int d0, d1;
        mc_edge_corners(f, &d0, &d1);
        if ((d0 == c0 && d1 == c1) || (d0 == c1 && d1 == c0))
            return f;
    }
    return -1;
}

static void check_face_consistency(const mc_table *t)
{
    int bad = 0;
    for (int axis = 0; axis < 3; axis++) {
        for (unsigned lo = 0; lo < 256; lo++) {
            for (unsigned hi_free = 0; hi_free < 16; hi_free++) {
                /* hi's corners on its side-0 face equal lo's side-1 corners. */
                unsigned hi = 0;
                int n = 0;
                for (int c = 0; c < 8; c++) {
                    if ((c >> axis) & 1) {
                        int below = c ^ (1 << axis);
                        (void)below;
                        if ((hi_free >> n++) & 1)
                            hi |= 1u << c;
                    } else if ((lo >> (c | (1 << axis))) & 1) {
                        hi |= 1u << c;
                    }
                }
                int s_lo[12][12], s_hi[12][12];
                face_segments(t, lo, axis, 1, s_lo);
                face_segments(t, hi, axis, 0, s_hi);
                for (int a = 0; a < 12; a++)
                    for (int b = 0; b < 12; b++) {
                        if (!s_lo[a][b])
                            continue;
                        int ha = shift_edge(a, axis), hb = shift_edge(b, axis);
                        if (!s_hi[hb][ha])
                            bad++;
                    }
                /* And nothing extra on the neighbour's side. */
                int nlo = 0, nhi = 0;
                for (int a = 0; a < 12; a++)
                    for (int b = 0; b < 12; b++) {
                        nlo += s_lo[a][b];
                        nhi += s_hi[a][b];
                    }
                if (nlo != nhi)
                    bad++;
            }
        }
    }
    CHECK_MSG(bad == 0, "%d face mismatches between neighbouring cells", bad);
}

/* The 48 symmetries: a permutation of the axes and a reflection mask. The
 * cycles (as sets of edges and their cyclic order up to the reversal that a
 * reflection causes) of case g(code) must be the images of code's cycles. */
static int map_corner(int c, const int perm[3], int flip)
{
    int p[3], q[3];
    corner_xyz(c, p);
    for (int a = 0; a < 3; a++)
        q[perm[a]] = p[a] ^ ((flip >> a) & 1);
    return q[0] | q[1] << 1 | q[2] << 2;
}

static int map_edge(int e, const int perm[3], int flip)
{
    int c0, c1;
    mc_edge_corners(e, &c0, &c1);
    int d0 = map_corner(c0, perm, flip), d1 = map_corner(c1, perm, flip);
    for (int f = 0; f < 12; f++) {
        int g0, g1;
        mc_edge_corners(f, &g0, &g1);
        if ((g0 == d0 && g1 == d1) || (g0 == d1 && g1 == d0))
            return f;
    }
    return -1;
}

static void check_symmetry(void)
{
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    static const int parity[6] = {0, 1, 1, 0, 0, 1};
    int bad = 0;
    for (int p = 0; p < 6; p++) {
        for (int flip = 0; flip < 8; flip++) {
            int mirror = parity[p] ^ (flip & 1) ^ ((flip >> 1) & 1) ^ ((flip >> 2) & 1);
            for (unsigned code = 0; code < 256; code++) {
                unsigned image = 0;
                for (int c = 0; c < 8; c++)
                    if ((code >> c) & 1)
                        image |= 1u << map_corner(c, perms[p], flip);
                mc_cycles a, b;
                isosurf__mc_case_cycles(code, &a);
                isosurf__mc_case_cycles(image, &b);
                if (a.count != b.count) {
                    bad++;
                    continue;
                }
                /* successor relation of the image cycles */
                int next_b[12];
                for (int e = 0; e < 12; e++)
                    next_b[e] = -1;
                for (int c = 0; c < b.count; c++)
                    for (int i = 0; i < b.length[c]; i++)
                        next_b[b.edges[c][i]] = b.edges[c][(i + 1) % b.length[c]];
                for (int c = 0; c < a.count; c++)
                    for (int i = 0; i < a.length[c]; i++) {
                        int x = map_edge(a.edges[c][i], perms[p], flip);
                        int y = map_edge(a.edges[c][(i + 1) % a.length[c]], perms[p], flip);
                        /* A reflection reverses orientation. */
                        if (mirror ? next_b[y] != x : next_b[x] != y)
                            bad++;
                    }
            }
        }
    }
    CHECK_MSG(bad == 0, "%d symmetry mismatches", bad);
}

/* Outward winding: with vertices at edge midpoints, the sum of triangle
 * area vectors of a case points from its inside corners towards its outside
 * corners. */
static void check_outward(const mc_table *t)
{
    for (unsigned code = 1; code < 255; code++) {
        double s[3] = {0, 0, 0}, in[3] = {0, 0, 0}, out[3] = {0, 0, 0};
        int nin = 0, nout = 0;
        for (int c = 0; c < 8; c++) {
            int p[3];
            corner_xyz(c, p);
            double *acc = ((code >> c) & 1) ? in : out;
            for (int d = 0; d < 3; d++)
                acc[d] += p[d];
            ((code >> c) & 1) ? nin++ : nout++;
        }
        for (int q = 0; q < t->triangle_count[code]; q++) {
            double v[3][3];
            for (int s2 = 0; s2 < 3; s2++) {
                int c0, c1, p0[3], p1[3];
                mc_edge_corners(t->triangles[code][3 * q + s2], &c0, &c1);
                corner_xyz(c0, p0);
                corner_xyz(c1, p1);
                for (int d = 0; d < 3; d++)
                    v[s2][d] = 0.5 * (p0[d] + p1[d]);
            }
            double e1[3], e2[3];
            for (int d = 0; d < 3; d++) {
                e1[d] = v[1][d] - v[0][d];
                e2[d] = v[2][d] - v[0][d];
            }
            s[0] += e1[1] * e2[2] - e1[2] * e2[1];
            s[1] += e1[2] * e2[0] - e1[0] * e2[2];
            s[2] += e1[0] * e2[1] - e1[1] * e2[0];
        }
        double dir = 0;
        for (int d = 0; d < 3; d++)
            dir += s[d] * (out[d] / nout - in[d] / nin);
        /* Balanced cases (e.g. checkerboards) have a zero sum; skip them. */
        double len = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        if (len > 1e-9)
            CHECK_MSG(dir > 0, "case %u winds inward", code);
    }
}

int main(void)
{
    mc_table t;
    isosurf__mc_table_build(&t);
    int max = 0;
    for (int c = 0; c < 256; c++)
        if (t.triangle_count[c] > max)
            max = t.triangle_count[c];
    CHECK(t.triangle_count[0] == 0 && t.triangle_count[255] == 0);
    CHECK(max == 5); /* the classic maximum */
    for (int c = 0; c < 8; c++)
        CHECK(t.triangle_count[1u << c] == 1 && t.triangle_count[255 ^ (1u << c)] == 1);
    check_case_structure(&t);
    check_face_consistency(&t);
    check_symmetry();
    check_outward(&t);
    return test_finish("test_mc_table");
}
