/* test_svis.c: SVIS thresholds, identification logic, adoption and statistics (spec 3). */
#include "test_util.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sf_bessel.h>
#include <string.h>

#include "svis.h"

#define DT 0.1

static cp_svis_params default_params(void) {
    cp_svis_cfg cfg = cp_svis_cfg_defaults();
    cp_svis_params p;
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.1, NULL), CP_OK);
    return p;
}

/* A radar measurement with no noise of a target at (30, 0), same speed as the ego. */
static const cp_svis_radar radar0 = {.rel_x_m = 30.0, .rel_y_m = 0.0, .range_rate_mps = 0.0};

/* A candidate that matches radar0 exactly, or (far = 1) one 20 m off that never matches. */
static cp_svis_cand cand(int sender, int far) {
    cp_svis_cand c = {.sender = sender, .rel_x_m = far ? 50.0 : 30.0, .rel_y_m = 0.0,
                      .rel_v_mps = 0.0};
    return c;
}

/* One step with a single candidate; returns the verdict. */
static cp_verdict step1(cp_svis_target *st, const cp_svis_params *p, int sender, int far,
                        double t_s) {
    cp_svis_cand c = cand(sender, far);
    return cp_svis_target_step(st, p, &radar0, &c, 1, t_s, DT);
}

static void test_thresholds(void **state) {
    (void)state;
    struct {
        double a1, a2;
    } rows[] = {{0.011, 0.0049}, {0.05, 0.05}, {0.001, 0.2}};
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        cp_svis_cfg cfg = cp_svis_cfg_defaults();
        cfg.alpha1 = rows[i].a1;
        cfg.alpha2 = rows[i].a2;
        cp_svis_params p;
        assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.1, NULL), CP_OK);
        /* chi2 with 2 dof is exponential with mean 2: Q(x) = exp(-x/2) */
        assert_near(p.chi2_pos, -2.0 * log(rows[i].a1), 1e-9);
        /* chi2 with 1 dof is z^2: Q(x) = 2 Phi(-sqrt(x)) */
        double z = gsl_cdf_ugaussian_Qinv(rows[i].a2 / 2.0);
        assert_near(p.chi2_speed, z * z, 1e-9);
    }
    cp_svis_params p = default_params();
    assert_near(p.chi2_pos, 9.0197, 5e-5);   /* spec 3.2 table */
    assert_near(p.chi2_speed, 7.9160, 5e-5); /* spec 3.2 table */
    assert_near(p.delta_x_m, sqrt(1.0 + 1.0 + 0.01), 1e-12);
    assert_near(p.delta_x_m, 1.4177, 5e-5);
    assert_near(p.delta_y_m, p.delta_x_m, 0.0);
    assert_near(p.delta_v_mps, 0.1, 0.0);
    assert_int_equal(p.n_match, 34);
    assert_int_equal(p.k_fail, 6);
    assert_int_equal(p.second_rate_div, 2);
    assert_int_equal(p.perfect, 0);
    /* the deltas follow the sensor parameters, not literals */
    cp_svis_cfg cfg = cp_svis_cfg_defaults();
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 2.0, 0.5, 0.3, NULL), CP_OK);
    assert_near(p.delta_x_m, sqrt(8.0 + 0.25), 1e-12);
    assert_near(p.delta_v_mps, 0.3, 1e-15);
}

static void test_derive_rejects(void **state) {
    (void)state;
    cp_svis_params p;
    cp_diag d;
    cp_svis_cfg cfg = cp_svis_cfg_defaults();
    cfg.alpha1 = 0.0;
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.1, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "alpha1"));
    cfg = cp_svis_cfg_defaults();
    cfg.alpha2 = 1.0;
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.1, &d), CP_EINVAL);
    cfg = cp_svis_cfg_defaults();
    cfg.k_fail = 0;
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.1, &d), CP_EINVAL);
    cfg = cp_svis_cfg_defaults();
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.0, &d), CP_EINVAL);
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 0.0, 0.0, 0.1, &d), CP_EINVAL);
}

static void test_match_boundaries(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    double rx = sqrt(p.chi2_pos) * p.delta_x_m; /* radius of the position region [m] */
    double rv = sqrt(p.chi2_speed) * p.delta_v_mps;
    cp_svis_cand c = cand(1, 0);
    assert_true(cp_svis_match(&p, &radar0, &c));
    c.rel_x_m = 30.0 + 0.999 * rx;
    assert_true(cp_svis_match(&p, &radar0, &c));
    c.rel_x_m = 30.0 + 1.001 * rx;
    assert_false(cp_svis_match(&p, &radar0, &c));
    /* the region is a disc: 0.75 rx along both axes is sqrt(1.125) rx from the centre */
    c.rel_x_m = 30.0 + 0.75 * rx;
    c.rel_y_m = -0.75 * rx;
    assert_false(cp_svis_match(&p, &radar0, &c));
    c = cand(1, 0);
    c.rel_v_mps = 0.999 * rv;
    assert_true(cp_svis_match(&p, &radar0, &c));
    c.rel_v_mps = -1.001 * rv;
    assert_false(cp_svis_match(&p, &radar0, &c));
    /* spec 3.2: |d_v| < 0.281 m/s, radius 3.003 delta */
    assert_near(rv, 0.2814, 5e-4);
    assert_near(rx / p.delta_x_m, 3.003, 5e-4);
}

static void test_streak_identifies(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    cp_svis_event ev;
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_FRONT, 10.0);
    for (int i = 0; i < 33; i++) {
        assert_int_equal(step1(&st, &p, 5, 0, 10.0 + i * DT), CP_VERDICT_UNKNOWN);
        assert_int_equal(cp_svis_target_event(&st, 1, 5, &ev), 0);
    }
    assert_int_equal(step1(&st, &p, 5, 0, 10.0 + 33 * DT), CP_VERDICT_CONNECTED);
    assert_int_equal(st.sender, 5);
    assert_near(st.time_taken_s, 34 * DT, 1e-9); /* 34 steps of 0.1 s of measurements */
    assert_int_equal(cp_svis_target_event(&st, 1, 5, &ev), 1);
    assert_int_equal(ev.verdict, CP_VERDICT_CONNECTED);
    assert_int_equal(ev.correct, 1);
    assert_int_equal(ev.ego, 1);
    assert_int_equal(ev.target, 5);
    assert_near(ev.t_s, 13.3, 1e-9);
    /* the verdict persists, even if the candidate stops matching, and is reported once */
    assert_int_equal(step1(&st, &p, 5, 1, 13.5), CP_VERDICT_CONNECTED);
    assert_int_equal(cp_svis_target_event(&st, 1, 5, &ev), 0);
}

static void test_miss_restarts_streak(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_FRONT, 0.0);
    int k = 0;
    for (int i = 0; i < 33; i++, k++) {
        assert_int_equal(step1(&st, &p, 5, 0, k * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&st, &p, 5, 1, k * DT), CP_VERDICT_UNKNOWN); /* the miss */
    k++;
    for (int i = 0; i < 33; i++, k++) {
        assert_int_equal(step1(&st, &p, 5, 0, k * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&st, &p, 5, 0, k * DT), CP_VERDICT_CONNECTED);
    assert_near(st.time_taken_s, 68 * DT, 1e-9);
}

static void test_k_misses_unconnected(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    /* a single candidate that never matches is eliminated by its 6th miss */
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 5; i++) {
        assert_int_equal(step1(&st, &p, 9, 1, i * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&st, &p, 9, 1, 5 * DT), CP_VERDICT_UNCONNECTED);
    assert_int_equal(st.sender, -1);
    assert_near(st.time_taken_s, 0.6, 1e-9);
    cp_svis_event ev;
    assert_int_equal(cp_svis_target_event(&st, 0, 5, &ev), 1);
    assert_int_equal(ev.correct, 0); /* truly connected (sender 5): unusable */

    /* five misses spread over matches do not decide; the sixth does */
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_FRONT, 0.0);
    int k = 0;
    for (int miss = 0; miss < 5; miss++) {
        for (int i = 0; i < 20; i++, k++) {
            assert_int_equal(step1(&st, &p, 5, 0, k * DT), CP_VERDICT_UNKNOWN);
        }
        assert_int_equal(step1(&st, &p, 5, 1, k++ * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&st, &p, 5, 0, k++ * DT), CP_VERDICT_UNKNOWN);
    assert_int_equal(step1(&st, &p, 5, 1, k++ * DT), CP_VERDICT_UNCONNECTED);

    /* no candidate at all for k tests */
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 5; i++) {
        assert_int_equal(cp_svis_target_step(&st, &p, &radar0, NULL, 0, i * DT, DT),
                         CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(cp_svis_target_step(&st, &p, &radar0, NULL, 0, 0.5, DT),
                     CP_VERDICT_UNCONNECTED);
}

static void test_two_candidates(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    /* the impostor (8) is eliminated after 6 tests; the true sender (3) still wins */
    cp_svis_target_reset(&st, 3, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 34; i++) {
        cp_svis_cand c[2] = {cand(8, 1), cand(3, 0)}; /* unsorted on purpose */
        cp_verdict v = cp_svis_target_step(&st, &p, &radar0, c, 2, i * DT, DT);
        assert_int_equal(v, i < 33 ? CP_VERDICT_UNKNOWN : CP_VERDICT_CONNECTED);
    }
    assert_int_equal(st.sender, 3);

    /* both fail: UNCONNECTED as soon as the last one is eliminated */
    cp_svis_target_reset(&st, 3, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 8; i++) {
        cp_svis_cand c[2] = {cand(3, i >= 2), cand(8, 1)};
        cp_verdict v = cp_svis_target_step(&st, &p, &radar0, c, 2, i * DT, DT);
        assert_int_equal(v, i < 7 ? CP_VERDICT_UNKNOWN : CP_VERDICT_UNCONNECTED);
    }

    /* the first to reach n wins: 4 started 3 steps before 2 */
    cp_svis_target_reset(&st, 4, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 34; i++) {
        cp_svis_cand c[2] = {cand(2, i < 3), cand(4, 0)};
        cp_svis_target_step(&st, &p, &radar0, c, 2, i * DT, DT);
    }
    assert_int_equal(st.verdict, CP_VERDICT_CONNECTED);
    assert_int_equal(st.sender, 4);

    /* a repeated sender counts once per step */
    cp_svis_target_reset(&st, 4, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 34; i++) {
        cp_svis_cand c[3] = {cand(4, 0), cand(4, 0), cand(4, 0)};
        cp_verdict v = cp_svis_target_step(&st, &p, &radar0, c, 3, i * DT, DT);
        assert_int_equal(v, i < 33 ? CP_VERDICT_UNKNOWN : CP_VERDICT_CONNECTED);
    }
}

static void test_absent_candidate(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    cp_svis_target_reset(&st, 3, CP_SVIS_ROLE_FRONT, 0.0);
    int k = 0;
    for (int i = 0; i < 20; i++, k++) {
        cp_svis_cand c[2] = {cand(3, 0), cand(8, i < 5)}; /* 8 misses 5 times */
        cp_svis_target_step(&st, &p, &radar0, c, 2, k * DT, DT);
    }
    /* 3 is not heard for one step: its streak of 20 restarts; 8 is tested alone */
    cp_svis_cand only8 = cand(8, 0);
    assert_int_equal(cp_svis_target_step(&st, &p, &radar0, &only8, 1, k++ * DT, DT),
                     CP_VERDICT_UNKNOWN);
    for (int i = 0; i < 33; i++, k++) {
        cp_svis_cand c[2] = {cand(3, 0), cand(8, 1)};
        assert_int_equal(cp_svis_target_step(&st, &p, &radar0, c, 2, k * DT, DT),
                         CP_VERDICT_UNKNOWN);
    }
    /* 8's sixth miss came at the first of those steps: it kept its 5 failures */
    assert_int_equal(st.n_slots, 2);
    for (int i = 0; i < st.n_slots; i++) {
        const cp_svis_counter *s = &st.slot[st.cur][i];
        if (s->sender == 8) {
            assert_int_equal(s->eliminated, 1);
        } else {
            assert_int_equal(s->sender, 3);
            assert_int_equal(s->streak, 33);
        }
    }
    cp_svis_cand c3 = cand(3, 0);
    assert_int_equal(cp_svis_target_step(&st, &p, &radar0, &c3, 1, k * DT, DT),
                     CP_VERDICT_CONNECTED);
}

static void test_overflow(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    static cp_svis_target st;
    static cp_svis_cand c[CP_SVIS_MAX_CANDS + 2];
    cp_svis_target_reset(&st, 0, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < CP_SVIS_MAX_CANDS + 2; i++) {
        c[i] = cand(CP_SVIS_MAX_CANDS + 1 - i, 1); /* descending: sorted internally */
    }
    cp_svis_target_step(&st, &p, &radar0, c, CP_SVIS_MAX_CANDS + 2, 0.0, DT);
    assert_int_equal(st.n_slots, CP_SVIS_MAX_CANDS);
    assert_int_equal(st.overflow, 2);
    for (int i = 1; i < st.n_slots; i++) {
        assert_true(st.slot[st.cur][i - 1].sender < st.slot[st.cur][i].sender);
    }
}

static void test_second_half_rate(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_SECOND, 0.0);
    int k;
    for (k = 0; k < 67; k++) {
        /* the odd steps would fail, but only every second step is tested */
        assert_int_equal(step1(&st, &p, 5, k % 2 == 0, k * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&st, &p, 5, 0, k * DT), CP_VERDICT_CONNECTED);
    assert_int_equal(st.tests, 34);
    assert_near(st.time_taken_s, 6.8, 1e-9); /* twice the front's 3.4 s */
}

static void test_restart_on_target_change(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target st;
    cp_svis_target_reset(&st, 5, CP_SVIS_ROLE_FRONT, 0.0);
    for (int i = 0; i < 30; i++) {
        step1(&st, &p, 5, 0, i * DT);
    }
    /* cut-in: a new vehicle 6 is tracked; 5's 30 matches do not count for it */
    cp_svis_target_reset(&st, 6, CP_SVIS_ROLE_FRONT, 3.0);
    assert_int_equal(st.verdict, CP_VERDICT_UNKNOWN);
    for (int i = 0; i < 33; i++) {
        assert_int_equal(step1(&st, &p, 6, 0, 3.0 + i * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&st, &p, 6, 0, 6.3), CP_VERDICT_CONNECTED);
    assert_near(st.time_taken_s, 3.4, 1e-9);
    /* a decided verdict is cleared by a reset, and no target gives UNKNOWN */
    cp_svis_target_reset(&st, -1, CP_SVIS_ROLE_FRONT, 7.0);
    assert_int_equal(st.verdict, CP_VERDICT_UNKNOWN);
    assert_int_equal(step1(&st, &p, 6, 0, 7.0), CP_VERDICT_UNKNOWN);
    assert_int_equal(st.steps, 0);
}

static void test_adopt(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    cp_svis_target left, front;
    cp_svis_target_reset(&left, 7, CP_SVIS_ROLE_LEFT, 0.0);
    for (int i = 0; i < 34; i++) {
        step1(&left, &p, 7, 0, i * DT);
    }
    assert_int_equal(left.verdict, CP_VERDICT_CONNECTED);
    /* lane change: the left leader becomes the predecessor and keeps its verdict */
    cp_svis_target_reset(&front, 2, CP_SVIS_ROLE_FRONT, 0.0);
    cp_svis_target_adopt(&front, &left);
    assert_int_equal(front.role, CP_SVIS_ROLE_FRONT);
    assert_int_equal(front.target, 7);
    assert_int_equal(front.verdict, CP_VERDICT_CONNECTED);
    assert_int_equal(front.sender, 7);
    assert_int_equal(front.adopted, 1);
    cp_svis_event ev;
    assert_int_equal(cp_svis_target_event(&front, 0, 7, &ev), 0); /* not counted twice */
    assert_int_equal(step1(&front, &p, 7, 1, 4.0), CP_VERDICT_CONNECTED);

    /* an undecided identification continues where it was */
    cp_svis_target_reset(&left, 9, CP_SVIS_ROLE_LEFT, 0.0);
    for (int i = 0; i < 20; i++) {
        step1(&left, &p, 9, 0, i * DT);
    }
    cp_svis_target_adopt(&front, &left);
    assert_int_equal(front.adopted, 0);
    for (int i = 20; i < 33; i++) {
        assert_int_equal(step1(&front, &p, 9, 0, i * DT), CP_VERDICT_UNKNOWN);
    }
    assert_int_equal(step1(&front, &p, 9, 0, 3.3), CP_VERDICT_CONNECTED);
    assert_int_equal(cp_svis_target_event(&front, 0, 9, &ev), 1);
    assert_int_equal(ev.role, CP_SVIS_ROLE_FRONT);
    assert_near(ev.time_taken_s, 3.4, 1e-9);
}

static void test_perfect(void **state) {
    (void)state;
    cp_svis_cfg cfg = cp_svis_cfg_defaults();
    cfg.mode = CP_SVIS_MODE_PERFECT;
    cp_svis_params p;
    assert_int_equal(cp_svis_params_derive(&p, &cfg, 1.0, 0.1, 0.1, NULL), CP_OK);
    assert_int_equal(p.perfect, 1);
    cp_svis_target st;
    cp_svis_target_reset(&st, 4, CP_SVIS_ROLE_SECOND, 2.0);
    assert_int_equal(cp_svis_target_perfect(&st, 4, 2.0), CP_VERDICT_CONNECTED);
    assert_int_equal(st.sender, 4);
    assert_near(st.time_taken_s, 0.0, 0.0);
    cp_svis_target_reset(&st, 4, CP_SVIS_ROLE_FRONT, 2.0);
    assert_int_equal(cp_svis_target_perfect(&st, -1, 2.0), CP_VERDICT_UNCONNECTED);
}

/* Runs the front scenario of svis-mc (true target + parallel impostor) with one seed. */
static double noisy_run(const cp_svis_params *p, uint64_t seed, int *sender) {
    cp_rng radar, gps[3];
    cp_rng_seed(&radar, seed, cp_rng_stream(CP_RNG_RADAR, 0));
    for (int v = 0; v < 3; v++) {
        cp_rng_seed(&gps[v], seed, cp_rng_stream(CP_RNG_GPS, (uint64_t)v));
    }
    cp_svis_target st;
    cp_svis_target_reset(&st, 1, CP_SVIS_ROLE_FRONT, 0.0);
    for (int k = 0; k < 1200 && st.verdict == CP_VERDICT_UNKNOWN; k++) {
        double ex = 0, ey = 0, x1 = 30, y1 = 0, x2 = 30, y2 = 3.7;
        cp_svis_gps_fix(p, &ex, &ey, &gps[0]);
        cp_svis_gps_fix(p, &x1, &y1, &gps[1]);
        cp_svis_gps_fix(p, &x2, &y2, &gps[2]);
        cp_svis_cand c[2] = {cp_svis_cand_make(1, x1, y1, 20, ex, ey, 20),
                             cp_svis_cand_make(2, x2, y2, 20, ex, ey, 20)};
        cp_svis_radar r;
        cp_svis_radar_measure(&r, p, 30, 0, 0, &radar);
        cp_svis_target_step(&st, p, &r, c, 2, k * DT, DT);
    }
    *sender = st.sender;
    return st.time_taken_s;
}

static void test_determinism_per_seed(void **state) {
    (void)state;
    cp_svis_params p = default_params();
    int distinct = 0, s1, s2;
    double first = noisy_run(&p, 1, &s1);
    for (uint64_t seed = 1; seed <= 20; seed++) {
        double a = noisy_run(&p, seed, &s1), b = noisy_run(&p, seed, &s2);
        assert_near(a, b, 0.0);
        assert_int_equal(s1, s2);
        assert_true(s1 != 2); /* never the impostor */
        distinct += a != first;
    }
    assert_true(distinct > 0); /* seeds do change the draws */
}

static void test_match_probability(void **state) {
    (void)state;
    /* With delta matched to the noise, the true target passes with probability
    ** (1 - alpha1)(1 - alpha2) (spec 3.2), the parallel impostor 3.7 m away with 0.581
    ** (spec 3.4, non-central chi2). */
    cp_svis_params p = default_params();
    cp_rng rng;
    cp_rng_seed(&rng, 7, cp_rng_stream(CP_RNG_TEST, 1));
    const int n = 200000;
    int hit_true = 0, hit_imp = 0;
    for (int i = 0; i < n; i++) {
        double ex = 0, ey = 0, x1 = 30, y1 = 0, x2 = 30, y2 = 3.7;
        cp_svis_gps_fix(&p, &ex, &ey, &rng);
        cp_svis_gps_fix(&p, &x1, &y1, &rng);
        cp_svis_gps_fix(&p, &x2, &y2, &rng);
        cp_svis_radar r;
        cp_svis_radar_measure(&r, &p, 30, 0, 0, &rng);
        cp_svis_cand c1 = cp_svis_cand_make(1, x1, y1, 20, ex, ey, 20);
        cp_svis_cand c2 = cp_svis_cand_make(2, x2, y2, 20, ex, ey, 20);
        hit_true += cp_svis_match(&p, &r, &c1);
        hit_imp += cp_svis_match(&p, &r, &c2);
    }
    double pt = (1 - 0.011) * (1 - 0.0049);
    assert_near((double)hit_true / n, pt, 5 * sqrt(pt * (1 - pt) / n));
    /* the impostor's normalised distance is Rice(nu, 1) with nu = 3.7 / delta: integrate
    ** its density x exp(-(x^2 + nu^2) / 2) I0(x nu) over [0, sqrt(chi2_pos)] (Simpson) */
    double nu = 3.7 / p.delta_x_m, r = sqrt(p.chi2_pos), h = r / 2000, acc = 0;
    for (int i = 0; i <= 2000; i++) {
        double x = i * h;
        double f = x * exp(-(x - nu) * (x - nu) / 2) * gsl_sf_bessel_I0_scaled(x * nu);
        acc += f * (i == 0 || i == 2000 ? 1 : (i % 2 ? 4 : 2));
    }
    double pw = acc * h / 3 * (1 - 0.0049);
    assert_near(pw, 0.581, 0.001); /* spec 3.4 */
    assert_near((double)hit_imp / n, pw, 5 * sqrt(pw * (1 - pw) / n));
}

static void test_statistics(void **state) {
    (void)state;
    /* median and p90 of 1..10 (shuffled), with GSL's linear interpolation between order
    ** statistics at position (n - 1) f: median (5 + 6) / 2 = 5.5; p90 at position 8.1,
    ** 9 + 0.1 (10 - 9) = 9.1 */
    double sample[10] = {7, 3, 10, 1, 9, 2, 8, 5, 6, 4}, buf[10];
    cp_svis_samples s = {.buf = buf, .cap = 10};
    for (int i = 0; i < 10; i++) {
        cp_svis_samples_add(&s, sample[i]);
    }
    cp_svis_summary sm = cp_svis_samples_summary(&s);
    assert_int_equal(sm.n, 10);
    assert_near(sm.mean_s, 5.5, 1e-12);
    assert_near(sm.median_s, 5.5, 1e-12);
    assert_near(sm.p90_s, 9.1, 1e-12);
    /* a full store keeps the mean exact and the quantiles of what it holds */
    double small[4];
    cp_svis_samples t = {.buf = small, .cap = 4};
    for (int i = 0; i < 10; i++) {
        cp_svis_samples_add(&t, sample[i]);
    }
    sm = cp_svis_samples_summary(&t);
    assert_int_equal(t.n_dropped, 6);
    assert_near(sm.mean_s, 5.5, 1e-12);
    assert_near(sm.median_s, (3 + 7) / 2.0, 1e-12); /* of {7, 3, 10, 1} */
    cp_svis_samples empty = {0};
    sm = cp_svis_samples_summary(&empty);
    assert_true(isnan(sm.mean_s) && isnan(sm.median_s));

    /* Er = misidentified / identified, Ur = unusable / truly connected */
    cp_svis_stats st;
    double fb[8];
    cp_svis_stats_init(&st);
    cp_svis_stats_set_buffer(&st, CP_SVIS_ROLE_FRONT, fb, 8);
    cp_svis_event ok = {.role = CP_SVIS_ROLE_FRONT, .verdict = CP_VERDICT_CONNECTED,
                        .sender = 1, .true_sender = 1, .time_taken_s = 4.0};
    for (int i = 0; i < 3; i++) {
        cp_svis_stats_add(&st, &ok);
    }
    cp_svis_event mis = ok;
    mis.sender = 2;
    mis.time_taken_s = 8.0;
    cp_svis_stats_add(&st, &mis);
    cp_svis_event unus = {.role = CP_SVIS_ROLE_SECOND, .verdict = CP_VERDICT_UNCONNECTED,
                          .sender = -1, .true_sender = 5, .time_taken_s = 2.0};
    cp_svis_stats_add(&st, &unus);
    cp_svis_event unc = unus;
    unc.true_sender = -1;
    cp_svis_stats_add(&st, &unc);
    double er, ur;
    cp_svis_stats_rates(&st, -1, &er, &ur);
    assert_near(er, 0.25, 1e-12);
    assert_near(ur, 0.2, 1e-12);
    cp_svis_stats_rates(&st, CP_SVIS_ROLE_SECOND, &er, &ur);
    assert_near(er, 0.0, 0.0);
    assert_near(ur, 1.0, 1e-12);
    assert_int_equal(st.identified[CP_SVIS_ROLE_FRONT], 4);
    assert_int_equal(st.unconnected[CP_SVIS_ROLE_SECOND], 2);
    sm = cp_svis_samples_summary(&st.time[CP_SVIS_ROLE_FRONT]);
    assert_near(sm.mean_s, 5.0, 1e-12);
    assert_near(sm.median_s, 4.0, 1e-12);
}

/* Ids as a user's route file may have them: vehicle 7's holds a comma and quotes. */
static const char *test_id(int i, void *ctx) {
    (void)ctx;
    static char buf[4][32];
    static int k;
    char *b = buf[k++ % 4];
    if (i == 7) {
        snprintf(b, 32, "a,\"7\"");
    } else {
        snprintf(b, 32, "car.%d", i);
    }
    return b;
}

static void test_csv(void **state) {
    (void)state;
    char path[64];
    assert_non_null(write_temp(path, sizeof path, ""));
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    cp_svis_event ev = {.t_s = 12.3, .ego = 4, .target = 7, .role = CP_SVIS_ROLE_SECOND,
                        .verdict = CP_VERDICT_CONNECTED, .sender = 7, .true_sender = 7,
                        .time_taken_s = 6.8, .correct = 1};
    assert_int_equal(cp_svis_event_csv_header(f), CP_OK);
    assert_int_equal(cp_svis_event_csv_row(f, &ev, NULL, NULL), CP_OK);
    /* named by SUMO id; no sender and no true sender are empty; a comma in an id quoted */
    cp_svis_event un = {.t_s = 1.0, .ego = 4, .target = 2, .role = CP_SVIS_ROLE_FRONT,
                        .verdict = CP_VERDICT_UNCONNECTED, .sender = -1, .true_sender = -1,
                        .time_taken_s = 0.5, .correct = 1};
    assert_int_equal(cp_svis_event_csv_row(f, &ev, test_id, NULL), CP_OK);
    assert_int_equal(cp_svis_event_csv_row(f, &un, test_id, NULL), CP_OK);
    fclose(f);
    f = fopen(path, "r");
    char line1[256], line2[256], line3[256], line4[256];
    assert_non_null(fgets(line1, sizeof line1, f));
    assert_non_null(fgets(line2, sizeof line2, f));
    assert_non_null(fgets(line3, sizeof line3, f));
    assert_non_null(fgets(line4, sizeof line4, f));
    fclose(f);
    remove(path);
    assert_string_equal(line1, "t_s,ego,target,role,verdict,sender,true_sender,connected,"
                               "time_taken_s,correct\n");
    assert_string_equal(line2, "12.300,4,7,second,connected,7,7,1,6.800,1\n");
    assert_string_equal(line3, "12.300,car.4,\"a,\"\"7\"\"\",second,connected,\"a,\"\"7\"\"\","
                               "\"a,\"\"7\"\"\",1,6.800,1\n");
    assert_string_equal(line4, "1.000,car.4,car.2,front,unconnected,,,0,0.500,1\n");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thresholds),
        cmocka_unit_test(test_derive_rejects),
        cmocka_unit_test(test_match_boundaries),
        cmocka_unit_test(test_streak_identifies),
        cmocka_unit_test(test_miss_restarts_streak),
        cmocka_unit_test(test_k_misses_unconnected),
        cmocka_unit_test(test_two_candidates),
        cmocka_unit_test(test_absent_candidate),
        cmocka_unit_test(test_overflow),
        cmocka_unit_test(test_second_half_rate),
        cmocka_unit_test(test_restart_on_target_change),
        cmocka_unit_test(test_adopt),
        cmocka_unit_test(test_perfect),
        cmocka_unit_test(test_determinism_per_seed),
        cmocka_unit_test(test_match_probability),
        cmocka_unit_test(test_statistics),
        cmocka_unit_test(test_csv),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
