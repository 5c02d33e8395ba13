/*
 * test_dicom_read.c - the DICOM series reader on series written at test time
 * by tests/dicom/make_series.py (pydicom, and dcmtk's dcmcjpeg / dcmcjpls for
 * the compressed copies): an oblique, anisotropic CT sphere in Hounsfield
 * units with its files shuffled reads back with the dims, spacing, origin,
 * direction cosines, LPS space, rescale and the very samples written
 * (numpy's copy), uncompressed and through JPEG lossless (.70, .57) and
 * JPEG-LS, implicit VR and big endian; its level-0 surface is closed and
 * manifold with the sphere's area within 2%; 12-bit signed samples with junk
 * in the top bits come back sign-extended, also from one multi-frame file;
 * a single file reads as one slice. DCMTK is loaded with the module
 * (libisosurf_dicom.so) on the first DICOM read, not before: a NIfTI read
 * leaves it out of the process's mappings. In builds without DCMTK a
 * DICOM folder is UNSUPPORTED with its message.
 */
#include "extract_util.h"
#include "test_util.h"
#ifdef ISOSURF_HAVE_DICOM
#include "dicom_adapter.h" /* isosurf__dicom_module_loaded */
#endif

#include <unistd.h>

#ifndef ISOSURF_HAVE_DICOM
int main(void)
{
    /* A folder whose first file looks like DICOM goes to the DICOM reader. */
    char dir[1200];
    snprintf(dir, sizeof dir, "%s", test_path("fake"));
    mkdir(dir, 0755);
    unsigned char head[200] = {0};
    memcpy(head + 128, "DICM", 4);
    char file[1300];
    snprintf(file, sizeof file, "%s/a.dcm", dir);
    test_write_file(file, head, sizeof head);
    isosurf_volume_data v;
    isosurf_error err;
    CHECK(isosurf_read_volume(dir, NULL, &v, &err) == ISOSURF_ERR_UNSUPPORTED);
    CHECK_MSG(strstr(err.message, "no DCMTK") != NULL, "%s", err.message);
    printf("test_dicom_read: built without DCMTK: only the UNSUPPORTED answer is checked\n");
    return test_finish("test_dicom_read");
}
#else

typedef struct expected {
    size_t dims[3];
    double spacing[3], origin[3], direction[3][3], scale, offset, radius;
} expected;

static int read_expected(const char *path, expected *e)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 0;
    int ok = fscanf(fp, "dims %zu %zu %zu\n", &e->dims[0], &e->dims[1], &e->dims[2]) == 3 &&
             fscanf(fp, "spacing %lf %lf %lf\n", &e->spacing[0], &e->spacing[1],
                    &e->spacing[2]) == 3 &&
             fscanf(fp, "origin %lf %lf %lf\n", &e->origin[0], &e->origin[1], &e->origin[2]) == 3;
    for (int r = 0; r < 3 && ok; r++)
        ok = fscanf(fp, "direction %lf %lf %lf\n", &e->direction[r][0], &e->direction[r][1],
                    &e->direction[r][2]) == 3;
    ok = ok && fscanf(fp, "rescale %lf %lf\n", &e->scale, &e->offset) == 2 &&
         fscanf(fp, "radius %lf\n", &e->radius) == 1;
    fclose(fp);
    return ok;
}

/* 1 when the volume's samples are those of the .npy file, byte for byte. */
static int same_samples(const isosurf_volume_data *v, const char *npy)
{
    isosurf_volume_data want;
    isosurf_error err;
    if (isosurf_read_volume(npy, NULL, &want, &err) != ISOSURF_OK) {
        fprintf(stderr, "%s: %s\n", npy, err.message);
        return 0;
    }
    int same = want.view.dtype == v->view.dtype && want.data_size == v->data_size &&
               memcmp(want.data, v->data, v->data_size) == 0;
    for (int a = 0; a < 3; a++)
        same &= want.view.dims[a] == v->view.dims[a];
    isosurf_volume_data_free(&want);
    return same;
}

/* 1 when the first 4 KiB of `path` hold `text` (a transfer syntax UID). */
static int head_contains(const char *path, const char *text)
{
    char buf[4096];
    FILE *fp = fopen(path, "rb");
    size_t n = fp ? fread(buf, 1, sizeof buf, fp) : 0, m = strlen(text);
    if (fp)
        fclose(fp);
    for (size_t i = 0; i + m <= n; i++)
        if (memcmp(buf + i, text, m) == 0)
            return 1;
    return 0;
}

static void check_ct(const char *name, const char *syntax, const expected *e)
{
    char file[1300];
    snprintf(file, sizeof file, "%s/img0.dcm", test_path(name));
    CHECK_MSG(head_contains(file, syntax), "%s is not in transfer syntax %s", file, syntax);
    isosurf_volume_data v;
    isosurf_error err;
    const char *dir = test_path(name);
    CHECK_OK(isosurf_read_volume(dir, NULL, &v, &err), &err);
    if (!v.data)
        return;
    CHECK_MSG(v.view.dtype == ISOSURF_U16, "%s: dtype %s", name, isosurf_dtype_name(v.view.dtype));
    for (int a = 0; a < 3; a++) {
        CHECK_MSG(v.view.dims[a] == e->dims[a], "%s: dims[%d] %zu", name, a, v.view.dims[a]);
        CHECK_NEAR(v.view.spacing[a], e->spacing[a], 1e-6);
        CHECK_NEAR(v.view.origin[a], e->origin[a], 1e-9);
        for (int b = 0; b < 3; b++)
            CHECK_NEAR(v.direction[a][b], e->direction[a][b], 1e-8);
    }
    CHECK(v.space == ISOSURF_SPACE_LPS);
    CHECK_NEAR(v.view.value_scale, e->scale, 0);
    CHECK_NEAR(v.view.value_offset, e->offset, 0);
    CHECK_MSG(same_samples(&v, test_path("ct.npy")), "%s: samples differ from ct.npy", name);

    /* Level 0 HU is the sphere: closed, manifold, its area. */
    isosurf_mesh_report r = mesh_and_check(&v.view, 0.0, NULL, NULL);
    CHECK_CLOSED_MANIFOLD(r, name);
    CHECK(r.components == 1 && r.genus == 0);
    double area = 4 * M_PI * e->radius * e->radius;
    CHECK_MSG(fabs(r.area - area) <= 0.02 * area, "%s: area %g, sphere %g", name, r.area, area);
    isosurf_volume_data_free(&v);
}

static void check_i12(void)
{
    isosurf_volume_data v;
    isosurf_error err;
    CHECK_OK(isosurf_read_volume(test_path("i12"), NULL, &v, &err), &err);
    if (!v.data)
        return;
    CHECK(v.view.dtype == ISOSURF_I16);
    CHECK(v.view.dims[0] == 7 && v.view.dims[1] == 5 && v.view.dims[2] == 4);
    CHECK_NEAR(v.view.spacing[2], 2.0, 1e-12);
    CHECK(v.space == ISOSURF_SPACE_LPS && v.direction[0][0] == 1 && v.direction[2][2] == 1);
    CHECK_MSG(same_samples(&v, test_path("i12.npy")), "i12: samples differ from i12.npy");
    const int16_t *s = v.data;
    CHECK(s[0] == -2048 && s[1] == -1 && s[2] == 0 && s[3] == 2047);
    isosurf_volume_data_free(&v);
}

/* The i12 samples as one multi-frame file. */
static void check_frames(void)
{
    isosurf_volume_data v;
    isosurf_error err;
    CHECK_OK(isosurf_read_volume(test_path("frames.dcm"), NULL, &v, &err), &err);
    if (!v.data)
        return;
    CHECK(v.view.dtype == ISOSURF_I16);
    CHECK(v.view.dims[0] == 7 && v.view.dims[1] == 5 && v.view.dims[2] == 4);
    CHECK_NEAR(v.view.spacing[2], 2.0, 0); /* SpacingBetweenSlices */
    CHECK_MSG(same_samples(&v, test_path("i12.npy")), "frames.dcm: samples differ from i12.npy");
    isosurf_volume_data_free(&v);
}

static void check_one_file(void)
{
    isosurf_volume_data v;
    isosurf_error err;
    CHECK_OK(isosurf_read_volume(test_path("one.dcm"), NULL, &v, &err), &err);
    if (!v.data)
        return;
    CHECK(v.view.dims[0] == 40 && v.view.dims[1] == 36 && v.view.dims[2] == 1);
    CHECK_NEAR(v.view.spacing[0], 0.6, 1e-12);
    CHECK_NEAR(v.view.spacing[1], 0.8, 1e-12);
    CHECK_NEAR(v.view.spacing[2], 1.5, 1e-12); /* SliceThickness */
    CHECK(v.view.origin[0] == 1 && v.view.origin[1] == 2 && v.view.origin[2] == 3);
    isosurf_volume_data_free(&v);
}

/* 1 when a file whose name contains `name` is mapped into this process. */
static int mapped(const char *name)
{
    FILE *fp = fopen("/proc/self/maps", "r");
    char line[4096];
    int found = 0;
    while (fp && !found && fgets(line, sizeof line, fp))
        found = strstr(line, name) != NULL;
    if (fp)
        fclose(fp);
    return found;
}

/* Reading other formats does not load the module, and so not DCMTK. */
static void check_not_loaded(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 12, 1), back;
    isosurf_error err;
    const char *nii = test_path("sphere.nii");
    CHECK_OK(isosurf_write_volume(nii, &f.view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err), &err);
    CHECK_OK(isosurf_read_volume(nii, NULL, &back, &err), &err);
    CHECK_MSG(!isosurf__dicom_module_loaded() && !mapped("libdcmdata"),
              "DCMTK loaded before any DICOM read");
    isosurf_volume_data_free(&back);
    isosurf_volume_data_free(&f);
}

int main(void)
{
    check_not_loaded();
    const char *py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s %s/tests/dicom/make_series.py %s", py, ISOSURF_SOURCE_DIR,
             test_tmp_dir());
    int rc = system(cmd);
    CHECK_MSG(rc == 0, "%s failed (%d): needs python3-pydicom, python3-numpy and dcmtk "
              "(scripts/setup-deps)", cmd, rc);
    expected e;
    CHECK_MSG(read_expected(test_path("ct.txt"), &e), "cannot read %s", test_path("ct.txt"));
    if (rc != 0 || test_failures)
        return test_finish("test_dicom_read");
    check_ct("ct", "1.2.840.10008.1.2.1", &e); /* explicit VR little endian */
    CHECK_MSG(isosurf__dicom_module_loaded() && mapped("libisosurf_dicom.so") &&
                  mapped("libdcmdata"),
              "the first DICOM read did not load the module");
    check_ct("ct_jpeg70", "1.2.840.10008.1.2.4.70", &e);
    check_ct("ct_jpeg57", "1.2.840.10008.1.2.4.57", &e);
    check_ct("ct_jpegls", "1.2.840.10008.1.2.4.80", &e);
    check_ct("ct_implicit", "1.2.840.10008.1.2\0", &e); /* implicit VR little endian */
    check_ct("ct_big", "1.2.840.10008.1.2.2", &e);       /* explicit VR big endian */
    check_i12();
    check_one_file();
    check_frames();
    return test_finish("test_dicom_read");
}
#endif
