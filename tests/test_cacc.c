/* test_cacc.c: CACC feed-forward F(s) = (tau s + 1)/(T_h s + 1), exact ZOH (spec 1.3). */
#include "test_util.h"

#include "cacc.h"

#define DT 0.1

static cp_cacc_state fresh(void) {
    cp_acc_params acc = cp_acc_defaults();
    cp_pt_params pt = cp_pt_defaults();
    cp_cacc_state st;
    cp_cacc_init(&st, &acc, &pt, DT);
    return st;
}

/* Spec 1.3 (a): psi = exp(-0.1/1.2) = 0.920044, f = 0.416667 a + 0.583333 y. */
static void test_coefficients(void **state) {
    (void)state;
    cp_cacc_state st = fresh();
    assert_near(st.psi, 0.920044, 5e-7);
    assert_near(st.direct, 0.416667, 5e-7);
    assert_near(1.0 - st.direct, 0.583333, 5e-7);
    assert_near(st.y_mps2, 0.0, 0.0);
}

/* Unit step from rest. The ZOH is exact for a held input, so the samples equal the
** continuous step response of F: f(t) = 1 - (1 - tau/T_h) exp(-t/T_h), at t = k dt. */
static void test_step_response_is_exact(void **state) {
    (void)state;
    cp_cacc_state st = fresh();
    for (int k = 0; k <= 100; k++) {
        double t = k * DT;
        double expect = 1.0 - (1.0 - 0.5 / 1.2) * exp(-t / 1.2);
        assert_near(cp_cacc_ff_step(&st, 1.0), expect, 1e-12);
    }
}

/* DC gain 1: a constant input is passed through unchanged once the filter has settled. */
static void test_dc_gain_one(void **state) {
    (void)state;
    cp_cacc_state st = fresh();
    double f = 0.0;
    for (int k = 0; k < 2000; k++) {
        f = cp_cacc_ff_step(&st, -1.7);
    }
    assert_near(f, -1.7, 1e-9);
}

/* Entry at steady state: the output is the input at once and stays there. */
static void test_enter_steady_state(void **state) {
    (void)state;
    cp_cacc_state st = fresh();
    cp_cacc_enter(&st, 0.8);
    for (int k = 0; k < 50; k++) {
        assert_near(cp_cacc_ff_step(&st, 0.8), 0.8, 1e-12);
    }
}

/* Zero command at the desired gap with matched speeds and zero accelerations. */
static void test_equilibrium(void **state) {
    (void)state;
    cp_acc_params p = cp_acc_defaults();
    for (double v = 0.0; v <= 24.0; v += 3.0) {
        cp_cacc_state st = fresh();
        cp_cacc_enter(&st, 0.0);
        cp_leader_obs ld = {.found = 1, .gap_m = 2.0 + 1.2 * v, .range_rate_mps = 0.0};
        for (int k = 0; k < 20; k++) {
            assert_near(cp_cacc_command(&p, &st, &ld, v, 0.0, 0.0), 0.0, 1e-12);
        }
    }
}

/* u = min(feedback + f, cruise), the ACC rule; with no leader, cruise and no filter step. */
static void test_command_rule(void **state) {
    (void)state;
    cp_acc_params p = cp_acc_defaults();
    cp_cacc_state st = fresh();
    cp_cacc_enter(&st, -1.0);
    /* 2 m short at 20 m/s: feedback 0.3 * (-2) = -0.6, plus f = -1 */
    cp_leader_obs ld = {.found = 1, .gap_m = 24.0, .range_rate_mps = 0.0};
    assert_near(cp_cacc_command(&p, &st, &ld, 20.0, 0.0, -1.0), -1.6, 1e-12);
    /* far behind: 0.3 * 20 + 1 = 7 is capped by cruise 0.4 * (25 - 20) = 2 */
    cp_cacc_enter(&st, 1.0);
    cp_leader_obs far = {.found = 1, .gap_m = 46.0, .range_rate_mps = 0.0};
    assert_near(cp_cacc_command(&p, &st, &far, 20.0, 0.0, 1.0), 2.0, 1e-12);
    cp_leader_obs none = {.found = 0};
    double y = st.y_mps2;
    assert_near(cp_cacc_command(&p, &st, &none, 20.0, 0.0, 5.0), 2.0, 1e-12);
    assert_near(st.y_mps2, y, 0.0);
}

/* ACC and CACC agree when the predecessor does not accelerate (switch at equilibrium). */
static void test_matches_acc_without_feedforward(void **state) {
    (void)state;
    cp_acc_params p = cp_acc_defaults();
    cp_cacc_state st = fresh();
    double gaps[] = {10.0, 20.0, 26.0, 30.0, 60.0};
    double rates[] = {-2.0, -0.5, 0.0, 0.7};
    for (size_t i = 0; i < 5; i++) {
        for (size_t j = 0; j < 4; j++) {
            cp_leader_obs ld = {.found = 1, .gap_m = gaps[i], .range_rate_mps = rates[j]};
            assert_near(cp_cacc_command(&p, &st, &ld, 20.0, 0.3, 0.0),
                        cp_acc_command(&p, &ld, 20.0, 0.3), 1e-12);
        }
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coefficients),
        cmocka_unit_test(test_step_response_is_exact),
        cmocka_unit_test(test_dc_gain_one),
        cmocka_unit_test(test_enter_steady_state),
        cmocka_unit_test(test_equilibrium),
        cmocka_unit_test(test_command_rule),
        cmocka_unit_test(test_matches_acc_without_feedforward),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
