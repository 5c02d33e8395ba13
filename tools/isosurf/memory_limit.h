/*
 * memory_limit.h - `--max-memory SIZE` for `isosurf extract`: parsing sizes
 * and the default limit (the kernel's estimate of available memory), so a
 * run that would not fit fails with a message instead of being killed.
 */
#ifndef ISOSURF_CLI_MEMORY_LIMIT_H
#define ISOSURF_CLI_MEMORY_LIMIT_H

#include <stddef.h>

/* Parses "123", "512K", "64M", "1.5G", "2T" (binary units; a trailing "B" or
 * "iB" is allowed, any case). Returns 1 and a size >= 1, or 0. */
int cli_parse_size(const char *s, size_t *out);

/* MemAvailable from /proc/meminfo in bytes; 0 when unknown (no limit). */
size_t cli_available_memory(void);

/* After a TOO_LARGE "memory limit" failure: one stderr line saying where the
 * limit came from, how much of it the volume takes, and how to change it. */
void cli_memory_hint(size_t limit, int from_option, size_t volume_bytes);

#endif /* ISOSURF_CLI_MEMORY_LIMIT_H */
