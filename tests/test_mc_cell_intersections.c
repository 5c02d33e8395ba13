/*
 * test_mc_cell_intersections.c - no two triangles of one marching-cubes cell
 * intersect beyond what they share (issue 28), for every one of the 256
 * cases of the table (mc_table.c): random corner values of the case's signs
 * (a quarter of them within 1e-6 of the level, so crossings pile up at the
 * clamp), crossings by linear interpolation, and for half of the trials
 * independent random crossings anywhere on each edge (a superset of what any
 * interpolation places), all clamped to [margin, 1 - margin] like
 * grid_edge_clamp and rounded to float; every pair of the case's triangles
 * goes through the exact rule of the self-intersection check
 * (isosurf__tri_pair_intersect). Sampling, not a proof. Triangles of
 * different cells cannot meet beyond their shared face segments (no
 * triangle lies in a cube face: no face diagonals, test_mc_table.c).
 */
#include "mc_table.h"
#include "../src/core/tri_tri.h"
#include "test_util.h"

static uint64_t state = 0x9e3779b97f4a7c15ull;

static double uniform(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return (double)(state >> 11) / 9007199254740992.0;
}

static double clamp_t(double t)
{
    const double m = ISOSURF_EDGE_MARGIN;
    return t < m ? m : t > 1 - m ? 1 - m : t;
}

/* Crossing pairs of case `code` over `trials` value sets. */
static long case_hits(const mc_table *t, unsigned code, int trials)
{
    int n = t->triangle_count[code];
    long hits = 0;
    for (int trial = 0; n > 1 && trial < trials; trial++) {
        double f[8], pos[12][3];
        for (int c = 0; c < 8; c++) {
            double u = uniform();
            if (trial % 4 == 0 && u < 0.5)
                u *= 1e-6;
            f[c] = ((code >> c) & 1) ? u : -u - 1e-9;
        }
        for (int e = 0; e < 12; e++) {
            int c0, c1;
            mc_edge_corners(e, &c0, &c1);
            double x = trial & 1 ? uniform() : -f[c0] / (f[c1] - f[c0]);
            x = clamp_t(x);
            for (int a = 0; a < 3; a++) {
                double x0 = (c0 >> a) & 1, x1 = (c1 >> a) & 1;
                pos[e][a] = (float)(x0 + x * (x1 - x0));
            }
        }
        for (int a = 0; a < n; a++)
            for (int b = a + 1; b < n; b++) {
                double p[3][3], q[3][3];
                uint32_t ip[3], iq[3];
                for (int v = 0; v < 3; v++) {
                    ip[v] = t->triangles[code][3 * a + v];
                    iq[v] = t->triangles[code][3 * b + v];
                    for (int k = 0; k < 3; k++) {
                        p[v][k] = pos[ip[v]][k];
                        q[v][k] = pos[iq[v]][k];
                    }
                }
                CHECK(!isosurf__tri_degenerate(p) && !isosurf__tri_degenerate(q));
                hits += isosurf__tri_pair_intersect(p, ip, q, iq);
            }
    }
    return hits;
}

int main(void)
{
    static mc_table t;
    isosurf__mc_table_build(&t);
    long total = 0;
    int bad = 0;
    for (unsigned code = 0; code < 256; code++) {
        long h = case_hits(&t, code, 20000);
        if (h)
            printf("case %u: %ld crossing pairs\n", code, h);
        total += h;
        bad += h > 0;
    }
    printf("256 cases x 20000 value sets: %ld crossing pairs in %d cases\n", total, bad);
    CHECK(total == 0);
    return test_finish("test_mc_cell_intersections");
}
