/*
 * field_callback.h - isosurf_field_eval as an extraction field callback
 * (isosurf_extract_options.field), so dual contouring gets exact values and
 * gradients of a synthetic field. Public header only: the tests and
 * bench/bench_adaptive.c both include it.
 */
#ifndef ISOSURF_FIELD_CALLBACK_H
#define ISOSURF_FIELD_CALLBACK_H

#include "isosurf.h"

#include <math.h>

/* The field_user of exact_field: which synthetic field (seed 0). */
typedef struct field_user {
    isosurf_field_kind kind;
} field_user;

/* The field's value at p and its gradient in g; NaN where it has none. */
static inline double exact_field(void *user, const double p[3], double g[3])
{
    const field_user *u = user;
    double f;
    if (isosurf_field_eval(u->kind, 0, p, &f, g, NULL) != ISOSURF_OK)
        return NAN;
    return f;
}

#endif /* ISOSURF_FIELD_CALLBACK_H */
