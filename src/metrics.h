/*
** metrics.h: per-vehicle performance metrics and their aggregation over a run (spec 8).
**
** The caller owns one cp_metrics_vehicle per vehicle (an array sized once at the start
** of the run; nothing is allocated per tick) and feeds it one cp_metrics_sample per tick
** with TRUE states (no sensor noise). Per vehicle i, over its counted ticks K_i (ticks
** with t >= warmup_s):
**
**   cooperative time share   U_i = |{k : mode_i(k) in {CACC, CACCu}}| / |K_i|  [-]
**   max unsafe spacing error E_i = max_k max(0, -(s_i(k) - r_i - T_i v_i(k)))  [m]
**   acceleration RMS         sqrt(sum_k a_i(k)^2 / |K_i|)                      [m/s^2]
**   minimum speed            min_k v_i(k)                                      [m/s]
**   fuel                     sum_k FC(v_i(k), a_i(k)) dt (VT-CPFM-1, fuel.h)   [L]
**   distance                 sum_k ballistic step length (spec 0)              [m]
**   fuel per distance        100 fuel_i / (distance_i / 1000)                  [L/100 km]
**
** Aggregation (spec 8): over the automated set ("cav") and over every vehicle ("all"),
** lane leaders always excluded, each metric is the mean over vehicles of the per-vehicle
** values, except the platooning utilisation, which is pooled over vehicle time as the
** formula of spec 8 writes it: sum_i sum_k 1[coop] / sum_i |K_i|. For "all" the pooled
** utilisation is the share of all vehicle time spent in a cooperative mode (humans count
** as never cooperative); a chosen reading, the spec defines U for CAV types only.
**
** The spacing error of a human driver uses the driver's own spacing policy: r = s0 (IDM
** standstill gap) and T = the driver's own drawn time headway, so e = s - s0 - T v is the
** distance by which the gap falls short of the driver's own equilibrium gap at low speed
** (a chosen reading; spec 8 defines E for CAV types only). The caller passes (T, r) per
** vehicle at init, so either reading can be used.
*/
#ifndef CP_METRICS_H
#define CP_METRICS_H

#include <jansson.h>
#include <stdio.h>

#include "cp_err.h"
#include "fleet.h"
#include "fuel.h"

/* A vehicle must travel at least this far for its L/100 km to be defined [m]; below it
** the ratio is NAN and the vehicle is left out of that mean (no 0/0 for parked cars). */
#define CP_METRICS_MIN_DISTANCE_M 1.0

typedef struct cp_metrics_params {
    double warmup_s; /* ticks with t_s < warmup_s not counted [s] [0, 1e6], spec 8: 0 */
} cp_metrics_params;

/* What one vehicle did during one tick, in true states. */
typedef struct cp_metrics_sample {
    double t_s;     /* simulation time at the start of the tick [s] */
    double v_mps;   /* true speed at the start of the tick [m/s], >= 0 */
    double a_mps2;  /* actual acceleration over the tick [m/s^2] */
    int ctrl;       /* cp_ctrl mode of the tick (modes.h) */
    int has_leader; /* 1 when the vehicle has a same-lane leader this tick */
    double gap_m;   /* true bumper gap to that leader [m] (unused without one) */
} cp_metrics_sample;

/* Accumulator of one vehicle. Fill with cp_metrics_vehicle_init; treat fields as
** read-only. */
typedef struct cp_metrics_vehicle {
    cp_kind kind;          /* THV, CHV, AUTO or LEAD */
    double th_s;           /* spacing-policy headway T_i [s] */
    double r_m;            /* spacing-policy standstill gap r_i [m] */
    long ticks;            /* counted ticks |K_i| [-] */
    long coop_ticks;       /* counted ticks in CACC or CACCu [-] */
    double time_s;         /* counted time [s] */
    double sum_a2_m2ps4;   /* sum of a^2 over counted ticks [m^2/s^4] */
    double min_v_mps;      /* minimum speed [m/s] (INFINITY before the first tick) */
    double max_unsafe_m;   /* max unsafe spacing error [m] */
    double fuel_l;         /* fuel [L] */
    double distance_m;     /* distance [m] */
} cp_metrics_vehicle;

/* One vehicle's metrics, or one set's aggregate; the names are the summary.json keys
** metrics.cav.* and metrics.all.* (and the per-vehicle CSV columns). NAN = undefined. */
typedef struct cp_metrics_values {
    int vehicles;                      /* vehicles averaged (1 for one vehicle) [-] */
    double platooning_utilization;     /* time share in CACC or CACCu [-] [0, 1] */
    double max_unsafe_spacing_error_m; /* E [m] >= 0 */
    double accel_rms_mps2;             /* acceleration RMS [m/s^2] */
    double min_speed_mps;              /* minimum speed [m/s] */
    double fuel_l;                     /* fuel [L] */
    double fuel_l_per_100km;           /* fuel per distance [L/100 km] */
    double distance_m;                 /* distance [m] */
} cp_metrics_values;

typedef struct cp_metrics_summary {
    cp_metrics_values cav; /* automated vehicles (cp_kind AUTO) */
    cp_metrics_values all; /* every vehicle except lane leaders */
} cp_metrics_summary;

/* Spec 8 default: no warm-up exclusion. */
cp_metrics_params cp_metrics_defaults(void);

/* Checks warmup_s; CP_OK or CP_EINVAL with the reason in d. */
int cp_metrics_check(const cp_metrics_params *p, cp_diag *d);

/* Starts the accumulator of one vehicle of kind `kind` whose spacing policy is
** e = s - r_m - th_s v (automated: the ACC's T_h and r; human: its own T and s0). */
void cp_metrics_vehicle_init(cp_metrics_vehicle *m, cp_kind kind, double th_s,
                             double r_m);

/* Adds one tick of length dt_s [s] (> 0) described by s. Ticks before p->warmup_s are
** ignored. fp gives the fuel model (must have passed cp_fuel_check). Cannot fail. */
void cp_metrics_vehicle_update(cp_metrics_vehicle *m, const cp_metrics_params *p,
                               const cp_fuel_params *fp, const cp_metrics_sample *s,
                               double dt_s);

/* The per-vehicle values of m (vehicles = 1; or 0 and all NAN when no tick counted). */
void cp_metrics_vehicle_values(const cp_metrics_vehicle *m, cp_metrics_values *out);

/* Aggregates n accumulators into out->cav and out->all as described above. Vehicles with
** no counted tick and lane leaders are left out; a set with no vehicle gets vehicles = 0
** and NAN values. */
void cp_metrics_aggregate(cp_metrics_summary *out, const cp_metrics_vehicle *v, int n);

/* Lower-case kind name used in the CSV: "thv", "chv", "automated", "lead". */
const char *cp_metrics_kind_name(cp_kind kind);

/* Writes the per-vehicle CSV to f: a header line, then one row per vehicle with id, kind,
** counted time, every cp_metrics_values field (NAN written as an empty field) and, last,
** its role (roles[i]: THV, CHV, AV, CAV, CAVu, CAVu-LC, LEAD; empty when roles is NULL).
** ids[i] names vehicle i; when ids is NULL the index is written. Returns CP_OK or CP_EIO
** with d filled. */
int cp_metrics_write_csv(FILE *f, const cp_metrics_vehicle *v, int n,
                         const char *const *ids, const char *const *roles, cp_diag *d);

/* One set's values as the JSON object of metrics.cav (NAN as null); NULL when jansson
** cannot allocate. */
json_t *cp_metrics_values_json(const cp_metrics_values *v);

/* Adds {"warmup_s": .., "cav": {...}, "all": {...}} as key "metrics" to the JSON object
** parent (jansson, linked into cp_core). NAN values become JSON null. Returns CP_OK, or
** CP_ENOMEM when jansson cannot allocate (parent is then unchanged). */
int cp_metrics_to_json(const cp_metrics_summary *s, const cp_metrics_params *p,
                       json_t *parent);

#endif
