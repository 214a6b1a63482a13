/*
** sim_lc.c: lane changes to join connected leaders (spec 5, CAVu-LC) and the platoon-size
** tally, from one sorted neighbour table per tick (no libsumo query per vehicle).
**
** Execution: SUMO's changeLane with lane-change mode 512 (set once by sv_take_control):
** SUMO moves the vehicle only into a gap it deems safe, and keeps the request for
** SIM_LC_REQUEST_S, so a change into a blocked gap waits until it opens. With lc.duration_s
** > 0 the change is a manoeuvre of that length (--lanechange.duration, sim.c).
**
** Why changes do not happen (issue 16): every tick, for each adjacent lane that counts
** (cp_lc_why_not: it exists and the ego is not behind a leader classified CONNECTED), the
** first criterion that blocks it is tallied (summary "lane_changes.blocked") and a run of
** ticks with the same vehicle, side and criterion is one row of lc_blocked.csv (an event,
** not a row per tick, to keep the file small), with the gaps of its first tick and the gap
** MOBIL's safety needs behind the ego (cp_mobil_safe_gap_m).
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cp_csv.h"
#include "rundir.h"
#include "sim_int.h"

/* Hold time of a lane-change request: SUMO executes it as soon as the target gap is safe
** (lane-change mode 512) and drops it after this long [s]. */
#define SIM_LC_REQUEST_S 10.0

/* A lane change counts as joining a platoon when the ego is in CACC or CACCu within this
** long after it [s]. */
#define SIM_LC_JOIN_S 10.0

/* A change counts as following a gap alignment when requested within this long of the
** last tick the ego lined up (or asked its follower to yield) [s]. */
#define SIM_LC_AFTER_ALIGN_S 5.0

static const char *const side_names[2] = {"left", "right"};

static void csv_num(FILE *f, double x) {
    if (isnan(x)) {
        fputs(",", f);
    } else if (isinf(x)) {
        fputs(x > 0 ? ",inf" : ",-inf", f);
    } else {
        fprintf(f, ",%.3f", x);
    }
}

int sim_lc_open(sim *s, cp_diag *d) {
    if (s->opts->out_dir == NULL) {
        return CP_OK; /* a client that wants no files */
    }
    char path[CP_CFG_STR_MAX + 64];
    snprintf(path, sizeof path, "%s/lc_blocked.csv", s->opts->out_dir);
    s->lc_events = fopen(path, "w");
    if (s->lc_events == NULL ||
        fputs("vehicle,side,criterion,t_start_s,t_end_s,duration_s,target,new_follower,"
              "gap_lead_m,gap_follow_m,need_follow_m,incentive_mps2,best_margin_m\n",
              s->lc_events) < 0) {
        /* an output that cannot be written is a runtime failure (exit 1), not bad input */
        return cp_diag_set(d, CP_ERR, path, 0, "cannot write");
    }
    return CP_OK;
}

/* Writes and closes e's event on side k, if one is open. */
static void event_close(sim *s, veh *e, int k) {
    sim_lc_event *ev = &e->lc_ev[k];
    if (!ev->open) {
        return;
    }
    ev->open = 0;
    FILE *f = s->lc_events;
    if (f == NULL) {
        return;
    }
    double dt = s->cfg->run.step_s;
    /* ids as SUMO has them, quoted if a user's id holds a comma (cp_csv.h) */
    cp_csv_field(f, e->id);
    fprintf(f, ",%s,%s,%.1f,%.1f,%.1f,", side_names[k], cp_lc_why_names[ev->why], ev->t0_s,
            ev->last_s + dt, ev->ticks * dt);
    cp_csv_field(f, ev->target >= 0 ? s->v[ev->target].id : NULL);
    fputc(',', f);
    cp_csv_field(f, ev->follower >= 0 ? s->v[ev->follower].id : NULL);
    csv_num(f, ev->gap_lead_m);
    csv_num(f, ev->gap_follow_m);
    csv_num(f, ev->need_follow_m);
    csv_num(f, ev->incentive_mps2);
    csv_num(f, ev->best_margin_m);
    fputc('\n', f);
}

void sim_lc_flush(sim *s) {
    for (int i = 0; i < s->nv; i++) {
        for (int k = 0; k < 2; k++) {
            event_close(s, &s->v[i], k);
        }
    }
}

int sim_lc_close(sim *s, cp_diag *d) {
    if (s->lc_events == NULL) {
        return CP_OK;
    }
    char path[CP_CFG_STR_MAX + 64];
    snprintf(path, sizeof path, "%s/lc_blocked.csv", s->opts->out_dir);
    int rc = cp_rundir_close(s->lc_events, path, d);
    s->lc_events = NULL;
    return rc;
}

/* Records lane j's verdict `why` for ego e (self in the table) this tick. */
static void record_why(sim *s, veh *e, int self, int j, int why, const cp_lc_lane *lane,
                       const cp_lc_score *sc, double t_s) {
    int k = j - CP_LC_LEFT;
    sim_lc_event *ev = &e->lc_ev[k];
    double dt = s->cfg->run.step_s;
    if (why == CP_LC_WHY_NA) {
        event_close(s, e, k);
        return;
    }
    s->lc_why_ticks[why]++;
    /* the gap the safety criterion needs behind the ego, and what the new follower has */
    cp_mobil_scene sc_m;
    const cp_nb_entry *me = &s->nb[self];
    int target_lane = me->lane + (j == CP_LC_LEFT ? 1 : -1);
    cp_nb_mobil_scene(&sc_m, s->nb, s->nnb, self, target_lane);
    double gap_f = NAN, need_f = NAN, margin = NAN;
    int follower = -1;
    if (sc_m.new_follow.exists) {
        gap_f = lane->mobil.gap_new_follow_m;
        need_f = cp_mobil_safe_gap_m(&s->cfg->lc.mobil, cp_mobil_idm_cf, &s->mobil_idm,
                                     &sc_m.new_follow, &sc_m.ego);
        margin = gap_f - need_f;
        cp_nb_hit h = cp_nb_find(s->nb, s->nnb, target_lane, me->pos_m, -1);
        follower = h.follower >= 0 ? s->nb[h.follower].id : -1;
    }
    if (ev->open && ev->why == why && t_s - ev->last_s < 1.5 * dt) {
        ev->ticks++;
        ev->last_s = t_s;
        if (!isnan(margin) && (isnan(ev->best_margin_m) || margin > ev->best_margin_m)) {
            ev->best_margin_m = margin;
        }
        return;
    }
    event_close(s, e, k);
    s->lc_why_events[why]++;
    ev->open = 1;
    ev->why = why;
    ev->t0_s = ev->last_s = t_s;
    ev->ticks = 1;
    ev->target = e->svis[j == CP_LC_LEFT ? CP_SVIS_ROLE_LEFT : CP_SVIS_ROLE_RIGHT].target;
    ev->follower = follower;
    ev->gap_lead_m = isinf(lane->mobil.gap_new_lead_m) ? NAN : lane->mobil.gap_new_lead_m;
    ev->gap_follow_m = gap_f;
    ev->need_follow_m = need_f;
    ev->incentive_mps2 = sc->mobil.incentive_mps2;
    ev->best_margin_m = margin;
}

/* Joining: after a change, did the ego platoon within SIM_LC_JOIN_S, and for how long. */
static void track_join(sim *s, veh *e, int changed, double t_s) {
    int platooning = e->ctrl == CP_CTRL_CACC || e->ctrl == CP_CTRL_CACCU;
    if (changed) {
        e->lc_joining = 1;
        e->lc_join_s = t_s;
    }
    if (e->lc_joining == 1) {
        if (platooning) {
            e->lc_joining = 2;
            s->lc_joined++;
        } else if (t_s - e->lc_join_s > SIM_LC_JOIN_S) {
            e->lc_joining = 0;
        }
    }
    if (e->lc_joining == 2) {
        if (platooning) {
            s->lc_joined_s += s->cfg->run.step_s;
        } else {
            e->lc_joining = 0;
        }
    }
}

static void tally_platoon(sim *s, int members, double dt_s) {
    if (members == 0) {
        return;
    }
    int size = members + 1 > SIM_MAX_PLATOON ? SIM_MAX_PLATOON : members + 1;
    s->platoon_time[size] += members * dt_s;
}

/* cp_nb_fill_fn: vehicle i's entry, when it drives and is in this tick's world state. */
static int table_entry(void *ctx, int i, cp_nb_entry *e) {
    const sim *s = ctx;
    const veh *v = &s->v[i];
    if (v->state != VEH_DRIVING || v->snap < 0) {
        return 0;
    }
    const cp_vehicle_state_h *sn = &s->snap[v->snap];
    e->lane = sn->lane_index;
    e->pos_m = sn->lane_pos_m;
    e->v_mps = sn->v_mps;
    e->length_m = sn->length_m;
    e->connected = v->connected;
    e->automated = v->kind == CP_KIND_AUTO;
    return 1;
}

void sim_lc_table(sim *s) {
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        s->nb_of[i] = -1;
        /* V2V yield requests reach their follower one tick after they were sent */
        v->lc_yield_now = v->lc_yield_req;
        v->lc_yield_req = 0;
    }
    s->nnb = cp_nb_build(&s->nb_order, s->nb, s->nv, table_entry, s);
    for (size_t k = 0; k < s->nnb; k++) {
        s->nb_of[s->nb[k].id] = (int)k;
    }

    /* Platoon sizes: walking each lane front to back, an automated vehicle in CACC joins
    ** the platoon of the vehicle ahead of it; anything else closes that platoon and heads
    ** a new one. Each CACC member's time is tallied under its platoon's size (members plus
    ** the head). */
    double dt = s->cfg->run.step_s;
    int members = 0;
    for (size_t q = s->nnb; q-- > 0;) {
        const veh *v = &s->v[s->nb[q].id];
        int same_lane = q + 1 < s->nnb && s->nb[q + 1].lane == s->nb[q].lane;
        if (same_lane && v->kind == CP_KIND_AUTO && v->ctrl == CP_CTRL_CACC) {
            members++;
            continue;
        }
        tally_platoon(s, members, dt);
        members = 0;
    }
    tally_platoon(s, members, dt);
}

void sim_lc_adjacent(const sim *s, const veh *e, int *left, int *right) {
    *left = *right = -1;
    int self = s->nb_of[e - s->v];
    if (self < 0) {
        return;
    }
    const cp_nb_entry *me = &s->nb[self];
    for (int side = 0; side < 2; side++) {
        int lane = me->lane + (side == 0 ? 1 : -1);
        if (lane < 0 || lane >= s->cfg->scenario.lanes) {
            continue;
        }
        cp_nb_hit h = cp_nb_find(s->nb, s->nnb, lane, me->pos_m, self);
        if (h.leader < 0) {
            continue;
        }
        const cp_nb_entry *ld = &s->nb[h.leader];
        if (ld->pos_m - ld->length_m - me->pos_m > s->cfg->sensors.radar_max_range_m) {
            continue;
        }
        *(side == 0 ? left : right) = ld->id;
    }
}

/* Whether criterion `why` means an identified connected leader with an unsafe gap behind
** it, the case gap alignment acts on. */
static int gap_unsafe(int why) {
    return why == CP_LC_WHY_GAP || why == CP_LC_WHY_SAFETY || why == CP_LC_WHY_SUMO;
}

static cp_mobil_vehicle nb_vehicle(const cp_nb_entry *n) {
    cp_mobil_vehicle v = {1, n->pos_m, n->v_mps, n->length_m, n->automated};
    return v;
}

/* [lc] strategy align / cooperative: the ego lines up with the gap behind the connected
** leader of side j (and, cooperative, asks a connected automated new follower to open it). */
static void align(sim *s, veh *e, int self, int j, const cp_lc_lane *ln, double t_s,
                  int was) {
    const cp_lc_params *p = &s->cfg->lc;
    const cp_nb_entry *me = &s->nb[self];
    int lane = me->lane + (j == CP_LC_LEFT ? 1 : -1);
    cp_nb_hit h = cp_nb_find(s->nb, s->nnb, lane, me->pos_m, -1);
    cp_lc_gap g = {.ego_pos_m = me->pos_m, .ego_v_mps = me->v_mps,
                   .ego_length_m = me->length_m};
    if (h.leader >= 0) {
        const cp_nb_entry *t = &s->nb[h.leader];
        g.has_target = 1;
        g.target_pos_m = t->pos_m;
        g.target_v_mps = t->v_mps;
        g.target_length_m = t->length_m;
        cp_mobil_vehicle tv = nb_vehicle(t), ev = nb_vehicle(me);
        g.need_lead_m = cp_mobil_gap_for_accel(cp_mobil_idm_cf, &s->mobil_idm, &ev, &tv,
                                               ln->mobil.a_c_mps2 + p->mobil.delta_a_th_mps2);
    }
    const cp_nb_entry *f = h.follower >= 0 ? &s->nb[h.follower] : NULL;
    if (f != NULL) {
        cp_mobil_vehicle fv = nb_vehicle(f), ev = nb_vehicle(me);
        g.has_follower = 1;
        g.follower_pos_m = f->pos_m;
        g.follower_v_mps = f->v_mps;
        g.need_follow_m = cp_mobil_safe_gap_m(&p->mobil, cp_mobil_idm_cf, &s->mobil_idm, &fv,
                                              &ev);
    }
    if (g.has_target &&
        g.target_pos_m - g.target_length_m - g.need_lead_m < g.ego_pos_m) {
        /* the gap to the target is not yet what the incentive wants (or no gap is, when the
        ** need is infinite): dropping back to open it would widen the gap to the ego's own
        ** leader as much, and the incentive compares the two, so neither lining up nor a
        ** yield of the follower can make the change worth it; only the follower side is
        ** worked on (measured: without this rule the cooperative ego kept braking and
        ** asking for yields that never led to a change) */
        return;
    }
    double x_star;
    int fits;
    double a = cp_lc_align_accel(p, &g, &x_star, &fits);
    veh *fw = f != NULL ? &s->v[f->id] : NULL;
    int ask = p->strategy == CP_LC_STRATEGY_COOPERATIVE && fw != NULL &&
              fw->kind == CP_KIND_AUTO && fw->connected;
    if (!fits && !ask) {
        return; /* a gap too short for the ego: lining up with it would only hold it back */
    }
    e->lc_align_mps2 = a;
    if (!was) {
        s->lc_align_events++;
    }
    e->lc_align = 1;
    e->lc_align_last_s = t_s;
    s->lc_align_ticks++;
    if (ask && !fits) {
        fw->lc_yield_req = (int)(e - s->v) + 1; /* over V2V: open the gap behind the target */
    }
}

double sim_lc_command(sim *s, veh *v, double u_mps2) {
    const cp_lc_params *p = &s->cfg->lc;
    if (p->strategy == CP_LC_STRATEGY_PAPER) {
        return u_mps2;
    }
    double u = u_mps2;
    if (v->lc_align) {
        u = fmin(u, v->lc_align_mps2);
    }
    int yielding = 0;
    int self = s->nb_of[v - s->v];
    int ego = v->lc_yield_now - 1;
    int eself = ego >= 0 ? s->nb_of[ego] : -1;
    if (self >= 0 && eself >= 0 && abs(s->nb[eself].lane - s->nb[self].lane) == 1) {
        const cp_nb_entry *me = &s->nb[self], *en = &s->nb[eself];
        cp_mobil_vehicle fv = nb_vehicle(me), ev = nb_vehicle(en);
        double need = cp_mobil_safe_gap_m(&p->mobil, cp_mobil_idm_cf, &s->mobil_idm, &fv, &ev);
        u = fmin(u, cp_lc_yield_accel(p, cp_mobil_gap(&fv, &ev), need, me->v_mps, en->v_mps));
        yielding = 1;
        s->lc_yield_ticks++;
        if (!v->lc_yielding) {
            s->lc_yield_events++;
        }
    }
    v->lc_yielding = yielding;
    return u;
}

int sim_lc_tick(sim *s, veh *e, double t_s) {
    const cp_config *c = s->cfg;
    int self = s->nb_of[e - s->v];
    if (self < 0) {
        return CP_OK;
    }
    const cp_nb_entry *me = &s->nb[self];
    static const int roles[3] = {CP_SVIS_ROLE_FRONT, CP_SVIS_ROLE_LEFT, CP_SVIS_ROLE_RIGHT};
    static const int offset[3] = {0, 1, -1};
    cp_lc_lane lanes[3];
    for (int j = 0; j < 3; j++) {
        cp_lc_lane_fill(&lanes[j], s->nb, s->nnb, self, me->lane + offset[j],
                        c->scenario.lanes, e->svis[roles[j]].verdict, cp_mobil_idm_cf,
                        &s->mobil_idm);
        lanes[j].leader_sensed = e->svis[roles[j]].target >= 0;
    }
    int edge = s->snap[e->snap].edge_key;
    int changed = e->lc_seen && me->lane != e->lc_seen_lane &&
                  edge == e->lc_seen_edge; /* not an edge crossing */
    e->lc_seen = 1;
    e->lc_seen_lane = me->lane;
    e->lc_seen_edge = edge;
    cp_lc_observe(&e->lc, changed);
    track_join(s, e, changed, t_s);
    cp_lc_decision dec = cp_lc_decide(&c->lc, &e->lc, lanes, t_s);
    int side = -1; /* the side gap alignment lines up with: the larger S_j, then left */
    for (int j = CP_LC_LEFT; j <= CP_LC_RIGHT; j++) {
        int why = cp_lc_why_not(&dec, lanes, j);
        record_why(s, e, self, j, why, &lanes[j], &dec.lanes[j], t_s);
        /* an alignment under way also goes on while only the incentive is missing */
        int lines_up = gap_unsafe(why) || (e->lc_align && why == CP_LC_WHY_INCENTIVE);
        if (lines_up &&
            (side < 0 || dec.lanes[j].platoon_size > dec.lanes[side].platoon_size)) {
            side = j;
        }
    }
    /* lining up lasts while the gap stays unsafe; an alignment ends when it is safe */
    int was = e->lc_align;
    e->lc_align = 0;
    if (c->lc.strategy != CP_LC_STRATEGY_PAPER && side >= 0 && dec.lane == CP_LC_CURRENT) {
        align(s, e, self, side, &lanes[side], t_s, was);
    }
    for (int j = CP_LC_LEFT; j <= CP_LC_RIGHT; j++) {
        if (dec.lanes[j].eligible && !dec.lanes[j].mobil.safe) {
            e->lc_unsafe_ticks++; /* a connected leader there, but the gap is not safe */
            break;
        }
    }

    if (dec.lane == CP_LC_CURRENT) {
        return CP_OK;
    }
    e->lc_requests++;
    if (c->lc.strategy != CP_LC_STRATEGY_PAPER && e->lc_align_last_s > 0 &&
        t_s - e->lc_align_last_s <= SIM_LC_AFTER_ALIGN_S) {
        s->lc_align_changes++;
    }
    e->cmd.flags |= CP_CMD_LANE;
    e->cmd.lane_index = me->lane + offset[dec.lane];
    e->cmd.lane_hold_s = SIM_LC_REQUEST_S;
    return CP_OK;
}
