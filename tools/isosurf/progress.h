/*
 * progress.h - the progress line on stderr. Each slow stage of a command
 * (loading, the level, extraction, every mesh step, the check, writing)
 * runs between cli_progress_stage and cli_progress_finish. The line draws
 * only when enabled (stderr is a terminal, no --quiet, no --json), only once
 * the stage has lasted CLI_PROGRESS_DELAY seconds, and is redrawn every
 * CLI_PROGRESS_INTERVAL seconds by a small thread of its own, so a stage
 * whose library call reports rarely (or not at all) still shows its label
 * and elapsed time:
 *
 *   isosurf: smoothing  [#########               ]  38%  1.2 s, ETA 2.0 s
 *   isosurf: writing  3.1 s
 *
 * Pass cli_progress_callback and the struct as the `progress` /
 * `progress_user` of a library call's options to give the line its
 * fraction. The line is cleared when the stage ends. The environment
 * variable ISOSURF_PROGRESS_DELAY (seconds, >= 0) replaces the delay (the
 * tests use 0).
 */
#ifndef ISOSURF_CLI_PROGRESS_H
#define ISOSURF_CLI_PROGRESS_H

#include <pthread.h>

#define CLI_PROGRESS_DELAY 0.5
#define CLI_PROGRESS_INTERVAL 0.1
#define CLI_PROGRESS_WIDTH 24

typedef struct cli_progress {
    int enabled;
    const char *label;    /* "extracting", "smoothing", ... */
    double start;         /* cli_now() at the stage's start */
    double delay;
    pthread_t thread;
    pthread_mutex_t lock;
    pthread_cond_t wake;
    int running;          /* the thread exists */
    int stop;             /* under lock: the thread ends */
    double fraction;      /* under lock; < 0: not known yet */
    int drawn;            /* columns on the line that must be cleared */
} cli_progress;

/* Starts the stage `label` (a string that outlives the stage); enabled
 * only if `want` and stderr is a terminal. */
void cli_progress_stage(cli_progress *p, const char *label, int want);
/* cli_progress_stage(p, "extracting", want). */
void cli_progress_start(cli_progress *p, int want);
/* The isosurf_progress_fn: records the fraction done; never cancels. */
int cli_progress_callback(void *user, double fraction);
/* Ends the stage: stops the thread and clears the line if anything was
 * drawn. Safe on a stage that was not enabled. */
void cli_progress_finish(cli_progress *p);

#endif /* ISOSURF_CLI_PROGRESS_H */
