/*
 * args.h - command-line plumbing for the isosurf tool: an argv cursor that
 * understands "--opt VALUE", "--opt=VALUE" and "--", strict number parsing,
 * and the usage / failure message helpers with the tool's exit codes.
 */
#ifndef ISOSURF_CLI_ARGS_H
#define ISOSURF_CLI_ARGS_H

#include <stddef.h>
#include <stdint.h>

/* Exit codes (DESIGN.md): success, bad input or runtime failure, usage. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

#if defined(__GNUC__) || defined(__clang__)
#define CLI_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define CLI_PRINTF(fmt, args)
#endif

/* A cursor over one command's arguments (argv[0] is the command name). */
typedef struct cli_args {
    int argc;
    char **argv;
    int pos;                /* next argv index to look at */
    int options_done;       /* "--" seen: everything after is positional */
    const char *cmd;        /* command name, for messages */
    const char *inline_val; /* the VALUE of "--opt=VALUE", or NULL */
    char name[64];          /* the option name of the current argument */
} cli_args;

void cli_args_init(cli_args *a, const char *cmd, int argc, char **argv);

/* Returns the next argument, or NULL at the end. For an option, *is_option
 * is set and the returned string is the name alone ("--level" for
 * "--level=3"; the "=3" is kept for cli_args_value). */
const char *cli_args_next(cli_args *a, int *is_option);

/* The value of the current option `opt`: its "=VALUE" or the next argument
 * (which may start with '-', so "-l -0.5" works). NULL after printing a
 * usage error when there is none. */
const char *cli_args_value(cli_args *a);

/* For an option that takes no value: 1 if fine, 0 after printing a usage
 * error for "--flag=VALUE". */
int cli_args_flag(cli_args *a);

/* The -o/--output FILE and -q/--quiet options every writing command takes:
 * 0 if `opt` was one of them (stored), 1 if not, CLI_USAGE after printing. */
int cli_output_option(cli_args *a, const char *opt, const char **out, int *quiet);

/* Strict parsers: the whole string must be consumed, no leading space, no
 * sign on unsigned values; 1 on success, 0 otherwise. */
int cli_parse_double(const char *s, double *out);  /* finite values only */
int cli_parse_u64(const char *s, uint64_t *out);
int cli_parse_int(const char *s, long long lo, long long hi, long long *out);
/* "A,B,C" forms. */
int cli_parse_size3(const char *s, size_t out[3]);   /* each >= 1 */
int cli_parse_double3(const char *s, double out[3]); /* finite */

/* "isosurf: CMD: message" plus a hint to run help; returns CLI_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) CLI_PRINTF(2, 3);
/* "isosurf: message"; returns CLI_FAIL. */
int cli_fail(const char *fmt, ...) CLI_PRINTF(1, 2);
/* "isosurf: warning: message"; always printed. */
void cli_warn(const char *fmt, ...) CLI_PRINTF(1, 2);
/* "isosurf: message" unless quiet. */
void cli_note(int quiet, const char *fmt, ...) CLI_PRINTF(2, 3);

/* 1 if `path` ends with `suffix`, ignoring ASCII case. */
int cli_ends_with(const char *path, const char *suffix);

/* Seconds on the monotonic clock. */
double cli_now(void);

#endif /* ISOSURF_CLI_ARGS_H */
