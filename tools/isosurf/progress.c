/* progress.c - the progress line (see progress.h). */
#include "progress.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "args.h"

static double stage_delay(void)
{
    const char *e = getenv("ISOSURF_PROGRESS_DELAY");
    double d;
    if (e && cli_parse_double(e, &d) && d >= 0)
        return d;
    return CLI_PROGRESS_DELAY;
}

/* "12.3 s" or "4 min 05 s". */
static void format_seconds(double s, char *buf, size_t size)
{
    if (s < 60)
        snprintf(buf, size, "%.1f s", s);
    else
        snprintf(buf, size, "%d min %02d s", (int)(s / 60), (int)s % 60);
}

/* Draws the line (the caller holds the lock). */
static void draw(cli_progress *p, double now)
{
    double elapsed = now - p->start, f = p->fraction;
    char line[160], el[32], eta[32];
    format_seconds(elapsed, el, sizeof el);
    int n;
    if (f >= 0) {
        if (f > 1)
            f = 1;
        char bar[CLI_PROGRESS_WIDTH + 1];
        int filled = (int)(f * CLI_PROGRESS_WIDTH);
        for (int i = 0; i < CLI_PROGRESS_WIDTH; i++)
            bar[i] = i < filled ? '#' : ' ';
        bar[CLI_PROGRESS_WIDTH] = '\0';
        if (f >= 0.01 && f < 1) {
            format_seconds(elapsed * (1 - f) / f, eta, sizeof eta);
            n = snprintf(line, sizeof line, "isosurf: %s  [%s] %3d%%  %s, ETA %s", p->label, bar,
                         (int)(f * 100), el, eta);
        } else {
            n = snprintf(line, sizeof line, "isosurf: %s  [%s] %3d%%  %s", p->label, bar,
                         (int)(f * 100), el);
        }
    } else {
        n = snprintf(line, sizeof line, "isosurf: %s  %s", p->label, el);
    }
    if (n < 0)
        return;
    if (n >= (int)sizeof line)
        n = (int)sizeof line - 1;
    /* Pad over a longer previous line. */
    fprintf(stderr, "\r%s%*s", line, p->drawn > n ? p->drawn - n : 0, "");
    fflush(stderr);
    if (n > p->drawn)
        p->drawn = n;
}

static void *ticker(void *arg)
{
    cli_progress *p = arg;
    pthread_mutex_lock(&p->lock);
    /* The first pass draws even when the stage has already finished (stop
     * set before this thread ran): a stage past its delay shows once. */
    for (;;) {
        double now = cli_now();
        double wait = CLI_PROGRESS_INTERVAL;
        if (now - p->start >= p->delay)
            draw(p, now);
        else
            wait = p->start + p->delay - now;
        if (p->stop)
            break;
        struct timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        long ns = ts.tv_nsec + (long)(wait * 1e9);
        ts.tv_sec += ns / 1000000000L;
        ts.tv_nsec = ns % 1000000000L;
        while (!p->stop && pthread_cond_timedwait(&p->wake, &p->lock, &ts) != ETIMEDOUT) {
        }
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

void cli_progress_stage(cli_progress *p, const char *label, int want)
{
    memset(p, 0, sizeof *p);
    p->label = label;
    p->start = cli_now();
    p->fraction = -1;
    p->enabled = want && isatty(STDERR_FILENO);
    if (!p->enabled)
        return;
    p->delay = stage_delay();
    pthread_condattr_t attr;
    if (pthread_condattr_init(&attr) != 0) {
        p->enabled = 0;
        return;
    }
    pthread_condattr_setclock(&attr, CLOCK_MONOTONIC);
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->wake, &attr);
    pthread_condattr_destroy(&attr);
    p->running = pthread_create(&p->thread, NULL, ticker, p) == 0;
    if (!p->running) {
        pthread_cond_destroy(&p->wake);
        pthread_mutex_destroy(&p->lock);
        p->enabled = 0;
    }
}

void cli_progress_start(cli_progress *p, int want) { cli_progress_stage(p, "extracting", want); }

int cli_progress_callback(void *user, double fraction)
{
    cli_progress *p = user;
    if (!p || !p->enabled)
        return 0;
    if (!(fraction >= 0.0))
        fraction = 0.0;
    pthread_mutex_lock(&p->lock);
    if (fraction > p->fraction) /* never backwards */
        p->fraction = fraction;
    pthread_mutex_unlock(&p->lock);
    return 0;
}

void cli_progress_finish(cli_progress *p)
{
    if (!p->enabled)
        return;
    pthread_mutex_lock(&p->lock);
    p->stop = 1;
    pthread_cond_signal(&p->wake);
    pthread_mutex_unlock(&p->lock);
    if (p->running)
        pthread_join(p->thread, NULL);
    if (p->drawn) {
        fprintf(stderr, "\r%*s\r", p->drawn, "");
        fflush(stderr);
    }
    pthread_cond_destroy(&p->wake);
    pthread_mutex_destroy(&p->lock);
    p->enabled = 0;
    p->running = 0;
    p->drawn = 0;
}
