/* test_profile_fleet.c: leader profiles, composition draw and the id map. */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "fleet.h"
#include "idmap.h"
#include "profile.h"

static void test_profile_interpolates(void **state) {
    (void)state;
    char path[64];
    write_temp(path, sizeof path, "t_s,v_mps\n0,10\n1,12\n3,12\n");
    cp_profile p;
    cp_diag d;
    assert_int_equal(cp_profile_load(&p, path, &d), CP_OK);
    assert_int_equal(p.n, 3);
    assert_near(cp_profile_speed(&p, 0.5), 11.0, 1e-12);
    assert_near(cp_profile_speed(&p, 2.0), 12.0, 1e-12);
    assert_near(cp_profile_speed(&p, 99.0), 12.0, 1e-12);
    assert_near(cp_profile_duration(&p), 3.0, 0);
    cp_profile_free(&p);
    unlink(path);
}

static void expect_profile_error(const char *text, int line) {
    char path[64];
    write_temp(path, sizeof path, text);
    cp_profile p;
    cp_diag d;
    assert_int_equal(cp_profile_load(&p, path, &d), CP_EINVAL);
    assert_int_equal(d.line, line);
    unlink(path);
}

static void test_profile_errors(void **state) {
    (void)state;
    expect_profile_error("time,speed\n0,1\n", 1);
    expect_profile_error("t_s,v_mps\n0,1\n0,2\n", 3);
    expect_profile_error("t_s,v_mps\n0,1\n1,x\n", 3);
    expect_profile_error("t_s,v_mps\n0,-1\n", 2);
    expect_profile_error("t_s,v_mps\n1,5\n", 2);
    expect_profile_error("t_s,v_mps\n", 1);
}

static void test_fleet_counts_and_shuffle(void **state) {
    (void)state;
    cp_kind k[100], k2[100], k3[100];
    assert_int_equal(cp_fleet_draw(k, 100, 0.1, 0.05, 7), CP_OK);
    int counts[4] = {0};
    for (int i = 0; i < 100; i++) {
        counts[k[i]]++;
    }
    assert_int_equal(counts[CP_KIND_AUTO], 10);
    assert_int_equal(counts[CP_KIND_CHV], 5);
    assert_int_equal(counts[CP_KIND_THV], 85);
    assert_int_equal(cp_fleet_draw(k2, 100, 0.1, 0.05, 7), CP_OK);
    assert_memory_equal(k, k2, sizeof k);
    assert_int_equal(cp_fleet_draw(k3, 100, 0.1, 0.05, 8), CP_OK);
    assert_true(memcmp(k, k3, sizeof k) != 0);
    assert_int_equal(cp_fleet_draw(k, 100, 0.7, 0.5, 1), CP_EINVAL);
    int a, c;
    cp_fleet_counts(100, 0.01, 0.01, &a, &c);
    assert_int_equal(a, 1);
    assert_int_equal(c, 1);
}

static void test_fleet_pattern(void **state) {
    (void)state;
    cp_kind k[4];
    assert_int_equal(cp_fleet_from_pattern(k, 4, "ATCA"), CP_OK);
    assert_int_equal(k[0], CP_KIND_AUTO);
    assert_int_equal(k[1], CP_KIND_THV);
    assert_int_equal(k[2], CP_KIND_CHV);
    assert_int_equal(k[3], CP_KIND_AUTO);
    assert_int_equal(cp_fleet_from_pattern(k, 4, "ATXA"), CP_EINVAL);
    assert_int_equal(cp_fleet_from_pattern(k, 4, "ATA"), CP_EINVAL);
}

/* A route vehicle's role (cp_fleet_entry): [vtypes] first, then our own types' rules, and
** an unknown vType refused; draw as the corridor's shares. */
static void test_fleet_entry(void **state) {
    (void)state;
    cp_vtypes m = {0};
    cp_entry e;
    /* nothing mapped: our types' rules, the user's types refused */
    assert_int_equal(cp_fleet_entry(&m, "car", 0.5, 0.3, 0.2, 1, &e), CP_EINVAL);
    assert_int_equal(cp_fleet_entry(&m, "DEFAULT_VEHTYPE", 0.5, 0.3, 0.2, 1, &e), CP_EINVAL);
    assert_int_equal(cp_fleet_entry(&m, "LEAD", 0.5, 0.3, 0.2, 1, &e), CP_EINVAL);
    assert_int_equal(cp_fleet_entry(&m, "CAVu", 0.99, 0.0, 0.0, 0, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_AUTO);
    assert_int_equal(e.func, 2);
    assert_int_equal(e.own_type, 0);
    assert_int_equal(cp_fleet_entry(&m, "CAVu-LC", 0.99, 0.0, 0.0, 0, &e), CP_OK);
    assert_int_equal(e.func, 3);
    assert_int_equal(cp_fleet_entry(&m, "CHV", 0.0, 0.3, 0.0, 0, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_CHV);
    /* THV is drawn: automated below cav_share, CHV in the next chv_share, THV above */
    assert_int_equal(cp_fleet_entry(&m, "THV", 0.29, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_AUTO);
    assert_int_equal(e.func, 1);
    assert_int_equal(cp_fleet_entry(&m, "THV", 0.3, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_CHV);
    assert_int_equal(cp_fleet_entry(&m, "THV", 0.5, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_THV);
    /* a ramp vehicle is never automated */
    assert_int_equal(cp_fleet_entry(&m, "THV_RAMP", 0.1, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_THV);
    assert_int_equal(e.ramp, 1);
    assert_int_equal(cp_fleet_entry(&m, "THV_RAMP", 0.4, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_CHV);
    /* mapped: the user's types, and an override of ours */
    m.n = 4;
    snprintf(m.e[0].id, sizeof m.e[0].id, "car");
    m.e[0].role = CP_ROLE_DRAW;
    snprintf(m.e[1].id, sizeof m.e[1].id, "truck");
    m.e[1].role = CP_ROLE_THV;
    snprintf(m.e[2].id, sizeof m.e[2].id, "auto");
    m.e[2].role = CP_ROLE_CAVU;
    snprintf(m.e[3].id, sizeof m.e[3].id, "THV");
    m.e[3].role = CP_ROLE_THV;
    assert_int_equal(cp_fleet_entry(&m, "car", 0.1, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_AUTO);
    assert_int_equal(e.func, 1);
    assert_int_equal(e.own_type, 1);
    assert_int_equal(e.mapped, 1);
    assert_int_equal(cp_fleet_entry(&m, "car", 0.4, 0.3, 0.2, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_CHV);
    assert_int_equal(cp_fleet_entry(&m, "truck", 0.0, 1.0, 0.0, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_THV);
    assert_int_equal(cp_fleet_entry(&m, "auto", 0.9, 0.0, 0.0, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_AUTO);
    assert_int_equal(e.func, 2);
    assert_int_equal(cp_fleet_entry(&m, "THV", 0.0, 1.0, 0.0, 1, &e), CP_OK);
    assert_int_equal(e.kind, CP_KIND_THV);
    assert_int_equal(e.own_type, 0);
    assert_int_equal(cp_fleet_entry(&m, "Car", 0.0, 1.0, 0.0, 1, &e), CP_EINVAL);
    /* roles of kinds */
    assert_int_equal(cp_role_of(CP_KIND_AUTO, 3), CP_ROLE_CAVU_LC);
    assert_int_equal(cp_role_of(CP_KIND_CHV, 0), CP_ROLE_CHV);
    assert_int_equal(cp_role_of(CP_KIND_LEAD, 0), -1);
    assert_string_equal(cp_role_names[CP_ROLE_CAVU_LC], "CAVu-LC");
}

static void test_idmap(void **state) {
    (void)state;
    cp_idmap m;
    assert_int_equal(cp_idmap_init(&m, 1000), CP_OK);
    char id[32];
    for (int i = 0; i < 1000; i++) {
        snprintf(id, sizeof id, "veh.%d", i);
        assert_int_equal(cp_idmap_put(&m, id, i * 3), CP_OK);
    }
    for (int i = 0; i < 1000; i++) {
        snprintf(id, sizeof id, "veh.%d", i);
        assert_int_equal(cp_idmap_get(&m, id), i * 3);
    }
    assert_int_equal(cp_idmap_get(&m, "missing"), -1);
    assert_int_equal(cp_idmap_put(&m, "veh.5", 1), CP_OK);
    assert_int_equal(cp_idmap_get(&m, "veh.5"), 1);
    cp_idmap_free(&m);
    /* a full map refuses, grows and keeps every entry */
    assert_int_equal(cp_idmap_init(&m, 4), CP_OK);
    int n = 0;
    for (;; n++) {
        snprintf(id, sizeof id, "edge%d", n);
        if (cp_idmap_put(&m, id, n) == CP_ERANGE) {
            break;
        }
    }
    assert_true(n >= 4 && n < 64);
    for (int round = 0; round < 6; round++) {
        size_t cap = m.cap;
        assert_int_equal(cp_idmap_grow(&m), CP_OK);
        assert_int_equal(m.cap, 2 * cap);
        for (; cp_idmap_put(&m, (snprintf(id, sizeof id, "edge%d", n), id), n) == CP_OK; n++) {
        }
    }
    assert_true(n > 500);
    for (int i = 0; i < n; i++) {
        snprintf(id, sizeof id, "edge%d", i);
        assert_int_equal(cp_idmap_get(&m, id), i);
    }
    assert_int_equal((int)m.count, n);
    cp_idmap_free(&m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_profile_interpolates), cmocka_unit_test(test_profile_errors),
        cmocka_unit_test(test_fleet_counts_and_shuffle), cmocka_unit_test(test_fleet_pattern), cmocka_unit_test(test_fleet_entry),
        cmocka_unit_test(test_idmap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
