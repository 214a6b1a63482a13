/* caccu.c: CACCu estimator Gamma (Tustin biquad) cascaded with F (spec 2.2). */
#include "caccu.h"

cp_caccu_params cp_caccu_defaults(void) {
    cp_caccu_params p = {.alpha_per_s = 0.76, .beta_per_s = 0.51, .t_ovm_s = 0.57};
    return p;
}

int cp_caccu_check(const cp_caccu_params *p, cp_diag *d) {
    if (!(p->alpha_per_s > 0.0 && p->alpha_per_s <= 10.0) ||
        !(p->beta_per_s >= 0.0 && p->beta_per_s <= 10.0) ||
        !(p->t_ovm_s > 0.0 && p->t_ovm_s <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "CACCu parameters out of range");
    }
    return CP_OK;
}

cp_biquad cp_caccu_gamma_tustin(const cp_caccu_params *p, double dt_s) {
    /* Substitute s = c (z - 1)/(z + 1), c = 2/dt, and multiply through by (z + 1)^2:
    ** numerator   beta c (z^2 - 1) + ak (z + 1)^2,
    ** denominator c^2 (z - 1)^2 + (alpha + beta) c (z^2 - 1) + ak (z + 1)^2. */
    double c = 2.0 / dt_s;
    double ak = p->alpha_per_s / p->t_ovm_s;
    double ab = p->alpha_per_s + p->beta_per_s;
    double bc = p->beta_per_s * c;
    double a0 = c * c + ab * c + ak;
    cp_biquad q = {
        .b0 = (bc + ak) / a0,
        .b1 = 2.0 * ak / a0,
        .b2 = (ak - bc) / a0,
        .a1 = (2.0 * ak - 2.0 * c * c) / a0,
        .a2 = (c * c - ab * c + ak) / a0,
    };
    return q;
}

void cp_caccu_init(cp_caccu_state *st, const cp_caccu_params *p, const cp_acc_params *acc,
                   const cp_pt_params *pt, double dt_s) {
    st->gamma = cp_caccu_gamma_tustin(p, dt_s);
    st->x1_mps2 = st->x2_mps2 = st->y1_mps2 = st->y2_mps2 = 0.0;
    cp_cacc_init(&st->ff, acc, pt, dt_s);
}

void cp_caccu_enter(cp_caccu_state *st, double a_pred2_mps2) {
    /* Gamma(1) = 1, so equal memories are a fixed point of the biquad. */
    st->x1_mps2 = st->x2_mps2 = a_pred2_mps2;
    st->y1_mps2 = st->y2_mps2 = a_pred2_mps2;
    cp_cacc_enter(&st->ff, a_pred2_mps2);
}

double cp_caccu_estimate_step(cp_caccu_state *st, double a_pred2_mps2) {
    const cp_biquad *q = &st->gamma;
    double y = q->b0 * a_pred2_mps2 + q->b1 * st->x1_mps2 + q->b2 * st->x2_mps2 -
               q->a1 * st->y1_mps2 - q->a2 * st->y2_mps2;
    st->x2_mps2 = st->x1_mps2;
    st->x1_mps2 = a_pred2_mps2;
    st->y2_mps2 = st->y1_mps2;
    st->y1_mps2 = y;
    return y;
}

double cp_caccu_ff_step(cp_caccu_state *st, double a_pred2_mps2) {
    return cp_cacc_ff_step(&st->ff, cp_caccu_estimate_step(st, a_pred2_mps2));
}

double cp_caccu_command(const cp_acc_params *p, cp_caccu_state *st, const cp_leader_obs *ld,
                        double v_mps, double a_mps2, double a_pred2_mps2) {
    double cruise = cp_acc_cruise(p, v_mps);
    if (!ld->found) {
        return cruise;
    }
    double u = cp_acc_feedback(p, ld, v_mps, a_mps2) + cp_caccu_ff_step(st, a_pred2_mps2);
    return u < cruise ? u : cruise;
}
