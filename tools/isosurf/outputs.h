/*
 * outputs.h - all or nothing for the files one command writes: each is
 * written under a pending name beside it, and only when the whole command
 * has succeeded are they renamed into place together; a command that fails
 * removes them, so it leaves no new file and changes no existing one (a
 * failed third level of -l L1,L2,L3 keeps the first two from appearing).
 */
#ifndef ISOSURF_CLI_OUTPUTS_H
#define ISOSURF_CLI_OUTPUTS_H

#include <stddef.h>

/* The path to write `final` to now: a pending name in its folder, or
 * `final` itself for an existing FIFO, device or folder (written directly,
 * or refused by the writer). NULL after printing when out of memory. The
 * returned string lives until cli_outputs_finish. */
const char *cli_output_pending(const char *final);

/* Fails early (CLI_FAIL after printing "FINAL: cannot create: ...") when
 * the folder of `final` cannot take a new file, before any work. */
int cli_output_check_folder(const char *final);

/* The end of a command: with rc 0, renames every pending file into place
 * (CLI_FAIL after printing if one cannot be: the rest are removed); with any
 * other rc, removes them. Returns the command's exit code. */
int cli_outputs_finish(int rc);

/* Removes the pending files without freeing anything: async-signal-safe,
 * for a handler that is about to _exit. */
void cli_outputs_remove_pending_now(void);

/* `message` with each pending name replaced by its final name, in buf. */
const char *cli_outputs_final_names(const char *message, char *buf, size_t size);

#endif
