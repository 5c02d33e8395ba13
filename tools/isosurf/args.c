/* args.c - argv cursor, strict number parsing and message helpers. */
#include "args.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void cli_args_init(cli_args *a, const char *cmd, int argc, char **argv)
{
    memset(a, 0, sizeof *a);
    a->argc = argc;
    a->argv = argv;
    a->pos = 1;
    a->cmd = cmd;
}

static int is_option_text(const char *s) { return s[0] == '-' && s[1] != '\0'; }

const char *cli_args_next(cli_args *a, int *is_option)
{
    a->inline_val = NULL;
    a->name[0] = '\0';
    while (a->pos < a->argc) {
        const char *arg = a->argv[a->pos++];
        if (a->options_done || !is_option_text(arg)) {
            *is_option = 0;
            return arg;
        }
        if (strcmp(arg, "--") == 0) {
            a->options_done = 1;
            continue;
        }
        size_t len = strlen(arg);
        const char *eq = arg[1] == '-' ? strchr(arg, '=') : NULL;
        if (eq) {
            len = (size_t)(eq - arg);
            a->inline_val = eq + 1;
        }
        if (len >= sizeof a->name)
            len = sizeof a->name - 1;
        memcpy(a->name, arg, len);
        a->name[len] = '\0';
        *is_option = 1;
        return a->name;
    }
    return NULL;
}

const char *cli_args_value(cli_args *a)
{
    if (a->inline_val)
        return a->inline_val;
    if (a->pos < a->argc)
        return a->argv[a->pos++];
    cli_usage_error(a->cmd, "option %s needs a value", a->name);
    return NULL;
}

int cli_args_flag(cli_args *a)
{
    if (!a->inline_val)
        return 1;
    cli_usage_error(a->cmd, "option %s takes no value", a->name);
    return 0;
}

int cli_parse_double(const char *s, double *out)
{
    if (!s || s[0] == '\0' || isspace((unsigned char)s[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v))
        return 0;
    if (errno == ERANGE && fabs(v) > 1.0)
        return 0; /* overflow; underflow to a tiny value is fine */
    *out = v;
    return 1;
}

int cli_parse_u64(const char *s, uint64_t *out)
{
    if (!s || !isdigit((unsigned char)s[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (errno == ERANGE || *end != '\0')
        return 0;
    *out = (uint64_t)v;
    return 1;
}

int cli_parse_int(const char *s, long long lo, long long hi, long long *out)
{
    if (!s)
        return 0;
    const char *digits = s[0] == '-' || s[0] == '+' ? s + 1 : s;
    if (!isdigit((unsigned char)digits[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (errno == ERANGE || *end != '\0' || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

int cli_parse_threads(cli_args *a, const char *s, int *threads)
{
    long long n;
    if (!cli_parse_int(s, 0, CLI_MAX_THREADS, &n))
        return cli_usage_error(a->cmd, "--threads: expected an integer in 0..%d (0: all cores), "
                               "got '%s'", CLI_MAX_THREADS, s);
    *threads = (int)n;
    return 0;
}

/* Splits "A,B,C" into three NUL-terminated parts inside `buf`. */
static int split3(const char *s, char *buf, size_t cap, char *parts[3])
{
    if (!s || strlen(s) >= cap)
        return 0;
    strcpy(buf, s);
    parts[0] = buf;
    for (int i = 1; i < 3; i++) {
        char *comma = strchr(parts[i - 1], ',');
        if (!comma)
            return 0;
        *comma = '\0';
        parts[i] = comma + 1;
    }
    return strchr(parts[2], ',') == NULL;
}

int cli_parse_size3(const char *s, size_t out[3])
{
    char buf[128], *parts[3];
    if (!split3(s, buf, sizeof buf, parts))
        return 0;
    for (int i = 0; i < 3; i++) {
        uint64_t v;
        if (!cli_parse_u64(parts[i], &v) || v < 1 || v > (uint64_t)SIZE_MAX)
            return 0;
        out[i] = (size_t)v;
    }
    return 1;
}

int cli_parse_double3(const char *s, double out[3])
{
    char buf[256], *parts[3];
    if (!split3(s, buf, sizeof buf, parts))
        return 0;
    for (int i = 0; i < 3; i++)
        if (!cli_parse_double(parts[i], &out[i]))
            return 0;
    return 1;
}

/* "isosurf: [CMD: ][KIND]message\n" on stderr. */
static void vmessage(const char *cmd, const char *kind, const char *fmt, va_list ap)
    CLI_PRINTF(3, 0);

static void vmessage(const char *cmd, const char *kind, const char *fmt, va_list ap)
{
    fputs("isosurf: ", stderr);
    if (cmd)
        fprintf(stderr, "%s: ", cmd);
    fputs(kind, stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cmd, "", fmt, ap);
    va_end(ap);
    if (cmd)
        fprintf(stderr, "Try 'isosurf help %s'.\n", cmd);
    else
        fputs("Try 'isosurf help'.\n", stderr);
    return CLI_USAGE;
}

int cli_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(NULL, "", fmt, ap);
    va_end(ap);
    return CLI_FAIL;
}

void cli_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(NULL, "warning: ", fmt, ap);
    va_end(ap);
}

void cli_note(int quiet, const char *fmt, ...)
{
    if (quiet)
        return;
    va_list ap;
    va_start(ap, fmt);
    vmessage(NULL, "", fmt, ap);
    va_end(ap);
}

int cli_ends_with(const char *path, const char *suffix)
{
    size_t n = strlen(path), m = strlen(suffix);
    if (m > n)
        return 0;
    const char *tail = path + n - m;
    for (size_t i = 0; i < m; i++)
        if (tolower((unsigned char)tail[i]) != tolower((unsigned char)suffix[i]))
            return 0;
    return 1;
}

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int option_named(const cli_option *o, const char *opt)
{
    return strcmp(opt, o->name) == 0 || (o->short_name && strcmp(opt, o->short_name) == 0);
}

/* Applies one row to `target`. */
static int apply_row(const cli_option *o, void *target, cli_args *a)
{
    char *field = (char *)target + o->offset;
    const char *value = NULL;
    switch (o->kind) {
    case CLI_OPTION_REFUSE:
        return o->parse(target, a, NULL);
    case CLI_OPTION_STRING:
    case CLI_OPTION_VALUE:
        if (!(value = cli_args_value(a)))
            return CLI_USAGE;
        if (o->kind == CLI_OPTION_VALUE)
            return o->parse(target, a, value);
        memcpy(field, &value, sizeof value);
        return 0;
    default:
        break;
    }
    if (!cli_args_flag(a))
        return CLI_USAGE;
    if (o->kind == CLI_OPTION_FLAG)
        return o->parse(target, a, NULL);
    if (o->kind == CLI_OPTION_BITS) {
        unsigned bits;
        memcpy(&bits, field, sizeof bits);
        bits |= o->bits;
        memcpy(field, &bits, sizeof bits);
    } else {
        int one = 1;
        memcpy(field, &one, sizeof one);
    }
    return 0;
}

int cli_options_apply(const cli_option_table *tables, size_t count, cli_args *a, const char *opt)
{
    for (size_t t = 0; t < count; t++)
        for (size_t i = 0; i < tables[t].count; i++)
            if (option_named(&tables[t].options[i], opt))
                return apply_row(&tables[t].options[i], tables[t].target, a);
    return 1;
}

/* Levenshtein distance of a and b, capped at 9 (names are short). */
static int edit_distance(const char *a, const char *b)
{
    size_t n = strlen(b);
    if (strlen(a) > 63 || n > 63)
        return 9;
    int row[64];
    for (size_t j = 0; j <= n; j++)
        row[j] = (int)j;
    for (size_t i = 1; a[i - 1]; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= n; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[n] < 9 ? row[n] : 9;
}

const char *cli_closest_name(const char *word, const char *const *names, size_t count)
{
    const char *best = NULL;
    int best_d = 9;
    size_t len = strlen(word);
    /* Up to 2 edits, and fewer than a third of the word's letters. */
    int limit = len >= 9 ? 2 : len >= 4 ? 1 : 0;
    for (size_t i = 0; i < count; i++) {
        if (!names[i])
            continue;
        int d = edit_distance(word, names[i]);
        if (d <= limit && d < best_d) {
            best_d = d;
            best = names[i];
        }
    }
    return best;
}

const char *cli_options_closest(const cli_option_table *tables, size_t count, const char *opt)
{
    const char *names[256];
    size_t n = 0;
    for (size_t t = 0; t < count; t++)
        for (size_t i = 0; i < tables[t].count && n < 256; i++)
            names[n++] = tables[t].options[i].name;
    if (n < 256)
        names[n++] = "--help";
    return cli_closest_name(opt, names, n);
}

int cli_options_apply_attached(const cli_option_table *tables, size_t count, cli_args *a)
{
    const char *arg = a->argv[a->pos - 1];
    if (arg[0] != '-' || arg[1] == '-' || arg[1] == '\0' || arg[2] == '\0' || a->inline_val)
        return 1;
    char name[3] = {'-', arg[1], '\0'};
    for (size_t t = 0; t < count; t++)
        for (size_t i = 0; i < tables[t].count; i++) {
            const cli_option *o = &tables[t].options[i];
            if (!o->short_name || strcmp(o->short_name, name) != 0)
                continue;
            if (o->kind != CLI_OPTION_STRING && o->kind != CLI_OPTION_VALUE)
                return 1; /* a flag: "-qx" is not "-q x" */
            memcpy(a->name, name, sizeof name);
            a->inline_val = arg + 2;
            return apply_row(o, tables[t].target, a);
        }
    return 1;
}
