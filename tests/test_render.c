/*
 * test_render.c - isosurf_render and isosurf_write_png: a sphere's
 * silhouette is the analytic disc within one pixel, its centre is lit
 * brighter than its rim (headlight), a torus seen from the top shows its
 * hole, the 2x2 sheet has a picture in each panel, the same call gives the
 * same bytes, the PNG reads back (libpng) to the same pixels, two labels of a
 * label map render in their two palette colours, bad options are refused
 * with exact messages.
 */
#include "extract_util.h"
#include "mesh_util.h"

#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>

static const uint8_t *pixel(const isosurf_image *im, int x, int y)
{
    return im->rgb + 3 * ((size_t)y * (size_t)im->width + (size_t)x);
}

static int is_white(const uint8_t *p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; }

static isosurf_image render(const isosurf_mesh *m, int w, int h, isosurf_view view,
                            isosurf_color color)
{
    isosurf_render_options o = {0};
    o.width = w;
    o.height = h;
    o.view = view;
    o.color = color;
    isosurf_image im;
    isosurf_error err;
    if (isosurf_render(m, &o, &im, &err)) {
        fprintf(stderr, "render: %s\n", err.message);
        exit(2);
    }
    return im;
}

/* Sphere of radius 0.75 at the origin, seen from the front: pixels whose
 * centre is more than a pixel inside the disc are drawn, more than a pixel
 * outside are background. */
static void test_sphere_silhouette(void)
{
    isosurf_mesh m = field_mesh(ISOSURF_FIELD_SPHERE, 96);
    for (int view = ISOSURF_VIEW_ISO; view <= ISOSURF_VIEW_TOP; view++) {
        isosurf_image im = render(&m, 400, 300, (isosurf_view)view, ISOSURF_COLOR_PLAIN);
        double r = 0.75 * im.scale;
        CHECK_MSG(r > 60 && r < 150, "view %d: disc radius %g px", view, r);
        size_t wrong = 0;
        for (int y = 0; y < im.height; y++)
            for (int x = 0; x < im.width; x++) {
                double d = hypot(x + 0.5 - im.center[0], y + 0.5 - im.center[1]);
                int white = is_white(pixel(&im, x, y));
                wrong += (d < r - 1 && white) || (d > r + 1 && !white);
            }
        CHECK_MSG(wrong == 0, "view %d: %zu pixels off the disc of radius %.2f", view, wrong, r);
        /* Headlight: the middle faces the viewer, the rim is grazing. */
        const uint8_t *mid = pixel(&im, (int)im.center[0], (int)im.center[1]);
        const uint8_t *rim = pixel(&im, (int)(im.center[0] + r - 3), (int)im.center[1]);
        CHECK_MSG(mid[0] > rim[0] + 60, "view %d: centre %d, rim %d", view, mid[0], rim[0]);
        isosurf_image_free(&im);
    }
    isosurf_mesh_free(&m);
}

/* The torus (ring radius 0.55, tube 0.25) from the top: its hole is empty,
 * its ring is drawn; from the side there is no hole. */
static void test_torus_hole(void)
{
    isosurf_mesh m = field_mesh(ISOSURF_FIELD_TORUS, 80);
    isosurf_image top = render(&m, 300, 300, ISOSURF_VIEW_TOP, ISOSURF_COLOR_NORMAL);
    int cx = (int)top.center[0], cy = (int)top.center[1];
    double s = top.scale;
    CHECK(is_white(pixel(&top, cx, cy)));
    CHECK(is_white(pixel(&top, cx + (int)(0.2 * s), cy)));
    CHECK(!is_white(pixel(&top, cx + (int)(0.55 * s), cy)));
    CHECK(!is_white(pixel(&top, cx, cy - (int)(0.55 * s))));
    CHECK(is_white(pixel(&top, cx + (int)(0.9 * s), cy)));
    isosurf_image side = render(&m, 300, 300, ISOSURF_VIEW_SIDE, ISOSURF_COLOR_PLAIN);
    CHECK(!is_white(pixel(&side, (int)side.center[0], (int)side.center[1])));
    isosurf_image_free(&top);
    isosurf_image_free(&side);
    isosurf_mesh_free(&m);
}

static void test_sheet_and_determinism(void)
{
    isosurf_mesh m = field_mesh(ISOSURF_FIELD_GYROID, 32);
    isosurf_image a = render(&m, 320, 240, ISOSURF_VIEW_ALL, ISOSURF_COLOR_NORMAL);
    isosurf_image b = render(&m, 320, 240, ISOSURF_VIEW_ALL, ISOSURF_COLOR_NORMAL);
    CHECK(memcmp(a.rgb, b.rgb, 3 * 320 * 240) == 0);
    for (int panel = 0; panel < 4; panel++) {
        size_t drawn = 0;
        for (int y = 0; y < 120; y++)
            for (int x = 0; x < 160; x++)
                drawn += !is_white(pixel(&a, (panel % 2) * 160 + x, (panel / 2) * 120 + y));
        CHECK_MSG(drawn > 160 * 120 / 4, "panel %d: %zu pixels drawn", panel, drawn);
    }
    /* Without normals the face normals shade it: a picture all the same. */
    isosurf_mesh flat = mesh_copy(&m);
    flat.allocator.free(flat.allocator.user, flat.normals);
    flat.normals = NULL;
    isosurf_image c = render(&flat, 320, 240, ISOSURF_VIEW_ISO, ISOSURF_COLOR_PLAIN);
    size_t drawn = 0;
    for (int i = 0; i < 320 * 240; i++)
        drawn += !is_white(c.rgb + 3 * i);
    CHECK(drawn > 320 * 240 / 4);
    isosurf_image_free(&a);
    isosurf_image_free(&b);
    isosurf_image_free(&c);
    isosurf_mesh_free(&flat);
    isosurf_mesh_free(&m);
}

static void test_png_round_trip(void)
{
    isosurf_mesh m = field_mesh(ISOSURF_FIELD_TORUS, 40);
    isosurf_image im = render(&m, 64, 48, ISOSURF_VIEW_ISO, ISOSURF_COLOR_NORMAL);
    const char *path = test_path("torus.png");
    isosurf_error err;
    CHECK_OK(isosurf_write_png(path, &im, &err), &err);
    png_image back;
    memset(&back, 0, sizeof back);
    back.version = PNG_IMAGE_VERSION;
    CHECK(png_image_begin_read_from_file(&back, path));
    back.format = PNG_FORMAT_RGB;
    CHECK(back.width == 64 && back.height == 48);
    uint8_t *buf = malloc(PNG_IMAGE_SIZE(back));
    CHECK(png_image_finish_read(&back, NULL, buf, 0, NULL));
    CHECK(memcmp(buf, im.rgb, 64 * 48 * 3) == 0);
    free(buf);
    CHECK(isosurf_write_png("/nonexistent-dir/x.png", &im, &err) == ISOSURF_ERR_IO);
    isosurf_image_free(&im);
    isosurf_mesh_free(&m);
}

static void test_bad_options(void)
{
    isosurf_mesh m = field_mesh(ISOSURF_FIELD_SPHERE, 16);
    isosurf_render_options o = {0};
    o.width = 8;
    o.height = 100;
    isosurf_image im;
    isosurf_error err;
    CHECK(isosurf_render(&m, &o, &im, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "render: size 8 x 100 must be within 16..16384 each way") == 0,
              "%s", err.message);
    CHECK(im.rgb == NULL);
    o.width = 100;
    o.view = (isosurf_view)9;
    CHECK(isosurf_render(&m, &o, &im, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message, "render: unknown view 9") == 0);
    /* An empty mesh is a white picture. */
    isosurf_mesh empty = {0};
    o.view = ISOSURF_VIEW_ISO;
    CHECK_OK(isosurf_render(&empty, &o, &im, &err), &err);
    int white = 1;
    for (int i = 0; i < 100 * 100; i++)
        white &= is_white(im.rgb + 3 * i);
    CHECK(white);
    isosurf_image_free(&im);
    isosurf_mesh_free(&m);
}

/* Two boxes of a label map side by side along x, seen from the front: the
 * middle of each box's front face (facing the headlight, so unshaded) is
 * its label's palette colour; without labels colour by label is refused. */
static void test_label_colours(void)
{
    enum { NX = 14, NY = 6, NZ = 6 };
    static uint8_t l[NX * NY * NZ];
    for (int k = 1; k < NZ - 1; k++)
        for (int j = 1; j < NY - 1; j++)
            for (int i = 1; i < NX - 1; i++)
                l[i + NX * (j + NY * k)] = i < NX / 2 ? 3 : 8;
    isosurf_volume v;
    isosurf_volume_init(&v, l, ISOSURF_U8, NX, NY, NZ);
    isosurf_label_mesh m;
    isosurf_error err;
    CHECK_OK(isosurf_extract_labels(&v, NULL, &m, &err), &err);
    isosurf_render_options o = {0};
    o.width = 320;
    o.height = 160;
    o.view = ISOSURF_VIEW_FRONT;
    o.color = ISOSURF_COLOR_LABEL;
    o.triangle_labels = m.triangle_labels;
    isosurf_image im;
    CHECK_OK(isosurf_render(&m.mesh, &o, &im, &err), &err);
    /* world x of the two faces' middles: 3.5 and 9.5; the box centre is 6.5, z 2.5 */
    const int32_t labels[2] = {3, 8};
    const double x[2] = {3.5, 9.5};
    uint8_t c[2][3];
    for (int b = 0; b < 2; b++) {
        isosurf_label_color(labels[b], c[b]);
        int px = (int)(im.center[0] + im.scale * (x[b] - 6.5)), py = (int)im.center[1];
        const uint8_t *p = pixel(&im, px, py);
        int near = 1;
        for (int q = 0; q < 3; q++)
            near &= abs((int)p[q] - (int)c[b][q]) <= 1;
        CHECK_MSG(near, "label %d at (%d, %d): %d %d %d, palette %d %d %d", (int)labels[b], px,
                  py, p[0], p[1], p[2], c[b][0], c[b][1], c[b][2]);
    }
    CHECK(memcmp(c[0], c[1], 3) != 0); /* distinct colours */
    isosurf_image_free(&im);
    o.triangle_labels = NULL;
    CHECK(isosurf_render(&m.mesh, &o, &im, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "render: colour by label needs the triangles' labels (a label "
                                  "mesh: extract --labels, or a PLY with label_front and "
                                  "label_back)") == 0,
              "%s", err.message);
    CHECK(im.rgb == NULL);
    isosurf_label_mesh_free(&m);
}

int main(void)
{
    test_label_colours();
    test_sphere_silhouette();
    test_torus_hole();
    test_sheet_and_determinism();
    test_png_round_trip();
    test_bad_options();
    return test_finish("test_render");
}
