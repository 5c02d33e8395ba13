/* json.c - the --json writer (see json.h). */
#include "json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cli_json_init(cli_json *j, FILE *fp)
{
    memset(j, 0, sizeof *j);
    j->fp = fp;
}

static void indent(cli_json *j)
{
    fputc('\n', j->fp);
    for (int i = 0; i < j->depth; i++)
        fputs("  ", j->fp);
}

/* Separator before a value or key: nothing after a key, "," before the
 * next key of an object (which then starts a line), ", " in an array. */
static void before_value(cli_json *j)
{
    if (j->after_key) {
        j->after_key = 0;
        return;
    }
    if (j->depth > 0) {
        if (j->count[j->depth - 1] > 0)
            fputs(j->is_object[j->depth - 1] ? "," : ", ", j->fp);
        j->count[j->depth - 1]++;
    }
}

static void begin(cli_json *j, char open, int is_object)
{
    before_value(j);
    fputc(open, j->fp);
    if (j->depth < CLI_JSON_MAX_DEPTH) {
        j->is_object[j->depth] = (char)is_object;
        j->count[j->depth] = 0;
        j->depth++;
    }
}

static void end(cli_json *j, char close)
{
    if (j->depth == 0)
        return;
    j->depth--;
    if (j->is_object[j->depth] && j->count[j->depth] > 0)
        indent(j);
    fputc(close, j->fp);
}

void cli_json_begin_object(cli_json *j) { begin(j, '{', 1); }
void cli_json_end_object(cli_json *j) { end(j, '}'); }
void cli_json_begin_array(cli_json *j) { begin(j, '[', 0); }
void cli_json_end_array(cli_json *j) { end(j, ']'); }

/* Length of the valid UTF-8 sequence at s (1 to 4), or 0 if invalid. */
static size_t utf8_len(const unsigned char *s)
{
    unsigned c = s[0];
    size_t n;
    unsigned min;
    if (c < 0x80)
        return 1;
    if (c >= 0xc2 && c <= 0xdf)
        n = 2, min = 0x80;
    else if (c >= 0xe0 && c <= 0xef)
        n = 3, min = 0x800;
    else if (c >= 0xf0 && c <= 0xf4)
        n = 4, min = 0x10000;
    else
        return 0;
    unsigned cp = c & (0x3fu >> (n - 1));
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        cp = (cp << 6) | (s[i] & 0x3fu);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    return n;
}

static void write_escaped(FILE *fp, const char *str)
{
    const unsigned char *s = (const unsigned char *)str;
    fputc('"', fp);
    while (*s) {
        unsigned c = *s;
        size_t n = utf8_len(s);
        if (n == 0) {
            fputs("\\ufffd", fp);
            s++;
            continue;
        }
        if (n > 1) {
            fwrite(s, 1, n, fp);
            s += n;
            continue;
        }
        switch (c) {
        case '"': fputs("\\\"", fp); break;
        case '\\': fputs("\\\\", fp); break;
        case '\n': fputs("\\n", fp); break;
        case '\r': fputs("\\r", fp); break;
        case '\t': fputs("\\t", fp); break;
        case '\b': fputs("\\b", fp); break;
        case '\f': fputs("\\f", fp); break;
        default:
            if (c < 0x20 || c == 0x7f)
                fprintf(fp, "\\u%04x", c);
            else
                fputc((int)c, fp);
        }
        s++;
    }
    fputc('"', fp);
}

void cli_json_key(cli_json *j, const char *key)
{
    before_value(j);
    indent(j);
    write_escaped(j->fp, key);
    fputs(": ", j->fp);
    j->after_key = 1;
}

void cli_json_string(cli_json *j, const char *s)
{
    before_value(j);
    if (s)
        write_escaped(j->fp, s);
    else
        fputs("null", j->fp);
}

/* Writes the shortest %.Ng (N <= max_digits) that reads back as v, in full
 * (-300, 0.0001) where %g chose an exponent for a number whose exponent is
 * in -7..20 (JavaScript's rule): the same significant digits either way. */
static void write_number(FILE *fp, double v, int max_digits, int is_float)
{
    char buf[64];
    int digits = 1;
    for (; digits <= max_digits; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, v);
        double back = strtod(buf, NULL);
        if (is_float ? (float)back == (float)v : back == v)
            break;
    }
    const char *e = strchr(buf, 'e');
    if (e) {
        int exp = atoi(e + 1);
        /* The significant digits %g printed (it drops trailing zeros). */
        int sig = 0;
        for (const char *p = buf; p < e; p++)
            sig += *p >= '0' && *p <= '9';
        if (exp >= -7 && exp <= 20) {
            int decimals = sig - 1 - exp;
            snprintf(buf, sizeof buf, "%.*f", decimals > 0 ? decimals : 0, v);
        }
    }
    fputs(buf, fp);
}

void cli_json_double(cli_json *j, double v)
{
    before_value(j);
    if (!isfinite(v))
        fputs("null", j->fp);
    else
        write_number(j->fp, v, 17, 0);
}

void cli_json_float(cli_json *j, float v)
{
    before_value(j);
    if (!isfinite(v))
        fputs("null", j->fp);
    else
        write_number(j->fp, (double)v, 9, 1);
}

void cli_json_uint(cli_json *j, uint64_t v)
{
    before_value(j);
    fprintf(j->fp, "%llu", (unsigned long long)v);
}

void cli_json_int(cli_json *j, long long v)
{
    before_value(j);
    fprintf(j->fp, "%lld", v);
}

void cli_json_bool(cli_json *j, int v)
{
    before_value(j);
    fputs(v ? "true" : "false", j->fp);
}

void cli_json_null(cli_json *j)
{
    before_value(j);
    fputs("null", j->fp);
}

void cli_json_kv_string(cli_json *j, const char *key, const char *s)
{
    cli_json_key(j, key);
    cli_json_string(j, s);
}

void cli_json_kv_double(cli_json *j, const char *key, double v)
{
    cli_json_key(j, key);
    cli_json_double(j, v);
}

void cli_json_kv_uint(cli_json *j, const char *key, uint64_t v)
{
    cli_json_key(j, key);
    cli_json_uint(j, v);
}

void cli_json_kv_int(cli_json *j, const char *key, long long v)
{
    cli_json_key(j, key);
    cli_json_int(j, v);
}

void cli_json_kv_bool(cli_json *j, const char *key, int v)
{
    cli_json_key(j, key);
    cli_json_bool(j, v);
}

void cli_json_kv_double3(cli_json *j, const char *key, const double v[3])
{
    cli_json_key(j, key);
    cli_json_begin_array(j);
    for (int i = 0; i < 3; i++)
        cli_json_double(j, v[i]);
    cli_json_end_array(j);
}

void cli_json_kv_size3(cli_json *j, const char *key, const size_t v[3])
{
    cli_json_key(j, key);
    cli_json_begin_array(j);
    for (int i = 0; i < 3; i++)
        cli_json_uint(j, (uint64_t)v[i]);
    cli_json_end_array(j);
}

void cli_json_finish(cli_json *j) { fputc('\n', j->fp); }
