/* test_powertrain.c: the discrete powertrain against the closed-form step response. */
#include "test_util.h"

#include "powertrain.h"

/* Step in u of size U at k = 0: the actual acceleration is 0 until the dead time has passed,
** then a(t) = U (1 - exp(-(t - t_d) / tau)) exactly at the sample instants (ZOH). */
static void test_step_response_closed_form(void **state) {
    (void)state;
    cp_pt_params p = cp_pt_defaults();
    double dt = 0.1, U = 1.5;
    assert_int_equal(cp_pt_check(&p, dt, NULL), CP_OK);
    cp_pt_state st;
    cp_pt_init(&st, &p, dt, 20.0, 0.0);
    double v = 20.0;
    for (int k = 0; k < 100; k++) {
        double a_before = st.a_mps2;
        cp_pt_step(&st, &p, U, dt);
        v += a_before * dt;
        double t = (k + 1) * dt;
        double expect = t <= p.td_s + 1e-9 ? 0.0 : U * (1.0 - exp(-(t - p.td_s) / p.tau_s));
        assert_near(st.a_mps2, expect, 1e-12);
        assert_near(st.v_mps, v, 1e-12);
    }
    /* After 10 s the lag has settled to within exp(-19.4) of U. */
    assert_near(st.a_mps2, U, 1e-6);
}

static void test_phi_and_delay(void **state) {
    (void)state;
    cp_pt_params p = cp_pt_defaults();
    cp_pt_state st;
    cp_pt_init(&st, &p, 0.1, 10.0, 0.0);
    assert_int_equal(st.delay_steps, 3);
    assert_near(st.phi, 0.818730753, 1e-9);
}

static void test_saturation(void **state) {
    (void)state;
    cp_pt_params p = cp_pt_defaults();
    assert_near(cp_pt_saturate(&p, -20.0), -8.0, 0);
    assert_near(cp_pt_saturate(&p, 9.0), 4.0, 0);
    assert_near(cp_pt_saturate(&p, 1.0), 1.0, 0);
    cp_pt_state st;
    cp_pt_init(&st, &p, 0.1, 10.0, 0.0);
    assert_near(cp_pt_step(&st, &p, 50.0, 0.1), 4.0, 0);
}

static void test_steady_state_init(void **state) {
    (void)state;
    cp_pt_params p = cp_pt_defaults();
    cp_pt_state st;
    cp_pt_init(&st, &p, 0.1, 15.0, 0.5);
    for (int k = 0; k < 20; k++) {
        cp_pt_step(&st, &p, 0.5, 0.1);
        assert_near(st.a_mps2, 0.5, 1e-12);
    }
}

static void test_no_reverse(void **state) {
    (void)state;
    cp_pt_params p = cp_pt_defaults();
    cp_pt_state st;
    cp_pt_init(&st, &p, 0.1, 1.0, -8.0);
    for (int k = 0; k < 50; k++) {
        cp_pt_step(&st, &p, -8.0, 0.1);
        assert_true(st.v_mps >= 0.0);
    }
    assert_near(st.v_mps, 0.0, 0);
    assert_true(st.a_mps2 >= 0.0);
}

static void test_check_rejects(void **state) {
    (void)state;
    cp_pt_params p = cp_pt_defaults();
    cp_diag d;
    p.td_s = 0.25;
    assert_int_equal(cp_pt_check(&p, 0.1, &d), CP_EINVAL);
    p = cp_pt_defaults();
    p.tau_s = 0.0;
    assert_int_equal(cp_pt_check(&p, 0.1, &d), CP_EINVAL);
    p = cp_pt_defaults();
    p.td_s = 0.0;
    assert_int_equal(cp_pt_check(&p, 0.1, &d), CP_OK);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_response_closed_form),
        cmocka_unit_test(test_phi_and_delay),
        cmocka_unit_test(test_saturation),
        cmocka_unit_test(test_steady_state_init),
        cmocka_unit_test(test_no_reverse),
        cmocka_unit_test(test_check_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
