/*
 * test_volume_io.c - volume readers and writers: every dtype through every
 * format the library writes (raw, NRRD raw/gzip/ascii, NIfTI .nii/.nii.gz,
 * npy), strided and flipped views, and files built byte by byte here (not by
 * the library's writer) to pin down axis order, byte order and geometry:
 * big-endian NIfTI-1, NIfTI-2, gzip NIfTI, detached NRRD with gzip and line
 * skip, NRRD space directions/origin, ascii NRRD, npy in Fortran order,
 * big-endian npy, npy 2.0/3.0, raw with offset and big endian. Also format
 * sniffing, custom and failing allocators, and failed writes.
 */
#include "sample.h"
#include "test_alloc.h"
#include "test_bytes.h"
#include "test_util.h"

#include <dirent.h>
#include <stdint.h>

/* ---- test volumes --------------------------------------------------------- */

/* A distinct value per sample that fills most of each type's range. */
static double test_value(isosurf_dtype t, size_t i, size_t j, size_t k)
{
    double base = (double)(i + 7 * j + 31 * k);
    switch (t) {
    case ISOSURF_U8:
        return fmod(base * 3 + 1, 256);
    case ISOSURF_I8:
        return base - 60;
    case ISOSURF_U16:
        return base * 600 + 3;
    case ISOSURF_I16:
        return base * 300 - 15000;
    case ISOSURF_U32:
        return base * 40000000.0 + 7;
    case ISOSURF_I32:
        return base * 20000000.0 - 1000000000.0;
    case ISOSURF_F32:
        return base * 0.25 - 3.5;
    case ISOSURF_F64:
        return base * 1e-3 - 0.1 + 1e-13 * base;
    }
    return 0;
}

static void *make_samples(isosurf_dtype t, size_t nx, size_t ny, size_t nz)
{
    size_t s = isosurf_dtype_size(t);
    unsigned char *p = malloc(nx * ny * nz * s);
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++)
                isosurf_store_sample(t, p + ((k * ny + j) * nx + i) * s, test_value(t, i, j, k));
    return p;
}

/* The raw (unscaled) sample value of a view. */
static double raw_sample(const isosurf_volume *v, size_t i, size_t j, size_t k)
{
    isosurf_volume u = *v;
    u.value_scale = 1;
    u.value_offset = 0;
    return isosurf_volume_sample(&u, i, j, k);
}

static int same_samples(const isosurf_volume *a, const isosurf_volume *b)
{
    if (a->dtype != b->dtype)
        return 0;
    for (int d = 0; d < 3; d++)
        if (a->dims[d] != b->dims[d])
            return 0;
    for (size_t k = 0; k < a->dims[2]; k++)
        for (size_t j = 0; j < a->dims[1]; j++)
            for (size_t i = 0; i < a->dims[0]; i++) {
                double x = raw_sample(a, i, j, k), y = raw_sample(b, i, j, k);
                if (!(x == y || (isnan(x) && isnan(y))))
                    return 0;
            }
    return 1;
}

/* ---- round trips through the library's writers ---------------------------- */

typedef struct rt_format {
    const char *ext;
    isosurf_volume_format format;
    unsigned flags;
    int geometry; /* stores spacing and origin */
    int scaling;  /* stores value_scale/value_offset */
    int is_raw;
} rt_format;

static const rt_format rt_formats[] = {
    {".nrrd", ISOSURF_VOLUME_FORMAT_AUTO, 0, 1, 0, 0},
    {"_gz.nrrd", ISOSURF_VOLUME_FORMAT_AUTO, ISOSURF_WRITE_GZIP, 1, 0, 0},
    {"_ascii.nrrd", ISOSURF_VOLUME_FORMAT_AUTO, ISOSURF_WRITE_ASCII, 1, 0, 0},
    {".nii", ISOSURF_VOLUME_FORMAT_AUTO, 0, 1, 1, 0},
    {".nii.gz", ISOSURF_VOLUME_FORMAT_AUTO, 0, 1, 1, 0},
    {"_flag.nii", ISOSURF_VOLUME_FORMAT_NIFTI, ISOSURF_WRITE_GZIP, 1, 1, 0},
    {".npy", ISOSURF_VOLUME_FORMAT_AUTO, 0, 0, 0, 0},
    {".raw", ISOSURF_VOLUME_FORMAT_AUTO, 0, 0, 0, 1},
};

/* Reading with ISOSURF_READ_MAP gives the same samples; raw, NIfTI and .npy
 * files (samples at an offset aligned for every type) are mapped, compressed
 * and ascii ones read; a write into a mapped volume never reaches the file. */
static void check_mapped_read(const char *path, const isosurf_read_options *plain,
                              const isosurf_volume *expected, const rt_format *f)
{
    isosurf_read_options o = *plain;
    o.flags = ISOSURF_READ_MAP;
    isosurf_volume_data d;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(path, &o, &d, &err);
    CHECK_MSG(st == ISOSURF_OK, "%s (mapped): %s", path, err.message);
    if (st != ISOSURF_OK)
        return;
    size_t size = isosurf_dtype_size(expected->dtype);
    CHECK_MSG(same_samples(expected, &d.view), "%s (mapped): samples differ", path);
    CHECK(d.view.data == d.data);
    CHECK(d.data_size == expected->dims[0] * expected->dims[1] * expected->dims[2] * size);
    int compressed_or_text = (f->flags & (ISOSURF_WRITE_GZIP | ISOSURF_WRITE_ASCII)) ||
                             strstr(f->ext, ".gz") != NULL;
    if (compressed_or_text)
        CHECK_MSG(d.mapping == NULL, "%s: compressed or ascii data cannot be mapped", path);
    else if (strcmp(f->ext, ".nrrd") != 0) /* NRRD's header length is arbitrary */
        CHECK_MSG(d.mapping != NULL, "%s: raw samples were not mapped", path);
    if (d.mapping) {
        CHECK((uintptr_t)d.data % size == 0);
        CHECK((char *)d.data >= (char *)d.mapping &&
              (char *)d.data + d.data_size <= (char *)d.mapping + d.mapping_size);
        memset(d.data, 0x5a, size); /* copy-on-write: the file keeps its bytes */
        isosurf_volume_data again;
        CHECK_OK(isosurf_read_volume(path, plain, &again, &err), &err);
        CHECK_MSG(same_samples(expected, &again.view), "%s: a write into the mapping reached "
                  "the file", path);
        isosurf_volume_data_free(&again);
    }
    isosurf_volume_data_free(&d);
    CHECK(d.mapping == NULL && d.data == NULL);
}

static void round_trip_one(isosurf_dtype t, const rt_format *f)
{
    const size_t nx = 5, ny = 4, nz = 3;
    void *samples = make_samples(t, nx, ny, nz);
    isosurf_volume v;
    isosurf_volume_init(&v, samples, t, nx, ny, nz);
    v.spacing[0] = 0.5, v.spacing[1] = 1.25, v.spacing[2] = 2;
    v.origin[0] = -10.5, v.origin[1] = 3.25, v.origin[2] = 7;
    if (f->scaling)
        v.value_scale = 2.5, v.value_offset = -1;
    char name[64];
    snprintf(name, sizeof name, "rt_%s%s", isosurf_dtype_name(t), f->ext);
    const char *path = test_path(name);
    isosurf_error err;
    isosurf_error *e = &err;
    CHECK_OK(isosurf_write_volume(path, &v, f->format, f->flags, e), e);
    isosurf_read_options o = {0};
    if (f->is_raw) {
        o.raw_dims[0] = nx, o.raw_dims[1] = ny, o.raw_dims[2] = nz;
        o.raw_dtype = t;
    }
    isosurf_volume_data d;
    isosurf_status st = isosurf_read_volume(path, &o, &d, e);
    CHECK_MSG(st == ISOSURF_OK, "%s: %s", name, err.message);
    if (st != ISOSURF_OK) {
        free(samples);
        return;
    }
    CHECK_MSG(same_samples(&v, &d.view), "%s: samples differ", name);
    CHECK(d.data_size == nx * ny * nz * isosurf_dtype_size(t));
    CHECK(d.view.data == d.data);
    for (int a = 0; a < 3; a++) {
        CHECK_NEAR(d.view.spacing[a], f->geometry ? v.spacing[a] : 1.0, 0);
        CHECK_NEAR(d.view.origin[a], f->geometry ? v.origin[a] : 0.0, 0);
    }
    CHECK_NEAR(d.view.value_scale, f->scaling ? 2.5 : 1.0, 0);
    CHECK_NEAR(d.view.value_offset, f->scaling ? -1.0 : 0.0, 0);
    if (f->scaling)
        CHECK_NEAR(isosurf_volume_sample(&d.view, 1, 2, 1), 2.5 * test_value(t, 1, 2, 1) - 1.0,
                   1e-9 * fabs(test_value(t, 1, 2, 1)) + 1e-9);
    isosurf_volume_data_free(&d);
    check_mapped_read(path, &o, &v, f);
    free(samples);
}

static void test_round_trips(void)
{
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++)
        for (size_t f = 0; f < sizeof rt_formats / sizeof rt_formats[0]; f++)
            round_trip_one((isosurf_dtype)t, &rt_formats[f]);
}

/* A flipped, skipping view of a bigger block: negative x and z strides. */
static void test_strided_views(void)
{
    enum { BX = 10, BY = 6, BZ = 8 };
    int16_t big[BZ][BY][BX];
    for (int z = 0; z < BZ; z++)
        for (int y = 0; y < BY; y++)
            for (int x = 0; x < BX; x++)
                big[z][y][x] = (int16_t)(x + 100 * y + 1000 * z - 3000);
    isosurf_volume v;
    isosurf_volume_init(&v, &big[6][0][8], ISOSURF_I16, 8, 3, 5);
    v.strides[0] = -(ptrdiff_t)sizeof(int16_t);
    v.strides[1] = 2 * BX * (ptrdiff_t)sizeof(int16_t);
    v.strides[2] = -(ptrdiff_t)(BX * BY * sizeof(int16_t));
    const char *names[] = {"strided.nrrd", "strided.npy", "strided.nii.gz", "strided_gz.nrrd"};
    isosurf_error err;
    isosurf_error *e = &err;
    for (int n = 0; n < 4; n++) {
        const char *path = test_path(names[n]);
        CHECK_OK(isosurf_write_volume(path, &v, 0, n == 3 ? ISOSURF_WRITE_GZIP : 0, e), e);
        isosurf_volume_data d;
        CHECK_OK(isosurf_read_volume(path, NULL, &d, e), e);
        CHECK_MSG(d.data && same_samples(&v, &d.view), "%s", names[n]);
        /* Spot check one sample against the block itself. */
        if (d.data)
            CHECK_NEAR(raw_sample(&d.view, 2, 1, 3), big[6 - 3][2][8 - 2], 0);
        isosurf_volume_data_free(&d);
    }
    /* All-zero strides mean contiguous. */
    float f[24];
    for (int i = 0; i < 24; i++)
        f[i] = (float)i * 0.5f;
    isosurf_volume c;
    isosurf_volume_init(&c, f, ISOSURF_F32, 4, 3, 2);
    memset(c.strides, 0, sizeof c.strides);
    CHECK_OK(isosurf_write_volume(test_path("zero_strides.raw"), &c, 0, 0, e), e);
    CHECK(test_file_size(test_path("zero_strides.raw")) == sizeof f);
}

/* ---- hand-built NIfTI ----------------------------------------------------- */

/* Big-endian NIfTI-1, dim[0] 4 with one time point, sform origin, scaling. */
static bytes build_nifti1_be(void)
{
    const int dim[8] = {4, 3, 2, 2, 1, 1, 1, 1};
    const float pixdim[8] = {1, 0.5f, -2, 3, 1, 0, 0, 0};
    bytes b = b_nifti1_header(1, 4, 16, dim, pixdim, 352);
    b_set_f32(&b, 112, 2.0f, 1);  /* scl_slope */
    b_set_f32(&b, 116, 1.0f, 1);  /* scl_inter */
    b_set_uint(&b, 252, 1, 2, 1); /* qform_code (offsets ignored: sform wins) */
    b_set_f32(&b, 268, 99, 1);
    b_set_uint(&b, 254, 2, 2, 1); /* sform_code */
    b_set_f32(&b, 280 + 12, 1.5f, 1);
    b_set_f32(&b, 296 + 12, -2.5f, 1);
    b_set_f32(&b, 312 + 12, 4.0f, 1);
    b_set_f32(&b, 280, 0.5f, 1); /* the sform's 3x3 part: the spacing, axis-aligned */
    b_set_f32(&b, 296 + 4, 2.0f, 1);
    b_set_f32(&b, 312 + 8, 3.0f, 1);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < 3; i++)
                b_uint(&b, (uint64_t)(int64_t)(i + 10 * j + 100 * k - 50), 2, 1);
    return b;
}

static void check_nifti1_be(const char *path)
{
    isosurf_error err;
    isosurf_error *e = &err;
    isosurf_volume_data d;
    CHECK_OK(isosurf_read_volume(path, NULL, &d, e), e);
    if (!d.data)
        return;
    CHECK(d.view.dtype == ISOSURF_I16);
    CHECK(d.view.dims[0] == 3 && d.view.dims[1] == 2 && d.view.dims[2] == 2);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < 3; i++) {
                CHECK_NEAR(raw_sample(&d.view, (size_t)i, (size_t)j, (size_t)k),
                           i + 10 * j + 100 * k - 50, 0);
                CHECK_NEAR(isosurf_volume_sample(&d.view, (size_t)i, (size_t)j, (size_t)k),
                           2.0 * (i + 10 * j + 100 * k - 50) + 1.0, 0);
            }
    CHECK_NEAR(d.view.spacing[0], 0.5, 0);
    CHECK_NEAR(d.view.spacing[1], 2, 0);
    CHECK_NEAR(d.view.spacing[2], 3, 0);
    CHECK_NEAR(d.view.origin[0], 1.5, 0);
    CHECK_NEAR(d.view.origin[1], -2.5, 0);
    CHECK_NEAR(d.view.origin[2], 4, 0);
    CHECK(d.space == ISOSURF_SPACE_RAS && d.direction[0][0] == 1 && d.direction[1][1] == 1 &&
          d.direction[2][2] == 1 && d.direction[0][1] == 0);
    CHECK_NEAR(d.view.value_scale, 2, 0);
    CHECK_NEAR(d.view.value_offset, 1, 0);
    isosurf_volume_data_free(&d);
}

/* NIfTI-2 in byte order `be`: f64 2x3x2, qform origin, slope 0 (= none). */
static bytes build_nifti2(int be)
{
    const int64_t dim[8] = {3, 2, 3, 2, 1, 1, 1, 1};
    const double pixdim[8] = {1, 0.25, 0.75, 1.5, 0, 0, 0, 0};
    bytes b = b_nifti2_header(be, 64, 64, dim, pixdim);
    b_set_f64(&b, 176, 0.0, be); /* scl_slope 0: no scaling */
    b_set_f64(&b, 184, 5.0, be);
    b_set_uint(&b, 344, 1, 4, be); /* qform_code */
    b_set_f64(&b, 376, 10.125, be);
    b_set_f64(&b, 384, -20.5, be);
    b_set_f64(&b, 392, 30.0, be);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 2; i++)
                b_f64(&b, i * 0.5 + j * 10 + k * 100 + 0.125, be);
    return b;
}

static void check_nifti2(const char *path)
{
    isosurf_error err;
    isosurf_error *e = &err;
    isosurf_volume_data d;
    CHECK_OK(isosurf_read_volume(path, NULL, &d, e), e);
    if (!d.data)
        return;
    CHECK(d.view.dtype == ISOSURF_F64);
    CHECK(d.view.dims[0] == 2 && d.view.dims[1] == 3 && d.view.dims[2] == 2);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 2; i++)
                CHECK_NEAR(isosurf_volume_sample(&d.view, (size_t)i, (size_t)j, (size_t)k),
                           i * 0.5 + j * 10 + k * 100 + 0.125, 0);
    CHECK_NEAR(d.view.spacing[0], 0.25, 0);
    CHECK_NEAR(d.view.spacing[2], 1.5, 0);
    CHECK_NEAR(d.view.origin[0], 10.125, 0);
    CHECK_NEAR(d.view.origin[1], -20.5, 0);
    CHECK_NEAR(d.view.origin[2], 30, 0);
    CHECK_NEAR(d.view.value_scale, 1, 0);
    CHECK_NEAR(d.view.value_offset, 0, 0);
    isosurf_volume_data_free(&d);
}

static void test_hand_nifti(void)
{
    bytes b = build_nifti1_be();
    test_write_file(test_path("hand_be.nii"), b.p, b.n);
    check_nifti1_be(test_path("hand_be.nii"));
    bytes z = gzip_of(b.p, b.n);
    test_write_file(test_path("hand_be.nii.gz"), z.p, z.n);
    check_nifti1_be(test_path("hand_be.nii.gz"));
    /* No telling extension: sniffed by the gzip magic and the header inside. */
    test_write_file(test_path("hand_be_gz.dat"), z.p, z.n);
    check_nifti1_be(test_path("hand_be_gz.dat"));
    test_write_file(test_path("hand_be_plain.img"), b.p, b.n);
    check_nifti1_be(test_path("hand_be_plain.img"));
    /* Two concatenated gzip members holding one stream. */
    bytes m1 = gzip_of(b.p, 200), m2 = gzip_of(b.p + 200, b.n - 200), cat = {0};
    b_put(&cat, m1.p, m1.n);
    b_put(&cat, m2.p, m2.n);
    test_write_file(test_path("hand_members.nii.gz"), cat.p, cat.n);
    check_nifti1_be(test_path("hand_members.nii.gz"));
    b_free(&m1), b_free(&m2), b_free(&cat), b_free(&z), b_free(&b);

    for (int be = 0; be < 2; be++) {
        bytes n2 = build_nifti2(be);
        const char *path = test_path(be ? "hand_n2_be.nii" : "hand_n2.nii");
        test_write_file(path, n2.p, n2.n);
        check_nifti2(path);
        b_free(&n2);
    }

    /* A 2-D image: dim[0] = 2 gives nz = 1. */
    const int dim[8] = {2, 4, 3, 7, 7, 7, 7, 7};
    const float pixdim[8] = {1, 1, 1, 0, 0, 0, 0, 0};
    bytes i2 = b_nifti1_header(0, 2, 8, dim, pixdim, 352);
    for (int n = 0; n < 12; n++)
        b_uint(&i2, (uint64_t)n, 1, 0);
    test_write_file(test_path("hand_2d.nii"), i2.p, i2.n);
    isosurf_volume_data d;
    isosurf_error err;
    isosurf_error *e = &err;
    CHECK_OK(isosurf_read_volume(test_path("hand_2d.nii"), NULL, &d, e), e);
    CHECK(d.view.dims[0] == 4 && d.view.dims[1] == 3 && d.view.dims[2] == 1);
    if (d.data)
        CHECK_NEAR(raw_sample(&d.view, 3, 2, 0), 11, 0);
    isosurf_volume_data_free(&d);
    b_free(&i2);
}

/* ---- hand-built NRRD ------------------------------------------------------ */

static void test_hand_nrrd(void)
{
    isosurf_error err;
    isosurf_error *e = &err;
    isosurf_volume_data d;

    /* Attached, non-axis-aligned space directions: spacing = vector norms. */
    bytes b = {0};
    b_str(&b, "NRRD0005\n# a comment\ntype: short\ndimension: 3\nspace: left-posterior-superior\n"
              "sizes: 4 3 2\nspace directions: (0.5,0,0) (0, 0, -2) (0,3,4)\n"
              "space origin: (1,-2,3.5)\nkinds: domain domain domain\nendian: little\n"
              "encoding: raw\nmy key:=my: value\n\n");
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 4; i++)
                b_uint(&b, (uint64_t)(int64_t)(i + 10 * j + 100 * k - 7), 2, 0);
    test_write_file(test_path("hand_dirs.nrrd"), b.p, b.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_dirs.nrrd"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dtype == ISOSURF_I16);
        CHECK(d.view.dims[0] == 4 && d.view.dims[1] == 3 && d.view.dims[2] == 2);
        CHECK_NEAR(raw_sample(&d.view, 3, 1, 1), 3 + 10 + 100 - 7, 0);
        CHECK_NEAR(raw_sample(&d.view, 0, 2, 0), 20 - 7, 0);
        CHECK_NEAR(d.view.spacing[0], 0.5, 0);
        CHECK_NEAR(d.view.spacing[1], 2, 0);
        CHECK_NEAR(d.view.spacing[2], 5, 0);
        CHECK_NEAR(d.view.origin[0], 1, 0);
        CHECK_NEAR(d.view.origin[1], -2, 0);
        CHECK_NEAR(d.view.origin[2], 3.5, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&b);

    /* Detached header, gzip data file with a byte skip after inflation. */
    bytes raw = {0};
    b_str(&raw, "xyz"); /* skipped */
    for (int n = 0; n < 12; n++)
        b_uint(&raw, (uint64_t)(n * 1000 + 1), 2, 1);
    bytes z = gzip_of(raw.p, raw.n);
    mkdir(test_path("nhdr_dir"), 0755);
    test_write_file(test_path("nhdr_dir/det_data.raw.gz"), z.p, z.n);
    const char *hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nencoding: gz\n"
                      "endian: big\nbyte skip: 3\ndata file: det_data.raw.gz\nspacings: 1 2 3\n"
                      "axis mins: 5 6 7\n";
    test_write_file(test_path("nhdr_dir/det.nhdr"), hdr, strlen(hdr));
    CHECK_OK(isosurf_read_volume(test_path("nhdr_dir/det.nhdr"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dtype == ISOSURF_U16);
        CHECK_NEAR(raw_sample(&d.view, 2, 1, 1), 11 * 1000 + 1, 0);
        CHECK_NEAR(raw_sample(&d.view, 1, 0, 1), 7 * 1000 + 1, 0);
        CHECK_NEAR(d.view.spacing[1], 2, 0);
        CHECK_NEAR(d.view.origin[2], 7, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&z), b_free(&raw);

    /* Detached raw with "datafile", line skip and byte skip, CRLF header. */
    bytes r2 = {0};
    b_str(&r2, "line one\nline two\nAB");
    for (int n = 0; n < 8; n++)
        b_f32(&r2, (float)n - 2.5f, 0);
    test_write_file(test_path("nhdr_dir/det2.dat"), r2.p, r2.n);
    hdr = "NRRD0003\r\ntype: float\r\ndimension: 3\r\nsizes: 2 2 2\r\nencoding: raw\r\n"
          "endian: little\r\nline skip: 2\r\nbyte skip: 2\r\ndatafile: det2.dat\r\n";
    test_write_file(test_path("nhdr_dir/det2.nhdr"), hdr, strlen(hdr));
    CHECK_OK(isosurf_read_volume(test_path("nhdr_dir/det2.nhdr"), NULL, &d, e), e);
    if (d.data)
        CHECK_NEAR(raw_sample(&d.view, 1, 1, 1), 7 - 2.5, 0);
    isosurf_volume_data_free(&d);
    b_free(&r2);

    /* ASCII, dimension 2: nz = 1; "nan" spacing means 1. */
    const char *txt = "NRRD0004\ntype: float\ndimension: 2\nsizes: 3 2\nencoding: text\n"
                      "spacings: 0.5 nan\n\n1 2.5 -3\n4,5 6e1\n";
    test_write_file(test_path("hand_ascii.nrrd"), txt, strlen(txt));
    CHECK_OK(isosurf_read_volume(test_path("hand_ascii.nrrd"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dims[0] == 3 && d.view.dims[1] == 2 && d.view.dims[2] == 1);
        CHECK_NEAR(raw_sample(&d.view, 2, 0, 0), -3, 0);
        CHECK_NEAR(raw_sample(&d.view, 2, 1, 0), 60, 0);
        CHECK_NEAR(d.view.spacing[0], 0.5, 0);
        CHECK_NEAR(d.view.spacing[1], 1, 0);
    }
    isosurf_volume_data_free(&d);

    /* Dimension 4 with a leading size-1 axis; byte skip -1 (data at the end). */
    bytes b4 = {0};
    b_str(&b4, "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 1 2 2 2\n"
               "space dimension: 3\nspace directions: none (2,0,0) (0,2,0) (0,0,2)\n"
               "encoding: raw\nbyte skip: -1\n\njunkjunk");
    for (int n = 0; n < 8; n++)
        b_uint(&b4, (uint64_t)(n * 30), 1, 0);
    test_write_file(test_path("hand_4d.nrrd"), b4.p, b4.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_4d.nrrd"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dims[0] == 2 && d.view.dims[1] == 2 && d.view.dims[2] == 2);
        CHECK_NEAR(raw_sample(&d.view, 1, 0, 1), 5 * 30, 0);
        CHECK_NEAR(d.view.spacing[2], 2, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&b4);

    /* Sniffed by magic under an unknown extension. */
    test_write_file(test_path("hand_ascii.dat"), txt, strlen(txt));
    CHECK_OK(isosurf_read_volume(test_path("hand_ascii.dat"), NULL, &d, e), e);
    CHECK(d.view.dims[0] == 3);
    isosurf_volume_data_free(&d);
}

/* ---- hand-built npy ------------------------------------------------------- */

/* An npy file: version major.0, header dict text, then data. */
static bytes npy_file(int major, const char *dict, const bytes *data)
{
    bytes b = {0};
    b_put(&b, "\x93NUMPY", 6);
    b_uint(&b, (uint64_t)major, 1, 0);
    b_uint(&b, 0, 1, 0);
    size_t pre = major == 1 ? 10 : 12, len = strlen(dict) + 1;
    while ((pre + len) % 64)
        len++;
    b_uint(&b, len, major == 1 ? 2 : 4, 0);
    b_str(&b, dict);
    for (size_t n = strlen(dict) + 1; n < len; n++)
        b_put(&b, " ", 1);
    b_put(&b, "\n", 1);
    b_put(&b, data->p, data->n);
    return b;
}

static void test_hand_npy(void)
{
    isosurf_error err;
    isosurf_error *e = &err;
    isosurf_volume_data d;

    /* Fortran order, shape (3, 2, 2): the first axis is x. */
    bytes data = {0};
    for (int m = 0; m < 12; m++)
        b_uint(&data, (uint64_t)(int64_t)(m * 11 - 5), 4, 0);
    bytes f = npy_file(1, "{'descr': '<i4', 'fortran_order': True, 'shape': (3, 2, 2), }", &data);
    test_write_file(test_path("hand_fortran.npy"), f.p, f.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_fortran.npy"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dims[0] == 3 && d.view.dims[1] == 2 && d.view.dims[2] == 2);
        for (int c = 0; c < 2; c++)
            for (int b = 0; b < 2; b++)
                for (int a = 0; a < 3; a++)
                    CHECK_NEAR(raw_sample(&d.view, (size_t)a, (size_t)b, (size_t)c),
                               (a + 3 * b + 6 * c) * 11 - 5, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&f), b_free(&data);

    /* Big-endian '>i2', C order, shape (2, 3, 4): [a][b][c] is (x=c, y=b, z=a). */
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 4; c++)
                b_uint(&data, (uint64_t)(int64_t)(a * 100 + b * 10 + c - 7), 2, 1);
    f = npy_file(1, "{'descr': '>i2', 'fortran_order': False, 'shape': (2, 3, 4), }", &data);
    test_write_file(test_path("hand_be.npy"), f.p, f.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_be.npy"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dtype == ISOSURF_I16);
        CHECK(d.view.dims[0] == 4 && d.view.dims[1] == 3 && d.view.dims[2] == 2);
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 3; b++)
                for (int c = 0; c < 4; c++)
                    CHECK_NEAR(raw_sample(&d.view, (size_t)c, (size_t)b, (size_t)a),
                               a * 100 + b * 10 + c - 7, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&f), b_free(&data);

    /* Version 2.0, 1-D '<f8' (with double quotes and Python 2 longs). */
    for (int m = 0; m < 5; m++)
        b_f64(&data, m * 1.5 - 1, 0);
    f = npy_file(2, "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (5L,)}", &data);
    test_write_file(test_path("hand_v2.npy"), f.p, f.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_v2.npy"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dims[0] == 5 && d.view.dims[1] == 1 && d.view.dims[2] == 1);
        CHECK_NEAR(raw_sample(&d.view, 4, 0, 0), 5, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&f), b_free(&data);

    /* Version 3.0, 2-D C order (2, 3) of '|b1': ny = 2, nx = 3. */
    for (int m = 0; m < 6; m++)
        b_uint(&data, (uint64_t)(m % 2), 1, 0);
    f = npy_file(3, "{'descr': '|b1', 'fortran_order': False, 'shape': (2, 3), }", &data);
    test_write_file(test_path("hand_v3.npy"), f.p, f.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_v3.npy"), NULL, &d, e), e);
    if (d.data) {
        CHECK(d.view.dtype == ISOSURF_U8);
        CHECK(d.view.dims[0] == 3 && d.view.dims[1] == 2 && d.view.dims[2] == 1);
        CHECK_NEAR(raw_sample(&d.view, 0, 1, 0), 1, 0); /* m = 3 */
    }
    isosurf_volume_data_free(&d);
    /* Sniffed under an unknown extension. */
    test_write_file(test_path("hand_v3.bin"), f.p, f.n);
    CHECK_OK(isosurf_read_volume(test_path("hand_v3.bin"), NULL, &d, e), e);
    isosurf_volume_data_free(&d);
    b_free(&f), b_free(&data);

    /* The library writes numpy's layout: 64-byte aligned, exact dict text. */
    uint16_t s[6] = {1, 2, 3, 4, 5, 6};
    isosurf_volume v;
    isosurf_volume_init(&v, s, ISOSURF_U16, 3, 2, 1);
    CHECK_OK(isosurf_write_volume(test_path("golden.npy"), &v, 0, 0, e), e);
    FILE *fp = fopen(test_path("golden.npy"), "rb");
    char head[256] = {0};
    size_t got = fp ? fread(head, 1, sizeof head, fp) : 0;
    if (fp)
        fclose(fp);
    CHECK(got == 128 + 12);
    CHECK(memcmp(head, "\x93NUMPY\x01\x00\x76\x00", 10) == 0);
    const char *dict = "{'descr': '<u2', 'fortran_order': False, 'shape': (1, 2, 3), }";
    CHECK(memcmp(head + 10, dict, strlen(dict)) == 0);
    CHECK(head[72] == ' ' && head[127] == '\n');
}

/* ---- raw ------------------------------------------------------------------ */

static void test_raw(void)
{
    isosurf_error err;
    isosurf_error *e = &err;
    isosurf_volume_data d;
    bytes b = {0};
    b_fill(&b, 0, 17);
    for (int n = 0; n < 12; n++)
        b_uint(&b, (uint64_t)(n * 5000 + 3), 2, 1);
    b_str(&b, "trailing bytes are fine");
    test_write_file(test_path("hand_be_u16.bin"), b.p, b.n);
    isosurf_read_options o = {0};
    o.raw_dims[0] = 3, o.raw_dims[1] = 2, o.raw_dims[2] = 2;
    o.raw_dtype = ISOSURF_U16;
    o.raw_big_endian = 1;
    o.raw_offset = 17;
    CHECK_OK(isosurf_read_volume(test_path("hand_be_u16.bin"), &o, &d, e), e);
    if (d.data) {
        CHECK(d.view.dims[0] == 3 && d.view.dims[1] == 2 && d.view.dims[2] == 2);
        CHECK_NEAR(raw_sample(&d.view, 2, 1, 1), 11 * 5000 + 3, 0);
        CHECK_NEAR(raw_sample(&d.view, 1, 1, 0), 4 * 5000 + 3, 0);
        CHECK_NEAR(d.view.spacing[0], 1, 0);
    }
    isosurf_volume_data_free(&d);
    b_free(&b);

    /* Big-endian f32 with an explicit format (the extension says nothing). */
    for (int n = 0; n < 8; n++)
        b_f32(&b, (float)n * -0.75f, 1);
    test_write_file(test_path("hand_be_f32.dat"), b.p, b.n);
    isosurf_read_options o2 = {ISOSURF_VOLUME_FORMAT_RAW, {2, 2, 2}, ISOSURF_F32, 1, 0, NULL, 0, 0, NULL, 0};
    CHECK_OK(isosurf_read_volume(test_path("hand_be_f32.dat"), &o2, &d, e), e);
    if (d.data)
        CHECK_NEAR(raw_sample(&d.view, 1, 1, 1), 7 * -0.75, 0);
    isosurf_volume_data_free(&d);
    b_free(&b);

    /* A .raw without dims is a usage error naming --dims. */
    isosurf_status st = isosurf_read_volume(test_path("rt_u8.raw"), NULL, &d, e);
    CHECK(st == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "--dims") != NULL);
    CHECK(d.data == NULL);
}

/* A mapping of 2 MiB or more is placed so that its address and its file
 * offset agree modulo 2 MiB (volume_map.c: whole huge folios can then be
 * mapped), here at an offset that is not a page multiple; the samples are
 * the file's either way. */
static void test_large_mapping(void)
{
    const size_t nx = 160, ny = 128, nz = 32, offset = 3 * 4096 + 8;
    const uintptr_t huge = (uintptr_t)2 << 20;
    float *samples = make_samples(ISOSURF_F32, nx, ny, nz);
    bytes b = {0};
    b_fill(&b, 0, offset);
    for (size_t n = 0; n < nx * ny * nz; n++)
        b_f32(&b, samples[n], 0);
    test_write_file(test_path("large_map.raw"), b.p, b.n);
    b_free(&b);
    isosurf_volume v;
    isosurf_volume_init(&v, samples, ISOSURF_F32, nx, ny, nz);
    isosurf_read_options o = {0};
    o.raw_dims[0] = nx, o.raw_dims[1] = ny, o.raw_dims[2] = nz;
    o.raw_dtype = ISOSURF_F32;
    o.raw_offset = offset;
    o.flags = ISOSURF_READ_MAP;
    isosurf_volume_data d;
    isosurf_error err;
    CHECK_OK(isosurf_read_volume(test_path("large_map.raw"), &o, &d, &err), &err);
    CHECK_MSG(d.mapping != NULL, "a %zu-byte raw volume was not mapped", d.data_size);
    if (d.mapping) {
        CHECK_MSG((uintptr_t)d.data % huge == offset % huge,
                  "samples at %p for file offset %zu: not congruent modulo 2 MiB", d.data,
                  offset);
        CHECK(same_samples(&v, &d.view));
        CHECK(d.mapping_size >= d.data_size);
    }
    isosurf_volume_data_free(&d);
    CHECK(d.mapping == NULL && d.data == NULL);
    free(samples);
}

/* ---- allocators ----------------------------------------------------------- */

static void test_allocators(void)
{
    const char *paths[] = {test_path("rt_f32_gz.nrrd"),    test_path("rt_i16.nii.gz"),
                           test_path("rt_u16.npy"),        test_path("hand_ascii.nrrd"),
                           test_path("nhdr_dir/det.nhdr"), test_path("hand_be_gz.dat")};
    for (size_t p = 0; p < sizeof paths / sizeof paths[0]; p++) {
        test_alloc c = {.budget = -1};
        isosurf_allocator a = test_alloc_allocator(&c);
        isosurf_read_options o = {0};
        o.allocator = &a;
        isosurf_volume_data d;
        isosurf_error err;
        isosurf_error *e = &err;
        CHECK_OK(isosurf_read_volume(paths[p], &o, &d, e), e);
        CHECK(d.allocator.user == &c);
        isosurf_volume_data_free(&d);
        CHECK_MSG(c.allocs > 0 && c.allocs == c.frees, "%s: %ld allocs, %ld frees", paths[p],
                  c.allocs, c.frees);
        /* Fail each allocation in turn: NO_MEMORY, nothing leaked. */
        long needed = c.allocs;
        for (long fail = 0; fail < needed; fail++) {
            test_alloc f = {.budget = fail};
            isosurf_allocator fa = test_alloc_allocator(&f);
            o.allocator = &fa;
            isosurf_status st = isosurf_read_volume(paths[p], &o, &d, e);
            CHECK_MSG(st == ISOSURF_ERR_NO_MEMORY, "%s: failing alloc %ld gave %s: %s", paths[p],
                      fail, isosurf_status_name(st), err.message);
            CHECK(d.data == NULL);
            isosurf_volume_data_free(&d);
            CHECK(f.allocs == f.frees);
        }
    }
}

/* ---- failed writes -------------------------------------------------------- */

static int leftover_temp_files(void)
{
    DIR *dir = opendir(test_tmp_dir());
    int n = 0;
    struct dirent *ent;
    while (dir && (ent = readdir(dir)) != NULL)
        n += strstr(ent->d_name, ".tmp") != NULL;
    if (dir)
        closedir(dir);
    return n;
}

static void test_write_failures(void)
{
    isosurf_error err;
    isosurf_error *e = &err;
    uint8_t s[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    isosurf_volume v;
    isosurf_volume_init(&v, s, ISOSURF_U8, 2, 2, 2);

    const char *missing = test_path("no_such_dir/out.nrrd");
    CHECK(isosurf_write_volume(missing, &v, 0, 0, e) == ISOSURF_ERR_IO);
    CHECK(strstr(err.message, "no_such_dir/out.nrrd") != NULL);
    CHECK(test_file_size(missing) == (size_t)-1);

    /* A failed write leaves an existing file untouched. */
    const char *keep = test_path("keep.npy");
    test_write_file(keep, "precious", 8);
    isosurf_volume scaled = v;
    scaled.value_scale = 2;
    CHECK(isosurf_write_volume(keep, &scaled, 0, 0, e) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err.message, "value_scale") != NULL);
    scaled.value_scale = 1, scaled.value_offset = 3;
    CHECK(isosurf_write_volume(test_path("keep.nrrd"), &scaled, 0, 0, e) ==
          ISOSURF_ERR_UNSUPPORTED);
    FILE *fp = fopen(keep, "rb");
    char buf[16] = {0};
    size_t got = fp ? fread(buf, 1, sizeof buf, fp) : 0;
    if (fp)
        fclose(fp);
    CHECK(got == 8 && memcmp(buf, "precious", 8) == 0);

    CHECK(isosurf_write_volume(test_path("x.vol"), &v, 0, 0, e) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(isosurf_write_volume(test_path("x.npy"), &v, 0, ISOSURF_WRITE_ASCII, e) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(isosurf_write_volume(test_path("x.raw"), &v, 0, ISOSURF_WRITE_GZIP, e) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(isosurf_write_volume(test_path("x.nhdr"), &v, 0, 0, e) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(strcmp(err.message + strlen(err.message) - 48,
                 "detached NRRD headers are not written; use .nrrd") == 0);
    CHECK(isosurf_write_volume(test_path("x.mhd"), &v, 0, 0, e) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err.message, "detached MetaImage headers are not written; use .mha") != NULL);
    CHECK(isosurf_write_volume(test_path("x.vti"), &v, 0, 0, e) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err.message, ": VTK XML ImageData files are read but not written") != NULL);
    /* A format outside the table is an error for the writer and the reader,
     * and leaves no file. */
    const char *unknown = test_path("unknown_format.nrrd");
    remove(unknown);
    CHECK(isosurf_write_volume(unknown, &v, (isosurf_volume_format)99, 0, e) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "unknown_format.nrrd: unknown volume format 99") != NULL);
    CHECK(test_file_size(unknown) == (size_t)-1);
    CHECK_OK(isosurf_write_volume(unknown, &v, 0, 0, e), e);
    isosurf_read_options ro = {.format = (isosurf_volume_format)99};
    isosurf_volume_data vd;
    CHECK(isosurf_read_volume(unknown, &ro, &vd, e) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "unknown_format.nrrd: unknown volume format 99") != NULL);
    isosurf_volume bad = v;
    bad.data = NULL;
    CHECK(isosurf_write_volume(test_path("x.nrrd"), &bad, 0, 0, e) == ISOSURF_ERR_INVALID_ARGUMENT);
    bad = v;
    bad.dims[1] = 0;
    CHECK(isosurf_write_volume(test_path("x.nrrd"), &bad, 0, 0, e) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(test_file_size(test_path("x.nrrd")) == (size_t)-1);
    CHECK(leftover_temp_files() == 0);
}

/* Dims above 32767 switch the writer to NIfTI-2. */
static void test_nifti2_write(void)
{
    isosurf_error err;
    isosurf_error *e = &err;
    size_t n = 40000;
    uint8_t *s = malloc(n);
    for (size_t i = 0; i < n; i++)
        s[i] = (uint8_t)(i * 7);
    isosurf_volume v;
    isosurf_volume_init(&v, s, ISOSURF_U8, n, 1, 1);
    v.spacing[0] = 0.1;
    v.origin[0] = 1e-3;
    const char *path = test_path("wide.nii");
    CHECK_OK(isosurf_write_volume(path, &v, 0, 0, e), e);
    CHECK(test_file_size(path) == 544 + n);
    isosurf_volume_data d;
    CHECK_OK(isosurf_read_volume(path, NULL, &d, e), e);
    CHECK(d.data && same_samples(&v, &d.view));
    CHECK_NEAR(d.view.spacing[0], 0.1, 0); /* NIfTI-2 keeps doubles */
    CHECK_NEAR(d.view.origin[0], 1e-3, 0);
    isosurf_volume_data_free(&d);
    free(s);

    /* NIfTI-1 keeps floats: 0.1 comes back within float precision. */
    float f[8] = {0};
    isosurf_volume w;
    isosurf_volume_init(&w, f, ISOSURF_F32, 2, 2, 2);
    w.spacing[1] = 0.1;
    CHECK_OK(isosurf_write_volume(test_path("float_spacing.nii"), &w, 0, 0, e), e);
    CHECK(test_file_size(test_path("float_spacing.nii")) == 352 + sizeof f);
    CHECK_OK(isosurf_read_volume(test_path("float_spacing.nii"), NULL, &d, e), e);
    CHECK_NEAR(d.view.spacing[1], 0.1, 1e-7);
    isosurf_volume_data_free(&d);
}

int main(void)
{
    test_round_trips();
    test_strided_views();
    test_hand_nifti();
    test_hand_nrrd();
    test_hand_npy();
    test_raw();
    test_large_mapping();
    test_allocators();
    test_write_failures();
    test_nifti2_write();
    return test_finish("test_volume_io");
}
