/* test_idm.c: IDM free road, desired gap, equilibrium and braking signs (spec 6.1). */
#include "test_util.h"

#include "idm.h"

/* The paper's Table III values with T = 1.5 s, written out here so that a change of the
** library defaults is caught by test_defaults rather than silently absorbed. */
static cp_idm_params table3(void) {
    cp_idm_params p = {.v_d_mps = 25, .s0_m = 2, .a_mps2 = 4, .b_mps2 = 4, .delta = 4,
                       .t_s = 1.5};
    return p;
}

static void test_defaults(void **state) {
    (void)state;
    cp_idm_params p = cp_idm_defaults();
    assert_near(p.v_d_mps, 25, 0);
    assert_near(p.s0_m, 2, 0);
    assert_near(p.a_mps2, 4, 0);
    assert_near(p.b_mps2, 4, 0);
    assert_near(p.delta, 4, 0);
    assert_near(p.t_s, 1.5, 0);
    assert_int_equal(cp_idm_check(&p, NULL), CP_OK);
    p.t_s = 0;
    assert_int_equal(cp_idm_check(&p, NULL), CP_EINVAL);
}

static void test_free_road(void **state) {
    (void)state;
    cp_idm_params p = table3();
    /* a [1 - (v/v_d)^4] by hand: 4, 4 (1 - 1/16) = 3.75, 0, 4 (1 - 1.2^4) = -4.2944 */
    assert_near(cp_idm_accel(&p, 0, 0, 0, 0), 4.0, 1e-12);
    assert_near(cp_idm_accel(&p, 12.5, 0, 0, 0), 3.75, 1e-12);
    assert_near(cp_idm_accel(&p, 25, 0, 0, 0), 0.0, 1e-12);
    assert_near(cp_idm_accel(&p, 30, 0, 0, 0), -4.2944, 1e-12);
    /* without a leader the gap and approach rate are ignored */
    assert_near(cp_idm_accel(&p, 12.5, 1.0, 50.0, 0), 3.75, 1e-12);
    /* a general exponent: delta = 2 gives 4 (1 - 1/4) = 3 at half the desired speed */
    p.delta = 2;
    assert_near(cp_idm_accel(&p, 12.5, 0, 0, 0), 3.0, 1e-12);
}

static void test_desired_gap(void **state) {
    (void)state;
    cp_idm_params p = table3();
    /* s* = s0 + max(0, vT + v dv / (2 sqrt(ab))), 2 sqrt(ab) = 8 */
    assert_near(cp_idm_desired_gap(&p, 20, 0), 2 + 30, 1e-12);
    assert_near(cp_idm_desired_gap(&p, 20, 4), 2 + 30 + 10, 1e-12);
    assert_near(cp_idm_desired_gap(&p, 20, -10), 2 + 30 - 25, 1e-12);
    assert_near(cp_idm_desired_gap(&p, 20, -20), 2, 1e-12); /* the max(0, .) floor */
    assert_near(cp_idm_desired_gap(&p, 0, 5), 2, 1e-12);
}

static void test_equilibrium(void **state) {
    (void)state;
    cp_idm_params p = table3();
    /* s_e = (s0 + vT) / sqrt(1 - (v/v_d)^4): at 20 m/s, 32 / sqrt(0.5904) */
    assert_near(cp_idm_equilibrium_gap(&p, 20), 32.0 / sqrt(0.5904), 1e-9);
    for (double v = 0.5; v < 25; v += 0.5) {
        double se = (2 + 1.5 * v) / sqrt(1 - pow(v / 25, 4));
        assert_near(cp_idm_equilibrium_gap(&p, v), se, 1e-9 * se);
        assert_near(cp_idm_accel(&p, v, se, 0, 1), 0.0, 1e-10);
    }
    assert_true(isinf(cp_idm_equilibrium_gap(&p, 25)));
    assert_true(isinf(cp_idm_equilibrium_gap(&p, 26)));
    /* standstill: s_e = s0 */
    assert_near(cp_idm_equilibrium_gap(&p, 0), 2.0, 1e-12);
}

static void test_table(void **state) {
    (void)state;
    cp_idm_params p = table3();
    struct {
        double v, gap, dv, expect;
    } rows[] = {
        {20, 30, 0, 4 * (0.5904 - (32.0 / 30) * (32.0 / 30))},
        {20, 40, 4, 4 * (0.5904 - (42.0 / 40) * (42.0 / 40))},
        {10, 20, -2, 4 * (1 - 0.0256 - (14.5 / 20) * (14.5 / 20))}, /* s* = 2 + 15 - 2.5 */
        {0, 4, 0, 4 * (1 - 0.25)},                                  /* (2/4)^2 */
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        assert_near(cp_idm_accel(&p, rows[i].v, rows[i].gap, rows[i].dv, 1), rows[i].expect,
                    1e-12);
    }
}

static void test_braking_signs(void **state) {
    (void)state;
    cp_idm_params p = table3();
    double v = 20, se = cp_idm_equilibrium_gap(&p, v);
    assert_true(cp_idm_accel(&p, v, se - 5, 0, 1) < 0);  /* too close: brake */
    assert_true(cp_idm_accel(&p, v, se + 5, 0, 1) > 0);  /* too far: accelerate */
    assert_true(cp_idm_accel(&p, v, se, 2, 1) < 0);      /* closing: brake */
    assert_true(cp_idm_accel(&p, v, se, -2, 1) > 0);     /* opening: accelerate */
    /* more closing, harder braking; a smaller gap, harder braking */
    assert_true(cp_idm_accel(&p, v, se, 6, 1) < cp_idm_accel(&p, v, se, 3, 1));
    assert_true(cp_idm_accel(&p, v, 10, 0, 1) < cp_idm_accel(&p, v, 20, 0, 1));
    /* touching or overlapping: finite and very strong braking, never NaN */
    double a0 = cp_idm_accel(&p, v, 0, 0, 1), an = cp_idm_accel(&p, v, -3, 0, 1);
    assert_true(isfinite(a0) && a0 < -1000);
    assert_near(an, a0, 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),    cmocka_unit_test(test_free_road),
        cmocka_unit_test(test_desired_gap), cmocka_unit_test(test_equilibrium),
        cmocka_unit_test(test_table),       cmocka_unit_test(test_braking_signs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
