/*
** caccu.h: CACC with an unconnected predecessor, CACCu (spec 2, paper Eq. CACCu-U; after
** Chen et al. 2022, reconstructed in MODELS.md 2.2).
**
**   u = k_p e + k_d de/dt + f',   f' = F(s) Gamma(s) a_pred2,
**   Gamma(s) = (beta s + alpha kappa) / (s^2 + (alpha + beta) s + alpha kappa),
**   kappa = 1 / T_ovm,
**
** e and de/dt are the ACC terms to the immediate, unconnected predecessor (radar); a_pred2
** is the actual acceleration of the connected second predecessor (V2V). Gamma is the
** linearised OVM human (spec 2.1) that estimates the predecessor's acceleration.
**
** Discretisation, as a cascade (spec 2.2):
**  1. Gamma by Tustin, s = (2/dt)(z - 1)/(z + 1); the biquad coefficients are computed here
**     from alpha, beta, kappa and dt (at dt = 0.1 s they are spec 2.2's numbers:
**     b = 0.0270270, 0.0062490, -0.0207780; a1 = -1.8684581, a2 = 0.8809561), in direct
**     form I:
**     ahat[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 ahat[k-1] - a2 ahat[k-2].
**  2. F(s) by the same exact-ZOH variant (a) as CACC (cacc.h), not Tustin: chosen so that
**     the two cooperative planners share one F implementation and CACCu with Gamma = 1 is
**     CACC.
** The cruise law caps the command as in ACC and CACC: u = min(feedback + f', cruise).
*/
#ifndef CP_CACCU_H
#define CP_CACCU_H

#include "acc.h"
#include "cacc.h"
#include "cp_err.h"
#include "powertrain.h"

typedef struct cp_caccu_params {
    double alpha_per_s; /* OVM headway gain alpha [1/s] (0, 10], paper Table II: 0.76 */
    double beta_per_s;  /* OVM relative-speed gain beta [1/s] [0, 10], Table II: 0.51 */
    double t_ovm_s;     /* OVM time headway T_ovm = 1/kappa [s] (0, 10], Table II: 0.57 */
} cp_caccu_params;

/* Tustin biquad of Gamma, normalised so that a0 = 1. */
typedef struct cp_biquad {
    double b0, b1, b2;  /* numerator [-] */
    double a1, a2;      /* denominator, y[k] = ... - a1 y[k-1] - a2 y[k-2] [-] */
} cp_biquad;

/* Estimator and feed-forward memory; caller-owned. */
typedef struct cp_caccu_state {
    cp_biquad gamma;    /* coefficients of Gamma at dt */
    double x1_mps2;     /* a_pred2[k-1] [m/s^2] */
    double x2_mps2;     /* a_pred2[k-2] [m/s^2] */
    double y1_mps2;     /* ahat[k-1] [m/s^2] */
    double y2_mps2;     /* ahat[k-2] [m/s^2] */
    cp_cacc_state ff;   /* F(s) after the estimator */
} cp_caccu_state;

/* The paper's Table II values. */
cp_caccu_params cp_caccu_defaults(void);

/* Checks ranges. Returns CP_OK or CP_EINVAL with the reason in d. */
int cp_caccu_check(const cp_caccu_params *p, cp_diag *d);

/* Tustin coefficients of Gamma(s) for the tick dt_s [s]. */
cp_biquad cp_caccu_gamma_tustin(const cp_caccu_params *p, double dt_s);

/* Computes every coefficient (Gamma from p, F from T_h and tau) for the tick dt_s and sets
** the memory to zero. Parameters must have passed their checks. */
void cp_caccu_init(cp_caccu_state *st, const cp_caccu_params *p, const cp_acc_params *acc,
                   const cp_pt_params *pt, double dt_s);

/* Enters CACCu bumplessly: every memory (inputs, estimates, F state) is set to
** a_pred2_mps2, the steady state of a constant input, so the output is a_pred2 at once. */
void cp_caccu_enter(cp_caccu_state *st, double a_pred2_mps2);

/* One tick of the estimator alone: returns ahat[k] [m/s^2], the estimated acceleration of
** the immediate predecessor, and shifts the estimator memory (not the F stage's). */
double cp_caccu_estimate_step(cp_caccu_state *st, double a_pred2_mps2);

/* One tick of the cascade: returns f'[k] = F(Gamma(a_pred2))[k] [m/s^2] and advances
** every memory. */
double cp_caccu_ff_step(cp_caccu_state *st, double a_pred2_mps2);

/* CACCu command [m/s^2] before saturation: min(cp_acc_feedback + f', cruise), or cruise
** alone with no leader in radar range (the filters are then not advanced). ld is the radar
** view of the immediate (unconnected) predecessor, v_mps and a_mps2 the ego's own speed
** and actual acceleration, a_pred2_mps2 the second predecessor's V2V acceleration. */
double cp_caccu_command(const cp_acc_params *p, cp_caccu_state *st, const cp_leader_obs *ld,
                        double v_mps, double a_mps2, double a_pred2_mps2);

#endif
