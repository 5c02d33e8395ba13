/*
 * fields.c - the synthetic f32 fields of isosurf_field_generate (sphere,
 * torus, gyroid, metaballs, saddle, seeded value noise) and their analytic
 * facts (isosurf_field_get_info).
 *
 * box and csg (box union sphere) have sharp edges and corners, for the dual
 * methods; their box is off-centre with half-widths that are no simple
 * fraction of the unit, so its faces, edges and corners miss the grid planes
 * of the usual sizes. isosurf_field_eval gives every closed-form field's
 * value and exact gradient at any point.
 *
 * Every field is sampled on an n^3 grid over [-1, 1]^3: sample i sits at
 * p = -1 + 2 i / (n - 1) on each axis (exactly -1, 0 and 1 where the grid has
 * them). Values are computed in double and rounded to float once.
 *
 * Speed: each field is written as a product or sum of per-axis terms where it
 * can be (gyroid: sin/cos tables; metaballs: a Gaussian factorises into three
 * 1-D Gaussians; noise: per-axis lattice cell and fade weight), so the inner
 * loop over x does a few multiply-adds per sample and no transcendental call.
 * z-slices run in parallel under OpenMP; each sample depends on its position
 * only, so the output is identical for every thread count.
 *
 * Seeded fields draw from splitmix64 (G. Steele, D. Lea, C. Flood, "Fast
 * splittable pseudorandom number generators", OOPSLA 2014), mapped to doubles
 * by taking 53 bits times 2^-53: integer operations and exact conversions, the
 * same on every platform.
 */
#include "common.h"

#include <math.h>
#include <string.h>
#include <strings.h>

#define FIELD_PI 3.14159265358979323846

#define METABALL_COUNT 6
#define METABALL_MAX_RADIUS 0.45 /* centres lie in the ball |c| <= 0.45 */
#define METABALL_SIGMA_MIN 0.12
#define METABALL_SIGMA_MAX 0.20

/* The box of box and csg: centre and half-widths; csg adds the sphere
 * centred on the box's +x face with radius CSG_RADIUS (smaller than the
 * face, so box and sphere meet along a circle inside the face, and their
 * union's area is the box's plus pi r^2, its volume the box's plus a half
 * ball). */
static const double box_centre[3] = {0.0123, -0.0217, 0.0311};
static const double box_half[3] = {0.4571, 0.5523, 0.4933};
#define CSG_RADIUS 0.3
#define BOX_AREA (8.0 * (0.4571 * 0.5523 + 0.5523 * 0.4933 + 0.4933 * 0.4571))
#define BOX_VOLUME (8.0 * 0.4571 * 0.5523 * 0.4933)

#define NOISE_CELLS 8 /* lattice cells per axis: NOISE_CELLS + 1 points */
#define NOISE_POINTS (NOISE_CELLS + 1)

static const isosurf_field_info field_table[ISOSURF_FIELD_COUNT] = {
    [ISOSURF_FIELD_SPHERE] = {"sphere", 0.0, 4.0 * FIELD_PI * 0.75 * 0.75,
                              4.0 / 3.0 * FIELD_PI * 0.75 * 0.75 * 0.75, 0, 1},
    [ISOSURF_FIELD_TORUS] = {"torus", 0.0, 4.0 * FIELD_PI * FIELD_PI * 0.55 * 0.25,
                             2.0 * FIELD_PI * FIELD_PI * 0.55 * 0.25 * 0.25, 1, 1},
    [ISOSURF_FIELD_GYROID] = {"gyroid", 0.0, NAN, NAN, -1, 0},
    [ISOSURF_FIELD_METABALLS] = {"metaballs", 0.5, NAN, NAN, -1, 1},
    [ISOSURF_FIELD_SADDLE] = {"saddle", 0.0, NAN, NAN, -1, 0},
    [ISOSURF_FIELD_NOISE] = {"noise", 0.0, NAN, NAN, -1, 0},
    [ISOSURF_FIELD_BOX] = {"box", 0.0, BOX_AREA, BOX_VOLUME, 0, 1},
    [ISOSURF_FIELD_CSG] = {"csg", 0.0, BOX_AREA + FIELD_PI * CSG_RADIUS * CSG_RADIUS,
                           BOX_VOLUME + 2.0 / 3.0 * FIELD_PI * CSG_RADIUS * CSG_RADIUS * CSG_RADIUS,
                           0, 1},
};

int isosurf_field_parse(const char *name, isosurf_field_kind *out)
{
    if (!name || !out)
        return 0;
    for (int k = 0; k < ISOSURF_FIELD_COUNT; k++) {
        if (strcasecmp(name, field_table[k].name) == 0) {
            *out = (isosurf_field_kind)k;
            return 1;
        }
    }
    return 0;
}

const isosurf_field_info *isosurf_field_get_info(isosurf_field_kind kind)
{
    return (unsigned)kind < ISOSURF_FIELD_COUNT ? &field_table[kind] : NULL;
}

/* ---- seeded randomness ---- */

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1), exactly representable. */
static double random_unit(uint64_t *state)
{
    return (double)(splitmix64(state) >> 11) * 0x1.0p-53;
}

/* ---- per-call state ---- */

/* Per-axis tables of one call, n entries each. Sample i of every axis sits at
 * the same coordinate (the grid is a cube). */
typedef struct field_ctx {
    isosurf_field_kind kind;
    size_t n;
    const double *p;    /* coordinate of sample i */
    const double *tab;  /* kind-specific tables, see prepare_* */
    const double *lattice; /* noise: NOISE_POINTS^3 values, x fastest */
} field_ctx;

/* Table slots per kind: gyroid sin, cos; metaballs 3 per ball (x, y, z
 * Gaussian factors); noise cell index and fade weight. */
static size_t table_count(isosurf_field_kind kind)
{
    switch (kind) {
    case ISOSURF_FIELD_GYROID: return 2;
    case ISOSURF_FIELD_METABALLS: return 3 * METABALL_COUNT;
    case ISOSURF_FIELD_NOISE: return 2;
    default: return 0;
    }
}

static void prepare_gyroid(size_t n, const double *p, double *tab)
{
    for (size_t i = 0; i < n; i++) {
        double u = 4.0 * FIELD_PI * (p[i] + 1.0);
        tab[i] = sin(u);
        tab[n + i] = cos(u);
    }
}

/* The balls' centres and 1 / (2 s^2), drawn from the seed. */
static void draw_metaballs(uint64_t seed, double centre[METABALL_COUNT][3],
                           double inv[METABALL_COUNT])
{
    uint64_t state = seed;
    for (int b = 0; b < METABALL_COUNT; b++) {
        double *c = centre[b], r2;
        do { /* uniform in the ball, by rejection from its cube */
            for (int a = 0; a < 3; a++)
                c[a] = METABALL_MAX_RADIUS * (2.0 * random_unit(&state) - 1.0);
            r2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        } while (r2 > METABALL_MAX_RADIUS * METABALL_MAX_RADIUS);
        double s = METABALL_SIGMA_MIN + (METABALL_SIGMA_MAX - METABALL_SIGMA_MIN) *
                                            random_unit(&state);
        inv[b] = 1.0 / (2.0 * s * s);
    }
}

static void prepare_metaballs(size_t n, const double *p, uint64_t seed, double *tab)
{
    double centre[METABALL_COUNT][3], inv[METABALL_COUNT];
    draw_metaballs(seed, centre, inv);
    for (int b = 0; b < METABALL_COUNT; b++) {
        for (int a = 0; a < 3; a++) {
            double *g = tab + (size_t)(3 * b + a) * n;
            for (size_t i = 0; i < n; i++) {
                double d = p[i] - centre[b][a];
                g[i] = exp(-d * d * inv[b]);
            }
        }
    }
}

static void prepare_noise(size_t n, uint64_t seed, double *tab, double *lattice)
{
    uint64_t state = seed ^ 0x6e6f697365u; /* "noise": a stream apart from metaballs */
    for (size_t l = 0; l < NOISE_POINTS * NOISE_POINTS * NOISE_POINTS; l++)
        lattice[l] = 2.0 * random_unit(&state) - 1.0;
    for (size_t i = 0; i < n; i++) {
        double u = (double)NOISE_CELLS * (double)i / (double)(n - 1);
        size_t cell = u >= NOISE_CELLS ? NOISE_CELLS - 1 : (size_t)u;
        double t = u - (double)cell;
        tab[i] = (double)cell;
        tab[n + i] = t * t * t * (t * (6.0 * t - 15.0) + 10.0); /* quintic fade, C2 */
    }
}

/* ---- fields with sharp features, point by point ---- */

/* Minus the Euclidean signed distance to the box (positive inside), and its
 * gradient: outside, away from the nearest point of the box; inside, the
 * inward normal of the nearest face (the first of equally near ones). */
static double box_value(const double p[3], double g[3])
{
    double q[3], out2 = 0, inner = -INFINITY;
    int axis = 0;
    for (int a = 0; a < 3; a++) {
        q[a] = fabs(p[a] - box_centre[a]) - box_half[a];
        if (q[a] > 0)
            out2 += q[a] * q[a];
        if (q[a] > inner) {
            inner = q[a];
            axis = a;
        }
    }
    double out = sqrt(out2);
    for (int a = 0; a < 3; a++) {
        double s = p[a] >= box_centre[a] ? 1.0 : -1.0;
        if (out2 > 0)
            g[a] = q[a] > 0 ? -s * q[a] / out : 0.0;
        else
            g[a] = a == axis ? -s : 0.0;
    }
    return out2 > 0 ? -out : -inner;
}

/* The union of the box and the sphere: the larger of the two values, and
 * that one's gradient (the box's on a tie). */
static double csg_value(const double p[3], double g[3])
{
    double gb[3], d[3], r2 = 0;
    double fb = box_value(p, gb);
    const double centre[3] = {box_centre[0] + box_half[0], box_centre[1], box_centre[2]};
    for (int a = 0; a < 3; a++) {
        d[a] = p[a] - centre[a];
        r2 += d[a] * d[a];
    }
    double r = sqrt(r2), fs = CSG_RADIUS - r;
    for (int a = 0; a < 3; a++)
        g[a] = fs > fb ? (r > 0 ? -d[a] / r : 0.0) : gb[a];
    return fs > fb ? fs : fb;
}

static void row_box(const field_ctx *c, size_t j, size_t k, float *out)
{
    double g[3];
    for (size_t i = 0; i < c->n; i++) {
        const double p[3] = {c->p[i], c->p[j], c->p[k]};
        out[i] = (float)box_value(p, g);
    }
}

static void row_csg(const field_ctx *c, size_t j, size_t k, float *out)
{
    double g[3];
    for (size_t i = 0; i < c->n; i++) {
        const double p[3] = {c->p[i], c->p[j], c->p[k]};
        out[i] = (float)csg_value(p, g);
    }
}

/* ---- one row (fixed j, k) of each field ---- */

static void row_sphere(const field_ctx *c, size_t j, size_t k, float *out)
{
    double y = c->p[j], z = c->p[k], yz = y * y + z * z;
    for (size_t i = 0; i < c->n; i++) {
        double x = c->p[i];
        out[i] = (float)(0.75 - sqrt(x * x + yz));
    }
}

static void row_torus(const field_ctx *c, size_t j, size_t k, float *out)
{
    double y = c->p[j], z = c->p[k];
    for (size_t i = 0; i < c->n; i++) {
        double x = c->p[i], q = sqrt(x * x + y * y) - 0.55;
        out[i] = (float)(0.25 - sqrt(q * q + z * z));
    }
}

static void row_gyroid(const field_ctx *c, size_t j, size_t k, float *out)
{
    const double *s = c->tab, *co = c->tab + c->n;
    double sy = s[j], cy = co[j], sz = s[k], cz = co[k], syz = sy * cz;
    for (size_t i = 0; i < c->n; i++)
        out[i] = (float)(s[i] * cy + syz + sz * co[i]);
}

static void row_metaballs(const field_ctx *c, size_t j, size_t k, float *out)
{
    size_t n = c->n;
    double yz[METABALL_COUNT];
    for (int b = 0; b < METABALL_COUNT; b++)
        yz[b] = c->tab[(size_t)(3 * b + 1) * n + j] * c->tab[(size_t)(3 * b + 2) * n + k];
    for (size_t i = 0; i < n; i++) {
        double f = 0;
        for (int b = 0; b < METABALL_COUNT; b++)
            f += c->tab[(size_t)(3 * b) * n + i] * yz[b];
        out[i] = (float)f;
    }
}

static void row_saddle(const field_ctx *c, size_t j, size_t k, float *out)
{
    double y = c->p[j], z = c->p[k], rest = -y * y - z;
    for (size_t i = 0; i < c->n; i++)
        out[i] = (float)(c->p[i] * c->p[i] + rest);
}

static double lerp(double a, double b, double t) { return a + t * (b - a); }

static void row_noise(const field_ctx *c, size_t j, size_t k, float *out)
{
    size_t n = c->n;
    const double *cell = c->tab, *fade = c->tab + n;
    size_t cy = (size_t)cell[j], cz = (size_t)cell[k];
    double ty = fade[j], tz = fade[k];
    /* Collapse y and z first: the row needs NOISE_POINTS values along x. */
    double line[NOISE_POINTS];
    for (size_t a = 0; a < NOISE_POINTS; a++) {
        const double *l = c->lattice + a;
        double v00 = l[(cz * NOISE_POINTS + cy) * NOISE_POINTS];
        double v10 = l[(cz * NOISE_POINTS + cy + 1) * NOISE_POINTS];
        double v01 = l[((cz + 1) * NOISE_POINTS + cy) * NOISE_POINTS];
        double v11 = l[((cz + 1) * NOISE_POINTS + cy + 1) * NOISE_POINTS];
        line[a] = lerp(lerp(v00, v10, ty), lerp(v01, v11, ty), tz);
    }
    for (size_t i = 0; i < n; i++) {
        size_t cx = (size_t)cell[i];
        out[i] = (float)lerp(line[cx], line[cx + 1], fade[i]);
    }
}

typedef void (*row_fn)(const field_ctx *c, size_t j, size_t k, float *out);

static row_fn field_row(isosurf_field_kind kind)
{
    switch (kind) {
    case ISOSURF_FIELD_SPHERE: return row_sphere;
    case ISOSURF_FIELD_TORUS: return row_torus;
    case ISOSURF_FIELD_GYROID: return row_gyroid;
    case ISOSURF_FIELD_METABALLS: return row_metaballs;
    case ISOSURF_FIELD_SADDLE: return row_saddle;
    case ISOSURF_FIELD_NOISE: return row_noise;
    case ISOSURF_FIELD_BOX: return row_box;
    case ISOSURF_FIELD_CSG: return row_csg;
    }
    return NULL;
}

/* One function-pointer call per row of n samples, not per sample. */
static void fill_volume(const field_ctx *c, size_t k0, size_t k1, float *data)
{
    row_fn row = field_row(c->kind);
    ptrdiff_t n = (ptrdiff_t)c->n, lo = (ptrdiff_t)k0, hi = (ptrdiff_t)k1;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (n >= 32)
#endif
    for (ptrdiff_t k = lo; k < hi; k++)
        for (ptrdiff_t j = 0; j < n; j++)
            row(c, (size_t)j, (size_t)k, data + ((size_t)(k - lo) * c->n + (size_t)j) * c->n);
}

/* isosurf_field_generate_planes; isosurf_field_generate is planes [0, n). */
static isosurf_status generate_planes(isosurf_field_kind kind, size_t n, uint64_t seed, size_t k0,
                                      size_t k1, isosurf_volume_data *out,
                                      const isosurf_allocator *allocator, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_RETURN_IF((unsigned)kind >= ISOSURF_FIELD_COUNT, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "field: unknown kind %d", (int)kind);
    ISOSURF_RETURN_IF(n < 2, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "field %s: n = %zu, need at least 2 samples per axis",
                      field_table[kind].name, n);
    ISOSURF_RETURN_IF(k0 >= k1 || k1 > n, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "field %s: planes [%zu, %zu) are not a part of the %zu planes",
                      field_table[kind].name, k0, k1, n);
    isosurf_status st = isosurf_volume_data_alloc(out, ISOSURF_F32, n, n, k1 - k0, allocator, err);
    if (st != ISOSURF_OK)
        return st;

    /* n^3 floats fit, so (1 + tables) * n doubles plus the lattice do too. */
    size_t tables = table_count(kind);
    size_t scratch_count = (1 + tables) * n + NOISE_POINTS * NOISE_POINTS * NOISE_POINTS;
    double *scratch = isosurf__alloc(&out->allocator, scratch_count * sizeof *scratch);
    if (!scratch) {
        isosurf_volume_data_free(out);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                            "field %s: cannot allocate tables for n = %zu", field_table[kind].name,
                            n);
    }
    double *p = scratch, *tab = scratch + n, *lattice = tab + tables * n;
    for (size_t i = 0; i < n; i++)
        p[i] = -1.0 + 2.0 * (double)i / (double)(n - 1);
    if (kind == ISOSURF_FIELD_GYROID)
        prepare_gyroid(n, p, tab);
    else if (kind == ISOSURF_FIELD_METABALLS)
        prepare_metaballs(n, p, seed, tab);
    else if (kind == ISOSURF_FIELD_NOISE)
        prepare_noise(n, seed, tab, lattice);

    field_ctx ctx = {kind, n, p, tab, lattice};
    fill_volume(&ctx, k0, k1, out->data);
    isosurf__free(&out->allocator, scratch);

    double h = 2.0 / (double)(n - 1);
    for (int a = 0; a < 3; a++) {
        out->view.spacing[a] = h;
        out->view.origin[a] = -1.0;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf_field_generate(isosurf_field_kind kind, size_t n, uint64_t seed,
                                      isosurf_volume_data *out,
                                      const isosurf_allocator *allocator, isosurf_error *err)
{
    return generate_planes(kind, n, seed, 0, n, out, allocator, err);
}

isosurf_status isosurf_field_generate_planes(isosurf_field_kind kind, size_t n, uint64_t seed,
                                             size_t k0, size_t k1, isosurf_volume_data *out,
                                             const isosurf_allocator *allocator,
                                             isosurf_error *err)
{
    return generate_planes(kind, n, seed, k0, k1, out, allocator, err);
}

isosurf_status isosurf_field_eval(isosurf_field_kind kind, uint64_t seed, const double p[3],
                                  double *value, double gradient[3], isosurf_error *err)
{
    ISOSURF_REQUIRE(p != NULL && value != NULL, err);
    ISOSURF_RETURN_IF((unsigned)kind >= ISOSURF_FIELD_COUNT, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "field: unknown kind %d", (int)kind);
    double g[3] = {0, 0, 0}, f = 0;
    const double x = p[0], y = p[1], z = p[2];
    switch (kind) {
    case ISOSURF_FIELD_SPHERE: {
        double r = sqrt(x * x + y * y + z * z);
        f = 0.75 - r;
        for (int a = 0; a < 3; a++)
            g[a] = r > 0 ? -p[a] / r : 0.0;
        break;
    }
    case ISOSURF_FIELD_TORUS: {
        double rho = sqrt(x * x + y * y), q = rho - 0.55, d = sqrt(q * q + z * z);
        f = 0.25 - d;
        if (d > 0 && rho > 0) {
            g[0] = -q / d * x / rho;
            g[1] = -q / d * y / rho;
        }
        g[2] = d > 0 ? -z / d : 0.0;
        break;
    }
    case ISOSURF_FIELD_GYROID: {
        double w = 4.0 * FIELD_PI, u[3], s[3], c[3];
        for (int a = 0; a < 3; a++) {
            u[a] = w * (p[a] + 1.0);
            s[a] = sin(u[a]);
            c[a] = cos(u[a]);
        }
        f = s[0] * c[1] + s[1] * c[2] + s[2] * c[0];
        g[0] = w * (c[0] * c[1] - s[2] * s[0]);
        g[1] = w * (c[1] * c[2] - s[0] * s[1]);
        g[2] = w * (c[2] * c[0] - s[1] * s[2]);
        break;
    }
    case ISOSURF_FIELD_METABALLS: {
        double centre[METABALL_COUNT][3], inv[METABALL_COUNT];
        draw_metaballs(seed, centre, inv);
        for (int b = 0; b < METABALL_COUNT; b++) {
            double d[3], r2 = 0;
            for (int a = 0; a < 3; a++) {
                d[a] = p[a] - centre[b][a];
                r2 += d[a] * d[a];
            }
            double e = exp(-r2 * inv[b]);
            f += e;
            for (int a = 0; a < 3; a++)
                g[a] -= 2.0 * inv[b] * d[a] * e;
        }
        break;
    }
    case ISOSURF_FIELD_SADDLE:
        f = x * x - y * y - z;
        g[0] = 2 * x;
        g[1] = -2 * y;
        g[2] = -1;
        break;
    case ISOSURF_FIELD_NOISE:
        return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                            "field noise: no closed form to evaluate (sample it instead)");
    case ISOSURF_FIELD_BOX: f = box_value(p, g); break;
    case ISOSURF_FIELD_CSG: f = csg_value(p, g); break;
    }
    *value = f;
    if (gradient)
        memcpy(gradient, g, sizeof g);
    return ISOSURF_OK;
}
