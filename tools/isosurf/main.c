/*
 * main.c - the isosurf command-line tool: command dispatch, help and
 * version. The commands live in cmd_*.c; the tool uses only isosurf.h.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "inputs.h"
#include "memory_limit.h"
#include "mesh_steps.h"
#include "outputs.h"
#include "world_opts.h"

typedef struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
    const char *usage; /* printed after "usage: isosurf " */
    const char *details;
    int input_options; /* 1: append cli_input_help */
} cli_command;

static const cli_command commands[] = {
    {"extract", cli_cmd_extract, "extract an isosurface from a volume into a mesh file",
     "extract INPUT -o OUT [-l LEVEL[,LEVEL...]] [-m METHOD] [--threads N] [--no-normals]\n"
     "               [--invert] [--spacing SX,SY,SZ] [--ascii] [--no-sync] [--check] [--json]\n"
     "               [--quiet] [--max-memory SIZE] [--cap] [--roi X0:X1,Y0:Y1,Z0:Z1] [--step N]\n"
     "               [--space world|index] [--world-convention lps|ras]\n"
     "               [--preview OUT.png [--size WxH] [--view V] [--color C]]\n"
     "               [--view-html PAGE.html]\n"
     "               [sn: --relax N] [dc, mdc: --dc-clamp --dc-threshold T]\n"
     "               [dc: --adaptive TOL] [--interp linear|cubic]\n"
     "               [--presmooth SIGMA] [--fill-holes]\n"
     "               [label maps: --labels [--labels-only L1,L2,...] [--split-labels]\n"
     "                [--background N] [--relax N]]\n"
     "               [raw: --dims NX,NY,NZ --type T [--endian little|big] [--offset BYTES]]\n"
     "               [mesh processing: --smooth taubin|laplacian[:N] --smooth-bound D[vox]\n"
     "                --weld TOL --orient --min-component-triangles N --largest-component\n"
     "                --decimate RATIO --decimate-error D --decimate-boundary]\n",
     "  -o, --output OUT     the mesh file; its format from the extension: .stl .obj .ply\n"
     "                       .off .vtk (read back too), .glb .vtp .gii (written only)\n"
     "  -l, --level LEVEL    the isovalue; inside is f >= LEVEL. Default: the field's\n"
     "                       natural level for gen: inputs, the level a NRRD written\n"
     "                       by `isosurf field` stores, else the Otsu level of a\n"
     "                       256-bin histogram over [min, max]. Several levels (up to\n"
     "                       64, comma-separated) write one file per level, OUT with\n"
     "                       -LEVEL before its extension (bone.ply: bone-80.ply, ...;\n"
     "                       a negative level's minus is an m: bone-m300.ply), from\n"
     "                       one load and one volume index; --json then gives a\n"
     "                       \"levels\" array (level, vertices, triangles, output, ...)\n"
     CLI_WORLD_HELP
     "  --preview OUT.png    also draw the mesh into a PNG (see `isosurf help render`;\n"
     "                       --size, --view and --color apply)\n"
     "  --view-html PAGE.html also write the mesh into a page that shows it in a browser\n"
     "                       (see `isosurf help view`; --view and --color apply)\n"
     "  --labels             INPUT is a label map (integer samples): one welded mesh of\n"
     "                       every interface, each label's own surface closed and\n"
     "                       manifold, neighbours sharing their triangles; .ply and\n"
     "                       .vtp store each triangle's label_front and label_back\n"
     "                       (the label outside and inside its normal), other formats\n"
     "                       the geometry only. --check --json adds a \"labels\" array\n"
     "                       (label, triangles, closed, nonmanifold_edges, ...)\n"
     "  --labels-only LIST   only these labels (the others count as background)\n"
     "  --split-labels       one closed file per label, OUT with -LABEL before its\n"
     "                       extension (brain.ply: brain-7.ply, ...)\n"
     "  --background N       the label that is no object (default 0)\n"
     "  --cap                mc, mc33: close the surface where it leaves the grid\n"
     "                       (caps on the grid's faces), so the mesh is watertight\n"
     "  --cell-to-point      an unstructured grid's (.vtu, .vtk, .msh) cell array named\n"
     "                       by --var, averaged to the points\n"
     "  --attribute NAME[,...]  unstructured grids: point arrays interpolated onto\n"
     "                       the surface, kept by .ply, .vtp and .glb (NAME:magnitude:\n"
     "                       a vector's length)\n"
     "  --attribute-volume FILE[:NAME]  volumes: a second volume of the same grid\n"
     "                       sampled at the vertices, as attribute NAME (FILE's stem)\n"
     "  -m, --method METHOD  mc33 (the default): marching cubes with the topology of the\n"
     "                       trilinear interpolant in every cell; mc: classic marching\n"
     "                       cubes with a face-consistent table; sn: surface nets, one\n"
     "                       vertex per cell with a sign change; mt: marching\n"
     "                       tetrahedra, six per cell; dc: dual contouring, one vertex\n"
     "                       per cell at the QEF minimiser (keeps sharp edges and\n"
     "                       corners; exact Hermite data for gen:box and gen:csg);\n"
     "                       mdc: manifold dual contouring, one vertex per surface\n"
     "                       piece of a cell\n"
     "  --threads N          0 (the default): all cores; 1: serial. Output is identical\n"
     "                       for every N\n"
     "  --relax N            surface nets (-m sn) and --labels: N constrained relaxation\n"
     "                       iterations (0, the default: none)\n"
     "  --max-memory SIZE    fail with a message, before reading or extracting, when the\n"
     "                       samples plus the mesh and working memory would need more\n"
     "                       than SIZE (512M, 8G, ...; default: MemAvailable)\n"
     "  --dc-clamp           dual contouring (-m dc, mdc): keep every vertex in its cell\n"
     "  --dc-threshold T     dual contouring: drop QEF singular values below T times the\n"
     "                       largest, T in (0, 1] (default 0.1)\n"
     "  --adaptive TOL       dual contouring (-m dc only): an octree whose nodes merge\n"
     "                       into one vertex where their summed QEF residual is below\n"
     "                       TOL (world units squared) and the topology test allows\n"
     "  --interp linear|cubic where a crossed edge's vertex goes: linear (the default)\n"
     "                       between its two samples, or cubic: the root of the cubic\n"
     "                       through four samples along the grid line, normals from\n"
     "                       fourth-order differences (about h^4 instead of h^2 off\n"
     "                       the level set on smooth data; same triangles)\n"
     "  --presmooth SIGMA    blur the volume first: a Gaussian of SIGMA voxels (0..64],\n"
     "                       separable, edges reflected, as scipy.ndimage's\n"
     "                       gaussian_filter; the default level is then the blur's\n"
     "  --fill-holes         before extracting, fill the cavities at the level: outside\n"
     "                       samples no 6-connected path joins to the grid's border\n"
     "                       become inside (one level only)\n"
     "  --no-normals         write no vertex normals\n"
     "  --invert             inside is f < LEVEL (e.g. signed distance, negative inside)\n"
     "  --ascii              ASCII STL or PLY instead of binary (OBJ is always text)\n"
     "  --no-sync            do not wait for the disk: the output is renamed into place\n"
     "                       once the system has all of it (never partial if isosurf\n"
     "                       fails), without the fsync that keeps it through a power\n"
     "                       loss. For output that can be made again\n"
     "  --check              run the mesh check on the result and print it\n"
     "  --json               print one JSON object on stdout: input, dims, dtype, spacing,\n"
     "                       origin, level, level_source (option|field|file|otsu), method,\n"
     "                       relax, [dc: hermite (exact|samples), dc_clamp,\n"
     "                       dc_threshold, adaptive (dc; 0: uniform),] threads,\n"
     "                       space (index, LPS, RAS, other: oriented in no named\n"
     "                       convention, unknown: the file has no orientation),\n"
     "                       normals, invert, vertices,\n"
     "                       triangles, output, format,\n"
     "                       seconds {load, extract, [check,] write, total} and, with\n"
     "                       --check, check (the object `isosurf check --json` prints)\n"
     "  -q, --quiet          no summary, notes or progress bar on stderr (warnings stay)\n"
     "  A level outside the data range gives an empty mesh, a warning and exit 0.\n"
     "  With mesh processing options, --json adds process (as in `isosurf process`).\n"
     CLI_MESH_STEPS_HELP,
     1},
    {"info", cli_cmd_info, "describe a volume: layout, statistics, histogram, levels",
     "info INPUT [--json] [--spacing SX,SY,SZ] [raw: --dims NX,NY,NZ --type T ...]\n",
     "  --json               print one JSON object on stdout:\n"
     "                       input, format (generated|raw|nrrd|nifti|npy|metaimage|vtk|\n"
     "                       vti|tiff|null), dims,\n"
     "                       dtype, spacing, origin, space (RAS|LPS|other|unknown),\n"
     "                       direction (3 rows; column a: axis a's world vector; null\n"
     "                       when unknown), world_bbox {min, max} (the samples, in the\n"
     "                       file's convention), value_scale, value_offset,\n"
     "                       count (finite samples), nan_count, inf_count, min, max, mean\n"
     "                       (null without finite samples),\n"
     "                       histogram {lo, hi, bins: 64, counts: [64 counts over [lo, hi]]},\n"
     "                       suggested_levels {otsu1: [level], otsu2: [level, level]}\n"
     "                       (Otsu over a 256-bin histogram; otsu1 is extract's default;\n"
     "                       empty arrays when no level can be suggested)\n",
     1},
    {"check", cli_cmd_check, "check a mesh file: manifold, closed, oriented, Euler, genus",
     "check MESH [--json] [--self-intersections]\n",
     "  MESH is an .stl, .obj or .ply file (STL triangles are welded by exact position).\n"
     "  --self-intersections also count the pairs of triangles that intersect beyond\n"
     "                       what they share (CGAL's rule, exact), and print up to 8\n"
     "                       of them (the smallest pairs)\n"
     "  --json               print one JSON object on stdout: vertices,\n"
     "                       unreferenced_vertices, triangles, edges, boundary_edges,\n"
     "                       nonmanifold_edges, nonmanifold_vertices, components,\n"
     "                       oriented, closed, euler, genus (null unless closed, oriented\n"
     "                       and manifold), degenerate_triangles, area, volume,\n"
     "                       bbox {min: [x, y, z], max: [x, y, z]}; with\n"
     "                       --self-intersections also self_intersections (the count),\n"
     "                       self_intersection_examples [[a, b], ...] (triangle indices,\n"
     "                       a < b) and self_intersection_seconds\n",
     0},
    {"process", cli_cmd_process, "process a mesh file: weld, clean, orient, smooth, decimate",
     "process IN -o OUT [mesh processing options] [--threads N] [--normals|--no-normals]\n"
     "               [--ascii] [--no-sync] [--check] [--json] [--quiet]\n",
     "  IN, OUT              .stl .obj .ply .off .vtk files; OUT also .glb .vtp .gii (formats\n"
     "                       from the extensions)\n"
     "  --threads N          0 (the default): all cores; output is identical for every N\n"
     "  --normals            compute area-weighted normals (else kept only if IN has them)\n"
     "  --no-normals         write no normals\n"
     "  --ascii              ASCII STL or PLY\n"
     "  --no-sync            do not wait for the disk (see `isosurf help extract`)\n"
     "  --check              run the mesh check on the result and print it\n"
     "  --json               print one JSON object on stdout: input, output, vertices,\n"
     "                       triangles, normals, process {vertices_before, triangles_before,\n"
     "                       vertices, triangles, welded_vertices, degenerate_triangles,\n"
     "                       duplicate_triangles, removed_components, removed_triangles,\n"
     "                       flipped_triangles, nonorientable_components, smooth {method,\n"
     "                       iterations, bound} or null, decimate {ratio, max_error,\n"
     "                       boundary, target, reached, stopped: \"target\", \"no\n"
     "                       allowed collapse\" or \"max error\"} or null, seconds},\n"
     "                       seconds {read, process, write, total} and, with --check,\n"
     "                       check\n"
     "  -q, --quiet          no summary on stderr\n"
     CLI_MESH_STEPS_HELP,
     0},
    {"field", cli_cmd_field, "write a synthetic field as a volume file",
     "field NAME[:N] -o OUT [--seed S] [--gzip] [--quiet]\n",
     "  NAME: sphere torus gyroid metaballs saddle noise box csg; N^3 samples (2..2048,\n"
     "  default 64) over [-1, 1]^3.\n"
     "  -o, --output OUT     the volume file; format from the extension:\n"
     "                       .nrrd .nii .nii.gz .npy .mha .raw (raw: f32 samples only);\n"
     "                       a .nrrd stores the field's level (isosurf level:=L), which\n"
     "                       extract then takes as its default level\n"
     "  --seed S             seed for metaballs and noise (default 0)\n"
     "  --gzip               gzip-encoded .nrrd\n"
     "  -q, --quiet          no note on stderr\n",
     0},
    {"render", cli_cmd_render, "draw a mesh file into a PNG picture",
     "render MESH -o OUT.png [--size WxH] [--view iso|front|side|top|all]\n"
     "               [--color plain|normal|label]\n"
     "               [--quiet]\n",
     "  Orthographic, framed on the bounding box, Lambert shading with a headlight, 2x2\n"
     "  supersampling, white background; the same mesh gives the same bytes.\n"
     "  MESH                 an .stl, .obj or .ply file\n"
     "  -o, --output OUT.png the picture\n"
     "  --size WxH           image size in pixels (default 1024x768; 16..16384 each)\n"
     "  --view V             iso (default), front, side, top, or all (a 2x2 sheet)\n"
     "  --color C            plain (default), normal (the world normal as RGB) or label\n"
     "                       (each label its own colour, from a label map's PLY)\n"
     "  -q, --quiet          no note on stderr\n",
     0},
    {"view", cli_cmd_view, "write a mesh or a volume into an HTML page for a browser",
     "view MESH -o PAGE.html [--view iso|front|side|top] [--color plain|normal] [--quiet]\n"
     "  isosurf view VOLUME -o PAGE.html [-l LEVEL] [-m mc33|mc|sn] [--max-samples N]\n"
     "               [--roi X0:X1,Y0:Y1,Z0:Z1] [--step N] [--view V] [--quiet]\n"
     "               [raw: --dims NX,NY,NZ --type T ...]\n",
     "  One self-contained page (no server, no network): the mesh embedded, drawn with\n"
     "  WebGL, framed and shaded like `isosurf render`. Drag: orbit; wheel: zoom;\n"
     "  right- or shift-drag: pan; double-click or R: back to the first view.\n"
     "  MESH                 an .stl, .obj or .ply file\n"
     "  VOLUME               any input of extract: the page embeds the samples and the\n"
     "                       extractor compiled to WebAssembly, and re-extracts as its\n"
     "                       level slider moves (histogram, Otsu and CT levels marked,\n"
     "                       method choice, counts and time, PLY/GLB download)\n"
     "  -o, --output PAGE.html the page\n"
     "  -l, --level L        the first level (default: extract's default level)\n"
     "  -m, --method M       the first method: mc33 (default), mc or sn\n"
     "  --max-samples N      the most samples the page takes (default 33554432)\n"
     "  --view V             the first view: iso (default), front, side or top\n"
     "  --color C            plain (default) or normal (the world normal as RGB)\n"
     "  -q, --quiet          no note on stderr\n",
     0},
    {"bench", cli_cmd_bench, "time extraction in-process against a read+write floor",
     "bench INPUT [-l LEVEL] [-m METHOD] [--threads N] [--no-normals] [--runs N] [--index]\n"
     "               [--json] [raw: --dims NX,NY,NZ --type T [--endian little|big] [--offset BYTES]]\n",
     "  Loads INPUT once, then times isosurf_extract: `first` is the first extraction of\n"
     "  the process, `median` the median of --runs more (each frees its mesh). The floor\n"
     "  is one parallel read of every sample plus one write of a mesh-sized buffer, with\n"
     "  the same thread count: cold (first read, fresh pages) and warm (median of --runs).\n"
     "  -l, --level LEVEL    the isovalue (default as in extract: the field's level or Otsu)\n"
     "  -m, --method METHOD  mc33 (the default), mc, sn, mt, dc or mdc\n"
     "  --threads N          0 (the default): all cores; 1: serial\n"
     "  --no-normals         extract no vertex normals\n"
     "  --runs N             repeated extractions after the first (default 5, 1..100000)\n"
     "  --index              build a volume index once after loading (timed apart) and\n"
     "                       extract with it: blocks the level does not cross are skipped\n"
     "  --json               print one JSON object on stdout: input, dims, dtype, level,\n"
     "                       method, threads, normals, runs, vertices, triangles,\n"
     "                       mesh_bytes, load, first, median, seconds [each run],\n"
     "                       cells_per_second {first, median} (cells: (nx-1)(ny-1)(nz-1)),\n"
     "                       triangles_per_second {first, median}, peak_rss_mib (ru_maxrss),\n"
     "                       extract_rss_delta_mib (peak above the loaded input, or null),\n"
     "                       floor {read, write, total, cold_read, cold_write, cold_total},\n"
     "                       index {seconds, bytes} (with --index, else null),\n"
     "                       ratio_to_floor {first: first / cold_total, median: median / total}\n"
     "  Times are seconds on CLOCK_MONOTONIC. For warm repeated runs bench keeps freed\n"
     "  memory itself (mallopt: no mmap, no trim; what GLIBC_TUNABLES=glibc.malloc.\n"
     "  mmap_max=0:glibc.malloc.trim_threshold=68719476736 sets) unless GLIBC_TUNABLES is\n"
     "  set; JSON \"malloc\": \"mallopt\", \"GLIBC_TUNABLES\" or \"default\" says which.\n",
     1},
};

#define COMMAND_COUNT (sizeof commands / sizeof commands[0])

static const cli_command *find_command(const char *name)
{
    for (size_t i = 0; i < COMMAND_COUNT; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

static void print_overview(FILE *fp)
{
    fprintf(fp, "isosurf %s - isosurface extraction\n\nusage:\n", isosurf_version());
    for (size_t i = 0; i < COMMAND_COUNT; i++)
        fprintf(fp, "  isosurf %s", commands[i].usage);
    fputs("  isosurf help [COMMAND] | isosurf COMMAND --help | isosurf --version\n\n"
          "commands:\n", fp);
    for (size_t i = 0; i < COMMAND_COUNT; i++)
        fprintf(fp, "  %-9s %s\n", commands[i].name, commands[i].summary);
    fputs("\nINPUT is a volume file or gen:NAME[:N] (a synthetic field on an N^3 grid).\n"
          "Exit status: 0 success, 1 bad input or runtime failure, 2 usage error.\n", fp);
}

int cli_parse_command(cli_args *a, const char *what, const char **positional,
                      const cli_option_table *tables, size_t count)
{
    const char *arg;
    int is_opt;
    while ((arg = cli_args_next(a, &is_opt)) != NULL) {
        if (!is_opt) {
            if (*positional)
                return cli_usage_error(a->cmd, "one %s only (got '%s' and '%s')", what,
                                       *positional, arg);
            *positional = arg;
        } else if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            return cli_help(a->cmd, stdout);
        } else {
            int rc = cli_options_apply(tables, count, a, arg);
            if (rc == 1)
                rc = cli_options_apply_attached(tables, count, a);
            if (rc == 1) {
                const char *near = cli_options_closest(tables, count, arg);
                if (near)
                    return cli_usage_error(a->cmd, "unknown option '%s'; did you mean %s?", arg,
                                           near);
                return cli_usage_error(a->cmd, "unknown option '%s'", arg);
            }
            if (rc)
                return rc;
        }
    }
    return -1;
}

int cli_help(const char *cmd, FILE *fp)
{
    if (!cmd) {
        print_overview(fp);
        return CLI_OK;
    }
    const cli_command *c = find_command(cmd);
    if (!c)
        return cli_usage_error(NULL, "help: unknown command '%s'", cmd);
    fprintf(fp, "usage: isosurf %s\n%s\n%s", c->usage, c->summary, c->details);
    if (c->input_options)
        fprintf(fp, "\n%s", cli_input_help);
    return CLI_OK;
}

int cli_fail_error(const char *what, const isosurf_error *err)
{
    char buf[sizeof err->message + 512];
    const char *msg = err && err->message[0]
                          ? cli_outputs_final_names(err->message, buf, sizeof buf)
                          : isosurf_status_name(err ? err->status : 0);
    char what_buf[4096];
    if (what)
        what = cli_outputs_final_names(what, what_buf, sizeof what_buf);
    if (err && err->status == ISOSURF_ERR_NO_MEMORY && cli_memory_budget_refused(what ? what : "isosurf", msg))
        return CLI_FAIL;
    if (what && !strstr(msg, what))
        return cli_fail("%s: %s", what, msg);
    return cli_fail("%s", msg);
}

int cli_finish_stdout(int rc)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_fail("stdout: write error");
        return rc ? rc : CLI_FAIL;
    }
    return rc;
}

static int run_help(int argc, char **argv)
{
    if (argc > 2)
        return cli_usage_error(NULL, "help: one COMMAND at most");
    return cli_finish_stdout(cli_help(argc == 2 ? argv[1] : NULL, stdout));
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_overview(stderr);
        return CLI_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        printf("isosurf %s\n", isosurf_version());
        return cli_finish_stdout(CLI_OK);
    }
    if (strcmp(cmd, "help") == 0)
        return run_help(argc - 1, argv + 1);
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0)
        return cli_finish_stdout(cli_help(NULL, stdout));
    const cli_command *c = find_command(cmd);
    if (!c) {
        if (cmd[0] == '-')
            return cli_usage_error(NULL, "unknown option '%s'", cmd);
        const char *names[COMMAND_COUNT + 1];
        for (size_t i = 0; i < COMMAND_COUNT; i++)
            names[i] = commands[i].name;
        names[COMMAND_COUNT] = "help";
        const char *near = cli_closest_name(cmd, names, COMMAND_COUNT + 1);
        if (near)
            return cli_usage_error(NULL, "unknown command '%s'; did you mean %s?", cmd, near);
        return cli_usage_error(NULL, "unknown command '%s'", cmd);
    }
    /* Every file the command wrote goes into place now, or none does. */
    return cli_outputs_finish(c->run(argc - 1, argv + 1));
}

int cli_mesh_output_format(const char *cmd, const char *path, isosurf_mesh_format *format)
{
    *format = isosurf_mesh_format_from_path(path);
    if (*format != ISOSURF_MESH_FORMAT_AUTO)
        return 0;
    return cli_usage_error(cmd, "cannot tell the format of '%s' from its extension (.stl .obj "
                           ".ply .glb .vtp .gii .off .vtk)", path);
}
