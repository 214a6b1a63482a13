/*
** sim_report.c: what a run reports at its end (or when interrupted): the "svis", collision,
** teleport, lane-change, platoon-size, "metrics" and "string" objects of summary.json, and
** the per-vehicle CSV (vehicles.csv). The loop (sim.c) only counts; this file formats.
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rundir.h"
#include "sim_int.h"

static json_t *summary_of(cp_svis_samples *smp) {
    cp_svis_summary sum = cp_svis_samples_summary(smp);
    json_t *j = json_object();
    json_object_set_new(j, "identifications", json_integer(sum.n));
    json_object_set_new(j, "mean_s", isnan(sum.mean_s) ? json_null() : json_real(sum.mean_s));
    json_object_set_new(j, "median_s",
                        isnan(sum.median_s) ? json_null() : json_real(sum.median_s));
    json_object_set_new(j, "p90_s", isnan(sum.p90_s) ? json_null() : json_real(sum.p90_s));
    return j;
}

/* For a prescribed string (traffic.pattern) on one lane: per follower, front to back, the
** maximum unsafe spacing error and the speed amplification, the follower's speed dip
** (initial speed minus minimum speed) over the lane leader's. */
static json_t *string_report(const sim *s) {
    json_t *arr = json_array();
    int lanes = s->cfg->scenario.lanes;
    for (int l = 0; l < lanes; l++) {
        const veh *lead = &s->v[l];
        cp_metrics_values lv;
        cp_metrics_vehicle_values(&lead->metrics, &lv);
        double v0 = cp_profile_speed(&s->profiles[l], 0.0);
        double lead_dip = v0 - lv.min_speed_mps;
        int pos = 0;
        for (int i = lanes + l; i < s->nv; i += lanes) {
            const veh *v = &s->v[i];
            if (v->kind == CP_KIND_NONE) {
                continue;
            }
            cp_metrics_values mv;
            cp_metrics_vehicle_values(&v->metrics, &mv);
            json_t *o = json_object();
            json_object_set_new(o, "id", json_string(v->id));
            json_object_set_new(o, "lane", json_integer(l));
            json_object_set_new(o, "position", json_integer(++pos));
            json_object_set_new(o, "kind", json_string(cp_metrics_kind_name(v->kind)));
            json_object_set_new(o, "platooning_utilization",
                                json_real(v->kind == CP_KIND_AUTO
                                              ? mv.platooning_utilization : 0.0));
            json_object_set_new(o, "max_unsafe_spacing_error_m",
                                json_real(mv.max_unsafe_spacing_error_m));
            json_object_set_new(o, "min_speed_mps", json_real(mv.min_speed_mps));
            json_object_set_new(o, "speed_amplification",
                                lead_dip > 0 ? json_real((v0 - mv.min_speed_mps) / lead_dip)
                                             : json_null());
            json_array_append_new(arr, o);
        }
    }
    return arr;
}

/* Lane changes of the automated vehicles and the platoon-size distribution (CACC time of
** automated vehicles by the size of the platoon they drive in, lead vehicle included). */
static json_t *lane_change_report(const sim *s) {
    long changes = 0, requests = 0, unsafe = 0;
    int n_auto = 0;
    double veh_time_s = 0.0;
    for (int i = 0; i < s->nv; i++) {
        const veh *v = &s->v[i];
        if (v->kind != CP_KIND_AUTO) {
            continue;
        }
        n_auto++;
        changes += v->lane_changes;
        requests += v->lc_requests;
        unsafe += v->lc_unsafe_ticks;
        veh_time_s += v->metrics.time_s;
    }
    json_t *j = json_object();
    json_object_set_new(j, "total", json_integer(changes));
    json_object_set_new(j, "requests", json_integer(requests));
    json_object_set_new(j, "waited_unsafe_s", json_real(unsafe * s->cfg->run.step_s));
    json_object_set_new(j, "per_cav", json_real(n_auto ? (double)changes / n_auto : 0.0));
    json_object_set_new(j, "per_vehicle_hour",
                        json_real(veh_time_s > 0 ? changes / (veh_time_s / 3600.0) : 0.0));
    /* issue 16: per adjacent lane that counts (it exists, the ego is not behind a leader
    ** classified CONNECTED), the time and events of the first criterion that blocked it
    ** (lane-side time: a vehicle with a lane on each side counts both) */
    json_t *blocked = json_object();
    for (int w = 0; w < CP_LC_WHY_COUNT; w++) {
        json_t *b = json_object();
        json_object_set_new(b, "s", json_real(s->lc_why_ticks[w] * s->cfg->run.step_s));
        json_object_set_new(b, "events", json_integer(s->lc_why_events[w]));
        json_object_set_new(blocked, cp_lc_why_names[w], b);
    }
    json_object_set_new(j, "blocked", blocked);
    json_object_set_new(j, "joined", json_integer(s->lc_joined));
    json_object_set_new(j, "joined_platooning_s", json_real(s->lc_joined_s));
    /* [lc] strategy align / cooperative (issue 16): the extra manoeuvres */
    double dt = s->cfg->run.step_s;
    json_t *al = json_object();
    json_object_set_new(al, "strategy", json_string(cp_lc_strategy_names[s->cfg->lc.strategy]));
    json_object_set_new(al, "manoeuvres", json_integer(s->lc_align_events));
    json_object_set_new(al, "s", json_real(s->lc_align_ticks * dt));
    json_object_set_new(al, "changes_after", json_integer(s->lc_align_changes));
    json_object_set_new(al, "yield_requests", json_integer(s->lc_yield_events));
    json_object_set_new(al, "yield_s", json_real(s->lc_yield_ticks * dt));
    json_object_set_new(j, "align", al);
    double total = 0.0;
    for (int k = 2; k <= SIM_MAX_PLATOON; k++) {
        total += s->platoon_time[k];
    }
    json_t *dist = json_object();
    for (int k = 2; k <= SIM_MAX_PLATOON; k++) {
        if (s->platoon_time[k] > 0) {
            char key[16];
            snprintf(key, sizeof key, k == SIM_MAX_PLATOON ? "%d+" : "%d", k);
            json_object_set_new(dist, key, json_real(s->platoon_time[k] / total));
        }
    }
    json_t *out = json_object();
    json_object_set_new(out, "lane_changes", j);
    json_object_set_new(out, "platoon_size_share", dist);
    return out;
}

/* The safety layer's take-overs ([acc] safety, safety.h): in total and per automated
** vehicle that it acted on, so a study sees where results leave the paper's pure laws. */
static json_t *safety_report(const sim *s) {
    long activations = 0;
    int vehicles = 0;
    double active_s = 0.0, max_s = 0.0;
    json_t *per = json_array(); /* an array: the sweep tables skip arrays */
    for (int i = 0; i < s->nv; i++) {
        const veh *v = &s->v[i];
        const cp_safety_state *st = &v->planner.safety;
        if (v->kind != CP_KIND_AUTO || !v->started || st->activations == 0) {
            continue;
        }
        vehicles++;
        activations += st->activations;
        active_s += st->active_s;
        max_s = st->active_s > max_s ? st->active_s : max_s;
        json_t *o = json_object();
        json_object_set_new(o, "id", json_string(v->id));
        json_object_set_new(o, "activations", json_integer(st->activations));
        json_object_set_new(o, "active_s", json_real(st->active_s));
        json_array_append_new(per, o);
    }
    json_t *j = json_object();
    json_object_set_new(j, "mode", json_string(cp_safety_names[s->cfg->acc.safety.mode]));
    json_object_set_new(j, "activations", json_integer(activations));
    json_object_set_new(j, "active_s", json_real(active_s));
    json_object_set_new(j, "vehicles", json_integer(vehicles));
    json_object_set_new(j, "max_active_s_per_vehicle", json_real(max_s));
    json_object_set_new(j, "per_vehicle", per);
    return j;
}

/* metrics.by_role: the metrics of each role's vehicles (every role, 0 vehicles and nulls
** when it has none, so that a sweep's tables have the same columns in every run). The
** platooning utilisation of a human role is null: no automated control to utilise. */
static int role_report(const sim *s, cp_metrics_vehicle *scratch, json_t *metrics) {
    json_t *by = json_object();
    if (by == NULL) {
        return CP_ENOMEM;
    }
    for (int r = 0; r < CP_ROLE_COUNT; r++) {
        int n = 0;
        for (int i = 0; i < s->nv; i++) {
            if (cp_role_of(s->v[i].kind, s->v[i].func) == r) {
                scratch[n++] = s->v[i].metrics;
            }
        }
        cp_metrics_summary ms;
        cp_metrics_aggregate(&ms, scratch, n);
        if (r == CP_ROLE_THV || r == CP_ROLE_CHV) {
            ms.all.platooning_utilization = NAN;
        }
        json_t *o = cp_metrics_values_json(&ms.all);
        if (o == NULL || json_object_set_new(by, cp_role_names[r], o) != 0) {
            json_decref(by);
            return CP_ENOMEM;
        }
    }
    return json_object_set_new(metrics, "by_role", by) == 0 ? CP_OK : CP_ENOMEM;
}

/* The run's "svis" and "metrics" objects, and the per-vehicle CSV. */
int sim_report(sim *s, cp_diag *d) {
    json_t *j = json_object();
    json_t *sv = json_object();
    cp_svis_stats *st = &s->svis_stats;
    long ids = 0, verdicts = 0;
    for (int r = 0; r < SIM_ROLES; r++) {
        ids += st->identified[r];
        verdicts += st->verdicts[r];
    }
    double er, ur;
    cp_svis_stats_rates(st, -1, &er, &ur);
    json_object_set_new(sv, "mode", json_string(cp_svis_mode_names[s->cfg->svis.mode]));
    json_object_set_new(sv, "verdicts", json_integer(verdicts));
    json_object_set_new(sv, "identifications", json_integer(ids));
    json_object_set_new(sv, "front", summary_of(&st->time[CP_SVIS_ROLE_FRONT]));
    json_object_set_new(sv, "second", summary_of(&st->time[CP_SVIS_ROLE_SECOND]));
    long mis = 0, unusable = 0;
    for (int r = 0; r < SIM_ROLES; r++) {
        mis += st->misidentified[r];
        unusable += st->unusable[r];
    }
    json_object_set_new(sv, "misidentifications", json_integer(mis));
    json_object_set_new(sv, "misidentification_rate", json_real(er));
    json_object_set_new(sv, "unusable", json_integer(unusable));
    json_object_set_new(sv, "unusability_rate", json_real(ur));
    json_object_set_new(j, "svis", sv);
    if (s->cfg->run.profile) {
        static const char *const names[4] = {"sumo_step_s", "snapshot_s", "modules_s",
                                             "commands_s"};
        json_t *tm = json_object();
        for (int k = 0; k < 4; k++) {
            json_object_set_new(tm, names[k], json_real(s->timing_s[k]));
        }
        json_object_set_new(j, "timing", tm);
    }
    json_t *lc = lane_change_report(s);
    json_object_update(j, lc);
    json_decref(lc);
    json_object_set_new(j, "safety", safety_report(s));
    json_object_set_new(j, "collision_pairs", json_integer((json_int_t)json_array_size(s->collisions)));
    json_object_set_new(j, "collision_events", json_incref(s->collisions));
    json_object_set_new(j, "teleports", json_integer((json_int_t)json_array_size(s->teleports)));
    json_object_set_new(j, "teleport_events", json_incref(s->teleports));
    json_object_set_new(j, "removed_vehicles", json_incref(s->removals));

    cp_metrics_vehicle *mv = malloc((size_t)s->nv * sizeof *mv);
    const char **ids_v = malloc((size_t)s->nv * sizeof *ids_v);
    const char **roles_v = malloc((size_t)s->nv * sizeof *roles_v);
    if (mv == NULL || ids_v == NULL || roles_v == NULL) {
        free(mv);
        free(ids_v);
        free(roles_v);
        json_decref(j);
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    for (int i = 0; i < s->nv; i++) {
        mv[i] = s->v[i].metrics;
        ids_v[i] = s->v[i].id;
        int role = cp_role_of(s->v[i].kind, s->v[i].func);
        roles_v[i] = role >= 0 ? cp_role_names[role] : "LEAD";
    }
    cp_metrics_summary ms;
    cp_metrics_aggregate(&ms, mv, s->nv);
    int rc = cp_metrics_to_json(&ms, &s->metrics, j);
    if (rc == CP_OK && role_report(s, mv, json_object_get(j, "metrics")) != CP_OK) {
        rc = cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    if (rc == CP_OK) {
        /* mv was the scratch of role_report */
        for (int i = 0; i < s->nv; i++) {
            mv[i] = s->v[i].metrics;
        }
    }
    if (rc == CP_OK && strcmp(s->cfg->traffic.pattern, "random") != 0 &&
        s->cfg->traffic.source == CP_TRAFFIC_FLEET) {
        json_object_set_new(j, "string", string_report(s));
    }
    char path[CP_CFG_STR_MAX + 64];
    snprintf(path, sizeof path, "%s/vehicles.csv", s->opts->out_dir);
    int files = s->opts->out_dir != NULL; /* NULL: a client that wants no files */
    FILE *f = rc == CP_OK && files ? fopen(path, "w") : NULL;
    /* an output that cannot be written is a runtime failure (exit 1), not bad input */
    if (rc == CP_OK && files && f == NULL) {
        rc = cp_diag_set(d, CP_ERR, path, 0, "cannot write");
    } else if (rc == CP_OK && files) {
        int wrc = cp_metrics_write_csv(f, mv, s->nv, ids_v, roles_v, d);
        rc = cp_rundir_close(f, path, wrc == CP_OK ? d : NULL);
        if (wrc != CP_OK) {
            rc = cp_diag_set(d, CP_ERR, path, 0, "cannot write");
        }
    }
    free(mv);
    free(ids_v);
    free(roles_v);
    if (rc != CP_OK) {
        json_decref(j);
        return rc;
    }
    s->res->details = j;
    return CP_OK;
}
