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
#include <stdio.h>

#include "sim_int.h"

static int is_paper(const sim *s) {
    return s->cfg->human.model == CP_HUMAN_MODEL_PAPER;
}

int sim_human_depart(sim *s, veh *v) {
    cp_command *cmd = &v->cmd;
    if (is_paper(s)) {
        /* the user's vType keeps its lane changing (the paper's driver has none: frozen
        ** lanes would leave it stuck where its lane ends, e.g. at a merge) */
        cmd->flags |= CP_CMD_TAKE_CONTROL |
                      (v->own_type ? CP_CMD_OWN_LANE_CHANGES : CP_CMD_FREEZE_LANES);
        if (!v->ramp && !v->own_type) {
            /* THV@paper / CHV@paper where the scenario defines them (the client checks) */
            cmd->flags |= CP_CMD_TYPE | CP_CMD_TYPE_IF_DEFINED;
            snprintf(cmd->type, sizeof cmd->type, "%s",
                     v->kind == CP_KIND_CHV ? "CHV@paper" : "THV@paper");
        }
        cp_rng_seed(&v->human_rng, s->cfg->traffic.seed,
                    cp_rng_stream(CP_RNG_HUMAN, (uint64_t)(v - s->v)));
        cp_human_init(&v->human, &s->human, v->tau_s, s->cfg->run.step_s, 0.0, &v->human_rng);
        return CP_OK;
    }
    v->exact = 0;
    if (v->own_type) {
        return CP_OK; /* SUMO drives the user's vType as it is (see the header) */
    }
    if (!s->cfg->scenario.humans_change_lanes) {
        cmd->flags |= CP_CMD_FREEZE_LANES;
    }
    cmd->flags |= CP_CMD_TAU;
    cmd->tau_s = v->tau_s;
    return CP_OK;
}

/* The leader of v this tick (vehicle index), or -1. */
static int leader_of(const sim *s, const veh *v) {
    const cp_vehicle_state_h *me = &s->snap[v->snap];
    if (!me->has_leader) {
        return -1;
    }
    int li = me->leader_handle;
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
        /* the driver's own headway again after the switch (setType replaces it) */
        v->cmd.flags |= CP_CMD_TYPE | CP_CMD_TAU;
        snprintf(v->cmd.type, sizeof v->cmd.type, "%s", exact ? "CHV_EXACT" : "CHV");
        v->cmd.tau_s = v->tau_s;
        return CP_OK;
    }
    const cp_vehicle_state_h *me = &s->snap[v->snap];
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
