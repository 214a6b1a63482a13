/* cacc.c: CACC feed-forward F(s) = (tau s + 1)/(T_h s + 1), exact ZOH (spec 1.3 (a)). */
#include "cacc.h"

#include <math.h>

void cp_cacc_init(cp_cacc_state *st, const cp_acc_params *acc, const cp_pt_params *pt,
                  double dt_s) {
    st->psi = exp(-dt_s / acc->th_s);
    st->direct = pt->tau_s / acc->th_s;
    st->y_mps2 = 0.0;
}

void cp_cacc_enter(cp_cacc_state *st, double a_pred_mps2) {
    st->y_mps2 = a_pred_mps2;
}

double cp_cacc_ff_step(cp_cacc_state *st, double a_pred_mps2) {
    double f = st->direct * a_pred_mps2 + (1.0 - st->direct) * st->y_mps2;
    st->y_mps2 = st->psi * st->y_mps2 + (1.0 - st->psi) * a_pred_mps2;
    return f;
}

double cp_cacc_command(const cp_acc_params *p, cp_cacc_state *st, const cp_leader_obs *ld,
                       double v_mps, double a_mps2, double a_pred_mps2) {
    double cruise = cp_acc_cruise(p, v_mps);
    if (!ld->found) {
        return cruise;
    }
    double u = cp_acc_feedback(p, ld, v_mps, a_mps2) + cp_cacc_ff_step(st, a_pred_mps2);
    return u < cruise ? u : cruise;
}
