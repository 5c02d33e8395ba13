/* extract_preprocess.c - `extract --presmooth SIGMA` and `--fill-holes`:
 * the volume changed before extraction (isosurf_volume_gaussian,
 * isosurf_volume_fill_holes), the loaded samples replaced by the result. */
#include <string.h>

#include "extract_command.h"
#include "memory_limit.h"
#include "progress.h"

/* The new samples take the old ones' place; the orientation stays. */
static void replace_samples(cli_input *in, isosurf_volume_data *fresh)
{
    isosurf_volume_data old = in->data;
    fresh->space = old.space;
    memcpy(fresh->direction, old.direction, sizeof fresh->direction);
    in->data = *fresh;
    isosurf_volume_data_free(&old);
}

int extract_presmooth(const extract_args *c, extract_run *r)
{
    if (!(c->presmooth > 0))
        return 0;
    double t0 = cli_now();
    cli_progress progress;
    cli_progress_stage(&progress, "presmoothing", !c->quiet && !c->json);
    isosurf_gaussian_options o = {0};
    o.sigma = c->presmooth;
    o.threads = c->threads;
    o.allocator = cli_memory_allocator();
    o.progress = cli_progress_callback;
    o.progress_user = &progress;
    isosurf_volume_data blurred;
    isosurf_error err = {0};
    isosurf_status st = isosurf_volume_gaussian(&r->in.data.view, &o, &blurred, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(c->input, &err);
    replace_samples(&r->in, &blurred);
    r->t_presmooth = cli_now() - t0;
    return 0;
}

int extract_fill_holes(const extract_args *c, extract_run *r)
{
    if (!c->fill_holes)
        return 0;
    double t0 = cli_now();
    cli_progress progress;
    cli_progress_stage(&progress, "filling holes", !c->quiet && !c->json);
    isosurf_volume_data filled;
    isosurf_error err = {0};
    isosurf_status st = isosurf_volume_fill_holes(&r->in.data.view, r->level,
                                                  (c->flags & ISOSURF_EXTRACT_INVERT) != 0,
                                                  cli_memory_allocator(), &filled,
                                                  &r->filled_samples, &err);
    cli_progress_finish(&progress);
    if (st != ISOSURF_OK)
        return cli_fail_error(c->input, &err);
    replace_samples(&r->in, &filled);
    r->t_fill = cli_now() - t0;
    return 0;
}
