/*
 * report.c - isosurf-mpi's --check output: the line and the JSON object
 * `isosurf extract --check` prints (tools/isosurf/cmd_check.c), with the
 * same keys and values (numbers to 17 significant digits, so a parser
 * reads back the same doubles).
 */
#include "mpi_cli.h"

#include <math.h>

void mpi_cli_print_check(FILE *fp, const isosurf_mesh_report *r)
{
    int manifold = r->nonmanifold_edges == 0 && r->nonmanifold_vertices == 0;
    fprintf(fp, "check: %s, %s, %s; %zu component%s, euler %lld", r->closed ? "closed" : "open",
            manifold ? "manifold" : "non-manifold", r->oriented ? "oriented" : "not oriented",
            r->components, r->components == 1 ? "" : "s", r->euler);
    if (r->genus >= 0)
        fprintf(fp, ", genus %lld", r->genus);
    fprintf(fp, "; area %.6g, volume %.6g", r->area, r->volume);
    if (r->degenerate_triangles)
        fprintf(fp, "; %zu degenerate triangles", r->degenerate_triangles);
    fputc('\n', fp);
}

static void json_number(FILE *fp, double x)
{
    if (isfinite(x))
        fprintf(fp, "%.17g", x);
    else
        fputs("null", fp);
}

void mpi_cli_json_check(FILE *fp, const isosurf_mesh_report *r)
{
    fprintf(fp,
            "{\"vertices\": %zu, \"unreferenced_vertices\": %zu, \"triangles\": %zu, "
            "\"edges\": %zu, \"boundary_edges\": %zu, \"nonmanifold_edges\": %zu, "
            "\"nonmanifold_vertices\": %zu, \"components\": %zu, \"oriented\": %s, "
            "\"closed\": %s, \"euler\": %lld, \"genus\": ",
            r->vertices, r->unreferenced_vertices, r->triangles, r->edges, r->boundary_edges,
            r->nonmanifold_edges, r->nonmanifold_vertices, r->components,
            r->oriented ? "true" : "false", r->closed ? "true" : "false", r->euler);
    if (r->genus < 0)
        fputs("null", fp);
    else
        fprintf(fp, "%lld", r->genus);
    fprintf(fp, ", \"degenerate_triangles\": %zu, \"area\": ", r->degenerate_triangles);
    json_number(fp, r->area);
    fputs(", \"volume\": ", fp);
    json_number(fp, r->volume);
    fputs(", \"bbox\": {\"min\": [", fp);
    for (int a = 0; a < 3; a++) {
        fputs(a ? ", " : "", fp);
        json_number(fp, r->bbox_min[a]);
    }
    fputs("], \"max\": [", fp);
    for (int a = 0; a < 3; a++) {
        fputs(a ? ", " : "", fp);
        json_number(fp, r->bbox_max[a]);
    }
    fputs("]}}", fp);
}
