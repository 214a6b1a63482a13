/* sim.c: the corridor step loop (see sim.h). */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "acc.h"
#include "cp_rng.h"
#include "fleet.h"
#include "idmap.h"
#include "powertrain.h"
#include "profile.h"
#include "sumo_shim.h"

volatile sig_atomic_t cp_sim_stop_requested = 0;

/* Colours by control mode, for sumo-gui (FCD carries ctrl and ctrl_id). */
static const int ctrl_rgb[][3] = {
    {255, 140, 0},   /* ACC: orange */
    {0, 170, 0},     /* CACC: green */
    {0, 180, 200},   /* CACCu: teal */
    {170, 170, 170}, /* HUMAN (THV); CHVs are drawn light blue */
    {40, 40, 40},    /* LEAD */
};

enum veh_state { VEH_PENDING = 0, VEH_DRIVING = 1, VEH_GONE = 2 };

typedef struct veh {
    char id[SV_ID_MAX];
    cp_kind kind;
    int lane;
    double tau_s;     /* humans: own time headway [s] */
    double length_m;
    double depart_s;  /* simulation time of insertion [s] */
    int state;        /* enum veh_state */
    int snap;         /* index in this tick's snapshot, -1 when absent */
    cp_ctrl ctrl;
    cp_pt_state pt;
    cp_rng radar;
    double v_cmd_mps; /* speed commanded for the end of the current step */
    int commanded;
} veh;

typedef struct sim {
    const cp_config *cfg;
    const cp_sim_opts *opts;
    cp_run_result *res;
    sv_sim *sumo;
    veh *v;
    int nv;
    cp_idmap ids;
    cp_profile *profiles;
    sv_vehicle *snap;
    size_t snap_cap, nsnap;
    char (*idbuf)[SV_ID_MAX];
    size_t idbuf_cap;
    sv_collision *coll;
    size_t coll_cap;
    double mode_time[3];
    double auto_time;
} sim;

static int sumo_fail(sim *s, int rc, const char *what, cp_diag *d) {
    return cp_diag_set(d, rc, NULL, 0, "SUMO: %s: %s", what, sv_errmsg(s->sumo));
}

static const char *kind_type(const sim *s, cp_kind k) {
    switch (k) {
    case CP_KIND_THV:
        return "THV";
    case CP_KIND_CHV:
        return "CHV";
    case CP_KIND_LEAD:
        return "LEAD";
    case CP_KIND_AUTO:
        break;
    }
    return cp_functionality_names[s->cfg->cav.functionality];
}

/* Equilibrium bumper gap of a follower's own law at speed v (spec 9, "Open"). */
static double equilibrium_gap(const sim *s, const veh *f, double v_mps) {
    if (f->kind == CP_KIND_AUTO) {
        return s->cfg->acc.r_m + s->cfg->acc.th_s * v_mps;
    }
    return 2.0 /* human s0, paper Table III */ + f->tau_s * v_mps;
}

static int load_profiles(sim *s, cp_diag *d) {
    const cp_scenario_cfg *sc = &s->cfg->scenario;
    s->profiles = calloc((size_t)sc->lanes, sizeof *s->profiles);
    if (s->profiles == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    for (int l = 0; l < sc->lanes; l++) {
        char path[CP_CFG_STR_MAX + 32];
        snprintf(path, sizeof path, "%s/lane%d.csv", sc->leader_profile_dir, l);
        int rc = cp_profile_load(&s->profiles[l], path, d);
        if (rc != CP_OK) {
            return rc;
        }
        if (cp_profile_duration(&s->profiles[l]) + 1e-9 < s->cfg->run.duration_s) {
            return cp_diag_set(d, CP_EINVAL, path, 0,
                               "profile covers %g s, less than run.duration_s = %g s",
                               cp_profile_duration(&s->profiles[l]), s->cfg->run.duration_s);
        }
    }
    return CP_OK;
}

/* Draws the fleet and places it: per lane a leader in front, followers behind it at their
** equilibrium gaps, the rearmost vehicle of each lane at scenario.start_pos_m. */
static int build_fleet(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    int lanes = c->scenario.lanes, n = c->traffic.vehicles;
    s->nv = n + lanes;
    s->v = calloc((size_t)s->nv, sizeof *s->v);
    cp_kind *kinds = malloc((size_t)(n > 0 ? n : 1) * sizeof *kinds);
    if (s->v == NULL || kinds == NULL || cp_idmap_init(&s->ids, (size_t)s->nv + 4096) != CP_OK) {
        free(kinds);
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    if (cp_fleet_draw(kinds, n, c->traffic.cav_share, c->traffic.chv_share,
                      c->traffic.seed) != CP_OK) {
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
        v->lane = i % lanes;
        /* every driver draws, humans or not, so the composition does not shift the draws */
        double tau = cp_rng_uniform(&tau_rng, c->human.t_min_s, c->human.t_max_s);
        v->tau_s = v->kind == CP_KIND_AUTO ? c->acc.th_s : tau;
    }
    free(kinds);
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        v->length_m = 5.0; /* every vType of the corridor is 5 m long (vtypes.add.xml) */
        v->snap = -1;
        v->ctrl = v->kind == CP_KIND_LEAD   ? CP_CTRL_LEAD
                  : v->kind == CP_KIND_AUTO ? CP_CTRL_ACC
                                            : CP_CTRL_HUMAN;
        cp_rng_seed(&v->radar, c->traffic.seed, cp_rng_stream(CP_RNG_RADAR, (uint64_t)i));
        if (cp_idmap_put(&s->ids, v->id, i) != CP_OK) {
            return cp_diag_set(d, CP_ENOMEM, NULL, 0, "id map full");
        }
    }
    return CP_OK;
}

static int insert_fleet(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    int lanes = c->scenario.lanes;
    int *order = malloc((size_t)s->nv * sizeof *order);
    if (order == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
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
            sv_vehicle_spec spec = {.id = v->id, .route = c->scenario.route,
                                    .type = kind_type(s, v->kind), .lane_index = l,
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

static int set_ctrl(sim *s, veh *v, cp_ctrl ctrl) {
    char num[8];
    snprintf(num, sizeof num, "%d", (int)ctrl);
    int rc = sv_set_param(s->sumo, v->id, "ctrl", cp_ctrl_names[ctrl]);
    if (rc == CP_OK) {
        rc = sv_set_param(s->sumo, v->id, "ctrl_id", num);
    }
    if (rc == CP_OK) {
        const int *rgb = ctrl_rgb[ctrl];
        if (v->kind == CP_KIND_CHV) {
            static const int chv_rgb[3] = {90, 160, 255};
            rgb = chv_rgb;
        }
        rc = sv_set_color(s->sumo, v->id, rgb[0], rgb[1], rgb[2], 255);
    }
    v->ctrl = ctrl;
    return rc;
}

static int on_departed(sim *s, veh *v, double t_s, cp_diag *d) {
    int rc = CP_OK;
    v->state = VEH_DRIVING;
    v->depart_s = t_s;
    if (v->kind == CP_KIND_LEAD || v->kind == CP_KIND_AUTO) {
        rc = sv_take_control(s->sumo, v->id);
        if (v->kind == CP_KIND_AUTO) {
            /* departure speed is the lane leader's initial speed; steady state */
            double v0 = cp_profile_speed(&s->profiles[v->lane], 0.0);
            cp_pt_init(&v->pt, &s->cfg->powertrain, s->cfg->run.step_s, v0, 0.0);
        }
    } else {
        rc = sv_freeze_lanes(s->sumo, v->id);
        if (rc == CP_OK) {
            rc = sv_set_tau(s->sumo, v->id, v->tau_s);
        }
    }
    if (rc == CP_OK) {
        rc = set_ctrl(s, v, v->ctrl);
    }
    return rc == CP_OK ? CP_OK : sumo_fail(s, rc, "cannot configure a departed vehicle", d);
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
    rc = sv_collisions(s->sumo, s->coll, s->coll_cap, &n);
    if (rc != CP_OK && rc != CP_ERANGE) {
        return sumo_fail(s, rc, "collision list", d);
    }
    s->res->collisions += (int)n;
    return CP_OK;
}

/* One automated vehicle: measure the leader, plan, integrate, command. */
static int drive_auto(sim *s, veh *v, double t_s) {
    const cp_config *c = s->cfg;
    const sv_vehicle *me = &s->snap[v->snap];
    if (v->commanded) {
        double err = fabs(me->v_mps - v->v_cmd_mps);
        if (err > s->res->speed_tracking_max_error_mps) {
            s->res->speed_tracking_max_error_mps = err;
        }
    }
    cp_leader_obs obs = {.found = 0};
    if (me->has_leader && me->gap_m <= c->sensors.radar_max_range_m) {
        int li = cp_idmap_get(&s->ids, me->leader);
        const veh *ld = li >= 0 ? &s->v[li] : NULL;
        if (ld != NULL && ld->snap >= 0) {
            obs.found = 1;
            obs.gap_m = me->gap_m + c->sensors.radar_range_sd_m * cp_rng_normal(&v->radar);
            obs.range_rate_mps = s->snap[ld->snap].v_mps - v->pt.v_mps +
                                 c->sensors.radar_rate_sd_mps * cp_rng_normal(&v->radar);
        }
    }
    double u = cp_acc_command(&c->acc, &obs, v->pt.v_mps, v->pt.a_mps2);
    cp_ctrl mode = CP_CTRL_ACC;
    double u_sat = cp_pt_step(&v->pt, &c->powertrain, u, c->run.step_s);
    v->v_cmd_mps = v->pt.v_mps;
    v->commanded = 1;
    if (mode != v->ctrl && set_ctrl(s, v, mode) != CP_OK) {
        return CP_ESUMO;
    }
    s->mode_time[mode] += c->run.step_s;
    s->auto_time += c->run.step_s;
    if (s->opts->trace != NULL) {
        /* labelled with the FCD time at which SUMO shows this speed (see tick()) */
        fprintf(s->opts->trace, "%.3f,%s,%s,%.9g,%.9g,%.9g\n", t_s, v->id,
                cp_ctrl_names[mode], u_sat, v->pt.a_mps2, v->pt.v_mps);
    }
    return sv_set_speed(s->sumo, v->id, v->v_cmd_mps);
}

/* One controller tick. t_s is Simulation.getTime() after the last step: the time of the
** step about to be computed. SUMO's outputs label the state we snapshot now t_s - dt, and the
** state our commands produce t_s, which is the time our trace uses. */
static int tick(sim *s, double t_s, cp_diag *d) {
    const cp_config *c = s->cfg;
    size_t n = 0;
    int rc = sv_snapshot(s->sumo, s->snap, s->snap_cap, &n, c->sensors.radar_max_range_m);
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
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        if (v->state != VEH_DRIVING || v->snap < 0) {
            continue;
        }
        if (v->kind == CP_KIND_LEAD) {
            double tau = t_s - v->depart_s + c->run.step_s;
            rc = sv_set_speed(s->sumo, v->id, cp_profile_speed(&s->profiles[v->lane], tau));
        } else if (v->kind == CP_KIND_AUTO) {
            rc = drive_auto(s, v, t_s);
        }
        if (rc != CP_OK) {
            return sumo_fail(s, rc, "command", d);
        }
    }
    return CP_OK;
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int open_sumo(sim *s, cp_diag *d) {
    const cp_config *c = s->cfg;
    char seed[32], step[32], fcd[CP_CFG_STR_MAX + 16], log[CP_CFG_STR_MAX + 16];
    s->res->sumo_seed = cp_rng_mix64(c->traffic.seed ^ cp_rng_stream(CP_RNG_SUMO_SEED, 0)) %
                        2147483647ULL;
    snprintf(seed, sizeof seed, "%llu", s->res->sumo_seed);
    snprintf(step, sizeof step, "%.17g", c->run.step_s);
    snprintf(fcd, sizeof fcd, "%s/fcd.xml", s->opts->out_dir);
    snprintf(log, sizeof log, "%s/sumo.log", s->opts->out_dir);
    const char *argv[32];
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
        argv[argc++] = "ctrl,ctrl_id";
        argv[argc++] = "--precision";
        argv[argc++] = "6";
    }
    if (s->opts->gui) {
        argv[argc++] = "--start";
        argv[argc++] = "true";
        argv[argc++] = "--quit-on-end";
        argv[argc++] = "true";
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
    if (s->profiles != NULL) {
        for (int l = 0; l < s->cfg->scenario.lanes; l++) {
            cp_profile_free(&s->profiles[l]);
        }
    }
    free(s->profiles);
    free(s->v);
    free(s->snap);
    free(s->idbuf);
    free(s->coll);
    cp_idmap_free(&s->ids);
}

int cp_sim_run(const cp_config *cfg, const cp_sim_opts *o, cp_run_result *r, cp_diag *d) {
    double wall0 = now_s();
    memset(r, 0, sizeof *r);
    sim s = {.cfg = cfg, .opts = o, .res = r};
    int rc = load_profiles(&s, d);
    if (rc == CP_OK) {
        rc = build_fleet(&s, d);
    }
    if (rc != CP_OK) {
        goto done;
    }
    s.snap_cap = (size_t)s.nv + 1024;
    s.idbuf_cap = s.snap_cap;
    s.coll_cap = 1024;
    s.snap = calloc(s.snap_cap, sizeof *s.snap);
    s.idbuf = calloc(s.idbuf_cap, sizeof *s.idbuf);
    s.coll = calloc(s.coll_cap, sizeof *s.coll);
    if (s.snap == NULL || s.idbuf == NULL || s.coll == NULL) {
        rc = cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
        goto done;
    }
    if ((rc = open_sumo(&s, d)) != CP_OK || (rc = insert_fleet(&s, d)) != CP_OK) {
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
            rc = cp_diag_set(d, CP_EINTR, NULL, 0, "interrupted at t = %.1f s", t);
            goto done;
        }
        if (k > 0 && (rc = tick(&s, t, d)) != CP_OK) {
            goto done;
        }
        if ((rc = sv_step(s.sumo)) != CP_OK) {
            rc = sumo_fail(&s, rc, "step", d);
            goto done;
        }
        if ((rc = sv_time(s.sumo, &t)) != CP_OK || (rc = after_step(&s, t, d)) != CP_OK) {
            goto done;
        }
        r->steps = k + 1;
    }
    r->sim_time_s = t;
    for (int i = 0; i < s.nv; i++) {
        if (s.v[i].state == VEH_PENDING) {
            r->insertion_refused++;
        }
    }
done:
    r->vehicles = s.nv;
    for (int i = 0; i < s.nv; i++) {
        r->n_leaders += s.v[i].kind == CP_KIND_LEAD;
        r->n_auto += s.v[i].kind == CP_KIND_AUTO;
        r->n_chv += s.v[i].kind == CP_KIND_CHV;
        r->n_thv += s.v[i].kind == CP_KIND_THV;
    }
    for (int m = 0; m < 3; m++) {
        r->mode_share[m] = s.auto_time > 0 ? s.mode_time[m] / s.auto_time : 0.0;
    }
    sim_free(&s);
    r->wall_time_s = now_s() - wall0;
    return rc;
}
