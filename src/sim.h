/*
** sim.h: one run of the corridor: the step loop that couples the models to SUMO.
**
** Each 0.1 s tick: take one snapshot of every vehicle from the shim and find the leaders;
** hand it to the controller (the public API, cavplatoon.h; src/ctl.c), which measures, plans,
** integrates the powertrains, drives the lane leaders along their profiles and answers with
** commands; apply them; step SUMO; report departures, arrivals and collisions to the
** controller. sim.c is the only src/ file that calls the shim: the controller is a client's
** library like any other (issue 19).
*/
#ifndef CP_SIM_H
#define CP_SIM_H

#include <jansson.h>
#include <stdio.h>

#include "config.h"
#include "cp_err.h"
#include "modes.h"
#include "progress.h"

/* What a run reports (summary.json). */
typedef struct cp_run_result {
    char sumo_version[64];
    unsigned long long sumo_seed;
    int vehicles;          /* vehicles inserted, lane leaders included */
    int n_leaders, n_auto, n_chv, n_thv;
    int n_role[CP_ROLE_COUNT]; /* vehicles by role (fleet.h cp_role: THV .. CAVu-LC) */
    int collisions;        /* collision events SUMO reported */
    int insertion_refused; /* vehicles SUMO never inserted */
    long steps;
    double sim_time_s;
    double wall_time_s;
    double speed_tracking_max_error_mps; /* max |v_SUMO - v_powertrain| over automated */
    double mode_share[3];                /* share of automated-vehicle time in ACC/CACC/CACCu */
    double ngsim_share[16]; /* per lane, with scenario.leader_source = ngsim */
    cp_field_lane_info field[16]; /* per lane, with scenario.leader_source = field */
    json_t *details; /* "svis" and "metrics" objects for summary.json; the caller owns it */
} cp_run_result;

typedef struct cp_sim_opts {
    const char *out_dir;   /* where fcd.xml and trace go (must exist) */
    int gui;               /* start sumo-gui instead of sumo (libtraci build only) */
    FILE *trace;           /* per-tick trace of automated vehicles, or NULL */
    cp_progress *progress; /* the progress line on a terminal, or NULL (progress.h) */
} cp_sim_opts;

/* Runs cfg to the end. Returns CP_OK, or an error with d filled (file:line when an input
** file is at fault). r is filled as far as the run got. */
int cp_sim_run(const cp_config *cfg, const cp_sim_opts *o, cp_run_result *r, cp_diag *d);



#endif

#include <signal.h>
/* Set (by a signal handler) to make cp_sim_run stop at the next tick with CP_EINTR. */
extern volatile sig_atomic_t cp_sim_stop_requested;
