/* test_stitch.c: NGSIM lane vehicles and the stitched lane-leader profiles (spec 9). */
#include "test_util.h"

#include <string.h>

#include "config.h"
#include "ngsim.h"
#include "stitch.h"

#define TOL 1e-9

static void data_path(char *buf, size_t cap) {
    const char *src = getenv("CP_SOURCE_DIR");
    snprintf(buf, cap, "%s/sumo_scenarios/us101/data/ngsim_lane_vehicles.csv",
             src != NULL ? src : ".");
}

static void load_real(cp_ngsim_data *data) {
    char path[4096];
    data_path(path, sizeof path);
    cp_diag d;
    cp_diag_clear(&d);
    int rc = cp_ngsim_load(data, path, &d);
    if (rc != CP_OK) {
        fail_msg("%s: %s", path, d.msg);
    }
}

static const cp_ngsim_vehicle *find_vehicle(const cp_ngsim_data *data, int id) {
    for (size_t i = 0; i < data->n_vehicles; i++) {
        if (data->vehicles[i].id == id) {
            return &data->vehicles[i];
        }
    }
    return NULL;
}

/* Largest |v[k+1] - v[k]| / dt over every data vehicle: no stitched sample step may exceed
** this (real segments copy the data; bridges stay within bridge_a_mps2). */
static double data_a_max(const cp_ngsim_data *data) {
    double m = 0.0;
    for (size_t i = 0; i < data->n_vehicles; i++) {
        const cp_ngsim_vehicle *v = &data->vehicles[i];
        for (size_t k = 0; k + 1 < v->n; k++) {
            m = fmax(m, fabs(v->v_mps[k + 1] - v->v_mps[k]) / CP_NGSIM_DT_S);
        }
    }
    return m;
}

/* Checks every claim a stitched lane makes about itself. */
static void check_result(const cp_stitch_result *r, const cp_stitch_params *p,
                         const cp_ngsim_data *data, double a_max) {
    const double dt = p->dt_s, A = p->bridge_a_mps2, J = p->bridge_jerk_mps3;
    size_t n_expect = (size_t)llround(p->duration_s / dt) + 1;
    assert_int_equal(r->n, n_expect);
    for (size_t k = 0; k < r->n; k++) {
        assert_near(r->t_s[k], (double)k * dt, 1e-9);
        assert_true(r->v_mps[k] >= 0.0 && r->v_mps[k] < 40.0);
    }
    /* continuity: no step larger than a_max dt anywhere, junctions included */
    for (size_t k = 0; k + 1 < r->n; k++) {
        assert_true(fabs(r->v_mps[k + 1] - r->v_mps[k]) <= fmax(a_max, A) * dt + TOL);
    }
    /* the pieces tile [0, duration] and alternate real / bridge, starting real */
    assert_true(r->n_segments >= 1);
    assert_near(r->segments[0].t0_s, 0.0, TOL);
    assert_near(r->segments[r->n_segments - 1].t1_s, r->t_s[r->n - 1], 1e-9);
    double real_s = 0.0;
    for (size_t i = 0; i < r->n_segments; i++) {
        const cp_stitch_segment *s = &r->segments[i];
        assert_int_equal(s->kind, i % 2 == 0 ? CP_STITCH_REAL : CP_STITCH_BRIDGE);
        if (i > 0) {
            assert_near(s->t0_s, r->segments[i - 1].t1_s, 1e-9);
        }
        assert_true(s->t1_s > s->t0_s);
        size_t k0 = (size_t)llround(s->t0_s / dt), k1 = (size_t)llround(s->t1_s / dt);
        if (s->kind == CP_STITCH_REAL) {
            real_s += s->t1_s - s->t0_s;
            /* a real piece is its source vehicle's samples, unchanged */
            const cp_ngsim_vehicle *v = find_vehicle(data, s->vehicle_id);
            assert_non_null(v);
            size_t src0 = (size_t)llround(s->src_t0_s / dt);
            assert_true(src0 + (k1 - k0) < v->n);
            for (size_t k = k0; k <= k1; k++) {
                assert_true(r->v_mps[k] == v->v_mps[src0 + k - k0]);
            }
            if (i + 1 < r->n_segments) { /* only the truncated last piece may be short */
                assert_true(s->t1_s - s->t0_s >= p->min_segment_s - 1e-9);
            }
            if (i >= 2) { /* never the same vehicle twice in a row */
                assert_int_not_equal(s->vehicle_id, r->segments[i - 2].vehicle_id);
            }
        } else {
            /* the junctions: the bridge starts and ends at the acceleration of the
            ** neighbouring real intervals, so the jerk across them is within J as well */
            if (k0 >= 1) {
                double a_in = (r->v_mps[k0] - r->v_mps[k0 - 1]) / dt;
                double a_b = (r->v_mps[k0 + 1] - r->v_mps[k0]) / dt;
                assert_true(fabs(a_b - a_in) / dt <= J + 1e-6);
            }
            if (k1 + 1 < r->n && i + 1 < r->n_segments) {
                double a_b = (r->v_mps[k1] - r->v_mps[k1 - 1]) / dt;
                double a_out = (r->v_mps[k1 + 1] - r->v_mps[k1]) / dt;
                assert_true(fabs(a_out - a_b) / dt <= J + 1e-6);
            }
            /* bridge limits on the sampled profile: |a| <= A, |jerk| <= J */
            for (size_t k = k0; k < k1; k++) {
                double a = (r->v_mps[k + 1] - r->v_mps[k]) / dt;
                if (!(fabs(a) <= A + 1e-9)) {
                    fail_msg("bridge at %.1f s: |a| = %.6f > %g", s->t0_s, fabs(a), A);
                }
                if (k + 1 < k1) {
                    double a2 = (r->v_mps[k + 2] - r->v_mps[k + 1]) / dt;
                    if (!(fabs(a2 - a) / dt <= J + 1e-6)) {
                        fail_msg("bridge at %.1f s: |jerk| = %.6f > %g", s->t0_s,
                                 fabs(a2 - a) / dt, J);
                    }
                }
            }
        }
    }
    assert_near(r->ngsim_share, real_s / r->t_s[r->n - 1], 1e-9);
    assert_true(r->ngsim_share > 0.0 && r->ngsim_share <= 1.0);
}

static void test_real_data_limits(void **state) {
    (void)state;
    cp_ngsim_data data;
    load_real(&data);
    /* the extractor's lane filter: 24, 23, 16, 18, 17 vehicles in NGSIM lanes 1..5 */
    size_t expect[CP_NGSIM_LANES] = {24, 23, 16, 18, 17};
    for (int lane = 1; lane <= CP_NGSIM_LANES; lane++) {
        assert_int_equal(cp_ngsim_lane_vehicles(&data, lane, NULL, 0), expect[lane - 1]);
    }
    double a_max = data_a_max(&data);
    assert_true(a_max > 0.0 && a_max < 5.0);
    cp_stitch_params p = cp_stitch_defaults();
    for (uint64_t seed = 1; seed <= 4; seed++) {
        cp_stitch_result res[CP_STITCH_MAX_LANES];
        cp_diag d;
        cp_diag_clear(&d);
        int rc = cp_stitch_lanes(res, &data, CP_STITCH_MAX_LANES, seed, &p, &d);
        if (rc != CP_OK) {
            fail_msg("seed %llu: %s", (unsigned long long)seed, d.msg);
        }
        for (int i = 0; i < CP_STITCH_MAX_LANES; i++) {
            check_result(&res[i], &p, &data, a_max);
            /* lane i draws from NGSIM lane 5 - i only */
            for (size_t k = 0; k < res[i].n_segments; k++) {
                int id = res[i].segments[k].vehicle_id;
                const cp_ngsim_vehicle *v = find_vehicle(&data, id);
                assert_non_null(v);
                assert_int_equal(v->lane, CP_NGSIM_LANES - i);
            }
            cp_stitch_free(&res[i]);
        }
    }
    cp_ngsim_free(&data);
}

static void test_seed_determinism(void **state) {
    (void)state;
    cp_ngsim_data data;
    load_real(&data);
    cp_stitch_params p = cp_stitch_defaults();
    cp_stitch_result a[CP_STITCH_MAX_LANES], b[CP_STITCH_MAX_LANES], c[CP_STITCH_MAX_LANES];
    assert_int_equal(cp_stitch_lanes(a, &data, 5, 7, &p, NULL), CP_OK);
    assert_int_equal(cp_stitch_lanes(b, &data, 5, 7, &p, NULL), CP_OK);
    assert_int_equal(cp_stitch_lanes(c, &data, 5, 8, &p, NULL), CP_OK);
    int lanes_differ = 0;
    for (int i = 0; i < 5; i++) {
        assert_int_equal(a[i].n, b[i].n);
        assert_memory_equal(a[i].v_mps, b[i].v_mps, a[i].n * sizeof(double));
        assert_int_equal(a[i].n_segments, b[i].n_segments);
        assert_memory_equal(a[i].segments, b[i].segments,
                            a[i].n_segments * sizeof(cp_stitch_segment));
        if (memcmp(a[i].v_mps, c[i].v_mps, a[i].n * sizeof(double)) != 0) {
            lanes_differ++;
        }
    }
    assert_int_equal(lanes_differ, 5);
    /* lanes use their own streams: lane 0 of a 1-lane call equals lane 0 of a 5-lane one */
    cp_stitch_result one[1];
    assert_int_equal(cp_stitch_lanes(one, &data, 1, 7, &p, NULL), CP_OK);
    assert_memory_equal(one[0].v_mps, a[0].v_mps, a[0].n * sizeof(double));
    cp_stitch_free(&one[0]);
    for (int i = 0; i < 5; i++) {
        cp_stitch_free(&a[i]);
        cp_stitch_free(&b[i]);
        cp_stitch_free(&c[i]);
    }
    cp_ngsim_free(&data);
}

/* A vehicle at constant speed v for n samples (a = 0). */
static cp_ngsim_vehicle constant_vehicle(int id, double v, size_t n) {
    cp_ngsim_vehicle x = {.id = id, .lane = 3, .length_m = 4.5, .n = n};
    x.v_mps = malloc(n * sizeof(double));
    x.a_mps2 = calloc(n, sizeof(double));
    for (size_t k = 0; k < n; k++) {
        x.v_mps[k] = v;
    }
    return x;
}

/* Two constant vehicles, 20 and 20.5 m/s, 30 s records (301 samples). By hand: each
** bridge changes speed by 0.5 m/s from a = 0 to a = 0 at 0.2 m/s^2 and 0.2 m/s^3: 1 s of
** ramp (0.1 m/s), 1.5 s at 0.2 m/s^2 (0.3 m/s), 1 s of ramp (0.1 m/s): 3.5 s. The two
** vehicles must alternate, so over 200 s the pieces are real 30 s, bridge 3.5 s, ...; the
** sixth real piece ends at 6 * 30 + 5 * 3.5 = 197.5 s and the last bridge is cut at 200 s:
** real time 180 s, share 0.9. */
static void test_share_constructed(void **state) {
    (void)state;
    cp_ngsim_vehicle v[3] = {constant_vehicle(1, 20.0, 301), constant_vehicle(2, 20.5, 301),
                             constant_vehicle(3, 30.0, 301)};
    const cp_ngsim_vehicle *pv[3] = {&v[0], &v[1], &v[2]};
    cp_stitch_params p = cp_stitch_defaults();
    p.duration_s = 200.0;
    int n_opened_by_others = 0;
    for (uint64_t seed = 1; seed <= 5; seed++) {
        cp_rng rng;
        cp_rng_seed(&rng, seed, cp_rng_stream(CP_RNG_STITCH, 0));
        cp_stitch_result r;
        cp_diag d;
        cp_diag_clear(&d);
        /* only the first two: the share by hand */
        int rc = cp_stitch_lane(&r, &p, pv, 2, &rng, &d);
        if (rc != CP_OK) {
            fail_msg("%s", d.msg);
        }
        assert_int_equal(r.n, 2001);
        assert_int_equal(r.n_segments, 12);
        assert_near(r.ngsim_share, 0.9, 1e-9);
        for (size_t i = 0; i < r.n_segments; i++) {
            const cp_stitch_segment *s = &r.segments[i];
            double len = s->t1_s - s->t0_s;
            if (i == 11) {
                assert_near(len, 2.5, 1e-9);
            } else {
                assert_near(len, s->kind == CP_STITCH_REAL ? 30.0 : 3.5, 1e-9);
            }
        }
        /* mid-plateau of the first bridge: 0.1 m/s after the ramp + 0.5 s at 0.2 m/s^2 */
        double v0 = r.v_mps[0];
        double sign = v0 < 20.25 ? 1.0 : -1.0;
        assert_near(r.v_mps[315], v0 + sign * 0.2, 1e-9);
        assert_near(r.v_mps[335], v0 + sign * 0.5, 1e-9);
        cp_stitch_free(&r);

        /* with the 30 m/s vehicle added (never within reach of 20 m/s), it is skipped */
        cp_rng_seed(&rng, seed, cp_rng_stream(CP_RNG_STITCH, 0));
        rc = cp_stitch_lane(&r, &p, pv, 3, &rng, &d);
        assert_int_equal(rc, CP_OK);
        for (size_t i = 1; i < r.n_segments; i++) {
            assert_int_not_equal(r.segments[i].vehicle_id, 3);
        }
        if (r.segments[0].vehicle_id != 3) { /* it may only open the profile */
            assert_near(r.ngsim_share, 0.9, 1e-9);
            n_opened_by_others++;
        }
        cp_stitch_free(&r);
    }
    assert_true(n_opened_by_others > 0);
    /* the share of a hand-made list, with a piece beyond the duration clipped */
    cp_stitch_segment segs[] = {
        {CP_STITCH_REAL, 1, 0.0, 10.0, 0.0},
        {CP_STITCH_BRIDGE, 2, 10.0, 12.0, 0.0},
        {CP_STITCH_REAL, 2, 12.0, 25.0, 0.0},
    };
    assert_near(cp_stitch_share(segs, 3, 20.0), 18.0 / 20.0, 1e-12);
    assert_near(cp_stitch_share(segs, 2, 20.0), 10.0 / 20.0, 1e-12);
    /* a lane with one vehicle cannot be stitched */
    cp_rng rng;
    cp_rng_seed(&rng, 1, 1);
    cp_stitch_result r;
    assert_int_equal(cp_stitch_lane(&r, &p, pv, 1, &rng, NULL), CP_EINVAL);
    for (int i = 0; i < 3; i++) {
        free(v[i].v_mps);
        free(v[i].a_mps2);
    }
}

/* The runtime entry: profiles usable as lane leaders, same samples at a finer dt. */
static void test_lane_profiles_entry(void **state) {
    (void)state;
    char path[4096];
    data_path(path, sizeof path);
    cp_profile prof[5], fine[5];
    double share[5], share_fine[5];
    cp_diag d;
    cp_diag_clear(&d);
    int rc = cp_ngsim_lane_profiles(path, 5, 1, 1200.0, 0.1, prof, share, &d);
    if (rc != CP_OK) {
        fail_msg("%s", d.msg);
    }
    assert_int_equal(cp_ngsim_lane_profiles(path, 5, 1, 1200.0, 0.05, fine, share_fine, &d),
                     CP_OK);
    cp_ngsim_data data;
    load_real(&data);
    cp_stitch_params p = cp_stitch_defaults();
    cp_stitch_result res[5];
    assert_int_equal(cp_stitch_lanes(res, &data, 5, 1, &p, NULL), CP_OK);
    for (int i = 0; i < 5; i++) {
        assert_int_equal(prof[i].n, 12001);
        assert_near(cp_profile_duration(&prof[i]), 1200.0, 1e-9);
        assert_int_equal(fine[i].n, 24001);
        assert_near(share[i], res[i].ngsim_share, 1e-12);
        assert_near(share_fine[i], share[i], 1e-12);
        for (size_t k = 0; k < prof[i].n; k++) {
            assert_true(prof[i].v_mps[k] == res[i].v_mps[k]);
            assert_near(fine[i].v_mps[2 * k], prof[i].v_mps[k], 1e-12);
        }
        cp_profile_free(&prof[i]);
        cp_profile_free(&fine[i]);
        cp_stitch_free(&res[i]);
    }
    cp_ngsim_free(&data);
    /* six lanes: NGSIM has five */
    assert_int_equal(cp_ngsim_lane_profiles(path, 6, 1, 1200.0, 0.1, prof, NULL, &d),
                     CP_EINVAL);
}

static void test_loader_errors(void **state) {
    (void)state;
    struct {
        const char *text;
        int rc, line;
    } rows[] = {
        {"vehicle_id,ngsim_lane,t_s\n", CP_EINVAL, 1},
        {"vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n"
         "4,2,0.0,1.0,10.0,0.1,4.5\n4,2,0.1,2.0,x,0.1,4.5\n",
         CP_EINVAL, 3},
        {"vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n"
         "4,2,0.0,1.0,10.0,0.1,4.5\n4,2,0.2,2.0,10.0,0.1,4.5\n",
         CP_EINVAL, 3}, /* a frame missing */
        {"vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n"
         "4,2,0.0,1.0,10.0,0.1,4.5\n5,2,0.0,1.0,10.0,0.1,4.5\n4,2,0.1,2.0,10.0,0.1,4.5\n",
         CP_EINVAL, 4}, /* vehicle 4's rows split */
        {"vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n"
         "4,7,0.0,1.0,10.0,0.1,4.5\n",
         CP_EINVAL, 2}, /* on-ramp lane */
        {"vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n"
         "4,2,0.0,1.0,-1.0,0.1,4.5\n",
         CP_EINVAL, 2},
        {"vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n", CP_EINVAL, 1},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        char path[64];
        assert_non_null(write_temp(path, sizeof path, rows[i].text));
        cp_ngsim_data data;
        cp_diag d;
        cp_diag_clear(&d);
        assert_int_equal(cp_ngsim_load(&data, path, &d), rows[i].rc);
        assert_string_equal(d.file, path);
        assert_int_equal(d.line, rows[i].line);
        assert_int_equal(data.n_vehicles, 0);
        remove(path);
    }
    cp_ngsim_data data;
    cp_diag d;
    assert_int_equal(cp_ngsim_load(&data, "/nonexistent/ngsim.csv", &d), CP_EIO);
    /* a good file: two vehicles, the values as written */
    char path[64];
    write_temp(path, sizeof path,
               "vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m\n"
               "4,2,0.0,1.0,10.0,0.1,4.5\n4,2,0.1,2.0,10.5,-0.2,4.5\n"
               "9,5,0.0,1.0,12.0,0.0,5.0\n");
    assert_int_equal(cp_ngsim_load(&data, path, &d), CP_OK);
    assert_int_equal(data.n_vehicles, 2);
    assert_int_equal(data.vehicles[0].n, 2);
    assert_near(data.vehicles[0].v_mps[1], 10.5, 0);
    assert_near(data.vehicles[0].a_mps2[1], -0.2, 0);
    assert_int_equal(data.vehicles[1].lane, 5);
    assert_near(data.vehicles[1].length_m, 5.0, 0);
    cp_ngsim_free(&data);
    remove(path);
}

static void test_config_section(void **state) {
    (void)state;
    cp_config c;
    cp_config_defaults(&c);
    assert_near(c.ngsim.window_mps, 1.0, 0);
    assert_near(c.ngsim.min_segment_s, 10.0, 0);
    assert_near(c.ngsim.bridge_a_mps2, 0.2, 0);
    assert_near(c.ngsim.bridge_jerk_mps3, 0.2, 0);
    /* path defaults are anchored at the project root */
    const char *suffix = "/sumo_scenarios/us101/data/ngsim_lane_vehicles.csv";
    size_t n = strlen(c.ngsim.vehicles_csv), m = strlen(suffix);
    assert_true(n > m && c.ngsim.vehicles_csv[0] == '/');
    assert_string_equal(c.ngsim.vehicles_csv + n - m, suffix);
    char path[64];
    write_temp(path, sizeof path, "[ngsim]\nwindow_mps = 2\nbridge_jerk_mps3 = -1\n");
    cp_diag d;
    cp_diag_clear(&d);
    assert_int_equal(cp_config_load(&c, path, &d), CP_EINVAL);
    assert_int_equal(d.line, 3);
    assert_near(c.ngsim.window_mps, 2.0, 0);
    cp_stitch_params p = cp_stitch_params_from_cfg(&c.ngsim, 600.0);
    assert_near(p.window_mps, 2.0, 0);
    assert_near(p.duration_s, 600.0, 0);
    assert_near(p.dt_s, CP_NGSIM_DT_S, 0);
    remove(path);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_data_limits),
        cmocka_unit_test(test_seed_determinism),
        cmocka_unit_test(test_share_constructed),
        cmocka_unit_test(test_lane_profiles_entry),
        cmocka_unit_test(test_loader_errors),
        cmocka_unit_test(test_config_section),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
