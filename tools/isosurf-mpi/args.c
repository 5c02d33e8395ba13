/*
 * args.c - the options of `isosurf-mpi extract`: those of `isosurf
 * extract` that apply to one binary PLY written in parallel, spelled and
 * checked the same way. Every rank parses the same argv, so every rank
 * takes the same branch; only rank 0 prints.
 */
#include "mpi_cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int loud_errors = 1;

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

static int usage_error(const char *fmt, ...)
{
    if (loud_errors) {
        va_list ap;
        va_start(ap, fmt);
        fputs("isosurf-mpi: extract: ", stderr);
        vfprintf(stderr, fmt, ap);
        fputc('\n', stderr);
        va_end(ap);
    }
    return MPI_CLI_USAGE;
}

void mpi_cli_usage(FILE *fp)
{
    fputs("usage: mpirun -n N isosurf-mpi extract INPUT -o OUT.ply [options]\n"
          "  INPUT: a raw, NRRD (raw encoding), uncompressed NIfTI (.nii) or .npy file, whose\n"
          "         ranks each read their own planes, or gen:NAME[:N] (each rank generates its\n"
          "         planes)\n"
          "  -o, --output OUT.ply   binary PLY, the bytes `isosurf extract` writes\n"
          "  -l, --level L          the level (default: the field's for gen:, else the Otsu\n"
          "                         level of the whole volume, from the ranks' histograms)\n"
          "  -m, --method M         mc33 (default), mc, mt, sn, dc or mdc (no sn --relax,\n"
          "                         no dc --adaptive: they work on the whole mesh)\n"
          "  --dc-threshold X, --dc-clamp   dc and mdc\n"
          "  --interp linear|cubic  where a crossed edge's vertex goes (as isosurf extract)\n"
          "  --threads T            threads per rank (0: all cores)\n"
          "  --max-memory SIZE      per rank, its planes included (512M, 8G); 0: none\n"
          "  --check                the whole mesh's topology, area and volume (as `isosurf\n"
          "                         extract --check`), reduced from the ranks' parts\n"
          "  --no-normals, --invert, --no-sync, --json, --quiet (-q)\n"
          "  --space world|index, --world-convention lps|ras\n"
          "  --dims NX,NY,NZ --type T [--endian little|big] [--offset BYTES]   raw files\n"
          "  --seed S               gen: seed\n",
          fp);
}

static int parse_ull(const char *v, unsigned long long max, unsigned long long *out)
{
    if (!v || !*v || *v == '-')
        return 0;
    char *end;
    errno = 0;
    unsigned long long n = strtoull(v, &end, 10);
    if (errno || *end || n > max)
        return 0;
    *out = n;
    return 1;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

static int parse_gen(mpi_extract_args *a, const char *spec)
{
    char name[64];
    const char *s = spec + 4, *colon = strchr(s, ':');
    size_t len = colon ? (size_t)(colon - s) : strlen(s);
    if (len >= sizeof name)
        len = sizeof name - 1;
    memcpy(name, s, len);
    name[len] = '\0';
    if (!isosurf_field_parse(name, &a->kind))
        return usage_error("unknown field '%s'", name);
    a->n = 64;
    unsigned long long n;
    if (colon && (!parse_ull(colon + 1, 2048, &n) || n < 2))
        return usage_error("field size '%s' must be an integer in 2..2048", colon + 1);
    if (colon)
        a->n = (size_t)n;
    a->is_gen = 1;
    return -1;
}

static int parse_dims(mpi_extract_args *a, const char *v)
{
    unsigned long long d[3];
    char buf[128];
    snprintf(buf, sizeof buf, "%s", v);
    char *p = buf;
    for (int i = 0; i < 3; i++) {
        char *comma = strchr(p, ',');
        if ((i < 2) != (comma != NULL))
            return usage_error("--dims: expected NX,NY,NZ (integers >= 1), got '%s'", v);
        if (comma)
            *comma = '\0';
        if (!parse_ull(p, SIZE_MAX, &d[i]) || d[i] < 1)
            return usage_error("--dims: expected NX,NY,NZ (integers >= 1), got '%s'", v);
        a->read.raw_dims[i] = (size_t)d[i];
        p = comma ? comma + 1 : p;
    }
    a->have_raw = 1;
    return -1;
}

/* The options with a value; 1: `opt` is none of them. */
static int parse_value(mpi_extract_args *a, const char *opt, const char *v)
{
    static const char *const names[] = {"-o",          "--output", "-l",
                                        "--level",     "-m",       "--method",
                                        "--threads",   "--space",  "--world-convention",
                                        "--dims",      "--type",   "--endian",
                                        "--offset",    "--seed",   "--dc-threshold",
                                        "--max-memory", "--interp"};
    size_t which = 0, n = sizeof names / sizeof names[0];
    while (which < n && strcmp(opt, names[which]) != 0)
        which++;
    if (which == n)
        return 1;
    if (!v)
        return usage_error("%s needs a value", opt);
    unsigned long long u;
    char *end;
    switch (which) {
    case 0:
    case 1:
        a->out = v;
        return -1;
    case 2:
    case 3:
        a->level = strtod(v, &end);
        if (!*v || *end || !isfinite(a->level))
            return usage_error("-l: expected a finite number, got '%s'", v);
        a->have_level = 1;
        return -1;
    case 4:
    case 5:
        if (!isosurf_method_parse(v, &a->method))
            return usage_error("-m: unknown method '%s' (known: mc33, mc, mt, sn, dc, mdc)", v);
        return -1;
    case 6:
        if (!parse_ull(v, 65536, &u))
            return usage_error("--threads: expected an integer in 0..65536 (0: all cores), "
                               "got '%s'",
                               v);
        a->threads = (int)u;
        return -1;
    case 7:
        if (strcmp(v, "world") != 0 && strcmp(v, "index") != 0)
            return usage_error("--space: expected world or index, got '%s'", v);
        a->space_index = strcmp(v, "index") == 0;
        return -1;
    case 8:
        if (strcmp(v, "lps") == 0 || strcmp(v, "LPS") == 0)
            a->convention = ISOSURF_SPACE_LPS;
        else if (strcmp(v, "ras") == 0 || strcmp(v, "RAS") == 0)
            a->convention = ISOSURF_SPACE_RAS;
        else
            return usage_error("--world-convention: expected lps or ras, got '%s'", v);
        return -1;
    case 9:
        return parse_dims(a, v);
    case 10:
        if (!isosurf_dtype_parse(v, &a->read.raw_dtype))
            return usage_error("--type: unknown sample type '%s' (u8, i8, u16, i16, u32, i32, "
                               "f32, f64)",
                               v);
        a->have_raw |= 2;
        return -1;
    case 11:
        if (strcmp(v, "little") != 0 && strcmp(v, "big") != 0)
            return usage_error("--endian: expected little or big, got '%s'", v);
        a->read.raw_big_endian = strcmp(v, "big") == 0;
        a->have_raw |= 4;
        return -1;
    case 12:
        if (!parse_ull(v, UINT64_MAX, &u))
            return usage_error("--offset: expected a byte count, got '%s'", v);
        a->read.raw_offset = u;
        a->have_raw |= 4;
        return -1;
    case 13:
        if (!parse_ull(v, UINT64_MAX, &u))
            return usage_error("--seed: expected an unsigned integer, got '%s'", v);
        a->seed = u;
        return -1;
    case 15: {
        /* 512M, 8G, 1500000000 */
        unsigned long long size = strtoull(v, &end, 10), unit = 1;
        if (*end == 'K' || *end == 'k')
            unit = 1ull << 10;
        else if (*end == 'M' || *end == 'm')
            unit = 1ull << 20;
        else if (*end == 'G' || *end == 'g')
            unit = 1ull << 30;
        if (unit > 1)
            end++;
        if (!*v || *v == '-' || *end || size == 0 || size > SIZE_MAX / unit)
            return usage_error("--max-memory: expected a size such as 512M, 8G or 1500000000, "
                               "got '%s'",
                               v);
        a->max_memory = (size_t)(size * unit);
        return -1;
    }
    case 16: /* --interp (issue 31) */
        if (strcmp(v, "linear") == 0)
            a->interp = ISOSURF_INTERP_LINEAR;
        else if (strcmp(v, "cubic") == 0)
            a->interp = ISOSURF_INTERP_CUBIC;
        else
            return usage_error("--interp: expected linear or cubic, got '%s'", v);
        return -1;
    default:
        a->dc_threshold = strtod(v, &end);
        if (!*v || *end || !(a->dc_threshold > 0) || a->dc_threshold > 1)
            return usage_error("--dc-threshold: expected a number in (0, 1] (dc, mdc), got "
                               "'%s'",
                               v);
        return -1;
    }
}

static int parse_flag(mpi_extract_args *a, const char *opt)
{
    if (strcmp(opt, "--no-normals") == 0)
        a->flags |= ISOSURF_EXTRACT_NO_NORMALS;
    else if (strcmp(opt, "--invert") == 0)
        a->flags |= ISOSURF_EXTRACT_INVERT;
    else if (strcmp(opt, "--dc-clamp") == 0)
        a->dc_clamp = 1;
    else if (strcmp(opt, "--no-sync") == 0)
        a->write_flags |= ISOSURF_WRITE_NO_SYNC;
    else if (strcmp(opt, "--json") == 0)
        a->json = 1;
    else if (strcmp(opt, "--check") == 0)
        a->check = 1;
    else if (strcmp(opt, "--quiet") == 0 || strcmp(opt, "-q") == 0)
        a->quiet = 1;
    else
        return 1;
    return -1;
}

/* What the options say together. */
static int check(mpi_extract_args *a)
{
    if (!a->input)
        return usage_error("missing INPUT");
    if (!a->out)
        return usage_error("missing -o OUT.ply");
    if (!ends_with(a->out, ".ply") && !ends_with(a->out, ".PLY"))
        return usage_error("-o: isosurf-mpi writes binary PLY; name it .ply, got '%s'", a->out);
    if (strncmp(a->input, "gen:", 4) == 0) {
        if (a->have_raw)
            return usage_error("--dims, --type, --endian and --offset are for raw files, not "
                               "%s",
                               a->input);
        return parse_gen(a, a->input);
    }
    if (a->have_raw && !(a->have_raw & 1))
        return usage_error("--type, --endian and --offset need --dims NX,NY,NZ");
    if ((a->have_raw & 1) && !(a->have_raw & 2))
        return usage_error("a raw file needs --type (u8, i8, u16, i16, u32, i32, f32, f64) "
                           "with --dims");
    if (ends_with(a->input, ".raw") && !(a->have_raw & 1))
        return usage_error("a raw file needs --dims NX,NY,NZ and --type T: %s", a->input);
    return -1;
}

int mpi_cli_parse(mpi_extract_args *a, int argc, char **argv, int loud)
{
    loud_errors = loud;
    memset(a, 0, sizeof *a);
    a->method = ISOSURF_METHOD_MC33;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            if (loud)
                mpi_cli_usage(stdout);
            return MPI_CLI_OK;
        }
        if (arg[0] != '-' || arg[1] == '\0') {
            if (a->input)
                return usage_error("unexpected argument '%s' (INPUT is '%s')", arg, a->input);
            a->input = arg;
            continue;
        }
        int rc = parse_value(a, arg, i + 1 < argc ? argv[i + 1] : NULL);
        if (rc == -1) {
            i++;
            continue;
        }
        if (rc != 1)
            return rc;
        if ((rc = parse_flag(a, arg)) == -1)
            continue;
        return usage_error("unknown option '%s'", arg);
    }
    return check(a);
}
