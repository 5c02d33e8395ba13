/*
 * msh.c - Gmsh .msh files of version 4.1, ascii or binary (the Gmsh
 * reference manual, "MSH file format"):
 *   $MeshFormat  4.1 file-type data-size (binary: an int 1 for the byte order)
 *   $Nodes       blocks of node tags and x y z (parametric u v w skipped)
 *   $Elements    blocks of one element type: tag and node tags per element;
 *                tetrahedra (4), hexahedra (5), prisms (6) and pyramids (7)
 *                become cells (a prism reordered to VTK's wedge: its (0, 1, 2)
 *                winds the other way), points, lines, triangles and
 *                quadrangles are skipped, other types UNSUPPORTED
 *   $NodeData    a point array per view (string tag 0, its name; a later
 *                step of the same view gets " step N"), NaN at nodes it
 *                does not list; $ElementData the same per cell
 * Other sections ($PhysicalNames, $Entities, ...) are skipped to their
 * $End line. Node and element tags may be sparse: they map to indices
 * through a table of the largest tag + 1 entries, so that tag must stay
 * below 16 times the count plus 2^20 (else UNSUPPORTED).
 */
#include "ugrid_cursor.h"
#include "text_tokens.h"
#include "text_values.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct msh_reader {
    ugrid_cursor c;
    int binary, size_t_bytes;
    isosurf_unstructured_data *out;
    const isosurf_allocator *a;
    int64_t *node_index; /* by node tag: point index, or -1 */
    size_t node_tags;    /* entries of node_index */
    int64_t *cell_index; /* by element tag: cell index, or -1 */
    size_t cell_tags;
} msh_reader;

/* An unsigned count (size_t in binary, of data-size bytes) or a plain
 * int (4 bytes in binary). */
static isosurf_status number(msh_reader *r, int is_int, int64_t *v, const char *what,
                             isosurf_error *err)
{
    if (!r->binary)
        return isosurf__ucur_int(&r->c, v, what, err);
    double d;
    ugrid_type t = is_int ? UG_I32 : r->size_t_bytes == 8 ? UG_U64 : UG_U32;
    isosurf_status st = isosurf__ucur_values(&r->c, 1, t, 1, &d, what, err);
    *v = (int64_t)d;
    return st;
}

static isosurf_status real(msh_reader *r, double *v, const char *what, isosurf_error *err)
{
    return isosurf__ucur_values(&r->c, r->binary, UG_F64, 1, v, what, err);
}

/* Expects "$End<name>" next (after a binary block's newline). */
static isosurf_status end_of(msh_reader *r, const char *name, isosurf_error *err)
{
    char word[64], want[64];
    snprintf(want, sizeof want, "$End%s", name);
    isosurf_status st = isosurf__ucur_word(&r->c, word, sizeof word, want, err);
    ISOSURF_RETURN_IF(!st && strcmp(word, want) != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: expected %s, found '%s'", r->c.path, want, word);
    return st;
}

static isosurf_status tag_table(msh_reader *r, int64_t max_tag, size_t count, int64_t **table,
                                size_t *entries, const char *what, isosurf_error *err)
{
    ISOSURF_RETURN_IF(max_tag < 0 || (uint64_t)max_tag > 16 * (uint64_t)count + (1u << 20), err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: %s: the largest tag %lld is too sparse for %zu entries", r->c.path, what,
                      (long long)max_tag, count);
    *entries = (size_t)max_tag + 1;
    *table = isosurf__alloc(r->a, *entries * sizeof(int64_t));
    ISOSURF_RETURN_IF(!*table, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->c.path);
    for (size_t i = 0; i < *entries; i++)
        (*table)[i] = -1;
    return ISOSURF_OK;
}

static isosurf_status nodes(msh_reader *r, isosurf_error *err)
{
    isosurf_unstructured_data *d = r->out;
    int64_t blocks, count, min_tag, max_tag;
    isosurf_status st;
    if ((st = number(r, 0, &blocks, "$Nodes", err)) || (st = number(r, 0, &count, "$Nodes", err)) ||
        (st = number(r, 0, &min_tag, "$Nodes", err)) ||
        (st = number(r, 0, &max_tag, "$Nodes", err)))
        return st;
    ISOSURF_RETURN_IF(d->points || count < 0 || (uint64_t)count > r->c.n, err, ISOSURF_ERR_FORMAT,
                      "%s: $Nodes: %lld nodes (a second $Nodes, or more than the file holds)",
                      r->c.path, (long long)count);
    if ((st = tag_table(r, max_tag, (size_t)count, &r->node_index, &r->node_tags, "$Nodes", err)))
        return st;
    d->points = isosurf__alloc(r->a, (3 * (size_t)count + 1) * sizeof(double));
    ISOSURF_RETURN_IF(!d->points, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", r->c.path);
    size_t at = 0;
    for (int64_t b = 0; b < blocks; b++) {
        int64_t dim, entity, parametric, n;
        if ((st = number(r, 1, &dim, "a $Nodes block", err)) ||
            (st = number(r, 1, &entity, "a $Nodes block", err)) ||
            (st = number(r, 1, &parametric, "a $Nodes block", err)) ||
            (st = number(r, 0, &n, "a $Nodes block", err)))
            return st;
        ISOSURF_RETURN_IF(n < 0 || (uint64_t)n > (uint64_t)count - at, err, ISOSURF_ERR_FORMAT,
                          "%s: $Nodes: block %lld has %lld nodes, more than the %lld declared",
                          r->c.path, (long long)b, (long long)n, (long long)count);
        for (int64_t i = 0; i < n; i++) {
            int64_t tag;
            if ((st = number(r, 0, &tag, "a node tag", err)))
                return st;
            ISOSURF_RETURN_IF(tag < 0 || (uint64_t)tag >= r->node_tags || r->node_index[tag] >= 0,
                              err, ISOSURF_ERR_FORMAT,
                              "%s: $Nodes: node tag %lld is out of range or repeated", r->c.path,
                              (long long)tag);
            r->node_index[tag] = (int64_t)(at + (size_t)i);
        }
        int extra = parametric ? (int)(dim > 0 ? dim : 0) : 0;
        for (int64_t i = 0; i < n; i++) {
            for (int k = 0; k < 3; k++)
                if ((st = real(r, &d->points[3 * (at + (size_t)i) + (size_t)k], "a node's x y z",
                               err)))
                    return st;
            for (int k = 0; k < extra; k++) {
                double skip;
                if ((st = real(r, &skip, "a node's parameters", err)))
                    return st;
            }
        }
        at += (size_t)n;
    }
    ISOSURF_RETURN_IF(at != (size_t)count, err, ISOSURF_ERR_FORMAT,
                      "%s: $Nodes: %zu nodes in the blocks, %lld declared", r->c.path, at,
                      (long long)count);
    d->grid.point_count = at;
    return end_of(r, "Nodes", err);
}

/* Nodes of Gmsh's element types 1..31; 0: unknown here. */
static int element_nodes(int64_t type)
{
    static const int n[32] = {0, 2,  3,  4,  4, 8,  6,  5,  3,  6,  9, 10, 27, 18, 14, 1,
                              8, 20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5,  6,  20, 28, 35};
    return type >= 1 && type < 32 ? n[type] : 0;
}

static isosurf_status elements(msh_reader *r, isosurf_error *err)
{
    isosurf_unstructured_data *d = r->out;
    int64_t blocks, count, min_tag, max_tag;
    isosurf_status st;
    if ((st = number(r, 0, &blocks, "$Elements", err)) ||
        (st = number(r, 0, &count, "$Elements", err)) ||
        (st = number(r, 0, &min_tag, "$Elements", err)) ||
        (st = number(r, 0, &max_tag, "$Elements", err)))
        return st;
    ISOSURF_RETURN_IF(!r->node_index || d->offsets || count < 0 || (uint64_t)count > r->c.n, err,
                      ISOSURF_ERR_FORMAT,
                      "%s: $Elements: %lld elements (before $Nodes, a second $Elements, or more "
                      "than the file holds)",
                      r->c.path, (long long)count);
    if ((st =
             tag_table(r, max_tag, (size_t)count, &r->cell_index, &r->cell_tags, "$Elements", err)))
        return st;
    size_t cells = (size_t)count;
    d->offsets = isosurf__alloc(r->a, (cells + 1) * sizeof(int64_t));
    d->cell_types = isosurf__alloc(r->a, cells + 1);
    d->connectivity = isosurf__alloc(r->a, (8 * cells + 1) * sizeof(int64_t));
    ISOSURF_RETURN_IF(!d->offsets || !d->cell_types || !d->connectivity, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: out of memory for %zu elements", r->c.path, cells);
    d->offsets[0] = 0;
    size_t c = 0, k = 0, seen = 0;
    for (int64_t b = 0; b < blocks; b++) {
        int64_t dim, entity, type, n;
        if ((st = number(r, 1, &dim, "an $Elements block", err)) ||
            (st = number(r, 1, &entity, "an $Elements block", err)) ||
            (st = number(r, 1, &type, "an $Elements block", err)) ||
            (st = number(r, 0, &n, "an $Elements block", err)))
            return st;
        int nodes_per = element_nodes(type);
        ISOSURF_RETURN_IF(!nodes_per, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: $Elements: element type %lld is not supported", r->c.path,
                          (long long)type);
        static const uint8_t vtk_type[8] = {0,
                                            0,
                                            0,
                                            0,
                                            ISOSURF_CELL_TETRA,
                                            ISOSURF_CELL_HEXAHEDRON,
                                            ISOSURF_CELL_WEDGE,
                                            ISOSURF_CELL_PYRAMID};
        int keep = type >= 4 && type <= 7;
        ISOSURF_RETURN_IF(!keep && dim == 3, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: $Elements: element type %lld (a %d-node volume element) is not "
                          "supported: only linear tetrahedra, hexahedra, prisms and pyramids "
                          "are",
                          r->c.path, (long long)type, nodes_per);
        ISOSURF_RETURN_IF(n < 0 || (uint64_t)n > (uint64_t)count - seen, err, ISOSURF_ERR_FORMAT,
                          "%s: $Elements: block %lld has %lld elements, more than the %lld "
                          "declared",
                          r->c.path, (long long)b, (long long)n, (long long)count);
        seen += (size_t)n;
        for (int64_t e = 0; e < n; e++) {
            int64_t tag, node[8];
            if ((st = number(r, 0, &tag, "an element tag", err)))
                return st;
            for (int q = 0; q < nodes_per; q++) {
                int64_t t;
                if ((st = number(r, 0, &t, "an element's node tag", err)))
                    return st;
                if (!keep)
                    continue;
                ISOSURF_RETURN_IF(t < 0 || (uint64_t)t >= r->node_tags || r->node_index[t] < 0, err,
                                  ISOSURF_ERR_FORMAT,
                                  "%s: $Elements: element %lld names node %lld, which $Nodes "
                                  "does not have",
                                  r->c.path, (long long)tag, (long long)t);
                node[q] = r->node_index[t];
            }
            if (!keep)
                continue;
            ISOSURF_RETURN_IF(tag < 0 || (uint64_t)tag >= r->cell_tags || r->cell_index[tag] >= 0,
                              err, ISOSURF_ERR_FORMAT,
                              "%s: $Elements: element tag %lld is out of range or repeated",
                              r->c.path, (long long)tag);
            r->cell_index[tag] = (int64_t)c;
            static const int prism_to_wedge[6] = {0, 2, 1, 3, 5, 4};
            for (int q = 0; q < nodes_per; q++)
                d->connectivity[k++] = type == 6 ? node[prism_to_wedge[q]] : node[q];
            d->cell_types[c] = vtk_type[type];
            d->offsets[++c] = (int64_t)k;
        }
    }
    d->grid.cell_count = c;
    return end_of(r, "Elements", err);
}

/* $NodeData or $ElementData: one view at one step. */
static isosurf_status data(msh_reader *r, int cell, isosurf_error *err)
{
    const char *what = cell ? "$ElementData" : "$NodeData";
    ISOSURF_RETURN_IF(cell ? !r->cell_index : !r->node_index, err, ISOSURF_ERR_FORMAT,
                      "%s: %s before %s", r->c.path, what, cell ? "$Elements" : "$Nodes");
    int64_t n, v;
    char name[128] = "";
    isosurf_status st;
    /* the tags are text in both file types */
    if ((st = isosurf__ucur_int(&r->c, &n, what, err)))
        return st;
    for (int64_t i = 0; i < n; i++) {
        const char *p = r->c.data + r->c.pos;
        while (r->c.pos < r->c.n && isosurf_is_space((unsigned char)*p))
            p = r->c.data + ++r->c.pos;
        const char *q = p;
        if (*p == '"') {
            const char *e = memchr(p + 1, '"', r->c.n - r->c.pos - 1);
            ISOSURF_RETURN_IF(!e, err, ISOSURF_ERR_FORMAT, "%s: %s: an unterminated string tag",
                              r->c.path, what);
            q = e + 1;
            if (i == 0)
                isosurf__text_trim_copy(name, sizeof name, p + 1, (size_t)(e - p - 1));
        } else {
            while (q < r->c.data + r->c.n && !isosurf_is_space((unsigned char)*q))
                q++;
            if (i == 0)
                isosurf__text_trim_copy(name, sizeof name, p, (size_t)(q - p));
        }
        r->c.pos = (size_t)(q - r->c.data);
    }
    double skip;
    if ((st = isosurf__ucur_int(&r->c, &n, what, err)))
        return st;
    for (int64_t i = 0; i < n; i++)
        if ((st = isosurf__ucur_real(&r->c, &skip, what, err)))
            return st;
    int64_t ints[4] = {0, 1, 0, 0};
    if ((st = isosurf__ucur_int(&r->c, &n, what, err)))
        return st;
    for (int64_t i = 0; i < n; i++)
        if ((st = isosurf__ucur_int(&r->c, i < 4 ? &ints[i] : &v, what, err)))
            return st;
    int64_t step = ints[0], comps = ints[1], entries = ints[2];
    ISOSURF_RETURN_IF(comps < 1 || comps > 9 || entries < 0, err, ISOSURF_ERR_FORMAT,
                      "%s: %s '%s': %lld components, %lld entries", r->c.path, what, name,
                      (long long)comps, (long long)entries);
    if (r->binary)
        isosurf__ucur_next_line(&r->c);
    isosurf_unstructured_data *d = r->out;
    char full[128];
    snprintf(full, sizeof full, "%s", name[0] ? name : "data");
    if (isosurf_unstructured_find_array(d, full)) {
        char stepped[128];
        snprintf(stepped, sizeof stepped, "%.100s step %lld", full, (long long)step);
        memcpy(full, stepped, sizeof full);
    }
    size_t tuples = cell ? d->grid.cell_count : d->grid.point_count;
    isosurf_unstructured_array *A = isosurf__ugrid_add_array(d, full, (size_t)comps, tuples, cell);
    ISOSURF_RETURN_IF(!A, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for '%s'", r->c.path,
                      full);
    for (size_t i = 0; i < tuples * (size_t)comps; i++)
        A->data[i] = NAN;
    const int64_t *index = cell ? r->cell_index : r->node_index;
    size_t tags = cell ? r->cell_tags : r->node_tags;
    for (int64_t e = 0; e < entries; e++) {
        int64_t tag;
        double t;
        if (r->binary) {
            if ((st = isosurf__ucur_values(&r->c, 1, UG_I32, 1, &t, what, err)))
                return st;
            tag = (int64_t)t;
        } else if ((st = isosurf__ucur_int(&r->c, &tag, what, err))) {
            return st;
        }
        int64_t at = tag >= 0 && (uint64_t)tag < tags ? index[tag] : -1;
        for (int64_t q = 0; q < comps; q++) {
            if ((st = real(r, &t, what, err)))
                return st;
            if (at >= 0)
                A->data[(size_t)at * (size_t)comps + (size_t)q] = t;
        }
        /* a tag of no kept node or element (a triangle's data, say) is dropped */
    }
    return end_of(r, cell ? "ElementData" : "NodeData", err);
}

/* Skips an unknown section to its $End line. */
static isosurf_status skip_section(msh_reader *r, const char *name, isosurf_error *err)
{
    char want[80];
    snprintf(want, sizeof want, "\n$End%s", name + 1);
    const char *at = NULL;
    size_t len = strlen(want);
    for (size_t p = r->c.pos; p + len <= r->c.n; p++)
        if (r->c.data[p] == '\n' && memcmp(r->c.data + p, want, len) == 0) {
            at = r->c.data + p;
            break;
        }
    ISOSURF_RETURN_IF(!at, err, ISOSURF_ERR_FORMAT, "%s: section %s has no %s", r->c.path, name,
                      want + 1);
    r->c.pos = (size_t)(at - r->c.data) + len;
    return ISOSURF_OK;
}

static isosurf_status header(msh_reader *r, isosurf_error *err)
{
    char word[64];
    double version;
    int64_t type, size;
    isosurf_status st;
    if ((st = isosurf__ucur_word(&r->c, word, sizeof word, "$MeshFormat", err)))
        return st;
    ISOSURF_RETURN_IF(strcmp(word, "$MeshFormat") != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: not a Gmsh file (no $MeshFormat)", r->c.path);
    if ((st = isosurf__ucur_real(&r->c, &version, "the version", err)) ||
        (st = isosurf__ucur_int(&r->c, &type, "the file type", err)) ||
        (st = isosurf__ucur_int(&r->c, &size, "the data size", err)))
        return st;
    ISOSURF_RETURN_IF(version < 4.1 || version >= 5, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: $MeshFormat version %g: only 4.1 is read (gmsh -format msh41)",
                      r->c.path, version);
    ISOSURF_RETURN_IF((type != 0 && type != 1) || (size != 4 && size != 8), err, ISOSURF_ERR_FORMAT,
                      "%s: $MeshFormat: file type %lld, data size %lld", r->c.path, (long long)type,
                      (long long)size);
    r->binary = (int)type;
    r->size_t_bytes = (int)size;
    if (r->binary) {
        isosurf__ucur_next_line(&r->c);
        ISOSURF_RETURN_IF(r->c.n - r->c.pos < 4, err, ISOSURF_ERR_FORMAT,
                          "%s: $MeshFormat: the byte order word is missing", r->c.path);
        unsigned char b[4];
        memcpy(b, r->c.data + r->c.pos, 4);
        r->c.big_endian = b[3] == 1;
        ISOSURF_RETURN_IF(
            !(b[0] == 1 && !b[1] && !b[2] && !b[3]) && !(b[3] == 1 && !b[0] && !b[1] && !b[2]), err,
            ISOSURF_ERR_FORMAT, "%s: $MeshFormat: the byte order word is not 1", r->c.path);
        r->c.pos += 4;
    }
    return end_of(r, "MeshFormat", err);
}

isosurf_status isosurf__msh_read(const char *path, isosurf_unstructured_data *out,
                                 isosurf_error *err)
{
    msh_reader r;
    memset(&r, 0, sizeof r);
    r.out = out;
    r.a = &out->allocator;
    isosurf_status st = isosurf__ucur_open(&r.c, path, r.a, err);
    if (st)
        return st;
    st = header(&r, err);
    while (!st) {
        char word[64];
        const char *tok;
        size_t len, at = r.c.pos;
        if (!isosurf__ucur_token(&r.c, &tok, &len))
            break;
        r.c.pos = at;
        if ((st = isosurf__ucur_word(&r.c, word, sizeof word, "a section", err)))
            break;
        if (r.binary && (strcmp(word, "$Nodes") == 0 || strcmp(word, "$Elements") == 0))
            isosurf__ucur_next_line(&r.c);
        if (strcmp(word, "$Nodes") == 0)
            st = nodes(&r, err);
        else if (strcmp(word, "$Elements") == 0)
            st = elements(&r, err);
        else if (strcmp(word, "$NodeData") == 0)
            st = data(&r, 0, err);
        else if (strcmp(word, "$ElementData") == 0)
            st = data(&r, 1, err);
        else if (word[0] == '$')
            st = skip_section(&r, word, err);
        else
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: '%s' where a section should start",
                               path, word);
    }
    if (!st && (!out->points || !out->offsets))
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: the file lacks %s", path,
                           !out->points ? "$Nodes" : "$Elements");
    isosurf__free(r.a, r.node_index);
    isosurf__free(r.a, r.cell_index);
    isosurf__free(r.a, (void *)r.c.data);
    return st;
}
