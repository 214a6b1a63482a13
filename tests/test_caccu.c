/* test_caccu.c: CACCu estimator Gamma (Tustin) and feed-forward F Gamma (spec 2). */
#include <complex.h>

#include "test_util.h"

#include "caccu.h"

#define DT 0.1

static cp_caccu_state fresh(void) {
    cp_caccu_params p = cp_caccu_defaults();
    cp_acc_params acc = cp_acc_defaults();
    cp_pt_params pt = cp_pt_defaults();
    cp_caccu_state st;
    cp_caccu_init(&st, &p, &acc, &pt, DT);
    return st;
}

/* Continuous Gamma(j w), spec 2.1 closed form: alpha 0.76, beta 0.51, kappa 1/0.57. */
static double gamma_continuous(double w) {
    double ak = 0.76 / 0.57, ab = 0.76 + 0.51;
    double complex s = I * w;
    return cabs((0.51 * s + ak) / (s * s + ab * s + ak));
}

/* The coefficients listed in spec 2.2 for dt = 0.1 s. */
static void test_tustin_coefficients(void **state) {
    (void)state;
    cp_caccu_params p = cp_caccu_defaults();
    cp_biquad q = cp_caccu_gamma_tustin(&p, DT);
    assert_near(q.b0, 0.0270270, 5e-8);
    assert_near(q.b1, 0.0062490, 5e-8);
    assert_near(q.b2, -0.0207780, 5e-8);
    assert_near(-q.a1, 1.8684581, 5e-8);
    assert_near(-q.a2, -0.8809561, 5e-8);
    /* DC gain 1: Gamma(z = 1) = (b0 + b1 + b2) / (1 + a1 + a2) */
    assert_near((q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2), 1.0, 1e-12);
}

/* Spec 2.1: max |Gamma(j w)| = 1.134 at 0.79 rad/s. Tustin maps w_a = (2/dt) tan(w dt/2)
** to w, so the implemented estimator, driven by a sampled sinusoid, must reproduce
** |Gamma(j w_a)| at every w; this checks the running biquad, not just its coefficients. */
static void test_frequency_response(void **state) {
    (void)state;
    double best = 0.0, best_w = 0.0;
    for (double w = 0.05; w < 5.0; w *= 1.001) {
        double g = gamma_continuous(w);
        if (g > best) {
            best = g;
            best_w = w;
        }
    }
    assert_near(best, 1.134, 5e-4);
    assert_near(best_w, 0.79, 0.01);
    double ws[] = {0.2, 0.79, 2.0};
    for (size_t i = 0; i < 3; i++) {
        cp_caccu_state st = fresh();
        double w = ws[i], amp = 0.0;
        int n = (int)(200.0 / DT);
        for (int k = 0; k < n; k++) {
            double y = cp_caccu_estimate_step(&st, sin(w * k * DT));
            if (k > n / 2 && fabs(y) > amp) {
                amp = fabs(y);
            }
        }
        double wa = 2.0 / DT * tan(w * DT / 2.0);
        assert_near(amp, gamma_continuous(wa), 2e-3);
    }
}

/* DC gain 1 of the whole cascade, and a steady-state entry with no transient. */
static void test_dc_and_entry(void **state) {
    (void)state;
    cp_caccu_state st = fresh();
    double f = 0.0;
    for (int k = 0; k < 3000; k++) {
        f = cp_caccu_ff_step(&st, 1.3);
    }
    assert_near(f, 1.3, 1e-9);
    cp_caccu_state e = fresh();
    cp_caccu_enter(&e, -2.0);
    for (int k = 0; k < 100; k++) {
        assert_near(cp_caccu_ff_step(&e, -2.0), -2.0, 1e-12);
    }
}

/* Step response of the estimator: starts at b0 (Tustin has a direct term), overshoots
** like the underdamped human it models (poles -0.635 +- 0.964j, damping 0.55), and settles
** at 1. */
static void test_estimator_step(void **state) {
    (void)state;
    cp_caccu_state st = fresh();
    double first = cp_caccu_estimate_step(&st, 1.0), peak = first, last = first;
    for (int k = 1; k < 400; k++) {
        last = cp_caccu_estimate_step(&st, 1.0);
        peak = fmax(peak, last);
    }
    assert_near(first, 0.0270270, 5e-8);
    assert_true(peak > 1.05);
    assert_near(last, 1.0, 1e-6);
}

/* Zero command at the desired gap with matched speeds and zero accelerations. */
static void test_equilibrium(void **state) {
    (void)state;
    cp_acc_params p = cp_acc_defaults();
    for (double v = 0.0; v <= 24.0; v += 4.0) {
        cp_caccu_state st = fresh();
        cp_caccu_enter(&st, 0.0);
        cp_leader_obs ld = {.found = 1, .gap_m = 2.0 + 1.2 * v, .range_rate_mps = 0.0};
        for (int k = 0; k < 20; k++) {
            assert_near(cp_caccu_command(&p, &st, &ld, v, 0.0, 0.0), 0.0, 1e-12);
        }
    }
}

/* Feedback to the immediate predecessor plus f', capped by cruise. */
static void test_command_rule(void **state) {
    (void)state;
    cp_acc_params p = cp_acc_defaults();
    cp_caccu_state st = fresh();
    cp_caccu_enter(&st, -0.5);
    cp_leader_obs ld = {.found = 1, .gap_m = 26.0, .range_rate_mps = -1.0};
    /* feedback 0.7 * (-1) = -0.7, f' = -0.5 at steady state */
    assert_near(cp_caccu_command(&p, &st, &ld, 20.0, 0.0, -0.5), -1.2, 1e-12);
    cp_leader_obs none = {.found = 0};
    assert_near(cp_caccu_command(&p, &st, &none, 24.0, 0.0, -0.5), 0.4, 1e-12);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tustin_coefficients),
        cmocka_unit_test(test_frequency_response),
        cmocka_unit_test(test_dc_and_entry),
        cmocka_unit_test(test_estimator_step),
        cmocka_unit_test(test_equilibrium),
        cmocka_unit_test(test_command_rule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
