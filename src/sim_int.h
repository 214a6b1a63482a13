/*
** sim_int.h: the controller's internal state (struct cp_controller of the public
** cavplatoon.h), shared by ctl.c (its lifecycle, the tick, departures), sim_cav.c (what one
** automated vehicle does in a tick), sim_human.c, sim_lc.c, sim_vtypes.c and sim_report.c.
** None of them talks to SUMO: what SUMO is to do goes into each vehicle's pending command
** (veh.cmd), handed to the client at the end of the tick. Not a public header.
*/
#ifndef CP_SIM_INT_H
#define CP_SIM_INT_H

#include <stdio.h>

#include "cavplatoon.h"
#include "config.h"
#include "cp_rng.h"
#include "fleet.h"
#include "human.h"
#include "idmap.h"
#include "lanechange.h"
#include "metrics.h"
#include "modes.h"
#include "planner.h"
#include "powertrain.h"
#include "profile.h"
#include "sim.h"
#include "svis.h"
#include "v2v.h"

enum veh_state { VEH_PENDING = 0, VEH_DRIVING = 1, VEH_GONE = 2 };

/* Platoon sizes tallied separately; larger ones count in the last bin. */
#define SIM_MAX_PLATOON 16

/* SVIS targets an automated vehicle classifies (index = cp_svis_role). */
#define SIM_ROLES CP_SVIS_ROLE_COUNT

/* An open "why no lane change" event of one CAVu-LC vehicle and side (sim_lc.c): a run of
** consecutive ticks with the same blocking criterion; the values are those of its first
** tick, best_margin_m the largest gap_follow_m - need_follow_m over its ticks. */
typedef struct sim_lc_event {
    int open;              /* 0: no event is open (the rest is stale) */
    int why;               /* cp_lc_why */
    double t0_s, last_s;   /* time of its first and last tick [s] */
    long ticks;
    int target, follower;  /* the adjacent leader (SVIS target) and new follower, -1 */
    double gap_lead_m, gap_follow_m, need_follow_m, incentive_mps2, best_margin_m;
} sim_lc_event;

typedef struct veh {
    char id[CP_ID_MAX];
    cp_kind kind;
    int func;          /* automated: its functionality (cp_functionality); with
                       ** traffic.source = routes it may differ per vehicle ([vtypes]) */
    int own_type;      /* 1: of a vType of the user's, which SUMO keeps (sim_human.c) */
    int lane;          /* lane at insertion */
    int connected;     /* ground truth: broadcasts V2V messages (CHV, CAV types) */
    double tau_s;      /* humans: own time headway [s]; automated: T_h */
    double length_m;
    double depart_s;   /* Simulation.getTime() after the insertion step [s] */
    int state;         /* enum veh_state */
    int snap;          /* index in this tick's snapshot, -1 when absent */
    cp_ctrl ctrl;      /* mode shown in FCD */
    /* the fields every tick reads of every vehicle, together (above: id .. ctrl) */
    int send;          /* 1 when v_cmd_mps is to be sent this tick */
    int sent_now;
    int in_conn;               /* listed in sim.conn this tick */
    int lc_yield_req;          /* cooperative: 1 + index of the ego that asked this vehicle
                               ** to open a gap this tick (read next tick), 0 none */
    int lc_yield_now;          /* the request being served this tick, 0 none */
    int exact;                 /* CHV, model = sumo: currently of type CHV_EXACT */
    int ramp;                  /* a ramp vehicle of a site (keeps its ramp type) */
    cp_pt_state pt;
    cp_rng radar;      /* the ego radar's noise (ACC range and rate, SVIS measurements) */
    double v_cmd_mps;  /* speed commanded for the end of the current step */
    cp_command cmd;    /* what SUMO is to do for this vehicle, gathered over the tick */
    int commanded;
    int started;       /* automated: models initialised (at the first tick) */
    cp_v2v_channel v2v;        /* connected vehicles: this vehicle's broadcasts */
    cp_v2v_msg msg_now;        /* the message broadcast this tick (own GPS fix) */
    cp_planner_state planner;  /* automated vehicles */
    cp_svis_target *svis;      /* SIM_ROLES targets, in sim.svis_pool (automated only use
                               ** them; kept out of the table, which every tick walks) */
    cp_verdict shown[SIM_ROLES]; /* verdicts shown in FCD, to write only changes */
    cp_metrics_vehicle metrics;
    cp_human_state human;      /* humans, [human] model = paper */
    cp_rng human_rng;          /* their estimation errors (CP_RNG_HUMAN) */
    cp_lc_state lc;            /* CAVu-LC */
    int last_lane;             /* lane index at the previous tick, -1 before the first */
    int last_edge;             /* and its edge key (an index change from one edge to the
                               ** next is no lane change) */
    int lane_changes;          /* lane changes carried out */
    int lc_requests;           /* lane changes requested */
    long lc_unsafe_ticks;      /* ticks with an eligible lane whose gap MOBIL found unsafe */
    sim_lc_event lc_ev[2];     /* open blocking events, left and right (sim_lc.c) */
    int lc_seen;               /* sim_lc_tick ran before for this vehicle */
    int lc_seen_lane;          /* lane index at its previous call */
    int lc_seen_edge;          /* and its edge key (the edge must be the same) */
    double lc_join_s;          /* time of the last lane change, while waiting for CACC [s] */
    int lc_joining;            /* 1: changed lanes and not yet in CACC/CACCu (10 s limit);
                               ** 2: platooning since the change */
    int lc_align;              /* [lc] strategy align/cooperative: lining up this tick */
    double lc_align_mps2;      /* and the ceiling it puts on the ego's command [m/s^2] */
    double lc_align_last_s;    /* time of the last tick it lined up [s] */
    int lc_yielding;           /* it yielded at the previous tick */
} veh;

typedef struct sim {
    const cp_config *cfg;
    const cp_sim_opts *opts; /* out_dir (NULL: no file) and trace */
    cp_run_result *res;
    veh *v;
    int nv;             /* vehicles in the table */
    int cap;            /* its capacity (traffic.max_vehicles with source = routes) */
    int nprofiles;
    cp_rng entry_rng;   /* source = routes: kinds drawn at entry */
    cp_rng tau_rng;     /* and the drivers' headways */
    cp_idmap ids;
    char (*vtype_ids)[CP_ID_MAX]; /* the scenario's vTypes (cp_controller_check_vtypes) */
    size_t n_vtypes;
    cp_profile *profiles;
    cp_svis_target *svis_pool; /* cap * SIM_ROLES: every vehicle's veh.svis */
    const cp_vehicle_state_h *snap; /* the client's world state, during a tick only */
    size_t nsnap;
    cp_vehicle_state_h *hbuf; /* cp_controller_step: its world state by handles */
    size_t hbuf_cap;
    cp_idmap edges;           /* and its edges (lane ids without "_<index>") -> edge keys */
    cp_position_fn pos_fn;    /* positions left out of the world state, on request */
    void *pos_ctx;
    int pos_rc;               /* the first failure of pos_fn in this tick, CP_OK */
    int pos_failed;           /* and the vehicle it was for */
    int *conn;          /* connected vehicles present this tick, sorted by x */
    int nconn;
    cp_svis_cand *cands; /* scratch for one SVIS step */
    int cands_cap;
    cp_svis_params svis;
    cp_svis_stats svis_stats;
    double *svis_samples[SIM_ROLES];
    FILE *svis_events;
    cp_human_params human;
    cp_metrics_params metrics;
    cp_fuel_params fuel;
    json_t *collisions; /* unique (collider, victim) pairs: first time, lane, position */
    json_t *teleports;  /* SUMO's teleports: time and vehicle */
    json_t *removals;   /* vehicles removed by [faults] */
    int removed;        /* the [faults] removal was done */
    cp_nb_entry *nb;    /* this tick's vehicles sorted by (lane, position) */
    size_t nnb;
    int *nb_of;         /* vehicle index -> position in nb, -1 when absent */
    cp_nb_order nb_order; /* last tick's order of nb (cp_nb_build) */
    cp_mobil_idm mobil_idm;
    double platoon_time[SIM_MAX_PLATOON + 1]; /* CACC CAV-time by platoon size [s] */
    FILE *lc_events;    /* lc_blocked.csv (sim_lc.c) */
    long lc_why_ticks[CP_LC_WHY_COUNT];  /* lane-side ticks by blocking criterion */
    long lc_why_events[CP_LC_WHY_COUNT]; /* and events */
    long lc_joined;     /* lane changes after which the ego platooned within 10 s */
    double lc_joined_s; /* CACC/CACCu time of those egos from the change until they left it */
    long lc_align_ticks, lc_align_events, lc_align_changes; /* gap alignment (strategy) */
    long lc_yield_ticks, lc_yield_events;                   /* cooperative yields */
    double timing_s[4]; /* [run] profile: SUMO step, snapshot, modules, commands [s] */
    double mode_time[3];
    double auto_time;
} sim;

/* traffic.source = routes, before the first step (sim_vtypes.c): every [vtypes] id must be
** one of the scenario's n vTypes `ids` (else CP_EINVAL at the config line); sumo-cacc
** needs SUMO_CACC. */
int sim_vtypes_check(sim *s, const char (*ids)[CP_ID_MAX], size_t n, cp_diag *d);

/* The role of the vehicle `id` of vType `type` entering from the route files, drawn with
** the uniform u (cp_fleet_entry), into v's kind, func, own_type and ramp; CP_EINVAL naming
** the vehicle and its vType when that vType is neither mapped nor ours. */
int sim_vtypes_entry(sim *s, veh *v, const char *type, double u, double t_s, cp_diag *d);

/* After init_vehicle: a human of the user's own vType with [human] model = sumo gets its
** vType's tau and minGap (SUMO's, from the client) as its spacing policy (metrics); nothing
** else changes. */
int sim_vtypes_policy(sim *s, veh *v, double tau_s, double min_gap_m, cp_diag *d);

/* 1 when the scenario defines vType `type` (as the client listed them before the first
** step; 1 when it did not list them). */
int sim_has_vtype(const sim *s, const char *type);

/* Sets the FCD parameters ctrl/ctrl_id and the colour of v for mode ctrl (as a command). */
int sim_set_ctrl(sim *s, veh *v, cp_ctrl ctrl);

/* One automated vehicle's tick: targets, SVIS, planner, powertrain, speed command.
** t_s is Simulation.getTime() (see sim.c tick()). */
int sim_cav_tick(sim *s, veh *v, double t_s);

/* Sets up the automated vehicle v at departure (powertrain, planner, SVIS targets). */
void sim_cav_depart(sim *s, veh *v, double v0_mps);

/* Builds the run's summary objects into s->res->details and writes vehicles.csv
** (sim_report.c). */
int sim_report(sim *s, cp_diag *d);

/* Sets up a human-driven vehicle at departure (sim_human.c). */
int sim_human_depart(sim *s, veh *v);

/* A human-driven vehicle's tick: the paper model's command, or SUMO's CHV type switch. */
int sim_human_tick(sim *s, veh *v);

/* Builds this tick's neighbour table (every vehicle present, sorted by lane and
** position) and tallies the platoon sizes. */
void sim_lc_table(sim *s);

/* The nearest vehicles ahead of e in the lanes left and right of its own (vehicle
** indices, -1 when there is none or no such lane), within radar range. */
void sim_lc_adjacent(const sim *s, const veh *e, int *left, int *right);

/* Algorithm 1 for the CAVu-LC vehicle e (spec 5.2), with its current SVIS verdicts; asks
** SUMO for the change it decides, and records why each adjacent lane was not taken. */
int sim_lc_tick(sim *s, veh *e, double t_s);

/* The command of automated vehicle v after its planner's u_mps2 (sim_cav.c): with [lc]
** strategy align or cooperative, min(u, the gap-alignment or V2V-yield ceiling) when one
** applies this tick, else u. */
double sim_lc_command(sim *s, veh *v, double u_mps2);

/* Opens DIR/lc_blocked.csv and writes its header (sim.c setup). */
int sim_lc_open(sim *s, cp_diag *d);

/* Writes the events still open (end of the run, or interrupted), once. */
void sim_lc_flush(sim *s);

/* Closes lc_blocked.csv, checked (cp_rundir_close); CP_OK when it is not open. */
int sim_lc_close(sim *s, cp_diag *d);

/* Makes sure the world state of vehicle i (present this tick) has its position, asking the
** client's position function (cp_controller_set_position_fn); a failure is kept in
** s->pos_rc and fails the step. Returns CP_OK or that failure. */
int sim_need_pos(sim *s, int i);

#endif
