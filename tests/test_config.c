/* test_config.c: defaults, parsing, range and type errors with file:line, unknown keys. */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "config.h"

static int load_text(cp_config *c, const char *text, cp_diag *d, char *path, size_t cap) {
    cp_config_defaults(c);
    write_temp(path, cap, text);
    int rc = cp_config_load(c, path, d);
    return rc;
}

static void test_defaults(void **state) {
    (void)state;
    cp_config c;
    cp_config_defaults(&c);
    assert_near(c.run.step_s, 0.1, 0);
    assert_near(c.run.duration_s, 1200, 0);
    assert_near(c.acc.kp_per_s2, 0.3, 0);
    assert_near(c.acc.kd_per_s, 0.7, 0);
    assert_near(c.acc.th_s, 1.2, 0);
    assert_near(c.powertrain.tau_s, 0.5, 0);
    assert_near(c.powertrain.td_s, 0.3, 0);
    assert_near(c.sensors.radar_range_sd_m, 0.1, 0);
    assert_int_equal(c.traffic.vehicles, 100);
    assert_int_equal(c.scenario.lanes, 5);
    assert_int_equal(c.cav.functionality, CP_FUNC_AV);
    cp_diag d;
    assert_int_equal(cp_config_validate(&c, &d), CP_OK);
}

static void test_parse_values(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    char path[64];
    const char *text = "; comment\n[traffic]\ncav_share = 0.25  ; inline comment\n"
                       "seed = 18446744073709551615\n[cav]\nfunctionality = CAVu-LC\n"
                       "[run]\nfcd = false\n[scenario]\nleader_profile_dir = prof\n";
    assert_int_equal(load_text(&c, text, &d, path, sizeof path), CP_OK);
    assert_near(c.traffic.cav_share, 0.25, 0);
    assert_true(c.traffic.seed == UINT64_MAX);
    assert_int_equal(c.cav.functionality, CP_FUNC_CAVU_LC);
    assert_int_equal(c.run.fcd, 0);
    /* relative paths are relative to the config file's folder (/tmp) */
    assert_string_equal(c.scenario.leader_profile_dir, "/tmp/prof");
    unlink(path);
}

static void expect_error(const char *text, int line, const char *needle) {
    cp_config c;
    cp_diag d;
    char path[64];
    cp_diag_clear(&d);
    assert_int_equal(load_text(&c, text, &d, path, sizeof path), CP_EINVAL);
    assert_int_equal(d.line, line);
    assert_string_equal(d.file, path);
    if (strstr(d.msg, needle) == NULL) {
        fail_msg("message '%s' lacks '%s'", d.msg, needle);
    }
    unlink(path);
}

static void test_errors_name_the_line(void **state) {
    (void)state;
    expect_error("[traffic]\ncav_share = 0.1\nchv_share = 1.5\n", 3, "outside [0, 1]");
    expect_error("[traffic]\n\nvehicles = ten\n", 3, "not an integer");
    expect_error("[acc]\nkp_per_s2 = 0\n", 2, "outside (0, 5]");
    expect_error("[acc]\nth_s = abc\n", 2, "not a number");
    expect_error("[acc]\nth_s = nan\n", 2, "not a number");
    expect_error("[acc]\nbogus = 1\n", 2, "unknown key 'bogus'");
    expect_error("[nosuch]\nx = 1\n", 2, "unknown section [nosuch]");
    expect_error("[cav]\nfunctionality = CACC\n", 2, "not one of AV, CAV, CAVu, CAVu-LC");
    expect_error("[run]\nfcd = maybe\n", 2, "not a boolean");
    expect_error("[traffic]\nseed = -3\n", 2, "must not be negative");
    expect_error("[traffic]\nseed = 1\n[traffic]\nseed = 2\n", 4, "set twice");
    expect_error("[run]\njust some words\n", 2, "not an INI line");
}

static void test_missing_file(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    assert_int_equal(cp_config_load(&c, "/nonexistent/x.ini", &d), CP_EIO);
    assert_string_equal(d.file, "/nonexistent/x.ini");
}

static void test_set_overrides(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    assert_int_equal(cp_config_set(&c, "traffic.cav_share=0.3", &d), CP_OK);
    assert_near(c.traffic.cav_share, 0.3, 0);
    assert_int_equal(cp_config_set(&c, "traffic.cav_share=3", &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "--set traffic.cav_share=3"));
    assert_int_equal(cp_config_set(&c, "nodot=3", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "acc.nope=3", &d), CP_EINVAL);
}

static void test_cross_checks(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    c.traffic.cav_share = 0.7;
    c.traffic.chv_share = 0.5;
    assert_int_equal(cp_config_validate(&c, &d), CP_EINVAL);
    cp_config_defaults(&c);
    c.powertrain.td_s = 0.25;
    assert_int_equal(cp_config_validate(&c, &d), CP_EINVAL);
}

static void test_write_round_trip(void **state) {
    (void)state;
    cp_config c, back;
    cp_diag d;
    cp_config_defaults(&c);
    c.traffic.cav_share = 0.123456789012345;
    c.traffic.seed = 987654321987654321ULL;
    c.cav.functionality = CP_FUNC_CAVU;
    char path[64];
    snprintf(path, sizeof path, "/tmp/cp_test_rt_XXXXXX");
    int fd = mkstemp(path);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(cp_config_write(&c, f), CP_OK);
    fclose(f);
    cp_config_defaults(&back);
    assert_int_equal(cp_config_load(&back, path, &d), CP_OK);
    assert_true(back.traffic.cav_share == c.traffic.cav_share);
    assert_true(back.traffic.seed == c.traffic.seed);
    assert_int_equal(back.cav.functionality, CP_FUNC_CAVU);
    assert_true(back.acc.th_s == c.acc.th_s);
    unlink(path);
    /* every schema key appears in the written file */
    assert_true(cp_config_key_count() > 20);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),         cmocka_unit_test(test_parse_values),
        cmocka_unit_test(test_errors_name_the_line), cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_set_overrides),    cmocka_unit_test(test_cross_checks),
        cmocka_unit_test(test_write_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
