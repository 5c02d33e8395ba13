/* check_report.c - a mesh report as `isosurf check` and `extract --check`
 * print it: the JSON keys and the one-line summary. Also compiled into
 * isosurf-mpi (its --check prints the same), so it needs only json.c and
 * the library. */
#include <stdio.h>

#include "cli.h"

/* The keys of a report, inside an object the caller opened. */
void cli_json_report_fields(cli_json *j, const isosurf_mesh_report *r)
{
    cli_json_kv_uint(j, "vertices", r->vertices);
    cli_json_kv_uint(j, "unreferenced_vertices", r->unreferenced_vertices);
    cli_json_kv_uint(j, "triangles", r->triangles);
    cli_json_kv_uint(j, "edges", r->edges);
    cli_json_kv_uint(j, "boundary_edges", r->boundary_edges);
    cli_json_kv_uint(j, "nonmanifold_edges", r->nonmanifold_edges);
    cli_json_kv_uint(j, "nonmanifold_vertices", r->nonmanifold_vertices);
    cli_json_kv_uint(j, "components", r->components);
    /* An empty mesh is neither closed nor oriented (the library's report
     * says both, vacuously). */
    cli_json_kv_bool(j, "oriented", r->oriented && r->triangles > 0);
    cli_json_kv_bool(j, "closed", r->closed && r->triangles > 0);
    cli_json_kv_int(j, "euler", r->euler);
    cli_json_key(j, "genus");
    if (r->genus < 0 || r->triangles == 0)
        cli_json_null(j);
    else
        cli_json_int(j, r->genus);
    cli_json_kv_uint(j, "degenerate_triangles", r->degenerate_triangles);
    cli_json_kv_double(j, "area", r->area);
    cli_json_kv_double(j, "volume", r->volume);
    cli_json_key(j, "bbox");
    cli_json_begin_object(j);
    cli_json_kv_double3(j, "min", r->bbox_min);
    cli_json_kv_double3(j, "max", r->bbox_max);
    cli_json_end_object(j);
}

void cli_json_report(cli_json *j, const isosurf_mesh_report *r)
{
    cli_json_begin_object(j);
    cli_json_report_fields(j, r);
    cli_json_end_object(j);
}

static int is_manifold(const isosurf_mesh_report *r)
{
    return r->nonmanifold_edges == 0 && r->nonmanifold_vertices == 0;
}

void cli_print_report_line(FILE *fp, const isosurf_mesh_report *r)
{
    if (r->triangles == 0) {
        fprintf(fp, "check: empty mesh (no triangles, %zu vertices)\n", r->vertices);
        return;
    }
    fprintf(fp, "check: %s, %s, %s; %zu component%s, euler %lld", r->closed ? "closed" : "open",
            is_manifold(r) ? "manifold" : "non-manifold",
            r->oriented ? "oriented" : "not oriented", r->components,
            r->components == 1 ? "" : "s", r->euler);
    if (r->genus >= 0)
        fprintf(fp, ", genus %lld", r->genus);
    fprintf(fp, "; area %.6g, volume %.6g", r->area, r->volume);
    if (r->degenerate_triangles)
        fprintf(fp, "; %zu degenerate triangles", r->degenerate_triangles);
    fputc('\n', fp);
}

