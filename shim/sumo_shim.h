/*
** sumo_shim.h: the C interface to SUMO, the only boundary between cavplatoon and libsumo
** (or libtraci, its socket twin with the same API; which one is chosen when linking).
**
** Compiles as C11 and as C++. Everything that crosses is a scalar, a NUL-terminated string
** borrowed for the call, a caller-owned buffer or a plain struct declared here. Every call
** returns a cp_status; libsumo exceptions become CP_ESUMO (the handle stays usable) or
** CP_ESUMO_FATAL (the handle is dead: every later call returns CP_ESUMO_FATAL), with the
** message in sv_errmsg(). libsumo is one global instance per process, so a second open
** while one is live returns CP_ESTATE.
**
** Conventions fixed here and nowhere else:
** - gap_m is bumper to bumper: from the ego's front bumper to the leader's rear bumper
**   (getLeader's distance plus the ego's minGap). No leader: has_leader = 0, gap_m = INFINITY.
** - lane_pos_m and x_m, y_m are the front bumper (SUMO's reference point).
** - a vehicle under external control has speed mode 0 (sv_take_control): SUMO applies the
**   commanded speed exactly and no longer prevents collisions; lane-change mode 512, so that
**   only our requests change its lane, into a safe gap.
*/
#ifndef SUMO_SHIM_H
#define SUMO_SHIM_H

#include <stddef.h>

#include "cp_err.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SV_ID_MAX 64

typedef struct sv_sim sv_sim;

/* One vehicle at the current time step. */
typedef struct sv_vehicle {
    char id[SV_ID_MAX];     /* "" with SV_SNAP_NO_STRINGS */
    char type[SV_ID_MAX];   /* "" with SV_SNAP_NO_STRINGS */
    char lane[SV_ID_MAX];   /* lane id, "" while not on a lane (or with SV_SNAP_NO_STRINGS) */
    int lane_index;         /* 0 = rightmost */
    int lane_key;           /* the lane as a small integer (equal keys = equal lane ids), -1
                            ** while not on a lane */
    int edge_key;           /* the lane's edge (its id without "_<index>"; the whole id when
                            ** that is empty) as a small integer, -1 while not on a lane */
    int user;               /* the caller's index bound with sv_bind, -1 when unbound */
    double lane_pos_m;      /* front bumper along the lane [m] */
    int has_pos;            /* 1 when x_m, y_m are filled (see SV_SNAP_BOUND_POSITIONS) */
    double x_m, y_m;        /* front bumper, network coordinates [m] */
    double v_mps;           /* speed [m/s] */
    double a_mps2;          /* acceleration over the last step [m/s^2] */
    double length_m;        /* vehicle length [m] */
    int has_leader;         /* 1 when a leader was found within the look-ahead */
    char leader[SV_ID_MAX]; /* leader id, "" when none (or with SV_SNAP_NO_STRINGS) */
    int leader_user;        /* the leader's sv_bind index, -1 when none or unbound */
    double gap_m;           /* bumper-to-bumper gap to the leader [m], INFINITY when none */
} sv_vehicle;

/* sv_snapshot flags. */
enum {
    SV_SNAP_LEADERS = 1,         /* leader and gap from SUMO's getLeader for every vehicle */
    SV_SNAP_NO_STRINGS = 2,      /* leave id, type, lane and leader "": use user, lane_key
                                 ** and leader_user (no string copies per vehicle) */
    SV_SNAP_BOUND_POSITIONS = 4  /* x_m, y_m only for vehicles bound with want_pos (one
                                 ** libsumo call less for the others); sv_position fills
                                 ** the rest on demand */
};

typedef struct sv_collision {
    char collider[SV_ID_MAX];
    char victim[SV_ID_MAX];
    char lane[SV_ID_MAX];
    double pos_m;
    double collider_v_mps;
    double victim_v_mps;
} sv_collision;

/* Vehicle to insert. */
typedef struct sv_vehicle_spec {
    const char *id;
    const char *route;
    const char *type;
    int lane_index;
    double pos_m;   /* front bumper along the first lane [m] */
    double v_mps;   /* departure speed [m/s] */
} sv_vehicle_spec;

/* Starts SUMO with argv (argv[0] is the binary: "sumo" or "sumo-gui"; libsumo ignores it,
** libtraci starts it). On failure *out is NULL and d holds SUMO's message. */
int sv_open(sv_sim **out, int argc, const char *const *argv, cp_diag *d);

/* Closes SUMO (flushing its outputs) and frees the handle. Accepts NULL. */
void sv_close(sv_sim *s);

/* The last error message of s ("" when none). */
const char *sv_errmsg(const sv_sim *s);

/* SUMO's version string, e.g. "SUMO 1.15.0". */
int sv_version(sv_sim *s, char *buf, size_t cap);

/* The version of the linked libsumo ("SUMO 1.15.0") with no simulation open, for
** `cavplatoon --version`. The libtraci build knows it only from a connected SUMO: CP_ESTATE. */
int sv_lib_version(char *buf, size_t cap);

/* Advances one step. */
int sv_step(sv_sim *s);

/* Simulation time [s]. */
int sv_time(sv_sim *s, double *t_s);

/* Fills buf with up to cap vehicles in the network; *n is how many there are (when *n > cap
** the call returns CP_ERANGE and the first cap are filled). flags (SV_SNAP_*): with
** SV_SNAP_LEADERS, each entry's leader and gap come from SUMO's getLeader, bounded by
** look_ahead_m; without, they are left empty (has_leader = 0) for the caller to fill, e.g.
** from a sorted snapshot and sv_leader where that is not enough. (flags 0 and 1 are the
** earlier with_leaders = 0 and 1.)
** The vehicles are those getIDList lists (on a lane, or parked), in the order they
** departed, not getIDList's: the shim keeps the list from each step's departures and
** arrivals, so a tick costs no id list and no id lookup. Static facts (type, length,
** minGap) are read once per vehicle and again after sv_set_type / sv_set_length; the lane
** index is read once per lane id. Per vehicle and tick: lane id, lane position, speed,
** acceleration and (unless SV_SNAP_BOUND_POSITIONS leaves it out) position, one libsumo
** getter each. With the environment variable CP_SHIM_CHECK=1 (tests) every snapshot is
** also read the plain way (getIDList, one getter per value) and compared: a difference is
** CP_ESUMO with the first one in sv_errmsg(). */
int sv_snapshot(sv_sim *s, sv_vehicle *buf, size_t cap, size_t *n, double look_ahead_m,
                int flags);

/* Binds vehicle `id` (added or departed, or not yet: the binding waits for it) to the
** caller's index `user` (>= 0), reported in sv_vehicle.user and leader_user; want_pos:
** its position is wanted in every snapshot (SV_SNAP_BOUND_POSITIONS). */
int sv_bind(sv_sim *s, const char *id, int user, int want_pos);

/* Fills x_m, y_m (has_pos = 1) of entry k of the last snapshot (buf as given to it). */
int sv_position(sv_sim *s, sv_vehicle *buf, size_t k);

/* SUMO's leader of one vehicle within look_ahead_m, with the gap convention above. */
int sv_leader(sv_sim *s, const char *id, double look_ahead_m, sv_vehicle *v);

/* sv_leader for entry k of the last snapshot (buf as given to it), without the id: its
** leader_user and gap; leader stays "" with SV_SNAP_NO_STRINGS given to that snapshot. */
int sv_leader_k(sv_sim *s, sv_vehicle *buf, size_t k, double look_ahead_m);

/* Commands the speed of entry k of the last snapshot (as sv_set_speed, without the id). */
int sv_set_speed_k(sv_sim *s, size_t k, double v_mps);

/* Ids that departed (entered the network) or arrived (left it) in the last step, into a
** caller array of cap ids; *n as in sv_snapshot. */
int sv_departed(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n);
int sv_arrived(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n);

/* Ids that SUMO still holds back (insertion refused so far); *n as in sv_snapshot. */
int sv_pending(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n);

/* Ids that SUMO started to teleport in the last step; *n as in sv_snapshot. */
int sv_teleported(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n);

/* Removes a vehicle from the simulation (it then arrives, like a vehicle that left). */
int sv_remove(sv_sim *s, const char *id);

/* Collisions SUMO detected in the last step; *n as in sv_snapshot. */
int sv_collisions(sv_sim *s, sv_collision *buf, size_t cap, size_t *n);

/* Inserts a vehicle at an exact lane, position and speed (departs at the next step). */
int sv_add_vehicle(sv_sim *s, const sv_vehicle_spec *spec);

/* Puts a vehicle under external control: speed mode 0, lane-change mode 512. */
int sv_take_control(sv_sim *s, const char *id);

/* Forbids a human-driven vehicle every lane change of its own (lane-change mode 0). */
int sv_freeze_lanes(sv_sim *s, const char *id);

/* Gives a vehicle back SUMO's own lane changing (lane-change mode 1621, SUMO's default: its
** vType's lane-change model), e.g. after sv_take_control. */
int sv_own_lane_changes(sv_sim *s, const char *id);

/* Commands the speed to reach by the end of the next step [m/s]. */
int sv_set_speed(sv_sim *s, const char *id, double v_mps);

/* Requests a change to lane_index, held for duration_s. */
int sv_change_lane(sv_sim *s, const char *id, int lane_index, double duration_s);

/* Sets the desired time headway (SUMO's tau) of one vehicle [s]. */
int sv_set_tau(sv_sim *s, const char *id, double tau_s);

/* The vehicle type id of a vehicle (as SUMO reports it). */
int sv_vehicle_type(sv_sim *s, const char *id, char *buf, size_t cap);

/* The first edge of a route and its number of lanes. */
int sv_route_lanes(sv_sim *s, const char *route, char *edge, size_t cap, int *lanes);

/* The length of lane `lane_index` of an edge [m]. */
int sv_lane_length(sv_sim *s, const char *edge, int lane_index, double *length_m);

/* Switches a vehicle to another vehicle type. */
int sv_set_type(sv_sim *s, const char *id, const char *type);

/* *exists = 1 when the loaded scenario defines vehicle type `type`, else 0. */
int sv_type_exists(sv_sim *s, const char *type, int *exists);

/* The ids of every vehicle type SUMO knows now (its DEFAULT_* types included; a route
** file's vTypes are read with its first --route-steps chunk). CP_ERANGE when more than cap:
** *n is then the full count and the first cap are written. */
int sv_type_ids(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n);

/* Reads a generic vehicle parameter ("" when it is not set). */
int sv_get_param(sv_sim *s, const char *id, const char *key, char *buf, size_t cap);

/* Sets a vehicle's own length [m] (a vehicle-specific copy of its type). */
int sv_set_length(sv_sim *s, const char *id, double length_m);

/* Sets a generic vehicle parameter (shown in FCD with --fcd-output.params). */
int sv_set_param(sv_sim *s, const char *id, const char *key, const char *value);

/* Sets a vehicle's colour, 0-255 per channel. */
int sv_set_color(sv_sim *s, const char *id, int r, int g, int b, int a);

/* Reads a vehicle-type attribute SUMO really uses, by libsumo getter name: "tau", "accel",
** "decel", "minGap", "length", "maxSpeed", "speedFactor", or a car-following parameter
** through VehicleType::getParameter ("carFollowModel.<attr>"). For checking vType files. */
int sv_type_value(sv_sim *s, const char *type, const char *attr, char *buf, size_t cap);

/* sumo-gui only (the libtraci build; elsewhere these return CP_OK and do nothing). Shows a
** window of window_m around vehicle id and keeps it in view (GUI.trackVehicle). */
int sv_gui_follow(sv_sim *s, const char *id, double window_m);

/* Puts a legend in the view's top-left corner: one POI per label in its colour, named by its
** type (the view settings show POI types): add = 1 adds them, add = 0 moves them to where
** the view is now. */
int sv_gui_legend(sv_sim *s, int n, const char *const *labels, const int (*rgb)[3],
                  int add);

#ifdef __cplusplus
}
#endif
#endif
