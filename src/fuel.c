/* fuel.c: VT-CPFM-1 fuel rate (see fuel.h, spec 7). */
#include "fuel.h"

cp_fuel_params cp_fuel_defaults(void) {
    cp_fuel_params p = {.mass_kg = 1453.0,
                        .cd = 0.30,
                        .ch = 1.0,
                        .af_m2 = 2.32,
                        .eta_d = 0.92,
                        .cr = 1.75,
                        .c1_h_per_km = 0.0328,
                        .c2 = 4.575,
                        .rho_kg_per_m3 = 1.2256,
                        .g_mps2 = 9.8066,
                        .grade = 0.0,
                        .lambda = 0.04,
                        .alpha0_l_per_s = 4.7738e-4,
                        .alpha1_l_per_kj = 5.363e-5,
                        .alpha2_l_per_kj_kw = 1.0e-6};
    return p;
}

/* Checks lo < x <= hi (lo_open) or lo <= x <= hi; NaN fails both. */
static int in_range(double x, double lo, double hi, int lo_open) {
    return (lo_open ? x > lo : x >= lo) && x <= hi;
}

int cp_fuel_check(const cp_fuel_params *p, cp_diag *d) {
    struct {
        const char *name;
        double x, lo, hi;
        int lo_open;
    } rows[] = {
        {"mass_kg", p->mass_kg, 0, 1e5, 1},
        {"cd", p->cd, 0, 2, 1},
        {"ch", p->ch, 0, 1, 1},
        {"af_m2", p->af_m2, 0, 20, 1},
        {"eta_d", p->eta_d, 0, 1, 1},
        {"cr", p->cr, 0, 10, 0},
        {"c1_h_per_km", p->c1_h_per_km, 0, 1, 0},
        {"c2", p->c2, 0, 50, 0},
        {"rho_kg_per_m3", p->rho_kg_per_m3, 0, 2, 1},
        {"g_mps2", p->g_mps2, 0, 20, 1},
        {"grade", p->grade, -0.3, 0.3, 0},
        {"lambda", p->lambda, 0, 1, 0},
        {"alpha0_l_per_s", p->alpha0_l_per_s, 0, 1, 0},
        {"alpha1_l_per_kj", p->alpha1_l_per_kj, 0, 1, 0},
        {"alpha2_l_per_kj_kw", p->alpha2_l_per_kj_kw, 0, 1, 0},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        if (!in_range(rows[i].x, rows[i].lo, rows[i].hi, rows[i].lo_open)) {
            return cp_diag_set(d, CP_EINVAL, NULL, 0, "fuel.%s = %g is outside %s%g, %g]",
                               rows[i].name, rows[i].x, rows[i].lo_open ? "(" : "[",
                               rows[i].lo, rows[i].hi);
        }
    }
    return CP_OK;
}

/* The model is written in km/h: 25.92 = 2 * 3.6^2 turns rho/2 v^2 (v in km/h) into N. */
#define CP_FUEL_AERO_KMH2 25.92
/* C_r is tabulated per 1000 (rolling force per unit weight, times 1000). */
#define CP_FUEL_CR_SCALE 1000.0
/* P = R v / (3600 eta_d): N * km/h / 3600 = kW. */
#define CP_FUEL_KW_PER_N_KMH 3600.0

static double resistance_kmh(const cp_fuel_params *p, double v_kmh) {
    double weight_n = p->g_mps2 * p->mass_kg;
    double aero_n_per_kmh2 =
        p->rho_kg_per_m3 / CP_FUEL_AERO_KMH2 * p->cd * p->ch * p->af_m2;
    double aero = aero_n_per_kmh2 * v_kmh * v_kmh;
    double rolling =
        weight_n * p->cr / CP_FUEL_CR_SCALE * (p->c1_h_per_km * v_kmh + p->c2);
    return aero + rolling + weight_n * p->grade;
}

double cp_fuel_resistance_n(const cp_fuel_params *p, double v_mps) {
    return resistance_kmh(p, v_mps * CP_FUEL_KMH_PER_MPS);
}

double cp_fuel_power_kw(const cp_fuel_params *p, double v_mps, double a_mps2) {
    double v_kmh = v_mps * CP_FUEL_KMH_PER_MPS;
    double force_n = resistance_kmh(p, v_kmh) + (1.0 + p->lambda) * p->mass_kg * a_mps2;
    return force_n / (CP_FUEL_KW_PER_N_KMH * p->eta_d) * v_kmh;
}

double cp_fuel_rate_l_per_s(const cp_fuel_params *p, double v_mps, double a_mps2) {
    double pw = cp_fuel_power_kw(p, v_mps, a_mps2);
    if (pw < 0.0) {
        return p->alpha0_l_per_s;
    }
    return p->alpha0_l_per_s + p->alpha1_l_per_kj * pw + p->alpha2_l_per_kj_kw * pw * pw;
}
