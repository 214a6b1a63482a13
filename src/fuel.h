/*
** fuel.h: instantaneous fuel rate of a light-duty car, VT-CPFM-1 (spec 7).
**
** Rakha, Ahn, Moran, Saerens & Van den Bulck (2011), "Virginia Tech Comprehensive
** Power-Based Fuel Consumption Model: model development and testing", TR-D 16(7),
** Eqs. 1-4; light-duty parameter set of Kamalanathsharma (2014), as tabulated in
** MODELS.md 7:
**
**   R  = rho/25.92 C_D C_h A_f v^2 + g m C_r/1000 (c_1 v + c_2) + g m G          [N]
**   P  = (R + (1 + lambda) m a) / (3600 eta_d) v                                 [kW]
**   FC = alpha_0 + alpha_1 P + alpha_2 P^2  if P >= 0,  alpha_0  if P < 0        [L/s]
**
** Inside R and P the speed v is in km/h (the model's native unit; 25.92 = 2 * 3.6^2); the
** public functions take m/s and convert once. Fuel over a run is sum_k FC(k) dt.
*/
#ifndef CP_FUEL_H
#define CP_FUEL_H

#include "cp_err.h"

#define CP_FUEL_KMH_PER_MPS 3.6 /* km/h per m/s [-] */

typedef struct cp_fuel_params {
    double mass_kg;          /* vehicle mass m [kg] (0, 1e5], spec 7: 1453 */
    double cd;               /* drag coefficient C_D [-] (0, 2], spec 7: 0.30 */
    double ch;               /* altitude factor 1 - 0.085 H [-] (0, 1], spec 7: 1 */
    double af_m2;            /* frontal area A_f [m^2] (0, 20], spec 7: 2.32 */
    double eta_d;            /* driveline efficiency eta_d [-] (0, 1], spec 7: 0.92 */
    double cr;               /* rolling coefficient C_r [-] [0, 10], spec 7: 1.75 */
    double c1_h_per_km;      /* rolling speed term c_1 [h/km] [0, 1], spec 7: 0.0328 */
    double c2;               /* rolling constant term c_2 [-] [0, 50], spec 7: 4.575 */
    double rho_kg_per_m3;    /* air density rho [kg/m^3] (0, 2], spec 7: 1.2256 */
    double g_mps2;           /* gravity g [m/s^2] (0, 20], spec 7: 9.8066 */
    double grade;            /* road grade G [-] [-0.3, 0.3], spec 7: 0 (flat) */
    double lambda;           /* rotating-mass factor lambda [-] [0, 1], spec 7: 0.04 */
    double alpha0_l_per_s;   /* idle fuel rate alpha_0 [L/s] [0, 1], spec 7: 4.7738e-4 */
    double alpha1_l_per_kj;  /* alpha_1 [L/(s kW)] = [L/kJ] [0, 1], spec 7: 5.363e-5 */
    double alpha2_l_per_kj_kw; /* alpha_2 [L/(s kW^2)] [0, 1], spec 7: 1.0e-6 */
} cp_fuel_params;

/* The light-duty parameter set of MODELS.md 7. */
cp_fuel_params cp_fuel_defaults(void);

/* Checks every field against the range in its comment. Returns CP_OK or CP_EINVAL with
** the offending field named in d. */
int cp_fuel_check(const cp_fuel_params *p, cp_diag *d);

/* Resistance force R [N] at speed v_mps [m/s] (v >= 0; R(0) is the grade term alone, the
** rolling term is kept at rest as in the model's equation). */
double cp_fuel_resistance_n(const cp_fuel_params *p, double v_mps);

/* Tractive power P [kW] at speed v_mps [m/s] and acceleration a_mps2 [m/s^2]; negative
** while braking or coasting hard. */
double cp_fuel_power_kw(const cp_fuel_params *p, double v_mps, double a_mps2);

/* Fuel rate FC [L/s] at speed v_mps and acceleration a_mps2: the quadratic in P for
** P >= 0, the idle rate alpha_0 for P < 0. Never negative for parameters that pass
** cp_fuel_check. */
double cp_fuel_rate_l_per_s(const cp_fuel_params *p, double v_mps, double a_mps2);

#endif
