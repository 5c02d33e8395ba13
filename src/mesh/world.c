/*
 * world.c - from the extraction frame to the scanner's world (isosurf.h,
 * "World coordinates"). The extractors place sample (i, j, k) at
 * O + (i*sx, j*sy, k*sz); the file says it sits at O + D (i*sx, j*sy, k*sz),
 * D the direction matrix (unit columns). So every position p maps to
 * F (O + D (p - O)), F = diag(-1, -1, 1) for a RAS <-> LPS conversion,
 * else the identity: an affine map x -> M x + t with M = F D.
 *
 * Normals are covectors: the outward normal of the image of a surface is
 * M^-T n (its dot product with M n is |n|^2 > 0, so it stays on the side
 * M moves the old outside to), computed as cof(M) n / det M and
 * normalised. The triangle normal (b - a) x (c - a) becomes cof(M) times
 * it, which points inward when det M < 0: then every triangle's winding
 * is reversed. F has determinant +1 and never changes the winding.
 */
#include "common.h"

#include <math.h>
#include <string.h>

const char *isosurf_space_name(isosurf_space space)
{
    switch (space) {
    case ISOSURF_SPACE_RAS: return "RAS";
    case ISOSURF_SPACE_LPS: return "LPS";
    case ISOSURF_SPACE_OTHER: return "other";
    default: return "unknown";
    }
}

/* M, the space of the result and whether x and y are negated (*flip);
 * returns 0 for the identity map. */
static int world_matrix(const isosurf_volume_data *v, isosurf_space target, double m[3][3],
                        isosurf_space *space, int *flip_out)
{
    int s = v->space;
    *space = (isosurf_space)s;
    *flip_out = 0;
    memset(m, 0, 9 * sizeof m[0][0]);
    if (s != ISOSURF_SPACE_RAS && s != ISOSURF_SPACE_LPS && s != ISOSURF_SPACE_OTHER) {
        *space = ISOSURF_SPACE_UNKNOWN;
        m[0][0] = m[1][1] = m[2][2] = 1.0;
        return 0;
    }
    int flip = (s == ISOSURF_SPACE_RAS && target == ISOSURF_SPACE_LPS) ||
               (s == ISOSURF_SPACE_LPS && target == ISOSURF_SPACE_RAS);
    if (flip)
        *space = target;
    *flip_out = flip;
    int identity = !flip;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            m[r][c] = (flip && r < 2 ? -1.0 : 1.0) * v->direction[r][c];
            identity = identity && m[r][c] == (r == c ? 1.0 : 0.0);
        }
    return !identity;
}

static double det3(const double m[3][3])
{
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

isosurf_space isosurf_volume_world_affine(const isosurf_volume_data *volume, isosurf_space target,
                                          double affine[4][4])
{
    double m[3][3];
    isosurf_space space;
    int flip;
    world_matrix(volume, target, m, &space, &flip);
    const isosurf_volume *view = &volume->view;
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++)
            affine[r][c] = r == 3 && c == 3 ? 1.0 : 0.0;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            affine[r][c] = m[r][c] * (view->spacing[c] == 0 ? 1.0 : view->spacing[c]);
        affine[r][3] = (flip && r < 2 ? -1.0 : 1.0) * view->origin[r];
    }
    return space;
}

isosurf_status isosurf_world_map_init(isosurf_world_map *map, const isosurf_volume_data *volume,
                                      isosurf_space target, isosurf_error *err)
{
    ISOSURF_REQUIRE(map != NULL && volume != NULL, err);
    memset(map, 0, sizeof *map);
    ISOSURF_RETURN_IF(target != ISOSURF_SPACE_UNKNOWN && target != ISOSURF_SPACE_RAS &&
                          target != ISOSURF_SPACE_LPS,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "mesh to world: target space %d is not UNKNOWN, RAS or LPS", (int)target);
    isosurf_space space;
    int flip;
    int active = world_matrix(volume, target, map->m, &space, &flip);
    double det = det3(map->m);
    ISOSURF_RETURN_IF(!(fabs(det) > 1e-6) || !isfinite(det), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "mesh to world: the volume's direction matrix is singular or not finite "
                      "(determinant %g)",
                      det);
    map->space = (int)space;
    map->moves = active;
    map->reverse = active && det < 0;
    const double *o = volume->view.origin;
    for (int r = 0; r < 3; r++) {
        map->o[r] = o[r];
        map->t[r] = (flip && r < 2 ? -1.0 : 1.0) * o[r];
    }
    /* cof(M) / sign(det): M^-T up to a positive factor. */
    const double(*m)[3] = (const double(*)[3])map->m;
    double sgn = det < 0 ? -1.0 : 1.0;
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++) {
            int r1 = (r + 1) % 3, r2 = (r + 2) % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            map->normal[r][k] = sgn * (m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]);
        }
    return ISOSURF_OK;
}

void isosurf_world_map_apply(const isosurf_world_map *map, isosurf_mesh *mesh, size_t v0,
                             size_t v1, size_t t0, size_t t1)
{
    if (!map->moves)
        return;
    const double(*m)[3] = (const double(*)[3])map->m;
    const double *o = map->o, *t = map->t;
    for (size_t v = v0; v < v1; v++) {
        float *p = mesh->positions + 3 * v;
        double d[3] = {(double)p[0] - o[0], (double)p[1] - o[1], (double)p[2] - o[2]};
        for (int r = 0; r < 3; r++)
            p[r] = (float)(t[r] + m[r][0] * d[0] + m[r][1] * d[1] + m[r][2] * d[2]);
    }
    if (mesh->normals) {
        const double(*c)[3] = (const double(*)[3])map->normal;
        for (size_t v = v0; v < v1; v++) {
            float *n = mesh->normals + 3 * v;
            double q[3];
            for (int r = 0; r < 3; r++)
                q[r] = c[r][0] * n[0] + c[r][1] * n[1] + c[r][2] * n[2];
            double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
            for (int r = 0; r < 3; r++)
                n[r] = len > 0 ? (float)(q[r] / len) : 0.0f;
        }
    }
    if (map->reverse)
        for (size_t f = t0; f < t1; f++) {
            uint32_t *tri = mesh->indices + 3 * f;
            uint32_t b = tri[1];
            tri[1] = tri[2];
            tri[2] = b;
        }
}

isosurf_status isosurf_mesh_to_world(isosurf_mesh *mesh, const isosurf_volume_data *volume,
                                     isosurf_space target, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL && volume != NULL, err);
    ISOSURF_REQUIRE(mesh->positions != NULL || mesh->vertex_count == 0, err);
    ISOSURF_REQUIRE(mesh->indices != NULL || mesh->triangle_count == 0, err);
    ISOSURF_RETURN_IF(target != ISOSURF_SPACE_UNKNOWN && target != ISOSURF_SPACE_RAS &&
                          target != ISOSURF_SPACE_LPS,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "mesh to world: target space %d is not UNKNOWN, RAS or LPS", (int)target);
    ISOSURF_RETURN_IF(mesh->space != ISOSURF_SPACE_UNKNOWN, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "mesh to world: the mesh is already in world space (%s)",
                      isosurf_space_name((isosurf_space)mesh->space));
    isosurf_world_map map;
    isosurf_status st = isosurf_world_map_init(&map, volume, target, err);
    if (st != ISOSURF_OK)
        return st;
    isosurf_world_map_apply(&map, mesh, 0, mesh->vertex_count, 0, mesh->triangle_count);
    mesh->space = map.space;
    return ISOSURF_OK;
}
