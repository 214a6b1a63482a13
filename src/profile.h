/*
** profile.h: a prescribed speed profile v(t) for a lane leader.
**
** Read from a CSV file with a header line and two columns, time [s] and speed [m/s]
** (`t_s,v_mps`), times strictly increasing from 0. Speeds between samples are interpolated
** linearly; after the last sample the last speed holds. A leader on a profile is commanded
** v(t + dt) each tick, so SUMO moves it along the profile exactly.
*/
#ifndef CP_PROFILE_H
#define CP_PROFILE_H

#include <stddef.h>

#include "cp_err.h"

typedef struct cp_profile {
    size_t n;
    double *t_s;   /* owned */
    double *v_mps; /* owned */
} cp_profile;

/* Reads path into p (which must be zeroed or freed). Errors name path:line. */
int cp_profile_load(cp_profile *p, const char *path, cp_diag *d);

/* Builds a profile from arrays (copied). t_s strictly increasing, starting at 0. */
int cp_profile_from_arrays(cp_profile *p, const double *t_s, const double *v_mps, size_t n,
                           cp_diag *d);

/* v(t) [m/s]. p must hold at least one sample. */
double cp_profile_speed(const cp_profile *p, double t_s);

/* Duration covered by the samples [s]. */
double cp_profile_duration(const cp_profile *p);

/* Frees the arrays; accepts a zeroed profile. */
void cp_profile_free(cp_profile *p);

#endif
