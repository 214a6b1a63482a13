/*
** human.h: the paper's human driver (spec 6.1-6.3, paper section "Modeling Human-Driven
** Vehicle Behavior", Table III): an IDM driver with a reaction dead time, a TTC-switched
** emergency mode and HDM-style estimation errors.
**
** Every step of dt (spec 6.2, 6.3):
**  1. the two estimation-error processes advance, each an Ornstein-Uhlenbeck process
**     w <- exp(-dt/tau_p) w + sqrt(2 dt / tau_p) eta, eta ~ N(0, 1), drawn from the
**     driver's own stream (Treiber, Kesting & Helbing 2006; the paper's Eq. error3 with the
**     decay sign corrected, spec 6.5 item 1);
**  2. the driver perceives gap_est = s exp(V_s w_s) and dv_est = dv + s sigma_r w_l (the
**     paper's Eq. error2 with its lost "+" restored, spec 6.5 item 2), or the true s and dv
**     when the caller sets `exact` (a CHV following a connected vehicle, spec 6.3);
**  3. the IDM command on the perceived state and the driver's own speed enters a FIFO of
**     D = tau_r / dt commands (9 at 0.9 s and 0.1 s): the command computed now is applied
**     D steps later;
**  4. the applied acceleration is the command leaving the FIFO, floored at -b_e ("normal
**     mode"); but while the time to collision on true current states,
**     TTC = s / (v - v_lead) when v > v_lead, is below ttc_s, the driver is in "emergency
**     mode" and applies -b_e at once (reading A, spec 6.2) or, as an option, the undelayed
**     command of this step floored at -b_e (reading B). The FIFO keeps running in both
**     modes. Reading B's "current states" are read here as this step's perceived
**     states (the driver still misjudges, only without delay); spec 6.2 does not say
**     whether they are true or perceived.
** Humans are point masses: the returned acceleration acts over this step directly (no
** powertrain lag); cp_human_next_speed() integrates it ballistically with v >= 0 (spec 0).
*/
#ifndef CP_HUMAN_H
#define CP_HUMAN_H

#include "cp_err.h"
#include "cp_rng.h"
#include "idm.h"

/* Longest reaction delay line, in steps (tau_r / dt must stay below this). */
#define CP_HUMAN_MAX_DELAY_STEPS 64

/* Which human model the run uses for THVs and CHVs (config key human.model). */
typedef enum cp_human_model {
    CP_HUMAN_MODEL_SUMO = 0, /* SUMO's own EIDM vType (approximation, spec 6.6) */
    CP_HUMAN_MODEL_PAPER = 1 /* this module, driven through TraCI speed commands */
} cp_human_model;

/* Names indexed by cp_human_model: "sumo", "paper", then NULL. */
extern const char *const cp_human_model_names[];

/* The emergency action (config key human.emergency, spec 6.2). */
typedef enum cp_human_emergency {
    CP_HUMAN_EMERGENCY_BRAKE = 0, /* reading A (chosen): constant -b_e, no delay */
    CP_HUMAN_EMERGENCY_IDM = 1    /* reading B: max(-b_e, undelayed IDM of this step) */
} cp_human_emergency;

/* Names indexed by cp_human_emergency: "brake", "idm", then NULL. */
extern const char *const cp_human_emergency_names[];

/* Parameters shared by every driver. idm.t_s is ignored by the step: each driver's own
** headway T lives in its state (cp_human_init). */
typedef struct cp_human_params {
    cp_idm_params idm;    /* v_d, s_0, a, b, delta of paper Table III (spec 6.4) */
    double tau_r_s;       /* reaction dead time tau_r [s] [0, 5], Table III: 0.9; a whole
                          ** number of steps */
    double ttc_s;         /* emergency TTC threshold [s] [0, 20], Table III: 3.6 */
    double b_e_mps2;      /* emergency deceleration b_e [m/s^2] (0, 20], Table III: 8 */
    double v_s;           /* gap estimation error scale V_s [-] [0, 1], Table III: 0.05 */
    double sigma_r_per_s; /* relative-speed error sigma_r [1/s] [0, 1], Table III: 0.01 */
    double tau_p_s;       /* error persistence time tau_p [s] (0, 1000], Table III: 20 */
    int emergency;        /* cp_human_emergency, default CP_HUMAN_EMERGENCY_BRAKE */
} cp_human_params;

/* One driver's memory, owned by the caller. Filled by cp_human_init. */
typedef struct cp_human_state {
    double t_s;                               /* this driver's headway T [s] */
    double w_s;                               /* gap error process [-] */
    double w_l;                               /* relative-speed error process [-] */
    double fifo[CP_HUMAN_MAX_DELAY_STEPS];    /* pending commands [m/s^2], oldest at head */
    int head;                                 /* index of the oldest command */
    int delay_steps;                          /* D = tau_r / dt [-] */
    int emergency;                            /* 1 when the last step was in emergency */
} cp_human_state;

/* What the driver's situation truly is this step (ground truth, before perception). */
typedef struct cp_human_input {
    int has_leader;    /* 1 when there is a leader ahead in the lane */
    double gap_m;      /* true bumper-to-bumper gap s [m] (ignored without a leader) */
    double v_lead_mps; /* true leader speed [m/s] (ignored without a leader) */
    int exact;         /* 1: perceive s and dv without error (CHV behind a connected leader) */
} cp_human_input;

/* Optional diagnostics of one step. */
typedef struct cp_human_info {
    int emergency;       /* 1 when TTC < ttc_s this step */
    double ttc_s;        /* TTC on true states [s], INFINITY when not closing */
    double gap_est_m;    /* perceived gap [m] (INFINITY without a leader) */
    double dv_est_mps;   /* perceived approach rate v - v_lead [m/s] (0 without a leader) */
    double cmd_mps2;     /* IDM command computed this step (enters the FIFO) [m/s^2] */
    double a_mps2;       /* acceleration applied this step [m/s^2] (the return value) */
} cp_human_info;

/* The paper's Table III values (spec 6.4), emergency reading A. */
cp_human_params cp_human_defaults(void);

/* Checks every range, and that tau_r is a whole number of dt_s steps that fits the FIFO.
** Returns CP_OK, or CP_EINVAL with the reason in d. */
int cp_human_check(const cp_human_params *p, double dt_s, cp_diag *d);

/* Initialises one driver with its own headway t_s (drawn by the caller from U[t_min,
** t_max], Table III) and every pending command equal to a0_mps2 (its steady-state
** acceleration, usually 0 or the IDM value of its initial state, so the first D steps do
** not jump). Draws w_s(0) and w_l(0) from N(0, 1) from rng, the driver's own stream
** (CP_RNG_HUMAN). p must have passed cp_human_check for dt_s. */
void cp_human_init(cp_human_state *st, const cp_human_params *p, double t_s, double dt_s,
                   double a0_mps2, cp_rng *rng);

/* Advances the two error processes by one step of dt_s, drawing eta_s then eta_l from rng.
** cp_human_step calls it; it is public for tests and for callers that hold a driver out of
** the loop but want its errors to keep their statistics. */
void cp_human_update_errors(cp_human_state *st, const cp_human_params *p, double dt_s,
                            cp_rng *rng);

/* Time to collision [s] on the given states: gap_m / (v_mps - v_lead_mps) when
** v_mps > v_lead_mps, INFINITY otherwise. */
double cp_human_ttc(double gap_m, double v_mps, double v_lead_mps);

/* One step of dt_s (the step given to cp_human_init, which sized the FIFO) of one driver
** at own speed v_mps >= 0, in the order given at the top of this file. Two normal deviates
** are drawn from rng every step, whatever the situation, so the stream never shifts.
** Returns the acceleration [m/s^2] to apply over this step: at least -b_e, and never
** negative at standstill (v_mps <= 0). info may be NULL. */
double cp_human_step(const cp_human_params *p, cp_human_state *st, const cp_human_input *in,
                     double v_mps, cp_rng *rng, double dt_s, cp_human_info *info);

/* Speed at the end of a step [m/s]: max(0, v_mps + a_mps2 dt_s) (ballistic, spec 0). */
double cp_human_next_speed(double v_mps, double a_mps2, double dt_s);

struct cp_human_cfg;
/* Builds the parameters from the [human] config section (config.h). The IDM exponent is
** the paper's fixed 4, and idm.t_s is set to the mean of [t_min_s, t_max_s] (each driver's
** own T is given to cp_human_init). */
cp_human_params cp_human_params_from_cfg(const struct cp_human_cfg *c);

#endif
