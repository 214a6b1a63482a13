/* sim.c: the corridor step loop (see sim.h). */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mode_colours.h"
#include "rundir.h"
#include "sim_gui.h"
#include "sim_int.h"
#include "stitch.h"

volatile sig_atomic_t cp_sim_stop_requested = 0;

int sim_index(const sim *s, const char *id) {
    return cp_idmap_get(&s->ids, id);
}

static int sumo_fail(sim *s, int rc, const char *what, cp_diag *d) {
    return cp_diag_set(d, rc, NULL, 0, "SUMO: %s: %s", what, sv_errmsg(s->sumo));
}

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
    if (s->v == NULL || cp_idmap_init(&s->ids, (size_t)s->cap) != CP_OK) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    cp_rng_seed(&s->entry_rng, s->cfg->traffic.seed, cp_rng_stream(CP_RNG_COMPOSITION, 1));
    cp_rng_seed(&s->tau_rng, s->cfg->traffic.seed, cp_rng_stream(CP_RNG_DRIVER_PARAMS, 1));
    return CP_OK;
}

/* A vehicle of SUMO's route files enters: it gets a slot, and its role from its vType
** (sim_vtypes_entry: [vtypes], our own types' rules, or drawn with the shares; one uniform
** draw per entering vehicle, in entry order, whatever its role). A vehicle of our types
** gets the type of its role (CHV, CHV_RAMP, the functionality's); a user's vType is kept.
** Its index goes to *idx; returns CP_OK or the failure with d set. */
static int register_entry(sim *s, const char *id, double t_s, int *idx, cp_diag *d) {
    const cp_config *c = s->cfg;
    if (s->nv == s->cap) {
        return cp_diag_set(d, CP_ERANGE, NULL, 0, "more than traffic.max_vehicles = %d "
                           "vehicles", s->cap);
    }
    char type[SV_ID_MAX];
    int rc = sv_vehicle_type(s->sumo, id, type, sizeof type);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "vehicle type", d);
    }
    double u = cp_rng_u01(&s->entry_rng);
    double tau = cp_rng_uniform(&s->tau_rng, c->human.t_min_s, c->human.t_max_s);
    int i = s->nv;
    veh *v = &s->v[i];
    snprintf(v->id, sizeof v->id, "%s", id);
    if ((rc = sim_vtypes_entry(s, v, type, u, t_s, d)) != CP_OK) {
        return rc;
    }
    s->nv++;
    v->tau_s = v->kind == CP_KIND_AUTO ? c->acc.th_s : tau;
    v->lane = -1;
    if ((rc = init_vehicle(s, i, d)) != CP_OK || (rc = sim_vtypes_policy(s, v, type, d)) != CP_OK) {
        return rc;
    }
    const char *new_type = v->own_type                ? NULL
                           : v->kind == CP_KIND_AUTO ? kind_type(v)
                           : v->kind == CP_KIND_CHV  ? (v->ramp ? "CHV_RAMP" : "CHV")
                                                     : NULL;
    if (new_type != NULL && (rc = sv_set_type(s->sumo, id, new_type)) != CP_OK) {
        return sumo_fail(s, rc, "set type", d);
    }
    /* a route file may carry the measured length (the site's NGSIM vehicles) */
    char len[64];
    if ((rc = sv_get_param(s->sumo, id, "ngsim_length_m", len, sizeof len)) != CP_OK) {
        return sumo_fail(s, rc, "vehicle parameter", d);
    }
    char *end = NULL;
    double length_m = len[0] ? strtod(len, &end) : 0.0;
    if (len[0] && end != len && *end == '\0' && length_m > 0.0 && length_m < 30.0) {
        v->length_m = length_m;
        if ((rc = sv_set_length(s->sumo, id, length_m)) != CP_OK) {
            return sumo_fail(s, rc, "vehicle length", d);
        }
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
    cp_kind *kinds = malloc((size_t)(n > 0 ? n : 1) * sizeof *kinds);
    if (s->v == NULL || kinds == NULL || cp_idmap_init(&s->ids, (size_t)s->nv + 4096) != CP_OK) {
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

static int insert_fleet(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    if (c->traffic.source == CP_TRAFFIC_ROUTES) {
        return CP_OK; /* SUMO inserts them from its route files */
    }
    /* the network must have the lanes the configuration names */
    char edge[SV_ID_MAX];
    int n_lanes = 0;
    int rc0 = sv_route_lanes(s->sumo, c->scenario.route, edge, sizeof edge, &n_lanes);
    if (rc0 != CP_OK) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "scenario.route = '%s': %s",
                           c->scenario.route, sv_errmsg(s->sumo));
    }
    if (c->scenario.lanes > n_lanes) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "scenario.lanes = %d, but route '%s' starts "
                           "on edge '%s' with %d lanes", c->scenario.lanes, c->scenario.route,
                           edge, n_lanes);
    }
    int lanes = c->scenario.lanes;
    int *order = malloc((size_t)s->nv * sizeof *order);
    if (order == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    /* every lane's column must fit on its lane of that edge: SUMO would put a vehicle
    ** beyond the lane's end at the end (a run of stacked vehicles that "completes") */
    for (int l = 0; l < lanes; l++) {
        double lane_len = 0.0;
        int lrc = sv_lane_length(s->sumo, edge, l, &lane_len);
        if (lrc != CP_OK) {
            free(order);
            return sumo_fail(s, lrc, "lane length", d);
        }
        double v0 = cp_profile_speed(&s->profiles[l], 0.0), column = 0.0;
        int prev = l, m = 1;
        for (int i = lanes + l; i < s->nv; i += lanes, m++) {
            column += s->v[prev].length_m + equilibrium_gap(s, &s->v[i], v0);
            prev = i;
        }
        if (c->scenario.start_pos_m + column > lane_len) {
            free(order);
            return cp_diag_set(d, CP_EINVAL, NULL, 0, "traffic.vehicles = %d and "
                               "scenario.start_pos_m = %g do not fit: lane %d's column of "
                               "%d vehicles is %.1f m long at its equilibrium spacing "
                               "(%.1f m/s), so its leader would start at %.1f m, beyond the "
                               "%.1f m of lane %s_%d", c->traffic.vehicles,
                               c->scenario.start_pos_m, l, m, column, v0,
                               c->scenario.start_pos_m + column, lane_len, edge, l);
        }
    }
    int rc = CP_OK;
    for (int l = 0; l < lanes && rc == CP_OK; l++) {
        /* the lane's column, front to back: its leader, then slots l, l + L, l + 2L, ... */
        int m = 0;
        order[m++] = l;
        for (int i = lanes + l; i < s->nv; i += lanes) {
            order[m++] = i;
        }
        double v0 = cp_profile_speed(&s->profiles[l], 0.0);
        double column = 0.0;
        for (int j = 1; j < m; j++) {
            column += s->v[order[j - 1]].length_m + equilibrium_gap(s, &s->v[order[j]], v0);
        }
        double pos = c->scenario.start_pos_m + column;
        for (int j = 0; j < m && rc == CP_OK; j++) {
            veh *v = &s->v[order[j]];
            if (j > 0) {
                pos -= s->v[order[j - 1]].length_m + equilibrium_gap(s, v, v0);
            }
            if (v->kind == CP_KIND_NONE) {
                continue;
            }
            sv_vehicle_spec spec = {.id = v->id, .route = c->scenario.route,
                                    .type = kind_type(v), .lane_index = l,
                                    .pos_m = pos, .v_mps = v0};
            rc = sv_add_vehicle(s->sumo, &spec);
            if (rc != CP_OK) {
                rc = sumo_fail(s, rc, "cannot add vehicle", d);
            }
        }
    }
    free(order);
    return rc;
}

int sim_set_ctrl(sim *s, veh *v, cp_ctrl ctrl) {
    char num[8];
    snprintf(num, sizeof num, "%d", (int)ctrl);
    int rc = sv_set_param(s->sumo, v->id, "ctrl", cp_ctrl_names[ctrl]);
    if (rc == CP_OK) {
        rc = sv_set_param(s->sumo, v->id, "ctrl_id", num);
    }
    if (rc == CP_OK) {
        /* the colours of sumo-gui, plot-fcd and replay (mode_colours.h) */
        const int *rgb = cp_mode_rgb[ctrl == CP_CTRL_HUMAN && v->kind == CP_KIND_CHV
                                         ? CP_COLOUR_CHV : (int)ctrl];
        rc = sv_set_color(s->sumo, v->id, rgb[0], rgb[1], rgb[2], 255);
    }
    v->ctrl = ctrl;
    return rc;
}

static int on_departed(sim *s, veh *v, double t_s, cp_diag *d) {
    int rc = CP_OK;
    v->state = VEH_DRIVING;
    v->depart_s = t_s;
    if (v->kind == CP_KIND_AUTO && s->cfg->cav.controller == CP_CONTROLLER_SUMO_CACC) {
        /* inserted as the functionality's type (insertion checks of CACC refuse exact
        ** placements), then handed to SUMO's CACC model */
        rc = sv_set_type(s->sumo, v->id, "SUMO_CACC");
        if (rc == CP_OK) {
            rc = sv_freeze_lanes(s->sumo, v->id);
        }
    } else if (v->kind == CP_KIND_LEAD || v->kind == CP_KIND_AUTO) {
        rc = sv_take_control(s->sumo, v->id);
        /* an automated vehicle's models start at its first tick, from its speed then */
    } else {
        rc = sim_human_depart(s, v);
    }
    if (rc == CP_OK) {
        rc = sim_set_ctrl(s, v, v->ctrl);
    }
    if (rc == CP_OK && s->opts->gui) {
        rc = cp_gui_departed(&s->gui, s->sumo, v->id, v->kind == CP_KIND_AUTO);
    }
    return rc == CP_OK ? CP_OK : sumo_fail(s, rc, "cannot configure a departed vehicle", d);
}

/* Remembers each colliding pair once (SUMO reports an overlap on every step it lasts, with
** collision.action warn): the first time, lane, position and speeds. At most 1000 pairs. */
static void record_collision(sim *s, const sv_collision *c, double t_s) {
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

/* Reads departures, arrivals and collisions after a step. */
static int after_step(sim *s, double t_s, cp_diag *d) {
    size_t n = 0;
    int rc = sv_departed(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "departed list", d);
    }
    for (size_t i = 0; i < n; i++) {
        int idx = cp_idmap_get(&s->ids, s->idbuf[i]);
        if (idx < 0 && s->cfg->traffic.source == CP_TRAFFIC_ROUTES &&
            (rc = register_entry(s, s->idbuf[i], t_s, &idx, d)) != CP_OK) {
            return rc;
        }
        if (idx >= 0 && (rc = on_departed(s, &s->v[idx], t_s, d)) != CP_OK) {
            return rc;
        }
    }
    rc = sv_arrived(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "arrived list", d);
    }
    for (size_t i = 0; i < n; i++) {
        int idx = cp_idmap_get(&s->ids, s->idbuf[i]);
        if (idx >= 0) {
            s->v[idx].state = VEH_GONE;
        }
    }
    rc = sv_teleported(s->sumo, s->idbuf, s->idbuf_cap, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return sumo_fail(s, rc, "teleport list", d);
    }
    for (size_t i = 0; i < n && i < s->idbuf_cap; i++) {
        record_event(s->teleports, s->idbuf[i], t_s - s->cfg->run.step_s);
    }
    const cp_faults_cfg *fc = &s->cfg->faults;
    if (strcmp(fc->remove_id, "none") != 0 && !s->removed && t_s >= fc->remove_at_s) {
        int idx = cp_idmap_get(&s->ids, fc->remove_id);
        s->removed = 1;
        if (idx >= 0 && s->v[idx].state == VEH_DRIVING) {
            if ((rc = sv_remove(s->sumo, fc->remove_id)) != CP_OK) {
                return sumo_fail(s, rc, "remove", d);
            }
            record_event(s->removals, fc->remove_id, t_s);
        }
    }
    rc = sv_collisions(s->sumo, s->coll, s->coll_cap, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return sumo_fail(s, rc, "collision list", d);
    }
    s->res->collisions += (int)n;
    for (size_t i = 0; i < n && i < s->coll_cap; i++) {
        record_collision(s, &s->coll[i], t_s);
    }
    return CP_OK;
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
static int broadcast(sim *s, double t_state_s, cp_diag *d) {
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
        const sv_vehicle *sn = &s->snap[v->snap];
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
    (void)d;
    return CP_OK;
}

/* Every vehicle's leader from this tick's neighbour table (sorted by lane index and
** position): the next vehicle of the same lane, when it is on the same lane id (on another
** edge with the same index it is not comparable). A lane's front vehicle, whose leader may
** be on the next edge, asks SUMO (sv_leader): a handful of calls per tick instead of one
** per vehicle. The gap is the same bumper-to-bumper gap getLeader gives. */
static int leaders_from_table(sim *s, cp_diag *d) {
    double range = s->cfg->sensors.radar_max_range_m;
    for (size_t k = 0; k < s->nnb; k++) {
        sv_vehicle *me = &s->snap[s->v[s->nb[k].id].snap];
        const cp_nb_entry *next = k + 1 < s->nnb ? &s->nb[k + 1] : NULL;
        const sv_vehicle *ld = next != NULL ? &s->snap[s->v[next->id].snap] : NULL;
        if (ld != NULL && next->lane == s->nb[k].lane && strcmp(ld->lane, me->lane) == 0) {
            double gap = ld->lane_pos_m - ld->length_m - me->lane_pos_m;
            me->has_leader = gap <= range;
            me->gap_m = me->has_leader ? gap : INFINITY;
            snprintf(me->leader, sizeof me->leader, "%s", me->has_leader ? ld->id : "");
            continue;
        }
        int rc = sv_leader(s->sumo, me->id, range, me);
        if (rc != CP_OK) {
            return sumo_fail(s, rc, "leader", d);
        }
    }
    return CP_OK;
}

/* Spec 10 step 6: the metrics of every vehicle present, from the
** snapshot's true states. The acceleration is SUMO's over the step that led to this state. */
static void record_metrics(sim *s, double t_state_s) {
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        if (v->state != VEH_DRIVING || v->snap < 0) {
            continue; /* lane leaders are recorded too; the aggregates leave them out */
        }
        const sv_vehicle *sn = &s->snap[v->snap];
        cp_metrics_sample m = {.t_s = t_state_s, .v_mps = sn->v_mps, .a_mps2 = sn->a_mps2,
                               .ctrl = (int)v->ctrl, .has_leader = sn->has_leader,
                               .gap_m = sn->has_leader ? sn->gap_m : 0.0};
        cp_metrics_vehicle_update(&v->metrics, &s->metrics, &s->fuel, &m,
                                  s->cfg->run.step_s);
    }
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One controller tick. t_s is Simulation.getTime() after the last step: the time of the
** step about to be computed. SUMO's outputs label the state we snapshot now t_s - dt, and the
** state our commands produce t_s, which is the time our trace uses. */
static int tick(sim *s, double t_s, cp_diag *d) {
    const cp_config *c = s->cfg;
    size_t n = 0;
    double t0 = c->run.profile ? now_s() : 0.0;
    /* Leaders from the sorted snapshot (leaders_from_table) unless lane changes are
    ** manoeuvres: then a vehicle may sit on two lanes, which only getLeader knows. */
    int sumo_leaders = c->lc.duration_s > 0.0;
    int rc = sv_snapshot(s->sumo, s->snap, s->snap_cap, &n, c->sensors.radar_max_range_m,
                         sumo_leaders);
    if (rc != CP_OK) {
        return sumo_fail(s, rc, "snapshot", d);
    }
    s->nsnap = n;
    for (int i = 0; i < s->nv; i++) {
        s->v[i].snap = -1;
    }
    for (size_t i = 0; i < n; i++) {
        int idx = cp_idmap_get(&s->ids, s->snap[i].id);
        if (idx >= 0) {
            s->v[idx].snap = (int)i;
        }
    }
    sim_lc_table(s);
    if (!sumo_leaders && (rc = leaders_from_table(s, d)) != CP_OK) {
        return rc;
    }
    if ((rc = broadcast(s, t_s - c->run.step_s, d)) != CP_OK) {
        return rc;
    }
    double t1 = s->cfg->run.profile ? now_s() : 0.0;
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        v->send = 0;
        if (v->state != VEH_DRIVING || v->snap < 0) {
            continue;
        }
        if (v->kind == CP_KIND_LEAD) {
            double tau = t_s - v->depart_s + c->run.step_s;
            v->v_cmd_mps = cp_profile_speed(&s->profiles[v->lane], tau);
            v->send = 1;
        } else if (v->kind == CP_KIND_AUTO) {
            if (c->cav.controller == CP_CONTROLLER_CAVPLATOON) {
                rc = sim_cav_tick(s, v, t_s);
            }
        } else {
            rc = sim_human_tick(s, v);
        }
        if (rc != CP_OK) {
            return sumo_fail(s, rc, "command", d);
        }
    }
    record_metrics(s, t_s - c->run.step_s);
    double t2 = s->cfg->run.profile ? now_s() : 0.0;
    /* the commands, all together after the models */
    for (int i = 0; i < s->nv; i++) {
        if (s->v[i].send && (rc = sv_set_speed(s->sumo, s->v[i].id, s->v[i].v_cmd_mps)) != CP_OK) {
            return sumo_fail(s, rc, "speed command", d);
        }
    }
    if (s->cfg->run.profile) {
        s->timing_s[1] += t1 - t0;
        s->timing_s[2] += t2 - t1;
        s->timing_s[3] += now_s() - t2;
    }
    return CP_OK;
}


static int open_sumo(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    char seed[32], step[32], fcd[CP_CFG_STR_MAX + 16], log[CP_CFG_STR_MAX + 16], period[32];
    s->res->sumo_seed = cp_rng_mix64(c->traffic.seed ^ cp_rng_stream(CP_RNG_SUMO_SEED, 0)) %
                        2147483647ULL;
    snprintf(seed, sizeof seed, "%llu", s->res->sumo_seed);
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
    for (char *tok = strtok(extra, " "); tok != NULL && argc < 56; tok = strtok(NULL, " ")) {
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
    rc = sv_version(s->sumo, s->res->sumo_version, sizeof s->res->sumo_version);
    return rc == CP_OK ? CP_OK : sumo_fail(s, rc, "version", d);
}

static void sim_free(sim *s) {
    sv_close(s->sumo);
    cp_gui_done(&s->gui);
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
    free(s->snap);
    free(s->idbuf);
    free(s->coll);
    free(s->conn);
    free(s->cands);
    free(s->nb);
    free(s->nb_of);
    json_decref(s->collisions);
    json_decref(s->teleports);
    json_decref(s->removals);
    cp_idmap_free(&s->ids);
}

/* Identification-time samples kept per role for the median and 90th percentile. */
#define SIM_SVIS_SAMPLES 200000

static int setup(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    s->snap_cap = (size_t)s->cap + 1024;
    s->idbuf_cap = s->snap_cap;
    s->coll_cap = 1024;
    s->cands_cap = CP_SVIS_MAX_CANDS;
    s->snap = calloc(s->snap_cap, sizeof *s->snap);
    s->idbuf = calloc(s->idbuf_cap, sizeof *s->idbuf);
    s->coll = calloc(s->coll_cap, sizeof *s->coll);
    s->conn = calloc((size_t)s->cap, sizeof *s->conn);
    s->cands = calloc((size_t)s->cands_cap, sizeof *s->cands);
    s->nb = calloc((size_t)s->cap, sizeof *s->nb);
    s->nb_of = calloc((size_t)s->cap, sizeof *s->nb_of);
    if (s->snap == NULL || s->idbuf == NULL || s->coll == NULL || s->conn == NULL ||
        s->cands == NULL || s->nb == NULL || s->nb_of == NULL) {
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
    char path[CP_CFG_STR_MAX + 64];
    snprintf(path, sizeof path, "%s/svis_events.csv", s->opts->out_dir);
    s->svis_events = fopen(path, "w");
    if (s->svis_events == NULL || cp_svis_event_csv_header(s->svis_events) != CP_OK) {
        /* an output that cannot be written is a runtime failure (exit 1), not bad input */
        return cp_diag_set(d, CP_ERR, path, 0, "cannot write");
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


int cp_sim_run(const cp_config *cfg, const cp_sim_opts *o, cp_run_result *r, cp_diag *d) {
    double wall0 = now_s();
    memset(r, 0, sizeof *r);
    sim s = {.cfg = cfg, .opts = o, .res = r};
    int rc = load_profiles(&s, d);
    if (rc == CP_OK) {
        rc = build_fleet(&s, d);
    }
    if (rc == CP_OK) {
        rc = setup(&s, d);
    }
    if (rc != CP_OK) {
        goto done;
    }
    if ((rc = open_sumo(&s, d)) != CP_OK || (rc = insert_fleet(&s, d)) != CP_OK ||
        (cfg->traffic.source == CP_TRAFFIC_ROUTES && (rc = sim_vtypes_check(&s, d)) != CP_OK)) {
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
            r->sim_time_s = t;
            rc = cp_diag_set(d, CP_EINTR, NULL, 0, "interrupted at t = %.1f s", t);
            int rrc = sim_report(&s, d); /* what happened so far, for the summary */
            if (rrc != CP_OK) {
                rc = rrc;
            }
            goto done;
        }
        if (k > 0 && (rc = tick(&s, t, d)) != CP_OK) {
            goto done;
        }
        double ts = cfg->run.profile ? now_s() : 0.0;
        rc = sv_step(s.sumo);
        if (cfg->run.profile) {
            s.timing_s[0] += now_s() - ts;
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
    r->sim_time_s = t;
    /* vehicles SUMO still holds back: refused insertions (ours or from route files) */
    size_t pending = 0;
    if ((rc = sv_pending(s.sumo, s.idbuf, s.idbuf_cap, &pending)) != CP_OK && rc != CP_ERANGE) {
        rc = sumo_fail(&s, rc, "pending vehicles", d);
        goto done;
    }
    r->insertion_refused = (int)pending;
    rc = sim_report(&s, d);
done:
    if (s.svis_events != NULL) {
        /* every row must be there: a write that failed (disk full for a moment) leaves rows
        ** missing, which only the stream's error flag tells */
        char path[CP_CFG_STR_MAX + 64];
        cp_diag cd;
        snprintf(path, sizeof path, "%s/svis_events.csv", o->out_dir);
        int crc = cp_rundir_close(s.svis_events, path, &cd);
        s.svis_events = NULL;
        if (crc != CP_OK && (rc == CP_OK || rc == CP_EINTR)) {
            rc = crc;
            *d = cd;
        }
    }
    if (s.lc_events != NULL) {
        /* lane-change events still open end with the run (sim_lc.c), checked like above */
        cp_diag cd;
        sim_lc_flush(&s);
        int crc = sim_lc_close(&s, &cd);
        if (crc != CP_OK && (rc == CP_OK || rc == CP_EINTR)) {
            rc = crc;
            *d = cd;
        }
    }
    for (int i = 0; i < s.nv; i++) {
        r->vehicles += s.v[i].kind != CP_KIND_NONE;
        r->n_leaders += s.v[i].kind == CP_KIND_LEAD;
        r->n_auto += s.v[i].kind == CP_KIND_AUTO;
        r->n_chv += s.v[i].kind == CP_KIND_CHV;
        r->n_thv += s.v[i].kind == CP_KIND_THV;
        int role = cp_role_of(s.v[i].kind, s.v[i].func);
        if (role >= 0) {
            r->n_role[role]++;
        }
    }
    for (int m = 0; m < 3; m++) {
        r->mode_share[m] = s.auto_time > 0 ? s.mode_time[m] / s.auto_time : 0.0;
    }
    sim_free(&s);
    r->wall_time_s = now_s() - wall0;
    return rc;
}
