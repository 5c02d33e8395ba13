/* stream_raw.c - the surface of a raw volume too large for memory, written
 * to a PLY slab by slab: only one slab's sample planes (mapped from the
 * file) and one slab's mesh are held at a time. The parts of a split of the
 * grid's cell layers, extracted in order, make byte for byte the mesh
 * isosurf_extract makes (isosurf_extract_part), so a first pass counts each
 * slab's vertices and triangles, which places every record in the file, and
 * a second extracts each slab and writes its records at their place: the
 * file `isosurf extract RAW --dims NX,NY,NZ --type T -l LEVEL -o OUT` writes.
 *
 *     cc stream_raw.c $(pkg-config --cflags --libs isosurf) -o stream_raw
 *     ./stream_raw ct.raw 512,512,4000 i16 300 bone.ply 64
 */
#define _FILE_OFFSET_BITS 64
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <isosurf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { CHUNK = 4096,      /* records per write */
       VERTEX_BYTES = 24 }; /* a vertex record: x y z nx ny nz, float32 */

/* The planes of `part` and the halo its method reads, mapped from the file. */
static isosurf_status read_slab(const char *path, const isosurf_read_options *read,
                                isosurf_part *part, isosurf_volume_data *planes, isosurf_error *err)
{
    size_t p0, p1, dims[3];
    isosurf_status st = isosurf_part_planes(ISOSURF_METHOD_MC33, part, &p0, &p1, err);
    part->view_z = p0;
    return st != ISOSURF_OK ? st : isosurf_read_volume_planes(path, read, p0, p1, dims, planes, err);
}

/* Writes the slab's vertex and face records at their place in the file. */
static int write_slab(FILE *f, const isosurf_mesh *mesh, long long vertex_at, long long face_at)
{
    static unsigned char buf[CHUNK * VERTEX_BYTES];
    size_t vertex_bytes = isosurf_ply_part_vertex_bytes(mesh);
    int ok = 1;
    for (size_t v = 0; ok && v < mesh->vertex_count; v += CHUNK) {
        size_t end = v + CHUNK < mesh->vertex_count ? v + CHUNK : mesh->vertex_count;
        isosurf_ply_part_vertices(mesh, v, end, buf);
        ok = fseeko(f, vertex_at + (long long)(v * vertex_bytes), SEEK_SET) == 0 &&
             fwrite(buf, vertex_bytes, end - v, f) == end - v;
    }
    for (size_t t = 0; ok && t < mesh->triangle_count; t += CHUNK) {
        size_t end = t + CHUNK < mesh->triangle_count ? t + CHUNK : mesh->triangle_count;
        isosurf_ply_part_faces(mesh, t, end, 0, buf); /* indices already the whole mesh's */
        ok = fseeko(f, face_at + (long long)(t * ISOSURF_PLY_PART_FACE_BYTES), SEEK_SET) == 0 &&
             fwrite(buf, ISOSURF_PLY_PART_FACE_BYTES, end - t, f) == end - t;
    }
    return ok;
}

int main(int argc, char **argv)
{
    isosurf_read_options read = {0};
    isosurf_extract_options options = {0}; /* all zero: MC33, all cores, normals */
    isosurf_error err = {0};
    size_t per_slab = argc == 7 ? strtoul(argv[6], NULL, 10) : 64;
    if (argc < 6 || argc > 7 || sscanf(argv[2], "%zu,%zu,%zu", &read.raw_dims[0],
                                       &read.raw_dims[1], &read.raw_dims[2]) != 3 ||
        !isosurf_dtype_parse(argv[3], &read.raw_dtype) || per_slab == 0) {
        fprintf(stderr, "usage: %s RAW NX,NY,NZ TYPE LEVEL OUT.ply [LAYERS_PER_SLAB]\n", argv[0]);
        return 2;
    }
    read.format = ISOSURF_VOLUME_FORMAT_RAW;
    read.flags = ISOSURF_READ_MAP;
    double level = atof(argv[4]);
    size_t nz = read.raw_dims[2], layers = nz > 1 ? nz - 1 : 0;
    size_t slabs = (layers + per_slab - 1) / per_slab;
    size_t *counts = calloc(2 * slabs + 2, sizeof *counts); /* per slab: vertices, triangles */
    isosurf_mesh mesh = {0};
    isosurf_volume_data planes = {0};
    isosurf_status st = counts ? ISOSURF_OK : ISOSURF_ERR_NO_MEMORY;

    /* Pass 1: each slab's counts. */
    size_t vertices = 0, triangles = 0;
    for (size_t s = 0; st == ISOSURF_OK && s < slabs; s++) {
        isosurf_part part = {nz, 0, s * per_slab, (s + 1) * per_slab, 0};
        if (part.z1 > layers)
            part.z1 = layers;
        isosurf_extract_estimate estimate;
        if ((st = read_slab(argv[1], &read, &part, &planes, &err)) == ISOSURF_OK &&
            (st = isosurf_extract_part_estimate(&planes.view, level, &options, &part, &estimate,
                                                &err)) == ISOSURF_OK) {
            counts[2 * s] = estimate.vertices;
            counts[2 * s + 1] = estimate.triangles;
            vertices += estimate.vertices;
            triangles += estimate.triangles;
        }
        isosurf_volume_data_free(&planes);
    }

    /* Pass 2: the header, then each slab's records at their place, into a
     * temporary file renamed over OUT at the end. */
    char tmp[4096], header[512];
    snprintf(tmp, sizeof tmp, "%s.part", argv[5]);
    FILE *f = st == ISOSURF_OK ? fopen(tmp, "wb") : NULL;
    long long header_bytes = (long long)isosurf_ply_part_header(
        header, sizeof header, vertices, triangles, 1, ISOSURF_SPACE_UNKNOWN);
    int ok = f && fwrite(header, 1, (size_t)header_bytes, f) == (size_t)header_bytes;
    size_t vertex_offset = 0, triangle_offset = 0;
    for (size_t s = 0; ok && s < slabs; s++) {
        isosurf_part part = {nz, 0, s * per_slab, (s + 1) * per_slab, vertex_offset};
        if (part.z1 > layers)
            part.z1 = layers;
        ok = (st = read_slab(argv[1], &read, &part, &planes, &err)) == ISOSURF_OK &&
             (st = isosurf_extract_part(&planes.view, level, &options, &part, &mesh, &err)) ==
                 ISOSURF_OK &&
             write_slab(f, &mesh, header_bytes + VERTEX_BYTES * (long long)vertex_offset,
                        header_bytes + VERTEX_BYTES * (long long)vertices +
                            ISOSURF_PLY_PART_FACE_BYTES * (long long)triangle_offset);
        vertex_offset += counts[2 * s];
        triangle_offset += counts[2 * s + 1];
        isosurf_mesh_free(&mesh);
        isosurf_volume_data_free(&planes);
    }
    int closed = f && fclose(f) == 0;
    ok = ok && st == ISOSURF_OK && closed && rename(tmp, argv[5]) == 0;
    if (ok) {
        printf("%s: %zu vertices, %zu triangles, %zu slabs of %zu layers\n", argv[5], vertices,
               triangles, slabs, per_slab);
    } else {
        fprintf(stderr, "%s: %s\n", argv[5], st != ISOSURF_OK ? err.message : strerror(errno));
        if (f)
            remove(tmp);
    }
    free(counts);
    return ok ? 0 : 1;
}
