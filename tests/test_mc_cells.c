/*
 * test_mc_cells.c - marching cubes' cell loop (src/extract/mc.c) gives the
 * same bytes with the pair rows made by pdep (pairs_bmi2.c, where the CPU
 * has fast pdep), both with the AVX-512 emit (emit_avx512.c, where the CPU
 * has it) and without (extract_call.scalar_emit), as with its portable path
 * (per-cell codes, forced through extract_call.portable_cells): mc and
 * mc33, every sample type, both sides,
 * random fields with samples at the level and NaN, row lengths around the
 * 64-sample word, 1 and 3 threads, with and without the volume index. Also:
 * the pdep pair rows equal bit_pair_row's, mc_pair_order is the documented
 * swap, the table in pair order keeps each case's triangles, and pass 1's
 * count (crossed edges less two a cell, but at bit_slow_cells) holds for
 * every case.
 */
#include "bit_rows.h"
#include "mc.h"
#include "mc_cells.h"
#include "methods.h"
#include "sample.h"
#include "test_util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x2545f4914f6cdd1dull;

static uint64_t rng(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Samples 10 +- a few around the level 10 (a quarter exactly at it), a
 * smooth part so that some cells lie wholly on one side, NaN now and then
 * for the float types. */
static void fill(isosurf_dtype t, void *data, const size_t n[3])
{
    int is_float = t == ISOSURF_F32 || t == ISOSURF_F64;
    size_t q = 0;
    for (size_t k = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++, q++) {
                uint64_t r = rng();
                double v;
                if (r % 4 == 0)
                    v = 10;
                else if (r % 4 == 1)
                    v = 10 + (double)((int)(r >> 8) % 5 - 2);
                else
                    v = 10 + 6 * sin(0.3 * (double)i + 0.5 * (double)j - 0.4 * (double)k);
                if (is_float && r % 97 == 3)
                    v = NAN;
                isosurf_store_sample(t, (char *)data + q * isosurf_dtype_size(t),
                                     is_float ? v : floor(v));
            }
}

static int mesh_equal(const isosurf_mesh *a, const isosurf_mesh *b)
{
    if (a->vertex_count != b->vertex_count || a->triangle_count != b->triangle_count)
        return 0;
    if ((a->normals == NULL) != (b->normals == NULL))
        return 0;
    size_t v = 3 * a->vertex_count * sizeof(float), t = 3 * a->triangle_count * sizeof(uint32_t);
    return (!v || !memcmp(a->positions, b->positions, v)) &&
           (!a->normals || !v || !memcmp(a->normals, b->normals, v)) &&
           (!t || !memcmp(a->indices, b->indices, t));
}

/* path: 0 as extraction runs (pair rows and emit_avx512.c where the CPU
 * has them), 1 pair rows with the scalar emit, 2 per-cell codes. */
static isosurf_status extract(const isosurf_volume *v, int mc33, unsigned flags, int threads,
                              const isosurf_volume_index *index, int path, isosurf_mesh *m,
                              isosurf_error *err)
{
    extract_call call = {.portable_cells = path == 2, .scalar_emit = path == 1};
    call.options.threads = threads;
    call.options.flags = flags;
    call.options.index = index;
    return mc33 ? isosurf__extract_mc33(v, 10.0, &call, m, err)
                : isosurf__extract_mc(v, 10.0, &call, m, err);
}

static void check_paths_agree(isosurf_dtype t, const size_t n[3])
{
    isosurf_error err;
    size_t count = n[0] * n[1] * n[2];
    void *data = malloc(count * isosurf_dtype_size(t));
    fill(t, data, n);
    isosurf_volume v;
    isosurf_volume_init(&v, data, t, n[0], n[1], n[2]);
    isosurf_volume_index *index = NULL;
    CHECK_OK(isosurf_volume_index_build(&v, 1, NULL, &index, &err), &err);
    for (int mc33 = 0; mc33 < 2; mc33++)
        for (int side = 0; side < 2; side++)
            for (int threads = 1; threads <= 3; threads += 2) {
                unsigned flags = (side ? ISOSURF_EXTRACT_INVERT : 0) |
                                 (threads == 3 ? ISOSURF_EXTRACT_NO_NORMALS : 0);
                const isosurf_volume_index *ix = threads == 3 ? index : NULL;
                isosurf_mesh fast = {0}, portable = {0};
                CHECK_OK(extract(&v, mc33, flags, threads, ix, 2, &portable, &err), &err);
                CHECK_MSG(portable.triangle_count > 0,
                          "%s %zux%zux%zu: an empty mesh tests nothing", isosurf_dtype_name(t),
                          n[0], n[1], n[2]);
                for (int path = 0; path < 2; path++) {
                    CHECK_OK(extract(&v, mc33, flags, threads, ix, path, &fast, &err), &err);
                    CHECK_MSG(mesh_equal(&fast, &portable),
                              "%s %zux%zux%zu %s side %d threads %d: pair rows (%s emit) and "
                              "per-cell codes give different meshes (%zu/%zu vs %zu/%zu)",
                              isosurf_dtype_name(t), n[0], n[1], n[2], mc33 ? "mc33" : "mc",
                              side, threads, path ? "scalar" : "AVX-512", fast.vertex_count,
                              fast.triangle_count, portable.vertex_count,
                              portable.triangle_count);
                    isosurf_mesh_free(&fast);
                }
                isosurf_mesh_free(&portable);
            }
    isosurf_volume_index_free(index);
    free(data);
}

/* The pdep pair rows of random planes against the portable interleave. */
static void check_pair_rows(void)
{
    if (!isosurf__mc_cpu_has_fast_pdep()) {
        printf("test_mc_cells: no fast pdep on this CPU: pdep pair rows not run\n");
        return;
    }
    const size_t widths[] = {2, 3, 63, 64, 65, 127, 128, 129, 200};
    for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
        size_t nx = widths[wi], ny = 5, rw = bit_row_words(nx), pw = bit_pair_words(nx);
        uint64_t *plane = calloc(rw * ny, 8), *got = calloc(pw * ny, 8), *want = calloc(pw, 8);
        for (size_t j = 0; j < ny; j++)
            for (size_t w = 0; w + 1 < rw; w++)
                plane[j * rw + w] = rng() & bit_cell_mask(nx + 1, w); /* bits < nx */
        isosurf__mc_pair_plane_bmi2(plane, NULL, nx, ny, got);
        for (size_t j = 0; j + 1 < ny; j++) {
            bit_pair_row(plane + j * rw, plane + (j + 1) * rw, rw, want);
            CHECK_MSG(!memcmp(got + j * pw, want, pw * 8), "nx %zu: pair row %zu differs", nx, j);
            for (size_t i = 0; i + 1 < nx; i++) {
                unsigned nib = bit_pair_nibble((const uint8_t *)want, i), expect = 0;
                for (unsigned x = 0; x < 2; x++)
                    for (unsigned y = 0; y < 2; y++)
                        expect |= (unsigned)(plane[(j + y) * rw + (i + x) / 64] >>
                                             ((i + x) % 64) & 1u)
                                  << (2 * x + y);
                CHECK_MSG(nib == expect, "nx %zu row %zu cell %zu: nibble %x, want %x", nx, j, i,
                          nib, expect);
            }
        }
        /* With row kinds: rows 1 and 2 cleared and marked ROW_OUTSIDE, the
         * others ROW_MIXED; the pair rows are the same as without kinds,
         * the buffer's old contents overwritten with zeros. */
        uint8_t kind[5] = {ROW_MIXED, ROW_OUTSIDE, ROW_OUTSIDE, ROW_MIXED, ROW_MIXED};
        memset(plane + 1 * rw, 0, 2 * rw * 8);
        uint64_t *plain = calloc(pw * ny, 8);
        isosurf__mc_pair_plane_bmi2(plane, NULL, nx, ny, plain);
        memset(got, 0xa5, pw * ny * 8);
        isosurf__mc_pair_plane_bmi2(plane, kind, nx, ny, got);
        CHECK_MSG(!memcmp(got, plain, pw * (ny - 1) * 8), "nx %zu: pair rows with kinds differ", nx);
        free(plain);
        free(plane);
        free(got);
        free(want);
    }
}

/* Pair order moves corner x + 2y + 4z to bit 2x + y + 4z, and the table in
 * pair order keeps every case's triangles (as id offsets of its edges). */
static void check_pair_tables(void)
{
    mc_table table;
    isosurf__mc_table_build(&table);
    static mc_cells cells, plain;
    size_t nx = 37;
    isosurf__mc_cells_build(&cells, &table, nx, 1);
    isosurf__mc_cells_build(&plain, &table, nx, 0); /* mc: every case as the table */
    for (unsigned code = 0; code < 256; code++) {
        unsigned pc = 0;
        for (unsigned q = 0; q < 8; q++)
            if ((code >> q) & 1)
                pc |= 1u << (2 * (q & 1) + ((q >> 1) & 1) + 4 * (q >> 2));
        CHECK(mc_pair_order(code) == pc);
        CHECK(mc_pair_order(pc) == code);
        CHECK(table.triangle_count[code] <= MC_CELL_IDS / 3);
        /* mc33's slow cases read as none, the others as the table */
        unsigned want = isosurf__mc33_case_is_simple(code) ? table.triangle_count[code] : 0;
        CHECK(cells.triangle_count[pc] == want);
        CHECK(plain.triangle_count[pc] == table.triangle_count[code]);
        CHECK(plain.ids[code & 1][pc].count == 3 * (ptrdiff_t)table.triangle_count[code]);
        for (int parity = 0; parity < 2; parity++) {
            const mc_cell_ids *t = &cells.ids[parity][pc];
            CHECK(t->count == 3 * (ptrdiff_t)want);
            for (ptrdiff_t v = 0; v < t->count && v < MC_CELL_IDS; v++) {
                CHECK(t->off[v] == cells.edge[parity][table.triangles[code][v]]);
                /* emit_avx512.c's lane: of row j's 16 ids or row j + 1's */
                ptrdiff_t lane = cells.lanes[parity][pc][v], row = MC_ID_STRIDE * (ptrdiff_t)nx;
                CHECK(t->off[v] == (lane < 16 ? lane : row + lane - 16));
            }
        }
    }
    /* Pass 1's count (mc.c's count_cells): bit_slow_cells marks exactly
     * mc33's slow cases, and every other case with corners on both sides
     * has its crossed edges less two triangles in the table. */
    for (unsigned code = 0; code < 256; code++) {
        uint64_t v[2][4];
        for (unsigned q = 0; q < 8; q++)
            v[q & 1][q >> 1] = (code >> q) & 1u;
        unsigned crossed = 0, pc = mc_pair_order(code);
        for (int e = 0; e < 12; e++) {
            int c0, c1;
            mc_edge_corners(e, &c0, &c1);
            crossed += ((code >> c0) ^ (code >> c1)) & 1u;
        }
        int active = code != 0 && code != 255, slow = (int)(bit_slow_cells(v) & 1u);
        CHECK(plain.edge_count[pc] == crossed && cells.edge_count[pc] == crossed);
        CHECK_MSG(slow == (active && !isosurf__mc33_case_is_simple(code)),
                  "case %02x: bit_slow_cells says %d", code, slow);
        if (active && !slow)
            CHECK_MSG(table.triangle_count[code] + 2u == crossed,
                      "case %02x: %d triangles for %u crossed edges", code,
                      table.triangle_count[code], crossed);
    }
    /* Edge offsets: the id of edge 4 * axis + r of layer k's cell (0, 0) is
     * in slot (k + z) & 1 (x, y edges) or the z field, at sample (x, y). */
    for (int parity = 0; parity < 2; parity++)
        for (int e = 0; e < 12; e++) {
            int axis = e / 4, r = e % 4, d[3] = {0, 0, 0};
            int other[2] = {axis == 0 ? 1 : 0, axis == 2 ? 1 : 2};
            d[other[0]] = r & 1;
            d[other[1]] = r >> 1;
            ptrdiff_t field = axis == 2 ? MC_ID_Z
                              : axis == 0 ? MC_ID_X((parity + d[2]) & 1)
                                          : MC_ID_Y((parity + d[2]) & 1);
            ptrdiff_t want = MC_ID_STRIDE * ((ptrdiff_t)d[1] * (ptrdiff_t)nx + d[0]) + field;
            CHECK_MSG(cells.edge[parity][e] == want, "parity %d edge %d: offset %td, want %td",
                      parity, e, cells.edge[parity][e], want);
        }
}

int main(void)
{
    check_pair_tables();
    check_pair_rows();
    const size_t shapes[][3] = {{2, 2, 2}, {3, 4, 3}, {63, 5, 4}, {64, 4, 5},
                                {65, 3, 4}, {66, 5, 3}, {130, 4, 6}};
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++)
        for (size_t s = 0; s < sizeof shapes / sizeof shapes[0]; s++)
            check_paths_agree((isosurf_dtype)t, shapes[s]);
    if (!isosurf__mc_cpu_has_fast_pdep())
        printf("test_mc_cells: every run took the portable path on this CPU\n");
    else if (!isosurf__mc_cpu_has_avx512())
        printf("test_mc_cells: no AVX-512 on this CPU: its emit not run\n");
    return test_finish("test_mc_cells");
}
