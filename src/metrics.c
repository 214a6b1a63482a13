/* metrics.c: per-vehicle metric accumulators and their aggregation (see metrics.h). */
#include "metrics.h"

#include <math.h>

#include "cp_csv.h"
#include "modes.h"

cp_metrics_params cp_metrics_defaults(void) {
    cp_metrics_params p = {.warmup_s = 0.0};
    return p;
}

int cp_metrics_check(const cp_metrics_params *p, cp_diag *d) {
    if (!(p->warmup_s >= 0.0 && p->warmup_s <= 1e6)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "metrics.warmup_s = %g is outside [0, 1e6]", p->warmup_s);
    }
    return CP_OK;
}

void cp_metrics_vehicle_init(cp_metrics_vehicle *m, cp_kind kind, double th_s,
                             double r_m) {
    m->kind = kind;
    m->th_s = th_s;
    m->r_m = r_m;
    m->ticks = 0;
    m->coop_ticks = 0;
    m->time_s = 0.0;
    m->sum_a2_m2ps4 = 0.0;
    m->min_v_mps = INFINITY;
    m->max_unsafe_m = 0.0;
    m->fuel_l = 0.0;
    m->distance_m = 0.0;
}

/* Length of one ballistic step (spec 0): x += v dt + a dt^2 / 2 while v stays >= 0; a
** vehicle that would reverse stops after v^2 / (2 |a|). */
static double step_length_m(double v_mps, double a_mps2, double dt_s) {
    if (v_mps + a_mps2 * dt_s < 0.0) {
        return a_mps2 < 0.0 ? v_mps * v_mps / (-2.0 * a_mps2) : 0.0;
    }
    return v_mps * dt_s + 0.5 * a_mps2 * dt_s * dt_s;
}

void cp_metrics_vehicle_update(cp_metrics_vehicle *m, const cp_metrics_params *p,
                               const cp_fuel_params *fp, const cp_metrics_sample *s,
                               double dt_s) {
    if (s->t_s < p->warmup_s) {
        return;
    }
    m->ticks++;
    if (s->ctrl == CP_CTRL_CACC || s->ctrl == CP_CTRL_CACCU) {
        m->coop_ticks++;
    }
    m->time_s += dt_s;
    m->sum_a2_m2ps4 += s->a_mps2 * s->a_mps2;
    if (s->v_mps < m->min_v_mps) {
        m->min_v_mps = s->v_mps;
    }
    if (s->has_leader) {
        double unsafe_m = -(s->gap_m - m->r_m - m->th_s * s->v_mps);
        if (unsafe_m > m->max_unsafe_m) {
            m->max_unsafe_m = unsafe_m;
        }
    }
    m->fuel_l += cp_fuel_rate_l_per_s(fp, s->v_mps, s->a_mps2) * dt_s;
    m->distance_m += step_length_m(s->v_mps, s->a_mps2, dt_s);
}

/* 100 L/km of fuel per 100 km: fuel [L] / (distance [m] / 1000 [m/km]) * 100. */
static double per_100km(double fuel_l, double distance_m) {
    if (!(distance_m >= CP_METRICS_MIN_DISTANCE_M)) {
        return NAN;
    }
    return 100.0 * fuel_l / (distance_m / 1000.0);
}

void cp_metrics_vehicle_values(const cp_metrics_vehicle *m, cp_metrics_values *out) {
    if (m->ticks == 0) {
        *out = (cp_metrics_values){.vehicles = 0,
                                   .platooning_utilization = NAN,
                                   .max_unsafe_spacing_error_m = NAN,
                                   .accel_rms_mps2 = NAN,
                                   .min_speed_mps = NAN,
                                   .fuel_l = NAN,
                                   .fuel_l_per_100km = NAN,
                                   .distance_m = NAN};
        return;
    }
    out->vehicles = 1;
    out->platooning_utilization = (double)m->coop_ticks / (double)m->ticks;
    out->max_unsafe_spacing_error_m = m->max_unsafe_m;
    out->accel_rms_mps2 = sqrt(m->sum_a2_m2ps4 / (double)m->ticks);
    out->min_speed_mps = m->min_v_mps;
    out->fuel_l = m->fuel_l;
    out->fuel_l_per_100km = per_100km(m->fuel_l, m->distance_m);
    out->distance_m = m->distance_m;
}

/* Running sums of one set. */
typedef struct group_sums {
    int n;
    long ticks, coop_ticks;
    double unsafe_m, rms_mps2, min_v_mps, fuel_l, distance_m;
    int n_per_100km;
    double per_100km;
} group_sums;

static void group_add(group_sums *g, const cp_metrics_vehicle *m) {
    cp_metrics_values v;
    cp_metrics_vehicle_values(m, &v);
    g->n++;
    g->ticks += m->ticks;
    g->coop_ticks += m->coop_ticks;
    g->unsafe_m += v.max_unsafe_spacing_error_m;
    g->rms_mps2 += v.accel_rms_mps2;
    g->min_v_mps += v.min_speed_mps;
    g->fuel_l += v.fuel_l;
    g->distance_m += v.distance_m;
    if (!isnan(v.fuel_l_per_100km)) {
        g->n_per_100km++;
        g->per_100km += v.fuel_l_per_100km;
    }
}

static void group_finish(const group_sums *g, cp_metrics_values *out) {
    out->vehicles = g->n;
    if (g->n == 0) {
        out->platooning_utilization = NAN;
        out->max_unsafe_spacing_error_m = NAN;
        out->accel_rms_mps2 = NAN;
        out->min_speed_mps = NAN;
        out->fuel_l = NAN;
        out->fuel_l_per_100km = NAN;
        out->distance_m = NAN;
        return;
    }
    double n = (double)g->n;
    /* pooled over vehicle time (spec 8's formula), not a mean of per-vehicle shares */
    out->platooning_utilization = (double)g->coop_ticks / (double)g->ticks;
    out->max_unsafe_spacing_error_m = g->unsafe_m / n;
    out->accel_rms_mps2 = g->rms_mps2 / n;
    out->min_speed_mps = g->min_v_mps / n;
    out->fuel_l = g->fuel_l / n;
    out->distance_m = g->distance_m / n;
    out->fuel_l_per_100km = g->n_per_100km > 0 ? g->per_100km / g->n_per_100km : NAN;
}

void cp_metrics_aggregate(cp_metrics_summary *out, const cp_metrics_vehicle *v, int n) {
    group_sums cav = {0}, all = {0};
    for (int i = 0; i < n; i++) {
        if (v[i].kind == CP_KIND_LEAD || v[i].ticks == 0) {
            continue;
        }
        group_add(&all, &v[i]);
        if (v[i].kind == CP_KIND_AUTO) {
            group_add(&cav, &v[i]);
        }
    }
    group_finish(&cav, &out->cav);
    group_finish(&all, &out->all);
}

const char *cp_metrics_kind_name(cp_kind kind) {
    switch (kind) {
    case CP_KIND_THV:
        return "thv";
    case CP_KIND_CHV:
        return "chv";
    case CP_KIND_AUTO:
        return "automated";
    case CP_KIND_LEAD:
        return "lead";
    case CP_KIND_NONE:
        break;
    }
    return "unknown";
}

/* Writes ",x" with enough digits to round-trip, or "," alone for NAN. */
static void put_num(FILE *f, double x) {
    if (isnan(x)) {
        fputc(',', f);
    } else {
        fprintf(f, ",%.10g", x);
    }
}

int cp_metrics_write_csv(FILE *f, const cp_metrics_vehicle *v, int n,
                         const char *const *ids, const char *const *roles, cp_diag *d) {
    fprintf(f, "id,kind,time_s,platooning_utilization,max_unsafe_spacing_error_m,"
               "accel_rms_mps2,min_speed_mps,fuel_l,distance_m,fuel_l_per_100km,role\n");
    for (int i = 0; i < n; i++) {
        cp_metrics_values x;
        cp_metrics_vehicle_values(&v[i], &x);
        if (ids != NULL) {
            cp_csv_field(f, ids[i]); /* quoted if a user's id holds a comma */
        } else {
            fprintf(f, "%d", i);
        }
        fprintf(f, ",%s", cp_metrics_kind_name(v[i].kind));
        put_num(f, v[i].time_s);
        put_num(f, x.platooning_utilization);
        put_num(f, x.max_unsafe_spacing_error_m);
        put_num(f, x.accel_rms_mps2);
        put_num(f, x.min_speed_mps);
        put_num(f, x.fuel_l);
        put_num(f, x.distance_m);
        put_num(f, x.fuel_l_per_100km);
        fprintf(f, ",%s\n", roles != NULL ? roles[i] : "");
    }
    if (ferror(f)) {
        return cp_diag_set(d, CP_EIO, NULL, 0, "cannot write the per-vehicle CSV");
    }
    return CP_OK;
}

/* A JSON number, or null for NAN (JSON has no NaN). */
static json_t *num_or_null(double x) {
    return isnan(x) ? json_null() : json_real(x);
}

json_t *cp_metrics_values_json(const cp_metrics_values *v) {
    json_t *o = json_object();
    if (o == NULL) {
        return NULL;
    }
    int bad = json_object_set_new(o, "vehicles", json_integer(v->vehicles));
    bad |= json_object_set_new(o, "platooning_utilization",
                               num_or_null(v->platooning_utilization));
    bad |= json_object_set_new(o, "max_unsafe_spacing_error_m",
                               num_or_null(v->max_unsafe_spacing_error_m));
    bad |= json_object_set_new(o, "accel_rms_mps2", num_or_null(v->accel_rms_mps2));
    bad |= json_object_set_new(o, "min_speed_mps", num_or_null(v->min_speed_mps));
    bad |= json_object_set_new(o, "fuel_l", num_or_null(v->fuel_l));
    bad |= json_object_set_new(o, "fuel_l_per_100km", num_or_null(v->fuel_l_per_100km));
    bad |= json_object_set_new(o, "distance_m", num_or_null(v->distance_m));
    if (bad != 0) {
        json_decref(o);
        return NULL;
    }
    return o;
}

int cp_metrics_to_json(const cp_metrics_summary *s, const cp_metrics_params *p,
                       json_t *parent) {
    json_t *m = json_object();
    json_t *cav = cp_metrics_values_json(&s->cav);
    json_t *all = cp_metrics_values_json(&s->all);
    if (m == NULL || cav == NULL || all == NULL) {
        goto fail;
    }
    if (json_object_set_new(m, "warmup_s", json_real(p->warmup_s)) != 0) {
        goto fail;
    }
    /* json_object_set_new takes the reference even when it fails */
    int bad = json_object_set_new(m, "cav", cav);
    bad |= json_object_set_new(m, "all", all);
    if (bad != 0) {
        json_decref(m);
        return CP_ENOMEM;
    }
    if (json_object_set_new(parent, "metrics", m) != 0) {
        return CP_ENOMEM;
    }
    return CP_OK;
fail:
    json_decref(cav);
    json_decref(all);
    json_decref(m);
    return CP_ENOMEM;
}
