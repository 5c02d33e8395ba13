/* threads.c - thread count resolution; the serial build returns 1. */
#include "common.h"

#ifdef _OPENMP
#include <omp.h>
#endif

int isosurf_thread_count(int requested)
{
#ifdef _OPENMP
    /* libgomp sizes a stack array by the team's thread count, so a huge
     * request overflows the stack: the clamp is what keeps it bounded. */
    int n = requested > 0 ? requested : omp_get_num_procs();
    if (n < 1)
        n = 1;
    return n < ISOSURF_MAX_THREADS ? n : ISOSURF_MAX_THREADS;
#else
    (void)requested;
    return 1;
#endif
}
