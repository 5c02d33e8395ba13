/* cmd_process.c - `isosurf process IN -o OUT [steps]`: read a mesh file,
 * run the mesh processing steps (mesh_steps.c), optionally check, write.
 * What the input holds besides the geometry goes through too: its SPACE
 * tag (RAS/LPS), a label mesh's label_front/label_back and its vertex
 * colours (mesh_carry.c), or a note says what was dropped and why. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "mesh_steps.h"
#include "progress.h"

typedef struct process_args {
    const char *input, *out;
    unsigned write_flags; /* --ascii, --no-sync: ISOSURF_WRITE_* */
    int check, json, quiet, normals, no_normals;
    int threads;
    isosurf_mesh_format format;
    cli_mesh_steps steps;
} process_args;

static int parse_threads(void *target, cli_args *a, const char *v)
{
    process_args *c = target;
    return cli_parse_threads(a, v, &c->threads);
}

static const cli_option process_options[] = {
    CLI_OPT_BITS("--ascii", NULL, process_args, write_flags, ISOSURF_WRITE_ASCII),
    CLI_OPT_SET("--check", NULL, process_args, check),
    CLI_OPT_SET("--json", NULL, process_args, json),
    CLI_OPT_QUIET(process_args),
    CLI_OPT_SET("--normals", NULL, process_args, normals),
    CLI_OPT_SET("--no-normals", NULL, process_args, no_normals),
    CLI_OPT_BITS("--no-sync", NULL, process_args, write_flags, ISOSURF_WRITE_NO_SYNC),
    CLI_OPT_OUTPUT(process_args),
    CLI_OPT_VALUE("--threads", NULL, parse_threads),
};

/* Returns -1 to go on, else the exit code. */
static int parse_args(process_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "process", argc, argv);
    memset(c, 0, sizeof *c);
    cli_option_table tables[] = {CLI_OPTION_TABLE(process_options, c),
                                 cli_mesh_steps_option_table(&c->steps)};
    int rc = cli_parse_command(&a, "IN", &c->input, tables, sizeof tables / sizeof tables[0]);
    if (rc >= 0)
        return rc;
    if (!c->input)
        return cli_usage_error("process", "missing IN");
    if (!c->out)
        return cli_usage_error("process", "missing -o OUT");
    if (c->normals && c->no_normals)
        return cli_usage_error("process", "--normals and --no-normals exclude each other");
    if (cli_mesh_steps_check(&c->steps, "process", 0))
        return CLI_USAGE;
    return cli_mesh_output_format("process", c->out, &c->format) ? CLI_USAGE : -1;
}

typedef struct process_run {
    isosurf_label_mesh input; /* the mesh and, from a label mesh's PLY, its pairs */
    cli_carry carry;
    int labels_written, attributes_written;
    isosurf_mesh mesh;
    isosurf_mesh_report report;
    cli_mesh_steps_result steps;
    double t_read, t_check, t_write, t_total;
} process_run;

static void print_json(const process_args *c, const process_run *r)
{
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    cli_json_kv_string(&j, "input", c->input);
    cli_json_kv_string(&j, "output", c->out);
    cli_json_kv_uint(&j, "vertices", r->mesh.vertex_count);
    cli_json_kv_uint(&j, "triangles", r->mesh.triangle_count);
    cli_json_kv_bool(&j, "normals", r->mesh.normals != NULL && !c->no_normals);
    if (r->mesh.space)
        cli_json_kv_string(&j, "space", isosurf_space_name(r->mesh.space));
    cli_carry_json(&j, &r->carry, r->labels_written, r->attributes_written,
                   isosurf_mesh_format_name(c->format));
    cli_json_key(&j, "process");
    cli_mesh_steps_json(&j, &c->steps, &r->steps, &r->mesh);
    cli_json_key(&j, "seconds");
    cli_json_begin_object(&j);
    cli_json_kv_double(&j, "read", r->t_read);
    cli_json_kv_double(&j, "process", r->steps.seconds);
    if (c->check)
        cli_json_kv_double(&j, "check", r->t_check);
    cli_json_kv_double(&j, "write", r->t_write);
    cli_json_kv_double(&j, "total", r->t_total);
    cli_json_end_object(&j);
    if (c->check) {
        cli_json_key(&j, "check");
        cli_json_report(&j, &r->report);
    }
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

static int run(const process_args *c, process_run *r)
{
    double t0 = cli_now();
    isosurf_error err = {0};
    int show = !c->quiet && !c->json;
    cli_progress progress;
    cli_progress_stage(&progress, "reading", show);
    isosurf_status st = isosurf_read_label_mesh(c->input, NULL, &r->input, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(c->input, &err);
    r->mesh = r->input.mesh; /* r->mesh owns the geometry from here */
    memset(&r->input.mesh, 0, sizeof r->input.mesh);
    r->carry.labels = r->input.triangle_labels;
    r->carry.had_labels = r->carry.labels != NULL;
    r->carry.had_attributes = r->mesh.attribute_count > 0;
    r->t_read = cli_now() - t0;
    int rc = cli_mesh_steps_run_carry(&c->steps, c->input, 0, c->threads, &r->mesh, &r->carry,
                                      &r->steps);
    if (rc)
        return rc;
    cli_mesh_steps_warn(c->quiet, &c->steps, &r->steps);
    if (c->normals && isosurf_mesh_compute_normals(&r->mesh, c->threads, NULL, &err))
        return cli_fail_error(c->input, &err);
    if (c->check) {
        double tc = cli_now();
        cli_progress_stage(&progress, "checking", show);
        st = isosurf_mesh_check(&r->mesh, &r->report, NULL, &err);
        cli_progress_finish(&progress);
        if (st != ISOSURF_OK)
            return cli_fail_error(c->input, &err);
        r->t_check = cli_now() - tc;
    }
    double tw = cli_now();
    unsigned flags = c->write_flags;
    /* --no-normals: write a view without them (the mesh still frees them). */
    isosurf_mesh view = r->mesh;
    if (c->no_normals)
        view.normals = NULL;
    isosurf_mesh_format fmt = c->format ? c->format : isosurf_mesh_format_from_path(c->out);
    r->labels_written = r->carry.labels && (fmt == ISOSURF_MESH_FORMAT_PLY ||
                                            fmt == ISOSURF_MESH_FORMAT_VTP);
    r->attributes_written = view.attribute_count && fmt == ISOSURF_MESH_FORMAT_PLY;
    if (!r->attributes_written) { /* what the note says is dropped is not written */
        view.attributes = NULL;
        view.attribute_count = 0;
    }
    cli_progress_stage(&progress, "writing", show);
    if (r->carry.labels) {
        isosurf_label_mesh lm;
        memset(&lm, 0, sizeof lm);
        lm.mesh = view;
        lm.triangle_labels = r->carry.labels;
        st = isosurf_write_label_mesh(c->out, &lm, c->format, flags, &err);
    } else {
        st = isosurf_write_mesh(c->out, &view, c->format, flags, &err);
    }
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(c->out, &err);
    r->t_write = cli_now() - tw;
    r->t_total = cli_now() - t0;
    cli_carry_note(c->quiet, &r->carry, r->labels_written, r->attributes_written,
                   isosurf_mesh_format_name(fmt));
    if (c->json) {
        print_json(c, r);
        return CLI_OK;
    }
    cli_mesh_steps_note(c->quiet, &c->steps, &r->steps, &r->mesh);
    char check[32] = "";
    if (c->check)
        snprintf(check, sizeof check, ", check %.3f", r->t_check);
    cli_note(c->quiet, "%s -> %s: %zu vertices, %zu triangles; %.3f s (read %.3f, process %.3f%s, "
             "write %.3f)", c->input, c->out, r->mesh.vertex_count, r->mesh.triangle_count,
             r->t_total, r->t_read, r->steps.seconds, check, r->t_write);
    if (c->check)
        cli_print_report_line(stdout, &r->report);
    return CLI_OK;
}

int cli_cmd_process(int argc, char **argv)
{
    process_args c;
    int rc = parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    c.steps.progress = !c.quiet && !c.json;
    process_run r;
    memset(&r, 0, sizeof r);
    rc = run(&c, &r);
    isosurf_mesh_free(&r.mesh);
    isosurf_label_mesh_free(&r.input);
    cli_carry_free(&r.carry);
    return cli_finish_stdout(rc);
}
