/*
 * fuzz_dicom_series.c - the rules that turn the headers of a DICOM series
 * into a grid (dicom_series.c: sorting along the slice normal, the spacing,
 * duplicate, missing-slice, shear and agreement checks), on 1 to 8 headers
 * made from the input: each field comes from the next bytes, positions and
 * cosines as small integers (so that valid series are common) or as any
 * double (NaN and infinities included). Needs no DCMTK. On success the
 * order must be a permutation, the geometry finite with positive spacing
 * and unit direction columns; on failure the message must not be empty.
 */
#include "fuzz_util.h"

#include "dicom_series.h"

#include <math.h>

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static unsigned next_byte(reader *r)
{
    if (r->n == 0)
        return 0;
    r->n--;
    return *r->p++;
}

/* A small integer step, or (flag bit set) any 8-byte double. */
static double next_double(reader *r, double unit)
{
    unsigned b = next_byte(r);
    if (b & 0x80) {
        double d = 0;
        unsigned char raw[8];
        for (int i = 0; i < 8; i++)
            raw[i] = (unsigned char)next_byte(r);
        memcpy(&d, raw, 8);
        return d;
    }
    return ((int)b - 64) * unit;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size};
    size_t count = 1 + next_byte(&r) % 8;
    isosurf_dicom_header h[8];
    char buf[8][16];
    const char *names[8];
    memset(h, 0, sizeof h);
    for (size_t i = 0; i < count; i++) {
        isosurf_dicom_header *x = &h[i];
        unsigned flags = next_byte(&r);
        x->rows = 1 + next_byte(&r) % 4;
        x->columns = 1 + next_byte(&r) % 4;
        static const unsigned bits[4] = {8, 16, 32, 12};
        x->bits_allocated = bits[next_byte(&r) % 4];
        x->bits_stored = next_byte(&r) % 40;
        x->high_bit = next_byte(&r) % 40;
        x->pixel_representation = next_byte(&r) % 3;
        x->samples_per_pixel = 1 + (flags & 1) * 2;
        unsigned multi = next_byte(&r) % 3 == 0, frames = next_byte(&r);
        x->frames = 1 + (long)(multi * frames);
        x->has_position = !(flags & 2);
        x->has_orientation = !(flags & 4);
        x->has_pixel_spacing = !(flags & 8);
        x->has_pixel_data = !(flags & 16);
        for (int a = 0; a < 3; a++)
            x->position[a] = next_double(&r, 0.5);
        for (int a = 0; a < 6; a++)
            x->orientation[a] = next_double(&r, 1.0 / 32);
        x->pixel_spacing[0] = next_double(&r, 0.25);
        x->pixel_spacing[1] = next_double(&r, 0.25);
        x->slope = (flags & 32) ? next_double(&r, 0.5) : 1;
        x->intercept = (flags & 64) ? next_double(&r, 8) : -1024;
        x->spacing_between_slices = next_double(&r, 0.5);
        x->slice_thickness = next_double(&r, 0.5);
        snprintf(x->series_uid, sizeof x->series_uid, "1.2.%u", (flags & 128) ? 1 + (unsigned)i % 2 : 0);
        snprintf(buf[i], sizeof buf[i], "f%zu.dcm", i);
        names[i] = buf[i];
    }
    size_t order[8];
    isosurf_dicom_geometry g;
    isosurf_error err;
    isosurf_status st = isosurf__dicom_assemble(h, names, count, NULL, order, &g, &err);
    if (st) {
        fuzz_check_error(st, &err, 0);
        return 0;
    }
    int seen[8] = {0};
    for (size_t k = 0; k < count; k++) {
        FUZZ_ASSERT(order[k] < count && !seen[order[k]], "order is not a permutation");
        seen[order[k]] = 1;
    }
    for (int a = 0; a < 3; a++) {
        FUZZ_ASSERT(isfinite(g.spacing[a]) && g.spacing[a] > 0, "spacing[%d] = %g", a,
                    g.spacing[a]);
        FUZZ_ASSERT(isfinite(g.origin[a]), "origin[%d] = %g", a, g.origin[a]);
        double len = 0;
        for (int b = 0; b < 3; b++)
            len += g.direction[b][a] * g.direction[b][a];
        FUZZ_ASSERT(fabs(len - 1) < 1e-6, "direction column %d has length %g", a, sqrt(len));
        FUZZ_ASSERT(g.dims[a] >= 1, "dims[%d] = 0", a);
    }
    FUZZ_ASSERT(g.bits_stored >= 1 && g.bits_stored + g.shift <= 8 * isosurf_dtype_size(g.dtype),
                "bits %u shift %u for %s", g.bits_stored, g.shift, isosurf_dtype_name(g.dtype));
    FUZZ_ASSERT(isfinite(g.value_scale) && g.value_scale != 0 && isfinite(g.value_offset),
                "rescale %g %g", g.value_scale, g.value_offset);
    return 0;
}
