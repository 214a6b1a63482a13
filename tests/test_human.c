/* test_human.c: the paper's human driver (spec 6.1-6.3): equilibrium, the 0.9 s dead time,
** the TTC emergency switch, the estimation-error processes and seed determinism. */
#include "test_util.h"

#include <string.h>

#include "config.h"
#include "cp_rng.h"
#include "human.h"

#define DT 0.1

/* The IDM of spec 6.1 written out independently of idm.c: Table III, headway t. */
static double idm_ref(double t, double v, double gap, double dv) {
    double ss = 2.0 + fmax(0.0, v * t + v * dv / (2.0 * sqrt(4.0 * 4.0)));
    return 4.0 * (1.0 - pow(v / 25.0, 4) - (ss / gap) * (ss / gap));
}

static void start(cp_human_state *st, const cp_human_params *p, double t_s, double a0,
                  uint64_t seed, cp_rng *rng) {
    cp_rng_seed(rng, seed, cp_rng_stream(CP_RNG_HUMAN, 0));
    cp_human_init(st, p, t_s, DT, a0, rng);
}

static void test_defaults_and_check(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    assert_near(p.tau_r_s, 0.9, 0);
    assert_near(p.ttc_s, 3.6, 0);
    assert_near(p.b_e_mps2, 8, 0);
    assert_near(p.v_s, 0.05, 0);
    assert_near(p.sigma_r_per_s, 0.01, 0);
    assert_near(p.tau_p_s, 20, 0);
    assert_near(p.idm.v_d_mps, 25, 0);
    assert_int_equal(cp_human_check(&p, DT, NULL), CP_OK);
    cp_human_params bad = p;
    bad.tau_r_s = 0.95; /* not a whole number of 0.1 s steps */
    assert_int_equal(cp_human_check(&bad, DT, NULL), CP_EINVAL);
    bad = p;
    bad.tau_p_s = 0;
    assert_int_equal(cp_human_check(&bad, DT, NULL), CP_EINVAL);
    cp_rng rng;
    cp_human_state st;
    start(&st, &p, 1.5, 0, 1, &rng);
    assert_int_equal(st.delay_steps, 9);
}

/* The config defaults reach the model unchanged. */
static void test_from_config(void **state) {
    (void)state;
    cp_config c;
    cp_config_defaults(&c);
    assert_int_equal(c.human.model, CP_HUMAN_MODEL_SUMO);
    cp_human_params p = cp_human_params_from_cfg(&c.human);
    cp_human_params d = cp_human_defaults();
    assert_near(p.tau_r_s, d.tau_r_s, 0);
    assert_near(p.ttc_s, d.ttc_s, 0);
    assert_near(p.b_e_mps2, d.b_e_mps2, 0);
    assert_near(p.idm.s0_m, 2, 0);
    assert_near(p.idm.a_mps2, 4, 0);
    assert_near(p.idm.b_mps2, 4, 0);
    assert_near(p.idm.v_d_mps, 25, 0);
    assert_near(p.v_s, 0.05, 0);
    assert_near(p.sigma_r_per_s, 0.01, 0);
    assert_near(p.tau_p_s, 20, 0);
    assert_int_equal(p.emergency, CP_HUMAN_EMERGENCY_BRAKE);
    cp_diag d0;
    assert_int_equal(cp_config_set(&c, "human.model=paper", &d0), CP_OK);
    assert_int_equal(c.human.model, CP_HUMAN_MODEL_PAPER);
    assert_int_equal(cp_config_set(&c, "human.emergency=idm", &d0), CP_OK);
    assert_int_equal(cp_human_params_from_cfg(&c.human).emergency, CP_HUMAN_EMERGENCY_IDM);
    assert_int_not_equal(cp_config_set(&c, "human.model=eidm", &d0), CP_OK);
}

/* At the IDM equilibrium gap with a leader at the same speed and errors off, the driver
** holds zero acceleration, step after step. */
static void test_equilibrium(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    for (double t = 1.0; t <= 2.0; t += 0.5) {
        double v = 20, se = (2 + t * v) / sqrt(1 - pow(v / 25, 4));
        cp_rng rng;
        cp_human_state st;
        start(&st, &p, t, 0.0, 7, &rng);
        cp_human_input in = {.has_leader = 1, .gap_m = se, .v_lead_mps = v, .exact = 1};
        for (int k = 0; k < 100; k++) {
            cp_human_info info;
            double a = cp_human_step(&p, &st, &in, v, &rng, DT, &info);
            assert_near(a, 0.0, 1e-10);
            assert_near(info.cmd_mps2, 0.0, 1e-10);
            assert_near(info.gap_est_m, se, 0);
            assert_int_equal(info.emergency, 0);
        }
        /* errors switched off by their scales instead of the exact flag: the same */
        cp_human_params q = p;
        q.v_s = 0;
        q.sigma_r_per_s = 0;
        in.exact = 0;
        for (int k = 0; k < 100; k++) {
            assert_near(cp_human_step(&q, &st, &in, v, &rng, DT, NULL), 0.0, 1e-10);
        }
    }
}

/* A step in the leader's speed at step k0 shows up in the applied acceleration exactly
** 9 steps (0.9 s) later, and not one step earlier. The ego's state is held fixed so the
** command sequence is a clean step. */
static void test_dead_time(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    double t = 1.5, v = 20, se = 32.0 / sqrt(0.5904);
    cp_rng rng;
    cp_human_state st;
    start(&st, &p, t, 0.0, 3, &rng);
    double expect = idm_ref(t, v, se, 5.0); /* leader drops to 15 m/s: dv = 5 */
    assert_true(expect < -1.0 && expect > -8.0);
    int k0 = 20;
    for (int k = 0; k < 60; k++) {
        cp_human_input in = {.has_leader = 1, .gap_m = se, .v_lead_mps = k < k0 ? v : 15.0,
                             .exact = 1};
        cp_human_info info;
        double a = cp_human_step(&p, &st, &in, v, &rng, DT, &info);
        assert_int_equal(info.emergency, 0); /* TTC = 41.6 / 5 = 8.3 s */
        if (k < k0 + 9) {
            assert_near(a, 0.0, 1e-10);
        } else {
            assert_near(a, expect, 1e-10);
        }
    }
}

/* TTC just above 3.6 s: normal mode, the delayed command; just below: -b_e at once. The
** delay line keeps running through the emergency. */
static void test_emergency_switch(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    double t = 1.5, v = 20, vl = 10, a0 = 0.5;
    double gap_lo = 35.9, gap_hi = 36.1; /* TTC = gap / 10 = 3.59 s and 3.61 s */
    cp_rng rng;
    cp_human_state st;
    cp_human_info info;

    start(&st, &p, t, a0, 5, &rng);
    cp_human_input hi = {.has_leader = 1, .gap_m = gap_hi, .v_lead_mps = vl, .exact = 1};
    assert_near(cp_human_step(&p, &st, &hi, v, &rng, DT, &info), a0, 1e-12);
    assert_int_equal(info.emergency, 0);
    assert_near(info.ttc_s, 3.61, 1e-12);

    start(&st, &p, t, a0, 5, &rng);
    cp_human_input lo = {.has_leader = 1, .gap_m = gap_lo, .v_lead_mps = vl, .exact = 1};
    double c_lo = idm_ref(t, v, gap_lo, 10), c_hi = idm_ref(t, v, gap_hi, 10);
    assert_true(c_lo > -8 && c_hi > -8);
    /* five emergency steps, then back to normal */
    for (int k = 0; k < 20; k++) {
        const cp_human_input *in = k < 5 ? &lo : &hi;
        double a = cp_human_step(&p, &st, in, v, &rng, DT, &info);
        double expect;
        if (k < 5) {
            expect = -8.0;                    /* emergency, no delay */
        } else if (k < 9) {
            expect = a0;                      /* initial contents of the line */
        } else if (k < 14) {
            expect = c_lo;                    /* commands computed during the emergency */
        } else {
            expect = c_hi;
        }
        assert_int_equal(info.emergency, k < 5);
        assert_near(a, expect, 1e-10);
    }

    /* reading B: the undelayed IDM of this step instead of -b_e */
    cp_human_params q = p;
    q.emergency = CP_HUMAN_EMERGENCY_IDM;
    start(&st, &q, t, a0, 5, &rng);
    assert_near(cp_human_step(&q, &st, &lo, v, &rng, DT, &info), c_lo, 1e-10);
    assert_int_equal(info.emergency, 1);
    /* a not-closing leader never triggers, however near */
    cp_human_input near = {.has_leader = 1, .gap_m = 1.0, .v_lead_mps = v, .exact = 1};
    cp_human_step(&p, &st, &near, v, &rng, DT, &info);
    assert_int_equal(info.emergency, 0);
    assert_true(isinf(info.ttc_s));
}

/* The delayed command is floored at -b_e, and a stopped car does not roll back. */
static void test_floor_and_standstill(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    cp_rng rng;
    cp_human_state st;
    start(&st, &p, 1.5, -20.0, 9, &rng);
    cp_human_input in = {.has_leader = 1, .gap_m = 5, .v_lead_mps = 20, .exact = 1};
    assert_near(cp_human_step(&p, &st, &in, 20, &rng, DT, NULL), -8.0, 0);
    start(&st, &p, 1.5, -3.0, 9, &rng);
    cp_human_input stop = {.has_leader = 1, .gap_m = 1, .v_lead_mps = 0, .exact = 1};
    assert_near(cp_human_step(&p, &st, &stop, 0, &rng, DT, NULL), 0.0, 0);
    assert_near(cp_human_next_speed(1.0, -8.0, DT), 0.2, 1e-12);
    assert_near(cp_human_next_speed(0.5, -8.0, DT), 0.0, 0);
    assert_near(cp_human_ttc(36, 20, 10), 3.6, 1e-12);
    assert_true(isinf(cp_human_ttc(36, 10, 10)));
}

/* The perceived gap and approach rate follow spec 6.3 with the updated processes. */
static void test_perception(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    cp_rng rng;
    cp_human_state st;
    start(&st, &p, 1.5, 0, 11, &rng);
    cp_human_input in = {.has_leader = 1, .gap_m = 40, .v_lead_mps = 18, .exact = 0};
    int differs = 0;
    for (int k = 0; k < 50; k++) {
        cp_human_info info;
        cp_human_step(&p, &st, &in, 20, &rng, DT, &info);
        assert_near(info.gap_est_m, 40 * exp(0.05 * st.w_s), 1e-12);
        assert_near(info.dv_est_mps, 2 + 40 * 0.01 * st.w_l, 1e-12);
        differs += fabs(info.gap_est_m - 40) > 1e-6;
    }
    assert_true(differs > 40);
}

/* Stationary statistics of the error processes over 400 drivers x 10^4 steps (4e6
** samples of each). phi = exp(-dt/tau_p) = 0.995012; the exact stationary variance of the
** discrete recursion is (2 dt/tau_p) / (1 - phi^2) = 1.00501 (spec: "about 1"). Standard
** errors for an AR(1) with N = 4e6 (Bartlett): variance sqrt(2 (1+phi^2)/(1-phi^2) / N)
** = 0.010; mean sqrt((1+phi)/(1-phi) / N) = 0.010; lag-h correlation
** sqrt([(1+phi^2)(1-phi^2h)/(1-phi^2) - 2h phi^2h] / N) = 0.0036 (10 s), 0.0054 (20 s);
** cross-correlation of the two processes sqrt((1+phi^2)/(1-phi^2) / N) = 0.0071.
** Tolerances are four standard errors. */
static void test_error_statistics(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    enum { DRIVERS = 400, STEPS = 10000, L1 = 100, L2 = 200 };
    static double ws[STEPS], wl[STEPS];
    double sum_s = 0, sum_l = 0, ss = 0, sl = 0, cross = 0;
    double c1_s = 0, c1_l = 0, c2_s = 0, c2_l = 0, c0_lag1 = 0;
    long n1 = 0, n2 = 0, n0 = 0;
    for (int d = 0; d < DRIVERS; d++) {
        cp_rng rng;
        cp_human_state st;
        cp_rng_seed(&rng, 2024, cp_rng_stream(CP_RNG_HUMAN, (uint64_t)d));
        cp_human_init(&st, &p, 1.5, DT, 0, &rng);
        cp_human_input none = {.has_leader = 0};
        for (int k = 0; k < STEPS; k++) {
            cp_human_step(&p, &st, &none, 20, &rng, DT, NULL);
            ws[k] = st.w_s;
            wl[k] = st.w_l;
        }
        for (int k = 0; k < STEPS; k++) {
            sum_s += ws[k];
            sum_l += wl[k];
            ss += ws[k] * ws[k];
            sl += wl[k] * wl[k];
            cross += ws[k] * wl[k];
            if (k + 1 < STEPS) {
                c0_lag1 += ws[k] * ws[k + 1];
                n0++;
            }
            if (k + L1 < STEPS) {
                c1_s += ws[k] * ws[k + L1];
                c1_l += wl[k] * wl[k + L1];
                n1++;
            }
            if (k + L2 < STEPS) {
                c2_s += ws[k] * ws[k + L2];
                c2_l += wl[k] * wl[k + L2];
                n2++;
            }
        }
    }
    double n = (double)DRIVERS * STEPS;
    double phi = exp(-DT / 20.0);
    double var_exp = (2 * DT / 20.0) / (1 - phi * phi);
    assert_near(var_exp, 1.00501, 1e-5);
    double var_s = ss / n, var_l = sl / n; /* the mean is known to be 0 */
    assert_near(sum_s / n, 0.0, 0.04);
    assert_near(sum_l / n, 0.0, 0.04);
    assert_near(var_s, var_exp, 0.04);
    assert_near(var_l, var_exp, 0.04);
    assert_near(cross / n / sqrt(var_s * var_l), 0.0, 0.03);
    assert_near(c0_lag1 / n0 / var_s, phi, 0.002);
    assert_near(c1_s / n1 / var_s, exp(-10.0 / 20.0), 0.015);
    assert_near(c1_l / n1 / var_l, exp(-10.0 / 20.0), 0.015);
    assert_near(c2_s / n2 / var_s, exp(-20.0 / 20.0), 0.022);
    assert_near(c2_l / n2 / var_l, exp(-20.0 / 20.0), 0.022);
}

/* w(0) ~ N(0, 1): over 20000 drivers the sample variance is 1 +- 4 sqrt(2/20000) = 0.04,
** the mean 0 +- 4 / sqrt(20000) = 0.028. */
static void test_initial_draw(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    double s1 = 0, s2 = 0, l2 = 0;
    int n = 20000;
    for (int d = 0; d < n; d++) {
        cp_rng rng;
        cp_human_state st;
        cp_rng_seed(&rng, 99, cp_rng_stream(CP_RNG_HUMAN, (uint64_t)d));
        cp_human_init(&st, &p, 1.5, DT, 0, &rng);
        s1 += st.w_s;
        s2 += st.w_s * st.w_s;
        l2 += st.w_l * st.w_l;
    }
    assert_near(s1 / n, 0.0, 0.028);
    assert_near(s2 / n, 1.0, 0.04);
    assert_near(l2 / n, 1.0, 0.04);
}

/* A string of 20 paper drivers (errors on, T ~ U[1, 2]) at equilibrium behind a leader
** that brakes at 6 m/s^2 for 3 s (20 -> 2 m/s), then speeds up: nobody collides and no
** speed goes negative. */
static void test_string_no_collision(void **state) {
    (void)state;
    cp_human_params p = cp_human_defaults();
    enum { N = 20 };
    double x[N + 1], v[N + 1], a[N + 1];
    cp_human_state st[N + 1];
    cp_rng r[N + 1], tr;
    cp_rng_seed(&tr, 5, cp_rng_stream(CP_RNG_DRIVER_PARAMS, 0));
    x[0] = 0;
    v[0] = 20;
    for (int i = 1; i <= N; i++) {
        double t = cp_rng_uniform(&tr, 1, 2);
        cp_rng_seed(&r[i], 5, cp_rng_stream(CP_RNG_HUMAN, (uint64_t)i));
        cp_human_init(&st[i], &p, t, DT, 0, &r[i]);
        x[i] = x[i - 1] - 5 - (2 + t * 20) / sqrt(1 - pow(20.0 / 25, 4));
        v[i] = 20;
    }
    double min_gap = INFINITY;
    for (int k = 0; k < 1200; k++) {
        double t = k * DT;
        a[0] = (t >= 20 && t < 23) ? -6 : (t >= 40 && t < 45 ? 2 : 0);
        for (int i = 1; i <= N; i++) {
            double gap = x[i - 1] - 5 - x[i];
            min_gap = fmin(min_gap, gap);
            cp_human_input in = {.has_leader = 1, .gap_m = gap, .v_lead_mps = v[i - 1]};
            a[i] = cp_human_step(&p, &st[i], &in, v[i], &r[i], DT, NULL);
        }
        for (int i = 0; i <= N; i++) {
            double vn = cp_human_next_speed(v[i], a[i], DT);
            x[i] += 0.5 * (v[i] + vn) * DT;
            v[i] = vn;
            assert_true(v[i] >= 0);
        }
    }
    assert_true(min_gap > 0);
}

static void run_driver(uint64_t seed, uint64_t stream, double *out, int n) {
    cp_human_params p = cp_human_defaults();
    cp_rng rng;
    cp_human_state st;
    cp_rng_seed(&rng, seed, stream);
    cp_human_init(&st, &p, 1.3, DT, 0, &rng);
    double v = 20, gap = 40, vl = 19;
    for (int k = 0; k < n; k++) {
        cp_human_input in = {.has_leader = 1, .gap_m = gap, .v_lead_mps = vl, .exact = 0};
        out[k] = cp_human_step(&p, &st, &in, v, &rng, DT, NULL);
        double vn = cp_human_next_speed(v, out[k], DT);
        gap += (vl - 0.5 * (v + vn)) * DT;
        v = vn;
        vl = 19 + sin(0.05 * k);
    }
}

static void test_determinism(void **state) {
    (void)state;
    enum { N = 2000 };
    static double a[N], b[N], c[N];
    run_driver(42, cp_rng_stream(CP_RNG_HUMAN, 3), a, N);
    run_driver(42, cp_rng_stream(CP_RNG_HUMAN, 3), b, N);
    run_driver(42, cp_rng_stream(CP_RNG_HUMAN, 4), c, N);
    assert_memory_equal(a, b, sizeof a);
    int differ = 0;
    for (int k = 0; k < N; k++) {
        differ += a[k] != c[k];
    }
    assert_true(differ > N / 2);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_check),
        cmocka_unit_test(test_from_config),
        cmocka_unit_test(test_equilibrium),
        cmocka_unit_test(test_dead_time),
        cmocka_unit_test(test_emergency_switch),
        cmocka_unit_test(test_floor_and_standstill),
        cmocka_unit_test(test_perception),
        cmocka_unit_test(test_error_statistics),
        cmocka_unit_test(test_initial_draw),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_string_no_collision),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
