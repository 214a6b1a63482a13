/*
** powertrain.h: longitudinal dynamics of an automated vehicle (spec section 1.1).
**
** A first-order lag with dead time between the commanded acceleration u and the actual
** acceleration a:  tau * da/dt + a = u(t - t_d)  (Ploeg et al. 2011; Naus et al. 2010).
** The paper's Eq. (veh_dyn) is read this way, see MODELS.md 1.1. Discretised exactly under a
** zero-order hold:  a[k+1] = phi * a[k] + (1 - phi) * u[k - D],  phi = exp(-dt / tau),
** D = t_d / dt, and the state is integrated ballistically:
** v[k+1] = max(0, v[k] + a[k] dt). The command is saturated to [u_min, u_max] before it
** enters the delay line.
*/
#ifndef CP_POWERTRAIN_H
#define CP_POWERTRAIN_H

#include "cp_err.h"

#define CP_PT_MAX_DELAY_STEPS 64

typedef struct cp_pt_params {
    double tau_s;      /* powertrain time constant [s] (0, 5], paper Table II: 0.5 */
    double td_s;       /* system dead time [s] [0, 3], paper Table II: 0.3; a multiple of dt */
    double u_min_mps2; /* command floor [m/s^2] [-20, 0), spec 1.4: -8 */
    double u_max_mps2; /* command ceiling [m/s^2] (0, 10], spec 1.4: 4 */
} cp_pt_params;

typedef struct cp_pt_state {
    double v_mps;                          /* speed [m/s] */
    double a_mps2;                         /* actual acceleration [m/s^2] */
    double fifo[CP_PT_MAX_DELAY_STEPS];    /* delayed commands, oldest at head */
    int head;                              /* index of the oldest command */
    int delay_steps;                       /* D [-] */
    double phi;                            /* exp(-dt/tau) [-] */
} cp_pt_state;

/* The spec 1.4 defaults. */
cp_pt_params cp_pt_defaults(void);

/* Checks p against dt_s (t_d must be a whole number of steps that fits the delay line).
** Returns CP_OK or CP_EINVAL with the reason in d. */
int cp_pt_check(const cp_pt_params *p, double dt_s, cp_diag *d);

/* Initialises st in steady state: speed v_mps, acceleration a_mps2, and every delayed
** command equal to a_mps2 (so the first steps do not jump). p must have passed cp_pt_check. */
void cp_pt_init(cp_pt_state *st, const cp_pt_params *p, double dt_s, double v_mps,
                double a_mps2);

/* Saturates the command u_mps2 to [u_min, u_max]. */
double cp_pt_saturate(const cp_pt_params *p, double u_mps2);

/* Advances one step of dt_s with command u_mps2 (saturated here). On return st->v_mps is the
** speed at the end of the step (the value to impose on the simulator) and st->a_mps2 the
** acceleration over the next step. Returns the saturated command that entered the line. */
double cp_pt_step(cp_pt_state *st, const cp_pt_params *p, double u_mps2, double dt_s);

#endif
