/*
** sim_cav.c: one automated vehicle's tick (spec 10, steps 1-4): find its radar targets from
** the snapshot, classify them with SVIS (or the perfect baseline), choose the planner
** (spec 4), compute the command, integrate the powertrain and command the speed (into the
** vehicle's pending command, ctl.c).
**
** Targets, from the snapshot's leader links (SUMO's getLeader, so they follow the lane
** across edges): the immediate predecessor within radar range (CAV types) and its own
** leader, the second predecessor, when both gaps and the first vehicle's length fit in the
** radar range (CAVu types). A target's classification restarts whenever the physical
** vehicle in that role changes (cut-in, cut-out, a lane change of the ego).
**
** Radar measurements use the front bumpers, like the GPS fixes of the V2V messages, so the
** two compare the same point: relative position = (x, y) of the target minus the ego's, from
** SUMO, so an adjacent-lane vehicle really sits one lane width to the side.
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_csv.h"
#include "sim_int.h"

/* A vehicle's SUMO id, for svis_events.csv (cp_svis_id_fn). */
static const char *veh_id(int i, void *ctx) {
    return ((const sim *)ctx)->v[i].id;
}

static int is_cooperative(cp_functionality f) {
    return f != CP_FUNC_AV;
}

static int uses_second(cp_functionality f) {
    return f == CP_FUNC_CAVU || f == CP_FUNC_CAVU_LC;
}

void sim_cav_depart(sim *s, veh *v, double v0_mps) {
    const cp_config *c = s->cfg;
    cp_pt_init(&v->pt, &c->powertrain, c->run.step_s, v0_mps, 0.0);
    cp_planner_init(&v->planner, &c->acc, &c->powertrain, &c->caccu, c->run.step_s);
    for (int r = 0; r < SIM_ROLES; r++) {
        cp_svis_target_reset(&v->svis[r], -1, r, 0.0);
        v->shown[r] = CP_VERDICT_UNKNOWN;
    }
    cp_lc_init(&v->lc);
    v->last_lane = -1;
}

/* Binary search: first position in s->conn whose vehicle has x >= x_m. */
static int conn_lower_bound(const sim *s, double x_m) {
    int lo = 0, hi = s->nconn;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (s->snap[s->v[s->conn[mid]].snap].x_m < x_m) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* The V2V candidates of ego e this tick: every other connected vehicle within V2V range
** whose latest message is fresh, relative to e's own GPS fix. Linear in the vehicles in
** range (s->conn is sorted by x). */
static int gather_candidates(sim *s, const veh *e, double t_state_s) {
    const cp_v2v_params *vp = &s->cfg->v2v;
    const cp_vehicle_state_h *me = &s->snap[e->snap];
    int n = 0;
    for (int k = conn_lower_bound(s, me->x_m - vp->range_m); k < s->nconn; k++) {
        int j = s->conn[k];
        const cp_vehicle_state_h *o = &s->snap[s->v[j].snap];
        if (o->x_m > me->x_m + vp->range_m) {
            break;
        }
        if (&s->v[j] == e || !cp_v2v_in_range(vp, me->x_m, me->y_m, o->x_m, o->y_m)) {
            continue;
        }
        cp_v2v_msg m;
        if (!cp_v2v_receive_fresh(&s->v[j].v2v, vp, t_state_s, &m) || n == s->cands_cap) {
            continue;
        }
        s->cands[n++] = cp_svis_cand_make(j, m.x_m, m.y_m, m.v_mps, e->msg_now.x_m,
                                          e->msg_now.y_m, me->v_mps);
    }
    return n;
}

/* Classifies target `t` (vehicle index or -1) in role r for ego e; returns the verdict.
** *n_cands is the ego's candidate count this tick, -1 until gathered (once per tick: the
** candidates are the same for every role). */
static cp_verdict classify(sim *s, veh *e, int r, int t, double t_state_s, int *n_cands) {
    cp_svis_target *st = &e->svis[r];
    if (st->target != t) {
        /* After a lane change the new predecessor is the adjacent-lane leader classified
        ** last tick: its verdict carries over (spec 3.3). */
        int from = -1;
        if (r == CP_SVIS_ROLE_FRONT && t >= 0) {
            from = e->svis[CP_SVIS_ROLE_LEFT].target == t    ? CP_SVIS_ROLE_LEFT
                   : e->svis[CP_SVIS_ROLE_RIGHT].target == t ? CP_SVIS_ROLE_RIGHT
                                                             : -1;
        }
        if (from >= 0) {
            cp_svis_target_adopt(st, &e->svis[from]);
        } else {
            cp_svis_target_reset(st, t, r, t_state_s);
        }
    }
    if (t < 0) {
        return CP_VERDICT_UNKNOWN;
    }
    int true_sender = s->v[t].connected ? t : -1;
    cp_verdict verdict;
    if (s->svis.perfect) {
        verdict = cp_svis_target_perfect(st, true_sender, t_state_s);
    } else {
        if (sim_need_pos(s, t) != CP_OK) {
            return CP_VERDICT_UNKNOWN; /* the step fails (s->pos_rc) */
        }
        const cp_vehicle_state_h *me = &s->snap[e->snap], *tg = &s->snap[s->v[t].snap];
        cp_svis_radar radar;
        cp_svis_radar_measure(&radar, &s->svis, tg->x_m - me->x_m, tg->y_m - me->y_m,
                              tg->v_mps - me->v_mps, &e->radar);
        if (*n_cands < 0) {
            *n_cands = gather_candidates(s, e, t_state_s);
        }
        verdict = cp_svis_target_step(st, &s->svis, &radar, s->cands, *n_cands, t_state_s,
                                      s->cfg->run.step_s);
    }
    cp_svis_event ev;
    if (cp_svis_target_event(st, (int)(e - s->v), true_sender, &ev)) {
        cp_svis_stats_add(&s->svis_stats, &ev);
        if (s->svis_events != NULL) {
            cp_svis_event_csv_row(s->svis_events, &ev, veh_id, (void *)s);
        }
    }
    return verdict;
}

/* The V2V acceleration of the sender SVIS identified for role r, if fresh. */
static int identified_accel(const sim *s, const veh *e, int r, double t_state_s,
                            double *a_mps2) {
    int sender = e->svis[r].verdict == CP_VERDICT_CONNECTED ? e->svis[r].sender : -1;
    cp_v2v_msg m;
    if (sender < 0 || !cp_v2v_receive_fresh(&s->v[sender].v2v, &s->cfg->v2v, t_state_s, &m)) {
        *a_mps2 = 0.0;
        return 0;
    }
    *a_mps2 = m.a_mps2;
    return 1;
}

/* The verdicts shown in FCD (svis_* parameters), as a command when one changed. */
static int show_verdicts(sim *s, veh *e) {
    (void)s;
    for (int r = 0; r < SIM_ROLES; r++) {
        cp_verdict now = e->svis[r].verdict;
        if (now != e->shown[r] || e->commanded == 0) {
            e->cmd.flags |= CP_CMD_SVIS;
            e->cmd.svis_changed |= 1u << r;
            e->shown[r] = now;
        }
        e->cmd.svis[r] = (int)now;
        snprintf(e->cmd.svis_name[r], sizeof e->cmd.svis_name[r], "%s", cp_verdict_names[now]);
    }
    return CP_OK;
}

int sim_cav_tick(sim *s, veh *v, double t_s) {
    const cp_config *c = s->cfg;
    const cp_functionality func = (cp_functionality)v->func;
    const double dt = c->run.step_s, t_state = t_s - dt;
    const cp_vehicle_state_h *me = &s->snap[v->snap];
    if (!v->started) {
        /* steady state at the speed it entered with */
        sim_cav_depart(s, v, me->v_mps);
        v->started = 1;
    }
    /* a lane change keeps the edge: on a network of several edges the index also changes
    ** where lanes end or begin (issue 18; a change made in the very tick of an edge
    ** crossing is not counted) */
    if (v->last_lane >= 0 && me->lane_index != v->last_lane &&
        me->edge_key == v->last_edge) {
        v->lane_changes++;
    }
    v->last_lane = me->lane_index;
    v->last_edge = me->edge_key;
    if (v->commanded) {
        double err = fabs(me->v_mps - v->v_cmd_mps);
        if (err > s->res->speed_tracking_max_error_mps) {
            s->res->speed_tracking_max_error_mps = err;
        }
    }

    /* radar targets: the predecessor, and the predecessor's predecessor */
    int front = -1, second = -1;
    if (me->has_leader && me->gap_m <= c->sensors.radar_max_range_m) {
        front = me->leader_handle;
        if (front >= 0 && s->v[front].snap < 0) {
            front = -1;
        }
    }
    if (front >= 0) {
        const cp_vehicle_state_h *f = &s->snap[s->v[front].snap];
        double dist = me->gap_m + f->length_m + f->gap_m;
        if (f->has_leader && dist <= c->sensors.radar_max_range_m) {
            second = f->leader_handle;
            if (second >= 0 && s->v[second].snap < 0) {
                second = -1;
            }
        }
    }

    cp_planner_links links = {CP_VERDICT_UNKNOWN, 0, CP_VERDICT_UNKNOWN, 0};
    int n_cands = -1;
    cp_planner_input in = {.v_mps = v->pt.v_mps, .a_mps2 = v->pt.a_mps2};
    if (is_cooperative(func)) {
        links.pred = classify(s, v, CP_SVIS_ROLE_FRONT, front, t_state, &n_cands);
        links.pred_fresh = identified_accel(s, v, CP_SVIS_ROLE_FRONT, t_state,
                                            &in.a_pred_mps2);
        if (uses_second(func)) {
            links.pred2 = classify(s, v, CP_SVIS_ROLE_SECOND, second, t_state, &n_cands);
            links.pred2_fresh = identified_accel(s, v, CP_SVIS_ROLE_SECOND, t_state,
                                                 &in.a_pred2_mps2);
        }
    }
    if (func == CP_FUNC_CAVU_LC) {
        /* spec 10 steps 2-3: classify the adjacent-lane leaders, then decide */
        int left, right;
        sim_lc_adjacent(s, v, &left, &right);
        classify(s, v, CP_SVIS_ROLE_LEFT, left, t_state, &n_cands);
        classify(s, v, CP_SVIS_ROLE_RIGHT, right, t_state, &n_cands);
        int rc = sim_lc_tick(s, v, t_state);
        if (rc != CP_OK) {
            return rc;
        }
    }

    in.leader.found = 0;
    if (front >= 0) {
        const cp_vehicle_state_h *f = &s->snap[s->v[front].snap];
        in.leader.found = 1;
        in.leader_id = front;
        in.leader.gap_m = me->gap_m + c->sensors.radar_range_sd_m * cp_rng_normal(&v->radar);
        in.leader.range_rate_mps = f->v_mps - v->pt.v_mps +
                                   c->sensors.radar_rate_sd_mps * cp_rng_normal(&v->radar);
    }
    cp_planner_out out;
    cp_planner_command(&v->planner, &c->acc, cp_planner_choose(func, &links), &in, &out);
    out.u_mps2 = sim_lc_command(s, v, out.u_mps2); /* [lc] strategy: gap alignment, yield */
    double u_sat = cp_pt_step(&v->pt, &c->powertrain, out.u_mps2, dt);
    v->v_cmd_mps = v->pt.v_mps;

    int rc = CP_OK;
    if (is_cooperative(func)) {
        rc = show_verdicts(s, v);
    }
    v->commanded = 1;
    if (rc == CP_OK && out.mode != v->ctrl) {
        rc = sim_set_ctrl(s, v, out.mode);
    }
    if (rc != CP_OK) {
        return rc;
    }
    if (out.mode <= CP_CTRL_CACCU) {
        s->mode_time[out.mode] += dt;
    }
    s->auto_time += dt;
    if (s->opts->trace != NULL) {
        /* labelled with the FCD time at which SUMO shows this speed (see sim.c tick()) */
        fprintf(s->opts->trace, "%.3f,", t_s);
        cp_csv_field(s->opts->trace, v->id); /* quoted if a user's id holds a comma */
        fprintf(s->opts->trace, ",%s,%.9g,%.9g,%.9g\n", cp_ctrl_names[out.mode], u_sat,
                v->pt.a_mps2, v->pt.v_mps);
    }
    v->send = 1; /* sent with the others after the module loop (sim.c) */
    return CP_OK;
}
