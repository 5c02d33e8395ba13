/*
 * main.c - `mpirun -n N isosurf-mpi extract INPUT -o OUT.ply ...`: the
 * grid's layers split along z over the ranks (isosurf_mpi_layers), each
 * rank reading only its planes and the halo its method needs
 * (isosurf_part_planes, isosurf_read_volume_planes) or generating them,
 * extracting its part (isosurf_extract_part), mapping it to the world as
 * `isosurf extract` does, and all writing one PLY file in parallel as they
 * extract (isosurf_mpi_extract_ply): the bytes `isosurf extract` writes.
 *
 * Exit codes as `isosurf extract`: 0, 1 (bad input or a failure on any
 * rank: every rank exits 1, rank 0 prints one message naming the file and
 * the failing rank), 2 (usage, before anything is read). Every stage ends
 * in isosurf_mpi_agree, so no rank waits for one that failed.
 */
#include "cli.h" /* tools/isosurf: the check report's line and JSON (check_report.c) */
#include "isosurf_mpi.h"
#include "mpi_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

typedef struct rank_report {
    unsigned long long z0, z1, vertices, triangles, peak_bytes;
    double seconds;
} rank_report;

typedef struct mpi_run {
    MPI_Comm comm;
    int rank, size;
    isosurf_volume_data planes; /* this rank's planes (none for an empty part) */
    size_t dims[3];             /* the whole grid's */
    isosurf_part part;
    double level;
    size_t counts[2]; /* this rank's vertices and triangles */
    int space;
    isosurf_mpi_placement placed;
    const char *level_source; /* "option", "field" or "otsu", as isosurf extract */
    isosurf_mesh mesh;        /* this rank's part, kept for --check */
    isosurf_mesh_report report;
    double t0, t_check;
} mpi_run;

static unsigned long long peak_bytes(void)
{
    struct rusage u;
    if (getrusage(RUSAGE_SELF, &u) != 0)
        return 0;
    return (unsigned long long)u.ru_maxrss * 1024ull; /* Linux: KiB */
}

/* Agrees on a stage; on failure rank 0 prints the one message. */
static int agree(mpi_run *r, const mpi_extract_args *a, isosurf_status st, isosurf_error *err)
{
    if (isosurf_mpi_agree(r->comm, st, err, NULL) == ISOSURF_OK)
        return 0;
    if (r->rank == 0) { /* the message starts "rank R: " (isosurf_mpi_agree) */
        const char *msg = err->message;
        if (strstr(msg, a->input) || strstr(msg, a->out))
            fprintf(stderr, "isosurf-mpi: %s\n", msg);
        else
            fprintf(stderr, "isosurf-mpi: %s: %s\n", a->input, msg);
    }
    return MPI_CLI_FAIL;
}

/* The whole grid's dims, from the generator's size or the file's header. */
static isosurf_status grid_dims(mpi_run *r, const mpi_extract_args *a, isosurf_error *err)
{
    if (a->is_gen) {
        r->dims[0] = r->dims[1] = r->dims[2] = a->n;
        return ISOSURF_OK;
    }
    isosurf_volume_data header;
    isosurf_status st = isosurf_read_volume_planes(a->input, &a->read, 0, 0, r->dims, &header, err);
    isosurf_volume_data_free(&header);
    return st;
}

/* This rank's planes: its layers and the halo. */
static isosurf_status read_planes(mpi_run *r, const mpi_extract_args *a, isosurf_error *err)
{
    isosurf_mpi_layers(r->dims[2], r->rank, r->size, &r->part.z0, &r->part.z1);
    r->part.nz = r->dims[2];
    size_t p0, p1;
    isosurf_status st = isosurf_part_planes(a->method, &r->part, &p0, &p1, err);
    if (st != ISOSURF_OK)
        return st;
    r->part.view_z = p0;
    if (a->is_gen) {
        if (p0 == p1) { /* no layers: only the geometry, for the world map */
            st = isosurf_field_generate_planes(a->kind, a->n, a->seed, 0, 1, &r->planes, NULL, err);
            r->part.view_z = 0;
            return st;
        }
        return isosurf_field_generate_planes(a->kind, a->n, a->seed, p0, p1, &r->planes, NULL, err);
    }
    isosurf_read_options ro = a->read;
    ro.flags |= ISOSURF_READ_MAP;
    size_t dims[3];
    return isosurf_read_volume_planes(a->input, &ro, p0, p1, dims, &r->planes, err);
}

/* The level: -l's, the field's, or the whole volume's Otsu level. */
static isosurf_status pick_level(mpi_run *r, const mpi_extract_args *a, isosurf_error *err)
{
    if (a->have_level || a->is_gen) {
        r->level = a->have_level ? a->level : isosurf_field_get_info(a->kind)->level;
        r->level_source = a->have_level ? "option" : "field";
        return ISOSURF_OK;
    }
    r->level_source = "otsu";
    const isosurf_volume *v = r->part.z0 < r->part.z1 ? &r->planes.view : NULL;
    isosurf_status st = mpi_cli_otsu_level(r->comm, v, r->part.view_z, r->part.z0, r->part.z1,
                                           r->dims[2], &r->level, err);
    if (st == ISOSURF_OK && r->rank == 0 && !a->quiet && !a->json)
        fprintf(stderr, "isosurf-mpi: level not given; using Otsu level %.6g\n", r->level);
    return st;
}

/* dc and mdc on gen:box and gen:csg take the exact field's Hermite data,
 * as `isosurf extract` does (its inputs.c). */
static double exact_field(void *user, const double p[3], double gradient[3])
{
    const mpi_extract_args *a = user;
    double f;
    if (isosurf_field_eval(a->kind, a->seed, p, &f, gradient, NULL) != ISOSURF_OK)
        return NAN; /* the library then keeps the sampled Hermite data */
    return f;
}

/* Extracts this rank's part and writes it into the one file as it goes
 * (isosurf_mpi_extract_ply), mapped to the world as `isosurf extract` maps
 * its mesh (PLY: LPS unless told; --space index: not at all). */
static isosurf_status extract_write(mpi_run *r, const mpi_extract_args *a, isosurf_error *err)
{
    isosurf_extract_options o = {0};
    o.method = a->method;
    o.threads = a->threads;
    o.flags = a->flags;
    /* What the limit leaves after the rank's planes, as `isosurf extract`
     * counts its volume. */
    if (a->max_memory)
        o.max_memory =
            a->max_memory > r->planes.data_size ? a->max_memory - r->planes.data_size : 1;
    o.dc.threshold = a->dc_threshold;
    o.dc.clamp = a->dc_clamp;
    o.interp = a->interp;
    int dual = a->method == ISOSURF_METHOD_DC || a->method == ISOSURF_METHOD_MDC;
    if (dual && a->is_gen && (a->kind == ISOSURF_FIELD_BOX || a->kind == ISOSURF_FIELD_CSG)) {
        o.dc.field = exact_field;
        o.dc.field_user = (void *)a;
    }
    isosurf_world_map map;
    isosurf_status st = ISOSURF_OK;
    if (!a->space_index) {
        isosurf_space target = a->convention ? a->convention : ISOSURF_SPACE_LPS;
        st = isosurf_world_map_init(&map, &r->planes, target, err);
    }
    if ((st = isosurf_mpi_agree(r->comm, st, err, NULL)) != ISOSURF_OK)
        return st;
    r->space = a->space_index ? 0 : map.space;
    const isosurf_volume *view = r->part.z0 < r->part.z1 ? &r->planes.view : NULL;
    return isosurf_mpi_extract_ply(r->comm, view, r->level, &o, &r->part,
                                   a->space_index ? NULL : &map, a->out, a->write_flags, &r->placed,
                                   r->counts, a->check ? &r->mesh : NULL, err);
}

static void print_json(const mpi_run *r, const mpi_extract_args *a, const rank_report *all,
                       double total)
{
    printf("{\"input\": \"%s\", \"dims\": [%zu, %zu, %zu], \"level\": %.17g, "
           "\"level_source\": \"%s\", \"method\": \"%s\", "
           "\"ranks_count\": %d, \"threads\": %d, \"normals\": %s, \"space\": \"%s\", "
           "\"vertices\": %zu, \"triangles\": %zu, \"output\": \"%s\", \"format\": \"ply\", "
           "\"seconds\": {\"total\": %.6f",
           a->input, r->dims[0], r->dims[1], r->dims[2], r->level, r->level_source,
           isosurf_method_name(a->method), r->size, a->threads,
           (a->flags & ISOSURF_EXTRACT_NO_NORMALS) ? "false" : "true",
           a->space_index ? "index" : isosurf_space_name((isosurf_space)r->space),
           r->placed.vertices, r->placed.triangles, a->out, total);
    if (a->check) {
        printf(", \"check\": %.6f}, \"check\": ", r->t_check);
        cli_json j;
        cli_json_init(&j, stdout);
        cli_json_report(&j, &r->report);
        printf(", \"ranks\": [");
    } else {
        printf("}, \"ranks\": [");
    }
    for (int i = 0; i < r->size; i++)
        printf("%s{\"rank\": %d, \"layers\": [%llu, %llu], \"vertices\": %llu, \"triangles\": "
               "%llu, \"peak_bytes\": %llu, \"seconds\": %.6f}",
               i ? ", " : "", i, all[i].z0, all[i].z1, all[i].vertices, all[i].triangles,
               all[i].peak_bytes, all[i].seconds);
    printf("]}\n");
}

/* Rank 0 reports what every rank did (MPI_Gather of their reports). */
static void report(mpi_run *r, const mpi_extract_args *a)
{
    double total = MPI_Wtime() - r->t0;
    rank_report mine = {r->part.z0, r->part.z1, r->counts[0], r->counts[1], peak_bytes(), total};
    rank_report *all = r->rank == 0 ? calloc((size_t)r->size, sizeof *all) : NULL;
    MPI_Gather(&mine, (int)sizeof mine, MPI_BYTE, all, (int)sizeof mine, MPI_BYTE, 0, r->comm);
    if (r->rank != 0)
        return;
    if (all && a->json)
        print_json(r, a, all, total);
    else if (!a->quiet)
        fprintf(stderr,
                "isosurf-mpi: %s -> %s: %zu vertices, %zu triangles (level %.6g, %s, %d ranks x "
                "%d thread%s); %.3f s\n",
                a->input, a->out, r->placed.vertices, r->placed.triangles, r->level,
                isosurf_method_name(a->method), r->size, a->threads, a->threads == 1 ? "" : "s",
                total);
    if (a->check && !a->json)
        cli_print_report_line(stdout, &r->report);
    free(all);
}

static int run(mpi_run *r, const mpi_extract_args *a)
{
    isosurf_error err = {0};
    int rc;
    if ((rc = agree(r, a, grid_dims(r, a, &err), &err)) != 0 ||
        (rc = agree(r, a, read_planes(r, a, &err), &err)) != 0 ||
        (rc = agree(r, a, pick_level(r, a, &err), &err)) != 0 ||
        (rc = agree(r, a, extract_write(r, a, &err), &err)) != 0)
        return rc;
    isosurf_volume_data_free(&r->planes);
    if (a->check) {
        double t = MPI_Wtime();
        rc = agree(r, a, isosurf_mpi_check(r->comm, &r->mesh, &r->report, &err), &err);
        r->t_check = MPI_Wtime() - t;
        isosurf_mesh_free(&r->mesh);
        if (rc)
            return rc;
    }
    report(r, a);
    return MPI_CLI_OK;
}

int main(int argc, char **argv)
{
    /* The part's records are written from the extraction's threads, one
     * at a time (isosurf_mpi_extract_ply). */
    int provided;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
    mpi_run r;
    memset(&r, 0, sizeof r);
    r.comm = MPI_COMM_WORLD;
    r.t0 = MPI_Wtime();
    MPI_Comm_rank(r.comm, &r.rank);
    MPI_Comm_size(r.comm, &r.size);
    int rc;
    if (argc < 2 || strcmp(argv[1], "extract") != 0) {
        if (r.rank == 0) {
            if (argc >= 2 && strcmp(argv[1], "--help") != 0 && strcmp(argv[1], "-h") != 0)
                fprintf(stderr, "isosurf-mpi: unknown command '%s'\n", argv[1]);
            mpi_cli_usage(argc >= 2 ? stdout : stderr);
        }
        rc = argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)
                 ? MPI_CLI_OK
                 : MPI_CLI_USAGE;
    } else {
        mpi_extract_args a;
        rc = mpi_cli_parse(&a, argc - 1, argv + 1, r.rank == 0);
        if (rc < 0)
            rc = run(&r, &a);
    }
    isosurf_volume_data_free(&r.planes);
    isosurf_mesh_free(&r.mesh);
    fflush(stdout);
    MPI_Finalize();
    return rc;
}
