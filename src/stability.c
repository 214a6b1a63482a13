/* stability.c: frequency response and platoon simulation of the planners (stability.h). */
#include "stability.h"

#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>

#include "cacc.h"
#include "planner.h"

const char *const cp_stab_case_names[] = {"acc", "cacc", "acc_behind_human",
                                          "caccu_behind_human", "human_ovm"};

cp_stab_params cp_stab_defaults(void) {
    cp_stab_params p = {.acc = cp_acc_defaults(), .pt = cp_pt_defaults(),
                        .caccu = cp_caccu_defaults(), .dt_s = 0.1, .ovm_s_st_m = 2.0,
                        .length_m = 5.0};
    return p;
}

int cp_stab_check(const cp_stab_params *p, cp_diag *d) {
    int rc = cp_acc_check(&p->acc, d);
    if (rc == CP_OK) {
        rc = cp_pt_check(&p->pt, p->dt_s, d);
    }
    if (rc == CP_OK) {
        rc = cp_caccu_check(&p->caccu, d);
    }
    if (rc != CP_OK) {
        return rc;
    }
    if (!(p->dt_s > 0.0 && p->dt_s <= 1.0) || !(p->ovm_s_st_m >= 0.0) ||
        !(p->length_m > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "stability parameters out of range");
    }
    return CP_OK;
}

/* The blocks of stability.h at one frequency, from the runtime's own coefficients. */
typedef struct blocks {
    double complex pw, vi, xq, ff, gam, hum, den, fb; /* P, I, Q, F, Gamma, H */
} blocks;

static blocks eval_blocks(const cp_stab_params *p, double w_rad_s) {
    cp_pt_state pt;
    cp_pt_init(&pt, &p->pt, p->dt_s, 0.0, 0.0);
    cp_cacc_state cacc;
    cp_cacc_init(&cacc, &p->acc, &p->pt, p->dt_s);
    cp_biquad g = cp_caccu_gamma_tustin(&p->caccu, p->dt_s);
    double dt = p->dt_s;
    double complex q = cexp(-I * w_rad_s * dt);
    double complex qd = cpow(q, 1 + pt.delay_steps);
    blocks b;
    b.pw = (1.0 - pt.phi) * qd / (1.0 - pt.phi * q);
    b.vi = dt * q / (1.0 - q);
    b.xq = q / (1.0 - q) * (dt * b.vi + 0.5 * dt * dt);
    b.ff = cacc.direct + (1.0 - cacc.direct) * (1.0 - cacc.psi) * q / (1.0 - cacc.psi * q);
    b.gam = (g.b0 + g.b1 * q + g.b2 * q * q) / (1.0 + g.a1 * q + g.a2 * q * q);
    double ak = p->caccu.alpha_per_s / p->caccu.t_ovm_s;
    double ab = p->caccu.alpha_per_s + p->caccu.beta_per_s;
    b.hum = (ak * b.xq + p->caccu.beta_per_s * b.vi) / (1.0 + ak * b.xq + ab * b.vi);
    const cp_acc_params *a = &p->acc;
    b.fb = a->kp_per_s2 * b.xq + a->kd_per_s * b.vi;
    b.den = 1.0 + b.pw * (a->kp_per_s2 * (b.xq + a->th_s * b.vi) +
                         a->kd_per_s * (b.vi + a->th_s));
    return b;
}

double cp_stab_gain(const cp_stab_params *p, cp_stab_case c, double w_rad_s) {
    blocks b = eval_blocks(p, w_rad_s);
    double complex g;
    switch (c) {
    case CP_STAB_ACC:
        g = b.pw * b.fb / b.den;
        break;
    case CP_STAB_CACC:
        g = b.pw * (b.fb + b.ff) / b.den;
        break;
    case CP_STAB_ACC_HUMAN:
        g = b.hum * b.pw * b.fb / b.den;
        break;
    case CP_STAB_CACCU_HUMAN:
        g = b.pw * (b.fb * b.hum + b.ff * b.gam) / b.den;
        break;
    case CP_STAB_HUMAN:
    default:
        g = b.hum;
        break;
    }
    return cabs(g);
}

typedef struct neg_gain_ctx {
    const cp_stab_params *p;
    cp_stab_case c;
} neg_gain_ctx;

/* Brent works on log w, where the grid is uniform. */
static double neg_gain(double log_w, void *user) {
    const neg_gain_ctx *x = user;
    return -cp_stab_gain(x->p, x->c, exp(log_w));
}

/* Refines an interior grid maximum; keeps the grid value if GSL declines the bracket. */
static void refine_peak(const cp_stab_params *p, cp_stab_case c, double lo, double mid,
                        double hi, cp_stab_peak *peak) {
    neg_gain_ctx x = {p, c};
    gsl_function fn = {.function = neg_gain, .params = &x};
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (m != NULL &&
        gsl_min_fminimizer_set(m, &fn, log(mid), log(lo), log(hi)) == GSL_SUCCESS) {
        for (int it = 0; it < 100; it++) {
            if (gsl_min_fminimizer_iterate(m) != GSL_SUCCESS) {
                break;
            }
            double a = gsl_min_fminimizer_x_lower(m), b = gsl_min_fminimizer_x_upper(m);
            if (gsl_min_test_interval(a, b, 1e-10, 0.0) == GSL_SUCCESS) {
                break;
            }
        }
        double w = exp(gsl_min_fminimizer_x_minimum(m));
        double g = cp_stab_gain(p, c, w);
        if (g >= peak->peak_gain) {
            peak->peak_gain = g;
            peak->peak_rad_s = w;
        }
    }
    gsl_min_fminimizer_free(m);
    gsl_set_error_handler(old);
}

void cp_stab_sweep(const cp_stab_params *p, cp_stab_case c, double w_lo, double w_hi, int n,
                   double *w_out, double *gain_out, cp_stab_peak *peak) {
    double step = log(w_hi / w_lo) / (n - 1);
    int best = 0;
    peak->peak_gain = -1.0;
    peak->peak_rad_s = w_lo;
    for (int i = 0; i < n; i++) {
        double w = w_lo * exp(step * i);
        double g = cp_stab_gain(p, c, w);
        if (w_out != NULL) {
            w_out[i] = w;
        }
        if (gain_out != NULL) {
            gain_out[i] = g;
        }
        if (g > peak->peak_gain) {
            peak->peak_gain = g;
            peak->peak_rad_s = w;
            best = i;
        }
    }
    if (best > 0 && best < n - 1) {
        double w = w_lo * exp(step * best);
        refine_peak(p, c, w * exp(-step), w, w * exp(step), peak);
    }
}

cp_stab_scenario cp_stab_brake_scenario(void) {
    cp_stab_scenario s = {.profile = CP_STAB_BRAKE, .v0_mps = 20.0, .t_event_s = 5.0,
                          .brake_mps2 = 3.0, .brake_s = 2.0, .recover_mps2 = 1.0,
                          .duration_s = 60.0, .measure_s = 10.0, .n_followers = 6};
    return s;
}

cp_stab_scenario cp_stab_sine_scenario(double amp_mps, double w_rad_s) {
    double period = 2.0 * M_PI / w_rad_s;
    double duration = 40.0 * period;
    cp_stab_scenario s = {.profile = CP_STAB_SINE, .v0_mps = 20.0, .amp_mps = amp_mps,
                          .w_rad_s = w_rad_s,
                          .duration_s = duration > 100.0 ? duration : 100.0,
                          .measure_s = 10.0 * period, .n_followers = 6};
    return s;
}

/* Lead acceleration over the tick that starts at t_s. */
static double lead_accel(const cp_stab_scenario *sc, double t_s) {
    if (sc->profile == CP_STAB_SINE) {
        return sc->amp_mps * sc->w_rad_s * cos(sc->w_rad_s * t_s);
    }
    double t1 = sc->t_event_s + sc->brake_s;
    double t2 = t1 + sc->brake_mps2 * sc->brake_s / sc->recover_mps2;
    if (t_s >= sc->t_event_s - 1e-9 && t_s < t1 - 1e-9) {
        return -sc->brake_mps2;
    }
    if (t_s >= t1 - 1e-9 && t_s < t2 - 1e-9) {
        return sc->recover_mps2;
    }
    return 0.0;
}

typedef struct sim_veh {
    int kind;               /* 0 lead, 1 human, 2 planner */
    double x_m, v_mps, a_mps2;
    double u_mps2;          /* planner command chosen this tick */
    cp_pt_state pt;
    cp_planner_state pl;
    double v_min_mps, v_max_mps;
} sim_veh;

int cp_stab_platoon_sim(const cp_stab_params *p, cp_stab_case c, const cp_stab_scenario *sc,
                        cp_stab_sim_result *out, cp_diag *d) {
    int n = sc->n_followers + 1;
    if (sc->n_followers < 1 || n > CP_STAB_MAX_VEH || !(sc->duration_s > 0.0) ||
        !(sc->v0_mps > 0.0) || (int)c < 0 || c >= CP_STAB_CASE_COUNT) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "bad stability scenario");
    }
    int with_humans =
        c == CP_STAB_ACC_HUMAN || c == CP_STAB_CACCU_HUMAN || c == CP_STAB_HUMAN;
    cp_ctrl mode = (c == CP_STAB_CACC) ? CP_CTRL_CACC
                   : (c == CP_STAB_CACCU_HUMAN) ? CP_CTRL_CACCU : CP_CTRL_ACC;
    double kappa = 1.0 / p->caccu.t_ovm_s;
    sim_veh veh[CP_STAB_MAX_VEH];
    double v0 = sc->v0_mps;
    double x = 0.0;
    for (int i = 0; i < n; i++) {
        sim_veh *s = &veh[i];
        s->kind = i == 0 ? 0 : (c == CP_STAB_HUMAN || (with_humans && i % 2 == 1)) ? 1 : 2;
        if (i > 0) {
            /* Equilibrium bumper gap of the vehicle's own law at v0. */
            double gap = s->kind == 1 ? p->ovm_s_st_m + v0 / kappa
                                      : p->acc.r_m + p->acc.th_s * v0;
            x -= gap + p->length_m;
        }
        s->x_m = x;
        s->v_mps = v0;
        s->a_mps2 = 0.0;
        s->v_min_mps = INFINITY;
        s->v_max_mps = -INFINITY;
        if (s->kind == 2) {
            cp_pt_init(&s->pt, &p->pt, p->dt_s, v0, 0.0);
            cp_planner_init(&s->pl, &p->acc, &p->pt, &p->caccu, p->dt_s);
        }
        out->is_planner[i] = s->kind == 2;
        out->unsafe_m[i] = 0.0;
    }
    out->n = n;
    out->min_gap_m = INFINITY;
    long steps = lround(sc->duration_s / p->dt_s);
    long measure_from = steps - lround(sc->measure_s / p->dt_s);
    for (long k = 0; k <= steps; k++) {
        double t = k * p->dt_s;
        /* Observe: true states at tick k (noise off, spec 8 uses true states). */
        for (int i = 0; i < n; i++) {
            sim_veh *s = &veh[i];
            if (k >= measure_from) {
                s->v_min_mps = fmin(s->v_min_mps, s->v_mps);
                s->v_max_mps = fmax(s->v_max_mps, s->v_mps);
            }
            if (i > 0) {
                double gap = veh[i - 1].x_m - p->length_m - s->x_m;
                out->min_gap_m = fmin(out->min_gap_m, gap);
                if (s->kind == 2) {
                    double e = cp_acc_spacing_error(&p->acc, gap, s->v_mps);
                    out->unsafe_m[i] = fmax(out->unsafe_m[i], -e);
                }
            }
        }
        if (k == steps) {
            break;
        }
        /* Plan: every vehicle decides from the states at tick k, front to back. A lead or
        ** human sets its acceleration a[k] here, before the planners behind it read it, so
        ** that every V2V acceleration is the one over tick k, as a planner's pt.a_mps2 is
        ** (the transfer functions of stability.h assume exactly this). */
        for (int i = 0; i < n; i++) {
            sim_veh *s = &veh[i];
            if (s->kind == 0) {
                s->a_mps2 = lead_accel(sc, t);
                continue;
            }
            const sim_veh *ld = &veh[i - 1];
            double gap = ld->x_m - p->length_m - s->x_m;
            if (s->kind == 1) {
                /* Linear OVM (spec 2.1), V(s) = kappa (s - s_st), no delay. */
                double v_opt = kappa * (gap - p->ovm_s_st_m);
                s->a_mps2 = p->caccu.alpha_per_s * (v_opt - s->v_mps) +
                                 p->caccu.beta_per_s * (ld->v_mps - s->v_mps);
                continue;
            }
            cp_planner_input in = {
                .leader = {.found = 1, .gap_m = gap,
                           .range_rate_mps = ld->v_mps - s->v_mps},
                .v_mps = s->v_mps,
                .a_mps2 = s->a_mps2,
                .a_pred_mps2 = ld->a_mps2,
                .a_pred2_mps2 = i >= 2 ? veh[i - 2].a_mps2 : ld->a_mps2,
            };
            cp_planner_out po;
            cp_planner_command(&s->pl, &p->acc, mode, &in, &po);
            s->u_mps2 = po.u_mps2;
        }
        /* Integrate: ballistic positions (spec 0), the powertrain for planners. */
        for (int i = 0; i < n; i++) {
            sim_veh *s = &veh[i];
            double dt = p->dt_s;
            if (s->kind == 2) {
                s->x_m += s->v_mps * dt + 0.5 * s->pt.a_mps2 * dt * dt;
                cp_pt_step(&s->pt, &p->pt, s->u_mps2, dt);
                s->v_mps = s->pt.v_mps;
                s->a_mps2 = s->pt.a_mps2;
            } else {
                s->x_m += s->v_mps * dt + 0.5 * s->a_mps2 * dt * dt;
                s->v_mps = fmax(0.0, s->v_mps + s->a_mps2 * dt);
            }
        }
    }
    out->max_unsafe_m = 0.0;
    for (int i = 0; i < n; i++) {
        out->v_amp_mps[i] = 0.5 * (veh[i].v_max_mps - veh[i].v_min_mps);
        if (veh[i].kind == 2) {
            out->max_unsafe_m = fmax(out->max_unsafe_m, out->unsafe_m[i]);
        }
    }
    return CP_OK;
}
