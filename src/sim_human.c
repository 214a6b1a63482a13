/*
** sim_human.c: human-driven vehicles (THV, CHV) in the step loop (spec 6).
**
** [human] model = sumo (default): SUMO moves them with the EIDM vTypes of
** sumo_scenarios/us101/vtypes.add.xml (spec 6.6 mapping); cavplatoon only sets each
** driver's own time headway (Vehicle.setTau) and forbids lane changes. A CHV perceives
** exactly when its leader is connected (spec 6.3): SUMO's means for that is a type switch,
** CHV (EIDM estimation errors on) <-> CHV_EXACT (sigmagap = sigmaleader = 0, otherwise
** identical), made whenever the leader's connectivity changes; the driver's own headway is
** set again after each switch, since setType replaces the vehicle-specific type. What the
** switch does to EIDM's internal Wiener state is SUMO's business (not verified, spec 6.6).
** A site's ramp CHV keeps its CHV_RAMP type (IDM: SUMO's EIDM fails at lane ends, see
** sumo_scenarios/us101_site/vtypes.add.xml).
**
** A human of a vType of the user's ([vtypes], traffic.source = routes) keeps that vType:
** with model = sumo SUMO drives it entirely as the vType says (its car-following and
** lane-change models, its own tau; no headway draw, no lane freeze, no CHV type switch: a
** CHV of the user's only adds its V2V broadcast, and perceives as its vType does). With
** model = paper the paper's driver replaces its car-following only: its vType (length, ...)
** and its lane changing stay SUMO's (ours are frozen: the paper's driver has no lane
** changes; the user's network may need them, a lane that ends at a merge).
**
** [human] model = paper: the paper's delayed noisy IDM (human.h: 0.9 s dead time, TTC
** emergency braking, Wiener estimation errors) computed here and imposed through the shim
** like an automated vehicle's speed (speed mode 0), a point mass with no powertrain.
** At departure such a driver is switched to the scenario's type THV@paper or CHV@paper
** (THV / CHV with EIDM treaction 0; the tools read them as THV / CHV), when
** the scenario defines it (issue 15). The reason: SUMO 1.15 still runs a vehicle's own
** car-following model every step under setSpeed and only then overrides its speed, and
** MSCFModel_EIDM::finalizeSpeed calls MSCFModel::applyStartupDelay with the driver's
** elapsed EIDM reaction time (up to treaction = 0.9 s) after a halt, which asserts that
** the vehicle is still halted (veh->getSpeed() <= SUMO_const_haltingSpeed). The paper
** model drives off when its own law says so, so an EIDM type aborts the run at the first
** restart. Without a reaction time EIDM asserts nothing there; its speed is never used.
*/
#include "sim_int.h"

static int is_paper(const sim *s) {
    return s->cfg->human.model == CP_HUMAN_MODEL_PAPER;
}

int sim_human_depart(sim *s, veh *v) {
    if (is_paper(s)) {
        int rc = sv_take_control(s->sumo, v->id);
        if (rc == CP_OK) {
            /* the user's vType keeps its lane changing (the paper's driver has none: frozen
            ** lanes would leave it stuck where its lane ends, e.g. at a merge) */
            rc = v->own_type ? sv_own_lane_changes(s->sumo, v->id)
                             : sv_freeze_lanes(s->sumo, v->id);
        }
        const char *paper_type = v->kind == CP_KIND_CHV ? "CHV@paper" : "THV@paper";
        int exists = 0;
        if (rc == CP_OK && !v->ramp && !v->own_type) {
            rc = sv_type_exists(s->sumo, paper_type, &exists);
        }
        if (rc == CP_OK && exists) {
            rc = sv_set_type(s->sumo, v->id, paper_type);
        }
        cp_rng_seed(&v->human_rng, s->cfg->traffic.seed,
                    cp_rng_stream(CP_RNG_HUMAN, (uint64_t)(v - s->v)));
        cp_human_init(&v->human, &s->human, v->tau_s, s->cfg->run.step_s, 0.0, &v->human_rng);
        return rc;
    }
    v->exact = 0;
    if (v->own_type) {
        return CP_OK; /* SUMO drives the user's vType as it is (see the header) */
    }
    int rc = s->cfg->scenario.humans_change_lanes ? CP_OK : sv_freeze_lanes(s->sumo, v->id);
    if (rc == CP_OK) {
        rc = sv_set_tau(s->sumo, v->id, v->tau_s);
    }
    v->exact = 0;
    return rc;
}

/* The leader of v this tick (vehicle index), or -1. */
static int leader_of(const sim *s, const veh *v) {
    const sv_vehicle *me = &s->snap[v->snap];
    if (!me->has_leader) {
        return -1;
    }
    int li = sim_index(s, me->leader);
    return li >= 0 && s->v[li].snap >= 0 ? li : -1;
}

int sim_human_tick(sim *s, veh *v) {
    int li = leader_of(s, v);
    int exact = v->kind == CP_KIND_CHV && li >= 0 && s->v[li].connected;
    if (!is_paper(s)) {
        if (v->kind != CP_KIND_CHV || v->ramp || v->own_type || exact == v->exact) {
            return CP_OK;
        }
        v->exact = exact;
        int rc = sv_set_type(s->sumo, v->id, exact ? "CHV_EXACT" : "CHV");
        return rc == CP_OK ? sv_set_tau(s->sumo, v->id, v->tau_s) : rc;
    }
    const sv_vehicle *me = &s->snap[v->snap];
    cp_human_input in = {.has_leader = li >= 0, .exact = exact};
    if (li >= 0) {
        in.gap_m = me->gap_m;
        in.v_lead_mps = s->snap[s->v[li].snap].v_mps;
    }
    double dt = s->cfg->run.step_s;
    double a = cp_human_step(&s->human, &v->human, &in, me->v_mps, &v->human_rng, dt, NULL);
    v->v_cmd_mps = cp_human_next_speed(me->v_mps, a, dt);
    v->send = 1;
    return CP_OK;
}
