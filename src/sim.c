/*
** sim.c: cavplatoon's own SUMO loop (see sim.h), a client of the controller's public API
** (cavplatoon.h) like any other: it opens SUMO, inserts the fleet the controller lists,
** and every step takes the snapshot, finds the leaders, hands the world state to
** cp_controller_step, applies the commands it gets back, steps SUMO and reports the
** departures, arrivals, teleports and collisions. The only src/ file that calls the shim.
*/
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cavplatoon.h"
#include "ctl.h"
#include "idmap.h"
#include "lanechange.h"
#include "sim_gui.h"
#include "sumo_shim.h"

volatile sig_atomic_t cp_sim_stop_requested = 0;

typedef struct loop {
    const cp_config *cfg;
    const cp_sim_opts *opts;
    cp_run_result *res;
    cp_controller *ctl;
    sv_sim *sumo;
    sv_vehicle *snap;         /* this tick's snapshot */
    size_t snap_cap, nsnap;
    cp_vehicle_state_h *world; /* the declared vehicles of it, for the controller */
    cp_command *cmds;
    size_t cmds_cap;
    char (*idbuf)[SV_ID_MAX];
    size_t idbuf_cap;
    sv_collision *coll;
    cp_collision_info *coll_info;
    size_t coll_cap;
    cp_idmap ids;             /* declared vehicles: id -> the controller's handle */
    int hcap;                 /* handles are 0 .. hcap - 1 */
    unsigned char *driving;   /* per handle: departed and not yet arrived */
    int *snap_of;             /* per handle: index in this tick's snapshot, -1 */
    cp_nb_entry *nb;          /* this tick's declared vehicles sorted by (lane, position) */
    size_t nnb;
    cp_nb_order nb_order;     /* last tick's order of nb (cp_nb_build) */
    cp_gui_view gui;          /* --gui: the sumo-gui view (sim_gui.h) */
} loop;

static int sumo_fail(loop *s, int rc, const char *what, cp_diag *d) {
    return cp_diag_set(d, rc, NULL, 0, "SUMO: %s: %s", what, sv_errmsg(s->sumo));
}

/* A controller failure as the loop's: its diagnostic (file:line and all). */
static int ctl_fail(loop *s, int rc, cp_diag *d) {
    *d = *cp_ctl_diag(s->ctl);
    if (d->msg[0] == '\0') {
        cp_diag_set(d, rc, NULL, 0, "controller: %s", cp_strerror(rc));
    }
    return rc;
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Applies one command in the order cavplatoon.h prescribes; k is the vehicle's entry in
** the last snapshot (the speed is sent by it, without an id lookup of ours), -1 when the
** snapshot is older than the last step. */
static int apply(loop *s, const cp_command *c, long k) {
    int rc = CP_OK;
    const char *id = c->id;
    if (c->flags & CP_CMD_TYPE) {
        int exists = 1;
        if (c->flags & CP_CMD_TYPE_IF_DEFINED) {
            rc = sv_type_exists(s->sumo, c->type, &exists);
        }
        if (rc == CP_OK && exists) {
            rc = sv_set_type(s->sumo, id, c->type);
        }
    }
    if (rc == CP_OK && (c->flags & CP_CMD_LENGTH)) {
        rc = sv_set_length(s->sumo, id, c->length_m);
    }
    if (rc == CP_OK && (c->flags & CP_CMD_TAKE_CONTROL)) {
        rc = sv_take_control(s->sumo, id);
    }
    if (rc == CP_OK && (c->flags & CP_CMD_OWN_LANE_CHANGES)) {
        rc = sv_own_lane_changes(s->sumo, id);
    }
    if (rc == CP_OK && (c->flags & CP_CMD_FREEZE_LANES)) {
        rc = sv_freeze_lanes(s->sumo, id);
    }
    if (rc == CP_OK && (c->flags & CP_CMD_TAU)) {
        rc = sv_set_tau(s->sumo, id, c->tau_s);
    }
    if (rc == CP_OK && (c->flags & CP_CMD_MODE)) {
        char num[8];
        snprintf(num, sizeof num, "%d", c->mode);
        rc = sv_set_param(s->sumo, id, "ctrl", c->mode_name);
        if (rc == CP_OK) {
            rc = sv_set_param(s->sumo, id, "ctrl_id", num);
        }
        if (rc == CP_OK) {
            rc = sv_set_color(s->sumo, id, c->rgba[0], c->rgba[1], c->rgba[2], c->rgba[3]);
        }
    }
    for (int t = 0; rc == CP_OK && (c->flags & CP_CMD_SVIS) && t < CP_SVIS_TARGETS; t++) {
        if (c->svis_changed & (1u << t)) {
            rc = sv_set_param(s->sumo, id, cp_svis_param_name(t), c->svis_name[t]);
        }
    }
    if (rc == CP_OK && (c->flags & CP_CMD_LANE)) {
        rc = sv_change_lane(s->sumo, id, c->lane_index, c->lane_hold_s);
    }
    if (rc == CP_OK && (c->flags & CP_CMD_SPEED)) {
        rc = k >= 0 ? sv_set_speed_k(s->sumo, (size_t)k, c->v_mps)
                    : sv_set_speed(s->sumo, id, c->v_mps);
    }
    return rc;
}

/* Snapshots name vehicle `id` by the controller's handle h, and read its position every tick
** only when the controller reads it every tick (the others' on request: position()). */
static int bind(loop *s, const char *id, int h) {
    int needs = 1;
    cp_controller_needs_position(s->ctl, h, &needs);
    return sv_bind(s->sumo, id, h, needs);
}

/* cp_position_fn: the position of a vehicle the snapshot left out (a radar's target). */
static int position(void *ctx, int handle, double *x_m, double *y_m) {
    loop *s = ctx;
    if (handle < 0 || handle >= s->hcap || s->snap_of[handle] < 0) {
        return CP_EINVAL;
    }
    size_t k = (size_t)s->snap_of[handle];
    int rc = sv_position(s->sumo, s->snap, k);
    *x_m = s->snap[k].x_m;
    *y_m = s->snap[k].y_m;
    return rc;
}

/* Inserts the vehicles the controller lists, once the network is known to hold them. */
static int insert_fleet(loop *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    size_t n = 0;
    int rc = cp_controller_fleet(s->ctl, NULL, 0, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return ctl_fail(s, rc, d);
    }
    if (n == 0) {
        return CP_OK; /* traffic.source = routes: SUMO inserts them from its route files */
    }
    /* the network must have the lanes the configuration names */
    char edge[SV_ID_MAX];
    int n_lanes = 0;
    rc = sv_route_lanes(s->sumo, c->scenario.route, edge, sizeof edge, &n_lanes);
    if (rc != CP_OK) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "scenario.route = '%s': %s",
                           c->scenario.route, sv_errmsg(s->sumo));
    }
    double *len = calloc((size_t)(n_lanes > 0 ? n_lanes : 1), sizeof *len);
    cp_vehicle_init *fleet = calloc(n, sizeof *fleet);
    if (len == NULL || fleet == NULL) {
        free(len);
        free(fleet);
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    for (int l = 0; l < n_lanes && l < c->scenario.lanes && rc == CP_OK; l++) {
        if ((rc = sv_lane_length(s->sumo, edge, l, &len[l])) != CP_OK) {
            rc = sumo_fail(s, rc, "lane length", d);
        }
    }
    if (rc == CP_OK && (rc = cp_controller_check_network(s->ctl, edge, n_lanes, len)) != CP_OK) {
        rc = ctl_fail(s, rc, d);
    }
    if (rc == CP_OK && (rc = cp_controller_fleet(s->ctl, fleet, n, &n)) != CP_OK) {
        rc = ctl_fail(s, rc, d);
    }
    for (size_t i = 0; i < n && rc == CP_OK; i++) {
        const cp_vehicle_init *e = &fleet[i];
        sv_vehicle_spec spec = {.id = e->id, .route = e->route, .type = e->type,
                                .lane_index = e->lane_index, .pos_m = e->pos_m,
                                .v_mps = e->v_mps};
        if ((rc = sv_add_vehicle(s->sumo, &spec)) != CP_OK) {
            rc = sumo_fail(s, rc, "cannot add vehicle", d);
        } else if (e->handle < 0 || e->handle >= s->hcap ||
                   cp_idmap_put(&s->ids, e->id, e->handle) != CP_OK) {
            rc = cp_diag_set(d, CP_ERR, NULL, 0, "fleet handle %d out of range", e->handle);
        } else if ((rc = bind(s, e->id, e->handle)) != CP_OK) {
            rc = sumo_fail(s, rc, "bind", d);
        }
    }
    free(len);
    free(fleet);
    return rc;
}

/* Reads departures, arrivals, teleports and collisions after a step and tells the
** controller; the [faults] removal it asks for is made here. */
static int after_step(loop *s, double t_s, cp_diag *d) {
    size_t n = 0;
    int rc = sv_departed(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "departed list", d);
    }
    int routes = s->cfg->traffic.source == CP_TRAFFIC_ROUTES;
    for (size_t i = 0; i < n; i++) {
        const char *id = s->idbuf[i];
        char type[SV_ID_MAX] = "";
        double length_m = 0.0, tau_s = 0.0, min_gap_m = 0.0;
        if (routes && cp_idmap_get(&s->ids, id) < 0) {
            /* a vehicle of the route files enters: its type, and the measured length a
            ** route file may carry (the site's NGSIM vehicles) */
            char len[64];
            if ((rc = sv_vehicle_type(s->sumo, id, type, sizeof type)) != CP_OK) {
                return sumo_fail(s, rc, "vehicle type", d);
            }
            if ((rc = sv_get_param(s->sumo, id, "ngsim_length_m", len, sizeof len)) != CP_OK) {
                return sumo_fail(s, rc, "vehicle parameter", d);
            }
            char *end = NULL;
            double x = len[0] ? strtod(len, &end) : 0.0;
            if (len[0] && end != len && *end == '\0' && isfinite(x) && x > 0.0) {
                length_m = x;
            }
            /* its vType's spacing policy (used for the user's own vTypes' humans) */
            char tau[64], gap[64];
            if ((rc = sv_type_value(s->sumo, type, "tau", tau, sizeof tau)) != CP_OK ||
                (rc = sv_type_value(s->sumo, type, "minGap", gap, sizeof gap)) != CP_OK) {
                return cp_diag_set(d, rc, NULL, 0, "SUMO: vType %s: %s", type,
                                   sv_errmsg(s->sumo));
            }
            tau_s = strtod(tau, NULL);
            min_gap_m = strtod(gap, NULL);
        }
        cp_departure dep = {.id = id, .type = type, .length_m = length_m,
                            .role = CP_ROLE_DEFAULT, .type_tau_s = tau_s,
                            .type_min_gap_m = min_gap_m};
        size_t nc = 0;
        int h = -1;
        if ((rc = cp_controller_depart(s->ctl, t_s, &dep, s->cmds, s->cmds_cap, &nc, &h)) !=
            CP_OK) {
            return ctl_fail(s, rc, d);
        }
        int automated = 0;
        for (size_t k = 0; k < nc; k++) {
            if ((rc = apply(s, &s->cmds[k], -1)) != CP_OK) {
                return sumo_fail(s, rc, "cannot configure a departed vehicle", d);
            }
            /* an automated vehicle departs in ACC (sumo-cacc too), the others not */
            automated |= (s->cmds[k].flags & CP_CMD_MODE) && s->cmds[k].mode <= CP_MODE_CACCU;
        }
        if (nc > 0 && s->opts->gui &&
            (rc = cp_gui_departed(&s->gui, s->sumo, id, automated)) != CP_OK) {
            return sumo_fail(s, rc, "cannot configure a departed vehicle", d);
        }
        if (h >= 0 && h < s->hcap) {
            if (cp_idmap_get(&s->ids, id) < 0) {
                if (cp_idmap_put(&s->ids, id, h) != CP_OK) {
                    return cp_diag_set(d, CP_ENOMEM, NULL, 0, "id map full");
                }
                if ((rc = bind(s, id, h)) != CP_OK) {
                    return sumo_fail(s, rc, "bind", d);
                }
            }
            s->driving[h] = 1;
        }
    }
    rc = sv_arrived(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "arrived list", d);
    }
    for (size_t i = 0; i < n; i++) {
        int h = cp_idmap_get(&s->ids, s->idbuf[i]);
        if (h >= 0) {
            s->driving[h] = 0;
            cp_controller_arrive(s->ctl, s->idbuf[i]);
        }
    }
    rc = sv_teleported(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return sumo_fail(s, rc, "teleport list", d);
    }
    for (size_t i = 0; i < n && i < s->idbuf_cap; i++) {
        cp_controller_teleported(s->ctl, t_s, s->idbuf[i]);
    }
    int remove = 0;
    char rid[SV_ID_MAX];
    if ((rc = cp_controller_fault(s->ctl, t_s, &remove, rid, sizeof rid)) != CP_OK) {
        return ctl_fail(s, rc, d);
    }
    if (remove && (rc = sv_remove(s->sumo, rid)) != CP_OK) {
        return sumo_fail(s, rc, "remove", d);
    }
    rc = sv_collisions(s->sumo, s->coll, s->coll_cap, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return sumo_fail(s, rc, "collision list", d);
    }
    size_t m = n < s->coll_cap ? n : s->coll_cap;
    for (size_t i = 0; i < m; i++) {
        const sv_collision *c = &s->coll[i];
        cp_collision_info *o = &s->coll_info[i];
        memcpy(o->collider, c->collider, sizeof o->collider);
        memcpy(o->victim, c->victim, sizeof o->victim);
        memcpy(o->lane, c->lane, sizeof o->lane);
        o->pos_m = c->pos_m;
        o->collider_v_mps = c->collider_v_mps;
        o->victim_v_mps = c->victim_v_mps;
    }
    if ((rc = cp_controller_collisions(s->ctl, t_s, s->coll_info, m)) != CP_OK) {
        return ctl_fail(s, rc, d);
    }
    return CP_OK;
}

/* traffic.source = routes, before the first step: the controller checks [vtypes] against
** the vTypes SUMO has read. */
static int check_vtypes(loop *s, cp_diag *d) {
    size_t n = 0;
    int rc = sv_type_ids(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return cp_diag_set(d, rc, NULL, 0, "SUMO: vehicle types: %s", sv_errmsg(s->sumo));
    }
    n = n < s->idbuf_cap ? n : s->idbuf_cap;
    rc = cp_controller_check_vtypes(s->ctl, (const char (*)[CP_ID_MAX])s->idbuf, n);
    return rc == CP_OK ? CP_OK : ctl_fail(s, rc, d);
}

/* cp_nb_fill_fn: handle h's entry, when it drives and is in this tick's snapshot. */
static int table_entry(void *ctx, int h, cp_nb_entry *e) {
    const loop *s = ctx;
    if (!s->driving[h] || s->snap_of[h] < 0) {
        return 0;
    }
    const sv_vehicle *sn = &s->snap[s->snap_of[h]];
    memset(e, 0, sizeof *e);
    e->lane = sn->lane_index;
    e->pos_m = sn->lane_pos_m;
    e->length_m = sn->length_m;
    return 1;
}

/* This tick's declared vehicles present, sorted by (lane index, position), the handle as
** tie-break (the controller's own table has the same order). */
static void table(loop *s) {
    s->nnb = cp_nb_build(&s->nb_order, s->nb, s->hcap, table_entry, s);
}

/* Every vehicle's leader from this tick's neighbour table (sorted by lane index and
** position): the next vehicle of the same lane, when it is on the same lane id (on another
** edge with the same index it is not comparable). A lane's front vehicle, whose leader may
** be on the next edge, asks SUMO (sv_leader): a handful of calls per tick instead of one
** per vehicle. The gap is the same bumper-to-bumper gap getLeader gives. */
static int leaders_from_table(loop *s, cp_diag *d) {
    double range = s->cfg->sensors.radar_max_range_m;
    for (size_t k = 0; k < s->nnb; k++) {
        sv_vehicle *me = &s->snap[s->snap_of[s->nb[k].id]];
        const cp_nb_entry *next = k + 1 < s->nnb ? &s->nb[k + 1] : NULL;
        const sv_vehicle *ld = next != NULL ? &s->snap[s->snap_of[next->id]] : NULL;
        if (ld != NULL && next->lane == s->nb[k].lane && ld->lane_key == me->lane_key) {
            double gap = ld->lane_pos_m - ld->length_m - me->lane_pos_m;
            me->has_leader = gap <= range;
            me->gap_m = me->has_leader ? gap : INFINITY;
            me->leader_user = me->has_leader ? next->id : -1;
            continue;
        }
        int rc = sv_leader_k(s->sumo, s->snap, (size_t)s->snap_of[s->nb[k].id], range);
        if (rc != CP_OK) {
            return sumo_fail(s, rc, "leader", d);
        }
    }
    return CP_OK;
}

static int open_sumo(loop *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    char seed[32], step[32], fcd[CP_CFG_STR_MAX + 16], log[CP_CFG_STR_MAX + 16], period[32];
    unsigned long long sumo_seed = 0;
    cp_controller_sumo_seed(s->ctl, &sumo_seed); /* derived from traffic.seed */
    snprintf(seed, sizeof seed, "%llu", sumo_seed);
    snprintf(step, sizeof step, "%.17g", c->run.step_s);
    snprintf(fcd, sizeof fcd, "%s/%s", s->opts->out_dir, cp_config_fcd_name(c));
    snprintf(log, sizeof log, "%s/sumo.log", s->opts->out_dir);
    const char *argv[64];
    int argc = 0;
    argv[argc++] = s->opts->gui ? "sumo-gui" : "sumo";
    argv[argc++] = "-c";
    argv[argc++] = c->scenario.sumo_cfg;
    argv[argc++] = "--seed";
    argv[argc++] = seed;
    argv[argc++] = "--step-length";
    argv[argc++] = step;
    argv[argc++] = "--log";
    argv[argc++] = log;
    if (c->run.fcd) {
        argv[argc++] = "--fcd-output";
        argv[argc++] = fcd;
        argv[argc++] = "--fcd-output.acceleration";
        argv[argc++] = "true";
        argv[argc++] = "--fcd-output.params";
        argv[argc++] = "ctrl,ctrl_id,svis_front,svis_second,svis_left,svis_right";
        argv[argc++] = "--precision";
        argv[argc++] = "6";
        if (cp_config_fcd_every(c) > 1) {
            /* sampled FCD (docs/FCD.md): the exact multiple of the step SUMO counts in */
            snprintf(period, sizeof period, "%.17g",
                     (double)cp_config_fcd_every(c) * c->run.step_s);
            argv[argc++] = "--device.fcd.period";
            argv[argc++] = period;
        }
    }
    /* scenario.sumo_args: split on spaces into a copy the argv points into */
    char extra[CP_CFG_STR_MAX];
    snprintf(extra, sizeof extra, "%s", strcmp(c->scenario.sumo_args, "none") == 0
                                          ? "" : c->scenario.sumo_args);
    char *save = NULL;
    for (char *tok = strtok_r(extra, " ", &save); tok != NULL && argc < 56;
         tok = strtok_r(NULL, " ", &save)) {
        argv[argc++] = tok;
    }
    char lcdur[32];
    if (c->lc.duration_s > 0.0) {
        /* lane changes become manoeuvres of this length (default: instant, spec 5.2) */
        snprintf(lcdur, sizeof lcdur, "%.17g", c->lc.duration_s);
        argv[argc++] = "--lanechange.duration";
        argv[argc++] = lcdur;
    }
    if (s->opts->gui) {
        argv[argc++] = "--start";
        argv[argc++] = "true";
        argv[argc++] = "--quit-on-end";
        argv[argc++] = "true";
        /* a view on the vehicles with a legend (sim_gui.h), in a window large enough */
        int grc = cp_gui_write_settings(&s->gui, s->opts->out_dir, d);
        if (grc != CP_OK) {
            return grc;
        }
        argv[argc++] = "--gui-settings-file";
        argv[argc++] = s->gui.path;
        argv[argc++] = "--window-size";
        argv[argc++] = "1240,760";
        argv[argc++] = "--window-pos";
        argv[argc++] = "10,10";
    }
    int rc = sv_open(&s->sumo, argc, argv, d);
    if (rc != CP_OK) {
        return rc;
    }
    char version[64];
    rc = sv_version(s->sumo, version, sizeof version);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "version", d);
    }
    return cp_controller_set_simulator(s->ctl, version);
}

/* One controller tick. t_s is Simulation.getTime() after the last step: the time of the
** step about to be computed. SUMO's outputs label the state we snapshot now t_s - dt, and the
** state our commands produce t_s, which is the time our trace uses. */
static int tick(loop *s, double t_s, cp_diag *d) {
    const cp_config *c = s->cfg;
    size_t n = 0;
    double t0 = c->run.profile ? now_s() : 0.0;
    /* Leaders from the sorted snapshot (leaders_from_table) unless lane changes are
    ** manoeuvres: then a vehicle may sit on two lanes, which only getLeader knows. */
    int sumo_leaders = c->lc.duration_s > 0.0;
    int rc = sv_snapshot(s->sumo, s->snap, s->snap_cap, &n, c->sensors.radar_max_range_m,
                         (sumo_leaders ? SV_SNAP_LEADERS : 0) | SV_SNAP_NO_STRINGS |
                             SV_SNAP_BOUND_POSITIONS);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "snapshot", d);
    }
    s->nsnap = n;
    for (int h = 0; h < s->hcap; h++) {
        s->snap_of[h] = -1;
    }
    for (size_t i = 0; i < n; i++) {
        int h = s->snap[i].user; /* sv_bind: the controller's handle */
        if (h >= 0 && h < s->hcap) {
            s->snap_of[h] = (int)i;
        }
    }
    if (!sumo_leaders) {
        table(s);
        if ((rc = leaders_from_table(s, d)) != CP_OK) {
            return rc;
        }
    }
    /* the declared vehicles present, in the controller's terms */
    size_t nw = 0;
    for (int h = 0; h < s->hcap; h++) {
        if (s->snap_of[h] < 0) {
            continue;
        }
        const sv_vehicle *sn = &s->snap[s->snap_of[h]];
        cp_vehicle_state_h *w = &s->world[nw++];
        w->handle = h;
        w->edge_key = sn->edge_key;
        w->lane_index = sn->lane_index;
        w->lane_pos_m = sn->lane_pos_m;
        w->has_pos = sn->has_pos;
        w->x_m = sn->x_m;
        w->y_m = sn->y_m;
        w->v_mps = sn->v_mps;
        w->a_mps2 = sn->a_mps2;
        w->length_m = sn->length_m;
        w->has_leader = sn->has_leader;
        w->leader_handle = sn->leader_user;
        w->gap_m = sn->gap_m;
    }
    double t1 = c->run.profile ? now_s() : 0.0;
    size_t nc = 0;
    rc = cp_controller_step_h(s->ctl, t_s, s->world, nw, s->cmds, s->cmds_cap, &nc);
    if (rc != CP_OK) {
        return ctl_fail(s, rc, d);
    }
    double t2 = c->run.profile ? now_s() : 0.0;
    for (size_t k = 0; k < nc; k++) {
        int h = s->cmds[k].handle;
        long at = h >= 0 && h < s->hcap ? s->snap_of[h] : -1;
        if ((rc = apply(s, &s->cmds[k], at)) != CP_OK) {
            return sumo_fail(s, rc, "command", d);
        }
    }
    if (c->run.profile) {
        cp_ctl_add_time(s->ctl, 1, t1 - t0);
        cp_ctl_add_time(s->ctl, 2, t2 - t1);
        cp_ctl_add_time(s->ctl, 3, now_s() - t2);
    }
    return CP_OK;
}

static int loop_setup(loop *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    s->hcap = c->traffic.source == CP_TRAFFIC_ROUTES ? c->traffic.max_vehicles
                                                      : c->traffic.vehicles + c->scenario.lanes;
    s->snap_cap = (size_t)s->hcap + 1024;
    s->idbuf_cap = s->snap_cap;
    s->coll_cap = 1024;
    s->cmds_cap = (size_t)s->hcap + 2;
    s->snap = calloc(s->snap_cap, sizeof *s->snap);
    s->world = calloc((size_t)s->hcap + 1, sizeof *s->world);
    s->cmds = calloc(s->cmds_cap, sizeof *s->cmds);
    s->idbuf = calloc(s->idbuf_cap, sizeof *s->idbuf);
    s->coll = calloc(s->coll_cap, sizeof *s->coll);
    s->coll_info = calloc(s->coll_cap, sizeof *s->coll_info);
    s->driving = calloc((size_t)s->hcap + 1, 1);
    s->snap_of = calloc((size_t)s->hcap + 1, sizeof *s->snap_of);
    s->nb = calloc((size_t)s->hcap + 1, sizeof *s->nb);
    if (s->snap == NULL || s->world == NULL || s->cmds == NULL || s->idbuf == NULL ||
        s->coll == NULL || s->coll_info == NULL || s->driving == NULL || s->snap_of == NULL ||
        s->nb == NULL || cp_nb_order_init(&s->nb_order, s->hcap) != CP_OK ||
        cp_idmap_init(&s->ids, (size_t)s->hcap + 4096) != CP_OK) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    return CP_OK;
}

static void loop_free(loop *s) {
    sv_close(s->sumo);
    cp_gui_done(&s->gui);
    cp_controller_destroy(s->ctl);
    free(s->snap);
    free(s->world);
    free(s->cmds);
    free(s->idbuf);
    free(s->coll);
    free(s->coll_info);
    free(s->driving);
    free(s->snap_of);
    free(s->nb);
    cp_nb_order_free(&s->nb_order);
    cp_idmap_free(&s->ids);
}

int cp_sim_run(const cp_config *cfg, const cp_sim_opts *o, cp_run_result *r, cp_diag *d) {
    double wall0 = now_s();
    memset(r, 0, sizeof *r);
    loop s = {.cfg = cfg, .opts = o, .res = r};
    int rc = cp_ctl_create_cfg(&s.ctl, cfg, o->out_dir, o->trace, d);
    if (rc == CP_OK) {
        rc = loop_setup(&s, d);
    }
    if (rc == CP_OK) {
        cp_controller_set_position_fn(s.ctl, position, &s);
    }
    if (rc != CP_OK) {
        goto done;
    }
    if ((rc = open_sumo(&s, d)) != CP_OK || (rc = insert_fleet(&s, d)) != CP_OK ||
        (cfg->traffic.source == CP_TRAFFIC_ROUTES && (rc = check_vtypes(&s, d)) != CP_OK)) {
        goto done;
    }
    if (o->trace != NULL) {
        fprintf(o->trace, "t_s,id,ctrl,u_mps2,a_mps2,v_mps\n");
    }
    double dt = cfg->run.step_s, t = 0.0;
    long steps = lround(cfg->run.duration_s / dt);
    /* the first step inserts the fleet; the controller acts from the second on */
    for (long k = 0; k < steps; k++) {
        if (cp_sim_stop_requested) {
            /* what happened so far, for the summary */
            int frc = cp_controller_finish(s.ctl, t, r->steps, 0, 1);
            if (frc != CP_OK) {
                rc = ctl_fail(&s, frc, d);
            } else {
                rc = cp_diag_set(d, CP_EINTR, NULL, 0, "interrupted at t = %.1f s", t);
            }
            cp_ctl_take_result(s.ctl, r);
            goto done;
        }
        if (k > 0 && (rc = tick(&s, t, d)) != CP_OK) {
            goto done;
        }
        double ts = cfg->run.profile ? now_s() : 0.0;
        rc = sv_step(s.sumo);
        if (cfg->run.profile) {
            cp_ctl_add_time(s.ctl, 0, now_s() - ts);
        }
        if (rc != CP_OK) {
            rc = sumo_fail(&s, rc, "step", d);
            goto done;
        }
        if ((rc = sv_time(s.sumo, &t)) != CP_OK || (rc = after_step(&s, t, d)) != CP_OK) {
            goto done;
        }
        if (o->gui && (rc = cp_gui_step(&s.gui, s.sumo)) != CP_OK) {
            rc = sumo_fail(&s, rc, "gui legend", d);
            goto done;
        }
        r->steps = k + 1;
        cp_progress_update(o->progress, t); /* a terminal's progress line; NULL: quiet */
    }
    /* vehicles SUMO still holds back: refused insertions (ours or from route files) */
    size_t pending = 0;
    if ((rc = sv_pending(s.sumo, s.idbuf, s.idbuf_cap, &pending)) != CP_OK && rc != CP_ERANGE) {
        rc = sumo_fail(&s, rc, "pending vehicles", d);
        goto done;
    }
    if ((rc = cp_controller_finish(s.ctl, t, r->steps, (int)pending, 0)) != CP_OK) {
        rc = ctl_fail(&s, rc, d);
    }
    cp_ctl_take_result(s.ctl, r);
done:
    loop_free(&s);
    r->wall_time_s = now_s() - wall0;
    return rc;
}
