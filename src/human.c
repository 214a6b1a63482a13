/* human.c: the paper's delayed, noisy IDM driver with a TTC emergency mode (spec 6). */
#include "human.h"

#include <assert.h>
#include <math.h>

#include "config.h"

const char *const cp_human_model_names[] = {"sumo", "paper", NULL};
const char *const cp_human_emergency_names[] = {"brake", "idm", NULL};

/* The IDM exponent of paper Table III; not a config key. */
#define HUMAN_IDM_DELTA 4.0

cp_human_params cp_human_defaults(void) {
    cp_human_params p = {.idm = cp_idm_defaults(),
                         .tau_r_s = 0.9,
                         .ttc_s = 3.6,
                         .b_e_mps2 = 8.0,
                         .v_s = 0.05,
                         .sigma_r_per_s = 0.01,
                         .tau_p_s = 20.0,
                         .emergency = CP_HUMAN_EMERGENCY_BRAKE};
    return p;
}

int cp_human_check(const cp_human_params *p, double dt_s, cp_diag *d) {
    int rc = cp_idm_check(&p->idm, d);
    if (rc != CP_OK) {
        return rc;
    }
    if (!(dt_s > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "step length %g s must be positive", dt_s);
    }
    double steps = p->tau_r_s / dt_s;
    long n = lround(steps);
    if (!(p->tau_r_s >= 0.0 && p->tau_r_s <= 5.0) || fabs(steps - (double)n) > 1e-9) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "human tau_r_s = %g is not a whole number of %g s steps in [0, 5]",
                           p->tau_r_s, dt_s);
    }
    if (n >= CP_HUMAN_MAX_DELAY_STEPS) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "human tau_r_s = %g needs %ld steps, more than the %d the delay "
                           "line holds", p->tau_r_s, n, CP_HUMAN_MAX_DELAY_STEPS - 1);
    }
    if (!(p->ttc_s >= 0.0 && p->ttc_s <= 20.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "human ttc_s = %g is outside [0, 20]",
                           p->ttc_s);
    }
    if (!(p->b_e_mps2 > 0.0 && p->b_e_mps2 <= 20.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "human b_e_mps2 = %g is outside (0, 20]",
                           p->b_e_mps2);
    }
    if (!(p->v_s >= 0.0 && p->v_s <= 1.0) ||
        !(p->sigma_r_per_s >= 0.0 && p->sigma_r_per_s <= 1.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "human v_s = %g and sigma_r_per_s = %g must lie in [0, 1]", p->v_s,
                           p->sigma_r_per_s);
    }
    if (!(p->tau_p_s > 0.0 && p->tau_p_s <= 1000.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "human tau_p_s = %g is outside (0, 1000]",
                           p->tau_p_s);
    }
    if (p->emergency != CP_HUMAN_EMERGENCY_BRAKE && p->emergency != CP_HUMAN_EMERGENCY_IDM) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "human emergency = %d is not a reading",
                           p->emergency);
    }
    return CP_OK;
}

void cp_human_init(cp_human_state *st, const cp_human_params *p, double t_s, double dt_s,
                   double a0_mps2, cp_rng *rng) {
    st->t_s = t_s;
    st->delay_steps = (int)lround(p->tau_r_s / dt_s);
    st->head = 0;
    for (int i = 0; i < CP_HUMAN_MAX_DELAY_STEPS; i++) {
        st->fifo[i] = a0_mps2;
    }
    /* Start in the stationary distribution (spec 6.3), so statistics need no burn-in. */
    st->w_s = cp_rng_normal(rng);
    st->w_l = cp_rng_normal(rng);
    st->emergency = 0;
}

void cp_human_update_errors(cp_human_state *st, const cp_human_params *p, double dt_s,
                            cp_rng *rng) {
    double decay = exp(-dt_s / p->tau_p_s);
    double kick = sqrt(2.0 * dt_s / p->tau_p_s);
    double eta_s = cp_rng_normal(rng);
    double eta_l = cp_rng_normal(rng);
    st->w_s = decay * st->w_s + kick * eta_s;
    st->w_l = decay * st->w_l + kick * eta_l;
}

double cp_human_ttc(double gap_m, double v_mps, double v_lead_mps) {
    double closing = v_mps - v_lead_mps;
    if (!(closing > 0.0)) {
        return INFINITY;
    }
    return gap_m / closing;
}

double cp_human_step(const cp_human_params *p, cp_human_state *st, const cp_human_input *in,
                     double v_mps, cp_rng *rng, double dt_s, cp_human_info *info) {
    assert(v_mps >= 0.0 && dt_s > 0.0);
    /* The processes run every step, leader or not, exact or not, so a driver's draws do not
    ** depend on the traffic around it. */
    cp_human_update_errors(st, p, dt_s, rng);

    double gap_est = INFINITY, dv_est = 0.0, ttc = INFINITY;
    if (in->has_leader) {
        double dv = v_mps - in->v_lead_mps;
        gap_est = in->gap_m;
        dv_est = dv;
        if (!in->exact) {
            gap_est = in->gap_m * exp(p->v_s * st->w_s);
            dv_est = dv + in->gap_m * p->sigma_r_per_s * st->w_l;
        }
        ttc = cp_human_ttc(in->gap_m, v_mps, in->v_lead_mps);
    }

    cp_idm_params idm = p->idm;
    idm.t_s = st->t_s;
    double cmd = cp_idm_accel(&idm, v_mps, gap_est, dv_est, in->has_leader);

    double delayed;
    if (st->delay_steps == 0) {
        delayed = cmd;
    } else {
        /* The line holds the commands of steps k-D .. k-1; the oldest leaves. */
        delayed = st->fifo[st->head];
        st->fifo[st->head] = cmd;
        st->head = (st->head + 1) % st->delay_steps;
    }

    double floor_mps2 = -p->b_e_mps2;
    double a;
    st->emergency = ttc < p->ttc_s;
    if (st->emergency) {
        if (p->emergency == CP_HUMAN_EMERGENCY_IDM) {
            a = cmd > floor_mps2 ? cmd : floor_mps2;
        } else {
            a = floor_mps2;
        }
    } else {
        a = delayed > floor_mps2 ? delayed : floor_mps2;
    }
    /* A stopped car does not roll backwards (spec 0; as powertrain.c does). */
    if (v_mps <= 0.0 && a < 0.0) {
        a = 0.0;
    }

    if (info != NULL) {
        info->emergency = st->emergency;
        info->ttc_s = ttc;
        info->gap_est_m = gap_est;
        info->dv_est_mps = dv_est;
        info->cmd_mps2 = cmd;
        info->a_mps2 = a;
    }
    return a;
}

double cp_human_next_speed(double v_mps, double a_mps2, double dt_s) {
    double v = v_mps + a_mps2 * dt_s;
    return v > 0.0 ? v : 0.0;
}

cp_human_params cp_human_params_from_cfg(const struct cp_human_cfg *c) {
    cp_human_params p = cp_human_defaults();
    p.idm.v_d_mps = c->v_d_mps;
    p.idm.s0_m = c->s0_m;
    p.idm.a_mps2 = c->a_mps2;
    p.idm.b_mps2 = c->b_mps2;
    p.idm.delta = HUMAN_IDM_DELTA;
    p.idm.t_s = 0.5 * (c->t_min_s + c->t_max_s);
    p.tau_r_s = c->tau_r_s;
    p.ttc_s = c->ttc_s;
    p.b_e_mps2 = c->b_e_mps2;
    p.v_s = c->v_s;
    p.sigma_r_per_s = c->sigma_r_per_s;
    p.tau_p_s = c->tau_p_s;
    p.emergency = c->emergency;
    return p;
}
