/*
 * mpi_check.c - isosurf_mpi_check: isosurf_mesh_check's report of the whole
 * mesh from every rank's part (isosurf_mpi.h), by reductions of per-rank
 * partial reports; no rank ever holds more than its part and the
 * triangles of its neighbours that touch its vertices.
 *
 * The whole mesh is the ranks' parts in rank order; vertex g belongs to the
 * rank whose range [first[r], first[r + 1]) holds it. A part's triangles
 * use its own vertices and a few of another rank's (the layer beside the
 * plane between them). The check's counts are all attributed to vertices
 * or to triangles, so each is counted where the whole of it is known:
 *
 *   1. Every triangle that uses another rank's vertex is sent to that
 *      vertex's owner (MPI_Alltoallv of 12-byte records in whole-mesh ids).
 *      The owner of v then has every triangle around v: its own and the
 *      ones it received.
 *   2. Each rank renumbers its part, the triangles it received and the
 *      other ranks' vertices they use ("ghosts") monotonically into one
 *      small mesh and runs isosurf_mesh_check_part on it: referenced and
 *      non-manifold vertices and the bounding box over its own vertices,
 *      the edges at their smaller end when that end is its own (as
 *      isosurf_mesh_check counts them, so each edge once, with all its
 *      uses), and the components of its own triangles.
 *   3. Components: the parts' components are joined where a vertex is
 *      used by triangles of several ranks. Each triangle sent in step 1
 *      carries its component (second exchange); the owner of a shared
 *      vertex lists the pairs of components that meet there (deduplicated),
 *      rank 0 gathers those pairs (a few per component cut by a plane, not
 *      the mesh) and counts the joins with a union-find: components = the
 *      parts' sum - joins.
 *   4. Area and volume: the check sums per-triangle terms in triangle
 *      order, around the bounding box's centre, in double; a reduction in
 *      another order would change the last bits. So the centre comes from
 *      an MPI_Allreduce of the boxes, every rank computes its triangles'
 *      terms (the owners send back the ghosts' positions, third exchange),
 *      and the running sums pass from rank to rank (only additions are
 *      left in that chain, which is the cost of the same bits).
 *   5. Sums (MPI_Allreduce) of the counts; euler, closed and genus as the
 *      check derives them.
 */
#include "mpi_file.h"
#include "union_find.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct check_run {
    MPI_Comm comm;
    int rank, size;
    const isosurf_mesh *part;
    unsigned long long *first; /* size + 1 entries */
    uint32_t lo, hi;           /* this rank's vertices [lo, hi) */
    MPI_Datatype tri_type, pos_type;
    /* step 1 */
    int *send_counts, *send_displs, *recv_counts, *recv_displs;
    size_t sent, received;
    uint32_t *send_tris; /* sent: the triangle of each record */
    uint32_t *send_recs; /* 3 * sent whole-mesh ids */
    uint32_t *recv_recs; /* 3 * received */
    /* step 2 */
    uint32_t *ghosts; /* sorted, unique */
    size_t ghost_count, below;
    isosurf_mesh local;
    uint32_t *labels; /* local.vertex_count */
    isosurf_mesh_report partial;
} check_run;

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

static int cmp_u64_pair(const void *a, const void *b)
{
    const uint64_t *x = a, *y = b;
    if (x[0] != y[0])
        return x[0] < y[0] ? -1 : 1;
    return x[1] < y[1] ? -1 : x[1] > y[1];
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* The rank that owns vertex g: the last r with first[r] <= g (ranks
 * without vertices share their first with the next rank). */
static int owner_of(const check_run *c, uint32_t g)
{
    int a = 0, b = c->size; /* first[a] <= g < first[b] */
    while (b - a > 1) {
        int m = a + (b - a) / 2;
        if (c->first[m] <= g)
            a = m;
        else
            b = m;
    }
    return a;
}

static int own(const check_run *c, uint32_t g)
{
    return g >= c->lo && g < c->hi;
}

/* The whole-mesh id of corner h of this rank's part (indices relative to
 * its first vertex, modulo 2^32). */
static uint32_t global_id(const check_run *c, size_t h)
{
    return c->lo + c->part->indices[h];
}

/* The other ranks a triangle uses vertices of (at most 3), in dst. */
static int foreign_owners(const check_run *c, size_t t, int dst[3])
{
    int n = 0;
    for (int k = 0; k < 3; k++) {
        uint32_t g = global_id(c, 3 * t + (size_t)k);
        if (own(c, g))
            continue;
        int o = owner_of(c, g), seen = 0;
        for (int i = 0; i < n; i++)
            seen |= dst[i] == o;
        if (!seen)
            dst[n++] = o;
    }
    return n;
}

static isosurf_status no_memory(isosurf_error *err)
{
    return mpi_fail(err, ISOSURF_ERR_NO_MEMORY, "check: cannot allocate the check's work space");
}

/* Counts to displacements; fails where a count passes an int. */
static int displs_of(const int *counts, int *displs, int size)
{
    long long at = 0;
    for (int r = 0; r < size; r++) {
        displs[r] = (int)at;
        at += counts[r];
        if (at > INT_MAX)
            return 0;
    }
    return 1;
}

/* Step 1: the triangles that use other ranks' vertices, to their owners. */
static isosurf_status send_triangles(check_run *c, isosurf_error *err)
{
    const isosurf_mesh *p = c->part;
    int n = c->size;
    c->send_counts = calloc((size_t)n, sizeof(int));
    c->send_displs = calloc((size_t)n, sizeof(int));
    c->recv_counts = calloc((size_t)n, sizeof(int));
    c->recv_displs = calloc((size_t)n, sizeof(int));
    if (!c->send_counts || !c->send_displs || !c->recv_counts || !c->recv_displs)
        return no_memory(err);
    int dst[3];
    size_t sent = 0;
    for (size_t t = 0; t < p->triangle_count; t++) {
        int k = foreign_owners(c, t, dst);
        for (int i = 0; i < k; i++)
            c->send_counts[dst[i]]++;
        sent += (size_t)k;
    }
    if (!displs_of(c->send_counts, c->send_displs, n))
        return mpi_fail(err, ISOSURF_ERR_TOO_LARGE,
                        "check: too many triangles on the planes "
                        "between ranks");
    c->sent = sent;
    c->send_tris = malloc((sent ? sent : 1) * sizeof *c->send_tris);
    c->send_recs = malloc((sent ? sent : 1) * 3 * sizeof *c->send_recs);
    int *at = calloc((size_t)n, sizeof(int));
    if (!c->send_tris || !c->send_recs || !at) {
        free(at);
        return no_memory(err);
    }
    memcpy(at, c->send_displs, (size_t)n * sizeof(int));
    for (size_t t = 0; t < p->triangle_count; t++) {
        int k = foreign_owners(c, t, dst);
        for (int i = 0; i < k; i++) {
            size_t j = (size_t)at[dst[i]]++;
            c->send_tris[j] = (uint32_t)t;
            for (int q = 0; q < 3; q++)
                c->send_recs[3 * j + (size_t)q] = global_id(c, 3 * t + (size_t)q);
        }
    }
    free(at);
    return ISOSURF_OK;
}

/* Collective, after send_triangles agreed: the exchange itself. */
static isosurf_status receive_triangles(check_run *c, isosurf_error *err)
{
    MPI_Alltoall(c->send_counts, 1, MPI_INT, c->recv_counts, 1, MPI_INT, c->comm);
    isosurf_status st = ISOSURF_OK;
    if (!displs_of(c->recv_counts, c->recv_displs, c->size)) {
        st = mpi_fail(err, ISOSURF_ERR_TOO_LARGE,
                      "check: too many triangles on the planes "
                      "between ranks");
    } else {
        c->received = (size_t)c->recv_displs[c->size - 1] + (size_t)c->recv_counts[c->size - 1];
        c->recv_recs = malloc((c->received ? c->received : 1) * 3 * sizeof *c->recv_recs);
        if (!c->recv_recs)
            st = no_memory(err);
    }
    /* the exchange only where every rank has its buffer */
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) != ISOSURF_OK)
        return st;
    MPI_Alltoallv(c->send_recs, c->send_counts, c->send_displs, c->tri_type, c->recv_recs,
                  c->recv_counts, c->recv_displs, c->tri_type, c->comm);
    return ISOSURF_OK;
}

/* Local index of whole-mesh vertex g: ghosts below, own, ghosts above. */
static uint32_t local_of(const check_run *c, uint32_t g)
{
    if (own(c, g))
        return (uint32_t)(c->below + (g - c->lo));
    uint32_t *at = bsearch(&g, c->ghosts, c->ghost_count, sizeof g, cmp_u32);
    size_t k = (size_t)(at - c->ghosts);
    return (uint32_t)(k < c->below ? k : k + (c->hi - c->lo));
}

/* Step 2: the part, the received triangles and the ghosts as one mesh. */
static isosurf_status build_local(check_run *c, isosurf_error *err)
{
    const isosurf_mesh *p = c->part;
    size_t candidates = 3 * (c->sent + c->received), ng = 0;
    c->ghosts = malloc((candidates ? candidates : 1) * sizeof *c->ghosts);
    if (!c->ghosts)
        return no_memory(err);
    for (size_t i = 0; i < 3 * c->sent; i++)
        if (!own(c, c->send_recs[i]))
            c->ghosts[ng++] = c->send_recs[i];
    for (size_t i = 0; i < 3 * c->received; i++)
        if (!own(c, c->recv_recs[i]))
            c->ghosts[ng++] = c->recv_recs[i];
    qsort(c->ghosts, ng, sizeof *c->ghosts, cmp_u32);
    size_t u = 0;
    for (size_t i = 0; i < ng; i++)
        if (u == 0 || c->ghosts[u - 1] != c->ghosts[i])
            c->ghosts[u++] = c->ghosts[i];
    c->ghost_count = u;
    c->below = 0;
    while (c->below < u && c->ghosts[c->below] < c->lo)
        c->below++;
    size_t nv = p->vertex_count, nl = nv + u, nt = p->triangle_count + c->received;
    isosurf_mesh *m = &c->local;
    m->vertex_count = nl;
    m->triangle_count = nt;
    m->positions = calloc(3 * (nl ? nl : 1), sizeof *m->positions);
    m->indices = malloc(3 * (nt ? nt : 1) * sizeof *m->indices);
    c->labels = malloc((nl ? nl : 1) * sizeof *c->labels);
    if (!m->positions || !m->indices || !c->labels)
        return no_memory(err);
    if (nv)
        memcpy(m->positions + 3 * c->below, p->positions, 3 * nv * sizeof *m->positions);
    for (size_t h = 0; h < 3 * p->triangle_count; h++) {
        uint32_t i = p->indices[h];
        m->indices[h] = i < nv ? (uint32_t)(c->below + i) : local_of(c, global_id(c, h));
    }
    for (size_t h = 0; h < 3 * c->received; h++)
        m->indices[3 * p->triangle_count + h] = local_of(c, c->recv_recs[h]);
    isosurf_mesh_check_range range = {c->below, c->below + nv, 0, p->triangle_count, c->labels};
    return isosurf_mesh_check_part(m, &range, &c->partial, NULL, err);
}

/* Step 3: the pairs of components that meet at this rank's vertices
 * (labels of the triangles sent to it, whole-mesh node ids rank << 32 |
 * label), deduplicated; rank 0 counts the joins. Returns the joins on
 * every rank in *joins. */
static isosurf_status join_components(check_run *c, unsigned long long *joins, isosurf_error *err)
{
    isosurf_status st = ISOSURF_OK;
    uint32_t *send_labels = malloc((c->sent ? c->sent : 1) * sizeof *send_labels);
    uint32_t *recv_labels = malloc((c->received ? c->received : 1) * sizeof *recv_labels);
    uint64_t *seen = malloc((c->received ? 3 * c->received : 1) * 2 * sizeof *seen);
    uint64_t *pairs = NULL, *all = NULL;
    int *counts = NULL, *displs = NULL;
    if (!send_labels || !recv_labels || !seen)
        st = no_memory(err);
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) != ISOSURF_OK)
        goto done;
    for (size_t j = 0; j < c->sent; j++)
        send_labels[j] = c->labels[c->local.indices[3 * (size_t)c->send_tris[j]]];
    MPI_Alltoallv(send_labels, c->send_counts, c->send_displs, MPI_UINT32_T, recv_labels,
                  c->recv_counts, c->recv_displs, MPI_UINT32_T, c->comm);
    /* (own vertex, node) for each received triangle's corner that is ours */
    size_t ns = 0;
    for (int s = 0; s < c->size; s++)
        for (int i = c->recv_displs[s]; i < c->recv_displs[s] + c->recv_counts[s]; i++)
            for (int k = 0; k < 3; k++) {
                uint32_t g = c->recv_recs[3 * (size_t)i + (size_t)k];
                if (!own(c, g))
                    continue;
                seen[2 * ns] = g;
                seen[2 * ns + 1] = (uint64_t)s << 32 | recv_labels[i];
                ns++;
            }
    qsort(seen, ns, 2 * sizeof *seen, cmp_u64_pair);
    /* per vertex: each node joined to the vertex's own component, or to
     * the first of them where none of ours uses it; written over `seen` */
    size_t np = 0;
    for (size_t a = 0; a < ns;) {
        size_t b = a;
        while (b < ns && seen[2 * b] == seen[2 * a])
            b++;
        uint32_t mine = c->labels[c->below + (seen[2 * a] - c->lo)];
        uint64_t anchor = mine != UINT32_MAX ? (uint64_t)c->rank << 32 | mine : seen[2 * a + 1];
        for (size_t i = a; i < b; i++)
            if (seen[2 * i + 1] != anchor) {
                seen[2 * np] = anchor;
                seen[2 * np + 1] = seen[2 * i + 1];
                np++;
            }
        a = b;
    }
    qsort(seen, np, 2 * sizeof *seen, cmp_u64_pair);
    size_t u = 0;
    for (size_t i = 0; i < np; i++)
        if (u == 0 || seen[2 * u - 2] != seen[2 * i] || seen[2 * u - 1] != seen[2 * i + 1]) {
            seen[2 * u] = seen[2 * i];
            seen[2 * u + 1] = seen[2 * i + 1];
            u++;
        }
    pairs = seen;
    seen = NULL;
    int mine_count = u > INT_MAX / 2 ? -1 : (int)(2 * u);
    if (c->rank == 0) {
        counts = malloc((size_t)c->size * sizeof *counts);
        displs = malloc((size_t)c->size * sizeof *displs);
    }
    st = c->rank == 0 && (!counts || !displs) ? no_memory(err) : ISOSURF_OK;
    if (mine_count < 0)
        st = mpi_fail(err, ISOSURF_ERR_TOO_LARGE, "check: too many components meet here");
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) != ISOSURF_OK)
        goto done;
    MPI_Gather(&mine_count, 1, MPI_INT, counts, 1, MPI_INT, 0, c->comm);
    size_t total = 0;
    if (c->rank == 0) {
        if (!displs_of(counts, displs, c->size))
            st = mpi_fail(err, ISOSURF_ERR_TOO_LARGE, "check: too many components meet");
        else
            total = (size_t)displs[c->size - 1] + (size_t)counts[c->size - 1];
        if (st == ISOSURF_OK && !(all = malloc((total ? total : 1) * 2 * sizeof *all)))
            st = no_memory(err);
    }
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) != ISOSURF_OK)
        goto done;
    MPI_Gatherv(pairs, mine_count, MPI_UINT64_T, all, counts, displs, MPI_UINT64_T, 0, c->comm);
    *joins = 0;
    if (c->rank == 0) {
        /* the nodes in the pairs, numbered densely, then a union-find */
        uint64_t *nodes = malloc((total ? total : 1) * sizeof *nodes);
        uint32_t *parent = malloc((total ? total : 1) * sizeof *parent);
        if (!nodes || !parent || total / 2 > UINT32_MAX) {
            st = no_memory(err);
        } else {
            memcpy(nodes, all, total * sizeof *nodes);
            qsort(nodes, total, sizeof *nodes, cmp_u64);
            size_t k = 0;
            for (size_t i = 0; i < total; i++)
                if (k == 0 || nodes[k - 1] != nodes[i])
                    nodes[k++] = nodes[i];
            for (size_t i = 0; i < k; i++)
                parent[i] = (uint32_t)i;
            for (size_t i = 0; i < total; i += 2) {
                uint64_t *a = bsearch(&all[i], nodes, k, sizeof *nodes, cmp_u64);
                uint64_t *b = bsearch(&all[i + 1], nodes, k, sizeof *nodes, cmp_u64);
                uint32_t ra = isosurf_uf_find(parent, (uint32_t)(a - nodes));
                uint32_t rb = isosurf_uf_find(parent, (uint32_t)(b - nodes));
                if (ra != rb) {
                    isosurf_uf_union(parent, ra, rb);
                    (*joins)++;
                }
            }
        }
        free(nodes);
        free(parent);
    }
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) == ISOSURF_OK)
        MPI_Bcast(joins, 1, MPI_UNSIGNED_LONG_LONG, 0, c->comm);
done:
    free(send_labels);
    free(recv_labels);
    free(seen);
    free(pairs);
    free(all);
    free(counts);
    free(displs);
    return st;
}

/* Step 4's exchange: the owners send back the positions of their vertices
 * in each triangle they received (9 floats a triangle, 0 where not
 * theirs); each rank puts them in its ghosts' rows. */
static isosurf_status fetch_ghosts(check_run *c, isosurf_error *err)
{
    float *reply = malloc((c->received ? c->received : 1) * 9 * sizeof *reply);
    float *back = malloc((c->sent ? c->sent : 1) * 9 * sizeof *back);
    isosurf_status st = reply && back ? ISOSURF_OK : no_memory(err);
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) == ISOSURF_OK) {
        const float *pos = c->part->positions;
        for (size_t i = 0; i < 3 * c->received; i++) {
            uint32_t g = c->recv_recs[i];
            for (int a = 0; a < 3; a++)
                reply[3 * i + (size_t)a] = own(c, g) ? pos[3 * (size_t)(g - c->lo) + (size_t)a] : 0;
        }
        MPI_Alltoallv(reply, c->recv_counts, c->recv_displs, c->pos_type, back, c->send_counts,
                      c->send_displs, c->pos_type, c->comm);
        for (int o = 0; o < c->size; o++)
            for (int j = c->send_displs[o]; j < c->send_displs[o] + c->send_counts[o]; j++)
                for (int k = 0; k < 3; k++) {
                    size_t i = 3 * (size_t)j + (size_t)k;
                    uint32_t g = c->send_recs[i];
                    if (own(c, g) || owner_of(c, g) != o)
                        continue;
                    memcpy(c->local.positions + 3 * (size_t)local_of(c, g), back + 3 * i,
                           3 * sizeof *back);
                }
    }
    free(reply);
    free(back);
    return st;
}

/* Step 4: the area and volume sums, in triangle order across the ranks. */
static isosurf_status sum_terms(check_run *c, const double centre[3], double sums[2],
                                unsigned long long *degenerate_out, isosurf_error *err)
{
    size_t nt = c->part->triangle_count;
    double *terms = malloc((nt ? nt : 1) * 2 * sizeof *terms);
    isosurf_status st = terms ? ISOSURF_OK : no_memory(err);
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) != ISOSURF_OK) {
        free(terms);
        return st;
    }
    unsigned long long degenerate =
        isosurf_mesh_triangle_terms(&c->local, 0, nt, centre, terms, terms + nt);
    double run[2] = {0, 0};
    if (c->rank > 0)
        MPI_Recv(run, 2, MPI_DOUBLE, c->rank - 1, 0, c->comm, MPI_STATUS_IGNORE);
    for (size_t t = 0; t < nt; t++) {
        run[0] += terms[t];
        run[1] += terms[nt + t];
    }
    if (c->rank + 1 < c->size)
        MPI_Send(run, 2, MPI_DOUBLE, c->rank + 1, 0, c->comm);
    MPI_Bcast(run, 2, MPI_DOUBLE, c->size - 1, c->comm);
    MPI_Allreduce(MPI_IN_PLACE, &degenerate, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, c->comm);
    sums[0] = run[0];
    sums[1] = run[1];
    *degenerate_out = degenerate;
    free(terms);
    return ISOSURF_OK;
}

/* Step 5: the partial reports summed into the whole mesh's. */
static void reduce_reports(check_run *c, unsigned long long joins, isosurf_mesh_report *r)
{
    const isosurf_mesh_report *p = &c->partial;
    unsigned long long n[8] = {
        p->vertices,          p->unreferenced_vertices, p->triangles, p->edges, p->boundary_edges,
        p->nonmanifold_edges, p->nonmanifold_vertices,  p->components};
    MPI_Allreduce(MPI_IN_PLACE, n, 8, MPI_UNSIGNED_LONG_LONG, MPI_SUM, c->comm);
    int oriented = p->oriented;
    MPI_Allreduce(MPI_IN_PLACE, &oriented, 1, MPI_INT, MPI_MIN, c->comm);
    double box[6];
    for (int a = 0; a < 3; a++) {
        box[a] = p->vertices ? p->bbox_min[a] : INFINITY;
        box[3 + a] = p->vertices ? -p->bbox_max[a] : INFINITY;
    }
    MPI_Allreduce(MPI_IN_PLACE, box, 6, MPI_DOUBLE, MPI_MIN, c->comm);
    memset(r, 0, sizeof *r);
    r->vertices = n[0];
    r->unreferenced_vertices = n[1];
    r->triangles = n[2];
    r->edges = n[3];
    r->boundary_edges = n[4];
    r->nonmanifold_edges = n[5];
    r->nonmanifold_vertices = n[6];
    r->components = n[7] - joins;
    r->oriented = oriented;
    for (int a = 0; a < 3 && r->vertices; a++) {
        r->bbox_min[a] = box[a];
        r->bbox_max[a] = -box[3 + a];
    }
    isosurf_mesh_report_finish(r);
}

static void run_free(check_run *c)
{
    free(c->first);
    free(c->send_counts);
    free(c->send_displs);
    free(c->recv_counts);
    free(c->recv_displs);
    free(c->send_tris);
    free(c->send_recs);
    free(c->recv_recs);
    free(c->ghosts);
    free(c->local.positions);
    free(c->local.indices);
    free(c->labels);
}

/* The whole mesh's vertex ranges; its vertex and triangle counts. */
static isosurf_status place_parts(check_run *c, unsigned long long total[2], isosurf_error *err)
{
    unsigned long long mine[2] = {c->part->vertex_count, c->part->triangle_count};
    MPI_Allreduce(mine, total, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, c->comm);
    if (total[0] > UINT32_MAX)
        return mpi_fail(err, ISOSURF_ERR_TOO_LARGE,
                        "check: the mesh has %llu vertices, more than 2^32-1", total[0]);
    c->first = calloc((size_t)c->size + 1, sizeof *c->first);
    isosurf_status st = c->first ? ISOSURF_OK : no_memory(err);
    if ((st = isosurf_mpi_agree(c->comm, st, err, NULL)) != ISOSURF_OK)
        return st;
    MPI_Allgather(&mine[0], 1, MPI_UNSIGNED_LONG_LONG, c->first + 1, 1, MPI_UNSIGNED_LONG_LONG,
                  c->comm);
    for (int r = 0; r < c->size; r++)
        c->first[r + 1] += c->first[r];
    c->lo = (uint32_t)c->first[c->rank];
    c->hi = (uint32_t)c->first[c->rank + 1];
    return ISOSURF_OK;
}

isosurf_status isosurf_mpi_check(MPI_Comm comm, const isosurf_mesh *part,
                                 isosurf_mesh_report *report, isosurf_error *err)
{
    check_run c;
    memset(&c, 0, sizeof c);
    memset(report, 0, sizeof *report);
    c.comm = comm;
    c.part = part;
    MPI_Comm_rank(comm, &c.rank);
    MPI_Comm_size(comm, &c.size);
    unsigned long long total[2];
    isosurf_status st = place_parts(&c, total, err);
    if (st != ISOSURF_OK || total[1] == 0) {
        /* no triangles: what isosurf_mesh_check reports of such a mesh */
        run_free(&c);
        if (st == ISOSURF_OK) {
            report->unreferenced_vertices = total[0];
            report->oriented = report->closed = 1;
        }
        return st;
    }
    MPI_Type_contiguous(3, MPI_UINT32_T, &c.tri_type);
    MPI_Type_commit(&c.tri_type);
    MPI_Type_contiguous(9, MPI_FLOAT, &c.pos_type);
    MPI_Type_commit(&c.pos_type);
    unsigned long long joins = 0;
    double sums[2];
    unsigned long long degenerate = 0;
    if ((st = isosurf_mpi_agree(comm, send_triangles(&c, err), err, NULL)) == ISOSURF_OK &&
        (st = receive_triangles(&c, err)) == ISOSURF_OK &&
        (st = isosurf_mpi_agree(comm, build_local(&c, err), err, NULL)) == ISOSURF_OK &&
        (st = join_components(&c, &joins, err)) == ISOSURF_OK &&
        (st = fetch_ghosts(&c, err)) == ISOSURF_OK) {
        reduce_reports(&c, joins, report);
        double centre[3];
        for (int a = 0; a < 3; a++)
            centre[a] = 0.5 * (report->bbox_min[a] + report->bbox_max[a]);
        if ((st = sum_terms(&c, centre, sums, &degenerate, err)) == ISOSURF_OK) {
            report->area = sums[0];
            report->volume = sums[1] / 6.0;
            report->degenerate_triangles = (size_t)degenerate;
        }
    }
    if (st != ISOSURF_OK)
        memset(report, 0, sizeof *report);
    MPI_Type_free(&c.tri_type);
    MPI_Type_free(&c.pos_type);
    run_free(&c);
    return st;
}
