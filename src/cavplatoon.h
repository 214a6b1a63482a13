/*
** cavplatoon.h: the public C API of the cavplatoon controller (libcavplatoon).
**
** The controller is everything `cavplatoon run` does except talking to SUMO: the lane
** leaders' profiles, the automated vehicles' SVIS, planners, powertrains and lane-change
** decisions, the paper's human model, the metrics and the summary. A client owns the
** traffic simulation (its own libsumo or TraCI loop) and, every step:
**
**   1. cp_controller_step(): hands over the state of every vehicle present (the snapshot
**      conventions below) and gets back the commands to apply before it steps SUMO;
**   2. steps its simulation;
**   3. reports what happened in the step: cp_controller_depart() for every vehicle that
**      entered (it gets back the commands that configure it), cp_controller_arrive() for
**      every vehicle that left, cp_controller_collisions(), cp_controller_teleported().
**
** At the start cp_controller_fleet() lists the vehicles the configuration inserts (lane
** leaders and the drawn fleet: id, vType, route, lane, position, speed), so that a client
** inserts exactly what `run` inserts; with traffic.source = routes the list is empty and
** the vehicles come from the client's route files. At the end cp_controller_finish() and
** cp_controller_summary_json() give summary.json's content.
**
** Conventions (those of cavplatoon's own SUMO loop; docs/API.md):
** - t_s is the simulation time after the last step (libsumo Simulation.getTime()), i.e.
**   the time of the step about to be computed; the snapshot is the state at t_s - step_s.
** - lane_pos_m and x_m, y_m are the front bumper (SUMO's reference point).
** - gap_m is bumper to bumper, from the ego's front bumper to the leader's rear bumper
**   (getLeader's distance plus the ego's minGap); no leader: has_leader = 0.
** - lane_index 0 is the rightmost lane.
** - Commanded vehicles (automated, lane leaders, paper-model humans) are under external
**   control: speed mode 0 (SUMO applies the commanded speed exactly), lane-change mode 512
**   (only the controller's requests change their lane). CP_CMD_TAKE_CONTROL says when.
**
** Errors: every function returns a status (CP_OK = 0 or a negative CP_E* value). The
** reason is kept on the handle (cp_controller_errmsg) until the next call on it. Functions
** never print, exit or abort. A NULL handle gives CP_EINVAL.
**
** Ownership: the caller owns every buffer it passes; strings passed in are borrowed for the
** call. Nothing returned points into the controller except cp_controller_errmsg() and
** cp_status_name() (valid until the next call on the handle / forever).
**
** Threading: no global state. Controllers are independent; one controller must be used by
** one thread at a time. (libsumo itself is one instance per process.)
**
** Determinism: the same configuration and seed and the same world states give the same
** commands and summary, bit for bit, whatever else runs in the process.
**
** ABI: plain C99, no SUMO type. Compiles as C and C++.
*/
#ifndef CAVPLATOON_H
#define CAVPLATOON_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The API's version: bumped with every incompatible change (also the SONAME's major). */
#define CAVPLATOON_API_VERSION 1

/* Status codes: the one list; cavplatoon's own cp_err.h takes it from here. */
#define CP_STATUS_LIST(X)                                                         \
    X(CP_OK, 0, "ok")                                                             \
    X(CP_ERR, -1, "error")                                                        \
    X(CP_EINVAL, -2, "invalid argument")                                          \
    X(CP_ENOMEM, -3, "out of memory")                                             \
    X(CP_ENOTFOUND, -4, "not found")                                              \
    X(CP_ESTATE, -5, "wrong state")                                               \
    X(CP_ESUMO, -6, "SUMO error")                                                 \
    X(CP_ESUMO_FATAL, -7, "fatal SUMO error")                                     \
    X(CP_EIO, -8, "input/output error")                                           \
    X(CP_ERANGE, -9, "buffer too small")                                          \
    X(CP_EINTR, -10, "interrupted")

typedef enum cp_status {
#define CP_STATUS_ENUM(name, value, text) name = value,
    CP_STATUS_LIST(CP_STATUS_ENUM)
#undef CP_STATUS_ENUM
} cp_status;

/* Every id (vehicle, lane, vType, route) fits in CP_ID_MAX bytes with its NUL. */
#define CP_ID_MAX 64

typedef struct cp_controller cp_controller;

/* Roles of vehicles (the values of cavplatoon's [vtypes] and its reports' "by_role"). */
typedef enum cp_role {
    CP_ROLE_DEFAULT = -1, /* as `run` decides: with traffic.source = routes the [vtypes]
                          ** mapping, our own vTypes' rules, or drawn with the shares */
    CP_ROLE_THV = 0,      /* traditional human-driven vehicle */
    CP_ROLE_CHV = 1,      /* connected human-driven vehicle */
    CP_ROLE_AV = 2,       /* automated, ACC only */
    CP_ROLE_CAV = 3,      /* automated, CACC with its predecessor */
    CP_ROLE_CAVU = 4,     /* automated, CACCu with its two predecessors */
    CP_ROLE_CAVU_LC = 5,  /* CAVu that also changes lanes to join connected leaders */
    CP_ROLE_DRAW = 6,     /* drawn with the traffic shares at entry */
    CP_ROLE_LEAD = 7      /* a lane leader driven along its speed profile */
} cp_role;

/* Control modes (FCD parameter "ctrl"). */
typedef enum cp_mode {
    CP_MODE_ACC = 0,
    CP_MODE_CACC = 1,
    CP_MODE_CACCU = 2,
    CP_MODE_HUMAN = 3,
    CP_MODE_LEAD = 4
} cp_mode;

/* SVIS verdicts and the targets they are about (FCD parameters svis_front, svis_second,
** svis_left, svis_right). */
typedef enum cp_svis_verdict {
    CP_SVIS_UNKNOWN = 0,
    CP_SVIS_CONNECTED = 1,
    CP_SVIS_UNCONNECTED = 2
} cp_svis_verdict;
#define CP_SVIS_TARGETS 4 /* front, second, left, right */

/* A vehicle the configuration inserts before the first step. */
typedef struct cp_vehicle_init {
    int handle;            /* the controller's index of the vehicle */
    char id[CP_ID_MAX];
    char type[CP_ID_MAX];  /* vType to insert it with */
    char route[CP_ID_MAX]; /* route id */
    int role;              /* cp_role */
    int lane_index;        /* on the route's first edge */
    double pos_m;          /* front bumper along that lane [m] */
    double v_mps;          /* departure speed [m/s] */
} cp_vehicle_init;

/* One vehicle's state at the current step (see the conventions above). Vehicles the
** controller does not know (never declared) are ignored. */
typedef struct cp_vehicle_state {
    char id[CP_ID_MAX];
    char lane[CP_ID_MAX];   /* lane id, "" while not on a lane */
    int lane_index;
    double lane_pos_m;      /* front bumper along the lane [m] */
    double x_m, y_m;        /* front bumper, network coordinates [m] */
    double v_mps;           /* speed [m/s] */
    double a_mps2;          /* acceleration over the last step [m/s^2] */
    double length_m;        /* [m] */
    int has_leader;         /* 1 when a leader was found within the radar range */
    char leader[CP_ID_MAX]; /* leader id, "" when none */
    double gap_m;           /* bumper-to-bumper gap [m]; ignored without a leader */
} cp_vehicle_state;

/* The same state without strings, for cp_controller_step_h (the path `run` takes: no id
** lookup or string copy per vehicle and tick). Vehicles are named by their handles
** (cp_controller_fleet, cp_controller_depart); the edge is a key of the client's choosing. */
typedef struct cp_vehicle_state_h {
    int handle;             /* the vehicle's handle; one the controller never gave is ignored */
    int edge_key;           /* its lane's edge (the lane id without its "_<index>"): equal keys
                            ** exactly when on the same edge; -1 while not on a lane */
    int lane_index;
    double lane_pos_m;      /* front bumper along the lane [m] */
    int has_pos;            /* 1: x_m, y_m are given; 0: the controller asks the position
                            ** function for them when it needs them (see
                            ** cp_controller_set_position_fn) */
    double x_m, y_m;        /* front bumper, network coordinates [m] */
    double v_mps;           /* speed [m/s] */
    double a_mps2;          /* acceleration over the last step [m/s^2] */
    double length_m;        /* [m] */
    int has_leader;         /* 1 when a leader was found within the radar range */
    int leader_handle;      /* the leader's handle; -1 when none or one the controller never
                            ** gave (such a leader counts as no leader, as an unknown id) */
    double gap_m;           /* bumper-to-bumper gap [m]; ignored without a leader */
} cp_vehicle_state_h;

/* The position of vehicle `handle` in the world state of the step being computed (its front
** bumper, as x_m, y_m), for cp_controller_step_h entries given with has_pos = 0. Returns
** CP_OK, or a status that makes the step fail with it. */
typedef int (*cp_position_fn)(void *ctx, int handle, double *x_m, double *y_m);

/* A vehicle that entered the network in the last step. Set role to CP_ROLE_DEFAULT unless
** the client decides it (0 is CP_ROLE_THV). */
typedef struct cp_departure {
    const char *id;
    const char *type;      /* its vType as the simulation reports it */
    double length_m;       /* a measured length to give it (route-file parameter
                           ** ngsim_length_m in our scenarios), 0 = keep its vType's */
    int role;              /* cp_role; CP_ROLE_DEFAULT = as `run` decides */
    double type_tau_s;     /* its vType's tau and minGap as SUMO has them: the spacing */
    double type_min_gap_m; /* policy of a user's vType's humans (read only for those) */
} cp_departure;

typedef struct cp_collision_info {
    char collider[CP_ID_MAX];
    char victim[CP_ID_MAX];
    char lane[CP_ID_MAX];
    double pos_m;
    double collider_v_mps;
    double victim_v_mps;
} cp_collision_info;

/* What one command asks of the simulation, as flags. A client applies them in this order
** (the order matters: a vType switch replaces a vehicle-specific length or headway). */
enum cp_command_flags {
    CP_CMD_TYPE = 1 << 0,           /* switch the vehicle to vType `type` */
    CP_CMD_TYPE_IF_DEFINED = 1 << 1, /* with CP_CMD_TYPE: only if the scenario defines it */
    CP_CMD_LENGTH = 1 << 2,         /* set its own length to length_m */
    CP_CMD_TAKE_CONTROL = 1 << 3,   /* speed mode 0, lane-change mode 512 */
    CP_CMD_FREEZE_LANES = 1 << 4,   /* lane-change mode 0: no lane change of its own */
    CP_CMD_OWN_LANE_CHANGES = 1 << 10, /* lane-change mode 1621 (SUMO's default: its vType's
                                    ** own lane changing), applied right after
                                    ** CP_CMD_TAKE_CONTROL */
    CP_CMD_TAU = 1 << 5,            /* set its desired time headway (SUMO's tau) to tau_s */
    CP_CMD_MODE = 1 << 6,           /* mode changed: FCD params ctrl = mode_name,
                                    ** ctrl_id = mode, colour rgba */
    CP_CMD_SVIS = 1 << 7,           /* for each bit t of svis_changed: FCD param
                                    ** cp_svis_param_name(t) = svis_name[t] */
    CP_CMD_LANE = 1 << 8,           /* request a change to lane_index, held lane_hold_s */
    CP_CMD_SPEED = 1 << 9           /* command v_mps for the end of the next step */
};

typedef struct cp_command {
    char id[CP_ID_MAX];
    int handle;        /* the vehicle's index (cp_controller_depart, cp_controller_fleet) */
    unsigned flags;    /* cp_command_flags */
    char type[CP_ID_MAX];
    double length_m;
    double tau_s;
    int mode;          /* cp_mode */
    char mode_name[16];
    int rgba[4];
    unsigned svis_changed;              /* bit t: target t's verdict to be shown */
    int svis[CP_SVIS_TARGETS];          /* cp_svis_verdict of every target */
    char svis_name[CP_SVIS_TARGETS][16];
    int lane_index;
    double lane_hold_s;
    double v_mps;
} cp_command;

/* ---- lifecycle ---- */

/* Creates a controller from a configuration file (NULL: the built-in defaults) and then
** n_set "section.key=value" overrides, parsed and checked exactly like `cavplatoon run
** CONFIG --set ...`. out_dir, when not NULL, is an existing folder where the controller
** writes svis_events.csv, lc_blocked.csv and vehicles.csv (as `run`); NULL writes no file.
** On failure *out is NULL and msg (when not NULL, cap bytes) holds one line, with file:line
** when an input file is at fault. */
int cp_controller_create(cp_controller **out, const char *config_path,
                         const char *const *set, size_t n_set, const char *out_dir,
                         char *msg, size_t msg_cap);

/* Frees the controller and closes its files. Accepts NULL. */
void cp_controller_destroy(cp_controller *c);

/* The last error message on c ("" when none; "invalid handle" for NULL). */
const char *cp_controller_errmsg(const cp_controller *c);

/* A static name of a status code ("ok", "buffer too small", ...). Never NULL. */
const char *cp_status_name(int status);

/* The API version the library was built with (CAVPLATOON_API_VERSION). */
int cp_api_version(void);

/* ---- configuration, for the client's loop ---- */

/* The value of a configuration key ("run.step_s", "scenario.sumo_cfg", ...) as text, as
** `cavplatoon config` prints it. CP_ENOTFOUND for an unknown key, CP_ERANGE with *len the
** needed size (NUL included) when cap is too small. len may be NULL. */
int cp_controller_config_get(cp_controller *c, const char *key, char *buf, size_t cap,
                             size_t *len);

/* The seed to give SUMO (--seed), derived from traffic.seed as `run` does. */
int cp_controller_sumo_seed(cp_controller *c, unsigned long long *seed);

/* ---- the fleet ---- */

/* The vehicles the configuration inserts (empty with traffic.source = routes), in the
** order `run` inserts them (lane by lane, front to back); *n is how many there are
** (CP_ERANGE when *n > cap, the first cap filled). */
int cp_controller_fleet(cp_controller *c, cp_vehicle_init *buf, size_t cap, size_t *n);

/* Checks that the route's first edge (`edge`, with n_lanes lanes of lane_length_m[i])
** holds the fleet: the configured lanes exist and each lane's column fits. CP_EINVAL with
** the reason otherwise. */
int cp_controller_check_network(cp_controller *c, const char *edge, int n_lanes,
                                const double *lane_length_m);

/* With traffic.source = routes, before the first step: the n vTypes the scenario defines
** (libsumo VehicleType.getIDList). Every [vtypes] id must be one of them (CP_EINVAL at its
** configuration line); with cav.controller = sumo-cacc SUMO_CACC must be. A vehicle of an
** unmapped vType fails at its departure. The controller keeps the list: a vehicle of one of
** our vType names keeps its vType where the scenario lacks the project's type it would get.
** Without this call every type is taken to exist. */
int cp_controller_check_vtypes(cp_controller *c, const char (*types)[CP_ID_MAX], size_t n);

/* ---- one step ---- */

/* One controller tick at time t_s (see the conventions) with the state of the n vehicles
** present. Writes the commands of this tick into cmds (cap entries), *n_cmds of them; at
** most one per known vehicle present. When cap is smaller than the known vehicles present,
** nothing is computed: CP_ERANGE with *n_cmds the needed capacity. CP_EINVAL for a NaN or
** infinite number of a known vehicle (nothing computed). */
int cp_controller_step(cp_controller *c, double t_s, const cp_vehicle_state *world, size_t n,
                       cp_command *cmds, size_t cap, size_t *n_cmds);

/* cp_controller_step with the world state by handles (cp_vehicle_state_h): the same
** commands and summary, bit for bit, as cp_controller_step given the same vehicles by id
** (a handle given twice: its last entry counts). */
int cp_controller_step_h(cp_controller *c, double t_s, const cp_vehicle_state_h *world,
                         size_t n, cp_command *cmds, size_t cap, size_t *n_cmds);

/* Sets the function (and its ctx) that cp_controller_step_h asks for the positions left out
** of its world state; NULL: every entry must have has_pos = 1. The controller asks for the
** position of each vehicle that broadcasts or is automated (cp_controller_needs_position)
** at every step, and of the others only when a radar measures them: a client that reads
** positions only on request saves one read per vehicle and step for most humans. */
int cp_controller_set_position_fn(cp_controller *c, cp_position_fn fn, void *ctx);

/* *needs = 1 when the controller reads vehicle `handle`'s position at every step (it
** broadcasts V2V messages or is automated), else 0. Known once the vehicle has its handle. */
int cp_controller_needs_position(cp_controller *c, int handle, int *needs);

/* A vehicle entered the network in the last step (t_s: the time after that step). Gives
** back the commands that configure it (apply them in order, before the next
** cp_controller_step), *n_cmds of them (at most 2: cap must be at least 2, else CP_ERANGE
** with nothing done), and its
** handle (may be NULL). A vehicle of cp_controller_fleet() departs with its handle; with
** traffic.source = routes an unknown id is registered (CP_ERANGE beyond
** traffic.max_vehicles); otherwise an unknown id is ignored: *handle = -1, no command. */
int cp_controller_depart(cp_controller *c, double t_s, const cp_departure *dep,
                         cp_command *cmds, size_t cap, size_t *n_cmds, int *handle);

/* A vehicle left the network (arrived or was removed). Unknown ids are ignored. */
int cp_controller_arrive(cp_controller *c, const char *id);

/* Collisions the simulation detected in the last step (counted; each pair remembered once
** with its first time). */
int cp_controller_collisions(cp_controller *c, double t_s, const cp_collision_info *col,
                             size_t n);

/* A vehicle started to teleport in the last step. */
int cp_controller_teleported(cp_controller *c, double t_s, const char *id);

/* Fault injection ([faults] remove_id, remove_at_s): after the events of a step, *remove
** is 1 when the configuration asks to remove vehicle `id` now (once); the client removes it
** from its simulation (it then arrives). */
int cp_controller_fault(cp_controller *c, double t_s, int *remove, char *id, size_t cap);

/* ---- the end ---- */

/* Ends the run: sim_time_s and steps reached, the vehicles the simulation never inserted,
** interrupted = 1 when the run stopped early. Writes vehicles.csv and closes the files of
** out_dir (with the error of any write that failed). Later steps give CP_ESTATE. */
int cp_controller_finish(cp_controller *c, double sim_time_s, long steps,
                         int insertion_refused, int interrupted);

/* Tells the summary which simulator ran ("SUMO 1.15.0"). */
int cp_controller_set_simulator(cp_controller *c, const char *version);

/* The summary as JSON text (summary.json's content as `run` writes it, without the
** timing keys wall_time_s and profile), after cp_controller_finish. *len is the length
** with the NUL; CP_ERANGE with *len when cap is too small (buf may then be NULL). */
int cp_controller_summary_json(cp_controller *c, char *buf, size_t cap, size_t *len);

/* ---- names ---- */

/* "ACC", "CACC", "CACCu", "HUMAN", "LEAD"; NULL for another value. */
const char *cp_mode_name(int mode);

/* The FCD parameter of SVIS target t: "svis_front", "svis_second", "svis_left",
** "svis_right"; NULL for another value. */
const char *cp_svis_param_name(int t);

#ifdef __cplusplus
}
#endif
#endif
