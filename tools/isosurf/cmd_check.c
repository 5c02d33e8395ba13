/* cmd_check.c - `isosurf check MESH [--json] [--self-intersections]`:
 * topology and measures of a mesh file, optionally the pairs of triangles
 * that cross (the report's line and JSON keys: check_report.c). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "progress.h"

static void json_self_intersections(cli_json *j, const isosurf_self_intersection_report *s,
                                    double seconds)
{
    cli_json_kv_uint(j, "self_intersections", s->count);
    if (s->capped) /* a lower bound: see isosurf_self_intersection_report */
        cli_json_kv_bool(j, "self_intersections_capped", 1);
    cli_json_key(j, "self_intersection_examples");
    cli_json_begin_array(j);
    for (size_t i = 0; i < s->example_count; i++) {
        cli_json_begin_array(j);
        cli_json_uint(j, s->examples[i][0]);
        cli_json_uint(j, s->examples[i][1]);
        cli_json_end_array(j);
    }
    cli_json_end_array(j);
    cli_json_kv_double(j, "self_intersection_seconds", seconds);
}

static void print_self_intersections(const isosurf_self_intersection_report *s, double seconds)
{
    printf("%-22s %s%zu (%.3f s)\n", "self-intersections", s->capped ? "at least " : "", s->count,
           seconds);
    if (s->capped)
        printf("%-22s %s\n", "", "(the scan stopped where triangles pile up: docs/cli.md)");
    for (size_t i = 0; i < s->example_count; i++)
        printf("%-22s triangles %u and %u\n", i == 0 ? "  e.g." : "", (unsigned)s->examples[i][0],
               (unsigned)s->examples[i][1]);
}

static void print_table(const char *path, const isosurf_mesh_report *r)
{
    printf("%-22s %s\n", "mesh", path);
    printf("%-22s %zu\n", "vertices", r->vertices);
    printf("%-22s %zu\n", "unreferenced vertices", r->unreferenced_vertices);
    printf("%-22s %zu\n", "triangles", r->triangles);
    printf("%-22s %zu\n", "edges", r->edges);
    printf("%-22s %zu\n", "boundary edges", r->boundary_edges);
    printf("%-22s %zu\n", "non-manifold edges", r->nonmanifold_edges);
    printf("%-22s %zu\n", "non-manifold vertices", r->nonmanifold_vertices);
    printf("%-22s %zu\n", "components", r->components);
    printf("%-22s %zu\n", "degenerate triangles", r->degenerate_triangles);
    int empty = r->triangles == 0; /* neither closed nor oriented */
    printf("%-22s %s\n", "oriented", r->oriented && !empty ? "yes" : empty ? "no (empty)" : "no");
    printf("%-22s %s\n", "closed", r->closed && !empty ? "yes" : empty ? "no (empty)" : "no");
    printf("%-22s %lld\n", "euler characteristic", r->euler);
    if (empty)
        printf("%-22s %s\n", "genus", "n/a (empty)");
    else if (r->genus >= 0)
        printf("%-22s %lld\n", "genus", r->genus);
    else
        printf("%-22s %s\n", "genus", "n/a (not closed, oriented and manifold)");
    printf("%-22s %.9g\n", "area", r->area);
    printf("%-22s %.9g\n", "volume", r->volume);
    printf("%-22s [%.9g, %.9g, %.9g] .. [%.9g, %.9g, %.9g]\n", "bounding box", r->bbox_min[0],
           r->bbox_min[1], r->bbox_min[2], r->bbox_max[0], r->bbox_max[1], r->bbox_max[2]);
}

typedef struct check_args {
    const char *mesh;
    int json;
    int self_intersections;
} check_args;

static const cli_option check_options[] = {
    CLI_OPT_SET("--json", NULL, check_args, json),
    CLI_OPT_SET("--self-intersections", NULL, check_args, self_intersections),
};

/* Returns -1 to go on, else the exit code. */
static int parse_args(check_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "check", argc, argv);
    memset(c, 0, sizeof *c);
    cli_option_table table = CLI_OPTION_TABLE(check_options, c);
    int rc = cli_parse_command(&a, "MESH", &c->mesh, &table, 1);
    if (rc >= 0)
        return rc;
    if (!c->mesh)
        return cli_usage_error("check", "missing MESH");
    return -1;
}

int cli_cmd_check(int argc, char **argv)
{
    check_args c;
    int rc = parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    isosurf_mesh mesh;
    memset(&mesh, 0, sizeof mesh);
    isosurf_error err = {0};
    cli_progress progress;
    cli_progress_stage(&progress, "reading", !c.json);
    isosurf_status st = isosurf_read_mesh(c.mesh, ISOSURF_MESH_FORMAT_AUTO, NULL, &mesh, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(c.mesh, &err);
    isosurf_mesh_report report;
    memset(&report, 0, sizeof report);
    cli_progress_stage(&progress, "checking", !c.json);
    st = isosurf_mesh_check(&mesh, &report, NULL, &err);
    cli_progress_finish(&progress);
    isosurf_self_intersection_report si;
    memset(&si, 0, sizeof si);
    double t0 = cli_now();
    if (st == ISOSURF_OK && c.self_intersections) {
        cli_progress_stage(&progress, "self-intersections", !c.json);
        isosurf_self_intersection_options so = {0};
        so.progress = cli_progress_callback;
        so.progress_user = &progress;
        st = isosurf_mesh_self_intersections_with(&mesh, &so, &si, &err);
        cli_progress_finish(&progress);
    }
    double si_seconds = cli_now() - t0;
    isosurf_mesh_free(&mesh);
    if (st != ISOSURF_OK)
        return cli_fail_error(c.mesh, &err);
    if (c.json) {
        cli_json j;
        cli_json_init(&j, stdout);
        cli_json_begin_object(&j);
        cli_json_report_fields(&j, &report);
        if (c.self_intersections)
            json_self_intersections(&j, &si, si_seconds);
        cli_json_end_object(&j);
        cli_json_finish(&j);
    } else {
        print_table(c.mesh, &report);
        if (c.self_intersections)
            print_self_intersections(&si, si_seconds);
    }
    return cli_finish_stdout(CLI_OK);
}
