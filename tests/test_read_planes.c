/*
 * test_read_planes.c - the MPI-free pieces of distributed extraction
 * (issue 25) that isosurf-mpi assembles:
 *   - isosurf_read_volume_planes gives, for every plane range, the bytes of
 *     those planes of isosurf_read_volume (raw little and big endian with
 *     an offset, NRRD, NIfTI, .npy; mapped or read), with the whole grid's
 *     geometry; refuses compressed and other formats, and fails where the
 *     planes are cut off;
 *   - isosurf_field_generate_planes gives the planes of isosurf_field_generate;
 *   - a PLY assembled from isosurf_ply_part_header and the records of each
 *     part (isosurf_extract_part) is the file isosurf_write_mesh writes.
 */
#include "extract_util.h"

static void check_planes_of(const char *path, const isosurf_read_options *ro)
{
    isosurf_error err = {0};
    isosurf_volume_data whole;
    CHECK_OK(isosurf_read_volume(path, ro, &whole, &err), &err);
    size_t nz = whole.view.dims[2];
    size_t plane = whole.view.dims[0] * whole.view.dims[1] * isosurf_dtype_size(whole.view.dtype);
    for (int map = 0; map < 2; map++)
        for (size_t p0 = 0; p0 < nz; p0 += 3)
            for (size_t p1 = p0 + 1; p1 <= nz; p1 += 4) {
                isosurf_read_options o = *ro;
                o.flags = map ? ISOSURF_READ_MAP : 0;
                isosurf_volume_data part;
                size_t dims[3];
                isosurf_status st = isosurf_read_volume_planes(path, &o, p0, p1, dims, &part, &err);
                CHECK_MSG(st == ISOSURF_OK, "%s [%zu, %zu): %s", path, p0, p1, err.message);
                if (st != ISOSURF_OK)
                    continue;
                CHECK(dims[0] == whole.view.dims[0] && dims[1] == whole.view.dims[1] &&
                      dims[2] == nz);
                CHECK(part.view.dims[2] == p1 - p0 && part.view.dtype == whole.view.dtype);
                CHECK(memcmp(part.view.data, (const char *)whole.view.data + p0 * plane,
                             (p1 - p0) * plane) == 0);
                CHECK(memcmp(part.view.origin, whole.view.origin, sizeof part.view.origin) == 0);
                CHECK(memcmp(part.view.spacing, whole.view.spacing, sizeof part.view.spacing) == 0);
                CHECK(part.space == whole.space &&
                      memcmp(part.direction, whole.direction, sizeof part.direction) == 0);
                CHECK(part.view.value_scale == whole.view.value_scale);
                isosurf_volume_data_free(&part);
            }
    isosurf_volume_data_free(&whole);
}

static void check_reader(void)
{
    isosurf_error err = {0};
    isosurf_volume_data f = make_field(ISOSURF_FIELD_NOISE, 13, 4);
    f.view.spacing[2] = 2.5;
    f.view.origin[1] = -7;
    const char *names[] = {"v.nrrd", "v.nii", "v.npy", "v.raw"};
    for (int i = 0; i < 4; i++) {
        const char *path = test_path(names[i]);
        isosurf_volume v = f.view;
        if (i >= 2) { /* .npy and .raw store no geometry */
            isosurf_volume_init(&v, f.view.data, ISOSURF_F32, 13, 13, 13);
        }
        CHECK_OK(isosurf_write_volume(path, &v, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err), &err);
        isosurf_read_options ro = {0};
        if (i == 3) {
            ro.raw_dims[0] = ro.raw_dims[1] = ro.raw_dims[2] = 13;
            ro.raw_dtype = ISOSURF_F32;
        }
        check_planes_of(path, &ro);
    }
    /* big endian u16 after an offset */
    unsigned char bytes[7 + 2 * 4 * 3 * 5];
    for (size_t i = 0; i < sizeof bytes; i++)
        bytes[i] = (unsigned char)(i * 37 + 11);
    const char *raw = test_path("be.raw");
    test_write_file(raw, bytes, sizeof bytes);
    isosurf_read_options ro = {0};
    ro.raw_dims[0] = 4;
    ro.raw_dims[1] = 3;
    ro.raw_dims[2] = 5;
    ro.raw_dtype = ISOSURF_U16;
    ro.raw_big_endian = 1;
    ro.raw_offset = 7;
    check_planes_of(raw, &ro);

    /* A detached NRRD whose data file is cut short in plane 2: the planes
     * before it read, those past it fail (a parser that sees the data file
     * cannot tell). */
    test_write_file(test_path("cut.raw"), bytes + 7, 60);
    const char *nhdr = test_path("cut.nhdr");
    const char *text = "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 4 3 5\nendian: big\n"
                       "encoding: raw\ndata file: cut.raw\n\n";
    test_write_file(nhdr, text, strlen(text));
    isosurf_volume_data part;
    size_t dims[3];
    CHECK_OK(isosurf_read_volume_planes(nhdr, NULL, 0, 2, dims, &part, &err), &err);
    CHECK(part.view.dims[2] == 2 && memcmp(part.view.data, bytes + 7, 48) != 0); /* swapped */
    isosurf_volume_data_free(&part);
    CHECK(isosurf_read_volume_planes(nhdr, NULL, 2, 5, dims, &part, &err) == ISOSURF_ERR_FORMAT);
    CHECK(strstr(err.message, "planes 2..4") != NULL);
    /* compressed and unsupported formats */
    const char *gz = test_path("v.nii.gz");
    CHECK_OK(isosurf_write_volume(gz, &f.view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err), &err);
    CHECK(isosurf_read_volume_planes(gz, NULL, 0, 2, dims, &part, &err) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err.message, "raw, NRRD") != NULL);
    const char *mha = test_path("v.mha");
    CHECK_OK(isosurf_write_volume(mha, &f.view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err), &err);
    CHECK(isosurf_read_volume_planes(mha, NULL, 0, 2, dims, &part, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    /* the header only */
    CHECK_OK(isosurf_read_volume_planes(test_path("v.nii"), NULL, 4, 4, dims, &part, &err), &err);
    CHECK(dims[2] == 13 && part.view.data == NULL && part.view.spacing[2] == 2.5);
    CHECK(isosurf_read_volume_planes(test_path("v.nii"), NULL, 4, 14, dims, &part, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    isosurf_volume_data_free(&f);
}

static void check_field_planes(void)
{
    isosurf_error err = {0};
    isosurf_volume_data whole = make_field(ISOSURF_FIELD_METABALLS, 21, 3);
    size_t plane = 21 * 21 * sizeof(float);
    for (size_t k0 = 0; k0 < 21; k0 += 5) {
        isosurf_volume_data p;
        CHECK_OK(
            isosurf_field_generate_planes(ISOSURF_FIELD_METABALLS, 21, 3, k0, 21, &p, NULL, &err),
            &err);
        CHECK(p.view.dims[2] == 21 - k0);
        CHECK(memcmp(p.view.data, (const char *)whole.view.data + k0 * plane, (21 - k0) * plane) ==
              0);
        CHECK(memcmp(p.view.origin, whole.view.origin, sizeof p.view.origin) == 0);
        isosurf_volume_data_free(&p);
    }
    isosurf_volume_data p;
    CHECK(isosurf_field_generate_planes(ISOSURF_FIELD_SPHERE, 21, 0, 3, 3, &p, NULL, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    isosurf_volume_data_free(&whole);
}

/* The PLY of three parts, assembled at their offsets, is isosurf_write_mesh's. */
static void check_ply_parts(int normals)
{
    isosurf_error err = {0};
    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 26, 0);
    isosurf_extract_options o = {0};
    o.flags = normals ? 0 : ISOSURF_EXTRACT_NO_NORMALS;
    isosurf_mesh whole;
    CHECK_OK(isosurf_extract(&g.view, 0.0, &o, &whole, &err), &err);
    whole.space = normals ? ISOSURF_SPACE_LPS : 0;
    const char *ref = test_path(normals ? "whole_n.ply" : "whole.ply");
    CHECK_OK(isosurf_write_mesh(ref, &whole, ISOSURF_MESH_FORMAT_PLY, ISOSURF_WRITE_NO_SYNC, &err),
             &err);
    size_t bounds[4] = {0, 7, 7, 25}, vrec = normals ? 24 : 12;
    char header[512];
    size_t hlen = isosurf_ply_part_header(header, sizeof header, whole.vertex_count,
                                          whole.triangle_count, normals, whole.space);
    size_t size = hlen + vrec * whole.vertex_count + 13 * whole.triangle_count;
    unsigned char *file = calloc(1, size);
    memcpy(file, header, hlen);
    size_t voff = 0, toff = 0;
    for (int p = 0; p < 3; p++) {
        isosurf_part part = {26, 0, bounds[p], bounds[p + 1], 0};
        isosurf_mesh m;
        CHECK_OK(isosurf_extract_part(&g.view, 0.0, &o, &part, &m, &err), &err);
        CHECK(isosurf_ply_part_vertex_bytes(&m) == vrec);
        isosurf_ply_part_vertices(&m, 0, m.vertex_count, file + hlen + vrec * voff);
        isosurf_ply_part_faces(&m, 0, m.triangle_count, (uint32_t)voff,
                               file + hlen + vrec * whole.vertex_count + 13 * toff);
        voff += m.vertex_count;
        toff += m.triangle_count;
        isosurf_mesh_free(&m);
    }
    const char *joined = test_path(normals ? "joined_n.ply" : "joined.ply");
    test_write_file(joined, file, size);
    CHECK(test_same_file(ref, joined));
    free(file);
    isosurf_mesh_free(&whole);
    isosurf_volume_data_free(&g);
}

int main(void)
{
    check_reader();
    check_field_planes();
    check_ply_parts(0);
    check_ply_parts(1);
    return test_finish("test_read_planes");
}
