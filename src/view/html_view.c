/*
 * html_view.c - isosurf_write_html_view: one self-contained HTML page that
 * shows a mesh in the browser (issue 10).
 *
 * The page is the template src/view/viewer.html with its @NAME@ fields
 * filled: the title, a small JSON object about the mesh, the base64 of the
 * positions, normals and indices (little-endian 32-bit words), and the
 * viewer script src/view/viewer.js. Both files are compiled in as C arrays
 * by src/view/embed.cmake, so nothing is read at run time. The page goes
 * through an atomic file: a failed write leaves nothing behind.
 */
#include "base64.h"
#include "index_check.h"
#include "view_page.h"

#include <math.h>
#include <string.h>

/* view_assets.c, generated at build time (embed.cmake). */
extern const unsigned char isosurf__view_template[];
extern const size_t isosurf__view_template_size;
extern const unsigned char isosurf__view_script[];
extern const size_t isosurf__view_script_size;

/* V8 (Chromium) strings hold at most 2^29 - 24 characters, and each buffer
 * is one string in the page: 16 base64 characters per vertex or triangle. */
#define MAX_ITEMS ((size_t)33554430)

static const char *const view_names[] = {"iso", "front", "side", "top"};

isosurf_status isosurf__view_html_text(isosurf_atomic_file *f, const char *s, isosurf_error *err)
{
    for (; *s; s++) {
        const char *entity = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;"
                           : *s == '"' ? "&quot;" : *s == '\'' ? "&#39;" : NULL;
        isosurf_status st = entity ? isosurf__atomic_write(f, entity, strlen(entity), err)
                                   : isosurf__atomic_write(f, s, 1, err);
        if (st)
            return st;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__view_json_string(isosurf_atomic_file *f, const char *s,
                                        isosurf_error *err)
{
    isosurf_status st = isosurf__atomic_write(f, "\"", 1, err);
    for (; !st && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            st = isosurf__atomic_printf(f, err, "\\%c", c);
        else if (c < 0x20 || c == '<' || c == '>' || c == '&' || c == 0x7f)
            st = isosurf__atomic_printf(f, err, "\\u%04x", c);
        else
            st = isosurf__atomic_write(f, s, 1, err);
    }
    return st ? st : isosurf__atomic_write(f, "\"", 1, err);
}

static isosurf_status write_mesh_info(isosurf_atomic_file *f, const isosurf_mesh *mesh,
                                      const isosurf_html_view_options *o, const char *title,
                                      isosurf_error *err)
{
    isosurf_status st = isosurf__atomic_write(f, "{\"name\": ", 9, err);
    if (!st)
        st = isosurf__view_json_string(f, title, err);
    if (!st)
        st = isosurf__atomic_printf(
            f, err, ", \"vertices\": %zu, \"triangles\": %zu, \"normals\": %s, "
                    "\"color\": \"%s\", \"view\": \"%s\"}",
            mesh->vertex_count, mesh->triangle_count, mesh->normals ? "true" : "false",
            o->color == ISOSURF_COLOR_NORMAL  ? "normal"
            : o->color == ISOSURF_COLOR_LABEL ? "label"
                                              : "plain",
            view_names[o->view]);
    return st;
}

/* The colour of each triangle's label behind it (isosurf_label_color), one
 * word per triangle: r | g << 8 | b << 16 | 255 << 24. In chunks of 3,072
 * words (a multiple of 3 bytes: no padding but at the end). */
static isosurf_status write_label_colors(isosurf_atomic_file *f, const isosurf_mesh *mesh,
                                         const int32_t *labels, isosurf_error *err)
{
    uint32_t chunk[3072];
    isosurf_status st = ISOSURF_OK;
    for (size_t t0 = 0; !st && t0 < mesh->triangle_count; t0 += 3072) {
        size_t n = mesh->triangle_count - t0 < 3072 ? mesh->triangle_count - t0 : 3072;
        for (size_t i = 0; i < n; i++) {
            uint8_t rgb[3];
            isosurf_label_color(labels[2 * (t0 + i) + 1], rgb);
            chunk[i] = (uint32_t)rgb[0] | (uint32_t)rgb[1] << 8 | (uint32_t)rgb[2] << 16 |
                       (uint32_t)255 << 24;
        }
        st = isosurf__base64_write_words(f, chunk, n, err);
    }
    return st;
}

/* What a mesh page's fields are filled from. */
typedef struct mesh_page {
    const isosurf_mesh *mesh;
    const isosurf_html_view_options *options;
    const char *title;
} mesh_page;

/* Writes the value of the field `name` (the text between two '@'). */
static isosurf_status write_field(isosurf_atomic_file *f, const char *name, size_t len, void *user,
                                  int *known, isosurf_error *err)
{
    const mesh_page *p = user;
    const isosurf_mesh *mesh = p->mesh;
#define IS(field) (len == sizeof field - 1 && memcmp(name, field, len) == 0)
    if (IS("TITLE"))
        return isosurf__view_html_text(f, p->title, err);
    if (IS("VERSION"))
        return isosurf__view_html_text(f, isosurf_version(), err);
    if (IS("MESH_INFO"))
        return write_mesh_info(f, mesh, p->options, p->title, err);
    if (IS("POSITIONS"))
        return isosurf__base64_write_words(f, mesh->positions, 3 * mesh->vertex_count, err);
    if (IS("NORMALS"))
        return mesh->normals
                   ? isosurf__base64_write_words(f, mesh->normals, 3 * mesh->vertex_count, err)
                   : ISOSURF_OK;
    if (IS("INDICES"))
        return isosurf__base64_write_words(f, mesh->indices, 3 * mesh->triangle_count, err);
    if (IS("COLORS")) { /* only in a page coloured by label: other pages stay as they were */
        if (p->options->color != ISOSURF_COLOR_LABEL)
            return ISOSURF_OK;
        static const char open_tag[] =
            "\n<script type=\"application/octet-stream\" id=\"isosurf-colors\">";
        isosurf_status st = isosurf__atomic_write(f, open_tag, sizeof open_tag - 1, err);
        if (!st)
            st = write_label_colors(f, mesh, p->options->triangle_labels, err);
        return st ? st : isosurf__atomic_write(f, "</script>", 9, err);
    }
    if (IS("VIEWER_JS"))
        return isosurf__atomic_write(f, isosurf__view_script, isosurf__view_script_size, err);
#undef IS
    *known = 0;
    return ISOSURF_OK;
}

static isosurf_status check_mesh(const char *path, const isosurf_mesh *mesh, isosurf_error *err)
{
    ISOSURF_RETURN_IF(mesh->vertex_count > MAX_ITEMS || mesh->triangle_count > MAX_ITEMS, err,
                      ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu vertices and %zu triangles are too many for a browser page (at "
                      "most %zu each); decimate the mesh first (isosurf process --decimate)",
                      path, mesh->vertex_count, mesh->triangle_count, MAX_ITEMS);
    isosurf_status valid = isosurf__check_indices(mesh, ISOSURF_ERR_INVALID_ARGUMENT, path, err);
    if (valid != ISOSURF_OK)
        return valid;
    for (size_t i = 0; i < 3 * mesh->vertex_count; i++)
        ISOSURF_RETURN_IF(!isfinite(mesh->positions[i]), err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: vertex %zu has a non-finite coordinate", path, i / 3);
    return ISOSURF_OK;
}

isosurf_status isosurf_write_html_view(const char *path, const isosurf_mesh *mesh,
                                       const isosurf_html_view_options *options,
                                       isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL, err);
    ISOSURF_REQUIRE(mesh != NULL, err);
    ISOSURF_REQUIRE(mesh->positions != NULL || mesh->vertex_count == 0, err);
    ISOSURF_REQUIRE(mesh->indices != NULL || mesh->triangle_count == 0, err);
    isosurf_html_view_options o = {0};
    if (options)
        o = *options;
    ISOSURF_RETURN_IF(o.view < ISOSURF_VIEW_ISO || o.view > ISOSURF_VIEW_TOP, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: the page starts from one view (iso, front, side or top), not view %d",
                      path, (int)o.view);
    ISOSURF_RETURN_IF(o.color != ISOSURF_COLOR_PLAIN && o.color != ISOSURF_COLOR_NORMAL &&
                          o.color != ISOSURF_COLOR_LABEL,
                      err, ISOSURF_ERR_INVALID_ARGUMENT, "%s: unknown colour mode %d", path,
                      (int)o.color);
    ISOSURF_RETURN_IF(o.color == ISOSURF_COLOR_LABEL && !o.triangle_labels &&
                          mesh->triangle_count,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: colouring by label needs the triangles' label pairs", path);
    isosurf_status st = check_mesh(path, mesh, err);
    if (st)
        return st;
    const char *title = o.title ? o.title : "mesh";

    mesh_page page = {mesh, &o, title};
    return isosurf__view_write_page(path, isosurf__view_template, isosurf__view_template_size,
                                    write_field, &page, err);
}

isosurf_status isosurf__view_write_page(const char *path, const unsigned char *page_template,
                                        size_t size, isosurf__view_field_fn field, void *user,
                                        isosurf_error *err)
{
    isosurf_status st;
    isosurf_atomic_file f;
    if ((st = isosurf__atomic_open(&f, path, 0, err)) != ISOSURF_OK)
        return st;
    /* Copy the template, replacing each @NAME@ (a name of capitals and '_'). */
    const char *t = (const char *)page_template, *end = t + size;
    while (!st && t < end) {
        const char *at = memchr(t, '@', (size_t)(end - t));
        if (!at) {
            st = isosurf__atomic_write(&f, t, (size_t)(end - t), err);
            break;
        }
        const char *name = at + 1, *close = name;
        while (close < end && ((*close >= 'A' && *close <= 'Z') || *close == '_'))
            close++;
        st = isosurf__atomic_write(&f, t, (size_t)(at - t), err);
        if (st)
            break;
        if (close < end && *close == '@' && close > name) {
            int known = 1;
            size_t len = (size_t)(close - name);
            st = field(&f, name, len, user, &known, err);
            if (!st && !known) { /* not a field: the text is written as it is */
                st = isosurf__atomic_write(&f, at, len + 2, err);
            }
            t = close + 1;
        } else {
            st = isosurf__atomic_write(&f, "@", 1, err);
            t = at + 1;
        }
    }
    if (st) {
        isosurf__atomic_abort(&f);
        return st;
    }
    return isosurf__atomic_commit(&f, err);
}
