/* test_rng.c: determinism, stream independence and moments of cp_rng. */
#include "test_util.h"

#include "cp_rng.h"

static void test_determinism(void **state) {
    (void)state;
    cp_rng a, b;
    cp_rng_seed(&a, 42, cp_rng_stream(CP_RNG_RADAR, 7));
    cp_rng_seed(&b, 42, cp_rng_stream(CP_RNG_RADAR, 7));
    for (int i = 0; i < 1000; i++) {
        assert_true(cp_rng_u64(&a) == cp_rng_u64(&b));
    }
}

static void test_streams_differ(void **state) {
    (void)state;
    cp_rng a, b, c;
    cp_rng_seed(&a, 42, cp_rng_stream(CP_RNG_RADAR, 7));
    cp_rng_seed(&b, 42, cp_rng_stream(CP_RNG_RADAR, 8));
    cp_rng_seed(&c, 43, cp_rng_stream(CP_RNG_RADAR, 7));
    int same_ab = 0, same_ac = 0;
    for (int i = 0; i < 1000; i++) {
        uint64_t x = cp_rng_u64(&a);
        same_ab += x == cp_rng_u64(&b);
        same_ac += x == cp_rng_u64(&c);
    }
    assert_int_equal(same_ab, 0);
    assert_int_equal(same_ac, 0);
}

static void test_normal_moments(void **state) {
    (void)state;
    cp_rng r;
    cp_rng_seed(&r, 1, cp_rng_stream(CP_RNG_TEST, 0));
    const int n = 400000;
    double s = 0, s2 = 0, s4 = 0;
    for (int i = 0; i < n; i++) {
        double x = cp_rng_normal(&r);
        s += x;
        s2 += x * x;
        s4 += x * x * x * x;
    }
    assert_near(s / n, 0.0, 0.01);
    assert_near(s2 / n, 1.0, 0.01);
    assert_near(s4 / n, 3.0, 0.05);
}

static void test_u01_range(void **state) {
    (void)state;
    cp_rng r;
    cp_rng_seed(&r, 9, 9);
    double mean = 0;
    for (int i = 0; i < 100000; i++) {
        double u = cp_rng_u01(&r);
        assert_true(u >= 0.0 && u < 1.0);
        mean += u;
    }
    assert_near(mean / 100000, 0.5, 0.005);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_determinism), cmocka_unit_test(test_streams_differ),
        cmocka_unit_test(test_normal_moments), cmocka_unit_test(test_u01_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
