/*
 * nrrd.c - NRRD files, following the NRRD file format spec (teem,
 * http://teem.sourceforge.net/nrrd/format.html), magics NRRD0001-NRRD0005.
 *
 * Read: attached (.nrrd, data after the blank line ending the header) and
 * detached (.nhdr, "data file:" / "datafile:" relative to the header's
 * folder) headers; encodings raw, gzip/gz and ascii/text/txt; every spec type
 * name up to 32 bits (64-bit integers and "block" are UNSUPPORTED);
 * dimension 1-3, or more when the extra axes have size 1 (dropped from the
 * front first, then the back); "line skip" then "byte skip" (after
 * decompression for gzip; -1 = the last bytes of the file, raw only).
 * Spacing: the norms of "space directions", else "spacings"; origin: "space
 * origin", else "axis mins". Orientation: with "space directions" of three
 * components and a "space" (RAS, LPS, their -time variants and long names
 * as such; LAS, left-anterior-superior, turned into RAS by negating x; any
 * other, or "space dimension: 3" alone: ISOSURF_SPACE_OTHER), the
 * directions of the three kept axes (a missing or "none" one: the cross
 * product of the other two, in the right-handed order).
 * Comments (#), key:=value pairs and fields this reader does not use are
 * skipped. Deviation: duplicate fields are an error, as in teem.
 *
 * Write: NRRD0004, attached, encoding raw (or gzip / ascii by flag), endian
 * little, "space dimension: 3" with axis-aligned "space directions" holding
 * the spacing and "space origin" holding the origin.
 */
#include "volume_formats.h"

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define NRRD_HEADER_MAX ((size_t)1 << 20)
#define NRRD_LINE_MAX 8192
#define NRRD_AXES_MAX 16

/* The fields the reader uses; aliases ("datafile") share a bit in `seen`. */
/* clang-format off */
enum { F_DIMENSION, F_TYPE, F_SIZES, F_ENCODING, F_ENDIAN, F_BYTE_SKIP, F_LINE_SKIP, F_DATA_FILE,
       F_SPACINGS, F_DIRECTIONS, F_ORIGIN, F_AXIS_MINS, F_SPACE, F_SPACE_DIMENSION };
/* clang-format on */

/* The raw text of those fields. */
typedef struct nrrd_fields {
    char dimension[64], type[64], sizes[1024], encoding[64], endian[64];
    char byte_skip[64], line_skip[64], data_file[ISOSURF_VOL_PATH_MAX];
    char spacings[1024], space_directions[2048], space_origin[512], axis_mins[1024];
    char space[64], space_dimension[64];
    unsigned seen; /* bit per field */
} nrrd_fields;

#define NRRD_FIELD(name, member, bit)                                                              \
    {                                                                                              \
        name, offsetof(nrrd_fields, member), sizeof(((nrrd_fields *)0)->member), bit               \
    }

static const struct {
    const char *name;
    size_t offset, size;
    int bit;
} nrrd_field_table[] = {
    NRRD_FIELD("dimension", dimension, F_DIMENSION),
    NRRD_FIELD("type", type, F_TYPE),
    NRRD_FIELD("sizes", sizes, F_SIZES),
    NRRD_FIELD("encoding", encoding, F_ENCODING),
    NRRD_FIELD("endian", endian, F_ENDIAN),
    NRRD_FIELD("byte skip", byte_skip, F_BYTE_SKIP),
    NRRD_FIELD("byteskip", byte_skip, F_BYTE_SKIP),
    NRRD_FIELD("line skip", line_skip, F_LINE_SKIP),
    NRRD_FIELD("lineskip", line_skip, F_LINE_SKIP),
    NRRD_FIELD("data file", data_file, F_DATA_FILE),
    NRRD_FIELD("datafile", data_file, F_DATA_FILE),
    NRRD_FIELD("spacings", spacings, F_SPACINGS),
    NRRD_FIELD("space directions", space_directions, F_DIRECTIONS),
    NRRD_FIELD("space origin", space_origin, F_ORIGIN),
    NRRD_FIELD("axis mins", axis_mins, F_AXIS_MINS),
    NRRD_FIELD("axismins", axis_mins, F_AXIS_MINS),
    NRRD_FIELD("space", space, F_SPACE),
    NRRD_FIELD("space dimension", space_dimension, F_SPACE_DIMENSION),
    NRRD_FIELD("spacedimension", space_dimension, F_SPACE_DIMENSION),
};

#define NRRD_SEEN(fields, bit) (((fields)->seen >> (bit)) & 1u)

/* Type names of the spec, "|"-separated, per sample type; then the 64-bit
 * integer names, which are recognised only to be refused. */
static const char *const nrrd_type_names[ISOSURF_DTYPE_COUNT] = {
    [ISOSURF_U8] = "|uchar|unsigned char|uint8|uint8_t|",
    [ISOSURF_I8] = "|signed char|int8|int8_t|",
    [ISOSURF_U16] = "|ushort|unsigned short|unsigned short int|uint16|uint16_t|",
    [ISOSURF_I16] = "|short|short int|signed short|signed short int|int16|int16_t|",
    [ISOSURF_U32] = "|uint|unsigned int|uint32|uint32_t|",
    [ISOSURF_I32] = "|int|signed int|int32|int32_t|",
    [ISOSURF_F32] = "|float|",
    [ISOSURF_F64] = "|double|",
};
static const char nrrd_int64_names[] = "|longlong|long long|long long int|signed long long|"
                                       "signed long long int|int64|int64_t|ulonglong|"
                                       "unsigned long long|unsigned long long int|uint64|"
                                       "uint64_t|";

/* ---- header scanning ------------------------------------------------------ */

static void trim_right(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
}

/* Stores one "field: value" line; unknown fields and key:=value are skipped. */
static isosurf_status parse_field(const char *path, size_t line_no, char *line, nrrd_fields *fl,
                                  isosurf_error *err)
{
    char *colon = strchr(line, ':');
    ISOSURF_RETURN_IF(!colon, err, ISOSURF_ERR_FORMAT,
                      "%s: header line %zu: '%.60s' is not 'field: value'", path, line_no, line);
    if (colon[1] == '=')
        return ISOSURF_OK; /* key:=value */
    *colon = '\0';
    trim_right(line);
    char *value = colon + 1;
    while (*value == ' ' || *value == '\t')
        value++;
    trim_right(value);
    for (size_t i = 0; i < sizeof nrrd_field_table / sizeof nrrd_field_table[0]; i++) {
        if (strcasecmp(line, nrrd_field_table[i].name) != 0)
            continue;
        int bit = nrrd_field_table[i].bit;
        ISOSURF_RETURN_IF(NRRD_SEEN(fl, bit), err, ISOSURF_ERR_FORMAT,
                          "%s: header line %zu: field '%s' appears twice", path, line_no, line);
        ISOSURF_RETURN_IF(strlen(value) >= nrrd_field_table[i].size, err, ISOSURF_ERR_FORMAT,
                          "%s: %s: value of %zu bytes is too long", path, line, strlen(value));
        strcpy((char *)fl + nrrd_field_table[i].offset, value);
        fl->seen |= 1u << bit;
        return ISOSURF_OK;
    }
    return ISOSURF_OK;
}

static isosurf_status check_magic(const char *path, const char *line, isosurf_error *err)
{
    ISOSURF_RETURN_IF(strncmp(line, "NRRD", 4) != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: not a NRRD file (no 'NRRD000X' magic)", path);
    ISOSURF_RETURN_IF(
        strlen(line) != 8 || strncmp(line, "NRRD000", 7) != 0 || !isdigit((unsigned char)line[7]),
        err, ISOSURF_ERR_FORMAT, "%s: bad magic '%.20s' (expected NRRD000X)", path, line);
    ISOSURF_RETURN_IF(line[7] < '1' || line[7] > '5', err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: magic '%s': only NRRD0001 to NRRD0005 are read", path, line);
    return ISOSURF_OK;
}

/* Splits text[0..n) into lines and fills `fl`. *data_start is the offset after
 * the blank line (or n at the end of a header without one); *blank says
 * whether a blank line ended the header. `whole` says text is the whole file. */
static isosurf_status scan_header(const char *path, const char *text, size_t n, int whole,
                                  nrrd_fields *fl, uint64_t *data_start, int *blank,
                                  isosurf_error *err)
{
    char line[NRRD_LINE_MAX + 1];
    size_t pos = 0;
    *blank = 0;
    for (size_t line_no = 1;; line_no++) {
        if (pos >= n) {
            ISOSURF_RETURN_IF(line_no == 1, err, ISOSURF_ERR_FORMAT, "%s: empty file", path);
            *data_start = n;
            return ISOSURF_OK;
        }
        const char *nl = memchr(text + pos, '\n', n - pos);
        ISOSURF_RETURN_IF(!nl && !whole, err, ISOSURF_ERR_FORMAT,
                          "%s: the header is longer than %zu bytes (no blank line ends it)", path,
                          NRRD_HEADER_MAX);
        size_t end = nl ? (size_t)(nl - text) : n, len = end - pos;
        ISOSURF_RETURN_IF(len > NRRD_LINE_MAX, err, ISOSURF_ERR_FORMAT,
                          "%s: header line %zu is longer than %d bytes", path, line_no,
                          NRRD_LINE_MAX);
        ISOSURF_RETURN_IF(memchr(text + pos, '\0', len) != NULL, err, ISOSURF_ERR_FORMAT,
                          "%s: header line %zu contains a NUL byte", path, line_no);
        memcpy(line, text + pos, len);
        line[len] = '\0';
        if (len && line[len - 1] == '\r')
            line[--len] = '\0';
        pos = nl ? end + 1 : n;
        isosurf_status st;
        if (line_no == 1) {
            if ((st = check_magic(path, line, err)) != ISOSURF_OK)
                return st;
            continue;
        }
        if (len == 0) {
            *blank = 1;
            *data_start = pos;
            return ISOSURF_OK;
        }
        if (line[0] == '#')
            continue;
        if ((st = parse_field(path, line_no, line, fl, err)) != ISOSURF_OK)
            return st;
    }
}

/* ---- value parsing -------------------------------------------------------- */

/* Next whitespace-separated token of *s; a "(...)" vector is one token even
 * with spaces inside. Returns its length (0 at the end), -1 if unclosed. */
static long next_token(const char **s, const char **tok)
{
    const char *p = *s;
    while (isspace((unsigned char)*p))
        p++;
    *tok = p;
    if (*p == '(') {
        const char *close = strchr(p, ')');
        if (!close)
            return -1;
        p = close + 1;
    } else {
        while (*p && !isspace((unsigned char)*p))
            p++;
    }
    *s = p;
    return (long)(p - *tok);
}

/* Parses a whole decimal integer token (optional sign). Returns 1 on
 * success; on failure *overflow says whether it was too large. */
static int parse_int(const char *tok, size_t len, int64_t *out, int *overflow)
{
    *overflow = 0;
    size_t i = len > 0 && (tok[0] == '-' || tok[0] == '+') ? 1 : 0;
    if (i == len)
        return 0;
    int64_t v = 0;
    for (size_t k = i; k < len; k++) {
        if (!isdigit((unsigned char)tok[k]))
            return 0;
        int d = tok[k] - '0';
        if (v > (INT64_MAX - d) / 10) {
            *overflow = 1;
            return 0;
        }
        v = v * 10 + d;
    }
    *out = tok[0] == '-' ? -v : v;
    return 1;
}

static int parse_double(const char *tok, size_t len, double *out)
{
    char buf[64];
    if (len == 0 || len >= sizeof buf)
        return 0;
    memcpy(buf, tok, len);
    buf[len] = '\0';
    char *end;
    *out = strtod(buf, &end);
    return end != buf && *end == '\0';
}

/* Parses "(a,b,c)" into v (at most 8 components); returns the count or 0. */
static int parse_vector(const char *tok, size_t len, double v[8])
{
    if (len < 2 || tok[0] != '(' || tok[len - 1] != ')')
        return 0;
    const char *p = tok + 1, *end = tok + len - 1;
    int n = 0;
    while (p < end) {
        const char *comma = memchr(p, ',', (size_t)(end - p));
        const char *stop = comma ? comma : end;
        while (p < stop && isspace((unsigned char)*p))
            p++;
        size_t l = (size_t)(stop - p);
        while (l > 0 && isspace((unsigned char)p[l - 1]))
            l--;
        if (n == 8 || !parse_double(p, l, &v[n]))
            return 0;
        n++;
        p = comma ? comma + 1 : end;
    }
    return n;
}

/* ---- field interpretation ------------------------------------------------- */

/* 1 if `name` (case-insensitive) is one of the "|"-separated names of `list`. */
static int in_list(const char *list, const char *name)
{
    char key[72];
    size_t n = strlen(name);
    if (n == 0 || n > 64 || strchr(name, '|'))
        return 0;
    key[0] = '|';
    for (size_t i = 0; i < n; i++)
        key[i + 1] = (char)tolower((unsigned char)name[i]);
    memcpy(key + n + 1, "|", 2);
    return strstr(list, key) != NULL;
}

static isosurf_status parse_type(const char *path, const char *name, isosurf_dtype *dtype,
                                 isosurf_error *err)
{
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        if (in_list(nrrd_type_names[t], name)) {
            *dtype = (isosurf_dtype)t;
            return ISOSURF_OK;
        }
    }
    ISOSURF_RETURN_IF(in_list(nrrd_int64_names, name), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: type: '%s': 64-bit integer samples are not supported", path, name);
    ISOSURF_RETURN_IF(in_list("|block|", name), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: type: 'block' samples are not supported", path);
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: type: '%s' is not a NRRD type", path, name);
}

static isosurf_status parse_encoding(const char *path, const char *name, isosurf_vol_encoding *enc,
                                     isosurf_error *err)
{
    *enc = in_list("|gzip|gz|", name)          ? ISOSURF_VOL_ENC_GZIP
           : in_list("|ascii|text|txt|", name) ? ISOSURF_VOL_ENC_ASCII
                                               : ISOSURF_VOL_ENC_RAW;
    if (*enc != ISOSURF_VOL_ENC_RAW || in_list("|raw|", name))
        return ISOSURF_OK;
    ISOSURF_RETURN_IF(in_list("|hex|bzip2|bz2|zrl|", name), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: encoding: '%s' is not supported (raw, gzip and ascii are)", path, name);
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: encoding: '%s' is not a NRRD encoding", path,
                        name);
}

static isosurf_status split_axes(const char *path, const char *field, const char *text,
                                 int dimension, const char *tok[], long len[], isosurf_error *err)
{
    const char *s = text, *t;
    int n = 0;
    long l;
    while ((l = next_token(&s, &t)) != 0) {
        ISOSURF_RETURN_IF(l < 0, err, ISOSURF_ERR_FORMAT, "%s: %s: '%s' has an unclosed '('", path,
                          field, text);
        ISOSURF_RETURN_IF(n == dimension, err, ISOSURF_ERR_FORMAT,
                          "%s: %s: '%s' has more than dimension %d values", path, field, text,
                          dimension);
        tok[n] = t;
        len[n++] = l;
    }
    ISOSURF_RETURN_IF(n != dimension, err, ISOSURF_ERR_FORMAT,
                      "%s: %s: '%s' has %d values but dimension is %d", path, field, text, n,
                      dimension);
    return ISOSURF_OK;
}

/* The per-axis sizes: exactly `dimension` integers, each at least 1. */
static isosurf_status parse_sizes(const char *path, const char *text, int dimension,
                                  uint64_t sizes[NRRD_AXES_MAX], isosurf_error *err)
{
    const char *tok[NRRD_AXES_MAX];
    long len[NRRD_AXES_MAX];
    isosurf_status st = split_axes(path, "sizes", text, dimension, tok, len, err);
    for (int n = 0; n < dimension && !st; n++) {
        int64_t v;
        int overflow;
        int ok = parse_int(tok[n], (size_t)len[n], &v, &overflow);
        ISOSURF_RETURN_IF(!ok && overflow, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: sizes: '%s': a size is too large", path, text);
        ISOSURF_RETURN_IF(!ok, err, ISOSURF_ERR_FORMAT, "%s: sizes: '%s': '%.*s' is not an integer",
                          path, text, (int)len[n], tok[n]);
        ISOSURF_RETURN_IF(v < 1, err, ISOSURF_ERR_FORMAT,
                          "%s: sizes: '%s': every size must be at least 1", path, text);
        sizes[n] = (uint64_t)v;
    }
    return st;
}

/* Picks the three spatial axes (see the top comment); axis[a] = NRRD axis. */
static isosurf_status pick_axes(const char *path, const nrrd_fields *fl, int dimension,
                                const uint64_t sizes[], int axis[3], isosurf_error *err)
{
    int lo = 0, hi = dimension; /* axes [lo, hi) are kept */
    while (hi - lo > 3 && sizes[lo] == 1)
        lo++;
    while (hi - lo > 3 && sizes[hi - 1] == 1)
        hi--;
    ISOSURF_RETURN_IF(hi - lo > 3, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: dimension %d with sizes '%s': only 3-D volumes are read (extra axes "
                      "must have size 1)",
                      path, dimension, fl->sizes);
    for (int a = 0; a < 3; a++)
        axis[a] = lo + a < hi ? lo + a : -1;
    return ISOSURF_OK;
}

static isosurf_status parse_dims(const char *path, const nrrd_fields *fl, const uint64_t sizes[],
                                 const int axis[3], isosurf_dtype dtype, isosurf_vol_layout *L,
                                 isosurf_error *err)
{
    size_t count = 1, bytes;
    for (int a = 0; a < 3; a++) {
        uint64_t n = axis[a] >= 0 ? sizes[axis[a]] : 1;
        ISOSURF_RETURN_IF(n > SIZE_MAX || !isosurf_mul_size(count, (size_t)n, &count), err,
                          ISOSURF_ERR_TOO_LARGE, "%s: sizes: '%s': the sample count overflows",
                          path, fl->sizes);
        L->dims[a] = (size_t)n;
    }
    return isosurf__vol_byte_count(path, "sizes", L->dims, dtype, &bytes, err);
}

static isosurf_status parse_spacing(const char *path, const nrrd_fields *fl, int dimension,
                                    const int axis[3], isosurf_vol_layout *L, isosurf_error *err)
{
    const char *tok[NRRD_AXES_MAX];
    long len[NRRD_AXES_MAX];
    int dirs = NRRD_SEEN(fl, F_DIRECTIONS);
    if (!dirs && !NRRD_SEEN(fl, F_SPACINGS))
        return ISOSURF_OK;
    const char *field = dirs ? "space directions" : "spacings";
    const char *text = dirs ? fl->space_directions : fl->spacings;
    isosurf_status st = split_axes(path, field, text, dimension, tok, len, err);
    if (st)
        return st;
    for (int a = 0; a < 3; a++) {
        if (axis[a] < 0)
            continue;
        const char *t = tok[axis[a]];
        size_t l = (size_t)len[axis[a]];
        double v[8], s = 0;
        if (l == 4 && strncasecmp(t, "none", 4) == 0)
            continue;
        if (dirs) {
            int n = parse_vector(t, l, v);
            ISOSURF_RETURN_IF(n == 0, err, ISOSURF_ERR_FORMAT,
                              "%s: space directions: '%.*s' is not a vector", path, (int)l, t);
            for (int c = 0; c < n; c++)
                s += v[c] * v[c];
            s = sqrt(s);
        } else {
            ISOSURF_RETURN_IF(!parse_double(t, l, &s), err, ISOSURF_ERR_FORMAT,
                              "%s: spacings: '%.*s' is not a number", path, (int)l, t);
            if (isnan(s))
                continue;
            s = fabs(s);
        }
        ISOSURF_RETURN_IF(!isfinite(s), err, ISOSURF_ERR_FORMAT,
                          "%s: %s: axis %d spacing '%.*s' is not finite", path, field, axis[a],
                          (int)l, t);
        L->spacing[a] = s > 0 ? s : 1.0;
    }
    return ISOSURF_OK;
}

static isosurf_status parse_origin(const char *path, const nrrd_fields *fl, int dimension,
                                   const int axis[3], isosurf_vol_layout *L, isosurf_error *err)
{
    double v[8];
    if (NRRD_SEEN(fl, F_ORIGIN)) {
        const char *s = fl->space_origin, *tok;
        long len = next_token(&s, &tok);
        int n = len > 0 ? parse_vector(tok, (size_t)len, v) : 0;
        ISOSURF_RETURN_IF(n == 0, err, ISOSURF_ERR_FORMAT, "%s: space origin: '%s' is not a vector",
                          path, fl->space_origin);
        for (int c = 0; c < n && c < 3; c++) {
            ISOSURF_RETURN_IF(!isfinite(v[c]), err, ISOSURF_ERR_FORMAT,
                              "%s: space origin: '%s' is not finite", path, fl->space_origin);
            L->origin[c] = v[c];
        }
        return ISOSURF_OK;
    }
    if (!NRRD_SEEN(fl, F_AXIS_MINS))
        return ISOSURF_OK;
    const char *tok[NRRD_AXES_MAX];
    long len[NRRD_AXES_MAX];
    isosurf_status st = split_axes(path, "axis mins", fl->axis_mins, dimension, tok, len, err);
    for (int a = 0; a < 3 && !st; a++) {
        if (axis[a] < 0)
            continue;
        double m;
        ISOSURF_RETURN_IF(!parse_double(tok[axis[a]], (size_t)len[axis[a]], &m) || isinf(m), err,
                          ISOSURF_ERR_FORMAT, "%s: axis mins: '%s' has a bad value", path,
                          fl->axis_mins);
        L->origin[a] = isnan(m) ? 0.0 : m;
    }
    return st;
}

/* The space's convention; *negate_x for LAS (turned into RAS). Returns 0
 * when the file names no space and no space dimension. */
static int space_of(const nrrd_fields *fl, int *negate_x)
{
    *negate_x = 0;
    if (!NRRD_SEEN(fl, F_SPACE))
        return NRRD_SEEN(fl, F_SPACE_DIMENSION) ? ISOSURF_SPACE_OTHER : 0;
    if (in_list("|ras|rast|right-anterior-superior|right-anterior-superior-time|", fl->space))
        return ISOSURF_SPACE_RAS;
    if (in_list("|lps|lpst|left-posterior-superior|left-posterior-superior-time|", fl->space))
        return ISOSURF_SPACE_LPS;
    if (in_list("|las|last|left-anterior-superior|left-anterior-superior-time|", fl->space)) {
        *negate_x = 1;
        return ISOSURF_SPACE_RAS;
    }
    return ISOSURF_SPACE_OTHER;
}

static isosurf_status parse_orientation(const char *path, const nrrd_fields *fl, int dimension,
                                        const int axis[3], isosurf_vol_layout *L,
                                        isosurf_error *err)
{
    int negate_x, space = space_of(fl, &negate_x);
    if (!space || !NRRD_SEEN(fl, F_DIRECTIONS))
        return ISOSURF_OK;
    const char *tok[NRRD_AXES_MAX];
    long len[NRRD_AXES_MAX];
    isosurf_status st =
        split_axes(path, "space directions", fl->space_directions, dimension, tok, len, err);
    if (st)
        return st;
    double col[3][3] = {{0}};
    int known[3] = {0, 0, 0}, count = 0;
    for (int a = 0; a < 3; a++) {
        if (axis[a] < 0)
            continue;
        const char *t = tok[axis[a]];
        size_t l = (size_t)len[axis[a]];
        if (l == 4 && strncasecmp(t, "none", 4) == 0)
            continue;
        double v[8];
        if (parse_vector(t, l, v) != 3)
            return ISOSURF_OK; /* not a 3-D space: axis-aligned, as before */
        for (int c = 0; c < 3; c++)
            col[a][c] = v[c];
        known[a] = 1;
        count++;
    }
    ISOSURF_RETURN_IF(count < 2 && dimension >= 2, err, ISOSURF_ERR_FORMAT,
                      "%s: space directions: '%s': fewer than two spatial axes have a vector",
                      path, fl->space_directions);
    for (int a = 0; a < 3; a++) {
        if (known[a])
            continue;
        if (count < 2) { /* one axis: complete it with unit axes */
            col[a][a] = 1.0;
            continue;
        }
        const double *p = col[(a + 1) % 3], *q = col[(a + 2) % 3];
        double n[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                       p[0] * q[1] - p[1] * q[0]};
        double m = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int c = 0; c < 3 && m > 0; c++)
            col[a][c] = n[c] / m * L->spacing[a];
    }
    if (negate_x) {
        for (int a = 0; a < 3; a++)
            col[a][0] = -col[a][0];
        L->origin[0] = -L->origin[0];
    }
    double spacing[3] = {L->spacing[0], L->spacing[1], L->spacing[2]};
    st = isosurf__vol_orient(path, "space directions", L, space, col, 1, err);
    for (int a = 0; a < 3; a++)
        if (!known[a])
            L->spacing[a] = spacing[a]; /* the completed axis keeps its spacing */
    return st;
}

static isosurf_status parse_skips(const char *path, const nrrd_fields *fl, isosurf_vol_layout *L,
                                  isosurf_error *err)
{
    int64_t v;
    int overflow;
    if (NRRD_SEEN(fl, F_LINE_SKIP)) {
        ISOSURF_RETURN_IF(!parse_int(fl->line_skip, strlen(fl->line_skip), &v, &overflow) || v < 0,
                          err, ISOSURF_ERR_FORMAT,
                          "%s: line skip: '%s' must be a non-negative integer", path,
                          fl->line_skip);
        L->line_skip = (uint64_t)v;
    }
    if (!NRRD_SEEN(fl, F_BYTE_SKIP))
        return ISOSURF_OK;
    ISOSURF_RETURN_IF(!parse_int(fl->byte_skip, strlen(fl->byte_skip), &v, &overflow) || v < -1,
                      err, ISOSURF_ERR_FORMAT, "%s: byte skip: '%s' must be -1 or at least 0", path,
                      fl->byte_skip);
    if (v == -1) {
        ISOSURF_RETURN_IF(L->encoding != ISOSURF_VOL_ENC_RAW, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: byte skip: -1 is only supported with raw encoding", path);
        L->data_at_end = 1;
    } else if (L->encoding == ISOSURF_VOL_ENC_GZIP) {
        L->skip_after_decode = (uint64_t)v;
    } else {
        L->byte_skip = (uint64_t)v;
    }
    return ISOSURF_OK;
}

/* Resolves "data file" against the header's folder. */
static isosurf_status parse_data_file(const char *path, const char *value, isosurf_vol_layout *L,
                                      isosurf_error *err)
{
    ISOSURF_RETURN_IF(!*value, err, ISOSURF_ERR_FORMAT, "%s: data file: empty value", path);
    ISOSURF_RETURN_IF(
        strncmp(value, "LIST", 4) == 0 || strchr(value, '%'), err, ISOSURF_ERR_UNSUPPORTED,
        "%s: data file: '%s': data split over several files is not supported", path, value);
    const char *slash = strrchr(path, '/');
    int dir_len = value[0] == '/' || !slash ? 0 : (int)(slash - path) + 1;
    int n = snprintf(L->data_path, sizeof L->data_path, "%.*s%s", dir_len, path, value);
    ISOSURF_RETURN_IF(n < 0 || (size_t)n >= sizeof L->data_path, err, ISOSURF_ERR_FORMAT,
                      "%s: data file: path too long", path);
    return ISOSURF_OK;
}

static isosurf_status parse_endian(const char *path, const nrrd_fields *fl, isosurf_vol_layout *L,
                                   isosurf_error *err)
{
    if (NRRD_SEEN(fl, F_ENDIAN)) {
        L->big_endian = in_list("|big|", fl->endian);
        ISOSURF_RETURN_IF(!L->big_endian && !in_list("|little|", fl->endian), err,
                          ISOSURF_ERR_FORMAT, "%s: endian: '%s' is not little or big", path,
                          fl->endian);
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(isosurf_dtype_size(L->dtype) > 1 && L->encoding != ISOSURF_VOL_ENC_ASCII, err,
                      ISOSURF_ERR_FORMAT,
                      "%s: missing field 'endian' (required for %s samples in %s encoding)", path,
                      fl->type, fl->encoding);
    return ISOSURF_OK;
}

static isosurf_status interpret(const char *path, const nrrd_fields *fl, uint64_t data_start,
                                int blank, isosurf_vol_layout *L, isosurf_error *err)
{
    static const char *required[] = {"dimension", "type", "sizes", "encoding"};
    for (int b = F_DIMENSION; b <= F_ENCODING; b++)
        ISOSURF_RETURN_IF(!NRRD_SEEN(fl, b), err, ISOSURF_ERR_FORMAT,
                          "%s: missing required field '%s'", path, required[b]);
    isosurf_status st;
    int64_t dimension;
    int overflow, axis[3];
    uint64_t sizes[NRRD_AXES_MAX];
    ISOSURF_RETURN_IF(!parse_int(fl->dimension, strlen(fl->dimension), &dimension, &overflow) ||
                          dimension < 1 || dimension > NRRD_AXES_MAX,
                      err, ISOSURF_ERR_FORMAT, "%s: dimension: '%s' is not between 1 and %d", path,
                      fl->dimension, NRRD_AXES_MAX);
    int dim = (int)dimension;
    if ((st = parse_type(path, fl->type, &L->dtype, err)) ||
        (st = parse_encoding(path, fl->encoding, &L->encoding, err)) ||
        (st = parse_endian(path, fl, L, err)) ||
        (st = parse_sizes(path, fl->sizes, dim, sizes, err)) ||
        (st = pick_axes(path, fl, dim, sizes, axis, err)) ||
        (st = parse_dims(path, fl, sizes, axis, L->dtype, L, err)) ||
        (st = parse_spacing(path, fl, dim, axis, L, err)) ||
        (st = parse_origin(path, fl, dim, axis, L, err)) ||
        (st = parse_orientation(path, fl, dim, axis, L, err)))
        return st;
    if (NRRD_SEEN(fl, F_DATA_FILE)) {
        if ((st = parse_data_file(path, fl->data_file, L, err)) != ISOSURF_OK)
            return st;
        L->data_offset = 0;
    } else {
        ISOSURF_RETURN_IF(!blank, err, ISOSURF_ERR_FORMAT,
                          "%s: the header has no 'data file' field and no blank line before "
                          "attached data",
                          path);
        L->data_offset = data_start;
    }
    return parse_skips(path, fl, L, err);
}

isosurf_status isosurf__nrrd_layout(const char *path, const isosurf_read_options *options,
                                   isosurf_vol_layout *L, isosurf_error *err)
{
    const isosurf_allocator *allocator = options->allocator;
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    size_t n = f.size < NRRD_HEADER_MAX ? (size_t)f.size : NRRD_HEADER_MAX, got = 0;
    int whole = f.size <= NRRD_HEADER_MAX;
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    char *text = isosurf__alloc(&a, n + 1);
    nrrd_fields *fl = isosurf__calloc(&a, 1, sizeof *fl);
    if (!text || !fl)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for the header", path);
    else
        st = isosurf__vol_file_read_at(&f, 0, text, n, &got, err);
    isosurf__vol_file_close(&f);
    uint64_t data_start = 0;
    int blank = 0;
    if (!st)
        st = scan_header(path, text, got, whole && got == n, fl, &data_start, &blank, err);
    if (!st)
        st = interpret(path, fl, data_start, blank, L, err);
    isosurf__free(&a, text);
    isosurf__free(&a, fl);
    return st;
}

/* ---- writing -------------------------------------------------------------- */

static const char *nrrd_type_name(isosurf_dtype dtype)
{
    static const char *names[ISOSURF_DTYPE_COUNT] = {"uchar", "signed char", "ushort", "short",
                                                     "uint",  "int",         "float",  "double"};
    return names[dtype];
}

#define NRRD_HEADER_FMT                                                                        \
    "NRRD0004\n# written by isosurf %s\ntype: %s\ndimension: 3\nspace dimension: 3\n"            \
    "sizes: %zu %zu %zu\nspace directions: (%.17g,0,0) (0,%.17g,0) (0,0,%.17g)\n"              \
    "space origin: (%.17g,%.17g,%.17g)\nendian: little\nencoding: %s\n%s\n"

/* `level`: NULL, or the "isosurf level:=" key/value line to add. */
static isosurf_status write_header(isosurf_atomic_file *f, const isosurf_volume *v,
                                   const char *encoding, const double *level, isosurf_error *err)
{
    double s[3];
    for (int a = 0; a < 3; a++)
        s[a] = v->spacing[a] == 0 ? 1.0 : v->spacing[a];
    char kv[128] = "";
    if (level) {
        /* The key/value line, then a comment that pads the header to a
         * multiple of 8 bytes, so the samples stay aligned for mapping
         * (ISOSURF_READ_MAP) as without the line. */
        int base = snprintf(NULL, 0, NRRD_HEADER_FMT, ISOSURF_VERSION_STRING,
                            nrrd_type_name(v->dtype), v->dims[0], v->dims[1], v->dims[2], s[0],
                            s[1], s[2], v->origin[0], v->origin[1], v->origin[2], encoding, "");
        int n = snprintf(kv, sizeof kv, "isosurf level:=%.17g\n", *level);
        int pad = (8 - (base + n + 2) % 8) % 8; /* "#" + pad spaces + "\n" */
        if (base > 0 && n > 0)
            snprintf(kv + n, sizeof kv - (size_t)n, "#%*s\n", pad, "");
    }
    return isosurf__atomic_printf(f, err, NRRD_HEADER_FMT, ISOSURF_VERSION_STRING,
                                  nrrd_type_name(v->dtype), v->dims[0], v->dims[1], v->dims[2],
                                  s[0], s[1], s[2], v->origin[0], v->origin[1], v->origin[2],
                                  encoding, kv);
}

isosurf_status isosurf__nrrd_write(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                  isosurf_error *err)
{
    return isosurf__nrrd_write_level(f, v, flags, NULL, err);
}

isosurf_status isosurf__nrrd_write_level(isosurf_atomic_file *f, const isosurf_volume *v,
                                        unsigned flags, const double *level, isosurf_error *err)
{
    const char *encoding = (flags & ISOSURF_WRITE_GZIP)    ? "gzip"
                           : (flags & ISOSURF_WRITE_ASCII) ? "ascii"
                                                           : "raw";
    isosurf_status st = write_header(f, v, encoding, level, err);
    if (st)
        return st;
    if (flags & ISOSURF_WRITE_ASCII)
        return isosurf__vol_write_ascii(f, v, err);
    if (flags & ISOSURF_WRITE_GZIP)
        return isosurf__vol_write_gzip(f, NULL, 0, v, err);
    return isosurf__vol_write_samples(f, NULL, v, err);
}
