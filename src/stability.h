/*
** stability.h: string stability of the implemented planners (spec 1.3 "Design property to
** verify", spec 2.2 likewise; Xiao, Darbha & Gao 2008; Naus et al. 2010).
**
** Two views of the same discrete-time code, with noise off and the cruise cap inactive:
**
** 1. Frequency response. Every block is taken with the coefficients the runtime computes
**    (cp_pt_init: phi and D; cp_cacc_init: psi and tau/T_h; cp_caccu_gamma_tustin: the
**    biquad) and evaluated at z = exp(j w dt), q = 1/z:
**      powertrain P = (1 - phi) q^(1+D) / (1 - phi q),  a[k+1] = phi a[k] + (1-phi) u[k-D]
**      speed      I = dt q / (1 - q),                   v[k+1] = v[k] + dt a[k]
**      position   Q = q / (1 - q) (dt I + dt^2 / 2),    x[k+1] = x[k] + dt v[k] + a[k] dt^2/2
**      CACC F     = tau/T_h + (1 - tau/T_h)(1 - psi) q / (1 - psi q)
**    A follower with feedback to its predecessor p and feed-forward from a source src obeys
**      A = P [(k_p Q + k_d I) A_p + Ff A_src] / (1 + P (k_p (Q + T_h I) + k_d (I + T_h))),
**    and as every vehicle integrates the same way, X_i/X_j = A_i/A_j. The OVM human of spec
**    2.1 (linear range policy V(s) = kappa (s - s_st), point mass, no delay, the same
**    alpha, beta, kappa as the CACCu estimator: a matched human) gives
**      H = (alpha kappa Q + beta I) / (1 + alpha kappa Q + (alpha + beta) I).
**    Cases: ACC |X_i/X_{i-1}| (Ff = 0), CACC (Ff = F, src = p), ACC behind the human
**    |X_i/X_{i-2}| = H G_acc, and CACCu behind the human, (P ((k_p Q + k_d I) H + F Gamma))
**    / den, with Gamma the Tustin estimator.
**
** 2. A pure-C platoon simulation (no SUMO) with the same powertrain, planner, CACC and
**    CACCu code and the same OVM human (linear V, no clamp: the runs stay far from
**    standstill), stepped like the runtime (commands from the states at tick k, then every
**    vehicle integrates): a lead vehicle on a braking or a sinusoidal speed profile followed
**    by n vehicles (all of the planner under test, or alternating human, planner). It
**    reports, per planner vehicle, the maximum unsafe spacing error E = max_k max(0, -e[k]),
**    e = s - r - T_h v on true states (spec 8), and the speed amplitude over the last part
**    of the run. The cruise cap min(., cruise) of the planners is active here as in the
**    runtime (it is left out of the linear analysis above).
*/
#ifndef CP_STABILITY_H
#define CP_STABILITY_H

#include "acc.h"
#include "caccu.h"
#include "cp_err.h"
#include "powertrain.h"

#define CP_STAB_MAX_VEH 32

typedef enum cp_stab_case {
    CP_STAB_ACC = 0,            /* ACC behind ACC: |X_i / X_{i-1}| */
    CP_STAB_CACC = 1,           /* CACC behind a connected vehicle: |X_i / X_{i-1}| */
    CP_STAB_ACC_HUMAN = 2,      /* ACC behind an OVM human: |X_i / X_{i-2}| */
    CP_STAB_CACCU_HUMAN = 3,    /* CACCu behind an OVM human: |X_i / X_{i-2}| */
    CP_STAB_HUMAN = 4           /* the OVM human alone: |X_{i-1} / X_{i-2}| (reference) */
} cp_stab_case;

#define CP_STAB_CASE_COUNT 5

/* JSON / CSV names indexed by cp_stab_case: "acc", "cacc", "acc_behind_human",
** "caccu_behind_human", "human_ovm". */
extern const char *const cp_stab_case_names[];

typedef struct cp_stab_params {
    cp_acc_params acc;        /* ACC gains, T_h, r (acc.h) */
    cp_pt_params pt;          /* powertrain (powertrain.h) */
    cp_caccu_params caccu;    /* CACCu estimator, and the matched OVM human */
    double dt_s;              /* tick [s] (0, 1] */
    double ovm_s_st_m;        /* OVM standstill gap s_st [m] [0, 20], chosen: 2 (= s_0) */
    double length_m;          /* every vehicle's length [m] (0, 30], spec 0: 5 */
} cp_stab_params;

/* Lead-vehicle profile of a platoon simulation. */
typedef enum cp_stab_profile { CP_STAB_BRAKE = 0, CP_STAB_SINE = 1 } cp_stab_profile;

typedef struct cp_stab_scenario {
    cp_stab_profile profile;
    double v0_mps;          /* initial (and mean) lead speed [m/s] */
    double t_event_s;       /* BRAKE: start of braking [s] */
    double brake_mps2;      /* BRAKE: deceleration, positive [m/s^2] */
    double brake_s;         /* BRAKE: braking duration [s] */
    double recover_mps2;    /* BRAKE: acceleration back to v0, positive [m/s^2] */
    double amp_mps;         /* SINE: speed amplitude [m/s] */
    double w_rad_s;         /* SINE: angular frequency [rad/s] */
    double duration_s;      /* simulated time [s] */
    double measure_s;       /* amplitudes are measured over the last measure_s [s] */
    int n_followers;        /* vehicles behind the lead [-] [1, CP_STAB_MAX_VEH - 1]; with a
                               human case, odd positions are humans, even ones planners */
} cp_stab_scenario;

typedef struct cp_stab_sim_result {
    int n;                                  /* vehicles including the lead (index 0) */
    int is_planner[CP_STAB_MAX_VEH];        /* 1 for planner vehicles, 0 lead and humans */
    double unsafe_m[CP_STAB_MAX_VEH];       /* per-vehicle E_i [m] (planners, else 0) */
    double v_amp_mps[CP_STAB_MAX_VEH];      /* (max v - min v)/2 over the last measure_s */
    double max_unsafe_m;                    /* max of E_i over the planner vehicles [m] */
    double min_gap_m;                       /* smallest bumper gap of any vehicle [m] */
} cp_stab_sim_result;

typedef struct cp_stab_peak {
    double peak_gain;     /* max |gain| over the band [-] */
    double peak_rad_s;    /* where it is reached [rad/s] */
} cp_stab_peak;

/* The runtime defaults (acc, powertrain, caccu, dt 0.1 s, s_st 2 m, length 5 m). */
cp_stab_params cp_stab_defaults(void);

/* Checks p (including acc, pt and caccu). Returns CP_OK or CP_EINVAL with the reason. */
int cp_stab_check(const cp_stab_params *p, cp_diag *d);

/* The magnitude of the discrete transfer function of case c at w_rad_s [rad/s], evaluated
** at z = exp(j w dt). p must have passed cp_stab_check. */
double cp_stab_gain(const cp_stab_params *p, cp_stab_case c, double w_rad_s);

/* Evaluates case c at n >= 2 log-spaced frequencies in [w_lo, w_hi] (0 < w_lo < w_hi);
** fills w_out[i] and gain_out[i] when they are not NULL (n elements each) and returns the
** peak in *peak, refined between grid points with GSL's Brent minimiser when the largest
** grid value is interior. */
void cp_stab_sweep(const cp_stab_params *p, cp_stab_case c, double w_lo, double w_hi, int n,
                   double *w_out, double *gain_out, cp_stab_peak *peak);

/* The braking scenario of the stability tool: lead at 20 m/s brakes at 3 m/s^2 for 2 s
** from t = 5 s, then recovers at 1 m/s^2 (chosen) to 20 m/s; 6 followers; 60 s. */
cp_stab_scenario cp_stab_brake_scenario(void);

/* A sinusoidal lead: 20 m/s + amp sin(w t), 6 followers, 40 periods (at least 100 s), the
** amplitude measured over the last 10 periods. */
cp_stab_scenario cp_stab_sine_scenario(double amp_mps, double w_rad_s);

/* Simulates the platoon of case c (CP_STAB_ACC, CP_STAB_CACC: every follower runs that
** planner; CP_STAB_ACC_HUMAN, CP_STAB_CACCU_HUMAN: humans at odd positions, ACC or CACCu
** at even ones; CP_STAB_HUMAN: humans only) through scenario sc, with noise off and exact
** V2V. Returns CP_OK, or CP_EINVAL for a bad scenario or case (reason in d). */
int cp_stab_platoon_sim(const cp_stab_params *p, cp_stab_case c, const cp_stab_scenario *sc,
                        cp_stab_sim_result *out, cp_diag *d);

#endif
