/*
** sim_vtypes.c: the roles of route-file vehicles (traffic.source = routes, [vtypes]).
**
** The run never guesses what a user's vehicle is: every vType a vehicle enters with must be
** mapped in [vtypes] or be one of our own (fleet.h cp_fleet_entry), else the run stops with
** exit 2 naming the vType. An error, not a warning: a warning scrolls by in a run of an hour
** (or in one of a sweep's hundreds), and the run's results would silently describe other
** vehicles than the user meant (the tester's run in issue 18 turned 10 of the user's cars
** into the project's CHV type unasked). Mapping is one line (car = THV keeps them humans
** that SUMO drives as their vType says).
**
** Before the first step the mapping is checked against the vTypes SUMO has read: a mapped id
** the scenario lacks is a misspelling (exit 2 at its config line). An unmapped vType is only
** an error when a vehicle of it enters: SUMO's list of vTypes also holds the ids of
** vTypeDistributions (whose vehicles enter with a member's vType, the id to map) and vTypes
** no vehicle uses, neither of which needs a role.
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_int.h"

/* SUMO's built-in vTypes: always there, used only by vehicles without a type (those then
** fail at entry, naming DEFAULT_VEHTYPE, unless it is mapped). */
static int sumo_default(const char *type) {
    return strncmp(type, "DEFAULT_", 8) == 0;
}

/* "the scenario's vTypes: a, b, c" (SUMO's DEFAULT_* left out), cut to fit cap. */
static void list_types(const char (*ids)[CP_ID_MAX], size_t n, char *buf, size_t cap) {
    size_t used = 0;
    int k = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < n && used + 1 < cap; i++) {
        if (sumo_default(ids[i])) {
            continue;
        }
        int w = snprintf(buf + used, cap - used, "%s%s", k++ ? ", " : "", ids[i]);
        used += w > 0 ? (size_t)w : 0;
    }
    if (k == 0) {
        snprintf(buf, cap, "none but SUMO's DEFAULT_*");
    }
}

int sim_has_vtype(const sim *s, const char *type) {
    if (s->vtype_ids == NULL) {
        return 1; /* the client did not tell: as if every type were there */
    }
    for (size_t k = 0; k < s->n_vtypes; k++) {
        if (strcmp(s->vtype_ids[k], type) == 0) {
            return 1;
        }
    }
    return 0;
}

int sim_vtypes_check(sim *s, const char (*ids)[CP_ID_MAX], size_t n, cp_diag *d) {
    const cp_vtypes *m = &s->cfg->vtypes;
    /* kept for sim_has_vtype: the scenario's vTypes before the first step (a route file's
    ** vType read later, beyond --route-steps, is not in it: define vTypes first) */
    free(s->vtype_ids);
    s->vtype_ids = calloc(n > 0 ? n : 1, sizeof *s->vtype_ids);
    if (s->vtype_ids == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    memcpy(s->vtype_ids, ids, n * sizeof *ids);
    s->n_vtypes = n;
    for (int i = 0; i < m->n; i++) {
        const cp_vtype_entry *e = &m->e[i];
        int found = 0;
        for (size_t k = 0; k < n && !found; k++) {
            found = strcmp(ids[k], e->id) == 0;
        }
        if (!found) {
            char have[400];
            list_types(ids, n, have, sizeof have);
            return cp_diag_set(d, CP_EINVAL, e->line > 0 ? m->file : NULL, e->line,
                               "%s[vtypes] %s = %s: the scenario has no vType '%s' (it has: "
                               "%s; a route file's vType is read with its vehicles, so one "
                               "defined after vehicles departing later than SUMO's "
                               "--route-steps is not seen yet: define vTypes first)",
                               e->line > 0 ? "" : "--set ", e->id, cp_role_names[e->role],
                               e->id, have);
        }
    }
    if (s->cfg->cav.controller == CP_CONTROLLER_SUMO_CACC) {
        int found = 0;
        for (size_t k = 0; k < n && !found; k++) {
            found = strcmp(ids[k], "SUMO_CACC") == 0;
        }
        if (!found) {
            return cp_diag_set(d, CP_EINVAL, NULL, 0, "cav.controller = sumo-cacc hands the "
                               "automated vehicles to the project's vType SUMO_CACC, which "
                               "the scenario lacks (add sumo_scenarios/us101/vtypes.add.xml "
                               "to its additional files)");
        }
    }
    return CP_OK;
}

int sim_vtypes_entry(sim *s, veh *v, const char *type, double u, double t_s, cp_diag *d) {
    const cp_config *c = s->cfg;
    cp_entry e;
    if (cp_fleet_entry(&c->vtypes, type, u, c->traffic.cav_share, c->traffic.chv_share,
                       c->cav.functionality, &e) != CP_OK) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "vehicle '%s' (t = %.1f s) has vType '%s', which is not mapped in "
                           "[vtypes] and not one of ours: add '%s = THV' (humans SUMO drives "
                           "as the vType says), '%s = draw' (roles drawn with the shares) or "
                           "an automated role (AV, CAV, CAVu, CAVu-LC) to the "
                           "configuration's [vtypes]",
                           v->id, t_s - c->run.step_s, type, type, type);
    }
    v->kind = e.kind;
    v->func = e.func;
    v->own_type = e.own_type;
    v->ramp = e.ramp;
    if (!v->own_type) {
        /* One of our vType names: its rules switch to the project's types (the role's, and
        ** CHV_EXACT for a CHV under model = sumo). A route file may define a vType of that
        ** name without loading ours: then the vehicle keeps its vType, as a user's would. */
        const char *need = v->kind == CP_KIND_AUTO ? cp_functionality_names[v->func]
                           : v->kind == CP_KIND_CHV ? (v->ramp ? "CHV_RAMP" : "CHV")
                                                    : NULL;
        const char *exact = v->kind == CP_KIND_CHV && !v->ramp &&
                                    c->human.model == CP_HUMAN_MODEL_SUMO
                                ? "CHV_EXACT"
                                : NULL;
        for (int k = 0; k < 2 && !v->own_type; k++) {
            const char *t = k == 0 ? need : exact;
            v->own_type = t != NULL && !sim_has_vtype(s, t);
        }
    }
    return CP_OK;
}

int sim_vtypes_policy(sim *s, veh *v, double tau_s, double min_gap_m, cp_diag *d) {
    if (!v->own_type || v->kind == CP_KIND_AUTO) {
        return CP_OK;
    }
    /* a human of the user's vType, driven by SUMO: its spacing policy is its vType's own
    ** (tau, minGap, as the client read them from SUMO), for the spacing error of the
    ** metrics (metrics.h) */
    if (!isfinite(tau_s) || !isfinite(min_gap_m)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "vehicle '%s': its vType's tau or minGap "
                           "is not a number", v->id);
    }
    if (s->cfg->human.model == CP_HUMAN_MODEL_SUMO) {
        v->tau_s = tau_s;
        cp_metrics_vehicle_init(&v->metrics, v->kind, v->tau_s, min_gap_m);
    }
    return CP_OK;
}
