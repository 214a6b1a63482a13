/* test_rundir.c: the output folder of `cavplatoon run` (rundir.h): which folders may receive a
** run, the marker, checked closes, the FCD and log checks, the atomic placing. No SUMO: the
** FCD files are written here in SUMO's layout. */
#define _GNU_SOURCE
#include "test_util.h"

#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "rundir.h"

static char g_root[64];

static void path_of(char *buf, size_t cap, const char *name) {
    snprintf(buf, cap, "%s/%s", g_root, name);
}

static void put(const char *name, const char *text) {
    char p[256];
    path_of(p, sizeof p, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static int setup(void **state) {
    (void)state;
    snprintf(g_root, sizeof g_root, "/tmp/cp_rundir_XXXXXX");
    assert_non_null(mkdtemp(g_root));
    return 0;
}

static int teardown(void **state) {
    (void)state;
    cp_rundir_remove(g_root);
    return 0;
}

/* An FCD of n timesteps dt_s apart, two vehicles each, as SUMO writes it. */
static void fcd_text_dt(char *buf, size_t cap, int n, int closed, double dt_s) {
    size_t k = (size_t)snprintf(buf, cap,
                                "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\n<!-- generated on "
                                "x by Eclipse SUMO\n<configuration>\n-->\n\n<fcd-export>\n");
    for (int i = 0; i < n; i++) {
        k += (size_t)snprintf(buf + k, cap - k,
                              "    <timestep time=\"%.3f\">\n"
                              "        <vehicle id=\"a\" x=\"1.0\" speed=\"2.0\"/>\n"
                              "        <vehicle id=\"b\" x=\"3.0\" speed=\"2.0\"/>\n"
                              "    </timestep>\n",
                              dt_s * i);
    }
    if (closed) {
        snprintf(buf + k, cap - k, "</fcd-export>\n");
    }
}

static void fcd_text(char *buf, size_t cap, int n, int closed) {
    fcd_text_dt(buf, cap, n, closed, 0.1);
}

/* Writes the first len bytes of text gzip-compressed to g_root/name, then keeps only the
** first keep bytes of the compressed file (keep < 0: all of it). */
static void put_gz(const char *name, const char *text, long keep) {
    char p[256];
    path_of(p, sizeof p, name);
    gzFile g = gzopen(p, "wb");
    assert_non_null(g);
    assert_int_equal(gzputs(g, text), (int)strlen(text));
    assert_int_equal(gzclose(g), Z_OK);
    if (keep >= 0) {
        assert_int_equal(truncate(p, keep), 0);
    }
}

static long file_size(const char *name) {
    char p[256];
    path_of(p, sizeof p, name);
    struct stat st;
    assert_int_equal(stat(p, &st), 0);
    return (long)st.st_size;
}

static void test_verify_fcd(void **state) {
    (void)state;
    static char text[1 << 16];
    char p[256];
    path_of(p, sizeof p, "fcd.xml");
    cp_diag d;
    fcd_text(text, sizeof text, 50, 1);
    put("fcd.xml", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_OK);
    /* a step count or end time that does not match */
    assert_int_equal(cp_rundir_verify_fcd(p, 51, 0.1, 1, 5.1, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "50 timesteps"));
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 6.0, &d), CP_ERR);
    /* no closing element */
    fcd_text(text, sizeof text, 50, 0);
    put("fcd.xml", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "</fcd-export>"));
    /* cut mid-element */
    fcd_text(text, sizeof text, 50, 1);
    text[strlen(text) / 2] = '\0';
    put("fcd.xml", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    /* a hole in the middle (bytes lost between two writes), the end intact */
    fcd_text(text, sizeof text, 50, 1);
    size_t len = strlen(text);
    memmove(text + len / 3, text + len / 3 + 1000, len - len / 3 - 1000 + 1);
    put("fcd.xml", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    /* a hole of exactly one timestep's lines */
    fcd_text(text, sizeof text, 50, 1);
    char *ts = strstr(text, "<timestep time=\"2.000\">");
    char *next = strstr(ts, "<timestep time=\"2.100\">");
    memmove(ts, next, strlen(next) + 1);
    put("fcd.xml", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 49, 0.1, 1, 5.0, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "does not follow"));
    /* missing */
    remove(p);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    /* an interrupted run at t = 0: no timestep at all */
    fcd_text(text, sizeof text, 0, 1);
    put("fcd.xml", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 0, 0.1, 1, 0.0, &d), CP_OK);
}

/* SUMO's fcd.xml.gz (run.fcd_format = gz): read through zlib, and a cut or corrupt stream is
** incomplete wherever it is cut, even after a whole row or inside the CRC trailer. */
static void test_verify_fcd_gz(void **state) {
    (void)state;
    static char text[1 << 16];
    char p[256];
    path_of(p, sizeof p, "fcd.xml.gz");
    cp_diag d;
    fcd_text(text, sizeof text, 50, 1);
    put_gz("fcd.xml.gz", text, -1);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_OK);
    /* a wrong count */
    assert_int_equal(cp_rundir_verify_fcd(p, 51, 0.1, 1, 5.1, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "holds 50 timesteps"));
    /* cut: halfway, one byte short, inside the 8-byte trailer (CRC and size) */
    long full = file_size("fcd.xml.gz");
    const long cuts[] = {full / 2, full - 1, full - 4, full - 8, 10};
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        put_gz("fcd.xml.gz", text, cuts[i]);
        assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
        assert_non_null(strstr(d.msg, "incomplete"));
    }
    /* the whole text compressed but the XML itself cut after a whole timestep: no end tag */
    fcd_text(text, sizeof text, 50, 0);
    put_gz("fcd.xml.gz", text, -1);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "</fcd-export>"));
    /* one byte of the compressed data changed: the CRC (or inflate) catches it */
    fcd_text(text, sizeof text, 50, 1);
    put_gz("fcd.xml.gz", text, -1);
    FILE *f = fopen(p, "r+b");
    assert_non_null(f);
    assert_int_equal(fseek(f, full / 2, SEEK_SET), 0);
    int c = fgetc(f);
    assert_int_equal(fseek(f, full / 2, SEEK_SET), 0);
    fputc(c ^ 0x5a, f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    /* an empty file and one that is not gzip (read as it is) */
    put("fcd.xml.gz", "");
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_ERR);
    put("fcd.xml.gz", text);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 1, 5.0, &d), CP_OK);
}

/* A sampled FCD (run.fcd_period_s, SUMO's --device.fcd.period): every-th step from 0. */
static void test_verify_fcd_sampled(void **state) {
    (void)state;
    static char text[1 << 16];
    char p[256];
    path_of(p, sizeof p, "fcd.xml.gz");
    cp_diag d;
    /* 50 steps of 0.1 s sampled every 10: 0, 1, 2, 3, 4 */
    fcd_text_dt(text, sizeof text, 5, 1, 1.0);
    put_gz("fcd.xml.gz", text, -1);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 10, 5.0, &d), CP_OK);
    /* 45 steps give 0..4 too (the last sampled step is 4.0 of the steps at 0..4.4) */
    assert_int_equal(cp_rundir_verify_fcd(p, 45, 0.1, 10, 4.5, &d), CP_OK);
    /* 41 steps too; 40 steps only 0..3; 51 steps 0..5 */
    assert_int_equal(cp_rundir_verify_fcd(p, 41, 0.1, 10, 4.1, &d), CP_OK);
    assert_int_equal(cp_rundir_verify_fcd(p, 40, 0.1, 10, 4.0, &d), CP_ERR);
    assert_int_equal(cp_rundir_verify_fcd(p, 51, 0.1, 10, 5.1, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "timesteps of every 10"));
    /* the same file read as unsampled, or sampled with another period */
    assert_int_equal(cp_rundir_verify_fcd(p, 5, 0.1, 1, 0.5, &d), CP_ERR);
    assert_int_equal(cp_rundir_verify_fcd(p, 25, 0.1, 5, 2.5, &d), CP_ERR);
    assert_non_null(strstr(d.msg, "does not follow"));
    /* a sampled file with a step lost */
    fcd_text_dt(text, sizeof text, 5, 1, 1.0);
    char *ts = strstr(text, "<timestep time=\"2.000\">");
    char *next = strstr(ts, "<timestep time=\"3.000\">");
    memmove(ts, next, strlen(next) + 1);
    put("fcd.xml", text);
    path_of(p, sizeof p, "fcd.xml");
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 10, 5.0, &d), CP_ERR);
    /* a truncated sampled .gz */
    path_of(p, sizeof p, "fcd.xml.gz");
    fcd_text_dt(text, sizeof text, 5, 1, 1.0);
    put_gz("fcd.xml.gz", text, -1);
    put_gz("fcd.xml.gz", text, file_size("fcd.xml.gz") - 3);
    assert_int_equal(cp_rundir_verify_fcd(p, 50, 0.1, 10, 5.0, &d), CP_ERR);
}

static void test_verify_log(void **state) {
    (void)state;
    char p[256];
    path_of(p, sizeof p, "sumo.log");
    cp_diag d;
    put("sumo.log", "Loading done.\nSimulation ended at time: 120.00\nReason: Libsumo requested "
                    "termination.\n");
    assert_int_equal(cp_rundir_verify_log(p, &d), CP_OK);
    put("sumo.log", "Loading done.\nSimulation version 1.15.0 started\n");
    assert_int_equal(cp_rundir_verify_log(p, &d), CP_ERR);
    put("sumo.log", "");
    assert_int_equal(cp_rundir_verify_log(p, &d), CP_ERR);
}

static void test_close_sees_failed_write(void **state) {
    (void)state;
    cp_diag d;
    FILE *f = fopen("/dev/full", "w");
    assert_non_null(f); /* every Linux system has /dev/full: a missing one is a failure */
    fprintf(f, "one row\n");
    fflush(f); /* fails: ENOSPC, the error flag stays set */
    fprintf(f, "next row\n");
    assert_int_equal(cp_rundir_close(f, "/dev/full", &d), CP_ERR);
    char p[256];
    path_of(p, sizeof p, "ok.txt");
    f = fopen(p, "w");
    fprintf(f, "row\n");
    assert_int_equal(cp_rundir_close(f, p, &d), CP_OK);
    assert_int_equal(cp_rundir_close(NULL, p, &d), CP_OK);
}

static void test_check(void **state) {
    (void)state;
    char dir[256], p[300];
    cp_diag d;
    cp_rundir_state st;
    path_of(dir, sizeof dir, "absent");
    assert_int_equal(cp_rundir_check(dir, NULL, &st, &d), CP_OK);
    assert_int_equal(st.exists, 0);
    assert_int_equal(cp_rundir_check("", NULL, &st, &d), CP_EINVAL);
    assert_int_equal(cp_rundir_check("/", NULL, &st, &d), CP_EINVAL);
    assert_int_equal(cp_rundir_check("a/.", NULL, &st, &d), CP_EINVAL);
    assert_int_equal(cp_rundir_check("..", NULL, &st, &d), CP_EINVAL);
    assert_int_equal(cp_rundir_check("/proc", NULL, &st, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "mount point"));
    /* a run folder of ours: marker, listed files, tool outputs */
    path_of(dir, sizeof dir, "run");
    assert_int_equal(mkdir(dir, 0777), 0);
    put("run/summary.json", "{\"status\": \"complete\"}");
    put("run/fcd.xml", "x");
    assert_int_equal(cp_rundir_write_marker(dir, &d), CP_OK);
    assert_int_equal(cp_rundir_check(dir, NULL, &st, &d), CP_OK);
    assert_int_equal(st.exists, 1);
    assert_int_equal(st.complete, 1);
    assert_string_equal(st.tools, "");
    snprintf(p, sizeof p, "%s/plots", dir);
    assert_int_equal(mkdir(p, 0777), 0);
    put("run/plots/ts_main_0.png", "png");
    put("run/replay.html", "html");
    assert_int_equal(cp_rundir_check(dir, NULL, &st, &d), CP_OK);
    assert_string_equal(st.tools, "plots/ and replay.html");
    /* a user's file in it, or a non-png in plots/ */
    put("run/notes.txt", "mine");
    assert_int_equal(cp_rundir_check(dir, NULL, &st, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "notes.txt"));
    path_of(p, sizeof p, "run/notes.txt");
    remove(p);
    put("run/plots/data.csv", "mine");
    assert_int_equal(cp_rundir_check(dir, NULL, &st, &d), CP_EINVAL);
    path_of(p, sizeof p, "run/plots/data.csv");
    remove(p);
    /* the config inside */
    path_of(p, sizeof p, "run/fcd.xml");
    assert_int_equal(cp_rundir_check(dir, p, &st, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "configuration file"));
    /* an interrupted run of ours */
    put("run/summary.json", "{\"status\": \"interrupted\"}");
    assert_int_equal(cp_rundir_check(dir, NULL, &st, &d), CP_OK);
    assert_int_equal(st.complete, 0);
    /* a user's folder, a file, a link */
    path_of(p, sizeof p, "user");
    assert_int_equal(mkdir(p, 0777), 0);
    assert_int_equal(cp_rundir_check(p, NULL, &st, &d), CP_EINVAL);
    put("file", "x");
    path_of(p, sizeof p, "file");
    assert_int_equal(cp_rundir_check(p, NULL, &st, &d), CP_EINVAL);
    path_of(p, sizeof p, "link");
    assert_int_equal(symlink(dir, p), 0);
    assert_int_equal(cp_rundir_check(p, NULL, &st, &d), CP_EINVAL);
    assert_non_null(strstr(d.msg, "symbolic link"));
}

static void test_place(void **state) {
    (void)state;
    char a[256], b[256], c[300], out[300];
    cp_diag d;
    path_of(a, sizeof a, "p1");
    path_of(b, sizeof b, "final");
    assert_int_equal(mkdir(a, 0777), 0);
    put("p1/summary.json", "1");
    assert_int_equal(cp_rundir_place(a, b, 0, &d), CP_OK);
    /* never over something without replace */
    assert_int_equal(mkdir(a, 0777), 0);
    put("p1/summary.json", "2");
    assert_int_equal(cp_rundir_place(a, b, 0, &d), CP_ERR);
    /* replace: the earlier one removed, the new one in place */
    assert_int_equal(cp_rundir_place(a, b, 1, &d), CP_OK);
    assert_int_equal(access(a, F_OK), -1);
    snprintf(c, sizeof c, "%s/summary.json", b);
    FILE *f = fopen(c, "r");
    assert_non_null(f);
    assert_int_equal(fgetc(f), '2');
    fclose(f);
    /* beside: .interrupted-1, then -2 */
    assert_int_equal(mkdir(a, 0777), 0);
    assert_int_equal(cp_rundir_place_beside(a, b, out, sizeof out, &d), CP_OK);
    assert_non_null(strstr(out, "final.interrupted-1"));
    assert_int_equal(mkdir(a, 0777), 0);
    assert_int_equal(cp_rundir_place_beside(a, b, out, sizeof out, &d), CP_OK);
    assert_non_null(strstr(out, "final.interrupted-2"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_verify_fcd, setup, teardown),
        cmocka_unit_test_setup_teardown(test_verify_fcd_gz, setup, teardown),
        cmocka_unit_test_setup_teardown(test_verify_fcd_sampled, setup, teardown),
        cmocka_unit_test_setup_teardown(test_verify_log, setup, teardown),
        cmocka_unit_test_setup_teardown(test_close_sees_failed_write, setup, teardown),
        cmocka_unit_test_setup_teardown(test_check, setup, teardown),
        cmocka_unit_test_setup_teardown(test_place, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
