/*
 * Monotonic wall-clock time in seconds, for the run statistics and progress estimates
 * (differences only: the origin is arbitrary).
 */
#ifndef RT_WALL_CLOCK_H
#define RT_WALL_CLOCK_H

#include <time.h>

static inline double rt_wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
