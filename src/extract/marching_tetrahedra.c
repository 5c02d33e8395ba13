/*
 * marching_tetrahedra.c - marching tetrahedra (A. Doi and A. Koide, "An
 * efficient method of triangulating equi-valued surfaces by using
 * tetrahedral cells", IEICE Transactions E74-D(1), 1991) on the slab driver,
 * with the per-type kernels of marching cubes (mc_kernel.h).
 *
 * Each cell is split into six tetrahedra around its main diagonal, corner 0
 * = (0,0,0) to corner 7 = (1,1,1) (the Freudenthal / Kuhn split; corner
 * c = x + 2y + 4z): tetrahedron p walks from corner 0 to corner 7 along the
 * three axes in one of the six orders. The split is the same in every cell,
 * so the two cells sharing a face cut it along the same diagonal and the
 * mesh has no cracks. Every tetrahedron edge runs from a corner a to a
 * corner b whose bits contain a's: its direction d = a ^ b is one of the
 * seven offsets 1..7 (x, y, xy, z, xz, yz, xyz), so the edges of the
 * tetrahedral grid are the grid edges, the face diagonals (0,0,0)-(1,1,0),
 * (0,0,0)-(1,0,1), (0,0,0)-(0,1,1) and the body diagonal, with their
 * translates: seven per sample.
 *
 * Vertices are welded: one per crossed edge of that grid, by linear
 * interpolation kept ISOSURF_EDGE_MARGIN off the samples, with the gradient
 * normals of mc interpolated along the edge (the kernel's vertex_dir). A
 * tetrahedron with one or three corners inside gives one triangle, with two
 * inside a quad split into two triangles along a fixed diagonal; wound
 * counter-clockwise seen from outside. No triangle has zero area: each
 * vertex lies strictly inside its edge, the three vertices of a one-corner
 * triangle lie on three edges from one corner, and any three of a quad's
 * four vertices include two on one face of the tetrahedron and one off it.
 * Inside is f >= level (mc's threshold and tie convention, isosurf__grid_setup).
 *
 * The split is a choice, not the paper's prescription: splits into five
 * tetrahedra give fewer triangles but need mirrored neighbouring cells to
 * match their faces; six, all alike, keep every cell's table the same. The
 * quad's diagonal is fixed (the one from edge ac to edge bd below), not
 * chosen by shape.
 *
 * Output order (what makes it thread-count independent): for k = 0, 1, ...,
 * the vertices of plane k's in-plane edges in raster order (x, y, xy at each
 * sample), then of the edges between planes k and k+1 in raster order (z,
 * xz, yz, xyz at each sample); the last layer also owns the in-plane edges
 * of the last plane. Triangles follow the cells in raster order, each cell's
 * tetrahedra in the fixed order below. As in mc, a slab recomputes the ids
 * of the plane above its last layer instead of waiting for its owner.
 */
#include "cell_rows.h"
#include "mc.h"
#include "methods.h"

#include <string.h>

/* The six tetrahedra, each positively oriented (det(b-a, c-a, d-a) = +1). */
static const uint8_t tets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                   {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};

/* The 19 edges the six tetrahedra use, (lower corner, upper corner). */
#define MT_EDGES 19
static const uint8_t cell_edges[MT_EDGES][2] = {
    {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {0, 6}, {0, 7}, {1, 3}, {1, 5}, {1, 7},
    {2, 3}, {2, 6}, {2, 7}, {3, 7}, {4, 5}, {4, 6}, {4, 7}, {5, 7}, {6, 7}};

/* Even permutations of a tetrahedron's corners (so they keep its
 * orientation) that put corner p first, and that put the pair {p, q} first
 * (indexed by the pair's 4-bit mask). */
static const uint8_t first_one[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
static const uint8_t first_two[16][4] = {
    [0x3] = {0, 1, 2, 3}, [0x5] = {0, 2, 3, 1}, [0x9] = {0, 3, 1, 2},
    [0x6] = {1, 2, 0, 3}, [0xa] = {1, 3, 2, 0}, [0xc] = {2, 3, 0, 1}};

#define MT_MAX_TRIANGLES 12 /* six tetrahedra, two each at most */

typedef struct mt_ctx {
    mc_ctx mc; /* grid, threshold, kernel, plane_xy / layer_z counts */
    uint8_t triangle_count[256];
    uint8_t triangles[256][3 * MT_MAX_TRIANGLES]; /* cell_edges indices */
} mt_ctx;

static int edge_index(int a, int b)
{
    if (a > b) {
        int t = a;
        a = b;
        b = t;
    }
    for (int e = 0; e < MT_EDGES; e++)
        if (cell_edges[e][0] == a && cell_edges[e][1] == b)
            return e;
    ISOSURF_ASSERT(0);
    return 0;
}

/*
 * The triangles of each cell case (bit q of the code: corner q inside). For
 * a positive tetrahedron (a, b, c, d), the triangle of the edges ab, ac, ad
 * faces away from a (its normal is that of the face bcd, outward), and the
 * quad of the edges ac, ad, bd, bc faces away from the edge ab.
 */
static void build_table(mt_ctx *c)
{
    for (unsigned code = 0; code < 256; code++) {
        uint8_t *out = c->triangles[code];
        int n = 0;
        for (int t = 0; t < 6; t++) {
            const uint8_t *v = tets[t];
            unsigned in = 0;
            for (int q = 0; q < 4; q++)
                in |= ((code >> v[q]) & 1u) << q;
            int count = (in & 1) + (in >> 1 & 1) + (in >> 2 & 1) + (in >> 3 & 1);
            if (count == 1 || count == 3) {
                unsigned lone = count == 1 ? in : ~in & 15u;
                int p = lone == 1 ? 0 : lone == 2 ? 1 : lone == 4 ? 2 : 3;
                const uint8_t *s = first_one[p];
                int e1 = edge_index(v[s[0]], v[s[1]]), e2 = edge_index(v[s[0]], v[s[2]]),
                    e3 = edge_index(v[s[0]], v[s[3]]);
                out[3 * n] = (uint8_t)e1;
                /* the lone corner outside: the triangle faces it */
                out[3 * n + 1] = (uint8_t)(count == 1 ? e2 : e3);
                out[3 * n + 2] = (uint8_t)(count == 1 ? e3 : e2);
                n++;
            } else if (count == 2) {
                const uint8_t *s = first_two[in];
                int a = v[s[0]], b = v[s[1]], cc = v[s[2]], d = v[s[3]];
                int ac = edge_index(a, cc), ad = edge_index(a, d), bd = edge_index(b, d),
                    bc = edge_index(b, cc);
                uint8_t tri[6] = {(uint8_t)ac, (uint8_t)ad, (uint8_t)bd,
                                  (uint8_t)ac, (uint8_t)bd, (uint8_t)bc};
                memcpy(out + 3 * n, tri, sizeof tri);
                n += 2;
            }
        }
        c->triangle_count[code] = (uint8_t)n;
    }
}

/* Per thread: column codes of one cell row, the inside masks of the layer's
 * two planes, and vertex ids (u32, nx*ny each) of the x, y and xy edges of
 * both planes and of the z, xz, yz and xyz edges between them, indexed by
 * the edge's first sample. */
typedef struct mt_scratch {
    uint8_t *col;
    uint8_t *mask[2];
    uint32_t *in_id[2][3]; /* plane 0 / 1; direction 1, 2, 3 */
    uint32_t *up_id[4];    /* direction 4, 5, 6, 7 */
} mt_scratch;

static void mt_scratch_free(void *vctx, void *vs, const isosurf_allocator *a)
{
    (void)vctx;
    mt_scratch *s = vs;
    for (int p = 0; p < 2; p++) {
        isosurf__free(a, s->mask[p]);
        for (int d = 0; d < 3; d++)
            isosurf__free(a, s->in_id[p][d]);
    }
    for (int d = 0; d < 4; d++)
        isosurf__free(a, s->up_id[d]);
    isosurf__free(a, s->col);
    isosurf__free(a, s);
}

static void *mt_scratch_new(void *vctx, const isosurf_allocator *a)
{
    const mt_ctx *c = vctx;
    size_t plane = c->mc.nx * c->mc.ny;
    mt_scratch *s = isosurf__calloc(a, 1, sizeof *s);
    if (!s)
        return NULL;
    int ok = (s->col = isosurf__alloc(a, c->mc.nx + 8)) != NULL;
    for (int p = 0; p < 2; p++) {
        ok &= (s->mask[p] = isosurf__alloc(a, plane)) != NULL;
        for (int d = 0; d < 3; d++)
            ok &= (s->in_id[p][d] = isosurf__calloc(a, plane, sizeof(uint32_t))) != NULL;
    }
    for (int d = 0; d < 4; d++)
        ok &= (s->up_id[d] = isosurf__calloc(a, plane, sizeof(uint32_t))) != NULL;
    if (!ok) { /* the struct was zeroed, so freeing the NULLs is fine */
        mt_scratch_free(vctx, s, a);
        return NULL;
    }
    return s;
}


/* Crossed x, y and xy edges of one plane. */
static size_t count_plane_edges(const mt_ctx *c, const uint8_t *m)
{
    size_t n = 0, nx = c->mc.nx, ny = c->mc.ny;
    for (size_t j = 0; j < ny; j++) {
        const uint8_t *r = m + j * nx;
        n += count_diff(r, r + 1, nx - 1);
        if (j + 1 < ny)
            n += count_diff(r, r + nx, nx) + count_diff(r, r + nx + 1, nx - 1);
    }
    return n;
}

/* Crossed z, xz, yz and xyz edges between planes m0 and m1. */
static size_t count_up_edges(const mt_ctx *c, const uint8_t *m0, const uint8_t *m1)
{
    size_t n = 0, nx = c->mc.nx, ny = c->mc.ny;
    for (size_t j = 0; j < ny; j++) {
        const uint8_t *a = m0 + j * nx, *b = m1 + j * nx;
        n += count_diff(a, b, nx) + count_diff(a, b + 1, nx - 1);
        if (j + 1 < ny)
            n += count_diff(a, b + nx, nx) + count_diff(a, b + nx + 1, nx - 1);
    }
    return n;
}


static void mt_count(void *vctx, void *vs, size_t k0, size_t k1, slab_counts *counts)
{
    mt_ctx *c = vctx;
    mt_scratch *s = vs;
    size_t nx = c->mc.nx, ny = c->mc.ny;
    uint8_t *m0 = s->mask[0], *m1 = s->mask[1];
    c->mc.kernel->mask_plane(&c->mc, k0, m0);
    for (size_t k = k0; k < k1; k++) {
        c->mc.kernel->mask_plane(&c->mc, k + 1, m1);
        size_t in = count_plane_edges(c, m0), up = count_up_edges(c, m0, m1), tris = 0;
        for (size_t j = 0; j + 1 < ny; j++) {
            column_codes(m0, m1, j, nx, s->col);
            for (size_t i = next_active_cell(s->col, 0, nx - 1); i + 1 < nx;
                 i = next_active_cell(s->col, i + 1, nx - 1))
                tris += c->triangle_count[column_pair_code(s->col, i)];
        }
        c->mc.plane_xy[k] = in;
        c->mc.layer_z[k] = up;
        counts[k].vertices = in + up;
        counts[k].triangles = tris;
        if (k + 2 == c->mc.nz) { /* the last layer also owns the top plane */
            c->mc.plane_xy[k + 1] = count_plane_edges(c, m1);
            counts[k].vertices += c->mc.plane_xy[k + 1];
        }
        uint8_t *t = m0;
        m0 = m1;
        m1 = t;
    }
}


/* Numbers the crossed x, y and xy edges of plane k from `first` in output
 * order, writing their vertices if `write`. Stretches of eight samples with
 * no crossing are skipped with three word compares. Returns 0 where they
 * are not the `count` of pass 1 (the input changed: slab.h's emit; it then
 * stops within a row past them, mt_spare), else 1. The ids are zeroed
 * (mt_scratch_new), so that those it did not number are vertices too. */
static int plane_ids(const mt_ctx *c, size_t k, const uint8_t *m, uint32_t *const id[3],
                     size_t first, size_t count, int write, isosurf_mesh *mesh)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, v = first, end = first + count;
    for (size_t j = 0; j < ny; j++) {
        if (v > end)
            return 0;
        const uint8_t *r = m + j * nx;
        int has_next_row = j + 1 < ny;
        for (size_t i = 0; i < nx; i++) {
            if (i + 9 <= nx && !differ8(r + i, r + i + 1) &&
                (!has_next_row ||
                 (!differ8(r + i, r + i + nx) && !differ8(r + i, r + i + nx + 1)))) {
                i += 7;
                continue;
            }
            size_t at = j * nx + i;
            int has_next = i + 1 < nx;
            if (has_next && r[i] != r[i + 1]) {
                if (write)
                    c->mc.kernel->vertex_dir(&c->mc, i, j, k, 1, v, mesh);
                id[0][at] = (uint32_t)v++;
            }
            if (has_next_row && r[i] != r[i + nx]) {
                if (write)
                    c->mc.kernel->vertex_dir(&c->mc, i, j, k, 2, v, mesh);
                id[1][at] = (uint32_t)v++;
            }
            if (has_next_row && has_next && r[i] != r[i + nx + 1]) {
                if (write)
                    c->mc.kernel->vertex_dir(&c->mc, i, j, k, 3, v, mesh);
                id[2][at] = (uint32_t)v++;
            }
        }
    }
    return v == end;
}

/* Numbers and writes the crossed z, xz, yz and xyz edges between planes k
 * (m0) and k+1 (m1) from `first`, in output order; returns as plane_ids. */
static int up_ids(const mt_ctx *c, size_t k, const uint8_t *m0, const uint8_t *m1,
                  uint32_t *const id[4], size_t first, size_t count, isosurf_mesh *mesh)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, v = first, end = first + count;
    for (size_t j = 0; j < ny; j++) {
        if (v > end)
            return 0;
        int has_next_row = j + 1 < ny;
        for (size_t i = 0; i < nx; i++) {
            size_t at = j * nx + i;
            if (i + 9 <= nx && !differ8(m0 + at, m1 + at) && !differ8(m0 + at, m1 + at + 1) &&
                (!has_next_row ||
                 (!differ8(m0 + at, m1 + at + nx) && !differ8(m0 + at, m1 + at + nx + 1)))) {
                i += 7;
                continue;
            }
            uint8_t s = m0[at];
            int has_next = i + 1 < nx;
            if (s != m1[at]) {
                c->mc.kernel->vertex_dir(&c->mc, i, j, k, 4, v, mesh);
                id[0][at] = (uint32_t)v++;
            }
            if (has_next && s != m1[at + 1]) {
                c->mc.kernel->vertex_dir(&c->mc, i, j, k, 5, v, mesh);
                id[1][at] = (uint32_t)v++;
            }
            if (has_next_row && s != m1[at + nx]) {
                c->mc.kernel->vertex_dir(&c->mc, i, j, k, 6, v, mesh);
                id[2][at] = (uint32_t)v++;
            }
            if (has_next_row && has_next && s != m1[at + nx + 1]) {
                c->mc.kernel->vertex_dir(&c->mc, i, j, k, 7, v, mesh);
                id[3][at] = (uint32_t)v++;
            }
        }
    }
    return v == end;
}

/* Emits the triangles of layer k from the edge ids of its planes. Per cell
 * row, base[e] points at the id array of cell edge e shifted to the edge's
 * first sample, so a cell's edge ids are plain reads base[e][i]. Stops
 * within a row past `end` where there are more than pass 1 counted. */
static uint32_t *layer_triangles(const mt_ctx *c, const uint8_t *m0, const uint8_t *m1,
                                 uint32_t *const in_id[2][3], uint32_t *const up_id[4],
                                 uint8_t *col, uint32_t *out, const uint32_t *end)
{
    size_t nx = c->mc.nx, ny = c->mc.ny;
    for (size_t j = 0; j + 1 < ny && out <= end; j++) {
        const uint32_t *base[MT_EDGES];
        for (int e = 0; e < MT_EDGES; e++) {
            unsigned a = cell_edges[e][0], d = a ^ cell_edges[e][1];
            size_t off = (j + ((a >> 1) & 1u)) * nx + (a & 1u);
            const uint32_t *arr = (a & 4u) ? in_id[1][d - 1]
                                  : d < 4  ? in_id[0][d - 1]
                                           : up_id[d - 4];
            base[e] = arr + off;
        }
        column_codes(m0, m1, j, nx, col);
        for (size_t i = next_active_cell(col, 0, nx - 1); i + 1 < nx;
             i = next_active_cell(col, i + 1, nx - 1)) {
            unsigned code = column_pair_code(col, i);
            unsigned n = c->triangle_count[code];
            const uint8_t *e = c->triangles[code];
            for (unsigned q = 0; q < 3 * n; q++)
                *out++ = base[e[q]][i];
        }
    }
    return out;
}

/* slab.h's spare: the checks above are once a row. */
static void mt_spare(const void *vctx, size_t *vertices, size_t *triangles)
{
    const mt_ctx *c = vctx;
    *vertices = 4 * c->mc.nx;
    *triangles = (c->mc.nx - 1) * MT_MAX_TRIANGLES;
}

static int mt_emit(void *vctx, void *vs, size_t k0, size_t k1, const size_t *voff,
                   const size_t *toff, isosurf_mesh *mesh)
{
    const mt_ctx *c = vctx;
    mt_scratch *s = vs;
    uint8_t *m[2] = {s->mask[0], s->mask[1]};
    uint32_t *in_id[2][3];
    memcpy(in_id, s->in_id, sizeof in_id);

    /* Pass 1's counts say which planes and layers are empty: their scans are
     * skipped (no triangle can refer to an edge of an empty plane). */
    c->mc.kernel->mask_plane(&c->mc, k0, m[0]);
    if (c->mc.plane_xy[k0] &&
        !plane_ids(c, k0, m[0], in_id[0], voff[k0], c->mc.plane_xy[k0], 1, mesh))
        return 1;
    for (size_t k = k0; k < k1; k++) {
        size_t top = k + 1;
        c->mc.kernel->mask_plane(&c->mc, top, m[1]);
        if (c->mc.layer_z[k] && !up_ids(c, k, m[0], m[1], s->up_id, voff[k] + c->mc.plane_xy[k],
                                        c->mc.layer_z[k], mesh))
            return 1;
        /* Plane k+1 belongs to layer k+1, or to this layer if it is the last. */
        int last = top + 1 == c->mc.nz;
        size_t first = last ? voff[k] + c->mc.plane_xy[k] + c->mc.layer_z[k] : voff[top];
        if (c->mc.plane_xy[top] && !plane_ids(c, top, m[1], in_id[1], first,
                                              c->mc.plane_xy[top], last || top < k1, mesh))
            return 1;
        if (toff[k + 1] > toff[k]) {
            uint32_t *out = mesh->indices + 3 * toff[k], *end = mesh->indices + 3 * toff[k + 1];
            if (layer_triangles(c, m[0], m[1], in_id, s->up_id, s->col, out, end) != end)
                return 1; /* not pass 1's count: the input changed */
        }
        uint8_t *tm = m[0];
        m[0] = m[1];
        m[1] = tm;
        for (int d = 0; d < 3; d++) {
            uint32_t *t = in_id[0][d];
            in_id[0][d] = in_id[1][d];
            in_id[1][d] = t;
        }
    }
    return 0;
}

static const slab_method mt_slab_method = {
    .scratch_new = mt_scratch_new,
    .scratch_free = mt_scratch_free,
    .count = mt_count,
    .emit = mt_emit,
    .spare = mt_spare,
    .scratch_per_plane_sample = 42,
    .ctx_size = sizeof(mt_ctx),
};

isosurf_status isosurf__extract_mt(const isosurf_volume *v, double level, const extract_call *call,
                                  isosurf_mesh *out, isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    int with_normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
    size_t nz = v->dims[2];

    mt_ctx *c = isosurf__calloc(&alloc, 1, sizeof *c);
    ISOSURF_RETURN_IF(!c, err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
    int one_sided = isosurf__grid_setup(&c->mc, v, level, o);
    isosurf__grid_part(&c->mc, call);
    nz = c->mc.nz; /* a part's: the whole grid's */
    build_table(c);

    isosurf_status st;
    if (one_sided) {
        st = isosurf_mesh_alloc(out, 0, 0, with_normals, &alloc, err);
    } else {
        c->mc.plane_xy = isosurf__calloc(&alloc, nz, sizeof(size_t));
        c->mc.layer_z = isosurf__calloc(&alloc, nz, sizeof(size_t));
        if (!c->mc.plane_xy || !c->mc.layer_z)
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
        else
            st = isosurf__slab_run(&mt_slab_method, c, nz - 1, v->dims[0] * v->dims[1], with_normals,
                          call, out, err);
        isosurf__free(&alloc, c->mc.plane_xy);
        isosurf__free(&alloc, c->mc.layer_z);
    }
    isosurf__free(&alloc, c);
    return st;
}
