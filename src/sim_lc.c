/*
** sim_lc.c: lane changes to join connected leaders (spec 5, CAVu-LC) and the platoon-size
** tally, from one sorted neighbour table per tick (no libsumo query per vehicle).
**
** Execution: SUMO's changeLane with lane-change mode 512 (set once by sv_take_control):
** SUMO moves the vehicle only into a gap it deems safe, and keeps the request for
** SIM_LC_REQUEST_S, so a change into a blocked gap waits until it opens. With lc.duration_s
** > 0 the change is a manoeuvre of that length (--lanechange.duration, sim.c).
*/
#include <math.h>
#include <stdlib.h>

#include "sim_int.h"

/* Hold time of a lane-change request: SUMO executes it as soon as the target gap is safe
** (lane-change mode 512) and drops it after this long [s]. */
#define SIM_LC_REQUEST_S 10.0

static void tally_platoon(sim *s, int members, double dt_s) {
    if (members == 0) {
        return;
    }
    int size = members + 1 > SIM_MAX_PLATOON ? SIM_MAX_PLATOON : members + 1;
    s->platoon_time[size] += members * dt_s;
}

void sim_lc_table(sim *s) {
    s->nnb = 0;
    for (int i = 0; i < s->nv; i++) {
        veh *v = &s->v[i];
        s->nb_of[i] = -1;
        if (v->state != VEH_DRIVING || v->snap < 0) {
            continue;
        }
        const sv_vehicle *sn = &s->snap[v->snap];
        cp_nb_entry *e = &s->nb[s->nnb++];
        e->lane = sn->lane_index;
        e->pos_m = sn->lane_pos_m;
        e->v_mps = sn->v_mps;
        e->length_m = sn->length_m;
        e->connected = v->connected;
        e->automated = v->kind == CP_KIND_AUTO;
        e->id = i;
    }
    cp_nb_sort(s->nb, s->nnb);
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
    }
    cp_lc_decision dec = cp_lc_decide(&c->lc, &e->lc, lanes, t_s);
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
    return sv_change_lane(s->sumo, e->id, me->lane + offset[dec.lane], SIM_LC_REQUEST_S);
}
