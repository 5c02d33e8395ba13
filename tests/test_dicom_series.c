/*
 * test_dicom_series.c - the rules that turn DICOM headers into a grid
 * (src/io/dicom_series.c), on headers made here, so it runs in every build
 * (with or without DCMTK): slices sort by position along the normal whatever
 * the file order, x is the column index with PixelSpacing[1] and y the row
 * index with PixelSpacing[0], the direction columns are the row cosines,
 * column cosines and their cross product; and each broken series fails
 * naming its files: a duplicate position, a missing slice, uneven spacing, a
 * sheared (tilted) stack, two series, a slice of another size, another
 * orientation, another rescale, colour. Also the natural order of slice
 * file names (src/io/slice_folder.c).
 */
#include "test_util.h"

#include "dicom_series.h"
#include "slice_folder.h"

enum { N = 6 };

/* An oblique series: rows along r, columns along c, slices 2.5 mm apart
 * along n = r x c, written in the file order `perm`. */
static const double R[3] = {0.8, 0.6, 0.0}, C[3] = {0.0, 0.0, -1.0};

static void make_series(isosurf_dicom_header *h, const char **names, const int *perm)
{
    static char buf[N][32];
    double n[3] = {R[1] * C[2] - R[2] * C[1], R[2] * C[0] - R[0] * C[2],
                   R[0] * C[1] - R[1] * C[0]};
    for (int f = 0; f < N; f++) {
        isosurf_dicom_header *x = &h[f];
        memset(x, 0, sizeof *x);
        x->rows = 4;
        x->columns = 5;
        x->bits_allocated = 16;
        x->bits_stored = 12;
        x->high_bit = 11;
        x->pixel_representation = 1;
        x->samples_per_pixel = 1;
        x->frames = 1;
        x->has_position = x->has_orientation = x->has_pixel_spacing = x->has_pixel_data = 1;
        for (int a = 0; a < 3; a++) {
            x->orientation[a] = R[a];
            x->orientation[3 + a] = C[a];
            x->position[a] = (a == 0 ? 10 : a == 1 ? -20 : 30) + 2.5 * perm[f] * n[a];
        }
        x->pixel_spacing[0] = 0.7; /* between rows */
        x->pixel_spacing[1] = 0.4; /* between columns */
        x->slope = 1;
        x->intercept = -1024;
        snprintf(x->series_uid, sizeof x->series_uid, "1.2.3");
        snprintf(buf[f], sizeof buf[f], "f%d.dcm", f);
        names[f] = buf[f];
    }
}

static const int perm[N] = {3, 0, 5, 1, 4, 2}; /* file f is slice perm[f] */

static isosurf_status assemble(isosurf_dicom_header *h, const char **names, size_t *order,
                               isosurf_dicom_geometry *g, isosurf_error *err)
{
    return isosurf__dicom_assemble(h, (const char *const *)names, N, NULL, order, g, err);
}

static void test_good_series(void)
{
    isosurf_dicom_header h[N];
    const char *names[N];
    size_t order[N];
    isosurf_dicom_geometry g;
    isosurf_error err;
    make_series(h, names, perm);
    CHECK_OK(assemble(h, names, order, &g, &err), &err);
    for (int k = 0; k < N; k++)
        CHECK_MSG(perm[order[k]] == k, "slice %d is file %zu", k, order[k]);
    CHECK(g.dims[0] == 5 && g.dims[1] == 4 && g.dims[2] == N);
    CHECK(g.dtype == ISOSURF_I16 && g.bits_stored == 12 && g.shift == 0 && g.is_signed);
    CHECK_NEAR(g.spacing[0], 0.4, 0);
    CHECK_NEAR(g.spacing[1], 0.7, 0);
    CHECK_NEAR(g.spacing[2], 2.5, 1e-12);
    CHECK(g.space == ISOSURF_SPACE_LPS);
    CHECK(g.value_scale == 1 && g.value_offset == -1024);
    const double n[3] = {-0.6, 0.8, 0.0}; /* R x C */
    for (int a = 0; a < 3; a++) {
        CHECK_NEAR(g.direction[a][0], R[a], 1e-12);
        CHECK_NEAR(g.direction[a][1], C[a], 1e-12);
        CHECK_NEAR(g.direction[a][2], n[a], 1e-12);
        CHECK_NEAR(g.origin[a], h[1].position[a], 0); /* file 1 is slice 0 */
    }
    /* A 1% wobble of one position is within the tolerance. */
    h[0].position[0] += 0.005 * 2.5 * n[0];
    h[0].position[1] += 0.005 * 2.5 * n[1];
    CHECK_OK(assemble(h, names, order, &g, &err), &err);
}

/* Makes the series, applies `breakit`, and checks the error and message. */
static void expect_error(const char *what, void (*breakit)(isosurf_dicom_header *),
                         isosurf_status want, const char *m1, const char *m2)
{
    isosurf_dicom_header h[N];
    const char *names[N];
    size_t order[N];
    isosurf_dicom_geometry g;
    isosurf_error err;
    make_series(h, names, perm);
    breakit(h);
    isosurf_status st = assemble(h, names, order, &g, &err);
    CHECK_MSG(st == want, "%s: %s (%s)", what, isosurf_status_name(st), err.message);
    CHECK_MSG(strstr(err.message, m1) != NULL, "%s: '%s' lacks '%s'", what, err.message, m1);
    CHECK_MSG(!m2 || strstr(err.message, m2) != NULL, "%s: '%s' lacks '%s'", what, err.message,
              m2);
}

static void move_along(isosurf_dicom_header *x, double d)
{
    const double n[3] = {-0.6, 0.8, 0.0};
    for (int a = 0; a < 3; a++)
        x->position[a] += d * n[a];
}

/* File 4 (slice 4) onto slice 1's place (file 3). */
static void duplicate(isosurf_dicom_header *h)
{
    memcpy(h[4].position, h[3].position, sizeof h[4].position);
}
/* Slice 5 (file 2) moves one step out: a gap of two steps. */
static void missing(isosurf_dicom_header *h)
{
    move_along(&h[2], 2.5);
}
static void uneven(isosurf_dicom_header *h)
{
    move_along(&h[2], 0.4);
}
/* Every slice k shifts by k * 0.5 mm along r: a 11 degree tilt. */
static void sheared(isosurf_dicom_header *h)
{
    for (int f = 0; f < N; f++)
        for (int a = 0; a < 3; a++)
            h[f].position[a] += 0.5 * perm[f] * R[a];
}
static void two_series(isosurf_dicom_header *h)
{
    snprintf(h[4].series_uid, sizeof h[4].series_uid, "1.2.4");
}
static void other_size(isosurf_dicom_header *h)
{
    h[5].rows = 8;
}
static void other_orientation(isosurf_dicom_header *h)
{
    h[2].orientation[0] = 0.6;
    h[2].orientation[1] = 0.8;
}
static void other_rescale(isosurf_dicom_header *h)
{
    h[1].slope = 2;
}
static void colour(isosurf_dicom_header *h)
{
    h[3].samples_per_pixel = 3;
    snprintf(h[3].photometric, sizeof h[3].photometric, "RGB");
}
static void no_position(isosurf_dicom_header *h)
{
    h[2].has_position = 0;
}
static void bad_bits(isosurf_dicom_header *h)
{
    h[0].bits_stored = 17;
}
static void not_unit(isosurf_dicom_header *h)
{
    for (int f = 0; f < N; f++)
        h[f].orientation[0] = 1.6;
}

static void test_natural_order(void)
{
    CHECK(isosurf__natural_compare("slice2.tif", "slice10.tif") < 0);
    CHECK(isosurf__natural_compare("slice10.tif", "slice2.tif") > 0);
    CHECK(isosurf__natural_compare("a09", "a10") < 0);
    CHECK(isosurf__natural_compare("a010", "a9") > 0);
    CHECK(isosurf__natural_compare("a01", "a1") != 0); /* total: strcmp breaks the tie */
    CHECK(isosurf__natural_compare("a1", "a1") == 0);
    CHECK(isosurf__natural_compare("b1", "a2") > 0);
    CHECK(isosurf__natural_compare("img", "img1") < 0);
}

int main(void)
{
    test_good_series();
    expect_error("duplicate", duplicate, ISOSURF_ERR_FORMAT, "two slices at one position",
                 "f3.dcm and f4.dcm");
    expect_error("missing", missing, ISOSURF_ERR_FORMAT, "missing slice(s)", "f4.dcm and f2.dcm");
    expect_error("uneven", uneven, ISOSURF_ERR_FORMAT, "uneven slice spacing", "f2.dcm");
    expect_error("sheared", sheared, ISOSURF_ERR_UNSUPPORTED, "sheared stack", "gantry tilt");
    expect_error("two series", two_series, ISOSURF_ERR_FORMAT, "two series", "1.2.4 (f4.dcm) and "
                 "1.2.3 (f0.dcm)");
    expect_error("other size", other_size, ISOSURF_ERR_FORMAT, "f5.dcm: 8 rows x 5 columns",
                 "f0.dcm has 4 x 5");
    expect_error("other orientation", other_orientation, ISOSURF_ERR_FORMAT,
                 "f2.dcm: ImageOrientationPatient", "same way");
    expect_error("other rescale", other_rescale, ISOSURF_ERR_UNSUPPORTED, "f1.dcm: RescaleSlope",
                 NULL);
    expect_error("colour", colour, ISOSURF_ERR_UNSUPPORTED, "f3.dcm: SamplesPerPixel 3", "RGB");
    expect_error("no position", no_position, ISOSURF_ERR_FORMAT,
                 "f2.dcm: no ImageOrientationPatient / ImagePositionPatient", NULL);
    expect_error("bad bits", bad_bits, ISOSURF_ERR_FORMAT, "f0.dcm: BitsStored 17", NULL);
    expect_error("not unit", not_unit, ISOSURF_ERR_FORMAT, "not two perpendicular unit vectors",
                 NULL);
    test_natural_order();
    return test_finish("test_dicom_series");
}
