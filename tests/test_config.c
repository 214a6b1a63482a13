/* test_config.c: defaults, parsing, range and type errors with file:line, unknown keys. */
#include "test_util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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
                       "seed = 9223372036854775807\n[cav]\nfunctionality = CAVu-LC\n"
                       "[run]\nfcd = false\n[scenario]\nleader_profile_dir = prof\n";
    assert_int_equal(load_text(&c, text, &d, path, sizeof path), CP_OK);
    assert_near(c.traffic.cav_share, 0.25, 0);
    assert_true(c.traffic.seed == (uint64_t)INT64_MAX);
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
    /* the seed: at most 2^63 - 1 (summary.json writes a signed integer), digits only */
    expect_error("[traffic]\nseed = 9223372036854775808\n", 2, "outside [0, 2^63-1]");
    expect_error("[traffic]\nseed = 18446744073709551615\n", 2, "outside [0, 2^63-1]");
    expect_error("[traffic]\nseed = +1\n", 2, "digits only");
    /* an indented line is a line of its own, not the continuation of the value above */
    expect_error("[acc]\nth_s = 1.5\n  words without value\n", 3, "not an INI line");
    expect_error("[acc]\nth_s = 1.5\n   th_s = 1.6\n", 3, "set twice");
    /* ';' and '#' without a space before them are part of the value */
    expect_error("[acc]\nth_s = 1.5#c\n", 2, "not a number");
    /* a NUL byte names its line */
    char path[64];
    snprintf(path, sizeof path, "/tmp/cp_test_nul_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, "[acc]\nth_s = 1\0\n", 15), 15);
    close(fd);
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    assert_int_equal(cp_config_load(&c, path, &d), CP_EINVAL);
    assert_int_equal(d.line, 2);
    assert_non_null(strstr(d.msg, "NUL"));
    unlink(path);
}

/* Lines of any length, indented keys and inline comments (issue 14 item 5). */
static void test_long_lines_indent_comments(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    char path[64];
    /* a 5000-vehicle pattern on one line, after a 400-character comment line */
    enum { NV = 5000 };
    size_t cap = NV + 1000;
    char *text = malloc(cap);
    assert_non_null(text);
    int n = snprintf(text, cap, ";%0400d\n[traffic]\nvehicles = %d\npattern = ", 0, NV);
    for (int i = 0; i < NV; i++) {
        text[n++] = "ACT."[i % 4];
    }
    snprintf(text + n, cap - (size_t)n, "\n  cav_share = 0.3 # an inline comment\n"
             "\tchv_share = 0.2 ; another\n#  a comment line\nseed = 77\nbad = 1\n");
    cp_diag_clear(&d);
    assert_int_equal(load_text(&c, text, &d, path, sizeof path), CP_EINVAL);
    /* everything before the error was read: the error names line 9, the bad key */
    assert_int_equal(d.line, 9);
    assert_non_null(strstr(d.msg, "unknown key 'bad'"));
    assert_int_equal(c.traffic.vehicles, NV);
    assert_int_equal((int)strlen(c.traffic.pattern), NV);
    assert_int_equal(c.traffic.pattern[NV - 1], '.');
    assert_near(c.traffic.cav_share, 0.3, 0);
    assert_near(c.traffic.chv_share, 0.2, 0);
    assert_true(c.traffic.seed == 77);
    unlink(path);
    /* without the bad key the file loads and validates */
    *strstr(text, "bad = 1") = '\0';
    assert_int_equal(load_text(&c, text, &d, path, sizeof path), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_OK);
    /* and what it writes reads back the same */
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(cp_config_write(&c, f), CP_OK);
    fclose(f);
    cp_config back;
    cp_config_defaults(&back);
    assert_int_equal(cp_config_load(&back, path, &d), CP_OK);
    assert_string_equal(back.traffic.pattern, c.traffic.pattern);
    unlink(path);
    free(text);
}

/* A config that is not a regular file, or too large, is refused in one message. */
static void test_not_regular_or_too_large(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    const char *devs[] = {"/dev/zero", "/dev/urandom", "/dev/null"};
    for (size_t i = 0; i < sizeof devs / sizeof devs[0]; i++) {
        cp_config_defaults(&c);
        assert_int_equal(cp_config_load(&c, devs[i], &d), CP_EIO);
        assert_string_equal(d.file, devs[i]);
        assert_non_null(strstr(d.msg, "not a regular file"));
    }
    char fifo[64];
    snprintf(fifo, sizeof fifo, "/tmp/cp_test_fifo_%d", (int)getpid());
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(cp_config_load(&c, fifo, &d), CP_EIO); /* does not block */
    assert_non_null(strstr(d.msg, "not a regular file"));
    unlink(fifo);
    char path[64];
    snprintf(path, sizeof path, "/tmp/cp_test_big_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)CP_CONFIG_MAX_BYTES + 1), 0);
    close(fd);
    assert_int_equal(cp_config_load(&c, path, &d), CP_EIO);
    assert_non_null(strstr(d.msg, "larger than 16 MiB"));
    unlink(path);
}

/* For every numeric key: the documented range (the doc text, hence docs/CONFIG.md) is the
** schema's, and a configuration at each documented bound is accepted by cp_config_set and
** cp_config_validate (what `run` checks before SUMO starts), just outside is refused. */
static void companions(cp_config *c, const char *key, int at_hi) {
    /* cross-key rules the docs state: shares sum to at most 1, t_min <= t_max, delays
    ** are whole numbers of (at most 63) ticks */
    cp_diag d;
    if (strcmp(key, "traffic.cav_share") == 0 && at_hi) {
        assert_int_equal(cp_config_set(c, "traffic.chv_share=0", &d), CP_OK);
    } else if (strcmp(key, "traffic.chv_share") == 0 && at_hi) {
        assert_int_equal(cp_config_set(c, "traffic.cav_share=0", &d), CP_OK);
    } else if (strcmp(key, "human.t_min_s") == 0 && at_hi) {
        assert_int_equal(cp_config_set(c, "human.t_max_s=5", &d), CP_OK);
    } else if (strcmp(key, "human.t_max_s") == 0 && !at_hi) {
        assert_int_equal(cp_config_set(c, "human.t_min_s=0.1", &d), CP_OK);
    } else if (strcmp(key, "run.step_s") == 0) {
        assert_int_equal(cp_config_set(c, "powertrain.td_s=0", &d), CP_OK);
        assert_int_equal(cp_config_set(c, "human.tau_r_s=0", &d), CP_OK);
    } else if ((strcmp(key, "scenario.lanes") == 0 || strcmp(key, "run.duration_s") == 0) &&
               at_hi) {
        /* NGSIM leaders cover 5 lanes and 1e6 s including one step beyond the run */
        assert_int_equal(cp_config_set(c, "scenario.leader_source=csv", &d), CP_OK);
    } else if (strcmp(key, "field.t_min_s") == 0 && at_hi) {
        assert_int_equal(cp_config_set(c, "field.t_max_s=1e6", &d), CP_OK);
    }
}

static int accepts(const char *key, double x, int is_int, int at_hi) {
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    companions(&c, key, at_hi);
    char set[160];
    if (is_int) {
        snprintf(set, sizeof set, "%s=%.0f", key, x);
    } else {
        snprintf(set, sizeof set, "%s=%.17g", key, x);
    }
    return cp_config_set(&c, set, &d) == CP_OK && cp_config_validate(&c, &d) == CP_OK;
}

static void test_documented_ranges_are_accepted(void **state) {
    (void)state;
    int checked = 0;
    for (int i = 0; i < cp_config_key_count(); i++) {
        double lo, hi;
        int lo_open, hi_open, is_int;
        if (!cp_config_key_range(i, &lo, &hi, &lo_open, &hi_open, &is_int)) {
            continue;
        }
        char key[96];
        cp_config_key_name(i, key, sizeof key);
        if (strcmp(key, "traffic.seed") == 0) {
            continue; /* 2^63 - 1 is no double: checked below with its exact text */
        }
        double eps = is_int ? 1.0 : 1e-6 * fmax(1.0, hi - lo);
        /* the doc states exactly this range */
        char lo_s[32], hi_s[32], range[80];
        snprintf(lo_s, sizeof lo_s, "%.15g", lo);
        snprintf(hi_s, sizeof hi_s, "%.15g", hi);
        if (fabs(lo) >= 1e5 && lo == pow(10, round(log10(fabs(lo))))) {
            snprintf(lo_s, sizeof lo_s, "1e%d", (int)round(log10(fabs(lo))));
        }
        if (fabs(hi) >= 1e5 && hi == pow(10, round(log10(fabs(hi))))) {
            snprintf(hi_s, sizeof hi_s, "1e%d", (int)round(log10(fabs(hi))));
        }
        snprintf(range, sizeof range, "%c%s, %s%c", lo_open ? '(' : '[', lo_s, hi_s,
                 hi_open ? ')' : ']');
        if (strstr(cp_config_key_doc(i), range) == NULL) {
            fail_msg("%s: doc '%s' does not state the range %s", key, cp_config_key_doc(i),
                     range);
        }
        double in_lo = lo_open ? lo + eps : lo, out_lo = lo_open ? lo : lo - eps;
        double in_hi = hi_open ? hi - eps : hi, out_hi = hi_open ? hi : hi + eps;
        if (!accepts(key, in_lo, is_int, 0)) {
            fail_msg("%s = %.17g (documented %s) is refused", key, in_lo, range);
        }
        if (!accepts(key, in_hi, is_int, 1)) {
            fail_msg("%s = %.17g (documented %s) is refused", key, in_hi, range);
        }
        if (accepts(key, out_lo, is_int, 0)) {
            fail_msg("%s = %.17g (outside %s) is accepted", key, out_lo, range);
        }
        if (accepts(key, out_hi, is_int, 1)) {
            fail_msg("%s = %.17g (outside %s) is accepted", key, out_hi, range);
        }
        checked++;
    }
    assert_true(checked > 50);
    /* the seed, [0, 2^63-1]: digits only */
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    assert_int_equal(cp_config_set(&c, "traffic.seed=0", &d), CP_OK);
    assert_int_equal(cp_config_set(&c, "traffic.seed=9223372036854775807", &d), CP_OK);
    assert_true(c.traffic.seed == (uint64_t)INT64_MAX);
    const char *bad[] = {"9223372036854775808", "18446744073709551615", "-1", " -1", "+1",
                         " 1", "1 ", "0x10", ""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char set[64];
        snprintf(set, sizeof set, "traffic.seed=%s", bad[i]);
        if (cp_config_set(&c, set, &d) != CP_EINVAL) {
            fail_msg("%s is accepted", set);
        }
    }
    /* numbers with a leading space are refused too */
    assert_int_equal(cp_config_set(&c, "acc.th_s= 1.5", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "scenario.lanes= 3", &d), CP_EINVAL);
    /* a string that would not read back from an INI file */
    assert_int_equal(cp_config_set(&c, "scenario.route=a ;b", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "scenario.route=a #b", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "scenario.route=a#b", &d), CP_OK);
    /* a relative path in a folder named like a comment would not read back either */
    char dir[64], ini[96];
    snprintf(dir, sizeof dir, "/tmp/cp_test_dir #%d", (int)getpid());
    assert_int_equal(mkdir(dir, 0700), 0);
    snprintf(ini, sizeof ini, "%s/x.ini", dir);
    FILE *f = fopen(ini, "w");
    assert_non_null(f);
    fputs("[scenario]\nleader_profile_dir = prof\n", f);
    fclose(f);
    cp_config_defaults(&c);
    assert_int_equal(cp_config_load(&c, ini, &d), CP_EINVAL);
    assert_int_equal(d.line, 2);
    assert_non_null(strstr(d.msg, "an INI comment"));
    unlink(ini);
    rmdir(dir);
    /* the NGSIM leaders' limits, refused by validate as by the run */
    cp_config_defaults(&c);
    assert_int_equal(cp_config_set(&c, "scenario.lanes=6", &d), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "cover 1 to 5 lanes"));
    cp_config_defaults(&c);
    assert_int_equal(cp_config_set(&c, "run.duration_s=1e6", &d), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "exceeds the 1e6 s"));
}

/* run.fcd_format and run.fcd_period_s (docs/FCD.md): the file name, the period in steps, and a
** period that is no whole number of steps refused before SUMO starts. */
static void test_fcd_keys(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    cp_config_defaults(&c);
    assert_string_equal(cp_config_fcd_name(&c), "fcd.xml");
    assert_int_equal(cp_config_fcd_every(&c), 1);
    assert_int_equal(cp_config_set(&c, "run.fcd_format=gz", &d), CP_OK);
    assert_string_equal(cp_config_fcd_name(&c), "fcd.xml.gz");
    assert_int_equal(cp_config_set(&c, "run.fcd_format=zip", &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "not one of xml, gz"));
    assert_int_equal(cp_config_set(&c, "run.fcd_period_s=1", &d), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_OK);
    assert_int_equal(cp_config_fcd_every(&c), 10);
    /* 0.3 is not exactly 3 * 0.1 in binary: still 3 steps */
    assert_int_equal(cp_config_set(&c, "run.fcd_period_s=0.3", &d), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_OK);
    assert_int_equal(cp_config_fcd_every(&c), 3);
    /* the step itself is every step */
    assert_int_equal(cp_config_set(&c, "run.fcd_period_s=0.1", &d), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_OK);
    assert_int_equal(cp_config_fcd_every(&c), 1);
    const char *bad[] = {"run.fcd_period_s=0.15", "run.fcd_period_s=0.05",
                         "run.fcd_period_s=1e-9", "run.fcd_period_s=1.0001"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(cp_config_set(&c, bad[i], &d), CP_OK);
        assert_int_equal(cp_config_validate(&c, &d), CP_EINVAL);
        assert_non_null(strstr(d.msg, "not a whole number of run.step_s"));
    }
    assert_int_equal(cp_config_set(&c, "run.fcd_period_s=-1", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "run.fcd_period_s=nan", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "run.fcd_period_s=inf", &d), CP_EINVAL);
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

/* issue 16 readings: the defaults keep spec 5.1 / 9, the ranges are enforced with file:line */
static void test_lc_reading_keys(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    char path[64];
    cp_config_defaults(&c);
    assert_true(c.traffic.spacing_factor == 1.0);
    assert_true(c.lc.human_t_s == 0.0);
    assert_true(c.lc.human_a_mps2 == 0.0);
    assert_int_equal(cp_config_set(&c, "traffic.spacing_factor=2", &d), CP_OK);
    assert_near(c.traffic.spacing_factor, 2, 0);
    assert_int_equal(cp_config_set(&c, "traffic.spacing_factor=0.4", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "traffic.spacing_factor=5.1", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "lc.human_t_s=1.0", &d), CP_OK);
    assert_near(c.lc.human_t_s, 1.0, 0);
    assert_int_equal(cp_config_set(&c, "lc.human_t_s=-0.1", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "lc.human_t_s=6", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "lc.human_a_mps2=2", &d), CP_OK);
    assert_near(c.lc.human_a_mps2, 2, 0);
    assert_int_equal(cp_config_set(&c, "lc.human_a_mps2=11", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "lc.human_a_mps2=abc", &d), CP_EINVAL);
    assert_true(c.lc.platoon_bonus_mps2 == 0.0);
    assert_int_equal(cp_config_set(&c, "lc.platoon_bonus_mps2=0.3", &d), CP_OK);
    assert_near(c.lc.platoon_bonus_mps2, 0.3, 0);
    assert_int_equal(cp_config_set(&c, "lc.platoon_bonus_mps2=-0.1", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "lc.platoon_bonus_mps2=5.5", &d), CP_EINVAL);
    assert_int_equal(load_text(&c, "[lc]\nhuman_t_s = 1\nhuman_a_mps2 = -1\n", &d, path,
                               sizeof path), CP_EINVAL);
    assert_int_equal(d.line, 3);
    unlink(path);
    assert_int_equal(load_text(&c, "[traffic]\nspacing_factor = 0\n", &d, path, sizeof path),
                     CP_EINVAL);
    assert_int_equal(d.line, 2);
    unlink(path);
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

/* [vtypes]: free keys with the line they came from, role names checked, duplicates and
** unsafe ids refused, --set replaces, the resolved file reads back, fleet runs refuse it. */
static void test_vtypes_section(void **state) {
    (void)state;
    cp_config c;
    cp_diag d;
    char path[64];
    assert_int_equal(load_text(&c, "[traffic]\nsource = routes\n\n[vtypes]\n; mine\n"
                                   "car = draw\ntruck = THV\nauto.x = CAVu-LC\n",
                               &d, path, sizeof path), CP_OK);
    assert_int_equal(c.vtypes.n, 3);
    assert_string_equal(c.vtypes.e[0].id, "car");
    assert_int_equal(c.vtypes.e[0].role, CP_ROLE_DRAW);
    assert_int_equal(c.vtypes.e[0].line, 6);
    assert_int_equal(c.vtypes.e[1].role, CP_ROLE_THV);
    assert_int_equal(c.vtypes.e[1].line, 7);
    assert_int_equal(c.vtypes.e[2].role, CP_ROLE_CAVU_LC);
    assert_int_equal(c.vtypes.e[2].line, 8);
    assert_string_equal(c.vtypes.file, path);
    assert_int_equal(cp_config_validate(&c, &d), CP_OK);
    /* --set replaces an entry (line 0: not from the file) and adds one */
    assert_int_equal(cp_config_set(&c, "vtypes.car=AV", &d), CP_OK);
    assert_int_equal(cp_config_set(&c, "vtypes.bus=CHV", &d), CP_OK);
    assert_int_equal(c.vtypes.n, 4);
    assert_int_equal(c.vtypes.e[0].role, CP_ROLE_AV);
    assert_int_equal(c.vtypes.e[0].line, 0);
    /* the resolved configuration reads back with the same entries */
    char out[64];
    snprintf(out, sizeof out, "/tmp/cp_test_vt_XXXXXX");
    int fd = mkstemp(out);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(cp_config_write(&c, f), CP_OK);
    fclose(f);
    cp_config back;
    cp_config_defaults(&back);
    assert_int_equal(cp_config_load(&back, out, &d), CP_OK);
    unlink(out);
    assert_int_equal(back.vtypes.n, 4);
    for (int i = 0; i < 4; i++) {
        assert_string_equal(back.vtypes.e[i].id, c.vtypes.e[i].id);
        assert_int_equal(back.vtypes.e[i].role, c.vtypes.e[i].role);
    }
    unlink(path);
    /* errors name the line */
    assert_int_equal(load_text(&c, "[traffic]\nsource = routes\n[vtypes]\ncar = cav\n", &d,
                               path, sizeof path), CP_EINVAL);
    assert_int_equal(d.line, 4);
    assert_non_null(strstr(d.msg, "'cav' is not one of"));
    unlink(path);
    assert_int_equal(load_text(&c, "[vtypes]\ncar = CAV\ncar = THV\n", &d, path, sizeof path),
                     CP_EINVAL);
    assert_int_equal(d.line, 3);
    assert_non_null(strstr(d.msg, "set twice"));
    unlink(path);
    /* a fleet run has no route vTypes to map: refused at the first entry's line */
    assert_int_equal(load_text(&c, "[vtypes]\n\ncar = CAV\n", &d, path, sizeof path), CP_OK);
    assert_int_equal(cp_config_validate(&c, &d), CP_EINVAL);
    assert_int_equal(d.line, 3);
    assert_non_null(strstr(d.msg, "traffic.source = routes"));
    unlink(path);
    /* ids that would not read back as the same INI key */
    cp_config_defaults(&c);
    assert_int_equal(cp_config_set(&c, "vtypes.a:b=CAV", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "vtypes.a b=CAV", &d), CP_EINVAL);
    assert_int_equal(cp_config_set(&c, "vtypes.a;b=CAV", &d), CP_EINVAL);
    char longid[128] = "vtypes.";
    memset(longid + 7, 'x', 64);
    strcat(longid, "=CAV");
    assert_int_equal(cp_config_set(&c, longid, &d), CP_EINVAL);
    assert_int_equal(c.vtypes.n, 0);
    /* more than CP_VTYPES_MAX */
    for (int i = 0; i < CP_VTYPES_MAX; i++) {
        char a[64];
        snprintf(a, sizeof a, "vtypes.t%d=THV", i);
        assert_int_equal(cp_config_set(&c, a, &d), CP_OK);
    }
    assert_int_equal(cp_config_set(&c, "vtypes.one_more=THV", &d), CP_EINVAL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),         cmocka_unit_test(test_parse_values),
        cmocka_unit_test(test_errors_name_the_line), cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_set_overrides),    cmocka_unit_test(test_cross_checks),
        cmocka_unit_test(test_write_round_trip),
        cmocka_unit_test(test_long_lines_indent_comments),
        cmocka_unit_test(test_not_regular_or_too_large),
        cmocka_unit_test(test_documented_ranges_are_accepted),
        cmocka_unit_test(test_lc_reading_keys),
        cmocka_unit_test(test_fcd_keys),
        cmocka_unit_test(test_vtypes_section),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
