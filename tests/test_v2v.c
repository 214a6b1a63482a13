/* test_v2v.c: V2V messages, latency, loss, freshness and seeded GPS noise (spec 3.1). */
#include "test_util.h"

#include "v2v.h"

#define DT 0.1

static void test_defaults_and_check(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults();
    assert_near(p.gps_sd_m, 1.0, 0.0);
    assert_int_equal(p.latency_steps, 0);
    assert_near(p.loss_prob, 0.0, 0.0);
    assert_near(p.max_age_s, 0.3, 0.0);
    assert_near(p.range_m, 300.0, 0.0);
    cp_diag d;
    assert_int_equal(cp_v2v_check(&p, &d), CP_OK);
    cp_v2v_params bad = p;
    bad.latency_steps = CP_V2V_RING - 1;
    assert_int_equal(cp_v2v_check(&bad, &d), CP_EINVAL);
    bad = p;
    bad.loss_prob = 1.5;
    assert_int_equal(cp_v2v_check(&bad, &d), CP_EINVAL);
    bad = p;
    bad.max_age_s = 0.0;
    assert_int_equal(cp_v2v_check(&bad, &d), CP_EINVAL);
}

/* Latency 0: the message sent at t is the latest at t, age 0, speed and acceleration exact,
** position exact when gps_sd_m = 0. */
static void test_zero_latency_exact(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults();
    p.gps_sd_m = 0.0;
    cp_v2v_channel ch;
    cp_v2v_channel_init(&ch, &p, 7, 42, DT);
    cp_v2v_msg m;
    double age;
    assert_int_equal(cp_v2v_latest(&ch, 0.0, &m, &age), CP_ENOTFOUND);
    for (int k = 0; k < 40; k++) {
        double t = k * DT;
        assert_int_equal(cp_v2v_send(&ch, &p, t, 100.0 + k, -3.5, 20.0 + 0.1 * k, -0.2 * k,
                                     NULL), 1);
        assert_int_equal(cp_v2v_latest(&ch, t, &m, &age), CP_OK);
        assert_int_equal(m.sender, 7);
        assert_near(age, 0.0, 1e-12);
        assert_near(m.x_m, 100.0 + k, 0.0);
        assert_near(m.y_m, -3.5, 0.0);
        assert_near(m.v_mps, 20.0 + 0.1 * k, 0.0);
        assert_near(m.a_mps2, -0.2 * k, 0.0);
    }
}

/* Latency L ticks: nothing before tick L, then the message sent L ticks earlier. With
** max_age 0.3 s, L = 3 is fresh and L = 4 stale. */
static void test_latency_and_freshness(void **state) {
    (void)state;
    for (int lat = 0; lat <= 6; lat++) {
        cp_v2v_params p = cp_v2v_defaults();
        p.latency_steps = lat;
        cp_v2v_channel ch;
        cp_v2v_channel_init(&ch, &p, 1, 9, DT);
        for (int k = 0; k < 60; k++) {
            double t = k * DT;
            cp_v2v_send(&ch, &p, t, 0.0, 0.0, 10.0, (double)k, NULL);
            cp_v2v_msg m;
            double age;
            int rc = cp_v2v_latest(&ch, t, &m, &age);
            if (k < lat) {
                assert_int_equal(rc, CP_ENOTFOUND);
                assert_int_equal(cp_v2v_receive_fresh(&ch, &p, t, NULL), 0);
                continue;
            }
            assert_int_equal(rc, CP_OK);
            assert_near(m.a_mps2, (double)(k - lat), 0.0);
            assert_near(age, lat * DT, 1e-9);
            assert_int_equal(cp_v2v_receive_fresh(&ch, &p, t, NULL), lat <= 3);
        }
    }
}

/* A sender that stops: its last message ages and turns stale after max_age_s. */
static void test_stale_after_silence(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults();
    cp_v2v_channel ch;
    cp_v2v_channel_init(&ch, &p, 3, 1, DT);
    for (int k = 0; k <= 10; k++) {
        cp_v2v_send(&ch, &p, k * DT, 0.0, 0.0, 10.0, 0.5, NULL);
    }
    assert_int_equal(cp_v2v_receive_fresh(&ch, &p, 1.0 + 0.3, NULL), 1);
    assert_int_equal(cp_v2v_receive_fresh(&ch, &p, 1.0 + 0.4, NULL), 0);
    assert_true(cp_v2v_is_fresh(&p, 0.3));
    assert_false(cp_v2v_is_fresh(&p, 0.31));
}

/* Loss: probability 1 delivers nothing; 0.3 loses about 30 %, and after a loss the latest
** message is an older one (its age grows by one tick). */
static void test_loss(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults();
    p.loss_prob = 1.0;
    cp_v2v_channel ch;
    cp_v2v_channel_init(&ch, &p, 2, 5, DT);
    for (int k = 0; k < 100; k++) {
        assert_int_equal(cp_v2v_send(&ch, &p, k * DT, 0.0, 0.0, 1.0, 1.0, NULL), 0);
    }
    assert_int_equal(cp_v2v_receive_fresh(&ch, &p, 9.9, NULL), 0);

    p.loss_prob = 0.3;
    cp_v2v_channel_init(&ch, &p, 2, 5, DT);
    int n = 20000, lost = 0, last_ok = -1;
    for (int k = 0; k < n; k++) {
        int ok = cp_v2v_send(&ch, &p, k * DT, 0.0, 0.0, 1.0, (double)k, NULL);
        lost += !ok;
        if (ok) {
            last_ok = k;
        }
        cp_v2v_msg m;
        double age;
        if (last_ok >= 0) {
            assert_int_equal(cp_v2v_latest(&ch, k * DT, &m, &age), CP_OK);
            assert_near(m.a_mps2, (double)last_ok, 0.0);
            assert_near(age, (k - last_ok) * DT, 1e-6);
        }
    }
    /* binomial std sqrt(0.3 * 0.7 / 20000) = 0.0032; 5 sigma */
    assert_near((double)lost / n, 0.3, 0.016);
}

/* GPS noise: N(0, gps_sd^2) per axis, and the same seed and sender give the same draws. */
static void test_gps_noise_and_determinism(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults();
    p.loss_prob = 0.2;
    cp_v2v_channel a, b, other_sender, other_seed;
    cp_v2v_channel_init(&a, &p, 4, 123, DT);
    cp_v2v_channel_init(&b, &p, 4, 123, DT);
    cp_v2v_channel_init(&other_sender, &p, 5, 123, DT);
    cp_v2v_channel_init(&other_seed, &p, 4, 124, DT);
    int n = 20000, differ_sender = 0, differ_seed = 0;
    double sx = 0, sxx = 0, sy = 0, syy = 0;
    for (int k = 0; k < n; k++) {
        double t = k * DT;
        cp_v2v_msg ma, mb, mc, md;
        int la = cp_v2v_send(&a, &p, t, 50.0, 3.7, 20.0, 0.0, &ma);
        int lb = cp_v2v_send(&b, &p, t, 50.0, 3.7, 20.0, 0.0, &mb);
        cp_v2v_send(&other_sender, &p, t, 50.0, 3.7, 20.0, 0.0, &mc);
        cp_v2v_send(&other_seed, &p, t, 50.0, 3.7, 20.0, 0.0, &md);
        assert_int_equal(la, lb);
        assert_near(ma.x_m, mb.x_m, 0.0);
        assert_near(ma.y_m, mb.y_m, 0.0);
        differ_sender += ma.x_m != mc.x_m;
        differ_seed += ma.x_m != md.x_m;
        double ex = ma.x_m - 50.0, ey = ma.y_m - 3.7;
        sx += ex;
        sxx += ex * ex;
        sy += ey;
        syy += ey * ey;
    }
    assert_int_equal(differ_sender, n);
    assert_int_equal(differ_seed, n);
    /* mean 0 +- 5 sigma (1/sqrt(n) = 0.007), std 1 +- 5 sigma (1/sqrt(2n) = 0.005) */
    assert_near(sx / n, 0.0, 0.036);
    assert_near(sy / n, 0.0, 0.036);
    assert_near(sqrt(sxx / n), 1.0, 0.025);
    assert_near(sqrt(syy / n), 1.0, 0.025);
}

/* The documented streams: GPS errors are gps_sd_m times the normals of stream
** (seed, CP_RNG_GPS/sender), x then y; a loss is u01 < loss_prob on stream
** (seed, CP_RNG_V2V_LOSS/sender); the GPS draws do not depend on loss_prob. */
static void test_streams(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults(), q = cp_v2v_defaults();
    p.gps_sd_m = 2.0;
    p.loss_prob = 0.5;
    q.gps_sd_m = 2.0;
    cp_v2v_channel ch, noloss;
    cp_v2v_channel_init(&ch, &p, 11, 2024, DT);
    cp_v2v_channel_init(&noloss, &q, 11, 2024, DT);
    cp_rng gps, loss;
    cp_rng_seed(&gps, 2024, cp_rng_stream(CP_RNG_GPS, 11));
    cp_rng_seed(&loss, 2024, cp_rng_stream(CP_RNG_V2V_LOSS, 11));
    int lost = 0;
    for (int k = 0; k < 1000; k++) {
        cp_v2v_msg m, m2;
        int ok = cp_v2v_send(&ch, &p, k * DT, 10.0, 20.0, 0.0, 0.0, &m);
        cp_v2v_send(&noloss, &q, k * DT, 10.0, 20.0, 0.0, 0.0, &m2);
        double ex = 2.0 * cp_rng_normal(&gps), ey = 2.0 * cp_rng_normal(&gps);
        assert_near(m.x_m, 10.0 + ex, 1e-12);
        assert_near(m.y_m, 20.0 + ey, 1e-12);
        assert_near(m2.x_m, m.x_m, 0.0);
        assert_int_equal(ok, !(cp_rng_u01(&loss) < 0.5));
        lost += !ok;
    }
    assert_true(lost > 400 && lost < 600);
}

static void test_range(void **state) {
    (void)state;
    cp_v2v_params p = cp_v2v_defaults();
    assert_true(cp_v2v_in_range(&p, 0.0, 0.0, 180.0, 240.0));  /* exactly 300 m */
    assert_false(cp_v2v_in_range(&p, 0.0, 0.0, 300.0, 3.7));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_check),
        cmocka_unit_test(test_zero_latency_exact),
        cmocka_unit_test(test_latency_and_freshness),
        cmocka_unit_test(test_stale_after_silence),
        cmocka_unit_test(test_loss),
        cmocka_unit_test(test_gps_noise_and_determinism),
        cmocka_unit_test(test_streams),
        cmocka_unit_test(test_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
