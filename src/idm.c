/* idm.c: the Intelligent Driver Model (spec 6.1). */
#include "idm.h"

#include <math.h>

cp_idm_params cp_idm_defaults(void) {
    cp_idm_params p = {.v_d_mps = 25.0, .s0_m = 2.0, .a_mps2 = 4.0, .b_mps2 = 4.0,
                       .delta = 4.0, .t_s = 1.5};
    return p;
}

int cp_idm_check(const cp_idm_params *p, cp_diag *d) {
    if (!(p->v_d_mps > 0.0 && p->v_d_mps <= 70.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "IDM v_d = %g m/s is outside (0, 70]",
                           p->v_d_mps);
    }
    if (!(p->s0_m >= 0.0 && p->s0_m <= 20.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "IDM s0 = %g m is outside [0, 20]", p->s0_m);
    }
    if (!(p->a_mps2 > 0.0 && p->a_mps2 <= 10.0) || !(p->b_mps2 > 0.0 && p->b_mps2 <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "IDM a = %g and b = %g m/s^2 must lie in (0, 10]", p->a_mps2,
                           p->b_mps2);
    }
    if (!(p->delta > 0.0 && p->delta <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "IDM delta = %g is outside (0, 10]",
                           p->delta);
    }
    if (!(p->t_s > 0.0 && p->t_s <= 5.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "IDM T = %g s is outside (0, 5]", p->t_s);
    }
    return CP_OK;
}

double cp_idm_desired_gap(const cp_idm_params *p, double v_mps, double dv_mps) {
    double dyn = v_mps * p->t_s + v_mps * dv_mps / (2.0 * sqrt(p->a_mps2 * p->b_mps2));
    return p->s0_m + (dyn > 0.0 ? dyn : 0.0);
}

/* (v / v_d)^delta, with the paper's delta = 4 computed by two squarings (exact, and pow()
** is the slow path in the hot loop). */
static double speed_term(const cp_idm_params *p, double v_mps) {
    double r = v_mps / p->v_d_mps;
    if (p->delta == 4.0) {
        double r2 = r * r;
        return r2 * r2;
    }
    return pow(r, p->delta);
}

double cp_idm_accel(const cp_idm_params *p, double v_mps, double gap_m, double dv_mps,
                    int has_leader) {
    double free_term = 1.0 - speed_term(p, v_mps);
    if (!has_leader) {
        return p->a_mps2 * free_term;
    }
    double s = gap_m > CP_IDM_MIN_GAP_M ? gap_m : CP_IDM_MIN_GAP_M;
    double ratio = cp_idm_desired_gap(p, v_mps, dv_mps) / s;
    return p->a_mps2 * (free_term - ratio * ratio);
}

double cp_idm_equilibrium_gap(const cp_idm_params *p, double v_mps) {
    double free_term = 1.0 - speed_term(p, v_mps);
    if (!(free_term > 0.0)) {
        return INFINITY;
    }
    return cp_idm_desired_gap(p, v_mps, 0.0) / sqrt(free_term);
}
