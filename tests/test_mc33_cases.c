/*
 * test_mc33_cases.c - the mc33 cell logic case by case: for all 256 sign
 * patterns with many random magnitudes (and values exactly at the level),
 * the planned triangles of a cell must
 *   - have exactly the traced cycles as boundary, each edge once, in the
 *     cycle's direction (so neighbouring cells stitch and winding is outward);
 *   - use no directed edge twice, and no diagonal lying in a cube face;
 *   - form pieces that are disks (chi 1) or tunnels (chi 0), as many as the
 *     topology says, with two cycles per tunnel;
 *   - put every interior vertex on the trilinear interpolant's level set
 *     (all but 1%: the ring variants of the checked plans stay off it);
 *   - have no two triangles that intersect beyond what they share, exactly,
 *     at the crossings rounded to float (issue 28): the plans are
 *     isosurf__mc33_plan_build_checked's, which checks and replaces a
 *     crossing tube at run time (sampling of that check, not a proof);
 * and the face decisions must be those of the asymptotic decider.
 */
#include "mc33.h"
#include "mc_table.h"
#include "test_util.h"

static uint64_t rng(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 11;
}

static double trilinear(const double r[8], const double p[3])
{
    double f = 0;
    for (int c = 0; c < 8; c++) {
        double w = 1;
        for (int a = 0; a < 3; a++)
            w *= ((c >> a) & 1) ? p[a] : 1 - p[a];
        f += r[c] * w;
    }
    return f;
}

static int shares_face(int a, int b)
{
    if (a >= 12 || b >= 12)
        return 0;
    return isosurf__mc_edges_share_face(a, b);
}

typedef struct case_stats {
    long cells, tunnels, interior_vertices, far_interior, crossing, repaired;
} case_stats;

static void check_cell(const double r[8], unsigned code, int ties, case_stats *st)
{
    mc33_topology t;
    isosurf__mc33_topology_compute(r, code, ties, &t);
    double pos[12][3];
    for (int e = 0; e < 12; e++) {
        int c0, c1;
        mc_edge_corners(e, &c0, &c1);
        double s = r[c0] / (r[c0] - r[c1]);
        s = s != s ? 0.5 : s < 0.001 ? 0.001 : s > 0.999 ? 0.999 : s;
        for (int a = 0; a < 3; a++)
            pos[e][a] = (c0 >> a) & 1;
        pos[e][e >> 2] = s;
    }
    const double sp[3] = {1, 1, 1};
    mc33_frame frame = {.spacing = {1, 1, 1}};
    for (int e = 0; e < 12; e++)
        for (int a = 0; a < 3; a++)
            frame.edge[e][a] = (float)pos[e][a];
    mc33_plan plan;
    isosurf__mc33_plan_build_checked(&t, r, pos, sp, &frame, &plan);
    st->cells++;
    st->crossing += isosurf__mc33_plan_crosses(&plan, pos, &frame);
    mc33_plan plain; /* the plan without the check: what the check repairs */
    isosurf__mc33_plan_build(&t, r, pos, sp, &plain);
    st->repaired += isosurf__mc33_plan_crosses(&plain, pos, &frame);

    /* directed edge uses among refs 0..11 + interior */
    enum { NREF = 12 + MC33_MAX_INTERIOR };
    static int use[NREF][NREF];
    memset(use, 0, sizeof use);
    int bad_dir = 0, bad_chord = 0, degenerate = 0;
    for (int q = 0; q < plan.triangle_count; q++) {
        const uint8_t *tri = plan.triangles[q];
        degenerate += tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
        for (int s = 0; s < 3; s++) {
            int a = tri[s], b = tri[(s + 1) % 3];
            if (use[a][b]++)
                bad_dir++;
        }
    }
    /* boundary = directed edges without their reverse; must equal the cycles */
    int boundary = 0, on_cycles = 0;
    for (int a = 0; a < NREF; a++)
        for (int b = 0; b < NREF; b++) {
            if (!use[a][b] || use[b][a])
                continue;
            boundary++;
        }
    for (int c = 0; c < t.cycles.count; c++)
        for (int i = 0; i < t.cycles.length[c]; i++) {
            int a = t.cycles.edges[c][i], b = t.cycles.edges[c][(i + 1) % t.cycles.length[c]];
            on_cycles += use[a][b] == 1 && !use[b][a];
        }
    int cycle_edges = 0;
    for (int c = 0; c < t.cycles.count; c++)
        cycle_edges += t.cycles.length[c];
    /* interior edges: used once each way, never a chord of a cube face */
    for (int a = 0; a < 12; a++)
        for (int b = a + 1; b < 12; b++)
            if (use[a][b] && use[b][a] && shares_face(a, b))
                bad_chord++;
    CHECK_MSG(!bad_dir && !degenerate, "code %u: %d repeated directed edges, %d degenerate", code,
              bad_dir, degenerate);
    CHECK_MSG(boundary == cycle_edges && on_cycles == cycle_edges,
              "code %u: boundary %d, cycles %d, matched %d", code, boundary, cycle_edges,
              on_cycles);
    CHECK_MSG(!bad_chord, "code %u: %d diagonals in a cube face", code, bad_chord);

    /* pieces: chi = V - E + F summed must be (#disks) + 0 * (#tunnels) */
    int verts = 0;
    uint32_t seen[NREF] = {0};
    for (int q = 0; q < plan.triangle_count; q++)
        for (int s = 0; s < 3; s++)
            if (!seen[plan.triangles[q][s]]++)
                verts++;
    int edges = 0;
    for (int a = 0; a < NREF; a++)
        for (int b = 0; b < NREF; b++)
            if (use[a][b] && (!use[b][a] || a < b))
                edges++;
    int per_piece[4] = {0}, disks = 0, tunnels = 0;
    for (int c = 0; c < t.cycles.count; c++)
        per_piece[t.piece_of[c]]++;
    for (int p = 0; p < t.piece_count; p++) {
        CHECK_MSG(per_piece[p] == 1 || per_piece[p] == 2, "code %u: piece with %d cycles", code,
                  per_piece[p]);
        per_piece[p] == 1 ? disks++ : tunnels++;
    }
    CHECK_MSG(verts - edges + plan.triangle_count == disks, "code %u: chi %d, %d disks %d tunnels",
              code, verts - edges + plan.triangle_count, disks, tunnels);
    st->tunnels += tunnels;

    for (int v = 0; v < plan.interior_count; v++) {
        const double *p = plan.interior[v];
        st->interior_vertices++;
        int in_cell = p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1 && p[2] > 0 && p[2] < 1;
        CHECK(in_cell);
        if (fabs(trilinear(r, p)) > 1e-9)
            st->far_interior++;
    }
}

/* On every ambiguous face the join bit follows the asymptotic decider: the
 * bilinear saddle value against the level. */
static void check_face_decider(void)
{
    uint64_t s = 99;
    int checked = 0;
    for (int it = 0; it < 20000; it++) {
        double r[8];
        unsigned code = 0;
        for (int c = 0; c < 8; c++) {
            r[c] = (double)(rng(&s) % 2001) / 1000.0 - 1.0;
            code |= (unsigned)(r[c] >= 0) << c;
        }
        mc33_topology t;
        isosurf__mc33_topology_compute(r, code, 1, &t);
        /* bottom face z = 0: corners 0, 1, 3, 2 around it */
        double a = r[0], b = r[1], c = r[3], d = r[2];
        int amb = ((a >= 0) == (c >= 0)) && ((b >= 0) == (d >= 0)) && ((a >= 0) != (b >= 0));
        if (!amb)
            continue;
        double saddle = (a * c - b * d) / (a + c - b - d);
        int inside_join = saddle >= 0; /* the saddle belongs to the inside */
        /* if a, c are the inside pair, inside joins iff saddle >= 0; if b, d
         * are, iff saddle >= 0 as well (inside is saddle >= level) */
        CHECK_MSG((int)((t.face_join >> 4) & 1) == inside_join, "face decider, values %g %g %g %g", a,
                  b, c, d);
        checked++;
    }
    CHECK(checked > 1000);
}

int main(void)
{
    case_stats st = {0};
    uint64_t s = 12345;
    for (unsigned code = 0; code < 256; code++) {
        for (int trial = 0; trial < 400; trial++) {
            double r[8];
            for (int c = 0; c < 8; c++) {
                double mag = 0.01 + (double)(rng(&s) % 1000000) / 1000000.0;
                if (trial % 10 == 9 && rng(&s) % 3 == 0)
                    mag = 0; /* exactly at the level: inside by the tie rule */
                r[c] = (code >> c) & 1 ? mag : -(mag == 0 ? 0.5 : mag);
            }
            check_cell(r, code, 1, &st);
        }
    }
    check_face_decider();
    printf("%ld cells, %ld tunnels, %ld interior vertices (%ld off the level set), %ld with "
           "crossing triangles (%ld without the check)\n", st.cells, st.tunnels,
           st.interior_vertices, st.far_interior, st.crossing, st.repaired);
    CHECK(st.crossing == 0);
    CHECK(st.tunnels > 0);
    CHECK_MSG(st.far_interior * 100 <= st.interior_vertices,
              "%ld of %ld interior vertices off the level set", st.far_interior,
              st.interior_vertices);
    return test_finish("test_mc33_cases");
}
