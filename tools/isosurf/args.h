/*
 * args.h - command-line plumbing for the isosurf tool: an argv cursor that
 * understands "--opt VALUE", "--opt=VALUE" and "--", strict number parsing,
 * and the usage / failure message helpers with the tool's exit codes.
 */
#ifndef ISOSURF_CLI_ARGS_H
#define ISOSURF_CLI_ARGS_H

#include <stddef.h> /* offsetof, for the option rows */
#include <stdint.h>

#include "isosurf.h" /* ISOSURF_MAX_THREADS */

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

/*
 * Option tables: each command lists its options one row each, like zstd's
 * programs/zstdcli.c, instead of a names[] array and a switch on its index.
 * A row names the option (long and short spelling), says whether it takes a
 * value, and what it does: set an int field to 1, OR bits into an unsigned
 * field, store the value string in a `const char *` field (each at `offset`
 * in the table's target struct), or call `parse` on the target. The help
 * text stays in main.c's per-command pages, whose bytes are a contract.
 */
typedef enum cli_option_kind {
    CLI_OPTION_SET,    /* flag: the int at `offset` becomes 1 */
    CLI_OPTION_BITS,   /* flag: `bits` ORed into the unsigned at `offset` */
    CLI_OPTION_FLAG,   /* flag: parse(target, a, NULL) */
    CLI_OPTION_STRING, /* value: stored in the const char * at `offset` */
    CLI_OPTION_VALUE,  /* value: parse(target, a, value) */
    CLI_OPTION_REFUSE  /* parse(target, a, NULL) before any value is read */
} cli_option_kind;

/* Returns 0 when the option is taken, else the exit code (after printing). */
typedef int (*cli_option_parse_fn)(void *target, cli_args *a, const char *value);

typedef struct cli_option {
    const char *name;          /* "--level" */
    const char *short_name;    /* "-l", or NULL */
    cli_option_kind kind;
    size_t offset;             /* SET, BITS, STRING: the field inside the target */
    unsigned bits;             /* BITS */
    cli_option_parse_fn parse; /* FLAG, VALUE, REFUSE */
} cli_option;

/* Rows; TYPE is the target struct, FIELD one of its members. */
#define CLI_OPT_SET(name, short_name, type, field)                                               \
    {name, short_name, CLI_OPTION_SET, offsetof(type, field), 0, NULL}
#define CLI_OPT_BITS(name, short_name, type, field, bits)                                        \
    {name, short_name, CLI_OPTION_BITS, offsetof(type, field), bits, NULL}
#define CLI_OPT_STRING(name, short_name, type, field)                                            \
    {name, short_name, CLI_OPTION_STRING, offsetof(type, field), 0, NULL}
#define CLI_OPT_FLAG(name, short_name, fn) {name, short_name, CLI_OPTION_FLAG, 0, 0, fn}
#define CLI_OPT_VALUE(name, short_name, fn) {name, short_name, CLI_OPTION_VALUE, 0, 0, fn}
#define CLI_OPT_REFUSE(name, fn) {name, NULL, CLI_OPTION_REFUSE, 0, 0, fn}

/* A table and the struct its rows write into. */
typedef struct cli_option_table {
    const cli_option *options;
    size_t count;
    void *target;
} cli_option_table;

#define CLI_OPTION_TABLE(rows, target) {rows, sizeof rows / sizeof rows[0], target}

/* Looks `opt` up in `tables` (in order) and applies its row: 0 when taken,
 * 1 when no table has it, else the exit code after printing. */
int cli_options_apply(const cli_option_table *tables, size_t count, cli_args *a, const char *opt);
/* The current argument as a short option with its value attached ("-l50" is
 * "-l 50"): 0 when taken, 1 when it is not such an option (no table has
 * its first two characters as a short option that takes a value), else the
 * exit code after printing. */
int cli_options_apply_attached(const cli_option_table *tables, size_t count, cli_args *a);
/* The name among `names` (NULLs skipped) a mistyped `word` most likely
 * meant: at most 1 edit for 4..8 letters, 2 from 9, none below 4; NULL
 * when none is that close. */
const char *cli_closest_name(const char *word, const char *const *names, size_t count);
/* cli_closest_name over the long names of `tables` and --help. */
const char *cli_options_closest(const cli_option_table *tables, size_t count, const char *opt);

/* The -o/--output FILE and -q/--quiet options of the writing commands, for
 * a target struct that has `const char *out` and `int quiet`. */
#define CLI_OPT_OUTPUT(type) CLI_OPT_STRING("--output", "-o", type, out)
#define CLI_OPT_QUIET(type) CLI_OPT_SET("--quiet", "-q", type, quiet)

/* Strict parsers: the whole string must be consumed, no leading space, no
 * sign on unsigned values; 1 on success, 0 otherwise. */
int cli_parse_double(const char *s, double *out);  /* finite values only */
int cli_parse_u64(const char *s, uint64_t *out);
int cli_parse_int(const char *s, long long lo, long long hi, long long *out);
/* --threads N: an integer in 0..CLI_MAX_THREADS (0: all cores) into
 * *threads; 0, or CLI_USAGE after printing a message that names a->cmd. */
#define CLI_MAX_THREADS ISOSURF_MAX_THREADS
int cli_parse_threads(cli_args *a, const char *s, int *threads);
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
