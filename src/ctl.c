/*
** ctl.c: the controller of the public API (cavplatoon.h): its lifecycle, the fleet the
** configuration asks for, one tick (spec 10: broadcasts, every vehicle's model, metrics),
** departures, arrivals, collisions, the end of the run. Everything SUMO is to do goes into
** the vehicles' pending commands (veh.cmd), handed out at the end of each call; no call
** here talks to SUMO. cavplatoon's own loop (sim.c) is a client like any other.
*/
#include "ctl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mode_colours.h"
#include "rundir.h"
#include "sim_int.h"
#include "stitch.h"

struct cp_controller {
    sim s;
    cp_config cfg;
    cp_sim_opts opts;
    cp_run_result res;
    char out_dir[CP_CFG_STR_MAX + 64];
    cp_diag diag;     /* the last failure */
    char errline[sizeof(cp_diag) + 16];
    int finished;     /* cp_controller_finish was called */
    int interrupted;
};

static const char *kind_type(const veh *v) {
    switch (v->kind) {
    case CP_KIND_THV:
        return "THV";
    case CP_KIND_CHV:
        return "CHV";
    case CP_KIND_LEAD:
        return "LEAD";
    case CP_KIND_AUTO:
    case CP_KIND_NONE:
        break;
    }
    return cp_functionality_names[v->func];
}

/* Equilibrium bumper gap of a follower's own law at speed v. */
static double law_gap(const sim *s, const veh *f, double v_mps) {
    if (f->kind == CP_KIND_NONE) {
        /* an empty slot keeps the room of a human of mean headway */
        const cp_human_cfg *h = &s->cfg->human;
        return h->s0_m + 0.5 * (h->t_min_s + h->t_max_s) * v_mps;
    }
    if (f->kind == CP_KIND_AUTO) {
        return s->cfg->acc.r_m + s->cfg->acc.th_s * v_mps;
    }
    return s->cfg->human.s0_m + f->tau_s * v_mps;
}

/* Set-up bumper gap of a follower: its own law's equilibrium gap at speed v (spec 9,
** "Open"), times traffic.spacing_factor (1 = the equilibrium, our reading; issue 16). */
static double equilibrium_gap(const sim *s, const veh *f, double v_mps) {
    return s->cfg->traffic.spacing_factor * law_gap(s, f, v_mps);
}

static int load_profiles(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    const cp_scenario_cfg *sc = &c->scenario;
    s->profiles = calloc((size_t)sc->lanes, sizeof *s->profiles);
    s->nprofiles = sc->lanes;
    if (s->profiles == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    if (c->traffic.source == CP_TRAFFIC_ROUTES) {
        return CP_OK; /* no lane leaders */
    }
    if (sc->leader_source == CP_LEADER_NGSIM) {
        /* one step beyond the run, so the last command has a sample */
        cp_stitch_params sp = cp_stitch_params_from_cfg(&c->ngsim,
                                                        c->run.duration_s + c->run.step_s);
        return cp_ngsim_lane_profiles_p(c->ngsim.vehicles_csv, sc->lanes, c->traffic.seed,
                                        &sp, c->run.step_s, s->profiles, s->res->ngsim_share,
                                        d);
    }
    if (sc->leader_source == CP_LEADER_FIELD) {
        /* one step beyond the run, like the stitching (field.h) */
        return cp_field_lane_profiles(c->field.speed_file, &c->field.p, sc->lanes,
                                      c->traffic.seed, c->run.duration_s, c->run.step_s,
                                      s->profiles, s->res->field, d);
    }
    for (int l = 0; l < sc->lanes; l++) {
        char path[CP_CFG_STR_MAX + 32];
        snprintf(path, sizeof path, "%s/lane%d.csv", sc->leader_profile_dir, l);
        int rc = cp_profile_load(&s->profiles[l], path, d);
        if (rc != CP_OK) {
            return rc;
        }
        if (cp_profile_duration(&s->profiles[l]) + 1e-9 < c->run.duration_s) {
            return cp_diag_set(d, CP_EINVAL, path, 0,
                               "profile covers %g s, less than run.duration_s = %g s",
                               cp_profile_duration(&s->profiles[l]), c->run.duration_s);
        }
    }
    return CP_OK;
}

/* Fills the per-vehicle state of s->v[i], whose id, kind, lane and tau_s are set. */
static int init_vehicle(sim *s, int i, cp_diag *d) {
    const cp_config *c = s->cfg;
    veh *v = &s->v[i];
    v->length_m = 5.0; /* every vType of the corridor is 5 m long (vtypes.add.xml) */
    v->snap = -1;
    v->svis = &s->svis_pool[(size_t)i * SIM_ROLES];
    v->ctrl = v->kind == CP_KIND_LEAD   ? CP_CTRL_LEAD
              : v->kind == CP_KIND_AUTO ? CP_CTRL_ACC
                                        : CP_CTRL_HUMAN;
    cp_rng_seed(&v->radar, c->traffic.seed, cp_rng_stream(CP_RNG_RADAR, (uint64_t)i));
    v->connected = v->kind == CP_KIND_CHV ||
                   (v->kind == CP_KIND_LEAD && c->scenario.leader_connected) ||
                   (v->kind == CP_KIND_AUTO && v->func != CP_FUNC_AV);
    if (v->connected) {
        cp_v2v_channel_init(&v->v2v, &c->v2v, i, c->traffic.seed, c->run.step_s);
    }
    if (v->kind == CP_KIND_AUTO) {
        cp_metrics_vehicle_init(&v->metrics, v->kind, c->acc.th_s, c->acc.r_m);
    } else {
        /* humans: their own spacing policy, s0 (paper Table III) and own T */
        cp_metrics_vehicle_init(&v->metrics, v->kind, v->tau_s, c->human.s0_m);
    }
    if (cp_idmap_put(&s->ids, v->id, i) != CP_OK) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "id map full");
    }
    return CP_OK;
}

/* traffic.source = routes: the table starts empty and grows as vehicles enter. */
static int build_empty(sim *s, cp_diag *d) {
    s->cap = s->cfg->traffic.max_vehicles;
    s->nv = 0;
    s->v = calloc((size_t)s->cap, sizeof *s->v);
    s->svis_pool = calloc((size_t)s->cap * SIM_ROLES, sizeof *s->svis_pool);
    if (s->v == NULL || s->svis_pool == NULL ||
        cp_idmap_init(&s->ids, (size_t)s->cap) != CP_OK) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    cp_rng_seed(&s->entry_rng, s->cfg->traffic.seed, cp_rng_stream(CP_RNG_COMPOSITION, 1));
    cp_rng_seed(&s->tau_rng, s->cfg->traffic.seed, cp_rng_stream(CP_RNG_DRIVER_PARAMS, 1));
    return CP_OK;
}

/* The public role of vehicle v (a lane leader's included). */
static int role_of(const veh *v) {
    return v->kind == CP_KIND_LEAD ? CP_ROLE_LEAD : cp_role_of(v->kind, v->func);
}

/* A vehicle of the client's route files enters: it gets a slot, and its role from its vType
** (sim_vtypes_entry: [vtypes], our own types' rules, or drawn with the shares; one uniform
** draw per entering vehicle, in entry order, whatever its role), or the role the client
** declares (the same rules, as if [vtypes] mapped its vType to it). A vehicle of our types
** gets the type of its role (CHV, CHV_RAMP, the functionality's) in its command, and the
** measured length the client read; a user's vType is kept. Its index goes to *idx; returns
** CP_OK or the failure with d set. */
static int register_entry(sim *s, const cp_departure *dep, double t_s, int *idx, cp_diag *d) {
    const cp_config *c = s->cfg;
    if (s->nv == s->cap) {
        return cp_diag_set(d, CP_ERANGE, NULL, 0, "more than traffic.max_vehicles = %d "
                           "vehicles", s->cap);
    }
    const char *type = dep->type != NULL ? dep->type : "";
    if (dep->role != CP_ROLE_DEFAULT && (dep->role < CP_ROLE_THV || dep->role > CP_ROLE_DRAW)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "vehicle '%s': role %d cannot enter from "
                           "a route (THV .. CAVu-LC, draw or CP_ROLE_DEFAULT)", dep->id,
                           dep->role);
    }
    if (strlen(type) >= CP_VTYPE_ID_MAX) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "vehicle '%s': vType id longer than 63 "
                           "bytes", dep->id);
    }
    double u = cp_rng_u01(&s->entry_rng);
    double tau = cp_rng_uniform(&s->tau_rng, c->human.t_min_s, c->human.t_max_s);
    int i = s->nv;
    veh *v = &s->v[i];
    snprintf(v->id, sizeof v->id, "%s", dep->id);
    int rc;
    if (dep->role == CP_ROLE_DEFAULT) {
        rc = sim_vtypes_entry(s, v, type, u, t_s, d);
    } else {
        /* the declared role, by the rules of a [vtypes] line "type = role" */
        cp_vtypes one;
        memset(&one, 0, sizeof one);
        one.n = 1;
        snprintf(one.e[0].id, sizeof one.e[0].id, "%s", type);
        one.e[0].role = dep->role;
        cp_entry e;
        rc = cp_fleet_entry(&one, type, u, c->traffic.cav_share, c->traffic.chv_share,
                            c->cav.functionality, &e);
        v->kind = e.kind;
        v->func = e.func;
        v->own_type = e.own_type;
        v->ramp = e.ramp;
    }
    if (rc != CP_OK) {
        memset(v, 0, sizeof *v);
        return rc;
    }
    s->nv++;
    v->tau_s = v->kind == CP_KIND_AUTO ? c->acc.th_s : tau;
    v->lane = -1;
    if ((rc = init_vehicle(s, i, d)) != CP_OK ||
        (rc = sim_vtypes_policy(s, v, dep->type_tau_s, dep->type_min_gap_m, d)) != CP_OK) {
        return rc;
    }
    const char *new_type = v->own_type                ? NULL
                           : v->kind == CP_KIND_AUTO ? kind_type(v)
                           : v->kind == CP_KIND_CHV  ? (v->ramp ? "CHV_RAMP" : "CHV")
                                                     : NULL;
    if (new_type != NULL) {
        v->cmd.flags |= CP_CMD_TYPE;
        snprintf(v->cmd.type, sizeof v->cmd.type, "%s", new_type);
    }
    /* a route file may carry the measured length (the site's NGSIM vehicles) */
    if (dep->length_m > 0.0 && dep->length_m < 30.0) {
        v->length_m = dep->length_m;
        v->cmd.flags |= CP_CMD_LENGTH;
        v->cmd.length_m = dep->length_m;
    }
    *idx = i;
    return CP_OK;
}

/* Draws the fleet and places it: per lane a leader in front, followers behind it at their
** equilibrium gaps, the rearmost vehicle of each lane at scenario.start_pos_m. */
static int build_fleet(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    int lanes = c->scenario.lanes, n = c->traffic.vehicles;
    if (c->traffic.source == CP_TRAFFIC_ROUTES) {
        return build_empty(s, d);
    }
    s->nv = n + lanes;
    s->cap = s->nv;
    s->v = calloc((size_t)s->nv, sizeof *s->v);
    s->svis_pool = calloc((size_t)s->nv * SIM_ROLES, sizeof *s->svis_pool);
    cp_kind *kinds = malloc((size_t)(n > 0 ? n : 1) * sizeof *kinds);
    if (s->v == NULL || s->svis_pool == NULL || kinds == NULL ||
        cp_idmap_init(&s->ids, (size_t)s->nv + 4096) != CP_OK) {
        free(kinds);
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    int frc = strcmp(c->traffic.pattern, "random") == 0
                  ? cp_fleet_draw(kinds, n, c->traffic.cav_share, c->traffic.chv_share,
                                  c->traffic.seed)
                  : cp_fleet_from_pattern(kinds, n, c->traffic.pattern);
    if (frc != CP_OK) {
        free(kinds);
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "traffic shares do not fit");
    }
    cp_rng tau_rng;
    cp_rng_seed(&tau_rng, c->traffic.seed, cp_rng_stream(CP_RNG_DRIVER_PARAMS, 0));
    for (int l = 0; l < lanes; l++) {
        veh *v = &s->v[l];
        snprintf(v->id, sizeof v->id, "lead%d", l);
        v->kind = CP_KIND_LEAD;
        v->lane = l;
    }
    for (int i = 0; i < n; i++) {
        veh *v = &s->v[lanes + i];
        snprintf(v->id, sizeof v->id, "v%03d", i);
        v->kind = kinds[i];
        v->func = c->cav.functionality;
        v->lane = i % lanes;
        /* every driver draws, humans or not, so the composition does not shift the draws */
        double tau = cp_rng_uniform(&tau_rng, c->human.t_min_s, c->human.t_max_s);
        v->tau_s = v->kind == CP_KIND_AUTO ? c->acc.th_s : tau;
    }
    free(kinds);
    for (int i = 0; i < s->nv; i++) {
        int rc = init_vehicle(s, i, d);
        if (rc != CP_OK) {
            return rc;
        }
    }
    return CP_OK;
}

/* The lane's column, front to back: its leader, then slots l, l + L, l + 2L, ...; returns
** how many, and the column's length at speed v0 (bumper of the leader to the rearmost's
** front) in *column. */
static int lane_column(const sim *s, int l, int *order, double v0, double *column) {
    int lanes = s->cfg->scenario.lanes, m = 0;
    order[m++] = l;
    for (int i = lanes + l; i < s->nv; i += lanes) {
        order[m++] = i;
    }
    *column = 0.0;
    for (int j = 1; j < m; j++) {
        *column += s->v[order[j - 1]].length_m + equilibrium_gap(s, &s->v[order[j]], v0);
    }
    return m;
}

static int bad(cp_controller *c, int rc, const char *fmt, const char *arg) {
    cp_diag_set(&c->diag, rc, NULL, 0, fmt, arg);
    return rc;
}

int cp_controller_fleet(cp_controller *c, cp_vehicle_init *buf, size_t cap, size_t *n) {
    if (c == NULL || n == NULL || (buf == NULL && cap > 0)) {
        return c == NULL ? CP_EINVAL : bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    cp_diag_clear(&c->diag);
    sim *s = &c->s;
    const cp_config *cf = s->cfg;
    *n = 0;
    if (cf->traffic.source == CP_TRAFFIC_ROUTES) {
        return CP_OK; /* the client's route files insert them */
    }
    int lanes = cf->scenario.lanes;
    int *order = malloc((size_t)s->nv * sizeof *order);
    if (order == NULL) {
        return bad(c, CP_ENOMEM, "%s", "out of memory");
    }
    size_t k = 0;
    for (int l = 0; l < lanes; l++) {
        double v0 = cp_profile_speed(&s->profiles[l], 0.0), column;
        int m = lane_column(s, l, order, v0, &column);
        double pos = cf->scenario.start_pos_m + column;
        for (int j = 0; j < m; j++) {
            const veh *v = &s->v[order[j]];
            if (j > 0) {
                pos -= s->v[order[j - 1]].length_m + equilibrium_gap(s, v, v0);
            }
            if (v->kind == CP_KIND_NONE) {
                continue;
            }
            if (k < cap) {
                cp_vehicle_init *e = &buf[k];
                memset(e, 0, sizeof *e);
                e->handle = order[j];
                snprintf(e->id, sizeof e->id, "%s", v->id);
                snprintf(e->type, sizeof e->type, "%s", kind_type(v));
                if (snprintf(e->route, sizeof e->route, "%s", cf->scenario.route) >=
                    (int)sizeof e->route) {
                    free(order);
                    return bad(c, CP_EINVAL, "scenario.route = '%s' is longer than 63 bytes",
                               cf->scenario.route);
                }
                e->role = role_of(v);
                e->lane_index = l;
                e->pos_m = pos;
                e->v_mps = v0;
            }
            k++;
        }
    }
    free(order);
    *n = k;
    if (k > cap) {
        cp_diag_set(&c->diag, CP_ERANGE, NULL, 0, "%zu vehicles, room for %zu", k, cap);
        return CP_ERANGE;
    }
    return CP_OK;
}

int cp_controller_check_vtypes(cp_controller *c, const char (*types)[CP_ID_MAX], size_t n) {
    if (c == NULL) {
        return CP_EINVAL;
    }
    cp_diag_clear(&c->diag);
    if (types == NULL && n > 0) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    if (c->cfg.traffic.source != CP_TRAFFIC_ROUTES) {
        return CP_OK;
    }
    return sim_vtypes_check(&c->s, types, n, &c->diag);
}

int cp_controller_check_network(cp_controller *c, const char *edge, int n_lanes,
                                const double *lane_length_m) {
    if (c == NULL || edge == NULL || (lane_length_m == NULL && n_lanes > 0)) {
        return c == NULL ? CP_EINVAL : bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    cp_diag_clear(&c->diag);
    sim *s = &c->s;
    const cp_config *cf = s->cfg;
    if (cf->traffic.source == CP_TRAFFIC_ROUTES) {
        return CP_OK;
    }
    if (cf->scenario.lanes > n_lanes) {
        cp_diag_set(&c->diag, CP_EINVAL, NULL, 0, "scenario.lanes = %d, but route '%s' "
                    "starts on edge '%s' with %d lanes", cf->scenario.lanes,
                    cf->scenario.route, edge, n_lanes);
        return CP_EINVAL;
    }
    int *order = malloc((size_t)s->nv * sizeof *order);
    if (order == NULL) {
        return bad(c, CP_ENOMEM, "%s", "out of memory");
    }
    /* every lane's column must fit on its lane of that edge: SUMO would put a vehicle
    ** beyond the lane's end at the end (a run of stacked vehicles that "completes") */
    int rc = CP_OK;
    for (int l = 0; l < cf->scenario.lanes && rc == CP_OK; l++) {
        double v0 = cp_profile_speed(&s->profiles[l], 0.0), column;
        int m = lane_column(s, l, order, v0, &column);
        if (cf->scenario.start_pos_m + column > lane_length_m[l]) {
            rc = cp_diag_set(&c->diag, CP_EINVAL, NULL, 0, "traffic.vehicles = %d and "
                             "scenario.start_pos_m = %g do not fit: lane %d's column of "
                             "%d vehicles is %.1f m long at its equilibrium spacing "
                             "(%.1f m/s), so its leader would start at %.1f m, beyond the "
                             "%.1f m of lane %s_%d", cf->traffic.vehicles,
                             cf->scenario.start_pos_m, l, m, column, v0,
                             cf->scenario.start_pos_m + column, lane_length_m[l], edge, l);
        }
    }
    free(order);
    return rc;
}

int sim_set_ctrl(sim *s, veh *v, cp_ctrl ctrl) {
    /* the colours of sumo-gui, plot-fcd and replay (mode_colours.h) */
    const int *rgb = cp_mode_rgb[ctrl == CP_CTRL_HUMAN && v->kind == CP_KIND_CHV
                                     ? CP_COLOUR_CHV : (int)ctrl];
    cp_command *cmd = &v->cmd;
    cmd->flags |= CP_CMD_MODE;
    cmd->mode = (int)ctrl;
    snprintf(cmd->mode_name, sizeof cmd->mode_name, "%s", cp_ctrl_names[ctrl]);
    for (int k = 0; k < 3; k++) {
        cmd->rgba[k] = rgb[k];
    }
    cmd->rgba[3] = 255;
    v->ctrl = ctrl;
    (void)s;
    return CP_OK;
}

static void on_departed(sim *s, veh *v, double t_s) {
    v->state = VEH_DRIVING;
    v->depart_s = t_s;
    if (v->kind == CP_KIND_AUTO && s->cfg->cav.controller == CP_CONTROLLER_SUMO_CACC) {
        /* inserted as the functionality's type (insertion checks of CACC refuse exact
        ** placements), then handed to SUMO's CACC model */
        v->cmd.flags |= CP_CMD_TYPE | CP_CMD_FREEZE_LANES;
        snprintf(v->cmd.type, sizeof v->cmd.type, "SUMO_CACC");
    } else if (v->kind == CP_KIND_LEAD || v->kind == CP_KIND_AUTO) {
        v->cmd.flags |= CP_CMD_TAKE_CONTROL;
        /* an automated vehicle's models start at its first tick, from its speed then */
    } else {
        sim_human_depart(s, v);
    }
    sim_set_ctrl(s, v, v->ctrl);
}

/* Moves v's pending command into *out (when it has one) and clears it; returns 1 when it
** had one. */
static int take_command(const sim *s, veh *v, cp_command *out) {
    if (v->cmd.flags == 0) {
        return 0;
    }
    *out = v->cmd;
    snprintf(out->id, sizeof out->id, "%s", v->id);
    out->handle = (int)(v - s->v);
    memset(&v->cmd, 0, sizeof v->cmd);
    return 1;
}

/* Remembers each colliding pair once (SUMO reports an overlap on every step it lasts, with
** collision.action warn): the first time, lane, position and speeds. At most 1000 pairs. */
static void record_collision(sim *s, const cp_collision_info *c, double t_s) {
    size_t n = json_array_size(s->collisions);
    for (size_t i = 0; i < n; i++) {
        json_t *e = json_array_get(s->collisions, i);
        if (strcmp(json_string_value(json_object_get(e, "collider")), c->collider) == 0 &&
            strcmp(json_string_value(json_object_get(e, "victim")), c->victim) == 0) {
            return;
        }
    }
    if (n >= 1000) {
        return;
    }
    json_t *e = json_object();
    json_object_set_new(e, "t_s", json_real(t_s - s->cfg->run.step_s));
    json_object_set_new(e, "collider", json_string(c->collider));
    json_object_set_new(e, "victim", json_string(c->victim));
    json_object_set_new(e, "lane", json_string(c->lane));
    json_object_set_new(e, "pos_m", json_real(c->pos_m));
    json_object_set_new(e, "collider_speed_mps", json_real(c->collider_v_mps));
    json_object_set_new(e, "victim_speed_mps", json_real(c->victim_v_mps));
    json_array_append_new(s->collisions, e);
}

/* Appends {"t_s", "id"} to a JSON event list (teleports, removals), at most 1000. */
static void record_event(json_t *list, const char *id, double t_s) {
    if (json_array_size(list) >= 1000) {
        return;
    }
    json_t *e = json_object();
    json_object_set_new(e, "t_s", json_real(t_s));
    json_object_set_new(e, "id", json_string(id));
    json_array_append_new(list, e);
}

/* x of vehicle i in this tick's snapshot, with the index as tie-break (a total order, so
** the sorted list is deterministic). */
static int x_before(const sim *s, int i, int j) {
    double xi = s->snap[s->v[i].snap].x_m, xj = s->snap[s->v[j].snap].x_m;
    return xi < xj || (xi == xj && i < j);
}

/* Spec 10 step 1: every connected vehicle present broadcasts its state (GPS noise drawn
** from its own stream); the list of connected vehicles sorted by x serves the range
** queries of SVIS. t_state_s is the time of the snapshot. */
static void broadcast(sim *s, double t_state_s) {
    /* Keep last tick's order (still present vehicles first, then newcomers) and repair it
    ** with an insertion sort: vehicles rarely overtake within 0.1 s, so this is linear in
    ** practice, and it allocates nothing (glibc's qsort mallocs above 1 KiB). */
    int n = 0;
    for (int k = 0; k < s->nconn; k++) {
        veh *v = &s->v[s->conn[k]];
        v->in_conn = 0;
        if (v->state == VEH_DRIVING && v->snap >= 0) {
            s->conn[n++] = s->conn[k];
            v->in_conn = 1;
        }
    }
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        v->sent_now = 0;
        if (!v->connected || v->state != VEH_DRIVING || v->snap < 0) {
            continue;
        }
        const cp_vehicle_state_h *sn = &s->snap[v->snap];
        v->sent_now = cp_v2v_send(&v->v2v, &s->cfg->v2v, t_state_s, sn->x_m, sn->y_m,
                                  sn->v_mps, sn->a_mps2, &v->msg_now);
        if (!v->in_conn) {
            s->conn[n++] = i;
            v->in_conn = 1;
        }
    }
    for (int k = 1; k < n; k++) {
        int x = s->conn[k], j = k;
        for (; j > 0 && x_before(s, x, s->conn[j - 1]); j--) {
            s->conn[j] = s->conn[j - 1];
        }
        s->conn[j] = x;
    }
    s->nconn = n;
}

/* Spec 10 step 6: the metrics of every vehicle present, from the
** snapshot's true states. The acceleration is SUMO's over the step that led to this state. */
static void record_metrics(sim *s, double t_state_s) {
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        if (v->state != VEH_DRIVING || v->snap < 0) {
            continue; /* lane leaders are recorded too; the aggregates leave them out */
        }
        const cp_vehicle_state_h *sn = &s->snap[v->snap];
        cp_metrics_sample m = {.t_s = t_state_s, .v_mps = sn->v_mps, .a_mps2 = sn->a_mps2,
                               .ctrl = (int)v->ctrl, .has_leader = sn->has_leader,
                               .gap_m = sn->has_leader ? sn->gap_m : 0.0};
        cp_metrics_vehicle_update(&v->metrics, &s->metrics, &s->fuel, &m,
                                  s->cfg->run.step_s);
    }
}

static void sim_free(sim *s) {
    if (s->profiles != NULL) {
        for (int l = 0; l < s->nprofiles; l++) {
            cp_profile_free(&s->profiles[l]);
        }
    }
    if (s->svis_events != NULL) {
        fclose(s->svis_events);
    }
    for (int r = 0; r < SIM_ROLES; r++) {
        free(s->svis_samples[r]);
    }
    free(s->profiles);
    free(s->v);
    free(s->svis_pool);
    free(s->conn);
    free(s->cands);
    free(s->nb);
    free(s->nb_of);
    cp_nb_order_free(&s->nb_order);
    json_decref(s->collisions);
    json_decref(s->teleports);
    json_decref(s->removals);
    cp_idmap_free(&s->ids);
    cp_idmap_free(&s->edges);
    free(s->hbuf);
    free(s->vtype_ids);
}

/* Identification-time samples kept per role for the median and 90th percentile. */
#define SIM_SVIS_SAMPLES 200000

static int setup(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    s->cands_cap = CP_SVIS_MAX_CANDS;
    s->conn = calloc((size_t)s->cap, sizeof *s->conn);
    s->cands = calloc((size_t)s->cands_cap, sizeof *s->cands);
    s->nb = calloc((size_t)s->cap, sizeof *s->nb);
    s->nb_of = calloc((size_t)s->cap, sizeof *s->nb_of);
    s->hbuf_cap = (size_t)s->cap + 1;
    s->hbuf = calloc(s->hbuf_cap, sizeof *s->hbuf);
    if (s->conn == NULL || s->cands == NULL || s->nb == NULL || s->nb_of == NULL ||
        s->hbuf == NULL || cp_nb_order_init(&s->nb_order, s->cap) != CP_OK ||
        cp_idmap_init(&s->edges, 64) != CP_OK) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    int rc = cp_svis_params_derive(&s->svis, &c->svis, c->v2v.gps_sd_m,
                                   c->sensors.radar_range_sd_m, c->sensors.radar_rate_sd_mps, d);
    if (rc != CP_OK) {
        return rc;
    }
    cp_svis_stats_init(&s->svis_stats);
    for (int r = 0; r < SIM_ROLES; r++) {
        s->svis_samples[r] = malloc(SIM_SVIS_SAMPLES * sizeof(double));
        if (s->svis_samples[r] == NULL) {
            return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
        }
        cp_svis_stats_set_buffer(&s->svis_stats, r, s->svis_samples[r], SIM_SVIS_SAMPLES);
    }
    if (s->opts->out_dir != NULL) {
        char path[CP_CFG_STR_MAX + 64];
        snprintf(path, sizeof path, "%s/svis_events.csv", s->opts->out_dir);
        s->svis_events = fopen(path, "w");
        if (s->svis_events == NULL || cp_svis_event_csv_header(s->svis_events) != CP_OK) {
            /* an output that cannot be written is a runtime failure (exit 1), not bad input */
            return cp_diag_set(d, CP_ERR, path, 0, "cannot write");
        }
    }
    if ((rc = sim_lc_open(s, d)) != CP_OK) {
        return rc;
    }
    s->collisions = json_array();
    s->teleports = json_array();
    s->removals = json_array();
    if (s->collisions == NULL || s->teleports == NULL || s->removals == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    s->human = cp_human_params_from_cfg(&c->human);
    s->mobil_idm = cp_mobil_idm_make(&s->human.idm, 0.5 * (c->human.t_min_s + c->human.t_max_s),
                                     c->acc.th_s);
    /* issue 16 readings: what MOBIL assumes for humans; 0 keeps the spec 5.1 values */
    if (c->lc.human_t_s > 0) {
        s->mobil_idm.human.t_s = c->lc.human_t_s;
    }
    if (c->lc.human_a_mps2 > 0) {
        s->mobil_idm.human.a_mps2 = c->lc.human_a_mps2;
    }
    s->metrics = c->metrics;
    s->fuel = cp_fuel_defaults();
    return CP_OK;
}


/* ---- the public API ---- */

static int null_handle(void) {
    return CP_EINVAL;
}

/* Finite and not NaN: every number of a vehicle's state (the position when given). */
static int state_ok(const cp_vehicle_state_h *w) {
    return isfinite(w->lane_pos_m) &&
           (!w->has_pos || (isfinite(w->x_m) && isfinite(w->y_m))) &&
           isfinite(w->v_mps) && isfinite(w->a_mps2) && isfinite(w->length_m) &&
           (!w->has_leader || isfinite(w->gap_m));
}

/* Room for n entries in s->hbuf. */
static int hbuf_reserve(sim *s, size_t n) {
    if (n <= s->hbuf_cap) {
        return CP_OK;
    }
    cp_vehicle_state_h *b = realloc(s->hbuf, n * sizeof *b);
    if (b == NULL) {
        return CP_ENOMEM;
    }
    s->hbuf = b;
    s->hbuf_cap = n;
    return CP_OK;
}

/* The edge key of a lane id (the id without its "_<index>", as the shim makes it): the
** order of first sight; -1 for "" (not on a lane). */
static int edge_key(sim *s, const char *lane, int *key) {
    if (lane[0] == '\0') {
        *key = -1;
        return CP_OK;
    }
    char edge[CP_ID_MAX];
    const char *u = strrchr(lane, '_');
    size_t len = u != NULL ? (size_t)(u - lane) : strlen(lane);
    if (len == 0) {
        len = strlen(lane); /* "_0": no edge part, the whole id stands for itself */
    }
    len = len < sizeof edge - 1 ? len : sizeof edge - 1;
    memcpy(edge, lane, len);
    edge[len] = '\0';
    int k = cp_idmap_get(&s->edges, edge);
    if (k < 0) {
        k = (int)s->edges.count;
        int rc = cp_idmap_put(&s->edges, edge, k);
        if (rc == CP_ERANGE && (rc = cp_idmap_grow(&s->edges)) == CP_OK) {
            rc = cp_idmap_put(&s->edges, edge, k);
        }
        if (rc != CP_OK) {
            return rc;
        }
    }
    *key = k;
    return CP_OK;
}

/* The checks every step makes before its world state is read (c NULL included). */
static int step_begin(cp_controller *c, double t_s, const void *world, size_t n,
                      const cp_command *cmds, size_t cap, size_t *n_cmds) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if ((world == NULL && n > 0) || (cmds == NULL && cap > 0) || n_cmds == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    *n_cmds = 0;
    if (c->finished) {
        return bad(c, CP_ESTATE, "%s", "step after cp_controller_finish");
    }
    if (!isfinite(t_s)) {
        return bad(c, CP_EINVAL, "%s", "t_s is not a finite number");
    }
    return hbuf_reserve(&c->s, n) == CP_OK ? CP_OK : bad(c, CP_ENOMEM, "%s", "out of memory");
}

int sim_need_pos(sim *s, int i) {
    cp_vehicle_state_h *w = &s->hbuf[s->v[i].snap];
    if (w->has_pos) {
        return CP_OK;
    }
    double x = NAN, y = NAN;
    int rc = s->pos_fn != NULL ? s->pos_fn(s->pos_ctx, i, &x, &y) : CP_EINVAL;
    if (rc == CP_OK && (!isfinite(x) || !isfinite(y))) {
        rc = CP_EINVAL;
    }
    if (rc != CP_OK) {
        if (s->pos_rc == CP_OK) {
            s->pos_rc = rc;
            s->pos_failed = i;
        }
        return rc;
    }
    w->x_m = x;
    w->y_m = y;
    w->has_pos = 1;
    return CP_OK;
}

/* The position failure of this tick as the step's error. */
static int pos_fail(cp_controller *c) {
    sim *s = &c->s;
    cp_diag_set(&c->diag, s->pos_rc, NULL, 0, "vehicle '%s': %s", s->v[s->pos_failed].id,
                s->pos_fn == NULL ? "has_pos = 0 and no position function was set"
                                  : "the position function failed (or gave NaN)");
    s->snap = NULL;
    return s->pos_rc;
}

/* One tick on the m known vehicles of s->hbuf (both step functions end here): each
** vehicle's index in it, then the models and the commands. */
static int step_world(cp_controller *c, double t_s, size_t m, cp_command *cmds, size_t cap,
                      size_t *n_cmds) {
    sim *s = &c->s;
    const cp_config *cf = s->cfg;
    for (int i = 0; i < s->nv; i++) {
        s->v[i].snap = -1;
    }
    for (size_t i = 0; i < m; i++) {
        s->v[s->hbuf[i].handle].snap = (int)i; /* a handle given twice: the last counts */
    }
    if (cap < m) {
        *n_cmds = m;
        cp_diag_set(&c->diag, CP_ERANGE, NULL, 0, "room for %zu commands, %zu needed", cap, m);
        return CP_ERANGE;
    }
    s->snap = s->hbuf;
    s->nsnap = m;
    s->pos_rc = CP_OK;
    /* the positions every tick reads: of the vehicles that broadcast or are automated */
    for (size_t i = 0; i < m; i++) {
        const veh *v = &s->v[s->hbuf[i].handle];
        if (!s->hbuf[i].has_pos && (v->connected || v->kind == CP_KIND_AUTO) &&
            v->snap == (int)i && sim_need_pos(s, s->hbuf[i].handle) != CP_OK) {
            return pos_fail(c);
        }
    }
    sim_lc_table(s);
    broadcast(s, t_s - cf->run.step_s);
    int rc = CP_OK;
    for (int i = 0; i < s->nv && rc == CP_OK; i++) {
        veh *v = &s->v[i];
        v->send = 0;
        if (v->state != VEH_DRIVING || v->snap < 0) {
            continue;
        }
        if (v->kind == CP_KIND_LEAD) {
            double tau = t_s - v->depart_s + cf->run.step_s;
            v->v_cmd_mps = cp_profile_speed(&s->profiles[v->lane], tau);
            v->send = 1;
        } else if (v->kind == CP_KIND_AUTO) {
            if (cf->cav.controller == CP_CONTROLLER_CAVPLATOON) {
                rc = sim_cav_tick(s, v, t_s);
            }
        } else {
            rc = sim_human_tick(s, v);
        }
    }
    if (rc == CP_OK && s->pos_rc != CP_OK) {
        return pos_fail(c);
    }
    if (rc != CP_OK) {
        s->snap = NULL;
        cp_diag_set(&c->diag, rc, NULL, 0, "controller: %s", cp_strerror(rc));
        return rc;
    }
    record_metrics(s, t_s - cf->run.step_s);
    size_t k = 0;
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        if (v->send) {
            v->cmd.flags |= CP_CMD_SPEED;
            v->cmd.v_mps = v->v_cmd_mps;
        }
        if (v->snap >= 0 && k < cap && take_command(s, v, &cmds[k])) {
            k++;
        }
    }
    s->snap = NULL;
    *n_cmds = k;
    return CP_OK;
}

int cp_controller_step(cp_controller *c, double t_s, const cp_vehicle_state *world, size_t n,
                       cp_command *cmds, size_t cap, size_t *n_cmds) {
    int rc = step_begin(c, t_s, world, n, cmds, cap, n_cmds);
    if (rc != CP_OK) {
        return rc;
    }
    /* the known vehicles by handle; nothing changes before it is all checked */
    sim *s = &c->s;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const cp_vehicle_state *w = &world[i];
        int idx = cp_idmap_get(&s->ids, w->id);
        if (idx < 0) {
            continue;
        }
        cp_vehicle_state_h *h = &s->hbuf[m];
        *h = (cp_vehicle_state_h){.handle = idx, .lane_index = w->lane_index,
                                  .lane_pos_m = w->lane_pos_m, .has_pos = 1,
                                  .x_m = w->x_m, .y_m = w->y_m,
                                  .v_mps = w->v_mps, .a_mps2 = w->a_mps2,
                                  .length_m = w->length_m, .has_leader = w->has_leader,
                                  .leader_handle = w->has_leader
                                                       ? cp_idmap_get(&s->ids, w->leader)
                                                       : -1,
                                  .gap_m = w->gap_m};
        if (!state_ok(h)) {
            return bad(c, CP_EINVAL, "vehicle '%s': a number of its state is NaN or infinite",
                       w->id);
        }
        if (edge_key(s, w->lane, &h->edge_key) != CP_OK) {
            return bad(c, CP_ENOMEM, "%s", "out of memory");
        }
        m++;
    }
    return step_world(c, t_s, m, cmds, cap, n_cmds);
}

int cp_controller_step_h(cp_controller *c, double t_s, const cp_vehicle_state_h *world,
                         size_t n, cp_command *cmds, size_t cap, size_t *n_cmds) {
    int rc = step_begin(c, t_s, world, n, cmds, cap, n_cmds);
    if (rc != CP_OK) {
        return rc;
    }
    sim *s = &c->s;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const cp_vehicle_state_h *w = &world[i];
        if (w->handle < 0 || w->handle >= s->nv) {
            continue;
        }
        if (!state_ok(w)) {
            return bad(c, CP_EINVAL, "vehicle '%s': a number of its state is NaN or infinite",
                       s->v[w->handle].id);
        }
        cp_vehicle_state_h *h = &s->hbuf[m++];
        *h = *w;
        if (!h->has_leader || h->leader_handle < 0 || h->leader_handle >= s->nv) {
            h->leader_handle = -1;
        }
    }
    return step_world(c, t_s, m, cmds, cap, n_cmds);
}

int cp_controller_set_position_fn(cp_controller *c, cp_position_fn fn, void *ctx) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    c->s.pos_fn = fn;
    c->s.pos_ctx = ctx;
    return CP_OK;
}

int cp_controller_needs_position(cp_controller *c, int handle, int *needs) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (needs == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    *needs = 0;
    if (handle < 0 || handle >= c->s.nv) {
        return bad(c, CP_ENOTFOUND, "%s", "no vehicle with this handle");
    }
    const veh *v = &c->s.v[handle];
    *needs = v->connected || v->kind == CP_KIND_AUTO;
    return CP_OK;
}

int cp_controller_depart(cp_controller *c, double t_s, const cp_departure *dep,
                         cp_command *cmds, size_t cap, size_t *n_cmds, int *handle) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (dep == NULL || dep->id == NULL || cmds == NULL || n_cmds == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    *n_cmds = 0;
    if (handle != NULL) {
        *handle = -1;
    }
    if (c->finished) {
        return bad(c, CP_ESTATE, "%s", "departure after cp_controller_finish");
    }
    if (cap < 2) {
        *n_cmds = 2;
        return bad(c, CP_ERANGE, "%s", "room for fewer than 2 commands");
    }
    if (strlen(dep->id) >= CP_ID_MAX) {
        return bad(c, CP_EINVAL, "vehicle id '%s' longer than 63 bytes", dep->id);
    }
    if (!isfinite(t_s) || !(dep->length_m >= 0.0) || !isfinite(dep->length_m)) {
        return bad(c, CP_EINVAL, "vehicle '%s': t_s or length_m is not a valid number",
                   dep->id);
    }
    sim *s = &c->s;
    int idx = cp_idmap_get(&s->ids, dep->id);
    size_t k = 0;
    if (idx < 0) {
        if (s->cfg->traffic.source != CP_TRAFFIC_ROUTES) {
            return CP_OK; /* not ours: SUMO drives it */
        }
        int rrc = register_entry(s, dep, t_s, &idx, &c->diag);
        if (rrc != CP_OK) {
            return rrc;
        }
        k += (size_t)take_command(s, &s->v[idx], &cmds[k]);
    } else if (dep->role != CP_ROLE_DEFAULT && dep->role != role_of(&s->v[idx])) {
        return bad(c, CP_EINVAL, "vehicle '%s': its role is the configuration's fleet's",
                   dep->id);
    }
    veh *v = &s->v[idx];
    if (v->state != VEH_PENDING) {
        return CP_OK; /* departs once */
    }
    on_departed(s, v, t_s);
    k += (size_t)take_command(s, v, &cmds[k]);
    *n_cmds = k;
    if (handle != NULL) {
        *handle = idx;
    }
    return CP_OK;
}

int cp_controller_arrive(cp_controller *c, const char *id) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (id == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    int idx = cp_idmap_get(&c->s.ids, id);
    if (idx >= 0) {
        c->s.v[idx].state = VEH_GONE;
    }
    return CP_OK;
}

int cp_controller_collisions(cp_controller *c, double t_s, const cp_collision_info *col,
                             size_t n) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (col == NULL && n > 0) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    c->res.collisions += (int)n;
    for (size_t i = 0; i < n; i++) {
        record_collision(&c->s, &col[i], t_s);
    }
    return CP_OK;
}

int cp_controller_teleported(cp_controller *c, double t_s, const char *id) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (id == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    record_event(c->s.teleports, id, t_s - c->cfg.run.step_s);
    return CP_OK;
}

int cp_controller_fault(cp_controller *c, double t_s, int *remove, char *id, size_t cap) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (remove == NULL || id == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    *remove = 0;
    sim *s = &c->s;
    const cp_faults_cfg *fc = &s->cfg->faults;
    if (strcmp(fc->remove_id, "none") != 0 && !s->removed && t_s >= fc->remove_at_s) {
        if (cap <= strlen(fc->remove_id)) {
            return bad(c, CP_ERANGE, "%s", "id buffer too small");
        }
        int idx = cp_idmap_get(&s->ids, fc->remove_id);
        s->removed = 1;
        if (idx >= 0 && s->v[idx].state == VEH_DRIVING) {
            snprintf(id, cap, "%s", fc->remove_id);
            *remove = 1;
            record_event(s->removals, fc->remove_id, t_s);
        }
    }
    return CP_OK;
}

/* Closes svis_events.csv and lc_blocked.csv (the events still open end with the run),
** checked: every row must be there (a write that failed for a moment leaves rows missing,
** which only the stream's error flag tells). Returns the first failure. */
static int close_files(cp_controller *c, cp_diag *d) {
    sim *s = &c->s;
    int rc = CP_OK;
    if (s->svis_events != NULL) {
        char path[sizeof c->out_dir + 32];
        snprintf(path, sizeof path, "%s/svis_events.csv", c->out_dir);
        rc = cp_rundir_close(s->svis_events, path, d);
        s->svis_events = NULL;
    }
    if (s->lc_events != NULL) {
        cp_diag cd;
        sim_lc_flush(s);
        int crc = sim_lc_close(s, &cd);
        if (crc != CP_OK && rc == CP_OK) {
            rc = crc;
            *d = cd;
        }
    }
    return rc;
}

int cp_controller_finish(cp_controller *c, double sim_time_s, long steps,
                         int insertion_refused, int interrupted) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (c->finished) {
        return bad(c, CP_ESTATE, "%s", "finished already");
    }
    c->finished = 1;
    c->interrupted = interrupted != 0;
    cp_run_result *r = &c->res;
    sim *s = &c->s;
    r->sim_time_s = sim_time_s;
    r->steps = steps;
    r->insertion_refused = insertion_refused;
    int rc = sim_report(s, &c->diag);
    cp_diag cd;
    int crc = close_files(c, &cd);
    if (crc != CP_OK && rc == CP_OK) {
        rc = crc;
        c->diag = cd;
    }
    for (int i = 0; i < s->nv; i++) {
        r->vehicles += s->v[i].kind != CP_KIND_NONE;
        r->n_leaders += s->v[i].kind == CP_KIND_LEAD;
        r->n_auto += s->v[i].kind == CP_KIND_AUTO;
        r->n_chv += s->v[i].kind == CP_KIND_CHV;
        r->n_thv += s->v[i].kind == CP_KIND_THV;
        int role = cp_role_of(s->v[i].kind, s->v[i].func);
        if (role >= 0) {
            r->n_role[role]++;
        }
    }
    for (int m = 0; m < 3; m++) {
        r->mode_share[m] = s->auto_time > 0 ? s->mode_time[m] / s->auto_time : 0.0;
    }
    return rc;
}

int cp_controller_set_simulator(cp_controller *c, const char *version) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (version == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    snprintf(c->res.sumo_version, sizeof c->res.sumo_version, "%s", version);
    return CP_OK;
}

int cp_controller_summary_json(cp_controller *c, char *buf, size_t cap, size_t *len) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (len == NULL || (buf == NULL && cap > 0)) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    if (!c->finished) {
        return bad(c, CP_ESTATE, "%s", "summary before cp_controller_finish");
    }
    json_t *j = cp_summary_json(&c->cfg, &c->res, c->interrupted);
    if (j == NULL) {
        return bad(c, CP_ENOMEM, "%s", "out of memory");
    }
    json_object_del(j, "wall_time_s"); /* timing: differs between runs */
    json_object_del(j, "profile");
    char *text = json_dumps(j, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12));
    json_decref(j);
    if (text == NULL) {
        return bad(c, CP_ENOMEM, "%s", "out of memory");
    }
    size_t need = strlen(text) + 1;
    *len = need;
    if (cap < need) {
        free(text);
        cp_diag_set(&c->diag, CP_ERANGE, NULL, 0, "the summary needs %zu bytes", need);
        return CP_ERANGE;
    }
    memcpy(buf, text, need);
    free(text);
    return CP_OK;
}

int cp_controller_sumo_seed(cp_controller *c, unsigned long long *seed) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (seed == NULL) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    *seed = c->res.sumo_seed;
    return CP_OK;
}

int cp_controller_config_get(cp_controller *c, const char *key, char *buf, size_t cap,
                             size_t *len) {
    if (c == NULL) {
        return null_handle();
    }
    cp_diag_clear(&c->diag);
    if (key == NULL || (buf == NULL && cap > 0)) {
        return bad(c, CP_EINVAL, "%s", "NULL argument");
    }
    /* the value as the resolved configuration writes it: "name = value  ; doc" */
    const char *dot = strchr(key, '.');
    char *text = NULL;
    size_t tlen = 0;
    FILE *f = dot != NULL ? open_memstream(&text, &tlen) : NULL;
    if (f != NULL) {
        cp_config_write(&c->cfg, f);
        fclose(f);
    }
    int rc = CP_ENOTFOUND;
    char section[128] = "";
    for (char *line = text, *next; line != NULL && *line != '\0' && rc == CP_ENOTFOUND;
         line = next) {
        next = strchr(line, '\n');
        if (next != NULL) {
            *next++ = '\0';
        }
        size_t ll = strlen(line);
        if (line[0] == '[' && ll > 2 && line[ll - 1] == ']') {
            snprintf(section, sizeof section, "%.*s", (int)(ll - 2), line + 1);
            continue;
        }
        char *eq = strstr(line, " = ");
        size_t sl = strlen(section);
        if (eq == NULL || (size_t)(dot - key) != sl || strncmp(key, section, sl) != 0 ||
            strlen(dot + 1) != (size_t)(eq - line) ||
            strncmp(dot + 1, line, (size_t)(eq - line)) != 0) {
            continue;
        }
        char *val = eq + 3, *doc = strstr(val, "  ; ");
        size_t vl = doc != NULL ? (size_t)(doc - val) : strlen(val);
        if (len != NULL) {
            *len = vl + 1;
        }
        if (cap < vl + 1) {
            rc = CP_ERANGE;
        } else {
            memcpy(buf, val, vl);
            buf[vl] = '\0';
            rc = CP_OK;
        }
    }
    free(text);
    if (rc == CP_ENOTFOUND) {
        return bad(c, rc, "unknown key '%s'", key);
    }
    if (rc == CP_ERANGE) {
        return bad(c, rc, "the value of '%s' does not fit", key);
    }
    return CP_OK;
}

const char *cp_controller_errmsg(const cp_controller *c) {
    if (c == NULL) {
        return "invalid handle";
    }
    cp_diag_format(&c->diag, ((cp_controller *)c)->errline, sizeof c->errline);
    return c->errline;
}

const cp_diag *cp_ctl_diag(const cp_controller *c) {
    return &c->diag;
}

void cp_ctl_add_time(cp_controller *c, int k, double s) {
    c->s.timing_s[k] += s;
}

void cp_ctl_take_result(cp_controller *c, cp_run_result *r) {
    *r = c->res;
    c->res.details = NULL;
}

const char *cp_status_name(int status) {
    return cp_strerror(status);
}

int cp_api_version(void) {
    return CAVPLATOON_API_VERSION;
}

const char *cp_mode_name(int mode) {
    return mode >= 0 && mode < CP_CTRL_COUNT ? cp_ctrl_names[mode] : NULL;
}

const char *cp_svis_param_name(int t) {
    static const char *const keys[CP_SVIS_TARGETS] = {"svis_front", "svis_second",
                                                      "svis_left", "svis_right"};
    return t >= 0 && t < CP_SVIS_TARGETS ? keys[t] : NULL;
}

/* Frees everything of c but c itself. */
static void ctl_free(cp_controller *c) {
    sim_free(&c->s);
    json_decref(c->res.details);
    c->res.details = NULL;
}

int cp_ctl_create_cfg(cp_controller **out, const cp_config *cfg, const char *out_dir,
                             FILE *trace, cp_diag *d) {
    *out = NULL;
    cp_controller *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    c->cfg = *cfg;
    if (out_dir != NULL) {
        if (strlen(out_dir) >= sizeof c->out_dir) {
            free(c);
            return cp_diag_set(d, CP_EINVAL, NULL, 0, "out_dir is too long");
        }
        snprintf(c->out_dir, sizeof c->out_dir, "%s", out_dir);
        c->opts.out_dir = c->out_dir;
    }
    c->opts.trace = trace;
    sim *s = &c->s;
    s->cfg = &c->cfg;
    s->opts = &c->opts;
    s->res = &c->res;
    c->res.sumo_seed = cp_rng_mix64(cfg->traffic.seed ^ cp_rng_stream(CP_RNG_SUMO_SEED, 0)) %
                       2147483647ULL;
    int rc = load_profiles(s, d);
    if (rc == CP_OK) {
        rc = build_fleet(s, d);
    }
    if (rc == CP_OK) {
        rc = setup(s, d);
    }
    if (rc != CP_OK) {
        ctl_free(c);
        free(c);
        return rc;
    }
    *out = c;
    return CP_OK;
}

int cp_controller_create(cp_controller **out, const char *config_path,
                         const char *const *set, size_t n_set, const char *out_dir,
                         char *msg, size_t msg_cap) {
    cp_diag d;
    cp_diag_clear(&d);
    if (msg != NULL && msg_cap > 0) {
        msg[0] = '\0';
    }
    if (out == NULL || (set == NULL && n_set > 0)) {
        if (msg != NULL && msg_cap > 0) {
            snprintf(msg, msg_cap, "NULL argument");
        }
        if (out != NULL) {
            *out = NULL;
        }
        return CP_EINVAL;
    }
    *out = NULL;
    cp_config *cfg = malloc(sizeof *cfg);
    if (cfg == NULL) {
        return CP_ENOMEM;
    }
    cp_config_defaults(cfg);
    int rc = config_path != NULL ? cp_config_load(cfg, config_path, &d) : CP_OK;
    for (size_t i = 0; rc == CP_OK && i < n_set; i++) {
        rc = set[i] != NULL ? cp_config_set(cfg, set[i], &d)
                            : cp_diag_set(&d, CP_EINVAL, NULL, 0, "NULL override");
    }
    if (rc == CP_OK) {
        rc = cp_config_validate(cfg, &d);
        if (rc != CP_OK && d.file[0] == '\0' && config_path != NULL) {
            snprintf(d.file, sizeof d.file, "%s", config_path);
        }
    }
    if (rc == CP_OK) {
        rc = cp_ctl_create_cfg(out, cfg, out_dir, NULL, &d);
    }
    free(cfg);
    if (rc != CP_OK && msg != NULL && msg_cap > 0) {
        cp_diag_format(&d, msg, msg_cap);
    }
    return rc;
}

void cp_controller_destroy(cp_controller *c) {
    if (c == NULL) {
        return;
    }
    cp_diag d;
    close_files(c, &d); /* unchecked: whoever wants the check calls cp_controller_finish */
    ctl_free(c);
    free(c);
}
