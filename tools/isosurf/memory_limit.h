/*
 * memory_limit.h - `--max-memory SIZE` for `isosurf extract`: parsing sizes
 * and the default limit (the kernel's estimate of available memory), so a
 * run that would not fit fails with a message instead of being killed.
 */
#ifndef ISOSURF_CLI_MEMORY_LIMIT_H
#define ISOSURF_CLI_MEMORY_LIMIT_H

#include <stddef.h>

#include "isosurf.h"

/* Parses "123", "512K", "64M", "1.5G", "2T" (binary units; a trailing "B" or
 * "iB" is allowed, any case). Returns 1 and a size >= 1, or 0. */
int cli_parse_size(const char *s, size_t *out);

/* MemAvailable from /proc/meminfo in bytes; 0 when unknown (no limit). */
size_t cli_available_memory(void);

/* After a TOO_LARGE "memory limit" failure: one stderr line saying where the
 * limit came from, how much of it the volume takes, and how to change it. */
void cli_memory_hint(size_t limit, int from_option, size_t volume_bytes);

/* The budget every library call of a command allocates from, so that each
 * stage after the volume's reading (extraction, label surfaces, smoothing,
 * decimation, checks) stays within the limit: `limit` (--max-memory or the
 * available memory) less `volume_bytes` (already in memory). */
void cli_memory_budget_start(size_t limit, int from_option, size_t volume_bytes);

/* With 0, the budget counts without refusing, until called with 1: for the
 * extraction, which checks its own estimate (mesh and working memory)
 * against the limit before it allocates, with a better message. */
void cli_memory_budget_enforce(int on);

/* &budget.allocator once started, else NULL (the default allocator). */
const isosurf_allocator *cli_memory_allocator(void);

/* After a failed call: 1 when the budget refused an allocation, with the
 * stage's message (`message`, the library's, names it), the need and the
 * limit printed; else 0 and nothing printed. */
int cli_memory_budget_refused(const char *what, const char *message);

#endif /* ISOSURF_CLI_MEMORY_LIMIT_H */
