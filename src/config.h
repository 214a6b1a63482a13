/*
** config.h: the run configuration, read from INI files with libinih.
**
** One [section] per module; each key is a field name with its unit suffix and has a type,
** a default and a range in one schema table (config.c). An unknown section or key, a value
** of the wrong type or out of range, or a duplicate key is an error naming file:line.
** Relative paths in a file are taken relative to that file's folder; in a --set override,
** relative to the working directory. The resolved configuration can be written back as an
** INI file that reproduces the run.
*/
#ifndef CP_CONFIG_H
#define CP_CONFIG_H

#include <stdint.h>
#include <stdio.h>

#include "acc.h"
#include "caccu.h"
#include "cp_err.h"
#include "field.h"
#include "human.h"
#include "metrics.h"
#include "lanechange.h"
#include "powertrain.h"
#include "svis.h"
#include "v2v.h"

#define CP_CFG_STR_MAX 1024
/* traffic.pattern holds one letter per vehicle: up to traffic.vehicles' maximum (100000) */
#define CP_PATTERN_MAX 100001
/* the largest configuration file cp_config_load reads [bytes] */
#define CP_CONFIG_MAX_BYTES (16 * 1024 * 1024)

/* Automated-vehicle functionality (spec 4). */
typedef enum cp_functionality {
    CP_FUNC_AV = 0,
    CP_FUNC_CAV = 1,
    CP_FUNC_CAVU = 2,
    CP_FUNC_CAVU_LC = 3
} cp_functionality;

extern const char *const cp_functionality_names[]; /* "AV", "CAV", "CAVu", "CAVu-LC", NULL */

/* How SUMO writes the FCD (run.fcd_format). */
typedef enum cp_fcd_format {
    CP_FCD_XML = 0, /* fcd.xml */
    CP_FCD_GZ = 1   /* fcd.xml.gz: SUMO compresses itself when the name ends in .gz */
} cp_fcd_format;

extern const char *const cp_fcd_format_names[]; /* "xml", "gz", NULL */

typedef struct cp_run_cfg {
    double duration_s;   /* simulated time [s] (0, 1e6] */
    double step_s;       /* tick [s] [0.001, 1]; the paper's 0.1 */
    int fcd;             /* write the FCD [bool] */
    int fcd_format;      /* cp_fcd_format */
    double fcd_period_s; /* FCD sampling period [s], 0 = every step; a whole number of steps */
    int profile;       /* time the phases of a tick into summary.json "timing" [bool] */
} cp_run_cfg;

/* Where the lane leaders' speed profiles come from. */
typedef enum cp_leader_source {
    CP_LEADER_NGSIM = 0, /* stitched from NGSIM US-101 per run seed (spec 9, [ngsim]) */
    CP_LEADER_CSV = 1,   /* lane<i>.csv files in scenario.leader_profile_dir */
    CP_LEADER_FIELD = 2  /* probes through the measured NGSIM speed field ([field], field.h) */
} cp_leader_source;

extern const char *const cp_leader_source_names[]; /* "ngsim", "csv", "field", NULL */

typedef struct cp_scenario_cfg {
    char sumo_cfg[CP_CFG_STR_MAX];           /* SUMO .sumocfg with net and types [path] */
    char route[CP_CFG_STR_MAX];              /* route id every vehicle drives [-] */
    int lanes;                               /* lanes used, indices 0..lanes-1 [-] [1, 16] */
    int leader_source;                       /* cp_leader_source */
    char leader_profile_dir[CP_CFG_STR_MAX]; /* folder with lane<i>.csv (t_s,v_mps) [path] */
    double start_pos_m;                      /* lane position of the last vehicle [m] */
    int leader_connected;                    /* lane leaders broadcast V2V [bool] */
    int humans_change_lanes;                 /* humans keep SUMO's lane changing [bool] */
    char sumo_args[CP_CFG_STR_MAX];          /* extra SUMO options, space-separated [-] */
} cp_scenario_cfg;

/* Where the vehicles come from. */
typedef enum cp_traffic_source {
    CP_TRAFFIC_FLEET = 0,  /* the corridor set-up: lane leaders and a column of vehicles */
    CP_TRAFFIC_ROUTES = 1  /* SUMO's route files (e.g. NGSIM demand); kinds drawn at entry */
} cp_traffic_source;

extern const char *const cp_traffic_source_names[]; /* "fleet", "routes", NULL */

typedef struct cp_traffic_cfg {
    int source;       /* cp_traffic_source */
    int max_vehicles; /* source = routes: most vehicles a run may see [-] [1, 1000000] */
    int vehicles;     /* vehicles behind the lane leaders [-] [0, 100000] */
    double cav_share; /* share of automated vehicles (of the [cav] functionality) [-] [0,1] */
    double chv_share; /* share of connected human-driven vehicles [-] [0, 1] */
    double spacing_factor; /* fleet set-up: each follower's equilibrium gap times this [-]
                           ** [0.5, 5], 1 (spec 9 "Open": the paper states no placement) */
    uint64_t seed;    /* run seed: composition, every noise stream, SUMO's --seed [-]
                      ** [0, 2^63 - 1] (summary.json writes it as a signed JSON integer) */
    char pattern[CP_PATTERN_MAX]; /* "random", or kinds front to back: A, C, T, . [-] */
} cp_traffic_cfg;

/* Who drives the automated vehicles. */
typedef enum cp_controller_kind {
    CP_CONTROLLER_CAVPLATOON = 0, /* this project's models, through the shim */
    CP_CONTROLLER_SUMO_CACC = 1   /* SUMO's built-in CACC car-following model, no control
                                  ** from here (the baseline of tools/bench) */
} cp_controller_kind; /* (cp_controller is the public API's handle, cavplatoon.h) */

extern const char *const cp_controller_names[]; /* "cavplatoon", "sumo-cacc", NULL */

typedef struct cp_cav_cfg {
    int functionality; /* cp_functionality */
    int controller;    /* cp_controller_kind */
} cp_cav_cfg;

typedef struct cp_sensors_cfg {
    double radar_range_sd_m;   /* radar range noise std [m] [0, 10], paper: 0.1 */
    double radar_rate_sd_mps;  /* radar range-rate noise std [m/s] (0, 10], paper: 0.1 */
    double radar_max_range_m;  /* radar range [m] (0, 1000], chosen: 200 */
} cp_sensors_cfg;

typedef struct cp_human_cfg {
    double t_min_s; /* per-driver time headway T ~ U[t_min, t_max] [s], paper Table III */
    double t_max_s;
    /* the paper's driver (human.h, spec 6); cp_human_params_from_cfg() maps these */
    int model;            /* cp_human_model: sumo (EIDM vType) | paper (human.h) */
    double tau_r_s;       /* reaction dead time [s] [0, 5], Table III: 0.9 */
    double ttc_s;         /* emergency TTC threshold [s] [0, 20], Table III: 3.6 */
    double b_e_mps2;      /* emergency deceleration [m/s^2] (0, 20], Table III: 8 */
    double v_d_mps;       /* IDM desired speed [m/s] (0, 70], Table III: 25 */
    double s0_m;          /* IDM jam distance [m] [0, 20], Table III: 2 */
    double a_mps2;        /* IDM maximum acceleration [m/s^2] (0, 10], Table III: 4 */
    double b_mps2;        /* IDM comfortable deceleration [m/s^2] (0, 10], Table III: 4 */
    double v_s;           /* gap estimation error V_s [-] [0, 1], Table III: 0.05 */
    double sigma_r_per_s; /* relative-speed error sigma_r [1/s] [0, 1], Table III: 0.01 */
    double tau_p_s;       /* error persistence tau_p [s] (0, 1000], Table III: 20 */
    int emergency;        /* cp_human_emergency: brake (reading A) | idm (reading B) */
} cp_human_cfg;

/* [ngsim]: the NGSIM data and the stitching of lane-leader profiles (stitch.h, spec 9). */
typedef struct cp_ngsim_cfg {
    char vehicles_csv[CP_CFG_STR_MAX]; /* tools/ngsim-extract's lane vehicles [path] */
    double window_mps;       /* matching window [m/s] (0, 10], paper: 1 */
    double min_segment_s;    /* shortest real segment [s] [0, 600], paper: 10 */
    double bridge_a_mps2;    /* bridge |a| limit [m/s^2] (0, 5], paper: 0.2 */
    double bridge_jerk_mps3; /* bridge |jerk| limit [m/s^3] (0, 10], paper: 0.2 */
} cp_ngsim_cfg;

/* [field]: lane leaders through the measured NGSIM speed field (field.h, issue 15). */
typedef struct cp_field_cfg {
    char speed_file[CP_CFG_STR_MAX]; /* speed matrix in ft/s, rows x, columns t [path] */
    cp_field_params p;
} cp_field_cfg;

/* Fault injection, for testing how a run copes (issue 11). */
typedef struct cp_faults_cfg {
    char remove_id[CP_CFG_STR_MAX]; /* a vehicle to remove from SUMO mid-run, "" none [-] */
    double remove_at_s;             /* when [s] */
} cp_faults_cfg;

typedef struct cp_config {
    cp_run_cfg run;
    cp_scenario_cfg scenario;
    cp_traffic_cfg traffic;
    cp_cav_cfg cav;
    cp_acc_params acc;
    cp_pt_params powertrain;
    int acc_preset;        /* [acc] preset: CP_ACC_PRESET_* (acc_preset.h), issue 20 */
    cp_sensors_cfg sensors;
    cp_human_cfg human;
    cp_caccu_params caccu; /* [caccu], caccu.h */
    cp_v2v_params v2v;     /* [v2v], v2v.h */
    cp_svis_cfg svis;      /* [svis], svis.h */
    cp_lc_params lc;       /* [lc], lanechange.h */
    cp_ngsim_cfg ngsim;    /* [ngsim], stitch.h */
    cp_metrics_params metrics; /* [metrics], metrics.h */
    cp_faults_cfg faults;      /* [faults] */
    cp_field_cfg field;        /* [field], field.h */
    /* new sections go above this line */
    cp_vtypes vtypes; /* [vtypes]: free keys, the user's vType ids (fleet.h); not in the
                      ** schema table, which has one row per fixed key */
    /* which keys were set explicitly (by file or --set), indexed like the schema */
    unsigned char set_[128];
} cp_config;

/* Fills c with every default. */
void cp_config_defaults(cp_config *c);

/* [vtypes] (free keys: a vType id of the route files = a cp_role name) is read, checked
** and written by the same functions as the schema's sections; cp_config_validate refuses
** it unless traffic.source = routes. */

/* Reads an INI file over c. Returns CP_OK, CP_EIO (unreadable, not a regular file or larger
** than CP_CONFIG_MAX_BYTES; d names the file) or CP_EINVAL (d names file:line and the key).
** Stops at the first error. Lines have no length limit; an indented line is a line of its
** own (no continuation lines); ';' and '#' start a comment at the start of a line or after
** whitespace. */
int cp_config_load(cp_config *c, const char *path, cp_diag *d);

/* Applies one "section.key=value" override (from --set). */
int cp_config_set(cp_config *c, const char *assignment, cp_diag *d);

/* Cross-key checks, made once after loading and overrides (shares sum to at most 1, the
** powertrain delay fits the step, ...), and every module's own parameter check, so that a
** configuration this accepts is one a run accepts (up to the network: scenario.lanes and
** the column's length are checked once SUMO has loaded it). */
int cp_config_validate(const cp_config *c, cp_diag *d);

/* The FCD's file name in the run folder: "fcd.xml" or "fcd.xml.gz" (run.fcd_format). */
const char *cp_config_fcd_name(const cp_config *c);

/* The FCD's sampling period in steps (1 when run.fcd_period_s = 0); valid after
** cp_config_validate. */
long cp_config_fcd_every(const cp_config *c);

/* Writes the resolved configuration as INI, every key with its unit and range. */
int cp_config_write(const cp_config *c, FILE *f);

/* Number of schema rows, and the i-th row's "section.key" (for tests and docs). */
int cp_config_key_count(void);
const char *cp_config_key_name(int i, char *buf, size_t cap);

/* The documented numeric range of row i: returns 1 for a numeric key (double, integer or
** the 64-bit seed) and fills lo, hi and which ends are open; 0 otherwise. *is_int is 1 for
** integer keys. The seed's hi is 2^63 - 1, rounded to a double. */
int cp_config_key_range(int i, double *lo, double *hi, int *lo_open, int *hi_open,
                        int *is_int);

/* The doc text of row i (what the resolved configuration writes after ';'). */
const char *cp_config_key_doc(int i);

#endif
