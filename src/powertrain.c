/* powertrain.c: first-order lag plus dead time, exact discrete form (spec 1.1). */
#include "powertrain.h"

#include <math.h>

cp_pt_params cp_pt_defaults(void) {
    cp_pt_params p = {.tau_s = 0.5, .td_s = 0.3, .u_min_mps2 = -8.0, .u_max_mps2 = 4.0};
    return p;
}

int cp_pt_check(const cp_pt_params *p, double dt_s, cp_diag *d) {
    if (!(dt_s > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "step length %g s must be positive", dt_s);
    }
    if (!(p->tau_s > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "powertrain tau_s = %g must be positive",
                           p->tau_s);
    }
    double steps = p->td_s / dt_s;
    long n = lround(steps);
    if (p->td_s < 0.0 || fabs(steps - (double)n) > 1e-9) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "powertrain td_s = %g is not a whole number of %g s steps",
                           p->td_s, dt_s);
    }
    if (n >= CP_PT_MAX_DELAY_STEPS) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "powertrain td_s = %g needs %ld steps, "
                           "more than the %d the delay line holds", p->td_s, n,
                           CP_PT_MAX_DELAY_STEPS - 1);
    }
    if (!(p->u_min_mps2 < 0.0 && p->u_max_mps2 > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "powertrain command range [%g, %g] must contain 0",
                           p->u_min_mps2, p->u_max_mps2);
    }
    return CP_OK;
}

void cp_pt_init(cp_pt_state *st, const cp_pt_params *p, double dt_s, double v_mps,
                double a_mps2) {
    st->v_mps = v_mps;
    st->a_mps2 = a_mps2;
    st->delay_steps = (int)lround(p->td_s / dt_s);
    st->phi = exp(-dt_s / p->tau_s);
    st->head = 0;
    for (int i = 0; i < CP_PT_MAX_DELAY_STEPS; i++) {
        st->fifo[i] = a_mps2;
    }
}

double cp_pt_saturate(const cp_pt_params *p, double u_mps2) {
    if (u_mps2 < p->u_min_mps2) {
        return p->u_min_mps2;
    }
    if (u_mps2 > p->u_max_mps2) {
        return p->u_max_mps2;
    }
    return u_mps2;
}

double cp_pt_step(cp_pt_state *st, const cp_pt_params *p, double u_mps2, double dt_s) {
    double u = cp_pt_saturate(p, u_mps2);
    double u_delayed;
    if (st->delay_steps == 0) {
        u_delayed = u;
    } else {
        /* The line holds u[k-D] .. u[k-1]; the oldest leaves, the newest enters. */
        u_delayed = st->fifo[st->head];
        st->fifo[st->head] = u;
        st->head = (st->head + 1) % st->delay_steps;
    }
    /* Speed over this step uses the current acceleration (ballistic, spec 0). A vehicle
    ** that would roll backwards stops, and its acceleration is held at max(a, 0). */
    double a = st->a_mps2;
    double v_next = st->v_mps + a * dt_s;
    if (v_next < 0.0) {
        v_next = 0.0;
    }
    st->v_mps = v_next;
    st->a_mps2 = st->phi * a + (1.0 - st->phi) * u_delayed;
    if (st->v_mps <= 0.0 && st->a_mps2 < 0.0) {
        st->a_mps2 = 0.0;
    }
    return u;
}
