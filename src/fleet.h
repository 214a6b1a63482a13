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

#include "cavplatoon.h"
#include "cp_err.h"
#include "cp_rng.h"

typedef enum cp_kind {
    CP_KIND_THV = 0,
    CP_KIND_CHV = 1,
    CP_KIND_AUTO = 2, /* automated, of the run's functionality */
    CP_KIND_LEAD = 3, /* lane leader on a prescribed profile */
    CP_KIND_NONE = 4  /* an empty slot of a pattern ('.'): space, no vehicle */
} cp_kind;

/* The role of a vehicle, as [vtypes] names it and the reports count it (summary.json
** "vehicles_by_role", "metrics.by_role"): the two human kinds, then the four automated
** functionalities in the order of cp_functionality (config.h), so that an automated role
** minus CP_ROLE_AV is its functionality. CP_ROLE_DRAW is a [vtypes] value only: the role
** is drawn with the traffic shares at entry, as for the corridor. */
/* cp_role (THV 0, CHV 1, AV 2, CAV 3, CAVu 4, CAVu-LC 5, DRAW 6) is the public API's
** (cavplatoon.h, which adds CP_ROLE_DEFAULT -1 and CP_ROLE_LEAD 7 for its clients). */

#define CP_ROLE_COUNT 6 /* the roles a vehicle can have (CP_ROLE_DRAW excluded) */

/* "THV", "CHV", "AV", "CAV", "CAVu", "CAVu-LC", "draw", NULL */
extern const char *const cp_role_names[];

/* The role of a vehicle of kind `kind` (automated: of functionality func); -1 for a lane
** leader or an empty slot. */
int cp_role_of(cp_kind kind, int func);

/* [vtypes]: the user's vType ids and the role of their vehicles (traffic.source = routes).
** Each entry remembers the line of the configuration file that set it (0: from --set), so
** that a run can name it when the scenario lacks the vType. */
#define CP_VTYPES_MAX 64
#define CP_VTYPE_ID_MAX 64 /* = the shim's SV_ID_MAX: ids SUMO hands over are shorter */

typedef struct cp_vtype_entry {
    char id[CP_VTYPE_ID_MAX];
    int role; /* cp_role, CP_ROLE_DRAW included */
    int line; /* line in cp_vtypes.file, 0 when set with --set */
} cp_vtype_entry;

typedef struct cp_vtypes {
    int n;
    cp_vtype_entry e[CP_VTYPES_MAX];
    char file[1024]; /* the configuration file the entries with a line come from */
} cp_vtypes;

/* The entry for vType `type`, or NULL. */
const cp_vtype_entry *cp_vtypes_find(const cp_vtypes *m, const char *type);

/* 1 when `type` is one of the project's own vTypes that a route file may use
** (sumo_scenarios/us101*: THV, THV_RAMP, CHV, CHV_RAMP, AV, CAV, CAVu, CAVu-LC). */
int cp_vtype_is_ours(const char *type);

/* What a vehicle entering from the route files becomes (cp_fleet_entry). */
typedef struct cp_entry {
    cp_kind kind;  /* THV, CHV or AUTO */
    int func;      /* AUTO: its functionality (cp_functionality) */
    int own_type;  /* 1: a vType of the user's (not ours): SUMO keeps it (sim_human.c) */
    int ramp;      /* 1: one of our ramp types (THV_RAMP, CHV_RAMP): it stays human */
    int mapped;    /* 1: [vtypes] named its vType */
} cp_entry;

/* The role of a vehicle of vType `type` entering from the route files, given its uniform
** draw u in [0, 1) (drawn for every entering vehicle, whatever its role, so that one
** vehicle's role does not shift the draws of the others):
**   - a vType [vtypes] maps gets that role; "draw": automated of draw_func when
**     u < cav_share, CHV when cav_share <= u < cav_share + chv_share, else THV;
**   - else one of ours: THV is drawn (the NGSIM demand's convention), THV_RAMP drawn as
**     CHV or THV only (ramp vehicles need SUMO's strategic lane changes), CHV and CHV_RAMP
**     are CHVs, AV, CAV, CAVu and CAVu-LC automated of that functionality;
**   - any other vType: CP_EINVAL (the caller names it: a run never guesses what the
**     user's vehicles are).
** A [vtypes] entry for one of our vTypes overrides its rule (THV = THV keeps them all human). */
int cp_fleet_entry(const cp_vtypes *m, const char *type, double u, double cav_share,
                   double chv_share, int draw_func, cp_entry *out);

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
