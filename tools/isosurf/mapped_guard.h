/*
 * mapped_guard.h - a mapped input that another process truncates makes the
 * next read of a page past its new end raise SIGBUS. The guard turns that
 * into the tool's failure: "INPUT: the file was truncated while it was read",
 * the pending outputs removed, exit 1, instead of a killed process.
 */
#ifndef ISOSURF_CLI_MAPPED_GUARD_H
#define ISOSURF_CLI_MAPPED_GUARD_H

/* Guards the rest of the process's reads of the mapping of `path` (kept,
 * not copied: it must outlive the command). */
void cli_guard_mapped_input(const char *path);

#endif
