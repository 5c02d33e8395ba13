/*
 * test_volume_readers.c - the MetaImage (.mha/.mhd), VTK legacy (.vtk) and
 * VTK XML ImageData (.vti) readers, on files built byte by byte here (not
 * by the library): every sample type each format allows, every encoding
 * (raw, zlib, ascii; VTK big endian; VTI ascii, inline base64, appended raw
 * and base64, zlib blocks, UInt32 and UInt64 headers, both byte orders),
 * with the samples, spacing and origin checked exactly; then extraction
 * from each of these files equal, byte for byte, to extraction from a .nrrd
 * of the same samples; the .mha writer's round trip; and hostile headers
 * failing with their exact message.
 */
#include "sample.h"
#include "test_bytes.h"
#include "test_util.h"

#include <stdint.h>
#include <zlib.h>

/* ---- test volumes --------------------------------------------------------- */

enum { NX = 5, NY = 4, NZ = 3, COUNT = NX * NY * NZ };

/* A distinct value per sample that spans much of each type's range. */
static double test_value(isosurf_dtype t, size_t i)
{
    double b = (double)i;
    switch (t) {
    case ISOSURF_U8:
        return fmod(b * 4 + 3, 256);
    case ISOSURF_I8:
        return b * 4 - 120;
    case ISOSURF_U16:
        return b * 1000 + 7;
    case ISOSURF_I16:
        return b * 500 - 15000;
    case ISOSURF_U32:
        return b * 70000000.0 + 9;
    case ISOSURF_I32:
        return b * 35000000.0 - 2000000000.0;
    case ISOSURF_F32:
        return b * 0.375 - 7.25;
    case ISOSURF_F64:
        return b * 1e-3 - 0.1 + 1e-13 * b;
    }
    return 0;
}

typedef struct tvol {
    isosurf_dtype dtype;
    size_t dims[3];
    size_t count, size;
    unsigned char *native; /* count samples in host byte order */
} tvol;

static tvol tvol_ramp(isosurf_dtype t)
{
    tvol v = {t, {NX, NY, NZ}, COUNT, isosurf_dtype_size(t), NULL};
    v.native = malloc(v.count * v.size);
    for (size_t i = 0; i < v.count; i++)
        isosurf_store_sample(t, v.native + i * v.size, test_value(t, i));
    return v;
}

/* A volume from an existing view's contiguous samples (copied). */
static tvol tvol_of(const isosurf_volume *src)
{
    tvol v = {src->dtype, {src->dims[0], src->dims[1], src->dims[2]}, 0, 0, NULL};
    v.size = isosurf_dtype_size(v.dtype);
    v.count = v.dims[0] * v.dims[1] * v.dims[2];
    v.native = malloc(v.count * v.size);
    memcpy(v.native, src->data, v.count * v.size);
    return v;
}

static int host_big(void)
{
    const uint16_t one = 1;
    unsigned char c;
    memcpy(&c, &one, 1);
    return c == 0;
}

/* The samples in the given byte order. */
static bytes sample_bytes(const tvol *v, int be)
{
    bytes b = {0};
    b_put(&b, v->native, v->count * v->size);
    if (be != host_big())
        for (size_t i = 0; i < v->count; i++)
            for (size_t a = 0, z = v->size - 1; a < z; a++, z--) {
                unsigned char t = b.p[i * v->size + a];
                b.p[i * v->size + a] = b.p[i * v->size + z];
                b.p[i * v->size + z] = t;
            }
    return b;
}

/* The samples as text numbers that read back exactly. */
static void put_ascii(bytes *b, const tvol *v, const char *sep)
{
    char num[64];
    isosurf_volume view;
    isosurf_volume_init(&view, v->native, v->dtype, v->count, 1, 1);
    for (size_t i = 0; i < v->count; i++) {
        double x = isosurf_volume_sample(&view, i, 0, 0);
        snprintf(num, sizeof num, v->dtype == ISOSURF_F32 ? "%.9g%s" : "%.17g%s", x,
                 (i + 1) % 7 == 0 ? "\n" : sep);
        b_str(b, num);
    }
}

static bytes zlib_of(const void *data, size_t n)
{
    uLongf cap = compressBound((uLong)n);
    bytes b = {0};
    b_fill(&b, 0, cap);
    CHECK(compress2(b.p, &cap, data, (uLong)n, 6) == Z_OK);
    b.n = cap;
    return b;
}

static void put_base64(bytes *b, const unsigned char *p, size_t n)
{
    static const char abc[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        uint32_t w = (uint32_t)p[i] << 16 | (i + 1 < n ? (uint32_t)p[i + 1] << 8 : 0) |
                     (i + 2 < n ? p[i + 2] : 0);
        char g[4] = {abc[w >> 18], abc[(w >> 12) & 63], i + 1 < n ? abc[(w >> 6) & 63] : '=',
                     i + 2 < n ? abc[w & 63] : '='};
        b_put(b, g, 4);
    }
}

/* Reads path; checks dims, dtype, spacing (0.5, 1.25, 2), origin (-3, 4.5,
 * 7) unless `geometry` is 0, and every sample's bytes. */
static void check_read(const char *path, const tvol *v, int geometry)
{
    isosurf_volume_data d;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(path, NULL, &d, &err);
    CHECK_MSG(st == ISOSURF_OK, "%s: %s", path, err.message);
    if (st)
        return;
    static const double sp[3] = {0.5, 1.25, 2}, org[3] = {-3, 4.5, 7};
    CHECK_MSG(d.view.dtype == v->dtype, "%s: dtype %s, want %s", path,
              isosurf_dtype_name(d.view.dtype), isosurf_dtype_name(v->dtype));
    for (int a = 0; a < 3; a++) {
        CHECK_MSG(d.view.dims[a] == v->dims[a], "%s: dims[%d] %zu, want %zu", path, a,
                  d.view.dims[a], v->dims[a]);
        if (geometry) {
            CHECK_MSG(d.view.spacing[a] == sp[a], "%s: spacing[%d] %g", path, a,
                      d.view.spacing[a]);
            CHECK_MSG(d.view.origin[a] == org[a], "%s: origin[%d] %g", path, a, d.view.origin[a]);
        }
    }
    CHECK_MSG(d.data_size == v->count * v->size && memcmp(d.data, v->native, d.data_size) == 0,
              "%s: samples differ", path);
    isosurf_volume_data_free(&d);
}

/* ---- MetaImage ------------------------------------------------------------ */

static const char *mha_type(isosurf_dtype t)
{
    static const char *n[] = {"MET_UCHAR", "MET_CHAR", "MET_USHORT", "MET_SHORT",
                              "MET_UINT",  "MET_INT",  "MET_FLOAT",  "MET_DOUBLE"};
    return n[t];
}

enum { MHA_RAW, MHA_ZLIB, MHA_ZLIB_UNSIZED, MHA_ASCII };

/* A MetaImage header (and its data), LOCAL or in data_name beside it. */
static bytes mha_file(const tvol *v, int enc, int msb, const char *data_name, bytes *data)
{
    bytes h = {0}, s = sample_bytes(v, msb), payload = {0};
    char line[512];
    if (enc == MHA_ASCII)
        put_ascii(&payload, v, " ");
    else if (enc == MHA_RAW)
        b_put(&payload, s.p, s.n);
    else
        payload = zlib_of(s.p, s.n);
    snprintf(line, sizeof line,
             "ObjectType = Image\nNDims = 3\n# a comment line\nBinaryData = %s\n"
             "BinaryDataByteOrderMSB = %s\nCompressedData = %s\n",
             enc == MHA_ASCII ? "False" : "True", msb ? "True" : "False",
             enc == MHA_ZLIB || enc == MHA_ZLIB_UNSIZED ? "True" : "False");
    b_str(&h, line);
    if (enc == MHA_ZLIB) {
        snprintf(line, sizeof line, "CompressedDataSize = %zu\n", payload.n);
        b_str(&h, line);
    }
    /* A rotation: read, not applied. */
    snprintf(line, sizeof line,
             "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = -3 4.5 7\nCenterOfRotation = 0 0 0\n"
             "AnatomicalOrientation = RAI\nElementSpacing = 0.5 1.25 2\nDimSize = %zu %zu %zu\n"
             "ElementType = %s\nElementDataFile = %s\n",
             v->dims[0], v->dims[1], v->dims[2], mha_type(v->dtype), data_name ? data_name : "LOCAL");
    b_str(&h, line);
    if (data_name)
        *data = payload;
    else {
        b_put(&h, payload.p, payload.n);
        free(payload.p);
    }
    free(s.p);
    return h;
}

static void test_metaimage(void)
{
    static const char *enc_names[] = {"raw", "zlib", "zlib_unsized", "ascii"};
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        tvol v = tvol_ramp((isosurf_dtype)t);
        for (int enc = 0; enc < 4; enc++) {
            for (int msb = 0; msb < 2; msb++) {
                char name[128];
                snprintf(name, sizeof name, "mi_%s_%s_%d.mha", isosurf_dtype_name(v.dtype),
                         enc_names[enc], msb);
                bytes f = mha_file(&v, enc, msb, NULL, NULL);
                test_write_file(test_path(name), f.p, f.n);
                check_read(test_path(name), &v, 1);
                free(f.p);
            }
        }
        /* Detached: a .mhd beside its data file. */
        char hname[128], dname[128];
        snprintf(hname, sizeof hname, "mi_%s.mhd", isosurf_dtype_name(v.dtype));
        snprintf(dname, sizeof dname, "mi_%s.zraw", isosurf_dtype_name(v.dtype));
        bytes data = {0};
        bytes h = mha_file(&v, MHA_ZLIB, 1, dname, &data);
        test_write_file(test_path(hname), h.p, h.n);
        test_write_file(test_path(dname), data.p, data.n);
        check_read(test_path(hname), &v, 1);
        free(h.p);
        free(data.p);
        free(v.native);
    }
    /* HeaderSize skips bytes of the data file; -1 takes its last bytes. */
    tvol v = tvol_ramp(ISOSURF_I16);
    bytes s = sample_bytes(&v, 0), d = {0};
    b_str(&d, "JUNKJUNK");
    b_put(&d, s.p, s.n);
    test_write_file(test_path("mi_skip.raw"), d.p, d.n);
    const char *hs = "NDims = 3\nDimSize = 5 4 3\nElementType = MET_SHORT\nBinaryData = True\n"
                     "ElementSpacing = 0.5 1.25 2\nOffset = -3 4.5 7\n";
    char text[512];
    snprintf(text, sizeof text, "%sHeaderSize = 8\nElementDataFile = mi_skip.raw\n", hs);
    test_write_file(test_path("mi_skip.mhd"), text, strlen(text));
    check_read(test_path("mi_skip.mhd"), &v, 1);
    snprintf(text, sizeof text, "%sHeaderSize = -1\nElementDataFile = mi_skip.raw\n", hs);
    test_write_file(test_path("mi_end.mhd"), text, strlen(text));
    check_read(test_path("mi_end.mhd"), &v, 1);
    /* Sniffed without an extension: ObjectType first. */
    bytes f = mha_file(&v, MHA_RAW, 0, NULL, NULL);
    test_write_file(test_path("mi_noext"), f.p, f.n);
    check_read(test_path("mi_noext"), &v, 1);
    free(f.p);
    free(s.p);
    free(d.p);
    free(v.native);
}

/* The .mha writer, read back by the reader: every type, spacing and origin. */
static void test_mha_write(void)
{
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        tvol v = tvol_ramp((isosurf_dtype)t);
        isosurf_volume view;
        isosurf_volume_init(&view, v.native, v.dtype, NX, NY, NZ);
        const double sp[3] = {0.5, 1.25, 2}, org[3] = {-3, 4.5, 7};
        memcpy(view.spacing, sp, sizeof sp);
        memcpy(view.origin, org, sizeof org);
        isosurf_error err;
        char name[64];
        snprintf(name, sizeof name, "w_%s.mha", isosurf_dtype_name(v.dtype));
        CHECK_OK(isosurf_write_volume(test_path(name), &view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err),
                 &err);
        check_read(test_path(name), &v, 1);
        free(v.native);
    }
    tvol v = tvol_ramp(ISOSURF_U8);
    isosurf_volume view;
    isosurf_volume_init(&view, v.native, v.dtype, NX, NY, NZ);
    isosurf_error err;
    CHECK(isosurf_write_volume(test_path("w.mhd"), &view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(strstr(err.message, "use .mha") != NULL);
    CHECK(isosurf_write_volume(test_path("w.vti"), &view, ISOSURF_VOLUME_FORMAT_AUTO, 0, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    CHECK(isosurf_write_volume(test_path("w2.mha"), &view, ISOSURF_VOLUME_FORMAT_AUTO,
                               ISOSURF_WRITE_GZIP, &err) == ISOSURF_ERR_UNSUPPORTED);
    CHECK(!test_file_exists(test_path("w.mhd")) && !test_file_exists(test_path("w2.mha")));
    free(v.native);
}

/* ---- VTK legacy ----------------------------------------------------------- */

static const char *vtk_type(isosurf_dtype t, int v5)
{
    static const char *n[] = {"unsigned_char", "char", "unsigned_short", "short",
                              "unsigned_int",  "int",  "float",          "double"};
    static const char *n5[] = {"vtktypeuint8",  "vtktypeint8",  "vtktypeuint16",
                               "vtktypeint16",  "vtktypeuint32", "vtktypeint32",
                               "vtktypefloat32", "vtktypefloat64"};
    return v5 ? n5[t] : n[t];
}

static bytes vtk_file(const tvol *v, int binary, int v5)
{
    bytes b = {0};
    char text[512];
    /* Lower-case keywords and ORIGIN before SPACING: both allowed. */
    snprintf(text, sizeof text,
             "# vtk DataFile Version %s\nsamples for isosurf\n%s\n\nDATASET STRUCTURED_POINTS\n"
             "dimensions %zu %zu %zu\nORIGIN -3 4.5 7\n%s 0.5 1.25 2\nPOINT_DATA %zu\n"
             "SCALARS values %s%s\nLOOKUP_TABLE default\n",
             v5 ? "5.1" : "3.0", binary ? "BINARY" : "ASCII", v->dims[0], v->dims[1], v->dims[2],
             v5 ? "SPACING" : "ASPECT_RATIO", v->count, vtk_type(v->dtype, v5), v5 ? "" : " 1");
    b_str(&b, text);
    if (binary) {
        bytes s = sample_bytes(v, 1); /* the legacy format is big endian */
        b_put(&b, s.p, s.n);
        b_str(&b, "\n");
        free(s.p);
    } else {
        put_ascii(&b, v, " ");
    }
    return b;
}

static void test_vtk_legacy(void)
{
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        tvol v = tvol_ramp((isosurf_dtype)t);
        for (int binary = 0; binary < 2; binary++) {
            for (int v5 = 0; v5 < 2; v5++) {
                char name[128];
                snprintf(name, sizeof name, "vl_%s_%d_%d.vtk", isosurf_dtype_name(v.dtype),
                         binary, v5);
                bytes f = vtk_file(&v, binary, v5);
                test_write_file(test_path(name), f.p, f.n);
                check_read(test_path(name), &v, 1);
                if (t == ISOSURF_I16 && binary && !v5) {
                    test_write_file(test_path("vl_noext"), f.p, f.n); /* sniffed */
                    check_read(test_path("vl_noext"), &v, 1);
                }
                free(f.p);
            }
        }
        free(v.native);
    }
}

/* ---- VTK XML ImageData ---------------------------------------------------- */

static const char *vti_type(isosurf_dtype t)
{
    static const char *n[] = {"UInt8",  "Int8",  "UInt16",  "Int16",
                              "UInt32", "Int32", "Float32", "Float64"};
    return n[t];
}

typedef struct vti_opts {
    char format;     /* 'a' ascii, 'b' inline base64, 'r' appended raw, '6' appended base64 */
    int zlib;        /* vtkZLibDataCompressor, blocks of block_size bytes */
    size_t block_size;
    int header8;     /* UInt64 headers */
    int be;          /* BigEndian */
    int ext0[3];     /* the extent's first index per axis */
} vti_opts;

/* The header words and data of one binary array, in the file's byte order. */
static bytes vti_array_bytes(const tvol *v, const vti_opts *o, bytes *head)
{
    bytes s = sample_bytes(v, o->be), data = {0};
    int hs = o->header8 ? 8 : 4;
    *head = (bytes){0};
    if (!o->zlib) {
        b_uint(head, s.n, hs, o->be);
        b_put(&data, s.p, s.n);
    } else {
        size_t bs = o->block_size, nb = (s.n + bs - 1) / bs, last = s.n % bs;
        bytes sizes = {0};
        for (size_t k = 0; k < nb; k++) {
            size_t len = k + 1 == nb && last ? last : bs;
            bytes c = zlib_of(s.p + k * bs, len);
            b_uint(&sizes, c.n, hs, o->be);
            b_put(&data, c.p, c.n);
            free(c.p);
        }
        b_uint(head, nb, hs, o->be);
        b_uint(head, bs, hs, o->be);
        b_uint(head, last, hs, o->be);
        b_put(head, sizes.p, sizes.n);
        free(sizes.p);
    }
    free(s.p);
    return data;
}

/* A .vti with a decoy CellData array and a decoy first PointData array
 * (the Scalars attribute picks the second), both in the same format. */
static bytes vti_file(const tvol *v, const vti_opts *o)
{
    bytes b = {0}, head, data = vti_array_bytes(v, o, &head), appended = {0};
    char text[1024];
    int e[6];
    for (int a = 0; a < 3; a++) {
        e[2 * a] = o->ext0[a];
        e[2 * a + 1] = o->ext0[a] + (int)v->dims[a] - 1;
    }
    /* Origin is that of index 0, so the first sample lands on (-3, 4.5, 7):
     * Origin + D (ext0 * spacing) with D's columns (0 1 0), (1 0 0), (0 0 -1). */
    double org[3] = {-3 - o->ext0[1] * 1.25, 4.5 - o->ext0[0] * 0.5, 7 + o->ext0[2] * 2.0};
    snprintf(text, sizeof text,
             "<?xml version=\"1.0\"?>\n<!-- made by test_volume_readers -->\n"
             "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"%s\" header_type=\"%s\"%s>\n"
             "  <ImageData WholeExtent=\"%d %d %d %d %d %d\" Origin=\"%.17g %.17g %.17g\" "
             "Spacing=\"0.5 1.25 2\" Direction=\"0 1 0 1 0 0 0 0 -1\">\n"
             "  <Piece Extent=\"%d %d %d %d %d %d\">\n",
             o->be ? "BigEndian" : "LittleEndian", o->header8 ? "UInt64" : "UInt32",
             o->zlib ? " compressor=\"vtkZLibDataCompressor\"" : "", e[0], e[1], e[2], e[3], e[4],
             e[5], org[0], org[1], org[2], e[0], e[1], e[2], e[3], e[4], e[5]);
    b_str(&b, text);
    const char *fmt = o->format == 'a' ? "ascii" : o->format == 'b' ? "binary" : "appended";
    /* The decoy arrays hold the same bytes (a wrong pick would read them, so
     * make the decoy's samples different: the same bytes plus one). */
    tvol decoy = *v;
    decoy.native = malloc(v->count * v->size);
    for (size_t i = 0; i < v->count * v->size; i++)
        decoy.native[i] = (unsigned char)(v->native[i] + 1);
    bytes dhead, ddata = vti_array_bytes(&decoy, o, &dhead);
    const char *names[3] = {"cells", "decoy", "values"};
    size_t offsets[3];
    for (int k = 0; k < 3; k++) {
        const tvol *src = k == 2 ? v : &decoy;
        bytes *hd = k == 2 ? &head : &dhead, *dt = k == 2 ? &data : &ddata;
        if (k == 0)
            b_str(&b, "    <CellData Scalars=\"cells\">\n");
        if (k == 1)
            b_str(&b, "    </CellData>\n    <PointData Scalars=\"values\">\n");
        offsets[k] = appended.n;
        snprintf(text, sizeof text,
                 "      <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"1\" format=\"%s\"",
                 vti_type(v->dtype), names[k], fmt);
        b_str(&b, text);
        if (o->format == 'r' || o->format == '6') {
            snprintf(text, sizeof text, " offset=\"%zu\"/>\n", offsets[k]);
            b_str(&b, text);
            if (o->format == 'r') {
                b_put(&appended, hd->p, hd->n);
                b_put(&appended, dt->p, dt->n);
            } else {
                put_base64(&appended, hd->p, hd->n); /* encoded separately, as VTK does */
                put_base64(&appended, dt->p, dt->n);
            }
            continue;
        }
        b_str(&b, ">\n");
        if (o->format == 'a') {
            put_ascii(&b, src, " ");
        } else if (o->zlib) {
            put_base64(&b, hd->p, hd->n);
            b_str(&b, "\n        ");
            put_base64(&b, dt->p, dt->n);
        } else {
            /* Uncompressed: header and data in one base64 run, wrapped. */
            bytes all = {0}, enc = {0};
            b_put(&all, hd->p, hd->n);
            b_put(&all, dt->p, dt->n);
            put_base64(&enc, all.p, all.n);
            for (size_t i = 0; i < enc.n; i += 76) {
                b_put(&b, enc.p + i, enc.n - i < 76 ? enc.n - i : 76);
                b_str(&b, "\n");
            }
            free(all.p);
            free(enc.p);
        }
        b_str(&b, "\n      </DataArray>\n");
    }
    b_str(&b, "    </PointData>\n  </Piece>\n  </ImageData>\n");
    if (appended.n) {
        snprintf(text, sizeof text, "  <AppendedData encoding=\"%s\">\n   _",
                 o->format == 'r' ? "raw" : "base64");
        b_str(&b, text);
        b_put(&b, appended.p, appended.n);
        b_str(&b, "\n  </AppendedData>\n");
    }
    b_str(&b, "</VTKFile>\n");
    free(head.p);
    free(data.p);
    free(dhead.p);
    free(ddata.p);
    free(appended.p);
    free(decoy.native);
    return b;
}

static void test_vti(void)
{
    static const char formats[] = "ab6r";
    int files = 0;
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        tvol v = tvol_ramp((isosurf_dtype)t);
        for (int f = 0; f < 4; f++) {
            for (int zlib = 0; zlib < 2; zlib++) {
                if (formats[f] == 'a' && zlib)
                    continue; /* the compressor applies to binary data only */
                for (int variant = 0; variant < 2; variant++) {
                    vti_opts o = {formats[f], zlib, (size_t)(variant ? 64 : 4096), variant,
                                  variant ^ (t & 1), {0, 0, 0}};
                    if (variant) {
                        o.ext0[0] = -2;
                        o.ext0[1] = 3;
                        o.ext0[2] = 10;
                    }
                    char name[128];
                    snprintf(name, sizeof name, "vx_%s_%c_%d_%d.vti", isosurf_dtype_name(v.dtype),
                             o.format, zlib, variant);
                    bytes file = vti_file(&v, &o);
                    test_write_file(test_path(name), file.p, file.n);
                    check_read(test_path(name), &v, 1);
                    free(file.p);
                    files++;
                }
            }
        }
        free(v.native);
    }
    CHECK(files == ISOSURF_DTYPE_COUNT * 14);
}

/* A .vti whose 240 samples take 4 zlib blocks with a partial last one: the
 * block header is what makes the bytes line up. */
static void test_vti_blocks(void)
{
    tvol v = tvol_ramp(ISOSURF_F32); /* 240 bytes */
    vti_opts o = {'b', 1, 70, 0, 0, {0, 0, 0}};
    bytes f = vti_file(&v, &o);
    test_write_file(test_path("vx_blocks.vti"), f.p, f.n);
    check_read(test_path("vx_blocks.vti"), &v, 1);
    free(f.p);
    o.block_size = 60; /* 4 full blocks: last block size 0 */
    f = vti_file(&v, &o);
    test_write_file(test_path("vx_blocks_full.vti"), f.p, f.n);
    check_read(test_path("vx_blocks_full.vti"), &v, 1);
    free(f.p);
    free(v.native);
}

/* ---- extraction equal to the same samples from .nrrd ---------------------- */

typedef struct mesh_case {
    const char *name;
    bytes (*build)(const tvol *v);
} mesh_case;

static bytes build_mha_raw(const tvol *v)
{
    return mha_file(v, MHA_RAW, 0, NULL, NULL);
}
static bytes build_mha_zlib(const tvol *v)
{
    return mha_file(v, MHA_ZLIB, 1, NULL, NULL);
}
static bytes build_mha_ascii(const tvol *v)
{
    return mha_file(v, MHA_ASCII, 0, NULL, NULL);
}
static bytes build_vtk_binary(const tvol *v)
{
    return vtk_file(v, 1, 0);
}
static bytes build_vtk_ascii(const tvol *v)
{
    return vtk_file(v, 0, 1);
}
static bytes build_vti_ascii(const tvol *v)
{
    vti_opts o = {'a', 0, 0, 0, 0, {0, 0, 0}};
    return vti_file(v, &o);
}
static bytes build_vti_base64_zlib(const tvol *v)
{
    vti_opts o = {'b', 1, 1000, 1, 1, {0, 0, 0}};
    return vti_file(v, &o);
}
static bytes build_vti_appended_raw(const tvol *v)
{
    vti_opts o = {'r', 0, 0, 0, 1, {0, 0, 0}};
    return vti_file(v, &o);
}
static bytes build_vti_appended_b64(const tvol *v)
{
    vti_opts o = {'6', 1, 512, 0, 0, {0, 0, 0}};
    return vti_file(v, &o);
}

static int same_mesh(const isosurf_mesh *a, const isosurf_mesh *b)
{
    return a->vertex_count == b->vertex_count && a->triangle_count == b->triangle_count &&
           memcmp(a->positions, b->positions, a->vertex_count * 3 * sizeof(float)) == 0 &&
           memcmp(a->indices, b->indices, a->triangle_count * 3 * sizeof(uint32_t)) == 0;
}

static void test_extract_equal(void)
{
    static const mesh_case cases[] = {
        {"ex.mha", build_mha_raw},          {"ex_z.mha", build_mha_zlib},
        {"ex_a.mha", build_mha_ascii},      {"ex_b.vtk", build_vtk_binary},
        {"ex_a.vtk", build_vtk_ascii},      {"ex_a.vti", build_vti_ascii},
        {"ex_bz.vti", build_vti_base64_zlib}, {"ex_r.vti", build_vti_appended_raw},
        {"ex_6.vti", build_vti_appended_b64},
    };
    isosurf_error err;
    isosurf_volume_data field;
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_TORUS, 24, 0, &field, NULL, &err), &err);
    /* The geometry every builder writes. */
    const double sp[3] = {0.5, 1.25, 2}, org[3] = {-3, 4.5, 7};
    memcpy(field.view.spacing, sp, sizeof sp);
    memcpy(field.view.origin, org, sizeof org);
    CHECK_OK(isosurf_write_volume(test_path("ex.nrrd"), &field.view, ISOSURF_VOLUME_FORMAT_AUTO, 0,
                                  &err),
             &err);
    isosurf_volume_data ref;
    CHECK_OK(isosurf_read_volume(test_path("ex.nrrd"), NULL, &ref, &err), &err);
    isosurf_mesh want = {0};
    isosurf_extract_options eo = {0};
    eo.threads = 1;
    CHECK_OK(isosurf_extract(&ref.view, 0.0, &eo, &want, &err), &err);
    CHECK(want.triangle_count > 1000); /* a real surface, not an empty one */
    tvol v = tvol_of(&field.view);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        bytes f = cases[c].build(&v);
        test_write_file(test_path(cases[c].name), f.p, f.n);
        free(f.p);
        isosurf_volume_data d;
        isosurf_status st = isosurf_read_volume(test_path(cases[c].name), NULL, &d, &err);
        CHECK_MSG(st == ISOSURF_OK, "%s: %s", cases[c].name, err.message);
        if (st)
            continue;
        isosurf_mesh got = {0};
        CHECK_OK(isosurf_extract(&d.view, 0.0, &eo, &got, &err), &err);
        CHECK_MSG(same_mesh(&got, &want), "%s: %zu triangles, the .nrrd gives %zu (or they differ)",
                  cases[c].name, got.triangle_count, want.triangle_count);
        isosurf_mesh_free(&got);
        isosurf_volume_data_free(&d);
    }
    free(v.native);
    isosurf_mesh_free(&want);
    isosurf_volume_data_free(&ref);
    isosurf_volume_data_free(&field);
}

/* ---- hostile files -------------------------------------------------------- */

typedef struct bad_case {
    const char *name;
    const char *text; /* the whole file, or the header when data_bytes is not 0 */
    size_t data_bytes; /* bytes of 0x41 appended */
    isosurf_status status;
    const char *message; /* must appear in the error message */
} bad_case;

#define MHA_HEAD "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
#define VTK_HEAD "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\n"
#define VTI_HEAD                                                                                   \
    "<VTKFile type=\"ImageData\" byte_order=\"LittleEndian\">\n<ImageData WholeExtent=\"0 1 0 1 "  \
    "0 1\">\n<Piece Extent=\"0 1 0 1 0 1\">\n<PointData>\n"
#define VTI_TAIL "</PointData></Piece></ImageData></VTKFile>\n"
/* Appended raw data whose header claims 1000 bytes (a NUL byte inside). */
#define D9_TEXT                                                                                    \
    "<VTKFile type=\"ImageData\">\n<ImageData WholeExtent=\"0 9 0 9 0 9\">\n<Piece Extent=\"0 9 0 " \
    "9 0 9\">\n<PointData>\n<DataArray type=\"UInt8\" format=\"appended\" offset=\"0\"/>"         \
    "</PointData></Piece></ImageData><AppendedData encoding=\"raw\">\n_"                          \
    "\xe8\x03\0\0\1\2\3\4</AppendedData></VTKFile>"

static const bad_case bad_cases[] = {
    {"b1.mha", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\n", 15,
     ISOSURF_ERR_FORMAT, "data needs 16 bytes at offset"},
    {"b2.mha", MHA_HEAD "DimSize = 4294967296 4294967296 4294967296\nElementType = MET_UCHAR\n"
               "ElementDataFile = LOCAL\n", 8, ISOSURF_ERR_TOO_LARGE, "the sample count overflows"},
    {"b3.mha", MHA_HEAD "DimSize = 2 0 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 8,
     ISOSURF_ERR_FORMAT, "DimSize: '2 0 2': every size must be at least 1"},
    {"b4.mha", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_QUATERNION\nElementDataFile = LOCAL\n",
     8, ISOSURF_ERR_FORMAT, "ElementType: 'MET_QUATERNION' is not a MetaImage type"},
    {"b5.mha", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_LONG_LONG\nElementDataFile = LOCAL\n",
     64, ISOSURF_ERR_UNSUPPORTED, "64-bit integer samples are not supported"},
    {"b6.mha", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_UCHAR\nElementNumberOfChannels = 3\n"
               "ElementDataFile = LOCAL\n", 24, ISOSURF_ERR_UNSUPPORTED,
     "only one channel is supported"},
    {"b7.mha", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LIST\n", 0,
     ISOSURF_ERR_UNSUPPORTED, "data split over several files is not supported"},
    {"b8.mha", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_UCHAR\n", 0, ISOSURF_ERR_FORMAT,
     "missing ElementDataFile"},
    {"b9.mha", MHA_HEAD "CompressedData = True\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
               "ElementDataFile = LOCAL\n", 20, ISOSURF_ERR_FORMAT,
     "compressed data: zlib data is corrupt"},
    {"b10.mha", MHA_HEAD "CompressedData = True\nCompressedDataSize = 500\nDimSize = 2 2 2\n"
                "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 20, ISOSURF_ERR_FORMAT,
     "the header declares 500 compressed bytes but the file has 20 after"},
    {"b11.mha", MHA_HEAD "CompressedData = True\nDimSize = 2000 2000 2000\n"
                "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 20, ISOSURF_ERR_FORMAT,
     "the header declares 8000000000 bytes, far more than 20 bytes of zlib data can hold"},
    {"b12.mha", MHA_HEAD "DimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", 8,
     ISOSURF_ERR_FORMAT, "DimSize: '2 2' is not 3 integers (NDims = 3)"},
    {"b13.mhd", MHA_HEAD "DimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = none.raw\n",
     0, ISOSURF_ERR_IO, "data file:"},
    {"b14.mha", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nBinaryData = maybe\n"
                "ElementDataFile = LOCAL\n", 8, ISOSURF_ERR_FORMAT,
     "BinaryData: 'maybe' is not True or False"},
    {"b15.mha", "DimSize = 2 2 2\nNDims = 3\n", 0, ISOSURF_ERR_FORMAT, "DimSize before NDims"},
    {"c1.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS v short\nLOOKUP_TABLE default\n",
     15, ISOSURF_ERR_FORMAT, "data needs 16 bytes at offset"},
    {"c2.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS v quad\nLOOKUP_TABLE default\n",
     8, ISOSURF_ERR_FORMAT, "SCALARS v: 'quad' is not a VTK data type"},
    {"c3.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS v float 3\nLOOKUP_TABLE default\n",
     96, ISOSURF_ERR_UNSUPPORTED, "3 components: only single-component scalars are read"},
    {"c4.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nPOINT_DATA 9\nSCALARS v float\nLOOKUP_TABLE default\n",
     32, ISOSURF_ERR_FORMAT, "POINT_DATA 9 but DIMENSIONS 2 2 2 make 8 points"},
    {"c5.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nPOINT_DATA 8\nVECTORS v float\n", 96,
     ISOSURF_ERR_UNSUPPORTED, "point data 'VECTORS': only SCALARS point data is read"},
    {"c6.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n", 0,
     ISOSURF_ERR_UNSUPPORTED, "DATASET POLYDATA: only STRUCTURED_POINTS (an image) is a volume"},
    {"c7.vtk", VTK_HEAD "DIMENSIONS 3037000500 3037000500 3037000500\nPOINT_DATA 8\n"
               "SCALARS v double\nLOOKUP_TABLE default\n", 64, ISOSURF_ERR_TOO_LARGE,
     "DIMENSIONS: '3037000500 3037000500 3037000500': the sample count overflows"},
    {"c8.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nSPACING 1 -1 1\nPOINT_DATA 8\n", 0,
     ISOSURF_ERR_UNSUPPORTED, "negative spacing (a flipped axis) is not supported"},
    {"c9.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS v long\nLOOKUP_TABLE default\n",
     64, ISOSURF_ERR_UNSUPPORTED, "type 'long' is not supported"},
    {"c10.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 "
                "2\nPOINT_DATA 8\nSCALARS v unsigned_char\nLOOKUP_TABLE default\n1 2 3 4 5 6 7\n",
     0, ISOSURF_ERR_FORMAT, "ascii data ends after 7 of 8 samples"},
    {"c11.vtk", "# vtk DataFile Version 3.0\nt\nTEXT\n", 0, ISOSURF_ERR_FORMAT,
     "line 3: 'TEXT' is not ASCII or BINARY"},
    {"c12.vtk", VTK_HEAD "DIMENSIONS 2 2 2\nCELL_DATA 1\nSCALARS c float\n", 4,
     ISOSURF_ERR_UNSUPPORTED, "CELL_DATA before the point SCALARS is not supported"},
    {"d1.vti", VTI_HEAD "<DataArray type=\"Float32\" format=\"binary\">AAAAAA==</DataArray>"
               VTI_TAIL, 0, ISOSURF_ERR_FORMAT,
     "data array header: 0 bytes, but the extent and type need 32"},
    {"d2.vti", VTI_HEAD "<DataArray type=\"UInt8\" format=\"binary\">CAAAAAECA*QFBgcI</DataArray>"
               VTI_TAIL, 0, ISOSURF_ERR_FORMAT, "(0x2a) is not a base64 character"},
    {"d3.vti", VTI_HEAD "<DataArray type=\"UInt8\" format=\"binary\">CAAAAAECAw</DataArray>"
               VTI_TAIL, 0, ISOSURF_ERR_FORMAT, "data array: the data ends after 3 of 8 bytes"},
    {"d4.vti", VTI_HEAD "<DataArray type=\"Quad\" format=\"binary\">AAAA</DataArray>" VTI_TAIL, 0,
     ISOSURF_ERR_FORMAT, "type 'Quad' is not a VTK XML type"},
    {"d5.vti", VTI_HEAD "<DataArray type=\"Int64\" format=\"binary\">AAAA</DataArray>" VTI_TAIL, 0,
     ISOSURF_ERR_UNSUPPORTED, "type 'Int64' is not supported"},
    {"d6.vti", VTI_HEAD "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">"
               "</DataArray>" VTI_TAIL, 0, ISOSURF_ERR_UNSUPPORTED,
     "has 3 components: only single-component scalars are read"},
    {"d7.vti", VTI_HEAD "<DataArray type=\"UInt8\" format=\"appended\" offset=\"0\"/>" VTI_TAIL, 0,
     ISOSURF_ERR_FORMAT, "a DataArray is appended but the file has no <AppendedData>"},
    {"d8.vti", "<VTKFile type=\"ImageData\">\n<ImageData WholeExtent=\"0 4294967295 0 4294967295 "
               "0 4294967295\">\n<Piece Extent=\"0 4294967295 0 4294967295 0 4294967295\">\n"
               "<PointData>\n<DataArray type=\"UInt8\" format=\"binary\">AAAA</DataArray>" VTI_TAIL,
     0, ISOSURF_ERR_TOO_LARGE, "WholeExtent 4294967296 x 4294967296 x 4294967296: the byte count overflows"},
    {"d9.vti", D9_TEXT, 0, ISOSURF_ERR_FORMAT,
     "data array needs 1000 bytes but the file holds at most 29 after its header"},
    {"d10.vti", "<VTKFile type=\"PolyData\"><PolyData></PolyData></VTKFile>", 0,
     ISOSURF_ERR_UNSUPPORTED, "VTKFile type 'PolyData': only ImageData is a volume"},
    {"d11.vti", "<VTKFile type=\"ImageData\" compressor=\"vtkLZ4DataCompressor\"></VTKFile>", 0,
     ISOSURF_ERR_UNSUPPORTED, "compressor 'vtkLZ4DataCompressor' is not supported"},
    {"d12.vti", VTI_HEAD "</PointData></Piece></ImageData></VTKFile>", 0, ISOSURF_ERR_FORMAT,
     "PointData holds no DataArray"},
    {"d13.vti", "<VTKFile type=\"ImageData\">\n<ImageData WholeExtent=\"0 1 0 1 0 1\">\n<Piece "
                "Extent=\"0 1 0 1 0 0\">" VTI_TAIL, 0, ISOSURF_ERR_UNSUPPORTED,
     "files of several pieces are not supported"},
    {"d14.vti", "<VTKFile type=\"ImageData\" byte_order=\"Middle\"></VTKFile>", 0,
     ISOSURF_ERR_FORMAT, "byte_order 'Middle' is not LittleEndian or BigEndian"},
};

static void test_bad(void)
{
    for (size_t c = 0; c < sizeof bad_cases / sizeof bad_cases[0]; c++) {
        const bad_case *k = &bad_cases[c];
        bytes b = {0};
        /* d9 holds NUL bytes: its length is that of the literal. */
        if (strcmp(k->name, "d9.vti") == 0)
            b_put(&b, k->text, sizeof D9_TEXT - 1);
        else
            b_str(&b, k->text);
        b_fill(&b, 0x41, k->data_bytes);
        test_write_file(test_path(k->name), b.p, b.n);
        free(b.p);
        isosurf_volume_data d;
        isosurf_error err;
        isosurf_status st = isosurf_read_volume(test_path(k->name), NULL, &d, &err);
        CHECK_MSG(st == k->status, "%s: status %d, want %d (%s)", k->name, (int)st, (int)k->status,
                  st ? err.message : "ok");
        if (st) {
            CHECK_MSG(strstr(err.message, k->message) != NULL, "%s: message '%s' lacks '%s'",
                      k->name, err.message, k->message);
            CHECK_MSG(strstr(err.message, k->name) != NULL, "%s: message does not name the file",
                      k->name);
            CHECK(d.data == NULL);
        } else {
            isosurf_volume_data_free(&d);
        }
    }
}

/* A zlib block whose header lies: inflates to more, to less, is corrupt. */
static void test_vti_zlib_lies(void)
{
    tvol v = tvol_ramp(ISOSURF_U16); /* 120 bytes */
    bytes s = sample_bytes(&v, 0), c = zlib_of(s.p, s.n);
    struct {
        uint32_t blocks, block, last, comp;
        int corrupt;
        const char *message;
    } lies[] = {
        {1, 100, 100, (uint32_t)c.n, 0, "do not make the 120 bytes"},
        {2, 100, 20, (uint32_t)c.n, 0, "zlib block 0: zlib data"},
        {1, 120, 0, (uint32_t)c.n + 5, 0, "the zlib stream ends 5 bytes before its declared"},
        {1, 120, 0, (uint32_t)c.n + 1000, 0, "compressed bytes declared but the file holds"},
        {1, 120, 0, (uint32_t)c.n, 1, "zlib block 0: zlib data is corrupt"},
        {1, 120, 0, 2, 0, "zlib block 0: zlib data is truncated: 2 compressed bytes inflate"},
        {1, 120, 130, (uint32_t)c.n, 0, "is larger than the block size"},
    };
    for (size_t i = 0; i < sizeof lies / sizeof lies[0]; i++) {
        bytes f = {0}, raw = {0};
        b_str(&f, "<VTKFile type=\"ImageData\" compressor=\"vtkZLibDataCompressor\">"
                  "<ImageData WholeExtent=\"0 4 0 3 0 2\"><Piece Extent=\"0 4 0 3 0 2\">"
                  "<PointData><DataArray type=\"UInt16\" format=\"appended\" offset=\"0\"/>"
                  "</PointData></Piece></ImageData><AppendedData encoding=\"raw\">_");
        b_uint(&raw, lies[i].blocks, 4, 0);
        b_uint(&raw, lies[i].block, 4, 0);
        b_uint(&raw, lies[i].last, 4, 0);
        b_uint(&raw, lies[i].comp, 4, 0);
        if (lies[i].blocks == 2)
            b_uint(&raw, 8, 4, 0);
        size_t at = raw.n;
        b_put(&raw, c.p, c.n);
        if (lies[i].corrupt)
            raw.p[at + 4] ^= 0x55;
        b_put(&f, raw.p, raw.n);
        b_str(&f, "</AppendedData></VTKFile>");
        char name[64];
        snprintf(name, sizeof name, "zlie%zu.vti", i);
        test_write_file(test_path(name), f.p, f.n);
        isosurf_volume_data d;
        isosurf_error err;
        isosurf_status st = isosurf_read_volume(test_path(name), NULL, &d, &err);
        CHECK_MSG(st == ISOSURF_ERR_FORMAT && strstr(err.message, lies[i].message), "%s: %d %s",
                  name, (int)st, st ? err.message : "ok");
        if (!st)
            isosurf_volume_data_free(&d);
        free(f.p);
        free(raw.p);
    }
    free(s.p);
    free(c.p);
    free(v.native);
}

int main(void)
{
    test_metaimage();
    test_mha_write();
    test_vtk_legacy();
    test_vti();
    test_vti_blocks();
    test_extract_equal();
    test_bad();
    test_vti_zlib_lies();
    return test_finish("test_volume_readers");
}
