/* test_progress.c: the run's progress line (progress.h) through a FILE* and a fake clock. */
#include "test_util.h"

#include <string.h>

#include "progress.h"

typedef struct fake_clock {
    double now_s;
} fake_clock;

static double fake_now(void *ctx) {
    return ((fake_clock *)ctx)->now_s;
}

/* Everything written to f so far, NUL-terminated, into buf. */
static const char *contents(FILE *f, char *buf, size_t cap) {
    fflush(f);
    long end = ftell(f);
    rewind(f);
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    fseek(f, end, SEEK_SET);
    return buf;
}

static void test_quiet_without_stream(void **state) {
    (void)state;
    fake_clock c = {0};
    cp_progress p;
    cp_progress_init(&p, NULL, 100.0, fake_now, &c);
    for (int k = 0; k < 100; k++) {
        c.now_s += 1.0;
        cp_progress_update(&p, k);
    }
    cp_progress_finish(&p);
    assert_int_equal(p.lines, 0);
    cp_progress_update(NULL, 1.0); /* accepted */
    cp_progress_finish(NULL);
}

static void test_first_line_after_interval(void **state) {
    (void)state;
    FILE *f = tmpfile();
    assert_non_null(f);
    fake_clock c = {.now_s = 1000.0};
    cp_progress p;
    cp_progress_init(&p, f, 1200.0, fake_now, &c);
    char buf[4096];
    cp_progress_update(&p, 0.1); /* the origin: nothing shown */
    c.now_s += 0.1;
    cp_progress_update(&p, 10.1); /* within the interval: nothing */
    assert_string_equal(contents(f, buf, sizeof buf), "");
    c.now_s += 0.9; /* 1 wall s after the origin, 300 simulated s: 300 sim s per wall s */
    cp_progress_update(&p, 300.1);
    assert_string_equal(contents(f, buf, sizeof buf),
                        "\r\033[Krun: t = 300.1 / 1200.0 s (25 %), 300.0 sim s/wall s, "
                        "ETA 0:03");
    cp_progress_finish(&p);
    const char *all = contents(f, buf, sizeof buf);
    size_t n = strlen(all);
    assert_true(n > 4);
    assert_string_equal(all + n - 4, "\r\033[K"); /* the line is erased at the end */
    cp_progress_finish(&p);                       /* a second finish writes nothing */
    assert_int_equal(strlen(contents(f, buf, sizeof buf)), n);
    fclose(f);
}

/* A fast run updates the line a few times per wall second, never once per step. */
static void test_rate_limited(void **state) {
    (void)state;
    FILE *f = tmpfile();
    assert_non_null(f);
    fake_clock c = {0};
    cp_progress p;
    cp_progress_init(&p, f, 1e6, fake_now, &c);
    for (int k = 0; k <= 10240; k++) { /* 10 wall s at 1/1024 s per step (exact) */
        c.now_s = k / 1024.0;
        cp_progress_update(&p, 0.1 * k);
    }
    /* one line per CP_PROGRESS_INTERVAL_S: 10 s / 0.25 s */
    assert_int_equal(p.lines, 40);
    char buf[1 << 16];
    const char *s = contents(f, buf, sizeof buf);
    assert_null(strchr(s, '\n')); /* one line, rewritten in place */
    int erases = 0;
    for (const char *q = s; (q = strstr(q, "\r\033[K")) != NULL; q++) {
        erases++;
    }
    assert_int_equal(erases, 40);
    fclose(f);
}

static void test_format(void **state) {
    (void)state;
    fake_clock c = {0};
    cp_progress p;
    cp_progress_init(&p, NULL, 36000.0, fake_now, &c);
    p.t0_s = 0.0;
    char buf[160];
    /* no wall time yet: rate and ETA unknown */
    assert_string_equal(cp_progress_format(&p, 0.0, 0.0, buf, sizeof buf),
                        "run: t = 0.0 / 36000.0 s (0 %), ? sim s/wall s, ETA ?");
    /* 2 sim s per wall s, 34200 s left: 4:45:00 */
    assert_string_equal(cp_progress_format(&p, 1800.0, 900.0, buf, sizeof buf),
                        "run: t = 1800.0 / 36000.0 s (5 %), 2.0 sim s/wall s, ETA 4:45:00");
    /* past the end (the last step) stays at 100 % */
    assert_string_equal(cp_progress_format(&p, 36000.1, 10.0, buf, sizeof buf),
                        "run: t = 36000.1 / 36000.0 s (100 %), 3600.0 sim s/wall s, ETA 0:00");
    /* a small buffer is cut, never overrun */
    char small[8];
    assert_string_equal(cp_progress_format(&p, 1.0, 1.0, small, sizeof small), "run: t ");
}

/* A stream that cannot be written (the terminal went away) stops the display, silently. */
static void test_write_failure_stops(void **state) {
    (void)state;
    FILE *f = fopen("/dev/full", "w");
    assert_non_null(f); /* Linux always has /dev/full: a failure, never a skip */
    fake_clock c = {0};
    cp_progress p;
    cp_progress_init(&p, f, 100.0, fake_now, &c);
    cp_progress_update(&p, 0.0);
    c.now_s = 1.0;
    cp_progress_update(&p, 10.0);
    assert_null(p.out);
    assert_int_equal(p.lines, 0);
    c.now_s = 2.0;
    cp_progress_update(&p, 20.0); /* nothing more */
    cp_progress_finish(&p);
    fclose(f);
}

static void test_monotonic_clock(void **state) {
    (void)state;
    double a = cp_progress_monotonic_s(NULL), b = cp_progress_monotonic_s(NULL);
    assert_true(b >= a);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quiet_without_stream),
        cmocka_unit_test(test_first_line_after_interval),
        cmocka_unit_test(test_rate_limited),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_write_failure_stops),
        cmocka_unit_test(test_monotonic_clock),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
