/*
 * grid.h - the grid context every grid method runs on (mc, mc33, mt, sn, dc,
 * mdc and the dc octree): the view's samples and geometry, the level as a
 * threshold in the samples' own type, the side convention, and the per-type
 * kernels (mc_kernel.h) that read the samples. grid.c sets it up.
 */
#ifndef ISOSURF_GRID_H
#define ISOSURF_GRID_H

#include "common.h"
#include "mc_table.h"

typedef union mc_threshold {
    uint8_t u8;
    int8_t i8;
    uint16_t u16;
    int16_t i16;
    uint32_t u32;
    int32_t i32;
    float f32;
    double f64;
} mc_threshold;

struct mc_ctx;

/* The per-sample-type work, one instance per type (mc_kernel.h). Each call
 * covers a whole plane, so the indirect call is paid per plane, not per
 * sample. */
typedef struct mc_kernel {
    /* mask[j*nx + i] = 1 if sample (i, j, k) is inside. */
    void (*mask_plane)(const struct mc_ctx *c, size_t k, uint8_t *mask);
    /* Rows j0..j1-1 of the same mask as bit rows (bit_rows.h) at bits + j *
     * bit_row_words(nx); `bytes`: nx + 8 scratch. */
    void (*mask_bits)(const struct mc_ctx *c, size_t k, size_t j0, size_t j1, uint8_t *bytes,
                      uint64_t *bits);
    /* Writes the vertices of edges (i[q], j[q], k) -> +axis, q < n, to slots
     * first + q of the mesh. */
    void (*edge_vertices)(const struct mc_ctx *c, int axis, size_t k, const uint32_t *i,
                          const uint32_t *j, size_t first, size_t n, isosurf_mesh *mesh);
    /* Corner values of a cell relative to the level, inside positive (mc33). */
    void (*cell_values)(const struct mc_ctx *c, size_t i, size_t j, size_t k, double r[8]);
    /* Central-difference gradient of sample (i, j, k), raw units per world unit. */
    void (*gradient)(const struct mc_ctx *c, size_t i, size_t j, size_t k, double g[3]);
    /* Writes the vertex of the edge (i, j, k) -> (i, j, k) + d, d having bit
     * a set for +1 along axis a (dir 1..7), to slot `v` (marching tetrahedra). */
    void (*vertex_dir)(const struct mc_ctx *c, size_t i, size_t j, size_t k, unsigned dir,
                       size_t v, isosurf_mesh *mesh);
    /* The cubic kernels only (NULL in the linear ones): the crossing of the
     * grid edge (i, j, k) -> +axis as a clamped fraction *t, and its outward
     * unit normal in n (n NULL: none); returns 0 where the gradient gives no
     * normal (the dual methods' edge crossings, cubic_kernel.h). */
    int (*edge_crossing)(const struct mc_ctx *c, size_t i, size_t j, size_t k, int axis,
                         double *t, double n[3]);
} mc_kernel;

typedef struct mc_ctx {
    const char *base;    /* sample (0, 0, 0) */
    const char *end;     /* past the highest sample of a dense volume, else NULL
                          * (how far mask_avx2.c may read beyond a row) */
    isosurf_dtype dtype;
    int avx2;            /* rows are masked by mask_avx2.c */
    ptrdiff_t stride[3]; /* bytes */
    size_t nx, ny, nz;
    double spacing[3], origin[3];
    double inv_spacing[3];
    double level;        /* level in raw sample units, for interpolation */
    mc_threshold thr;    /* inside: flip ? v <= thr : v >= thr */
    int flip;
    double thr_value;    /* thr as a double (exact): the inside test on a double sample */
    const struct isosurf_volume_index *index; /* NULL: none (volume_index.h) */
    /* With an index, mc and mc33 fill these per extraction
     * (isosurf__volume_index_bands): the class of each band of blocks (a block row
     * across x) and of each slab of blocks (a block plane), or NULL. */
    const uint8_t *band_class, *slab_class;
    double normal_sign;  /* outward normal = normal_sign * grad(raw) */
    int with_normals;
    const mc_kernel *kernel;
    mc_table table;
    size_t *plane_xy;    /* per plane: crossed x and y edges (pass 1) */
    size_t *plane_x;     /* per plane: crossed x edges (pass 1; mc and mc33) */
    size_t *layer_z;     /* per layer: crossed z edges (pass 1) */
    uint8_t *row_kind;   /* per plane row (k * ny + j), pass 1: a ROW_* below */
    /* mc33 only */
    int topological;     /* resolve ambiguities by the trilinear interpolant */
    int ties_inside;     /* samples exactly at the level are inside */
} mc_ctx;

/* Sets up the grid, the level, the sides and the kernel of `c` for
 * extracting `level` from `v` (grid.c); returns nonzero when every sample
 * lies on one side (the mesh is empty). */
int isosurf__grid_setup(mc_ctx *c, const isosurf_volume *v, double level, const isosurf_extract_options *o);

struct extract_call;
/* For a part (isosurf_extract_part, part.c; nothing otherwise), right after
 * isosurf__grid_setup: the whole grid's plane 0 and nz, so the kernels index
 * the whole grid while reading only the view's planes. */
void isosurf__grid_part(mc_ctx *c, const struct extract_call *call);

/*
 * Where the level crosses an edge, as the fraction t of the way from its
 * first sample, kept ISOSURF_EDGE_MARGIN off both samples (isosurf.h) so
 * that the vertices of neighbouring edges never coincide, and the edge's
 * midpoint where t is NaN (a NaN or infinite sample). Every method places
 * its edge crossings through this one clamp.
 */
static inline double grid_edge_clamp(double t)
{
    if (!(t >= ISOSURF_EDGE_MARGIN))
        t = t == t ? ISOSURF_EDGE_MARGIN : 0.5;
    if (t > 1.0 - ISOSURF_EDGE_MARGIN)
        t = 1.0 - ISOSURF_EDGE_MARGIN;
    return t;
}

/* The outward unit normal at local point p ([0, 1]^3) of cell (i, j, k):
 * the trilinear blend of its corners' central-difference gradients, or
 * (0, 0, 1) where they give none (flat, NaN or Inf around) (grid.c). */
void isosurf__grid_cell_normal(const mc_ctx *c, size_t i, size_t j, size_t k, const double p[3],
                      float out[3]);

#endif /* ISOSURF_GRID_H */
