/* inputs.c - opening INPUT: a volume file or gen:NAME[:N] (see inputs.h). */
#include "inputs.h"
#include "mapped_guard.h"
#include "memory_limit.h"

#include "cli.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

const char cli_input_help[] =
    "  INPUT is a volume file (.nrrd .nhdr .nii .nii.gz .npy .mha .mhd .vtk .vti\n"
    "  .tif .tiff .dcm .h5 .hdf5 .nc .sgy, or raw), a folder of DICOM slices or\n"
    "  of TIFF slices (one per z, in name order), a .zarr folder, an unstructured\n"
    "  grid (.vtu, .vtk UNSTRUCTURED_GRID, .msh; docs/unstructured.md) or\n"
    "  gen:NAME[:N], a synthetic field on an N^3 grid (N in 2..2048, default 64;\n"
    "  NAME: sphere torus gyroid metaballs saddle noise box csg).\n"
    "  --dims NX,NY,NZ      raw files: the grid size (x fastest)\n"
    "  --type T             raw files: u8 i8 u16 i16 u32 i32 f32 f64\n"
    "  --endian little|big  raw files: byte order (default little)\n"
    "  --offset BYTES       raw files: bytes to skip before the samples\n"
    "  --spacing SX,SY,SZ   override the file's sample spacing\n"
    "  --seed S             gen: inputs: seed for metaballs and noise (default 0)\n"
    "  --roi X0:X1,Y0:Y1,Z0:Z1  only samples X0 <= i < X1, ... (a view: no copy; world\n"
    "                       coordinates kept)\n"
    "  --step N             every Nth sample along each axis (like scikit-image's\n"
    "                       step_size; for quick previews of big volumes)\n"
    "  --dataset PATH       HDF5: the dataset (also FILE.h5:/PATH)\n"
    "  --var NAME           NetCDF (.nc) and Zarr (.zarr): the variable; an unstructured\n"
    "                       grid (.vtu, .vtk, .msh): the point array to contour\n"
    "                       (default: the first; docs/unstructured.md)\n"
    "  --slab N             extract: read the volume N layers at a time (HDF5, NetCDF,\n"
    "                       Zarr, gzip NIfTI/NRRD, raw, .npy; by itself for HDF5,\n"
    "                       NetCDF, Zarr and .nii.gz over half the memory limit)\n"
    "  --time T|all         4-D NetCDF/Zarr variables, HDF5 datasets (t, z, y, x) and\n"
    "                       NIfTI: the time step (from 0); all: extract writes one file\n"
    "                       per step, OUT-tNNN.EXT\n";

static int parse_dims(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    if (!cli_parse_size3(v, o->raw_dims))
        return cli_usage_error(a->cmd, "--dims: expected NX,NY,NZ (integers >= 1), got '%s'", v);
    o->have_dims = 1;
    return 0;
}

static int parse_type(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    if (!isosurf_dtype_parse(v, &o->raw_dtype))
        return cli_usage_error(a->cmd, "--type: unknown sample type '%s' "
                               "(u8, i8, u16, i16, u32, i32, f32, f64)", v);
    o->have_type = 1;
    return 0;
}

static int parse_endian(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    if (strcmp(v, "little") == 0)
        o->big_endian = 0;
    else if (strcmp(v, "big") == 0)
        o->big_endian = 1;
    else
        return cli_usage_error(a->cmd, "--endian: expected little or big, got '%s'", v);
    o->have_endian = 1;
    return 0;
}

static int parse_spacing(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    if (!cli_parse_double3(v, o->spacing) || !(o->spacing[0] > 0) || !(o->spacing[1] > 0) ||
        !(o->spacing[2] > 0))
        return cli_usage_error(a->cmd, "--spacing: expected SX,SY,SZ (positive numbers), got '%s'",
                               v);
    o->have_spacing = 1;
    return 0;
}

/* X0:X1,Y0:Y1,Z0:Z1 with X0 < X1 (integers). */
static int parse_roi(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    const char *p = v;
    for (int d = 0; d < 3; d++) {
        unsigned long long lo, hi;
        int used = 0;
        if (sscanf(p, "%llu:%llu%n", &lo, &hi, &used) != 2 || lo >= hi || p[0] == '-' ||
            strchr(p, '-') != NULL)
            return cli_usage_error(a->cmd, "--roi: expected X0:X1,Y0:Y1,Z0:Z1 (sample ranges, "
                                   "start < end), got '%s'", v);
        o->roi[d][0] = (size_t)lo;
        o->roi[d][1] = (size_t)hi;
        p += used;
        if (*p != (d < 2 ? ',' : '\0'))
            return cli_usage_error(a->cmd, "--roi: expected X0:X1,Y0:Y1,Z0:Z1 (sample ranges, "
                                   "start < end), got '%s'", v);
        p++;
    }
    o->have_roi = 1;
    return 0;
}

static int parse_offset(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    if (!cli_parse_u64(v, &o->offset))
        return cli_usage_error(a->cmd, "--offset: expected a byte count, got '%s'", v);
    o->have_offset = 1;
    return 0;
}
static int parse_step(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    long long n;
    if (!cli_parse_int(v, 1, 1 << 20, &n))
        return cli_usage_error(a->cmd, "--step: expected an integer in 1..%d, got '%s'", 1 << 20,
                               v);
    o->step = (size_t)n;
    return 0;
}
int cli_parse_seed(cli_args *a, const char *v, uint64_t *seed)
{
    if (!cli_parse_u64(v, seed))
        return cli_usage_error(a->cmd, "--seed: expected an unsigned integer, got '%s'", v);
    return 0;
}
static int parse_seed(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    o->have_seed = 1;
    return cli_parse_seed(a, v, &o->seed);
}
static int parse_dataset(void *target, cli_args *a, const char *v)
{
    ((cli_input_options *)target)->dataset = v;
    return 0;
}
static int parse_slab(void *target, cli_args *a, const char *v)
{
    long long n;
    if (!cli_parse_int(v, 2, 1 << 24, &n))
        return cli_usage_error(a->cmd, "--slab: expected a layer count in 2..%d, got '%s'",
                               1 << 24, v);
    ((cli_input_options *)target)->slab_layers = (size_t)n;
    return 0;
}
static int parse_time(void *target, cli_args *a, const char *v)
{
    cli_input_options *o = target;
    long long n;
    o->have_time = 1;
    o->time_all = strcmp(v, "all") == 0;
    if (o->time_all)
        return 0;
    if (!cli_parse_int(v, 0, 1LL << 40, &n))
        return cli_usage_error(a->cmd, "--time: expected a step (0, 1, ...) or all, got '%s'", v);
    o->time = (size_t)n;
    return 0;
}
static const cli_option input_options[] = {
    CLI_OPT_VALUE("--time", NULL, parse_time),
    CLI_OPT_VALUE("--dataset", NULL, parse_dataset),
    CLI_OPT_VALUE("--var", NULL, parse_dataset),
    CLI_OPT_VALUE("--slab", NULL, parse_slab),
    CLI_OPT_VALUE("--dims", NULL, parse_dims),
    CLI_OPT_VALUE("--type", NULL, parse_type),
    CLI_OPT_VALUE("--endian", NULL, parse_endian),
    CLI_OPT_VALUE("--offset", NULL, parse_offset),
    CLI_OPT_VALUE("--spacing", NULL, parse_spacing),
    CLI_OPT_VALUE("--seed", NULL, parse_seed),
    CLI_OPT_VALUE("--roi", NULL, parse_roi),
    CLI_OPT_VALUE("--step", NULL, parse_step),
};
cli_option_table cli_input_option_table(cli_input_options *o)
{
    cli_option_table t = CLI_OPTION_TABLE(input_options, o);
    return t;
}

static void field_names(char *buf, size_t cap)
{
    buf[0] = '\0';
    for (int k = 0; k < ISOSURF_FIELD_COUNT; k++) {
        const isosurf_field_info *info = isosurf_field_get_info((isosurf_field_kind)k);
        if (!info || !info->name)
            continue;
        size_t len = strlen(buf);
        snprintf(buf + len, cap - len, "%s%s", len ? ", " : "", info->name);
    }
}

int cli_parse_field_spec(const char *cmd, const char *spec, isosurf_field_kind *kind, size_t *n)
{
    if (strncmp(spec, "gen:", 4) == 0)
        spec += 4;
    char name[64];
    const char *colon = strchr(spec, ':');
    size_t len = colon ? (size_t)(colon - spec) : strlen(spec);
    if (len >= sizeof name)
        len = sizeof name - 1;
    memcpy(name, spec, len);
    name[len] = '\0';
    if (!isosurf_field_parse(name, kind)) {
        char names[256];
        field_names(names, sizeof names);
        return cli_usage_error(cmd, "unknown field '%s' (known: %s)", name, names);
    }
    *n = CLI_GEN_DEFAULT_N;
    if (colon) {
        long long v;
        if (!cli_parse_int(colon + 1, CLI_GEN_MIN_N, CLI_GEN_MAX_N, &v))
            return cli_usage_error(cmd, "field size '%s' must be an integer in %d..%d", colon + 1,
                                   CLI_GEN_MIN_N, CLI_GEN_MAX_N);
        *n = (size_t)v;
    }
    return 0;
}

static int is_gen(const char *spec) { return strncmp(spec, "gen:", 4) == 0; }

int cli_input_check(const char *cmd, const char *spec, const cli_input_options *o)
{
    int raw_opts = o->have_dims || o->have_type || o->have_endian || o->have_offset;
    if (is_gen(spec)) {
        if (raw_opts)
            return cli_usage_error(cmd, "--dims, --type, --endian and --offset are for raw "
                                   "files, not %s", spec);
        isosurf_field_kind kind;
        size_t n;
        return cli_parse_field_spec(cmd, spec, &kind, &n);
    }
    if (o->have_seed)
        return cli_usage_error(cmd, "--seed is for gen: inputs, not files");
    if (raw_opts && !o->have_dims)
        return cli_usage_error(cmd, "--type, --endian and --offset need --dims NX,NY,NZ");
    if (o->have_dims && !o->have_type)
        return cli_usage_error(cmd, "a raw file needs --type (u8, i8, u16, i16, u32, i32, f32, "
                               "f64) with --dims");
    if (cli_ends_with(spec, ".raw") && !o->have_dims)
        return cli_usage_error(cmd, "a raw file needs --dims NX,NY,NZ and --type T: %s", spec);
    return 0;
}

/* inputs.h */
/* A folder of slices: "dicom" or "tiff" by the magic bytes of its first
 * regular file in readdir order (the library sorts and checks them all);
 * NULL when it is not a folder or the file is neither. */
static const char *folder_format(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        return NULL;
    DIR *dir = opendir(path);
    if (!dir)
        return NULL;
    const char *name = NULL;
    struct dirent *e;
    char file[4096];
    while (!name && (e = readdir(dir)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        int n = snprintf(file, sizeof file, "%s/%s", path, e->d_name);
        if (n < 0 || (size_t)n >= sizeof file || stat(file, &st) != 0 || !S_ISREG(st.st_mode))
            continue;
        unsigned char head[132] = {0};
        FILE *fp = fopen(file, "rb");
        size_t got = fp ? fread(head, 1, sizeof head, fp) : 0;
        if (fp)
            fclose(fp);
        if (got == sizeof head && memcmp(head + 128, "DICM", 4) == 0)
            name = "dicom";
        else if (got >= 4 && (memcmp(head, "II*", 4) == 0 || memcmp(head, "MM\0*", 4) == 0))
            name = "tiff";
        else
            break; /* the first file decides */
    }
    closedir(dir);
    return name;
}

const char *cli_input_format_name(const char *path, const cli_input_options *o)
{
    if (cli_ends_with(path, ".dcm"))
        return "dicom";
    if (cli_ends_with(path, ".nrrd") || cli_ends_with(path, ".nhdr"))
        return "nrrd";
    if (cli_ends_with(path, ".nii") || cli_ends_with(path, ".nii.gz"))
        return "nifti";
    if (cli_ends_with(path, ".npy"))
        return "npy";
    if (cli_ends_with(path, ".mha") || cli_ends_with(path, ".mhd"))
        return "metaimage";
    if (cli_ends_with(path, ".vtk"))
        return "vtk";
    if (cli_ends_with(path, ".vti"))
        return "vti";
    if (cli_ends_with(path, ".tif") || cli_ends_with(path, ".tiff"))
        return "tiff";
    if (cli_ends_with(path, ".h5") || cli_ends_with(path, ".hdf5") || strstr(path, ".h5:") ||
        strstr(path, ".hdf5:"))
        return "hdf5";
    if (cli_ends_with(path, ".nc") || cli_ends_with(path, ".nc4"))
        return "netcdf";
    if (cli_ends_with(path, ".zarr") || cli_ends_with(path, ".zarr/"))
        return "zarr";
    if (cli_ends_with(path, ".sgy") || cli_ends_with(path, ".segy"))
        return "segy";
    if (o->have_dims || cli_ends_with(path, ".raw"))
        return "raw";
    return folder_format(path);
}

static int open_gen(const char *spec, const cli_input_options *o, cli_input *in)
{
    if (cli_parse_field_spec(NULL, spec, &in->kind, &in->gen_n) != 0)
        return CLI_USAGE; /* cli_input_check has ruled this out already */
    /* The field is made in memory: the limit refuses it before it is. */
    size_t n = in->gen_n, bytes = n * n * n * sizeof(float);
    if (o->max_bytes && bytes > o->max_bytes) {
        char need[32], limit[32];
        cli_fail("%s: dims %zu x %zu x %zu f32: the samples need %s, more than the memory "
                 "limit of %s",
                 spec, n, n, n, isosurf_format_bytes(bytes, need),
                 isosurf_format_bytes(o->max_bytes, limit));
        cli_memory_hint(o->max_bytes, o->max_bytes_given, 0);
        return CLI_FAIL;
    }
    isosurf_error err = {0};
    if (isosurf_field_generate(in->kind, in->gen_n, o->seed, &in->data, NULL, &err) != ISOSURF_OK)
        return cli_fail_error(spec, &err);
    in->is_gen = 1;
    in->seed = o->seed;
    in->format = "generated";
    return 0;
}

static int open_file(const char *path, const cli_input_options *o, cli_input *in)
{
    isosurf_read_options ro;
    memset(&ro, 0, sizeof ro);
    in->format = cli_input_format_name(path, o);
    if (o->have_dims) {
        int self_describing = in->format && strcmp(in->format, "raw") != 0;
        ro.format = self_describing ? ISOSURF_VOLUME_FORMAT_AUTO : ISOSURF_VOLUME_FORMAT_RAW;
        memcpy(ro.raw_dims, o->raw_dims, sizeof ro.raw_dims);
        ro.raw_dtype = o->raw_dtype;
        ro.raw_big_endian = o->big_endian;
        ro.raw_offset = o->offset;
    }
    ro.max_bytes = o->max_bytes;
    ro.flags = o->map ? ISOSURF_READ_MAP : 0;
    ro.dataset = o->dataset;
    cli_input_time(o, &ro);
    isosurf_error err = {0};
    if (isosurf_read_volume(path, &ro, &in->data, &err) != ISOSURF_OK) {
        int rc = cli_fail_error(path, &err);
        if (err.status == ISOSURF_ERR_TOO_LARGE && o->max_bytes && strstr(err.message, "limit"))
            cli_memory_hint(o->max_bytes, o->max_bytes_given, 0);
        return rc;
    }
    return 0;
}

/* Narrows the view to --roi and --step: moves the data pointer, scales the
 * strides and the spacing, shifts the origin (along the file's direction
 * axes, so the world position of every kept sample is unchanged); the
 * samples stay where they are. */
static int apply_roi_step(const char *spec, const cli_input_options *o, isosurf_volume_data *vd)
{
    isosurf_volume *v = &vd->view;
    double shift[3] = {0, 0, 0};
    static const char axis[3] = {'x', 'y', 'z'};
    size_t size = isosurf_dtype_size(v->dtype), step = o->step > 1 ? o->step : 1;
    ptrdiff_t stride[3] = {v->strides[0], v->strides[1], v->strides[2]};
    if (!stride[0] && !stride[1] && !stride[2]) {
        stride[0] = (ptrdiff_t)size;
        stride[1] = (ptrdiff_t)(size * v->dims[0]);
        stride[2] = (ptrdiff_t)(size * v->dims[0] * v->dims[1]);
    }
    const char *data = v->data;
    for (int d = 0; d < 3; d++) {
        size_t lo = o->have_roi ? o->roi[d][0] : 0, hi = o->have_roi ? o->roi[d][1] : v->dims[d];
        if (hi > v->dims[d])
            return cli_fail("%s: --roi %c %zu:%zu reaches past the %zu samples along %c", spec,
                            axis[d], lo, hi, v->dims[d], axis[d]);
        double sp = v->spacing[d] == 0 ? 1.0 : v->spacing[d];
        data += (ptrdiff_t)lo * stride[d];
        shift[d] = (double)lo * sp;
        v->dims[d] = (hi - lo + step - 1) / step;
        v->spacing[d] = sp * (double)step;
        v->strides[d] = stride[d] * (ptrdiff_t)step;
    }
    v->data = data;
    for (int r = 0; r < 3; r++) {
        const double *d = vd->direction[r];
        v->origin[r] += vd->space ? d[0] * shift[0] + d[1] * shift[1] + d[2] * shift[2] : shift[r];
    }
    return 0;
}

int cli_input_open(const char *spec, const cli_input_options *o, cli_input *in)
{
    memset(in, 0, sizeof *in);
    int opened = 0, rc = 0;
    if (!is_gen(spec) && o->slab_ok && (rc = cli_input_open_source(spec, o, in, &opened)) != 0)
        return rc;
    if (opened)
        return 0;
    rc = is_gen(spec) ? open_gen(spec, o, in) : open_file(spec, o, in);
    if (rc != 0) {
        cli_input_close(in);
        return rc;
    }
    if (in->data.mapping)
        cli_guard_mapped_input(spec);
    if (o->have_spacing) {
        memcpy(in->data.view.spacing, o->spacing, sizeof o->spacing);
        in->spacing_overridden = 1;
        isosurf_error err = {0};
        if (isosurf_volume_validate(&in->data.view, &err) != ISOSURF_OK) {
            const char *why = strncmp(err.message, "volume: ", 8) ? err.message : err.message + 8;
            fprintf(stderr, "isosurf: --spacing %g,%g,%g: %s\n", o->spacing[0], o->spacing[1],
                    o->spacing[2], why);
            cli_input_close(in);
            return CLI_USAGE;
        }
    }
    if ((o->have_roi || o->step > 1) && (rc = apply_roi_step(spec, o, &in->data)) != 0) {
        cli_input_close(in);
        return rc;
    }
    return 0;
}

void cli_input_close(cli_input *in)
{
    if (!in->source_borrowed)
        isosurf_volume_source_close(in->source);
    if (!in->source)
        isosurf_volume_data_free(&in->data);
    memset(in, 0, sizeof *in);
}

static double exact_field(void *user, const double p[3], double gradient[3])
{
    const cli_input *in = user;
    double f;
    if (isosurf_field_eval(in->kind, in->seed, p, &f, gradient, NULL) != ISOSURF_OK)
        return NAN; /* the library then keeps the sampled Hermite data */
    return f;
}

int cli_input_exact_field(const cli_input *in, isosurf_extract_options *options)
{
    if (!in->is_gen || in->spacing_overridden ||
        (in->kind != ISOSURF_FIELD_BOX && in->kind != ISOSURF_FIELD_CSG))
        return 0;
    options->dc.field = exact_field;
    options->dc.field_user = (void *)in;
    return 1;
}

/* inputs.h */
void cli_input_time(const cli_input_options *o, isosurf_read_options *ro)
{
    if (o->have_time) {
        ro->flags |= ISOSURF_READ_TIME;
        ro->time = o->time_all ? 0 : o->time;
    }
}
