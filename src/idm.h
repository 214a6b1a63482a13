/*
** idm.h: the Intelligent Driver Model (Treiber, Hennecke & Helbing 2000; spec 6.1, paper
** Eqs. IDM1-IDM2), as one pure function of the current state.
**
**   a_IDM = a [1 - (v / v_d)^delta - (s* / s)^2],
**   s*    = s_0 + max(0, v T + v dv / (2 sqrt(a b))),      dv = v - v_lead.
**
** With no leader the interaction term is dropped. The human driver model (human.h) feeds it
** perceived, delayed inputs; MOBIL's estimates (mobil.h) feed it true current states. The
** equilibrium gap at speed v (dv = 0, a_IDM = 0) is s_e = s*(v, 0) / sqrt(1 - (v/v_d)^delta)
** for v < v_d.
*/
#ifndef CP_IDM_H
#define CP_IDM_H

#include "cp_err.h"

/* Gaps below this are treated as this value, so a touching or overlapping pair gives a
** very large but finite deceleration instead of a division by zero [m]. Chosen. */
#define CP_IDM_MIN_GAP_M 0.01

typedef struct cp_idm_params {
    double v_d_mps; /* desired speed v_d [m/s] (0, 70], paper Table III: 25 */
    double s0_m;    /* jam distance s_0 [m] [0, 20], paper Table III: 2 */
    double a_mps2;  /* maximum acceleration a [m/s^2] (0, 10], paper Table III: 4 */
    double b_mps2;  /* comfortable deceleration b [m/s^2] (0, 10], paper Table III: 4 */
    double delta;   /* acceleration exponent delta [-] (0, 10], paper Table III: 4 */
    double t_s;     /* safe time headway T [s] (0, 5]: a human's own U[1, 2] draw (Table III),
                    ** 1.5 for MOBIL's human estimates, T_h = 1.2 for automated (spec 5.1) */
} cp_idm_params;

/* The paper's Table III values, with T = 1.5 s (the mean of U[1, 2], spec 5.1). */
cp_idm_params cp_idm_defaults(void);

/* Checks every range above. Returns CP_OK, or CP_EINVAL with the reason in d. */
int cp_idm_check(const cp_idm_params *p, cp_diag *d);

/* The desired gap s*(v, dv) [m] for own speed v_mps >= 0 and approach rate
** dv_mps = v - v_lead (positive when closing). Never below s_0. */
double cp_idm_desired_gap(const cp_idm_params *p, double v_mps, double dv_mps);

/* The IDM acceleration [m/s^2] for own speed v_mps >= 0, bumper-to-bumper gap gap_m and
** approach rate dv_mps = v - v_lead. When has_leader is 0, gap_m and dv_mps are ignored and
** the free-road law a [1 - (v/v_d)^delta] is returned. Gaps below CP_IDM_MIN_GAP_M count as
** that gap. The result is not floored: callers apply their own physical limit. */
double cp_idm_accel(const cp_idm_params *p, double v_mps, double gap_m, double dv_mps,
                    int has_leader);

/* The equilibrium gap s_e(v) [m] at which a follower at steady speed v_mps behind a leader
** at the same speed has zero IDM acceleration; INFINITY when v_mps >= v_d. */
double cp_idm_equilibrium_gap(const cp_idm_params *p, double v_mps);

#endif
