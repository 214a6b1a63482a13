/*
** config.c: the schema of every configuration key, and its INI reader and writer.
**
** Parsing is libinih's (Debian libinih-dev); this file only maps (section, key, value) onto
** the schema. ini_parse() reports the line of the first failing handler call, which is how
** an error gets its line number.
**
** Debian builds libinih with its compile-time options turned into run-time variables
** (ini_max_line, ini_allow_realloc, ...; see /usr/include/ini.h). Its defaults cut lines at
** 199 bytes and take an indented line as the continuation of the previous value, so
** cp_config_load sets them before parsing: a heap line buffer that grows without a limit
** (the file itself is bounded by CP_CONFIG_MAX_BYTES), no continuation lines, and ';' or
** '#' after whitespace starts an inline comment (as at the start of a line).
*/
#define _XOPEN_SOURCE 700
#include "config.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "acc_preset.h"
#include "caccu.h"
#include "stitch.h"
#include "svis.h"
#include "v2v.h"

/* an automated role minus CP_ROLE_AV is its functionality (fleet.h) */
_Static_assert(CP_ROLE_CAV - CP_ROLE_AV == CP_FUNC_CAV && CP_ROLE_CAVU - CP_ROLE_AV == CP_FUNC_CAVU &&
                   CP_ROLE_CAVU_LC - CP_ROLE_AV == CP_FUNC_CAVU_LC,
               "roles and functionalities in the same order");

const char *const cp_functionality_names[] = {"AV", "CAV", "CAVu", "CAVu-LC", NULL};
const char *const cp_leader_source_names[] = {"ngsim", "csv", "field", NULL};
const char *const cp_controller_names[] = {"cavplatoon", "sumo-cacc", NULL};
const char *const cp_traffic_source_names[] = {"fleet", "routes", NULL};
const char *const cp_fcd_format_names[] = {"xml", "gz", NULL};

typedef enum key_kind { K_DOUBLE, K_INT, K_U64, K_BOOL, K_ENUM, K_STRING, K_PATH } key_kind;

/* Range flags: open ends exclude the bound. */
#define LO_OPEN 1
#define HI_OPEN 2

typedef struct key_def {
    const char *section;
    const char *name;
    key_kind kind;
    size_t offset;
    double def;               /* numeric default (K_DOUBLE, K_INT, K_U64, K_BOOL, K_ENUM) */
    double lo, hi;            /* numeric range */
    int open;                 /* LO_OPEN | HI_OPEN */
    const char *def_str;      /* K_STRING default; K_PATH default relative to the project root */
    const char *const *names; /* K_ENUM choices */
    const char *doc;          /* unit and meaning, written into the resolved config */
} key_def;

#define OFF(field) offsetof(cp_config, field)
#define DBL(sec, key, field, def, lo, hi, open, doc) \
    {sec, key, K_DOUBLE, OFF(field), def, lo, hi, open, NULL, NULL, doc}
#define INT(sec, key, field, def, lo, hi, doc) \
    {sec, key, K_INT, OFF(field), def, lo, hi, 0, NULL, NULL, doc}

static const key_def schema[] = {
    DBL("run", "duration_s", run.duration_s, 1200, 0, 1e6, LO_OPEN,
        "simulated time [s] (0, 1e6]; with NGSIM leaders duration_s + step_s at most 1e6"),
    DBL("run", "step_s", run.step_s, 0.1, 0.001, 1, 0,
        "tick [s] [0.001, 1]; powertrain.td_s and human.tau_r_s must be whole numbers of at "
        "most 63 ticks"),
    {"run", "fcd", K_BOOL, OFF(run.fcd), 1, 0, 1, 0, NULL, NULL,
     "write SUMO's FCD (fcd.xml or fcd.xml.gz, run.fcd_format) [bool]"},
    {"run", "fcd_format", K_ENUM, OFF(run.fcd_format), CP_FCD_XML, 0, 0, 0, NULL,
     cp_fcd_format_names,
     "xml | gz: fcd.xml, or fcd.xml.gz compressed by SUMO itself (sizes and times: "
     "docs/FCD.md)"},
    DBL("run", "fcd_period_s", run.fcd_period_s, 0, 0, 1e6, 0,
        "FCD sampling period [s] [0, 1e6], 0 = every step; a whole number of steps; SUMO's "
        "--device.fcd.period: timesteps at 0, p, 2p, ... with the parameters' values then"),
    {"run", "profile", K_BOOL, OFF(run.profile), 0, 0, 1, 0, NULL, NULL,
     "time SUMO's step, the snapshot, the models and the commands into summary.json "
     "\"timing\" (wall-clock: not reproducible) [bool]"},

    {"scenario", "sumo_cfg", K_PATH, OFF(scenario.sumo_cfg), 0, 0, 0, 0,
     "sumo_scenarios/us101/us101.sumocfg", NULL, "SUMO configuration: net and types [path]"},
    {"scenario", "route", K_STRING, OFF(scenario.route), 0, 0, 0, 0, "corridor", NULL,
     "route id every vehicle drives [-]"},
    INT("scenario", "lanes", scenario.lanes, 5, 1, 16,
        "lanes used, 0 = rightmost [-] [1, 16]; with leader_source = ngsim at most 5"),
    {"scenario", "leader_source", K_ENUM, OFF(scenario.leader_source), CP_LEADER_NGSIM, 0, 0,
     0, NULL, cp_leader_source_names,
     "ngsim | csv | field: lane-leader profiles stitched from NGSIM with the run seed "
     "([ngsim], spec 9), read from leader_profile_dir, or probes through the measured "
     "45-minute NGSIM speed field ([field])"},
    {"scenario", "leader_profile_dir", K_PATH, OFF(scenario.leader_profile_dir), 0, 0, 0, 0,
     "sumo_scenarios/us101/profiles/synthetic", NULL,
     "with leader_source = csv: folder of lane<i>.csv speed profiles (t_s,v_mps) [path]"},
    DBL("scenario", "start_pos_m", scenario.start_pos_m, 20, 0, 1e6, 0,
        "lane position of the rearmost vehicle at t = 0 [m] [0, 1e6]"),
    {"scenario", "sumo_args", K_STRING, OFF(scenario.sumo_args), 0, 0, 0, 0, "none", NULL,
     "extra SUMO options, space-separated, e.g. --collision.action teleport; none for "
     "none [-]"},
    {"scenario", "humans_change_lanes", K_BOOL, OFF(scenario.humans_change_lanes), 0, 0, 1,
     0, NULL, NULL, "human drivers keep SUMO's own lane changing (a site with ramps) "
     "[bool]"},
    {"scenario", "leader_connected", K_BOOL, OFF(scenario.leader_connected), 0, 0, 1, 0,
     NULL, NULL, "lane leaders broadcast V2V messages like a CHV [bool]"},

    {"traffic", "source", K_ENUM, OFF(traffic.source), CP_TRAFFIC_FLEET, 0, 0, 0, NULL,
     cp_traffic_source_names,
     "fleet | routes: the corridor column behind lane leaders, or the vehicles of SUMO's "
     "route files, each made automated (type THV only) or CHV at entry with the shares"},
    INT("traffic", "max_vehicles", traffic.max_vehicles, 10000, 1, 1000000,
        "source = routes: most vehicles one run may see [-] [1, 1e6]"),
    INT("traffic", "vehicles", traffic.vehicles, 100, 0, 100000,
        "vehicles behind the lane leaders [-] [0, 1e5]"),
    DBL("traffic", "cav_share", traffic.cav_share, 0.1, 0, 1, 0,
        "share of automated vehicles of [cav] functionality [-] [0, 1]"),
    DBL("traffic", "chv_share", traffic.chv_share, 0.1, 0, 1, 0,
        "share of connected human-driven vehicles [-] [0, 1]"),
    DBL("traffic", "spacing_factor", traffic.spacing_factor, 1, 0.5, 5, 0,
        "fleet set-up: each follower starts at its equilibrium gap times this [-] [0.5, 5], "
        "spec 9 Open; issue 16 reading"),
    /* at most 2^63 - 1: summary.json writes the seed as a (signed) JSON integer */
    {"traffic", "seed", K_U64, OFF(traffic.seed), 1, 0, 0, 0, NULL, NULL,
     "run seed: composition, noise streams, SUMO --seed [-] [0, 2^63-1]"},
    {"traffic", "pattern", K_STRING, OFF(traffic.pattern), 0, 0, 0, 0, "random", NULL,
     "'random' (shares drawn with the seed) or the kinds front to back, slot i in lane "
     "i mod lanes: A automated, C CHV, T THV, . empty, e.g. ATATATAT [-]"},

    {"cav", "functionality", K_ENUM, OFF(cav.functionality), CP_FUNC_AV, 0, 0, 0, NULL,
     cp_functionality_names, "AV | CAV | CAVu | CAVu-LC (spec 4)"},
    {"cav", "controller", K_ENUM, OFF(cav.controller), CP_CONTROLLER_CAVPLATOON, 0, 0, 0,
     NULL, cp_controller_names,
     "cavplatoon | sumo-cacc: our models, or SUMO's own CACC model for every automated "
     "vehicle with no controller (a baseline for benchmarks)"},

    {"acc", "preset", K_ENUM, OFF(acc_preset), CP_ACC_PRESET_PAPER, 0, 0, 0, NULL,
     cp_acc_preset_names,
     "paper | openacc-short | openacc-long: k_p, k_d, T_h, powertrain tau and t_d of the "
     "paper (Table II) or fitted to real commercial ACC platoons (OpenACC, shortest or "
     "longest setting; acc_preset.h, issue 20, project extension); keys set explicitly win"},
    DBL("acc", "kp_per_s2", acc.kp_per_s2, 0.3, 0, 5, LO_OPEN, "k_p [1/s^2] (0, 5]"),
    DBL("acc", "kd_per_s", acc.kd_per_s, 0.7, 0, 5, 0, "k_d [1/s] [0, 5]"),
    DBL("acc", "th_s", acc.th_s, 1.2, 0, 5, LO_OPEN, "time headway T_h [s] (0, 5]"),
    DBL("acc", "r_m", acc.r_m, 2, 0, 20, 0, "standstill gap r [m] [0, 20]"),
    DBL("acc", "v_set_mps", acc.v_set_mps, 25, 0, 70, LO_OPEN, "cruise speed [m/s] (0, 70]"),
    DBL("acc", "kv_per_s", acc.kv_per_s, 0.4, 0, 5, LO_OPEN,
        "cruise speed gain [1/s] (0, 5]"),
    {"acc", "safety", K_ENUM, OFF(acc.safety.mode), CP_SAFETY_CA, 0, 0, 0, NULL,
     cp_safety_names,
     "none | ca: the collision-avoidance override of every automated vehicle (MODELS.md "
     "1.6, project extension; none = the paper's pure laws)"},
    DBL("acc", "safety_on_mps2", acc.safety.on_mps2, 2.5, 0, 10, LO_OPEN,
        "ca takes over when the deceleration needed to stop behind the leader is at least "
        "this [m/s^2] (0, 10]"),
    DBL("acc", "safety_margin_m", acc.safety.margin_m, 1, 0, 10, 0,
        "ca: gap kept to a stopped leader [m] [0, 10]"),
    DBL("acc", "safety_release_jerk_mps3", acc.safety.release_jerk_mps3, 2.5, 0, 50, LO_OPEN,
        "ca: fastest rise of the command when it hands back to the planner [m/s^3] (0, 50]"),
    DBL("acc", "safety_filter_s", acc.safety.filter_s, 0.5, 0, 5, LO_OPEN,
        "ca: low-pass time constant of the leader's acceleration from the radar [s] (0, 5]"),

    DBL("powertrain", "tau_s", powertrain.tau_s, 0.5, 0, 5, LO_OPEN,
        "time constant tau [s] (0, 5]"),
    DBL("powertrain", "td_s", powertrain.td_s, 0.3, 0, 3, 0,
        "dead time t_d [s] [0, 3], a whole number of steps"),
    DBL("powertrain", "u_min_mps2", powertrain.u_min_mps2, -8, -20, 0, HI_OPEN,
        "command floor [m/s^2] [-20, 0)"),
    DBL("powertrain", "u_max_mps2", powertrain.u_max_mps2, 4, 0, 10, LO_OPEN,
        "command ceiling [m/s^2] (0, 10]"),

    DBL("sensors", "radar_range_sd_m", sensors.radar_range_sd_m, 0.1, 0, 10, 0,
        "radar range noise std [m] [0, 10]"),
    /* (0, 10], not [0, 10]: SVIS's speed region has this width (spec 3.2), so 0 is refused */
    DBL("sensors", "radar_rate_sd_mps", sensors.radar_rate_sd_mps, 0.1, 0, 10, LO_OPEN,
        "radar range-rate noise std [m/s] (0, 10]"),
    DBL("sensors", "radar_max_range_m", sensors.radar_max_range_m, 200, 0, 1000, LO_OPEN,
        "radar range [m] (0, 1000]"),

    DBL("human", "t_min_s", human.t_min_s, 1, 0.1, 5, 0,
        "per-driver time headway T ~ U[t_min_s, t_max_s] [s] [0.1, 5]"),
    DBL("human", "t_max_s", human.t_max_s, 2, 0.1, 5, 0, "see t_min_s [s] [0.1, 5]"),
    {"human", "model", K_ENUM, OFF(human.model), CP_HUMAN_MODEL_SUMO, 0, 0, 0, NULL,
     cp_human_model_names, "sumo | paper: SUMO's EIDM vType or the paper's driver (spec 6)"},
    DBL("human", "tau_r_s", human.tau_r_s, 0.9, 0, 5, 0,
        "reaction dead time tau_r [s] [0, 5], a whole number of steps, Table III"),
    DBL("human", "ttc_s", human.ttc_s, 3.6, 0, 20, 0,
        "emergency TTC threshold [s] [0, 20], Table III"),
    DBL("human", "b_e_mps2", human.b_e_mps2, 8, 0, 20, LO_OPEN,
        "emergency deceleration b_e [m/s^2] (0, 20], Table III"),
    DBL("human", "v_d_mps", human.v_d_mps, 25, 0, 70, LO_OPEN,
        "IDM desired speed v_d [m/s] (0, 70], Table III"),
    DBL("human", "s0_m", human.s0_m, 2, 0, 20, 0,
        "IDM jam distance s_0 [m] [0, 20], Table III"),
    DBL("human", "a_mps2", human.a_mps2, 4, 0, 10, LO_OPEN,
        "IDM maximum acceleration a [m/s^2] (0, 10], Table III"),
    DBL("human", "b_mps2", human.b_mps2, 4, 0, 10, LO_OPEN,
        "IDM comfortable deceleration b [m/s^2] (0, 10], Table III"),
    DBL("human", "v_s", human.v_s, 0.05, 0, 1, 0,
        "gap estimation error V_s [-] [0, 1], Table III"),
    DBL("human", "sigma_r_per_s", human.sigma_r_per_s, 0.01, 0, 1, 0,
        "relative-speed estimation error sigma_r [1/s] [0, 1], Table III"),
    DBL("human", "tau_p_s", human.tau_p_s, 20, 0, 1000, LO_OPEN,
        "estimation error persistence tau_p [s] (0, 1000], Table III"),
    {"human", "emergency", K_ENUM, OFF(human.emergency), CP_HUMAN_EMERGENCY_BRAKE, 0, 0, 0,
     NULL, cp_human_emergency_names,
     "brake | idm: -b_e at once (reading A) or the undelayed IDM (reading B), spec 6.2"},

    DBL("caccu", "alpha_per_s", caccu.alpha_per_s, 0.76, 0, 10, LO_OPEN,
        "OVM headway gain alpha [1/s] (0, 10], paper Table II"),
    DBL("caccu", "beta_per_s", caccu.beta_per_s, 0.51, 0, 10, 0,
        "OVM relative-speed gain beta [1/s] [0, 10], paper Table II"),
    DBL("caccu", "t_ovm_s", caccu.t_ovm_s, 0.57, 0, 10, LO_OPEN,
        "OVM time headway T_ovm = 1/kappa [s] (0, 10], paper Table II"),

    DBL("v2v", "gps_sd_m", v2v.gps_sd_m, 1, 0, 10, 0, "GPS error std per axis [m] [0, 10]"),
    INT("v2v", "latency_steps", v2v.latency_steps, 0, 0, CP_V2V_RING - 2,
        "message delivery delay [ticks] [0, 14]"),
    DBL("v2v", "loss_prob", v2v.loss_prob, 0, 0, 1, 0, "message loss probability [-] [0, 1]"),
    DBL("v2v", "max_age_s", v2v.max_age_s, 0.3, 0, 10, LO_OPEN,
        "oldest V2V message a planner uses [s] (0, 10]"),
    DBL("v2v", "range_m", v2v.range_m, 300, 0, 5000, LO_OPEN,
        "V2V communication range [m] (0, 5000]"),

    {"svis", "mode", K_ENUM, OFF(svis.mode), CP_SVIS_MODE_SVIS, 0, 0, 0, NULL,
     cp_svis_mode_names, "svis | perfect: the identification model or the instant, "
     "error-free baseline (spec 3.3)"},
    DBL("svis", "alpha1", svis.alpha1, 0.011, 0, 1, LO_OPEN | HI_OPEN,
        "P(true target outside the position region) [-] (0, 1), spec 3.2"),
    DBL("svis", "alpha2", svis.alpha2, 0.0049, 0, 1, LO_OPEN | HI_OPEN,
        "P(true target outside the speed region) [-] (0, 1), spec 3.2"),
    INT("svis", "n_match", svis.n_match, 34, 1, 10000,
        "consecutive matches that identify, n [-] [1, 10000], spec 3.3"),
    INT("svis", "k_fail", svis.k_fail, 6, 1, 10000,
        "failures that eliminate a candidate, k [-] [1, 10000], spec 3.3"),
    INT("svis", "second_rate_div", svis.second_rate_div, 2, 1, 100,
        "second predecessor tested every n-th tick [-] [1, 100], spec 3.3"),

    DBL("lc", "p", lc.mobil.p, 0.2, 0, 1, 0, "MOBIL politeness p [-] [0, 1], spec 5.1"),
    DBL("lc", "b_safe_mps2", lc.mobil.b_safe_mps2, 4, 0, 20, LO_OPEN,
        "MOBIL safe deceleration b_safe [m/s^2] (0, 20], spec 5.1"),
    DBL("lc", "delta_a_th_mps2", lc.mobil.delta_a_th_mps2, 0.1, -5, 5, 0,
        "MOBIL switching threshold [m/s^2] [-5, 5], spec 5.1"),
    DBL("lc", "min_interval_s", lc.min_interval_s, 3, 0, 600, 0,
        "least time between one vehicle's lane changes [s] [0, 600], spec 5.2"),
    DBL("lc", "human_t_s", lc.human_t_s, 0, 0, 5, 0,
        "time headway MOBIL assumes for a human [s] [0, 5]: 0 = the mean of human.t_min_s "
        "and t_max_s (1.5 s), spec 5.1; issue 16 reading"),
    DBL("lc", "human_a_mps2", lc.human_a_mps2, 0, 0, 10, 0,
        "maximum acceleration MOBIL assumes for a human [m/s^2] [0, 10]: 0 = human.a_mps2 "
        "(4), spec 5.1; issue 16 reading"),
    DBL("lc", "platoon_bonus_mps2", lc.platoon_bonus_mps2, 0, 0, 5, 0,
        "f(.) of Algorithm 1: c_S, times the connected run ahead, added to the MOBIL incentive "
        "of a lane whose leader is an identified connected vehicle [m/s^2] [0, 5]; 0 = "
        "lexicographic only, spec 5.3"),
    DBL("lc", "duration_s", lc.duration_s, 0, 0, 30, 0,
        "lane-change duration [s] [0, 30]: 0 = instant, spec 5.2"),
    {"lc", "strategy", K_ENUM, OFF(lc.strategy), CP_LC_STRATEGY_PAPER, 0, 0, 0, NULL,
     cp_lc_strategy_names,
     "paper | align | cooperative: while the gap behind an identified connected leader in an "
     "adjacent lane is unsafe, wait (paper), line up with it by the ego's own speed within "
     "comfort limits (align), and also ask a connected automated new follower to open it "
     "(cooperative); issue 16, project extension"},
    DBL("lc", "align_accel_mps2", lc.align_accel_mps2, 1, 0, 4, LO_OPEN,
        "gap alignment and yield: comfort limit accelerating [m/s^2] (0, 4]"),
    DBL("lc", "align_decel_mps2", lc.align_decel_mps2, 1.5, 0, 4, LO_OPEN,
        "gap alignment and yield: comfort limit braking [m/s^2] (0, 4]"),
    DBL("lc", "align_kx_per_s2", lc.align_kx_per_s2, 0.1, 0, 10, LO_OPEN,
        "gap alignment: position gain [1/s^2] (0, 10]"),
    DBL("lc", "align_kv_per_s", lc.align_kv_per_s, 0.6, 0, 10, LO_OPEN,
        "gap alignment: speed gain [1/s] (0, 10]"),
    DBL("lc", "align_margin_m", lc.align_margin_m, 2, 0, 50, 0,
        "gap alignment: room kept ahead of the ego and added behind it [m] [0, 50]"),

    {"ngsim", "vehicles_csv", K_PATH, OFF(ngsim.vehicles_csv), 0, 0, 0, 0,
     "sumo_scenarios/us101/data/ngsim_lane_vehicles.csv", NULL,
     "NGSIM lane vehicles from tools/ngsim-extract (stitch.h) [path]"},
    DBL("ngsim", "window_mps", ngsim.window_mps, 1.0, 0, 10, LO_OPEN,
        "stitching speed-matching window [m/s] (0, 10], spec 9"),
    DBL("ngsim", "min_segment_s", ngsim.min_segment_s, 10, 0, 600, 0,
        "shortest real NGSIM segment [s] [0, 600], spec 9"),
    DBL("ngsim", "bridge_a_mps2", ngsim.bridge_a_mps2, 0.2, 0, 5, LO_OPEN,
        "bridge acceleration limit [m/s^2] (0, 5], spec 9"),
    DBL("ngsim", "bridge_jerk_mps3", ngsim.bridge_jerk_mps3, 0.2, 0, 10, LO_OPEN,
        "bridge jerk limit [m/s^3] (0, 10], spec 9"),

    DBL("metrics", "warmup_s", metrics.warmup_s, 0, 0, 1e6, 0,
        "ticks before this time are not counted in the metrics [s] [0, 1e6], spec 8"),

    {"faults", "remove_id", K_STRING, OFF(faults.remove_id), 0, 0, 0, 0, "none", NULL,
     "fault injection: a vehicle SUMO removes mid-run, none for none [-]"},
    DBL("faults", "remove_at_s", faults.remove_at_s, 0, 0, 1e6, 0,
        "fault injection: when that vehicle is removed [s] [0, 1e6]"),

    {"field", "speed_file", K_PATH, OFF(field.speed_file), 0, 0, 0, 0,
     "sumo_scenarios/us101/data/field/NGSIM_US101_Velocity_Data.txt.gz", NULL,
     "with leader_source = field: speed field, ft/s, rows = 20 ft bins, columns = time "
     "bins (field.h) [path]"},
    DBL("field", "length_m", field.p.length_m, 640, 0, 1e5, LO_OPEN,
        "section length the rows span; beyond it a probe re-enters upstream (field.h) [m] "
        "(0, 1e5]"),
    DBL("field", "bin_s", field.p.bin_s, 5, 0, 600, LO_OPEN, "time bin [s] (0, 600]"),
    DBL("field", "t_min_s", field.p.t_min_s, 0, 0, 1e6, 0,
        "earliest field time a probe uses (start times ~ U[t_min, t_max - duration]) [s] "
        "[0, 1e6]"),
    DBL("field", "t_max_s", field.p.t_max_s, 2700, 0, 1e6, LO_OPEN,
        "latest field time a probe uses, at most the data's end [s] (0, 1e6]"),
    INT("field", "smooth_passes", field.p.smooth_passes, 1, 0, 20,
        "(1, 2, 1)/4 smoothing passes in space and time [-] [0, 20]"),
    DBL("field", "tau_s", field.p.tau_s, 1.0, 0, 60, LO_OPEN,
        "probe speed-tracking time constant [s] (0, 60]"),
    DBL("field", "a_max_mps2", field.p.a_max_mps2, 2.0, 0, 10, LO_OPEN,
        "probe |acceleration| limit [m/s^2] (0, 10]"),
    DBL("field", "jerk_max_mps3", field.p.jerk_max_mps3, 2.0, 0, 100, LO_OPEN,
        "probe |jerk| limit [m/s^3] (0, 100]"),

    /* new sections go above this line */
};

#define N_KEYS ((int)(sizeof schema / sizeof schema[0]))

_Static_assert(sizeof schema / sizeof schema[0] <= sizeof(((cp_config *)0)->set_),
               "cp_config.set_ must have a slot for every schema row");

int cp_config_key_count(void) {
    return N_KEYS;
}

const char *cp_config_key_name(int i, char *buf, size_t cap) {
    if (i < 0 || i >= N_KEYS) {
        return NULL;
    }
    snprintf(buf, cap, "%s.%s", schema[i].section, schema[i].name);
    return buf;
}

/* A K_STRING's buffer size: traffic.pattern has one letter per vehicle. */
static size_t str_cap(const key_def *k) {
    return k->offset == OFF(traffic.pattern) ? CP_PATTERN_MAX : CP_CFG_STR_MAX;
}

static void *field(cp_config *c, const key_def *k) {
    return (char *)c + k->offset;
}

/* Defaults of path keys are relative to the project root (CP_PROJECT_ROOT, set by CMake),
** so a configuration that leaves them out works from any working directory. */
void cp_config_defaults(cp_config *c) {
    memset(c, 0, sizeof *c);
    for (int i = 0; i < N_KEYS; i++) {
        const key_def *k = &schema[i];
        void *p = field(c, k);
        switch (k->kind) {
        case K_DOUBLE:
            *(double *)p = k->def;
            break;
        case K_INT:
        case K_BOOL:
        case K_ENUM:
            *(int *)p = (int)k->def;
            break;
        case K_U64:
            *(uint64_t *)p = (uint64_t)k->def;
            break;
        case K_STRING:
            snprintf((char *)p, str_cap(k), "%s", k->def_str);
            break;
        case K_PATH:
            snprintf((char *)p, CP_CFG_STR_MAX, "%s/%s", CP_PROJECT_ROOT, k->def_str);
            break;
        }
    }
}

static const key_def *find_key(const char *section, const char *name, int *index,
                               int *section_known) {
    *section_known = 0;
    for (int i = 0; i < N_KEYS; i++) {
        if (strcmp(schema[i].section, section) == 0) {
            *section_known = 1;
            if (strcmp(schema[i].name, name) == 0) {
                *index = i;
                return &schema[i];
            }
        }
    }
    return NULL;
}


/* A range bound as the doc strings write it: 1e6 for a power of ten from 1e5 on. */
static void bound_text(char *buf, size_t cap, double x) {
    double e = fabs(x) >= 1e5 ? round(log10(fabs(x))) : 0.0;
    if (e > 0.0 && pow(10.0, e) == fabs(x)) {
        snprintf(buf, cap, "%s1e%d", x < 0 ? "-" : "", (int)e);
    } else {
        snprintf(buf, cap, "%.15g", x);
    }
}

/* The range as the doc strings (hence docs/CONFIG.md) write it; the unit test checks that
** every numeric key's doc contains exactly this text. */
static void range_text(const key_def *k, char *buf, size_t cap) {
    if (k->kind == K_U64) {
        snprintf(buf, cap, "[0, 2^63-1]");
        return;
    }
    char lo[32], hi[32];
    bound_text(lo, sizeof lo, k->lo);
    bound_text(hi, sizeof hi, k->hi);
    snprintf(buf, cap, "%c%s, %s%c", (k->open & LO_OPEN) ? '(' : '[', lo, hi,
             (k->open & HI_OPEN) ? ')' : ']');
}

int cp_config_key_range(int i, double *lo, double *hi, int *lo_open, int *hi_open,
                        int *is_int) {
    if (i < 0 || i >= N_KEYS) {
        return 0;
    }
    const key_def *k = &schema[i];
    if (k->kind != K_DOUBLE && k->kind != K_INT && k->kind != K_U64) {
        return 0;
    }
    *lo = k->kind == K_U64 ? 0.0 : k->lo;
    *hi = k->kind == K_U64 ? (double)INT64_MAX : k->hi;
    *lo_open = (k->open & LO_OPEN) != 0;
    *hi_open = (k->open & HI_OPEN) != 0;
    *is_int = k->kind != K_DOUBLE;
    return 1;
}

const char *cp_config_key_doc(int i) {
    return i >= 0 && i < N_KEYS ? schema[i].doc : NULL;
}

/* A number's text: no leading space or sign other than the '-' strtod/strtol take (the INI
** reader trims spaces, so these arrive only with --set). */
static int number_start_ok(const char *value, int allow_sign) {
    if (isspace((unsigned char)value[0])) {
        return 0;
    }
    return allow_sign || isdigit((unsigned char)value[0]);
}

/* A string value the INI reader would read back unchanged: no control characters, no
** space at either end and no ';' or '#' after whitespace (an inline comment). */
static const char *ini_unsafe(const char *value) {
    size_t n = strlen(value);
    if (n > 0 && (isspace((unsigned char)value[0]) || isspace((unsigned char)value[n - 1]))) {
        return "begins or ends with a space";
    }
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)value[i];
        if (ch < 0x20 || ch == 0x7f) {
            return "contains a control character";
        }
        if ((ch == ';' || ch == '#') && i > 0 && isspace((unsigned char)value[i - 1])) {
            return "contains ';' or '#' after a space (an INI comment)";
        }
    }
    return NULL;
}

static int in_range(const key_def *k, double x) {
    if ((k->open & LO_OPEN) ? !(x > k->lo) : !(x >= k->lo)) {
        return 0;
    }
    if ((k->open & HI_OPEN) ? !(x < k->hi) : !(x <= k->hi)) {
        return 0;
    }
    return 1;
}

/* Joins a relative path onto the folder of `base_file` (or leaves it as it is). */
static int resolve_path(char *out, size_t cap, const char *value, const char *base_file) {
    if (value[0] == '/' || base_file == NULL) {
        return snprintf(out, cap, "%s", value) < (int)cap ? 0 : -1;
    }
    const char *slash = strrchr(base_file, '/');
    if (slash == NULL) {
        return snprintf(out, cap, "%s", value) < (int)cap ? 0 : -1;
    }
    int n = snprintf(out, cap, "%.*s/%s", (int)(slash - base_file), base_file, value);
    return n < (int)cap ? 0 : -1;
}

/* [acc] preset: writes the preset's k_p, k_d, T_h, tau and t_d into every one of those keys
** not set explicitly (before or after the preset: a later explicit key overwrites it). */
static void apply_acc_preset(cp_config *c) {
    const cp_acc_preset *p = cp_acc_preset_get(c->acc_preset);
    static const char *const keys[5][2] = {{"acc", "kp_per_s2"}, {"acc", "kd_per_s"},
                                           {"acc", "th_s"}, {"powertrain", "tau_s"},
                                           {"powertrain", "td_s"}};
    const double values[5] = {p->kp_per_s2, p->kd_per_s, p->th_s, p->tau_s, p->td_s};
    for (int i = 0; i < 5; i++) {
        int index = -1, known = 0;
        const key_def *k = find_key(keys[i][0], keys[i][1], &index, &known);
        if (k != NULL && !c->set_[index]) {
            *(double *)field(c, k) = values[i];
        }
    }
}

/* 1 when k is a key a non-paper [acc] preset filled in (for the resolved config's marks). */
static int preset_key(const cp_config *c, const key_def *k) {
    return c->acc_preset != CP_ACC_PRESET_PAPER &&
           (k->offset == OFF(acc.kp_per_s2) || k->offset == OFF(acc.kd_per_s) ||
            k->offset == OFF(acc.th_s) || k->offset == OFF(powertrain.tau_s) ||
            k->offset == OFF(powertrain.td_s));
}

/* Sets one key from its text. `file` and `line` locate it for the error message;
** base_file (NULL for --set) anchors relative paths. */
/* A [vtypes] id that the INI reader reads back as the same key: SUMO ids may hold almost
** anything, an INI key cannot hold '=', ':', a comment start, brackets or spaces. */
static const char *vtype_id_unsafe(const char *id) {
    if (id[0] == '\0') {
        return "is empty";
    }
    if (strlen(id) >= CP_VTYPE_ID_MAX) {
        return "is longer than 63 characters (the longest id the SUMO coupling handles)";
    }
    for (const char *q = id; *q != '\0'; q++) {
        unsigned char ch = (unsigned char)*q;
        if (ch <= 0x20 || ch == 0x7f || strchr("=:;#[]", ch) != NULL) {
            return "contains a space, a control character or one of = : ; # [ ] (not an "
                   "INI key)";
        }
    }
    return NULL;
}

/* One [vtypes] key: `name` is a vType id of the route files, `value` its role. A second
** entry for the same id is an error in a file; from --set it replaces the file's. */
static int set_vtype(cp_config *c, const char *name, const char *value, const char *file,
                     int line, const char *base_file, cp_diag *d) {
    cp_vtypes *m = &c->vtypes;
    const char *why = vtype_id_unsafe(name);
    if (why != NULL) {
        return cp_diag_set(d, CP_EINVAL, file, line, "[vtypes] vType id '%.80s' %s", name, why);
    }
    int role = -1;
    for (int i = 0; cp_role_names[i] != NULL; i++) {
        if (strcmp(cp_role_names[i], value) == 0) {
            role = i;
        }
    }
    if (role < 0) {
        return cp_diag_set(d, CP_EINVAL, file, line, "[vtypes] %s = '%.80s' is not one of THV, "
                           "CHV, AV, CAV, CAVu, CAVu-LC, draw", name, value);
    }
    cp_vtype_entry *e = (cp_vtype_entry *)cp_vtypes_find(m, name);
    if (e != NULL && base_file != NULL) {
        return cp_diag_set(d, CP_EINVAL, file, line, "vtypes.%s is set twice", name);
    }
    if (e == NULL) {
        if (m->n == CP_VTYPES_MAX) {
            return cp_diag_set(d, CP_EINVAL, file, line, "[vtypes] maps more than %d vTypes",
                               CP_VTYPES_MAX);
        }
        e = &m->e[m->n++];
        snprintf(e->id, sizeof e->id, "%s", name);
    }
    e->role = role;
    e->line = base_file != NULL ? line : 0;
    if (base_file != NULL) {
        snprintf(m->file, sizeof m->file, "%s", base_file);
    }
    return CP_OK;
}

static int set_value(cp_config *c, const char *section, const char *name, const char *value,
                     const char *file, int line, const char *base_file, cp_diag *d) {
    if (strcmp(section, "vtypes") == 0) {
        return set_vtype(c, name, value, file, line, base_file, d);
    }
    int index = -1, section_known = 0;
    const key_def *k = find_key(section, name, &index, &section_known);
    if (k == NULL) {
        if (!section_known) {
            return cp_diag_set(d, CP_EINVAL, file, line, "unknown section [%s]", section);
        }
        return cp_diag_set(d, CP_EINVAL, file, line, "unknown key '%s' in [%s]", name,
                           section);
    }
    if (c->set_[index] && base_file != NULL) {
        return cp_diag_set(d, CP_EINVAL, file, line, "%s.%s is set twice", section, name);
    }
    void *p = field(c, k);
    char range[96];
    range_text(k, range, sizeof range);
    switch (k->kind) {
    case K_DOUBLE: {
        char *end = NULL;
        errno = 0;
        double x = strtod(value, &end);
        if (!number_start_ok(value, 1) || end == value || *end != '\0' || errno == ERANGE ||
            !isfinite(x)) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%s' is not a number", name,
                               value);
        }
        if (!in_range(k, x)) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = %s is outside %s", name,
                               value, range);
        }
        *(double *)p = x;
        break;
    }
    case K_INT: {
        char *end = NULL;
        errno = 0;
        long x = strtol(value, &end, 10);
        if (!number_start_ok(value, 1) || end == value || *end != '\0' || errno == ERANGE) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%s' is not an integer",
                               name, value);
        }
        if (!in_range(k, (double)x)) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = %s is outside %s", name,
                               value, range);
        }
        *(int *)p = (int)x;
        break;
    }
    case K_U64: {
        char *end = NULL;
        errno = 0;
        if (value[0] == '-') {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%s' must not be negative",
                               name, value);
        }
        /* digits only: strtoull would take " -1" or "-1" as 2^64 - 1, and "+1" */
        if (!number_start_ok(value, 0)) {
            return cp_diag_set(d, CP_EINVAL, file, line,
                               "%s = '%s' is not a whole number (digits only)", name, value);
        }
        unsigned long long x = strtoull(value, &end, 10);
        if (end == value || *end != '\0' || errno == ERANGE) {
            return cp_diag_set(d, CP_EINVAL, file, line,
                               "%s = '%s' is not a whole number (digits only)", name, value);
        }
        if (x > (unsigned long long)INT64_MAX) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = %s is outside %s", name,
                               value, range);
        }
        *(uint64_t *)p = (uint64_t)x;
        break;
    }
    case K_BOOL:
        if (strcmp(value, "1") == 0 || strcmp(value, "true") == 0 ||
            strcmp(value, "yes") == 0) {
            *(int *)p = 1;
        } else if (strcmp(value, "0") == 0 || strcmp(value, "false") == 0 ||
                   strcmp(value, "no") == 0) {
            *(int *)p = 0;
        } else {
            return cp_diag_set(d, CP_EINVAL, file, line,
                               "%s = '%s' is not a boolean (true/false, 1/0, yes/no)", name,
                               value);
        }
        break;
    case K_ENUM: {
        int found = -1;
        for (int i = 0; k->names[i] != NULL; i++) {
            if (strcmp(k->names[i], value) == 0) {
                found = i;
            }
        }
        if (found < 0) {
            char list[256] = "";
            for (int i = 0; k->names[i] != NULL; i++) {
                size_t used = strlen(list);
                snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", k->names[i]);
            }
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%s' is not one of %s", name,
                               value, list);
        }
        *(int *)p = found;
        break;
    }
    case K_STRING:
        if (value[0] == '\0' || strlen(value) >= str_cap(k)) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s must be 1 to %zu characters",
                               name, str_cap(k) - 1);
        }
        if (ini_unsafe(value) != NULL) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%.200s' %s", name, value,
                               ini_unsafe(value));
        }
        snprintf((char *)p, str_cap(k), "%s", value);
        break;
    case K_PATH:
        if (ini_unsafe(value) != NULL) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%.200s' %s", name, value,
                               ini_unsafe(value));
        }
        char resolved[CP_CFG_STR_MAX];
        if (value[0] == '\0' || resolve_path(resolved, sizeof resolved, value, base_file) != 0) {
            return cp_diag_set(d, CP_EINVAL, file, line, "%s: path empty or too long", name);
        }
        if (ini_unsafe(resolved) != NULL) {
            /* the config file's folder: the resolved configuration could not be read back */
            return cp_diag_set(d, CP_EINVAL, file, line, "%s = '%.200s' %s", name, resolved,
                               ini_unsafe(resolved));
        }
        memcpy(p, resolved, strlen(resolved) + 1);
        break;
    }
    c->set_[index] = 1;
    if (k->offset == OFF(acc_preset)) {
        apply_acc_preset(c);
    }
    return CP_OK;
}

typedef struct load_ctx {
    cp_config *c;
    const char *path;
    cp_diag *d;
    int failed;
    int line; /* inih counts lines for us only on failure; we keep our own (read_line) */
    const char *next;  /* the rest of the file's text */
    int at_line_start; /* the next read starts a new line */
} load_ctx;

/* inih's line reader, fgets-like over the file's text: it counts lines, so that a handler
** knows the line of the key it is given (Debian's libinih is built without
** INI_HANDLER_LINENO). inih reads a long line in several calls; only the first counts. */
static char *read_line(char *str, int num, void *stream) {
    load_ctx *x = stream;
    if (*x->next == '\0' || num < 2) {
        return NULL;
    }
    if (x->at_line_start) {
        x->line++;
        x->at_line_start = 0;
    }
    int i = 0;
    while (i < num - 1 && x->next[i] != '\0') {
        char ch = x->next[i];
        str[i++] = ch;
        if (ch == '\n') {
            x->at_line_start = 1;
            break;
        }
    }
    str[i] = '\0';
    x->next += i;
    return str;
}

static int on_ini_key(void *user, const char *section, const char *name,
                       const char *value) {
    load_ctx *x = user;
    if (x->failed) {
        return 0;
    }
    if (section[0] == '\0') {
        cp_diag_set(x->d, CP_EINVAL, x->path, 0, "key '%s' is outside any [section]", name);
        x->failed = 1;
        return 0;
    }
    if (value == NULL) {
        cp_diag_set(x->d, CP_EINVAL, x->path, 0, "key '%s' has no value", name);
        x->failed = 1;
        return 0;
    }
    if (set_value(x->c, section, name, value, x->path, x->line, x->path, x->d) != CP_OK) {
        x->failed = 1;
        return 0;
    }
    return 1;
}

/* Reads the whole file (a regular file of at most CP_CONFIG_MAX_BYTES) into *out,
** NUL-terminated. /dev/zero, a FIFO or a terminal would never end (or block): refused. */
static int read_config_file(const char *path, char **out, cp_diag *d) {
    *out = NULL;
    /* O_NONBLOCK: opening a FIFO with no writer would block */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return cp_diag_set(d, CP_EIO, path, 0, "cannot read: %s", strerror(errno));
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return cp_diag_set(d, CP_EIO, path, 0, "cannot read: %s", strerror(e));
    }
    if (S_ISDIR(st.st_mode)) {
        close(fd);
        return cp_diag_set(d, CP_EIO, path, 0, "cannot read: %s", strerror(EISDIR));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return cp_diag_set(d, CP_EIO, path, 0, "cannot read: not a regular file (a device, "
                           "FIFO or socket)");
    }
    if (st.st_size > CP_CONFIG_MAX_BYTES) {
        close(fd);
        return cp_diag_set(d, CP_EIO, path, 0, "cannot read: larger than %d MiB",
                           CP_CONFIG_MAX_BYTES >> 20);
    }
    /* files of /proc report size 0: read up to the bound whatever the size says */
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = malloc(cap + 1);
    while (buf != NULL) {
        if (n == cap) {
            if (cap > CP_CONFIG_MAX_BYTES) {
                free(buf);
                close(fd);
                return cp_diag_set(d, CP_EIO, path, 0, "cannot read: larger than %d MiB",
                                   CP_CONFIG_MAX_BYTES >> 20);
            }
            cap = cap * 2 > (size_t)CP_CONFIG_MAX_BYTES + 1 ? (size_t)CP_CONFIG_MAX_BYTES + 1
                                                           : cap * 2;
            char *grown = realloc(buf, cap + 1);
            if (grown == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = grown;
        }
        ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR) {
            continue;
        }
        if (got < 0) {
            int e = errno;
            free(buf);
            close(fd);
            return cp_diag_set(d, CP_EIO, path, 0, "cannot read: %s", strerror(e));
        }
        if (got == 0) {
            break;
        }
        n += (size_t)got;
    }
    close(fd);
    if (buf == NULL) {
        return cp_diag_set(d, CP_ENOMEM, path, 0, "out of memory");
    }
    buf[n] = '\0';
    const char *nul = memchr(buf, '\0', n);
    if (nul != NULL) {
        int line = 1;
        for (const char *q = buf; q < nul; q++) {
            line += *q == '\n';
        }
        free(buf);
        return cp_diag_set(d, CP_EINVAL, path, line, "a NUL byte: not a text file");
    }
    *out = buf;
    return CP_OK;
}

int cp_config_load(cp_config *c, const char *path, cp_diag *d) {
    char *text = NULL;
    int rc = read_config_file(path, &text, d);
    if (rc != CP_OK) {
        return rc;
    }
    /* Debian's libinih options (see the header comment): no line-length limit, no
    ** continuation lines, ';' and '#' comments inline as at the start of a line */
    static char comment_prefixes[] = ";#";
    ini_use_stack = false;
    ini_allow_realloc = true;
    ini_initial_alloc = 256;
    ini_max_line = CP_CONFIG_MAX_BYTES + 3;
    ini_allow_multiline = false;
    ini_allow_inline_comments = true;
    ini_inline_comment_prefixes = comment_prefixes;
    ini_start_comment_prefixes = comment_prefixes;
    ini_stop_on_first_error = true;
    load_ctx x = {.c = c, .path = path, .d = d, .next = text, .at_line_start = 1};
    rc = ini_parse_stream(read_line, &x, on_ini_key, &x);
    free(text);
    if (rc == 0) {
        return CP_OK;
    }
    if (rc < 0) {
        return cp_diag_set(d, CP_ENOMEM, path, 0, "out of memory");
    }
    if (!x.failed) {
        /* inih itself rejected the line (no '=' or ':', or an unclosed '['). */
        return cp_diag_set(d, CP_EINVAL, path, rc, "not an INI line (expected key = value)");
    }
    d->line = rc;
    return CP_EINVAL;
}

int cp_config_set(cp_config *c, const char *assignment, cp_diag *d) {
    const char *dot = strchr(assignment, '.');
    const char *eq = strchr(assignment, '=');
    if (dot == NULL || eq == NULL || dot > eq || dot == assignment || eq == dot + 1) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "--set %s: expected section.key=value", assignment);
    }
    char section[64], name[64];
    if ((size_t)(dot - assignment) >= sizeof section ||
        (size_t)(eq - dot - 1) >= sizeof name) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "--set %s: name too long", assignment);
    }
    snprintf(section, sizeof section, "%.*s", (int)(dot - assignment), assignment);
    snprintf(name, sizeof name, "%.*s", (int)(eq - dot - 1), dot + 1);
    int rc = set_value(c, section, name, eq + 1, "--set", 0, NULL, d);
    if (rc != CP_OK) {
        /* "--set" is not a file: drop it from the location and name the override instead */
        char msg[sizeof d->msg];
        snprintf(msg, sizeof msg, "%s", d->msg);
        cp_diag_set(d, rc, NULL, 0, "--set %.200s: %.300s", assignment, msg);
    }
    return rc;
}

const char *cp_config_fcd_name(const cp_config *c) {
    return c->run.fcd_format == CP_FCD_GZ ? "fcd.xml.gz" : "fcd.xml";
}

long cp_config_fcd_every(const cp_config *c) {
    long k = c->run.fcd_period_s > 0.0 ? lround(c->run.fcd_period_s / c->run.step_s) : 1;
    return k > 1 ? k : 1;
}

int cp_config_validate(const cp_config *c, cp_diag *d) {
    if (c->vtypes.n > 0 && c->traffic.source != CP_TRAFFIC_ROUTES) {
        const cp_vtype_entry *e = &c->vtypes.e[0];
        return cp_diag_set(d, CP_EINVAL, e->line > 0 ? c->vtypes.file : NULL, e->line,
                           "[vtypes] maps the vTypes of route files (%s = %s): it needs "
                           "traffic.source = routes", e->id, cp_role_names[e->role]);
    }
    if (c->traffic.cav_share + c->traffic.chv_share > 1.0 + 1e-12) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "traffic.cav_share + traffic.chv_share = %g exceeds 1",
                           c->traffic.cav_share + c->traffic.chv_share);
    }
    if (strcmp(c->traffic.pattern, "random") != 0) {
        for (const char *q = c->traffic.pattern; *q != '\0'; q++) {
            if (*q != 'A' && *q != 'C' && *q != 'T' && *q != '.') {
                return cp_diag_set(d, CP_EINVAL, NULL, 0, "traffic.pattern = '%s': '%c' is "
                                   "not A, C, T or .", c->traffic.pattern, *q);
            }
        }
        if ((int)strlen(c->traffic.pattern) != c->traffic.vehicles) {
            return cp_diag_set(d, CP_EINVAL, NULL, 0, "traffic.pattern has %d kinds but "
                               "traffic.vehicles = %d", (int)strlen(c->traffic.pattern),
                               c->traffic.vehicles);
        }
    }
    if (c->human.t_min_s > c->human.t_max_s) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "human.t_min_s = %g exceeds t_max_s = %g",
                           c->human.t_min_s, c->human.t_max_s);
    }
    int rc = cp_pt_check(&c->powertrain, c->run.step_s, d);
    if (rc == CP_OK) {
        rc = cp_acc_check(&c->acc, d);
    }
    if (rc == CP_OK) {
        cp_human_params hp = cp_human_params_from_cfg(&c->human);
        rc = cp_human_check(&hp, c->run.step_s, d);
    }
    if (rc == CP_OK) {
        rc = cp_lc_check(&c->lc, d);
    }
    if (rc == CP_OK && c->run.fcd_period_s > 0.0) {
        /* SUMO writes a timestep when (t - begin) is a multiple of the period: a period that
        ** is no whole number of steps would skip steps unevenly */
        double k = c->run.fcd_period_s / c->run.step_s;
        if (k < 0.5 || fabs(k - (double)lround(k)) > 1e-9 * k) {
            rc = cp_diag_set(d, CP_EINVAL, NULL, 0, "run.fcd_period_s = %g is not a whole "
                             "number of run.step_s = %g steps", c->run.fcd_period_s,
                             c->run.step_s);
        }
    }
    if (rc == CP_OK && c->scenario.leader_source == CP_LEADER_FIELD &&
        c->field.p.t_max_s - c->field.p.t_min_s + 1e-9 < c->run.duration_s) {
        /* a probe uses field time at the run's pace (field.h) */
        rc = cp_diag_set(d, CP_EINVAL, NULL, 0,
                         "field.t_max_s - field.t_min_s = %g s is shorter than "
                         "run.duration_s = %g s", c->field.p.t_max_s - c->field.p.t_min_s,
                         c->run.duration_s);
    }
    /* the checks a run makes later, made here so `config` and the sweep's pre-check refuse
    ** what `run` would refuse */
    if (rc == CP_OK) {
        rc = cp_caccu_check(&c->caccu, d);
    }
    if (rc == CP_OK) {
        rc = cp_v2v_check(&c->v2v, d);
    }
    if (rc == CP_OK) {
        rc = cp_metrics_check(&c->metrics, d);
    }
    /* NGSIM leaders (the corridor's default): the stitched profile runs one step beyond the
    ** run (sim.c) and covers at most the 5 NGSIM lanes */
    int ngsim_leaders = c->traffic.source == CP_TRAFFIC_FLEET &&
                        c->scenario.leader_source == CP_LEADER_NGSIM;
    if (rc == CP_OK && ngsim_leaders && c->scenario.lanes > CP_STITCH_MAX_LANES) {
        rc = cp_diag_set(d, CP_EINVAL, NULL, 0, "scenario.lanes = %d: NGSIM leader profiles "
                         "(scenario.leader_source = ngsim) cover 1 to %d lanes",
                         c->scenario.lanes, CP_STITCH_MAX_LANES);
    }
    if (rc == CP_OK) {
        cp_stitch_params sp = cp_stitch_params_from_cfg(
            &c->ngsim, c->run.duration_s + (ngsim_leaders ? c->run.step_s : 0.0));
        rc = cp_stitch_check(&sp, d);
        if (rc != CP_OK && ngsim_leaders && !(c->run.duration_s + c->run.step_s <= 1e6)) {
            rc = cp_diag_set(d, CP_EINVAL, NULL, 0, "run.duration_s + run.step_s = %.17g "
                             "exceeds the 1e6 s an NGSIM leader profile covers",
                             c->run.duration_s + c->run.step_s);
        }
    }
    if (rc == CP_OK) {
        cp_svis_params sp;
        rc = cp_svis_params_derive(&sp, &c->svis, c->v2v.gps_sd_m, c->sensors.radar_range_sd_m,
                                   c->sensors.radar_rate_sd_mps, d);
    }
    return rc;
}

/* Shortest text that reads back as the same double. */
static void format_double(char *buf, size_t cap, double x) {
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, cap, "%.*g", prec, x);
        if (strtod(buf, NULL) == x) {
            return;
        }
    }
}

int cp_config_write(const cp_config *c, FILE *f) {
    const char *section = "";
    cp_config *mc = (cp_config *)c; /* field() is shared with the setters; we only read */
    for (int i = 0; i < N_KEYS; i++) {
        const key_def *k = &schema[i];
        if (strcmp(section, k->section) != 0) {
            fprintf(f, "%s[%s]\n", i ? "\n" : "", k->section);
            section = k->section;
        }
        const void *p = field(mc, k);
        char num[64];
        switch (k->kind) {
        case K_DOUBLE:
            format_double(num, sizeof num, *(const double *)p);
            fprintf(f, "%s = %s", k->name, num);
            break;
        case K_INT:
            fprintf(f, "%s = %d", k->name, *(const int *)p);
            break;
        case K_BOOL:
            fprintf(f, "%s = %s", k->name, *(const int *)p ? "true" : "false");
            break;
        case K_U64:
            fprintf(f, "%s = %llu", k->name, (unsigned long long)*(const uint64_t *)p);
            break;
        case K_ENUM:
            fprintf(f, "%s = %s", k->name, k->names[*(const int *)p]);
            break;
        case K_STRING:
            fprintf(f, "%s = %s", k->name, (const char *)p);
            break;
        case K_PATH: {
            const char *v = p;
            char abs[PATH_MAX];
            /* the absolute path, unless it would not read back (a link into a folder named
            ** like an INI comment) */
            if (realpath(v, abs) != NULL && ini_unsafe(abs) == NULL) {
                v = abs;
            }
            fprintf(f, "%s = %s", k->name, v);
            break;
        }
        }
        fprintf(f, "  ; %s%s\n", k->doc,
                c->set_[i] ? "" : preset_key(c, k) ? " (preset)" : " (default)");
    }
    /* [vtypes] has free keys: its doc is a comment block, then the entries */
    fprintf(f, "\n[vtypes]\n"
               "; Free keys, with traffic.source = routes: <vType id of the route files> = THV |\n"
               "; CHV | AV | CAV | CAVu | CAVu-LC | draw, the role of every vehicle of that vType\n"
               "; (draw: drawn at entry with traffic.cav_share of [cav] functionality and\n"
               "; traffic.chv_share). Unmapped, our own vTypes keep their rule (THV drawn, THV_RAMP\n"
               "; drawn human, CHV and CHV_RAMP CHV, AV, CAV, CAVu, CAVu-LC automated of that\n"
               "; functionality); a vehicle of any other vType stops the run (exit 2, naming it).\n"
               "; A mapped id the scenario lacks is exit 2 at file:line. A vType of the user's\n"
               "; keeps its own models for human roles with [human] model = sumo (README \"Your\n"
               "; own scenario\"). Default: empty.\n");
    for (int i = 0; i < c->vtypes.n; i++) {
        fprintf(f, "%s = %s\n", c->vtypes.e[i].id, cp_role_names[c->vtypes.e[i].role]);
    }
    return ferror(f) ? CP_EIO : CP_OK;
}
