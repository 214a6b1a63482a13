/*
** progress.h: the one-line progress display of a run on a terminal (issue 18 item 5).
**
**   cp_progress p;
**   cp_progress_init(&p, isatty(2) ? stderr : NULL, duration_s, NULL, NULL);
**   ... every step: cp_progress_update(&p, t_s);
**   cp_progress_finish(&p);            (erases the line)
**
** The line says the simulated time, the share done, the rate in simulated seconds per wall
** second and the time left at that rate:
**
**   run: t = 312.4 / 1200.0 s (26 %), 85.3 sim s/wall s, ETA 0:10
**
** It is rewritten in place ("\r", then the ANSI erase-to-end-of-line), at most once per
** CP_PROGRESS_INTERVAL_S of wall time, so a terminal is not flooded whatever the step rate.
** With out == NULL every call does nothing: a run that is not on a terminal stays quiet and
** its logs are unchanged. The caller owns the state and the stream; nothing is allocated.
** The clock is a parameter (wall seconds from any origin) so a test can drive it.
*/
#ifndef CP_PROGRESS_H
#define CP_PROGRESS_H

#include <stdio.h>

/* Least wall time between two updates of the line [s]: a few per second. */
#define CP_PROGRESS_INTERVAL_S 0.25

/* Wall seconds from any fixed origin; ctx is the caller's. */
typedef double (*cp_progress_clock)(void *ctx);

typedef struct cp_progress {
    FILE *out;               /* where the line goes, or NULL: quiet */
    double total_s;          /* simulated time of the whole run [s] */
    cp_progress_clock clock; /* wall clock [s] */
    void *clock_ctx;
    int started;             /* a first update has fixed t0_s and wall0_s */
    double t0_s, wall0_s;    /* simulated and wall time of the first update [s] */
    double last_wall_s;      /* wall time of the last line written [s] */
    int shown;               /* a line is on the terminal (finish erases it) */
    long lines;              /* lines written so far [-] */
} cp_progress;

/* Monotonic wall clock (CLOCK_MONOTONIC) [s]; the default when clock is NULL. */
double cp_progress_monotonic_s(void *ctx);

/* Prepares p for a run of total_s simulated seconds, written to out (NULL: quiet). */
void cp_progress_init(cp_progress *p, FILE *out, double total_s, cp_progress_clock clock,
                      void *clock_ctx);

/* Reports simulated time t_s. The first call only fixes the origin of the rate (SUMO's
** start-up is not counted); later calls rewrite the line when CP_PROGRESS_INTERVAL_S has
** passed since the last one. Accepts NULL. */
void cp_progress_update(cp_progress *p, double t_s);

/* Formats the line for simulated time t_s after wall_s wall seconds since the origin
** (t0_s) into buf (cap bytes, NUL-terminated, cut to fit). Returns buf. The rate and ETA
** read "?" until some simulated and wall time have passed. */
char *cp_progress_format(const cp_progress *p, double t_s, double wall_s, char *buf,
                         size_t cap);

/* Erases the line, if one is shown, so that what follows starts on a clean line.
** Accepts NULL. */
void cp_progress_finish(cp_progress *p);

#endif
