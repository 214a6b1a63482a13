/*
** progress.c: the one-line progress display of a run on a terminal (progress.h).
*/
#include "progress.h"

#include <math.h>
#include <time.h>

/* "\r" returns to the line's start; ESC [ K erases from there to its end (ECMA-48 EL). */
#define CP_PROGRESS_ERASE "\r\033[K"

double cp_progress_monotonic_s(void *ctx) {
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cp_progress_init(cp_progress *p, FILE *out, double total_s, cp_progress_clock clock,
                      void *clock_ctx) {
    *p = (cp_progress){.out = out, .total_s = total_s,
                       .clock = clock != NULL ? clock : cp_progress_monotonic_s,
                       .clock_ctx = clock_ctx};
}

/* h:mm:ss, or m:ss under an hour; "?" when not finite or negative. */
static void format_duration(double s, char *buf, size_t cap) {
    if (!isfinite(s) || s < 0 || s > 1e8) {
        snprintf(buf, cap, "?");
        return;
    }
    long t = lround(s);
    if (t >= 3600) {
        snprintf(buf, cap, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    } else {
        snprintf(buf, cap, "%ld:%02ld", t / 60, t % 60);
    }
}

char *cp_progress_format(const cp_progress *p, double t_s, double wall_s, char *buf,
                         size_t cap) {
    double done = p->total_s > 0 ? t_s / p->total_s : 0.0;
    done = done < 0 ? 0 : done > 1 ? 1 : done;
    double sim_s = t_s - p->t0_s;
    char rate[32], eta[32];
    if (sim_s > 0 && wall_s > 0) {
        double r = sim_s / wall_s;
        snprintf(rate, sizeof rate, "%.1f", r);
        double left_s = p->total_s - t_s;
        format_duration(left_s > 0 ? left_s / r : 0.0, eta, sizeof eta);
    } else {
        snprintf(rate, sizeof rate, "?");
        snprintf(eta, sizeof eta, "?");
    }
    snprintf(buf, cap, "run: t = %.1f / %.1f s (%.0f %%), %s sim s/wall s, ETA %s", t_s,
             p->total_s, 100 * done, rate, eta);
    return buf;
}

void cp_progress_update(cp_progress *p, double t_s) {
    if (p == NULL || p->out == NULL) {
        return;
    }
    double now = p->clock(p->clock_ctx);
    if (!p->started) {
        p->started = 1;
        p->t0_s = t_s;
        p->wall0_s = now;
        p->last_wall_s = now;
        return;
    }
    if (now - p->last_wall_s < CP_PROGRESS_INTERVAL_S) {
        return;
    }
    char line[160];
    cp_progress_format(p, t_s, now - p->wall0_s, line, sizeof line);
    /* a terminal that went away (EIO) is not the run's failure: the display just stops */
    if (fprintf(p->out, CP_PROGRESS_ERASE "%s", line) < 0 || fflush(p->out) != 0) {
        p->out = NULL;
        return;
    }
    p->last_wall_s = now;
    p->shown = 1;
    p->lines++;
}

void cp_progress_finish(cp_progress *p) {
    if (p == NULL || p->out == NULL || !p->shown) {
        return;
    }
    fputs(CP_PROGRESS_ERASE, p->out);
    fflush(p->out);
    p->shown = 0;
}
