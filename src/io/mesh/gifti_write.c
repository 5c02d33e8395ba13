/*
 * gifti_write.c - GIfTI surface (.gii) output, for neuroimaging tools
 * (FreeSurfer, Connectome Workbench, nibabel, 3D Slicer): a
 * NIFTI_INTENT_POINTSET array of float32 vertices, a NIFTI_INTENT_TRIANGLE
 * array of int32 indices and, when the mesh has normals, a
 * NIFTI_INTENT_VECTOR array of float32 normals; each (N, 3), row major,
 * little endian, Base64Binary-encoded (GIfTI 1.0 format specification).
 * Coordinates are the mesh's world coordinates. The coordinate system: a
 * RAS mesh is NIFTI_XFORM_SCANNER_ANAT to itself (the identity); an LPS one
 * is NIFTI_XFORM_UNKNOWN with the matrix diag(-1, -1, 1, 1) that takes it
 * to NIFTI_XFORM_SCANNER_ANAT (NIfTI's world is RAS); any other is
 * NIFTI_XFORM_UNKNOWN with the identity.
 */
#include "mesh_formats.h"

/* Base64 (RFC 4648) of a byte stream, written as it comes; lines of 76. */
typedef struct b64 {
    isosurf_out *o;
    unsigned char carry[3];
    int have;
    size_t column;
} b64;

static const char B64_ALPHABET[] =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static int b64_group(b64 *b, const unsigned char in[3], int n)
{
    unsigned char *p = isosurf__out_reserve(b->o, 5);
    if (!p)
        return 0;
    uint32_t v = (uint32_t)in[0] << 16 | (uint32_t)(n > 1 ? in[1] : 0) << 8 | (n > 2 ? in[2] : 0);
    p[0] = (unsigned char)B64_ALPHABET[v >> 18];
    p[1] = (unsigned char)B64_ALPHABET[(v >> 12) & 63];
    p[2] = n > 1 ? (unsigned char)B64_ALPHABET[(v >> 6) & 63] : '=';
    p[3] = n > 2 ? (unsigned char)B64_ALPHABET[v & 63] : '=';
    size_t used = 4;
    if ((b->column += 4) == 76) {
        p[4] = '\n';
        used = 5;
        b->column = 0;
    }
    b->o->len -= 5 - used; /* give back the unused byte */
    return 1;
}

static isosurf_status b64_bytes(b64 *b, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        b->carry[b->have++] = p[i];
        if (b->have == 3) {
            if (!b64_group(b, b->carry, 3))
                return ISOSURF_ERR_IO;
            b->have = 0;
        }
    }
    return ISOSURF_OK;
}

static isosurf_status b64_finish(b64 *b)
{
    if (b->have && !b64_group(b, b->carry, b->have))
        return ISOSURF_ERR_IO;
    b->have = 0;
    return ISOSURF_OK;
}

/* n 32-bit values little endian into the encoder. */
static isosurf_status b64_le32(b64 *b, const void *values, size_t n)
{
    const unsigned char *src = values;
    unsigned char tmp[4];
    for (size_t i = 0; i < n; i++) {
        uint32_t v;
        memcpy(&v, src + 4 * i, 4);
        isosurf_put_u32le(tmp, v);
        isosurf_status st = b64_bytes(b, tmp, 4);
        if (st)
            return st;
    }
    return ISOSURF_OK;
}

static isosurf_status data_array(isosurf_out *o, const char *intent, const char *type,
                                 const void *values, size_t rows, int transform, int space)
{
    const char *data_space = space == ISOSURF_SPACE_RAS ? "NIFTI_XFORM_SCANNER_ANAT"
                                                        : "NIFTI_XFORM_UNKNOWN";
    const char *to_space = space == ISOSURF_SPACE_RAS || space == ISOSURF_SPACE_LPS
                               ? "NIFTI_XFORM_SCANNER_ANAT"
                               : "NIFTI_XFORM_UNKNOWN";
    const char *matrix = space == ISOSURF_SPACE_LPS ? "-1 0 0 0 0 -1 0 0 0 0 1 0 0 0 0 1"
                                                    : "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1";
    isosurf_status st = isosurf__out_printf(
        o,
        "  <DataArray Intent=\"%s\" DataType=\"%s\" ArrayIndexingOrder=\"RowMajorOrder\" "
        "Dimensionality=\"2\" Dim0=\"%zu\" Dim1=\"3\" Encoding=\"Base64Binary\" "
        "Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n"
        "    <MetaData/>\n",
        intent, type, rows);
    if (!st && transform)
        st = isosurf__out_printf(o,
                                "    <CoordinateSystemTransformMatrix>\n"
                                "      <DataSpace><![CDATA[%s]]></DataSpace>\n"
                                "      <TransformedSpace><![CDATA[%s]]></TransformedSpace>\n"
                                "      <MatrixData>%s</MatrixData>\n"
                                "    </CoordinateSystemTransformMatrix>\n",
                                data_space, to_space, matrix);
    /* An empty array still gets a character of (ignorable) text: readers
     * such as nibabel fail on an empty <Data/> element. */
    if (!st)
        st = isosurf__out_printf(o, rows ? "    <Data>" : "    <Data>\n");
    b64 b = {o, {0}, 0, 0};
    if (!st)
        st = b64_le32(&b, values, 3 * rows);
    if (!st)
        st = b64_finish(&b);
    if (!st)
        st = isosurf__out_printf(o, "</Data>\n  </DataArray>\n");
    return st;
}

isosurf_status isosurf__gifti_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh)
{
    ISOSURF_RETURN_IF(mesh->vertex_count > INT32_MAX, o->err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu vertices exceed the 2^31-1 that GIfTI's int32 indices address",
                      path, mesh->vertex_count);
    isosurf_status st = isosurf__out_printf(
        o,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<!DOCTYPE GIFTI SYSTEM \"http://www.nitrc.org/frs/download.php/115/gifti.dtd\">\n"
        "<GIFTI Version=\"1.0\" NumberOfDataArrays=\"%d\">\n"
        "  <MetaData>\n"
        "    <MD><Name><![CDATA[generator]]></Name><Value><![CDATA[isosurf]]></Value></MD>\n"
        "  </MetaData>\n"
        "  <LabelTable/>\n",
        mesh->normals ? 3 : 2);
    if (!st)
        st = data_array(o, "NIFTI_INTENT_POINTSET", "NIFTI_TYPE_FLOAT32", mesh->positions,
                        mesh->vertex_count, 1, mesh->space);
    if (!st)
        st = data_array(o, "NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", mesh->indices,
                        mesh->triangle_count, 0, 0);
    if (!st && mesh->normals)
        st = data_array(o, "NIFTI_INTENT_VECTOR", "NIFTI_TYPE_FLOAT32", mesh->normals,
                        mesh->vertex_count, 0, 0);
    if (!st)
        st = isosurf__out_printf(o, "</GIFTI>\n");
    return st;
}
