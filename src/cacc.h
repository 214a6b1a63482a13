/*
** cacc.h: CACC with the "zero-error" feed-forward filter (spec 1.3, paper Eq. CACCd-U).
**
**   u = k_p e + k_d de/dt + f,   f = F(s) a_pred,
**   F(s) = (tau s + 1) / (T_h s + 1) = tau/T_h + (1 - tau/T_h) / (T_h s + 1)
**
** a_pred is the immediate predecessor's actual acceleration received by V2V (v2v.h), tau
** the powertrain time constant (powertrain.h) and T_h the ACC headway (acc.h); the filter
** needs no parameters of its own, so there is no [cacc] config section. Discretisation:
** variant (a) of spec 1.3, the exact zero-order hold of the low-pass part,
**
**   y[k+1] = psi y[k] + (1 - psi) a_pred[k],   psi = exp(-dt/T_h)  (0.920044 at dt = 0.1 s)
**   f[k]   = (tau/T_h) a_pred[k] + (1 - tau/T_h) y[k],
**
** chosen because it is exact for a piecewise-constant input (the V2V value is held over a
** tick) and has the same DC gain 1 as F(s). The feedback part is cp_acc_feedback() and the
** cruise law still caps the command, u = min(feedback + f, cruise), the same min() rule as
** cp_acc_command(), so a switch between ACC and CACC at equilibrium (zero accelerations,
** gap at r + T_h v) does not move the command.
*/
#ifndef CP_CACC_H
#define CP_CACC_H

#include "acc.h"
#include "powertrain.h"

/* Filter coefficients and memory; caller-owned. */
typedef struct cp_cacc_state {
    double psi;        /* exp(-dt/T_h) [-] */
    double direct;     /* tau/T_h, the direct feed-through of F [-] */
    double y_mps2;     /* low-pass state y[k] [m/s^2] */
} cp_cacc_state;

/* Computes the coefficients from T_h (acc), tau (pt) and the tick dt_s [s] and sets the
** memory to zero. Parameters must have passed cp_acc_check and cp_pt_check. */
void cp_cacc_init(cp_cacc_state *st, const cp_acc_params *acc, const cp_pt_params *pt,
                  double dt_s);

/* Enters CACC bumplessly: sets the memory to the steady state of a constant input
** a_pred_mps2 (y = a_pred), so the next output is f = a_pred with no start-up transient
** (spec 1.3, "On entry into CACC"). */
void cp_cacc_enter(cp_cacc_state *st, double a_pred_mps2);

/* One tick of the feed-forward: returns f[k] [m/s^2] for the received acceleration
** a_pred_mps2 = a_pred[k], then advances the memory to y[k+1]. */
double cp_cacc_ff_step(cp_cacc_state *st, double a_pred_mps2);

/* CACC command [m/s^2] before saturation: min(cp_acc_feedback + f, cruise), or cruise
** alone with no leader in radar range (the filter is then not advanced). ld is the radar
** view of the immediate predecessor, v_mps and a_mps2 the ego's own speed and actual
** acceleration, a_pred_mps2 the predecessor's V2V acceleration. Advances st by one tick. */
double cp_cacc_command(const cp_acc_params *p, cp_cacc_state *st, const cp_leader_obs *ld,
                       double v_mps, double a_mps2, double a_pred_mps2);

#endif
