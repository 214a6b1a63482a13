/* test_stability.c: string stability of the implemented planners (spec 1.3, 2.2). */
#include <complex.h>

#include "test_util.h"

#include "stability.h"

#define W_LO 0.01
#define W_HI 10.0
#define N_W 2000

static cp_stab_peak peak_of(const cp_stab_params *p, cp_stab_case c) {
    cp_stab_peak pk;
    cp_stab_sweep(p, c, W_LO, W_HI, N_W, NULL, NULL, &pk);
    return pk;
}

/* Spec 1.3 / 2.2 design properties: ACC amplifies (peak > 1), CACC does not (peak <= 1),
** and behind an OVM human CACCu amplifies less than ACC. */
static void test_design_properties(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    cp_stab_peak acc = peak_of(&p, CP_STAB_ACC);
    cp_stab_peak cacc = peak_of(&p, CP_STAB_CACC);
    cp_stab_peak acc_h = peak_of(&p, CP_STAB_ACC_HUMAN);
    cp_stab_peak caccu_h = peak_of(&p, CP_STAB_CACCU_HUMAN);
    assert_true(acc.peak_gain > 1.01);
    assert_true(cacc.peak_gain <= 1.0 + 1e-6);
    assert_true(caccu_h.peak_gain < acc_h.peak_gain);
    assert_true(acc_h.peak_gain > 1.0);
}

/* DC gain 1 for every case: at very low frequency each vehicle follows its leader. */
static void test_dc_gain(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    for (int c = 0; c < CP_STAB_CASE_COUNT; c++) {
        assert_near(cp_stab_gain(&p, (cp_stab_case)c, 1e-4), 1.0, 1e-4);
    }
}

/* The discrete ACC link against its continuous closed form (spec 1.1, 1.2):
** A_i/A_{i-1} = G (k_p + k_d s) / (s^2 + G (k_p + (k_p T_h + k_d) s + k_d T_h s^2)),
** G = exp(-t_d s)/(tau s + 1). The tick adds about one dt of dead time (half a tick for
** holding u, half for the Euler speed update v[k+1] = v[k] + a[k] dt of spec 0), so the
** code must match the closed form with t_d + dt = 0.4 s to within O(w dt), and amplify
** more than with t_d alone. The Xiao et al. rule T_h > 2 (tau + t_d) = 1.6 s is only
** necessary: at 1.2 s and at 1.6 s ACC amplifies; with these gains the continuous closed
** form has peak 0.99988 (at the band edge) only at T_h = 3 s, and so must the code. */
static void test_acc_matches_continuous(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    double ws[] = {0.05, 0.2, 0.34, 0.6, 1.0};
    for (size_t i = 0; i < 5; i++) {
        double complex s = I * ws[i];
        double complex g = cexp(-0.4 * s) / (0.5 * s + 1.0);
        double complex g0 = cexp(-0.3 * s) / (0.5 * s + 1.0);
        double complex d = s * s + g * (0.3 + (0.3 * 1.2 + 0.7) * s + 0.7 * 1.2 * s * s);
        double complex d0 = s * s + g0 * (0.3 + (0.3 * 1.2 + 0.7) * s + 0.7 * 1.2 * s * s);
        double t = cabs(g * (0.3 + 0.7 * s) / d), t0 = cabs(g0 * (0.3 + 0.7 * s) / d0);
        double gain = cp_stab_gain(&p, CP_STAB_ACC, ws[i]);
        assert_near(gain, t, 0.02 * t);
        assert_true(gain >= t0 - 1e-9);
    }
    p.acc.th_s = 1.6;
    assert_true(peak_of(&p, CP_STAB_ACC).peak_gain > 1.0);
    p.acc.th_s = 3.0;
    assert_true(peak_of(&p, CP_STAB_ACC).peak_gain <= 1.0 + 1e-6);
}

/* The OVM human alone is close to spec 2.1's continuous peak 1.134 at 0.79 rad/s (the
** discrete point-mass model at dt = 0.1 s amplifies a little more). */
static void test_human_peak(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    cp_stab_peak h = peak_of(&p, CP_STAB_HUMAN);
    assert_near(h.peak_gain, 1.134, 0.03);
    assert_near(h.peak_rad_s, 0.79, 0.08);
}

/* The transfer functions describe the code: a sinusoidal lead through the platoon
** simulation (same powertrain, planners, filters) gives the predicted amplitude ratio. */
static void test_frequency_response_matches_simulation(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    double ws[] = {0.3, 0.6, 1.2};
    for (int c = 0; c < CP_STAB_CASE_COUNT; c++) {
        /* first planner vehicle (index 1) or, behind a human, index 2 vs the lead */
        int j = (c == CP_STAB_ACC_HUMAN || c == CP_STAB_CACCU_HUMAN) ? 2 : 1;
        for (size_t i = 0; i < 3; i++) {
            cp_stab_scenario sc = cp_stab_sine_scenario(0.3, ws[i]);
            cp_stab_sim_result r;
            cp_diag d;
            assert_int_equal(cp_stab_platoon_sim(&p, (cp_stab_case)c, &sc, &r, &d), CP_OK);
            double ratio = r.v_amp_mps[j] / r.v_amp_mps[0];
            double g = cp_stab_gain(&p, (cp_stab_case)c, ws[i]);
            if (!(fabs(ratio - g) <= 0.005 * g)) {
                fail_msg("%s at %g rad/s: simulated %.6f, transfer function %.6f",
                         cp_stab_case_names[c], ws[i], ratio, g);
            }
        }
    }
}

/* Braking test: CACC keeps the spacing error smaller than ACC, CACCu smaller than ACC
** behind the same human; nobody collides. */
static void test_braking(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    cp_stab_scenario sc = cp_stab_brake_scenario();
    cp_stab_sim_result r[CP_STAB_CASE_COUNT];
    cp_diag d;
    for (int c = 0; c < CP_STAB_CASE_COUNT; c++) {
        assert_int_equal(cp_stab_platoon_sim(&p, (cp_stab_case)c, &sc, &r[c], &d), CP_OK);
        assert_true(r[c].min_gap_m > 0.0);
        assert_int_equal(r[c].n, 7);
    }
    assert_true(r[CP_STAB_ACC].max_unsafe_m > 0.0);
    assert_true(r[CP_STAB_CACC].max_unsafe_m < r[CP_STAB_ACC].max_unsafe_m);
    assert_true(r[CP_STAB_CACCU_HUMAN].max_unsafe_m < r[CP_STAB_ACC_HUMAN].max_unsafe_m);
    /* a lead braking 6 m/s at 3 m/s^2: an ACC follower must fall at least somewhat short */
    assert_int_equal(r[CP_STAB_ACC_HUMAN].is_planner[1], 0);
    assert_int_equal(r[CP_STAB_ACC_HUMAN].is_planner[2], 1);
    assert_near(r[CP_STAB_HUMAN].max_unsafe_m, 0.0, 0.0);
}

static void test_bad_scenario(void **state) {
    (void)state;
    cp_stab_params p = cp_stab_defaults();
    cp_stab_scenario sc = cp_stab_brake_scenario();
    sc.n_followers = CP_STAB_MAX_VEH;
    cp_stab_sim_result r;
    cp_diag d;
    assert_int_equal(cp_stab_platoon_sim(&p, CP_STAB_ACC, &sc, &r, &d), CP_EINVAL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_design_properties),
        cmocka_unit_test(test_dc_gain),
        cmocka_unit_test(test_acc_matches_continuous),
        cmocka_unit_test(test_human_peak),
        cmocka_unit_test(test_frequency_response_matches_simulation),
        cmocka_unit_test(test_braking),
        cmocka_unit_test(test_bad_scenario),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
