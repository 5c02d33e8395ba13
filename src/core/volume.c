/* volume.c - sample types, volume views and library-owned volumes. */
#include "common.h"
#include "sample.h"

#include <math.h>
#include <string.h>
#include <strings.h>
#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#endif

static const struct {
    const char *name;
    size_t size;
} dtype_table[ISOSURF_DTYPE_COUNT] = {
    [ISOSURF_U8] = {"u8", 1},   [ISOSURF_I8] = {"i8", 1},   [ISOSURF_U16] = {"u16", 2},
    [ISOSURF_I16] = {"i16", 2}, [ISOSURF_U32] = {"u32", 4}, [ISOSURF_I32] = {"i32", 4},
    [ISOSURF_F32] = {"f32", 4}, [ISOSURF_F64] = {"f64", 8},
};

size_t isosurf_dtype_size(isosurf_dtype dtype)
{
    return (unsigned)dtype < ISOSURF_DTYPE_COUNT ? dtype_table[dtype].size : 0;
}

const char *isosurf_dtype_name(isosurf_dtype dtype)
{
    return (unsigned)dtype < ISOSURF_DTYPE_COUNT ? dtype_table[dtype].name : "?";
}

int isosurf_dtype_parse(const char *name, isosurf_dtype *out)
{
    static const struct {
        const char *alias;
        isosurf_dtype dtype;
    } aliases[] = {
        {"u8", ISOSURF_U8},   {"uint8", ISOSURF_U8},    {"uchar", ISOSURF_U8},
        {"i8", ISOSURF_I8},   {"int8", ISOSURF_I8},     {"char", ISOSURF_I8},
        {"u16", ISOSURF_U16}, {"uint16", ISOSURF_U16},  {"ushort", ISOSURF_U16},
        {"i16", ISOSURF_I16}, {"int16", ISOSURF_I16},   {"short", ISOSURF_I16},
        {"u32", ISOSURF_U32}, {"uint32", ISOSURF_U32},  {"uint", ISOSURF_U32},
        {"i32", ISOSURF_I32}, {"int32", ISOSURF_I32},   {"int", ISOSURF_I32},
        {"f32", ISOSURF_F32}, {"float32", ISOSURF_F32}, {"float", ISOSURF_F32},
        {"f64", ISOSURF_F64}, {"float64", ISOSURF_F64}, {"double", ISOSURF_F64},
    };
    if (!name)
        return 0;
    for (size_t i = 0; i < sizeof aliases / sizeof aliases[0]; i++) {
        if (strcasecmp(name, aliases[i].alias) == 0) {
            *out = aliases[i].dtype;
            return 1;
        }
    }
    return 0;
}

void isosurf_volume_init(isosurf_volume *volume, const void *data, isosurf_dtype dtype, size_t nx,
                         size_t ny, size_t nz)
{
    memset(volume, 0, sizeof *volume);
    volume->data = data;
    volume->dtype = dtype;
    volume->dims[0] = nx;
    volume->dims[1] = ny;
    volume->dims[2] = nz;
    size_t s = isosurf_dtype_size(dtype);
    volume->strides[0] = (ptrdiff_t)s;
    volume->strides[1] = (ptrdiff_t)(s * nx);
    volume->strides[2] = (ptrdiff_t)(s * nx * ny);
    for (int a = 0; a < 3; a++)
        volume->spacing[a] = 1.0;
    volume->value_scale = 1.0;
}

isosurf_status isosurf_volume_validate(const isosurf_volume *v, isosurf_error *err)
{
    ISOSURF_REQUIRE(v != NULL, err);
    ISOSURF_RETURN_IF(v->data == NULL, err, ISOSURF_ERR_INVALID_ARGUMENT, "volume: data is NULL");
    size_t size = isosurf_dtype_size(v->dtype);
    ISOSURF_RETURN_IF(size == 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "volume: unknown sample type %d", (int)v->dtype);
    size_t count = 1;
    for (int a = 0; a < 3; a++) {
        ISOSURF_RETURN_IF(v->dims[a] == 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "volume: dims[%d] is 0", a);
        ISOSURF_RETURN_IF(v->dims[a] > (size_t)PTRDIFF_MAX, err, ISOSURF_ERR_TOO_LARGE,
                          "volume: dims[%d] = %zu is too large", a, v->dims[a]);
        ISOSURF_RETURN_IF(!isosurf_mul_size(count, v->dims[a], &count), err, ISOSURF_ERR_TOO_LARGE,
                          "volume: dims %zu x %zu x %zu overflow", v->dims[0], v->dims[1],
                          v->dims[2]);
        double s = v->spacing[a];
        ISOSURF_RETURN_IF(!(s == 0 || (isfinite(s) && s > 0)), err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "volume: spacing[%d] = %g must be finite and positive", a, s);
        ISOSURF_RETURN_IF(!isfinite(v->origin[a]), err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "volume: origin[%d] = %g is not finite", a, v->origin[a]);
    }
    ISOSURF_RETURN_IF(!isfinite(v->value_scale) || !isfinite(v->value_offset), err,
                      ISOSURF_ERR_INVALID_ARGUMENT, "volume: value_scale/value_offset not finite");
    char why[200];
    ISOSURF_RETURN_IF(
        isosurf__grid_geometry_problem(v->dims, v->spacing, v->origin, why, sizeof why), err,
        ISOSURF_ERR_INVALID_ARGUMENT, "volume: %s", why);
    /* The byte extent along each axis must be representable. */
    for (int a = 0; a < 3; a++) {
        ptrdiff_t st = v->strides[a];
        size_t mag = (size_t)(st < 0 ? -(st + 1) + 1 : st);
        size_t extent;
        ISOSURF_RETURN_IF(
            !isosurf_mul_size(mag, v->dims[a] - 1, &extent) || extent > (size_t)PTRDIFF_MAX / 2,
            err, ISOSURF_ERR_TOO_LARGE, "volume: stride %td along axis %d overflows", st, a);
    }
    return ISOSURF_OK;
}

double isosurf_volume_sample(const isosurf_volume *v, size_t i, size_t j, size_t k)
{
    ptrdiff_t s0 = v->strides[0], s1 = v->strides[1], s2 = v->strides[2];
    if (s0 == 0 && s1 == 0 && s2 == 0) {
        size_t s = isosurf_dtype_size(v->dtype);
        s0 = (ptrdiff_t)s;
        s1 = (ptrdiff_t)(s * v->dims[0]);
        s2 = (ptrdiff_t)(s * v->dims[0] * v->dims[1]);
    }
    const char *p =
        (const char *)v->data + (ptrdiff_t)i * s0 + (ptrdiff_t)j * s1 + (ptrdiff_t)k * s2;
    double raw = isosurf_load_sample(v->dtype, p);
    double scale = v->value_scale == 0 ? 1.0 : v->value_scale;
    return scale * raw + v->value_offset;
}

isosurf_status isosurf_volume_data_alloc(isosurf_volume_data *out, isosurf_dtype dtype, size_t nx,
                                         size_t ny, size_t nz, const isosurf_allocator *allocator,
                                         isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    size_t size = isosurf_dtype_size(dtype);
    ISOSURF_RETURN_IF(size == 0, err, ISOSURF_ERR_INVALID_ARGUMENT, "unknown sample type %d",
                      (int)dtype);
    ISOSURF_RETURN_IF(nx == 0 || ny == 0 || nz == 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "volume dims %zu x %zu x %zu: every dim must be at least 1", nx, ny, nz);
    size_t bytes;
    ISOSURF_RETURN_IF(!isosurf_mul_size(nx, ny, &bytes) || !isosurf_mul_size(bytes, nz, &bytes) ||
                          !isosurf_mul_size(bytes, size, &bytes) || bytes > (size_t)PTRDIFF_MAX,
                      err, ISOSURF_ERR_TOO_LARGE, "volume dims %zu x %zu x %zu (%s) overflow", nx,
                      ny, nz, isosurf_dtype_name(dtype));
    out->allocator = isosurf__allocator_resolve(allocator);
    out->data = isosurf__calloc(&out->allocator, bytes, 1);
    ISOSURF_RETURN_IF(!out->data, err, ISOSURF_ERR_NO_MEMORY,
                      "cannot allocate %zu bytes for a %zu x %zu x %zu volume", bytes, nx, ny, nz);
    out->data_size = bytes;
    isosurf_volume_init(&out->view, out->data, dtype, nx, ny, nz);
    return ISOSURF_OK;
}

isosurf_status isosurf__volume_data_alloc_like(isosurf_volume_data *out, isosurf_dtype dtype,
                                               const isosurf_volume *like,
                                               const isosurf_allocator *allocator,
                                               isosurf_error *err)
{
    isosurf_status st = isosurf_volume_data_alloc(out, dtype, like->dims[0], like->dims[1],
                                                  like->dims[2], allocator, err);
    if (st != ISOSURF_OK)
        return st;
    memcpy(out->view.spacing, like->spacing, sizeof out->view.spacing);
    memcpy(out->view.origin, like->origin, sizeof out->view.origin);
    out->view.value_scale = like->value_scale;
    out->view.value_offset = like->value_offset;
    return ISOSURF_OK;
}

/* Samples mapped from their file (src/io/volume_map.c). */
static void unmap_samples(void *mapping, size_t size)
{
#if defined(__unix__) || defined(__APPLE__)
    munmap(mapping, size);
#else
    (void)mapping, (void)size;
#endif
}

void isosurf_volume_data_free(isosurf_volume_data *volume)
{
    if (!volume)
        return;
    if (volume->mapping)
        unmap_samples(volume->mapping, volume->mapping_size);
    else if (volume->data)
        isosurf__free(&volume->allocator, volume->data);
    memset(volume, 0, sizeof *volume);
}
