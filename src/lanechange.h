/*
** lanechange.h: the lane-change decision of a CAVu-LC vehicle (spec 5.2, the "unambiguous
** reading" of the paper's Algorithm 1), and the neighbour finder that feeds it.
**
** For lane j in {current, left, right} the platoon size S_j counts the consecutive
** connected vehicles at the head of the list of vehicles ahead in that lane, nearest first:
** the first one's connectivity is the ego's SVIS verdict on it, the rest come from
** broadcast / ground-truth flags. Lane j in {left, right} is a candidate only when
** con_0 = 0 (the current leader is not classified CONNECTED: UNCONNECTED, not yet
** classified, or no leader at all; spec 5.2 item 2, "Unclassified counts as 0") and
** con_j = 1 (the prospective leader in lane j is classified CONNECTED). A candidate scores
** B_j = S_j when MOBIL (mobil.h) finds the change safe and worth it, else None. The ego
** moves to the best-scoring lane; ties go to the larger MOBIL incentive, then left over
** right. At most one change per step, and none within min_interval_s of the last one
** (a harmless safeguard, spec 5.2 last paragraph).
**
** Lanes are SUMO's: index 0 is the rightmost, so "left" is lane + 1 and "right" lane - 1.
*/
#ifndef CP_LANECHANGE_H
#define CP_LANECHANGE_H

#include <stddef.h>

#include "cp_err.h"
#include "mobil.h"
#include "modes.h"

/* Lane slots of the decision, Algorithm 1's j. */
enum { CP_LC_CURRENT = 0, CP_LC_LEFT = 1, CP_LC_RIGHT = 2 };

/* B_j when a lane is not a choice (Algorithm 1's None). */
#define CP_LC_NONE (-1)

/* [lc] strategy (issue 16): what a CAVu-LC does while the gap behind an identified
** connected leader in an adjacent lane is unsafe. paper: waits (Algorithm 1 as printed);
** align: also adjusts its own speed, within comfort limits, to line up with that gap
** (cp_lc_align_accel); cooperative: align, and asks a connected automated new follower over
** V2V to open the gap (cp_lc_yield_accel). The project's extension, not the paper's. */
typedef enum cp_lc_strategy {
    CP_LC_STRATEGY_PAPER = 0,
    CP_LC_STRATEGY_ALIGN = 1,
    CP_LC_STRATEGY_COOPERATIVE = 2
} cp_lc_strategy;

/* "paper", "align", "cooperative", NULL. */
extern const char *const cp_lc_strategy_names[];

/* The [lc] config section. */
typedef struct cp_lc_params {
    cp_mobil_params mobil; /* p, b_safe_mps2, delta_a_th_mps2 (spec 5.1) */
    int strategy;          /* cp_lc_strategy, paper */
    double align_accel_mps2; /* comfort limit of the gap-alignment (and yield) command,
                             ** accelerating [m/s^2] (0, 4], 1 */
    double align_decel_mps2; /* and braking [m/s^2] (0, 4], 1.5 */
    double align_kx_per_s2;  /* position gain of the alignment law [1/s^2] (0, 10], 0.1 */
    double align_kv_per_s;   /* speed gain [1/s] (0, 10], 0.6 */
    double align_margin_m;   /* room kept ahead of the ego and added to the need behind it
                             ** when lining up [m] [0, 50], 2 */
    double min_interval_s; /* least time between one vehicle's changes [s] [0, 600], 3 */
    double human_t_s;      /* time headway MOBIL assumes for a human [s] [0, 5]: 0 = the mean
                           ** of human.t_min_s and t_max_s (1.5, spec 5.1), issue 16 */
    double human_a_mps2;   /* maximum acceleration MOBIL assumes for a human [m/s^2] [0, 10]:
                           ** 0 = human.a_mps2 (4, spec 5.1), issue 16 */
    double platoon_bonus_mps2; /* f(.) of Algorithm 1, the alternative reading of spec 5.3:
                               ** c_S, times the connected run S_ij ahead, added to the MOBIL
                               ** incentive of a lane whose leader is an identified connected
                               ** vehicle [m/s^2] [0, 5]; 0 = the lexicographic f(.) alone,
                               ** issue 16 */
    double duration_s;     /* manoeuvre duration [s] [0, 30]: 0 = instant (spec 5.2 item
                           ** 5); > 0 is passed to SUMO, and no new decision is taken
                           ** before it has elapsed */
} cp_lc_params;

/* One vehicle of the per-tick neighbour table. */
typedef struct cp_nb_entry {
    int lane;         /* lane index, 0 = rightmost */
    double pos_m;     /* front-bumper lane position [m] */
    double v_mps;     /* speed [m/s] */
    double length_m;  /* length [m] */
    int connected;    /* broadcasts V2V (CAV or CHV): ground truth [bool] */
    int automated;    /* automated vehicle (MOBIL estimates use T_h) [bool] */
    int id;           /* the caller's vehicle index */
} cp_nb_entry;

/* Where a position falls in one lane of a sorted table. */
typedef struct cp_nb_hit {
    int leader;   /* index of the nearest vehicle ahead (pos_m > query), -1 when none */
    int follower; /* index of the nearest vehicle at or behind the query, -1 when none */
    int n_ahead;  /* vehicles ahead in the lane: e[leader .. leader + n_ahead - 1], nearest
                  ** first (0 when leader is -1) */
} cp_nb_hit;

/* What the decision needs about one lane. */
typedef struct cp_lc_lane {
    int exists;                /* 0 when the lane does not exist (always 1 for current) */
    cp_verdict leader_verdict; /* the ego's SVIS verdict on ahead[0] */
    const cp_nb_entry *ahead;  /* the vehicles ahead in the lane, nearest first; the
                               ** connected flags of ahead[1..] are used, ahead[0]'s is not */
    int n_ahead;               /* length of ahead (0: no leader) */
    int leader_sensed;         /* the ego's sensors hold a target in this lane (within radar
                               ** range); only cp_lc_why_not reads it: 0 with a verdict
                               ** other than CONNECTED is "no leader there" */
    cp_mobil_accels mobil;     /* MOBIL inputs for moving into this lane (left, right) */
} cp_lc_lane;

/* The decision's view of one lane. */
typedef struct cp_lc_score {
    int platoon_size;      /* S_j [-] */
    int eligible;          /* con_0 = 0 and con_j = 1 (always 0 for the current lane) */
    cp_mobil_result mobil; /* MOBIL's verdict (left/right lanes that exist; else zeroed) */
    int score;             /* B_j = S_j, or CP_LC_NONE */
} cp_lc_score;

typedef struct cp_lc_decision {
    int lane;                /* CP_LC_CURRENT (stay), CP_LC_LEFT or CP_LC_RIGHT */
    int best;                /* the best-scoring lane (lane, unless held), CP_LC_CURRENT
                             ** when none scored */
    int held;                /* 1 when a change scored but the minimum interval held it */
    int pending;             /* when held: the last request is not carried out yet, and
                             ** no manoeuvre of it is under way */
    cp_lc_score lanes[3];    /* indexed by CP_LC_CURRENT, CP_LC_LEFT, CP_LC_RIGHT */
} cp_lc_decision;

/* One vehicle's memory, owned by the caller. */
typedef struct cp_lc_state {
    double last_change_s; /* simulation time of the last change [s], -INFINITY when none */
    int pending;          /* a requested change not yet seen carried out (cp_lc_observe) */
} cp_lc_state;

/* Why a lane left or right was not taken in one tick (issue 16), in the order the criteria
** are checked; the first that fails is the one named. A lane counts only when it exists and
** con_0 = 0 (spec 5.2 item 2's first half: the ego is not behind a leader classified
** CONNECTED); the names are cp_lc_why_names[]. */
typedef enum cp_lc_why {
    CP_LC_WHY_REQUESTED = 0, /* not blocked: the change was requested this tick */
    CP_LC_WHY_NO_LEADER,     /* con_j = 0: no vehicle ahead there within radar range */
    CP_LC_WHY_UNIDENTIFIED,  /* con_j = 0: a leader there, not (yet) classified by SVIS */
    CP_LC_WHY_UNCONNECTED,   /* con_j = 0: its leader classified UNCONNECTED */
    CP_LC_WHY_GAP,           /* a gap to the new leader or new follower is not > 0 */
    CP_LC_WHY_SAFETY,        /* MOBIL safety: the new follower would brake beyond b_safe */
    CP_LC_WHY_INCENTIVE,     /* MOBIL incentive <= delta_a_th */
    CP_LC_WHY_OTHER_LANE,    /* it scored, but the other side scored higher */
    CP_LC_WHY_INTERVAL,      /* it won, within min_interval_s (or duration_s) of the last
                             ** change, which SUMO carried out */
    CP_LC_WHY_SUMO,          /* it won, but the last request is still not carried out
                             ** after its duration_s: SUMO (lane-change mode 512) finds
                             ** the gap unsafe (during a manoeuvre: min_interval) */
    CP_LC_WHY_COUNT
} cp_lc_why;

/* cp_lc_why_not's value for a lane that does not count (absent, or con_0 = 1). */
#define CP_LC_WHY_NA (-1)

/* "requested", "no_leader", "unidentified", "unconnected", "gap", "safety", "incentive",
** "other_lane", "min_interval", "sumo_refused". */
extern const char *const cp_lc_why_names[CP_LC_WHY_COUNT];

/* spec 5.1 / 5.2 values: p 0.2, b_safe 4, delta_a_th 0.1, 3 s interval, instant change. */
cp_lc_params cp_lc_defaults(void);

/* Checks ranges. Returns CP_OK, or CP_EINVAL with the reason in d. */
int cp_lc_check(const cp_lc_params *p, cp_diag *d);

/* A vehicle that has never changed lanes. */
void cp_lc_init(cp_lc_state *st);

/* Tells st, once per tick before cp_lc_decide, whether the ego's lane index differs from
** the previous tick's: a change seen carried out clears st->pending. */
void cp_lc_observe(cp_lc_state *st, int lane_changed);

/* Why lane j (CP_LC_LEFT or CP_LC_RIGHT) of the decision dec, made from lanes[], was not
** taken, or CP_LC_WHY_REQUESTED when it was; CP_LC_WHY_NA when it does not count. */
int cp_lc_why_not(const cp_lc_decision *dec, const cp_lc_lane lanes[3], int j);

/* S_j: 0 when n_ahead is 0 or leader_verdict is not CONNECTED, else 1 plus the number of
** consecutive connected vehicles in ahead[1 .. n_ahead - 1]. */
int cp_lc_platoon_size(cp_verdict leader_verdict, const cp_nb_entry *ahead, int n_ahead);

/* Decides for one CAVu-LC ego at time now_s. lanes[] is indexed by CP_LC_CURRENT,
** CP_LC_LEFT, CP_LC_RIGHT. When the result's lane is not CP_LC_CURRENT the change is
** recorded in st (the caller is expected to carry it out this step). */
cp_lc_decision cp_lc_decide(const cp_lc_params *p, cp_lc_state *st, const cp_lc_lane lanes[3],
                            double now_s);

/* The gap next to the ego, along the lane (issue 16, gap alignment). Positions are front
** bumpers on the common longitudinal coordinate. */
typedef struct cp_lc_gap {
    double ego_pos_m, ego_v_mps, ego_length_m;
    int has_target;             /* the connected leader there (the prospective new leader) */
    double target_pos_m, target_v_mps, target_length_m;
    int has_follower;           /* the vehicle behind the target (the new follower) */
    double follower_pos_m, follower_v_mps;
    double need_follow_m;       /* the gap MOBIL's safety needs behind the ego
                                ** (cp_mobil_safe_gap_m; INFINITY counts as 1 km) */
    double need_lead_m;         /* the gap ahead of the ego at which its own gain alone
                                ** passes the incentive threshold, a_c_new >= a_c +
                                ** delta_a_th (cp_mobil_gap_for_accel; at least
                                ** align_margin_m is kept, INFINITY counts as 1 km) */
} cp_lc_gap;

/* Gap alignment: the ego's front-bumper position x* at the middle of the room it can use in
** the gap, between need_follow_m + align_margin_m behind it and max(need_lead_m,
** align_margin_m) ahead of it (that front bound itself when there is no follower; without
** a target x* is the ego's own position, *fits is 0 and the result is align_accel, i.e. no
** ceiling), and the acceleration that steers there,
**   a = k_x (x* - x_ego) + k_v (v_gap - v_ego),
** v_gap the mean speed of target and follower (the target's alone without a follower),
** clamped to [-align_decel, align_accel]. The caller applies min(own command, a): the
** alignment never asks for more than the ego's own car-following law allows. *fits is 1
** when the gap holds the ego with both margins (the room is not negative). */
double cp_lc_align_accel(const cp_lc_params *p, const cp_lc_gap *g, double *x_star_m,
                         int *fits);

/* The V2V yield of a cooperative new follower: the law above applied to its own gap to the
** ego it lets in, a = k_x (gap - need_follow_m - align_margin_m) + k_v (v_ego - v_follow),
** clamped likewise (need_follow_m its safety need behind the ego); applied as min(own
** command, a). */
double cp_lc_yield_accel(const cp_lc_params *p, double gap_m, double need_follow_m,
                         double v_follow_mps, double v_ego_mps);

/* Sorts a neighbour table by (lane, pos_m, id) ascending. Done once per tick. */
void cp_nb_sort(cp_nb_entry *e, size_t n);

/* The same order (the same table: the order is total), for a table built in last tick's
** order: vehicles rarely pass each other within a tick, so an insertion sort is linear in
** practice; past 4n + 64 moves it hands over to cp_nb_sort. */
void cp_nb_sort_nearly(cp_nb_entry *e, size_t n);

/* Last tick's order of a neighbour table, so that the next one is built nearly sorted
** (caller-owned; ids 0 .. cap - 1). */
typedef struct cp_nb_order {
    int *prev;      /* the ids of the last table, in its order */
    size_t nprev;
    long *built;    /* per id: the build that last took it */
    long builds;
    int cap;
} cp_nb_order;

/* Room for ids 0 .. cap - 1. Returns CP_OK or CP_ENOMEM. */
int cp_nb_order_init(cp_nb_order *o, int cap);

/* Frees it; accepts a zeroed one. */
void cp_nb_order_free(cp_nb_order *o);

/* Fills *out for an id present this tick, or returns 0 when it is absent. */
typedef int (*cp_nb_fill_fn)(void *ctx, int id, cp_nb_entry *out);

/* This tick's table e of the ids 0 .. n_ids - 1 (at most o->cap) that fill() takes: last
** tick's ids first, in last tick's order, then the newcomers, sorted with
** cp_nb_sort_nearly (the table cp_nb_sort makes of them); remembered for the next tick.
** Returns the table's length. */
size_t cp_nb_build(cp_nb_order *o, cp_nb_entry *e, int n_ids, cp_nb_fill_fn fill, void *ctx);

/* Finds, in lane `lane` of the sorted table e[0..n-1], the nearest vehicle ahead of pos_m
** and the nearest at or behind it, skipping index self (the ego itself, or -1). Two binary
** searches: O(log n). */
cp_nb_hit cp_nb_find(const cp_nb_entry *e, size_t n, int lane, double pos_m, int self);

/* Builds the MOBIL scene of e[self] moving into lane target_lane (target_lane must differ
** from its own): current leader and follower from its own lane, new leader and follower
** from the target lane. A target lane with no vehicles (or outside the road) gives
** no new leader and no new follower: the caller decides whether the lane exists. */
void cp_nb_mobil_scene(cp_mobil_scene *out, const cp_nb_entry *e, size_t n, int self,
                       int target_lane);

/* Fills one lane of the decision input for e[self] from the sorted table: lane index
** `lane` (its own lane for CP_LC_CURRENT), `lanes` lanes on the road (a lane outside
** [0, lanes) does not exist), leader_verdict the ego's SVIS verdict on that lane's nearest
** vehicle ahead (found with cp_nb_find), and, for another lane, the MOBIL accelerations
** through cf and payload (cp_mobil_idm_cf with a cp_mobil_idm for the spec's choice). */
void cp_lc_lane_fill(cp_lc_lane *out, const cp_nb_entry *e, size_t n, int self, int lane,
                     int lanes, cp_verdict leader_verdict, cp_mobil_cf_fn cf, void *payload);

#endif
