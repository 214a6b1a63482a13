/*
** summary.c: summary.json's object from the configuration and a run's result (ctl.h):
** `cavplatoon run` writes it, cp_controller_summary_json hands it to API clients.
*/
#include <jansson.h>

#include "ctl.h"
#include "field.h"
#include "fleet.h"
#include "lanechange.h"

/* The functionality the automated vehicles have: none of ours under cav.controller =
** sumo-cacc. */
static const char *functionality_name(const cp_config *c) {
    return c->cav.controller == CP_CONTROLLER_SUMO_CACC
               ? "n/a"
               : cp_functionality_names[c->cav.functionality];
}

json_t *cp_summary_json(const cp_config *c, const cp_run_result *r, int interrupted) {
    json_t *j = json_object();
    /* an interrupted run is kept, marked so: its FCD and summary cover the time it ran */
    json_object_set_new(j, "status", json_string(interrupted ? "interrupted" : "complete"));
    json_object_set_new(j, "seed", json_integer((json_int_t)c->traffic.seed));
    json_object_set_new(j, "sumo_seed", json_integer((json_int_t)r->sumo_seed));
    json_object_set_new(j, "sumo_version", json_string(r->sumo_version));
    /* who drives the automated vehicles: ours (with the [cav] functionality), or SUMO's own
    ** CACC car-following model with no controller of ours, where no functionality of ours
    ** applies (it is "n/a", whatever cav.functionality says) */
    json_object_set_new(j, "controller", json_string(cp_controller_names[c->cav.controller]));
    json_object_set_new(j, "functionality", json_string(functionality_name(c)));
    json_object_set_new(j, "cv_share", json_real(c->traffic.cav_share + c->traffic.chv_share));
    json_object_set_new(j, "cav_share", json_real(c->traffic.cav_share));
    json_object_set_new(j, "chv_share", json_real(c->traffic.chv_share));
    json_object_set_new(j, "human_model", json_string(cp_human_model_names[c->human.model]));
    json_object_set_new(j, "vehicles", json_integer(r->vehicles));
    json_t *by = json_object();
    json_object_set_new(by, "lane_leaders", json_integer(r->n_leaders));
    json_object_set_new(by, "automated", json_integer(r->n_auto));
    json_object_set_new(by, "chv", json_integer(r->n_chv));
    json_object_set_new(by, "thv", json_integer(r->n_thv));
    json_object_set_new(j, "vehicles_by_kind", by);
    /* issue 18: each role (THV, CHV, AV, CAV, CAVu, CAVu-LC), lane leaders left out; with
    ** [vtypes] several automated functionalities may drive in one run, "functionality"
    ** above being the one drawn ones get */
    json_t *roles = json_object();
    for (int k = 0; k < CP_ROLE_COUNT; k++) {
        json_object_set_new(roles, cp_role_names[k], json_integer(r->n_role[k]));
    }
    json_object_set_new(j, "vehicles_by_role", roles);
    json_t *vt = json_object(); /* the [vtypes] mapping as configured, {} without one */
    for (int k = 0; k < c->vtypes.n; k++) {
        json_object_set_new(vt, c->vtypes.e[k].id,
                            json_string(cp_role_names[c->vtypes.e[k].role]));
    }
    json_object_set_new(j, "vtypes", vt);
    json_object_set_new(j, "collisions", json_integer(r->collisions));
    json_object_set_new(j, "insertion_refused", json_integer(r->insertion_refused));
    json_object_set_new(j, "steps", json_integer(r->steps));
    json_object_set_new(j, "sim_time_s", json_real(r->sim_time_s));
    json_object_set_new(j, "speed_tracking_max_error_mps",
                        json_real(r->speed_tracking_max_error_mps));
    json_t *ms = json_object();
    for (int m = 0; m < 3; m++) {
        json_object_set_new(ms, cp_ctrl_names[m], json_real(r->mode_share[m]));
    }
    json_object_set_new(j, "mode_share", ms);
    json_t *lp = json_object();
    json_object_set_new(lp, "source",
                        json_string(cp_leader_source_names[c->scenario.leader_source]));
    if (c->scenario.leader_source == CP_LEADER_NGSIM) {
        json_t *share = json_array();
        for (int l = 0; l < c->scenario.lanes && l < 16; l++) {
            json_array_append_new(share, json_real(r->ngsim_share[l]));
        }
        json_object_set_new(lp, "ngsim_share", share);
    }
    if (c->scenario.leader_source == CP_LEADER_FIELD) {
        /* each lane's probe (field.h): start in the field, re-entries, tracking error */
        json_t *lanes = json_array();
        for (int l = 0; l < c->scenario.lanes && l < 16; l++) {
            const cp_field_lane_info *fi = &r->field[l];
            json_t *o = json_object();
            json_object_set_new(o, "t0_s", json_real(fi->t0_s));
            json_object_set_new(o, "x0_m", json_real(fi->x0_m));
            json_object_set_new(o, "wraps", json_integer(fi->wraps));
            json_object_set_new(o, "rms_err_mps", json_real(fi->rms_err_mps));
            json_array_append_new(lanes, o);
        }
        json_object_set_new(lp, "field", lanes);
    }
    json_object_set_new(j, "leader_profiles", lp);
    if (r->details != NULL) {
        json_object_update(j, r->details);
    }
    /* last, so that a comparison of two runs can drop one line */
    json_object_set_new(j, "wall_time_s", json_real(r->wall_time_s));
    return j;
}

