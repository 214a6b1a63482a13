/* test_metrics.c: spec 8 metrics on constructed traces whose answers follow by hand. */
#include "test_util.h"

#include <jansson.h>
#include <string.h>

#include "metrics.h"
#include "modes.h"

#define DT_S 0.1

/* Feeds n ticks of constant speed v, acceleration 0, a leader at `gap_m`, mode ctrl. */
static void feed_const(cp_metrics_vehicle *m, const cp_metrics_params *p, int n, double v,
                       double gap_m, int ctrl) {
    cp_fuel_params fp = cp_fuel_defaults();
    for (int k = 0; k < n; k++) {
        cp_metrics_sample s = {.t_s = k * DT_S, .v_mps = v, .a_mps2 = 0.0, .ctrl = ctrl,
                               .has_leader = 1, .gap_m = gap_m};
        cp_metrics_vehicle_update(m, p, &fp, &s, DT_S);
    }
}

static void test_constant_speed(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_metrics_vehicle m;
    cp_metrics_vehicle_init(&m, CP_KIND_AUTO, 1.2, 2.0);
    /* 100 s at 25 m/s, gap 37 m = r + T_h v + 5: spacing error +5 m, never unsafe. */
    feed_const(&m, &p, 1000, 25.0, 37.0, CP_CTRL_ACC);
    cp_metrics_values v;
    cp_metrics_vehicle_values(&m, &v);
    assert_int_equal(v.vehicles, 1);
    assert_near(v.platooning_utilization, 0.0, 0.0);
    assert_near(v.max_unsafe_spacing_error_m, 0.0, 0.0);
    assert_near(v.accel_rms_mps2, 0.0, 0.0);
    assert_near(v.min_speed_mps, 25.0, 0.0);
    /* 100 s * 1.29176e-3 L/s (spec 7 sanity check, see test_fuel.c) = 0.129176 L over
    ** 2500 m: 0.129176 / 2.5 km * 100 = 5.16705 L/100 km. */
    assert_near(v.fuel_l, 0.129176, 2e-6);
    assert_near(v.distance_m, 2500.0, 1e-9);
    assert_near(v.fuel_l_per_100km, 5.16705, 1e-4);
}

static void test_braking_pulse(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_fuel_params fp = cp_fuel_defaults();
    cp_metrics_vehicle m;
    cp_metrics_vehicle_init(&m, CP_KIND_AUTO, 1.2, 2.0);
    /* 5 s at -2 m/s^2 from 20 m/s, then 5 s at 10 m/s; the leader stays 20 m ahead. */
    for (int k = 0; k < 100; k++) {
        double v = 20.0 - 0.2 * (k < 50 ? k : 50);
        cp_metrics_sample s = {.t_s = k * DT_S, .v_mps = v, .a_mps2 = k < 50 ? -2.0 : 0.0,
                               .ctrl = CP_CTRL_ACC, .has_leader = 1, .gap_m = 20.0};
        cp_metrics_vehicle_update(&m, &p, &fp, &s, DT_S);
    }
    cp_metrics_values v;
    cp_metrics_vehicle_values(&m, &v);
    /* RMS = sqrt(50 * 4 / 100) = sqrt(2) */
    assert_near(v.accel_rms_mps2, sqrt(2.0), 1e-12);
    assert_near(v.min_speed_mps, 10.0, 1e-9);
    /* e = 20 - 2 - 1.2 v is most negative at v = 20: -6 m. */
    assert_near(v.max_unsafe_spacing_error_m, 6.0, 1e-9);
    /* braking: sum_k (0.1 v_k - 0.01) = 0.1 (1000 - 0.2 * 1225) - 0.5 = 75 m; +50 m */
    assert_near(v.distance_m, 125.0, 1e-9);
    /* Braking ticks have P < 0 (inertia -3022 N dwarfs R < 350 N): 5 s of idle,
    ** 5 * 4.7738e-4 = 2.38690e-3 L. Cruise at 36 km/h: R = 186.176 N,
    ** P = 186.176 * 36 / 3312 = 2.02366 kW,
    ** FC = 4.7738e-4 + 5.363e-5 * 2.02366 + 1e-6 * 4.0952 = 5.90004e-4 L/s;
    ** 5 s: 2.95002e-3 L.
    ** Total 5.33692e-3 L. */
    assert_near(v.fuel_l, 5.33692e-3, 2e-8);
}

static void test_stop_within_a_tick(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_fuel_params fp = cp_fuel_defaults();
    cp_metrics_vehicle m;
    cp_metrics_vehicle_init(&m, CP_KIND_AUTO, 1.2, 2.0);
    /* 0.1 m/s at -2 m/s^2 stops after 0.05 s, having moved 0.1^2 / 4 = 0.0025 m. */
    cp_metrics_sample s = {.t_s = 0, .v_mps = 0.1, .a_mps2 = -2.0, .ctrl = CP_CTRL_ACC};
    cp_metrics_vehicle_update(&m, &p, &fp, &s, DT_S);
    assert_near(m.distance_m, 0.0025, 1e-15);
}

static void test_mode_schedule_and_warmup(void **state) {
    (void)state;
    cp_fuel_params fp = cp_fuel_defaults();
    for (int w = 0; w < 2; w++) {
        cp_metrics_params p = cp_metrics_defaults();
        p.warmup_s = w ? 1.95 : 0.0; /* excludes ticks 0..19 (t < 1.95 s) */
        cp_metrics_vehicle m;
        cp_metrics_vehicle_init(&m, CP_KIND_AUTO, 1.2, 2.0);
        /* 3 s ACC, 5 s CACC, 2 s CACCu */
        for (int k = 0; k < 100; k++) {
            int ctrl = k < 30 ? CP_CTRL_ACC : (k < 80 ? CP_CTRL_CACC : CP_CTRL_CACCU);
            cp_metrics_sample s = {.t_s = k * DT_S, .v_mps = 20.0, .ctrl = ctrl};
            cp_metrics_vehicle_update(&m, &p, &fp, &s, DT_S);
        }
        cp_metrics_values v;
        cp_metrics_vehicle_values(&m, &v);
        /* no warm-up: 70 of 100 ticks; warm-up: 70 of 80 = 0.875 */
        assert_near(v.platooning_utilization, w ? 0.875 : 0.7, 1e-12);
        assert_int_equal(m.ticks, w ? 80 : 100);
        assert_near(m.time_s, w ? 8.0 : 10.0, 1e-9);
        assert_near(v.distance_m, w ? 160.0 : 200.0, 1e-9);
        /* no leader: never unsafe */
        assert_near(v.max_unsafe_spacing_error_m, 0.0, 0.0);
    }
}

static void test_aggregation(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_metrics_vehicle v[6];
    /* 0: lane leader, excluded even though it has extreme values */
    cp_metrics_vehicle_init(&v[0], CP_KIND_LEAD, 1.2, 2.0);
    feed_const(&v[0], &p, 100, 1.0, 0.5, CP_CTRL_LEAD);
    /* 1: automated, 1000 ticks ACC at 25 m/s, safe (E = 0) */
    cp_metrics_vehicle_init(&v[1], CP_KIND_AUTO, 1.2, 2.0);
    feed_const(&v[1], &p, 1000, 25.0, 37.0, CP_CTRL_ACC);
    /* 2: automated, 30 ticks ACC + 70 CACC at 20 m/s, gap 23 m: e = 23 - 2 - 24 = -3 */
    cp_metrics_vehicle_init(&v[2], CP_KIND_AUTO, 1.2, 2.0);
    feed_const(&v[2], &p, 30, 20.0, 23.0, CP_CTRL_ACC);
    feed_const(&v[2], &p, 70, 20.0, 23.0, CP_CTRL_CACC);
    /* 3: THV with its own T = 1.5 s, s0 = 2 m at 15 m/s, gap 20 m: e = 20 - 2 - 22.5 */
    cp_metrics_vehicle_init(&v[3], CP_KIND_THV, 1.5, 2.0);
    feed_const(&v[3], &p, 100, 15.0, 20.0, CP_CTRL_HUMAN);
    /* 4: CHV that never entered the network: no tick, excluded */
    cp_metrics_vehicle_init(&v[4], CP_KIND_CHV, 1.5, 2.0);
    /* 5: parked CHV: 100 ticks at rest, fuel 10 s * alpha_0 but no L/100 km */
    cp_metrics_vehicle_init(&v[5], CP_KIND_CHV, 1.5, 2.0);
    feed_const(&v[5], &p, 100, 0.0, 50.0, CP_CTRL_HUMAN);

    cp_metrics_summary s;
    cp_metrics_aggregate(&s, v, 6);
    assert_int_equal(s.cav.vehicles, 2);
    assert_int_equal(s.all.vehicles, 4);
    /* pooled over time: 70 / 1100 (a mean of shares would give 0.35) */
    assert_near(s.cav.platooning_utilization, 70.0 / 1100.0, 1e-12);
    assert_near(s.all.platooning_utilization, 70.0 / 1300.0, 1e-12);
    assert_near(s.cav.max_unsafe_spacing_error_m, (0.0 + 3.0) / 2, 1e-9);
    /* parked vehicle: e = 50 - 2 - 0 > 0, E = 0 */
    assert_near(s.all.max_unsafe_spacing_error_m, (0.0 + 3.0 + 4.5 + 0.0) / 4, 1e-9);
    assert_near(s.cav.min_speed_mps, (25.0 + 20.0) / 2, 1e-12);
    assert_near(s.all.min_speed_mps, (25.0 + 20.0 + 15.0 + 0.0) / 4, 1e-12);
    assert_near(s.cav.accel_rms_mps2, 0.0, 0.0);
    /* fuel: mean of per-vehicle litres; the parked one burns 10 * 4.7738e-4 */
    cp_metrics_values x1, x2, x3;
    cp_metrics_vehicle_values(&v[1], &x1);
    cp_metrics_vehicle_values(&v[2], &x2);
    cp_metrics_vehicle_values(&v[3], &x3);
    assert_near(s.cav.fuel_l, (x1.fuel_l + x2.fuel_l) / 2, 1e-15);
    assert_near(s.all.fuel_l, (x1.fuel_l + x2.fuel_l + x3.fuel_l + 4.7738e-3) / 4, 1e-12);
    /* L/100 km: the parked vehicle has none and is left out of that mean only */
    double sum_per_100km =
        x1.fuel_l_per_100km + x2.fuel_l_per_100km + x3.fuel_l_per_100km;
    assert_near(s.all.fuel_l_per_100km, sum_per_100km / 3, 1e-12);
    assert_near(x1.fuel_l_per_100km, 5.16705, 1e-4);

    /* a set with nobody in it */
    cp_metrics_aggregate(&s, v + 3, 3);
    assert_int_equal(s.cav.vehicles, 0);
    assert_true(isnan(s.cav.fuel_l));
    assert_int_equal(s.all.vehicles, 2);
}

static void test_csv(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_metrics_vehicle v[2];
    cp_metrics_vehicle_init(&v[0], CP_KIND_AUTO, 1.2, 2.0);
    feed_const(&v[0], &p, 10, 20.0, 23.0, CP_CTRL_CACC);
    cp_metrics_vehicle_init(&v[1], CP_KIND_THV, 1.5, 2.0);
    feed_const(&v[1], &p, 10, 0.0, 50.0, CP_CTRL_HUMAN);
    const char *ids[] = {"a.0", "t.1"};
    const char *roles[] = {"CAVu", "THV"};
    FILE *f = tmpfile();
    assert_non_null(f);
    cp_diag d;
    cp_diag_clear(&d);
    assert_int_equal(cp_metrics_write_csv(f, v, 2, ids, roles, &d), CP_OK);
    rewind(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "id,kind,time_s,platooning_utilization,"
                              "max_unsafe_spacing_error_m,accel_rms_mps2,min_speed_mps,"
                              "fuel_l,distance_m,fuel_l_per_100km,role\n");
    assert_non_null(fgets(line, sizeof line, f));
    /* 1 s, all CACC, E = 3, RMS 0, v_min 20, distance 20 m */
    assert_true(strncmp(line, "a.0,automated,1,1,3,0,20,", 25) == 0);
    assert_non_null(fgets(line, sizeof line, f));
    /* parked: distance 0 and an empty L/100 km field */
    size_t len = strlen(line);
    assert_true(strncmp(line, "t.1,thv,1,0,0,0,0,", 18) == 0);
    assert_true(len >= 8 && strcmp(line + len - 8, ",0,,THV\n") == 0);
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
}

static void test_json(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_metrics_vehicle v;
    cp_metrics_vehicle_init(&v, CP_KIND_CHV, 1.5, 2.0);
    feed_const(&v, &p, 10, 10.0, 50.0, CP_CTRL_HUMAN);
    cp_metrics_summary s;
    cp_metrics_aggregate(&s, &v, 1);
    json_t *root = json_object();
    assert_int_equal(cp_metrics_to_json(&s, &p, root), CP_OK);
    json_t *m = json_object_get(root, "metrics");
    assert_non_null(m);
    json_t *cav = json_object_get(m, "cav");
    json_t *all = json_object_get(m, "all");
    assert_int_equal(json_integer_value(json_object_get(cav, "vehicles")), 0);
    assert_true(json_is_null(json_object_get(cav, "fuel_l")));
    assert_near(json_real_value(json_object_get(all, "min_speed_mps")), 10.0, 1e-12);
    const char *keys[] = {"platooning_utilization", "max_unsafe_spacing_error_m",
                          "accel_rms_mps2",         "min_speed_mps",
                          "fuel_l",                 "fuel_l_per_100km"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        assert_true(json_is_real(json_object_get(all, keys[i])));
        assert_true(json_is_null(json_object_get(cav, keys[i])));
    }
    json_decref(root);
}

static void test_check(void **state) {
    (void)state;
    cp_metrics_params p = cp_metrics_defaults();
    cp_diag d;
    cp_diag_clear(&d);
    assert_int_equal(cp_metrics_check(&p, &d), CP_OK);
    p.warmup_s = -1.0;
    assert_int_equal(cp_metrics_check(&p, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "warmup_s"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_speed),
        cmocka_unit_test(test_braking_pulse),
        cmocka_unit_test(test_stop_within_a_tick),
        cmocka_unit_test(test_mode_schedule_and_warmup),
        cmocka_unit_test(test_aggregation),
        cmocka_unit_test(test_csv),
        cmocka_unit_test(test_json),
        cmocka_unit_test(test_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
