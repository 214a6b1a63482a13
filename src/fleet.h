/*
** fleet.h: the traffic composition and the initial column of vehicles (pure, no SUMO).
**
** Of N vehicles, round(cav_share N) are automated (of the configured functionality) and
** round(chv_share N) connected human-driven; the rest are THVs. The kinds are shuffled over
** the N slots with the run seed ("randomly assigned to the 100 vehicles in accordance with
** their MPRs", paper III-A). Slot i drives in lane i mod L, the (i div L)-th behind that
** lane's leader, at the equilibrium gap of its own car-following law at the leader's initial
** speed (spec 9, "Open": s = s0 + T v0).
*/
#ifndef CP_FLEET_H
#define CP_FLEET_H

#include <stdint.h>

#include "cp_err.h"
#include "cp_rng.h"

typedef enum cp_kind {
    CP_KIND_THV = 0,
    CP_KIND_CHV = 1,
    CP_KIND_AUTO = 2, /* automated, of the run's functionality */
    CP_KIND_LEAD = 3, /* lane leader on a prescribed profile */
    CP_KIND_NONE = 4  /* an empty slot of a pattern ('.'): space, no vehicle */
} cp_kind;

/* Number of automated and CHV vehicles for the shares (rounded half up). */
void cp_fleet_counts(int n, double cav_share, double chv_share, int *n_auto, int *n_chv);

/* Fills kinds[0..n-1] with the shuffled composition, drawn from stream CP_RNG_COMPOSITION
** of `seed`. Returns CP_EINVAL if the shares do not fit. */
int cp_fleet_draw(cp_kind *kinds, int n, double cav_share, double chv_share, uint64_t seed);

/* Fills kinds[0..n-1] from a pattern of 'A' (automated), 'C' (CHV), 'T' (THV) and '.'
** (an empty slot) of length n. Returns CP_EINVAL for another letter or length. */
int cp_fleet_from_pattern(cp_kind *kinds, int n, const char *pattern);

/* Fisher-Yates shuffle of ints with r. */
void cp_fleet_shuffle(int *a, int n, cp_rng *r);

#endif
