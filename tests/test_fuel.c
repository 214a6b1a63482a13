/* test_fuel.c: VT-CPFM-1 against values computed by hand from the spec 7 table. */
#include "test_util.h"

#include <string.h>

#include "fuel.h"

/* Shared hand-computed constants (light-duty set):
**   weight m g = 1453 * 9.8066 = 14248.99 N
**   rolling factor m g C_r / 1000 = 14248.99 * 0.00175 = 24.9357 N
**   aero factor rho / 25.92 C_D A_f = 1.2256 / 25.92 * 0.30 * 2.32 = 0.0329097 N/(km/h)^2
**   P denominator 3600 eta_d = 3312 */

static void test_spec_sanity_check_25_mps(void **state) {
    (void)state;
    cp_fuel_params p = cp_fuel_defaults();
    /* v = 25 m/s = 90 km/h: aero 0.0329097 * 8100 = 266.57 N; rolling
    ** 24.9357 * (0.0328 * 90 + 4.575) = 24.9357 * 7.527 = 187.69 N;
    ** R = 454.26 N (spec: 454).
    ** P = 454.26 * 90 / 3312 = 12.344 kW (spec: 12.3).
    ** FC = 4.7738e-4 + 5.363e-5 * 12.344 + 1e-6 * 12.344^2
    **    = 4.7738e-4 + 6.6201e-4 + 1.5237e-4 = 1.29176e-3 L/s (spec: 1.29e-3).
    ** Per distance 1.29176e-3 / 25 m = 5.167e-5 L/m = 5.17 L/100 km (spec: 5.2). */
    assert_near(cp_fuel_resistance_n(&p, 25.0), 454.26, 0.01);
    assert_near(cp_fuel_power_kw(&p, 25.0, 0.0), 12.344, 0.001);
    double fc = cp_fuel_rate_l_per_s(&p, 25.0, 0.0);
    assert_near(fc, 1.29176e-3, 2e-8);
    assert_near(fc / 25.0 * 1e5, 5.167, 0.001);
}

static void test_accelerating_10_mps(void **state) {
    (void)state;
    cp_fuel_params p = cp_fuel_defaults();
    /* v = 10 m/s = 36 km/h, a = 1 m/s^2: aero 0.0329097 * 1296 = 42.651 N; rolling
    ** 24.9357 * (0.0328 * 36 + 4.575) = 24.9357 * 5.7558 = 143.525 N; R = 186.176 N.
    ** Inertia 1.04 * 1453 * 1 = 1511.12 N. P = 1697.296 * 36 / 3312 = 18.4489 kW.
    ** FC = 4.7738e-4 + 5.363e-5 * 18.4489 + 1e-6 * 340.36 = 1.80715e-3 L/s. */
    assert_near(cp_fuel_resistance_n(&p, 10.0), 186.176, 0.001);
    assert_near(cp_fuel_power_kw(&p, 10.0, 1.0), 18.4489, 0.0001);
    assert_near(cp_fuel_rate_l_per_s(&p, 10.0, 1.0), 1.80715e-3, 2e-8);
}

static void test_braking_and_standstill_idle(void **state) {
    (void)state;
    cp_fuel_params p = cp_fuel_defaults();
    /* v = 20 m/s = 72 km/h, a = -2 m/s^2: R = 170.60 + 172.97 = 343.57 N, inertia
    ** -3022.24 N, P = -2678.67 * 72 / 3312 = -58.23 kW < 0, so FC = alpha_0. */
    assert_near(cp_fuel_power_kw(&p, 20.0, -2.0), -58.232, 0.001);
    assert_near(cp_fuel_rate_l_per_s(&p, 20.0, -2.0), 4.7738e-4, 1e-15);
    /* At rest R = 24.9357 * 4.575 = 114.081 N but P = R * 0 = 0 >= 0: FC = alpha_0. */
    assert_near(cp_fuel_resistance_n(&p, 0.0), 114.081, 0.001);
    assert_near(cp_fuel_power_kw(&p, 0.0, 0.0), 0.0, 1e-15);
    assert_near(cp_fuel_rate_l_per_s(&p, 0.0, 0.0), 4.7738e-4, 1e-15);
}

static void test_grade_adds_weight_component(void **state) {
    (void)state;
    cp_fuel_params p = cp_fuel_defaults();
    double flat = cp_fuel_resistance_n(&p, 15.0);
    p.grade = 0.02;
    /* + g m G = 14248.99 * 0.02 = 284.98 N */
    assert_near(cp_fuel_resistance_n(&p, 15.0) - flat, 284.98, 0.01);
}

static void test_monotone_in_speed_and_acceleration(void **state) {
    (void)state;
    cp_fuel_params p = cp_fuel_defaults();
    double prev = 0.0;
    for (double v = 1.0; v <= 35.0; v += 1.0) {
        double fc = cp_fuel_rate_l_per_s(&p, v, 0.0);
        assert_true(fc > prev);
        assert_true(cp_fuel_rate_l_per_s(&p, v, 0.5) > fc);
        prev = fc;
    }
}

static void test_check(void **state) {
    (void)state;
    cp_fuel_params p = cp_fuel_defaults();
    cp_diag d;
    cp_diag_clear(&d);
    assert_int_equal(cp_fuel_check(&p, &d), CP_OK);
    p.eta_d = 0.0;
    assert_int_equal(cp_fuel_check(&p, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "eta_d"));
    p = cp_fuel_defaults();
    p.mass_kg = NAN;
    assert_int_equal(cp_fuel_check(&p, &d), CP_EINVAL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_sanity_check_25_mps),
        cmocka_unit_test(test_accelerating_10_mps),
        cmocka_unit_test(test_braking_and_standstill_idle),
        cmocka_unit_test(test_grade_adds_weight_component),
        cmocka_unit_test(test_monotone_in_speed_and_acceleration),
        cmocka_unit_test(test_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
