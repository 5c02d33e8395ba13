/*
 * glb_write.c - binary glTF 2.0 (.glb) output, for browsers, Blender and
 * three.js: one mesh of one triangle primitive (mode 4) with POSITION,
 * NORMAL (when the mesh has normals) and 32-bit indices.
 *
 * Layout (glTF 2.0 specification, "GLB File Format Specification"): a 12-byte
 * header (magic "glTF", version 2, total length), a JSON chunk padded with
 * spaces to a multiple of 4 bytes, then a BIN chunk padded with zeros to a
 * multiple of 4: positions, normals, indices, each 4-byte aligned (every
 * component is 4 bytes). The POSITION accessor carries min and max (the
 * format requires them), printed with %.9g so they read back as the exact
 * floats of the data. An empty mesh is a valid file with a scene and no
 * mesh (glTF accessors must have count >= 1). A mesh's attributes are
 * custom vertex attributes "_NAME" (FLOAT SCALAR, VEC2, VEC3 or VEC4), their
 * bytes after the indices. Coordinates are written as
 * they are: glTF's unit is the metre and its up axis +Y, so a CT mesh in
 * millimetres shows 1000 times too big in a viewer that honours units.
 */
#include "mesh_formats.h"

#include <math.h>
#include <stdio.h>

#define GLB_MAGIC 0x46546c67u      /* "glTF" */
#define GLB_CHUNK_JSON 0x4e4f534au /* "JSON" */
#define GLB_CHUNK_BIN 0x004e4942u  /* "BIN\0" */
#define GLB_JSON_MAX 4096          /* the JSON is a fixed template and numbers */

static void bounds(const isosurf_mesh *m, float lo[3], float hi[3])
{
    for (int a = 0; a < 3; a++) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (size_t v = 0; v < m->vertex_count; v++)
        for (int a = 0; a < 3; a++) {
            float x = m->positions[3 * v + a];
            lo[a] = x < lo[a] ? x : lo[a];
            hi[a] = x > hi[a] ? x : hi[a];
        }
}

/* Bytes per attribute in the JSON (names are at most 63 bytes). */
#define GLB_JSON_PER_ATTRIBUTE 320

/* The attributes' parts of the JSON: ",\"_NAME\":accessor" entries, their
 * buffer views (from byte `at` of the BIN chunk on) and accessors, each
 * with a leading comma, appended to the three strings (cap bytes each);
 * 0 if they did not fit. */
static int attribute_json(const isosurf_mesh *m, int first, uint64_t at, char *attrs,
                          char *views, char *accs, size_t cap)
{
    static const char *const type[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    size_t na = 0, nv = 0, nc = 0;
    for (size_t i = 0; i < m->attribute_count; i++) {
        const isosurf_vertex_attribute *a = &m->attributes[i];
        uint64_t bytes = 4 * (uint64_t)a->components * m->vertex_count;
        int k = first + (int)i;
        int x = snprintf(attrs + na, cap - na, ",\"_%s\":%d", a->name, k);
        int y = snprintf(views + nv, cap - nv,
                         ",{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,"
                         "\"target\":34962}",
                         (unsigned long long)at, (unsigned long long)bytes);
        int z = snprintf(accs + nc, cap - nc,
                         ",{\"bufferView\":%d,\"componentType\":5126,\"count\":%zu,"
                         "\"type\":\"%s\"}",
                         k, m->vertex_count, type[a->components]);
        if (x < 0 || y < 0 || z < 0 || (size_t)x >= cap - na || (size_t)y >= cap - nv ||
            (size_t)z >= cap - nc)
            return 0;
        na += (size_t)x, nv += (size_t)y, nc += (size_t)z;
        at += bytes;
    }
    return 1;
}

/* The JSON chunk's text; returns its length, or 0 if it did not fit. */
static size_t glb_json(const isosurf_mesh *m, uint64_t bin_bytes, char *js, size_t cap)
{
    /* The world convention, when known, as an asset extra: glTF itself is
     * +Y up, and the coordinates are not turned into it. */
    const char *space = isosurf_mesh_space_tag(m);
    char asset[160];
    snprintf(asset, sizeof asset, "{\"version\":\"2.0\",\"generator\":\"isosurf\"%s%s%s}",
             space ? ",\"extras\":{\"SPACE\":\"" : "", space ? space : "", space ? "\"}" : "");
    if (m->triangle_count == 0 || m->vertex_count == 0) {
        int n = snprintf(js, cap,
                         "{\"asset\":%s,\"scene\":0,\"scenes\":[{}]}", asset);
        return n > 0 && (size_t)n < cap ? (size_t)n : 0;
    }
    float lo[3], hi[3];
    bounds(m, lo, hi);
    uint64_t vbytes = 12 * (uint64_t)m->vertex_count;
    uint64_t ibytes = 12 * (uint64_t)m->triangle_count;
    int normals = m->normals != NULL;
    char nrm_attr[32] = "", nrm_view[160] = "", nrm_acc[160] = "";
    if (normals) {
        snprintf(nrm_attr, sizeof nrm_attr, ",\"NORMAL\":1");
        snprintf(nrm_view, sizeof nrm_view,
                 "{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":34962},",
                 (unsigned long long)vbytes, (unsigned long long)vbytes);
        snprintf(nrm_acc, sizeof nrm_acc,
                 "{\"bufferView\":1,\"componentType\":5126,\"count\":%zu,\"type\":\"VEC3\"},",
                 m->vertex_count);
    }
    int idx = normals ? 2 : 1;
    /* The attributes' views and accessors follow the indices', their bytes
     * the indices' in the BIN chunk. */
    size_t acap = 64 + GLB_JSON_PER_ATTRIBUTE * m->attribute_count;
    isosurf_allocator alloc = isosurf__allocator_resolve(&m->allocator);
    char *attrs = isosurf__alloc(&alloc, 3 * acap);
    if (!attrs)
        return 0;
    char *views = attrs + acap, *accs = views + acap;
    attrs[0] = views[0] = accs[0] = 0;
    if (!attribute_json(m, idx + 1, (normals ? 2 * vbytes : vbytes) + ibytes, attrs, views, accs,
                        acap)) {
        isosurf__free(&alloc, attrs);
        return 0;
    }
    int n = snprintf(
        js, cap,
        "{\"asset\":%s,"
        "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0%s%s},\"indices\":%d,"
        "\"mode\":4}]}],"
        "\"buffers\":[{\"byteLength\":%llu}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":%llu,\"target\":34962},"
        "%s{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":34963}%s],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":%zu,\"type\":\"VEC3\","
        "\"min\":[%.9g,%.9g,%.9g],\"max\":[%.9g,%.9g,%.9g]},"
        "%s{\"bufferView\":%d,\"componentType\":5125,\"count\":%llu,\"type\":\"SCALAR\"}%s]}",
        asset, nrm_attr, attrs, idx, (unsigned long long)bin_bytes, (unsigned long long)vbytes,
        nrm_view, (unsigned long long)(normals ? 2 * vbytes : vbytes), (unsigned long long)ibytes,
        views, m->vertex_count, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2], nrm_acc, idx,
        (unsigned long long)(3 * (uint64_t)m->triangle_count), accs);
    isosurf__free(&alloc, attrs);
    return n > 0 && (size_t)n < cap ? (size_t)n : 0;
}

static isosurf_status glb_write_body(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                     const char *js, size_t jlen, uint64_t bin, int empty);

isosurf_status isosurf__glb_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh)
{
    int empty = mesh->triangle_count == 0 || mesh->vertex_count == 0;
    uint64_t attr_bytes = 0;
    for (size_t i = 0; i < mesh->attribute_count; i++)
        attr_bytes += 4 * (uint64_t)mesh->attributes[i].components * mesh->vertex_count;
    uint64_t bin = empty ? 0
                         : 12 * (uint64_t)mesh->vertex_count * (mesh->normals ? 2 : 1) +
                               12 * (uint64_t)mesh->triangle_count + attr_bytes;
    char small[GLB_JSON_MAX], *js = small;
    size_t cap = GLB_JSON_MAX + GLB_JSON_PER_ATTRIBUTE * mesh->attribute_count;
    isosurf_allocator alloc = isosurf__allocator_resolve(&mesh->allocator);
    if (cap > sizeof small && !(js = isosurf__alloc(&alloc, cap)))
        return isosurf__fail(o->err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    size_t jlen = glb_json(mesh, bin, js, cap);
    isosurf_status st = glb_write_body(o, path, mesh, js, jlen, bin, empty);
    if (js != small)
        isosurf__free(&alloc, js);
    return st;
}

/* The header, the JSON chunk and the BIN chunk. */
static isosurf_status glb_write_body(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                     const char *js, size_t jlen, uint64_t bin, int empty)
{
    ISOSURF_RETURN_IF(jlen == 0, o->err, ISOSURF_ERR_IO, "%s: glTF header too long", path);
    size_t jpad = (4 - jlen % 4) % 4;
    uint64_t total = 12 + 8 + jlen + jpad + (empty ? 0 : 8 + bin); /* bin is a multiple of 4 */
    ISOSURF_RETURN_IF(total > UINT32_MAX, o->err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %llu bytes exceed the 4 GiB a GLB file can hold", path,
                      (unsigned long long)total);
    isosurf_status st = ISOSURF_OK;
    if (!st) st = isosurf_out_u32le(o, GLB_MAGIC);
    if (!st) st = isosurf_out_u32le(o, 2);
    if (!st) st = isosurf_out_u32le(o, (uint32_t)total);
    if (!st) st = isosurf_out_u32le(o, (uint32_t)(jlen + jpad));
    if (!st) st = isosurf_out_u32le(o, GLB_CHUNK_JSON);
    if (!st) st = isosurf__out_write(o, js, jlen);
    if (!st) st = isosurf__out_write(o, "   ", jpad);
    if (empty || st)
        return st;
    if (!st) st = isosurf_out_u32le(o, (uint32_t)bin);
    if (!st) st = isosurf_out_u32le(o, GLB_CHUNK_BIN);
    if (!st) st = isosurf__out_le32(o, mesh->positions, 3 * mesh->vertex_count);
    if (!st && mesh->normals)
        st = isosurf__out_le32(o, mesh->normals, 3 * mesh->vertex_count);
    if (!st) st = isosurf__out_le32(o, mesh->indices, 3 * mesh->triangle_count);
    for (size_t i = 0; i < mesh->attribute_count && !st; i++)
        st = isosurf__out_le32(o, mesh->attributes[i].values,
                               (size_t)mesh->attributes[i].components * mesh->vertex_count);
    return st;
}
