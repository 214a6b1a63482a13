/*
** cli_run.c: `cavplatoon run`: configuration, the output folder, the run, the summary.
**
** Outputs appear atomically: everything is written into DIR.partial-<pid>-XXXXXX next to DIR
** (a fresh name, never a user's file) and put at DIR only when the run has completed and its
** outputs are whole (every write of ours checked, SUMO's FCD verified); a failed run leaves
** nothing. DIR must be absent or an earlier run folder of ours (rundir.h), checked before the
** simulation starts; a completed run replaces it, an interrupted one never replaces a
** complete run (it is kept beside as DIR.interrupted-<n>).
*/
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <jansson.h>
#include <libgen.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "config.h"
#include "ctl.h"
#include "lanechange.h"
#include "progress.h"
#include "rundir.h"
#include "sim.h"

#define MAX_SETS 256

/* mkdir -p for the parent folders of path. */
static int make_parents(const char *path) {
    char buf[8192];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p != '\0'; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                return -1;
            }
            *p = '/';
        }
    }
    return 0;
}

static void on_signal(int sig) {
    (void)sig;
    cp_sim_stop_requested = 1;
}

/* SIGINT and SIGTERM only set the stop flag (the run stops at its next tick). */
static void stop_on_signals(void) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* `cavplatoon run` handles SIGINT and SIGTERM from before the shared libraries' initialisers
** run (libsumo's take about 0.25 s): glibc calls .preinit_array functions of the executable
** first, with main's arguments. Only the dynamic loader's own few tens of milliseconds are
** left to the default action (the process ends by the signal, nothing written). A signal
** left pending by an exec (--gui) is taken here too. */
static void early_signals(int argc, char **argv, char **envp) {
    (void)envp;
    if (argc > 1 && argv != NULL && argv[1] != NULL && strcmp(argv[1], "run") == 0) {
        stop_on_signals();
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, SIGINT);
        sigaddset(&set, SIGTERM);
        sigprocmask(SIG_UNBLOCK, &set, NULL);
    }
}
__attribute__((section(".preinit_array"), used)) static void (*const cp_early_signals)(
    int, char **, char **) = early_signals;

static volatile pid_t g_child = 0;

/* Parent: SIGINT and SIGTERM go to the run, which stops cleanly at its next tick. */
static void forward_signal(int sig) {
    if (g_child > 0) {
        kill(g_child, sig);
    }
}

static int run_child(const cp_config *cfg_in, int trace, int gui, const char *partial,
                     const char *final_dir, const char *config_path);

/* The functionality the automated vehicles have: none of ours under cav.controller =
** sumo-cacc. */
static const char *functionality_name(const cp_config *c) {
    return c->cav.controller == CP_CONTROLLER_SUMO_CACC
               ? "n/a"
               : cp_functionality_names[c->cav.functionality];
}

/* A number at a path of the summary ("metrics.cav.fuel_l_per_100km"), NAN when absent. */
static double summary_number(json_t *j, const char *path) {
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *tok = strtok(buf, "."); tok != NULL && j != NULL; tok = strtok(NULL, ".")) {
        j = json_object_get(j, tok);
    }
    return json_is_number(j) ? json_number_value(j) : NAN;
}

static void print_table(const cp_config *c, const cp_run_result *r, const char *out,
                        json_t *summary) {
    printf("cavplatoon run: %s\n", out);
    if (c->cav.controller == CP_CONTROLLER_SUMO_CACC) {
        printf("  %-28s n/a (controller sumo-cacc: SUMO's CACC model drives every automated "
               "vehicle)\n", "functionality");
    } else if (c->vtypes.n > 0) {
        /* [vtypes]: cav.functionality is that of the vehicles drawn automated only */
        printf("  %-28s %s for the drawn automated vehicles (by role below)\n",
               "functionality", functionality_name(c));
    } else {
        printf("  %-28s %s\n", "functionality", functionality_name(c));
    }
    printf("  %-28s %llu (SUMO --seed %llu)\n", "seed", (unsigned long long)c->traffic.seed,
           r->sumo_seed);
    printf("  %-28s %d (%d leaders, %d automated, %d CHV, %d THV)\n", "vehicles", r->vehicles,
           r->n_leaders, r->n_auto, r->n_chv, r->n_thv);
    printf("  %-28s", "vehicles by role");
    for (int k = 0; k < CP_ROLE_COUNT; k++) {
        printf("%s %s %d", k ? "," : "", cp_role_names[k], r->n_role[k]);
    }
    printf("\n");
    printf("  %-28s %.1f s in %.2f s wall (%.0fx real time)\n", "simulated", r->sim_time_s,
           r->wall_time_s, r->wall_time_s > 0 ? r->sim_time_s / r->wall_time_s : 0.0);
    printf("  %-28s %d\n", "collisions", r->collisions);
    /* no automated vehicle (or none counted): the shares and the utilisation are n/a, not
    ** "nan %" */
    double util = summary_number(summary, "metrics.cav.platooning_utilization");
    if (r->n_auto > 0 && !isnan(util)) {
        printf("  %-28s ACC %.1f %%, CACC %.1f %%, CACCu %.1f %%\n", "automated time in mode",
               100 * r->mode_share[0], 100 * r->mode_share[1], 100 * r->mode_share[2]);
        printf("  %-28s %.1f %% (automated vehicle time in CACC or CACCu)",
               "platooning utilisation", 100 * util);
        for (int k = CP_ROLE_AV; k < CP_ROLE_COUNT; k++) {
            char key[64];
            snprintf(key, sizeof key, "metrics.by_role.%s.platooning_utilization",
                     cp_role_names[k]);
            double u = summary_number(summary, key);
            if (r->n_role[k] > 0 && !isnan(u) && r->n_role[k] < r->n_auto) {
                printf("; %s %.1f %%", cp_role_names[k], 100 * u); /* mixed runs only */
            }
        }
        printf("\n");
    } else {
        printf("  %-28s n/a (no automated vehicle)\n", "automated time in mode");
        printf("  %-28s n/a (no automated vehicle)\n", "platooning utilisation");
    }
    printf("  %-28s %.0f (%.0f misidentified)\n", "SVIS identifications",
           summary_number(summary, "svis.identifications"),
           summary_number(summary, "svis.misidentifications"));
    if (c->cav.functionality == CP_FUNC_CAVU_LC || r->n_role[CP_ROLE_CAVU_LC] > 0) {
        /* issue 16: the changes, the platoons they formed, and what held the others */
        printf("  %-28s %.0f (%.0f requested), %.0f joined a platoon within 10 s, "
               "%.0f s platooning after\n", "lane changes",
               summary_number(summary, "lane_changes.total"),
               summary_number(summary, "lane_changes.requests"),
               summary_number(summary, "lane_changes.joined"),
               summary_number(summary, "lane_changes.joined_platooning_s"));
        printf("  %-28s", "blocked (lane-side s)");
        int any = 0;
        for (int w = CP_LC_WHY_REQUESTED + 1; w < CP_LC_WHY_COUNT; w++) {
            char key[64];
            snprintf(key, sizeof key, "lane_changes.blocked.%s.s", cp_lc_why_names[w]);
            double t_s = summary_number(summary, key);
            if (t_s > 0) {
                printf("%s %s %.0f", any++ ? "," : "", cp_lc_why_names[w], t_s);
            }
        }
        printf("%s\n", any ? "" : " none");
    } else {
        printf("  %-28s %.0f\n", "lane changes", summary_number(summary, "lane_changes.total"));
    }
    char cav_rms[32] = "n/a";
    if (r->n_auto > 0 && !isnan(summary_number(summary, "metrics.cav.accel_rms_mps2"))) {
        snprintf(cav_rms, sizeof cav_rms, "%.2f",
                 summary_number(summary, "metrics.cav.accel_rms_mps2"));
    }
    printf("  %-28s automated %s / all %.2f m/s^2, fuel all %.2f L/100 km\n", "accel RMS",
           cav_rms,
           summary_number(summary, "metrics.all.accel_rms_mps2"),
           summary_number(summary, "metrics.all.fuel_l_per_100km"));
    printf("  %-28s %.3g m/s\n", "speed tracking max error", r->speed_tracking_max_error_mps);
    printf("  %-28s %s\n", "SUMO", r->sumo_version);
}

/* --gui: sumo-gui is driven over TraCI, so the libsumo binary hands the whole command line
** to its sibling cavplatoon-traci (same sources, shim linked against libtraci). Without a
** display there is nothing to show: one clear line and exit 1. full_argv is main's argv. */
static int check_gui(char **full_argv) {
    const char *display = getenv("DISPLAY");
    if (display == NULL || display[0] == '\0') {
        fprintf(stderr, "cavplatoon: --gui needs a display, and DISPLAY is not set "
                        "(run without --gui for a headless run, or under xvfb-run)\n");
        return CP_EXIT_RUNTIME;
    }
#ifndef CP_TRACI_BUILD
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 32);
    if (n <= 0) {
        fprintf(stderr, "cavplatoon: --gui: cannot locate the executable\n");
        return CP_EXIT_RUNTIME;
    }
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    snprintf(slash + 1, sizeof self - (size_t)(slash + 1 - self), "cavplatoon-traci");
    /* a signal already taken stays pending across the exec for the new image's handler */
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigprocmask(SIG_BLOCK, &set, NULL);
    if (cp_sim_stop_requested) {
        raise(SIGTERM);
    }
    execv(self, full_argv);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    fprintf(stderr, "cavplatoon: --gui: cannot start %s: %s\n", self, strerror(errno));
    return CP_EXIT_RUNTIME;
#else
    (void)full_argv;
    return CP_EXIT_OK;
#endif
}

static int usage_error(const char *msg) {
    fprintf(stderr, "cavplatoon: %s\n", msg);
    fprintf(stderr, "usage: cavplatoon run CONFIG [--set section.key=value]... [--out DIR] "
                    "[--trace] [--gui]\n");
    return CP_EXIT_USAGE;
}

int cp_cmd_run(int argc, char **argv) {
    const char *config_path = NULL, *out = NULL;
    const char *sets[MAX_SETS];
    int nsets = 0, trace = 0, gui = 0;
    /* From here on SIGINT and SIGTERM only set the stop flag: a signal before the run starts
    ** is inherited by the run (fork copies the flag), which then stops at its first tick
    ** and is kept as interrupted, like any other (exit 3). Before main() the default
    ** action applies (nothing has been written then). */
    stop_on_signals();
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            if (nsets == MAX_SETS) {
                return usage_error("too many --set options");
            }
            sets[nsets++] = argv[++i];
        } else if (strncmp(argv[i], "--set=", 6) == 0 && nsets < MAX_SETS) {
            sets[nsets++] = argv[i] + 6;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--trace") == 0) {
            trace = 1;
        } else if (strcmp(argv[i], "--gui") == 0) {
            gui = 1;
        } else if (argv[i][0] == '-') {
            char msg[256];
            snprintf(msg, sizeof msg, "unknown or incomplete option '%s'", argv[i]);
            return usage_error(msg);
        } else if (config_path == NULL) {
            config_path = argv[i];
        } else {
            return usage_error("more than one CONFIG");
        }
    }
    if (config_path == NULL) {
        return usage_error("missing CONFIG");
    }
    if (gui) {
        int grc = check_gui(argv - 1);
        if (grc != CP_EXIT_OK) {
            return grc;
        }
    }
    cp_config cfg;
    cp_diag d;
    cp_diag_clear(&d);
    cp_config_defaults(&cfg);
    int rc = cp_config_load(&cfg, config_path, &d);
    for (int i = 0; rc == CP_OK && i < nsets; i++) {
        rc = cp_config_set(&cfg, sets[i], &d);
    }
    if (rc == CP_OK) {
        rc = cp_config_validate(&cfg, &d);
        if (rc != CP_OK && d.file[0] == '\0') {
            snprintf(d.file, sizeof d.file, "%s", config_path);
        }
    }
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    char default_out[4096];
    if (out == NULL) {
        char tmp[4096];
        snprintf(tmp, sizeof tmp, "%s", config_path);
        char *base = basename(tmp);
        char *dot = strrchr(base, '.');
        if (dot != NULL) {
            *dot = '\0';
        }
        snprintf(default_out, sizeof default_out, "out/%s", base);
        out = default_out;
    }
    size_t outlen = strlen(out);
    while (outlen > 1 && out[outlen - 1] == '/') {
        outlen--;
    }
    char final_dir[4096], partial[4200];
    snprintf(final_dir, sizeof final_dir, "%.*s", (int)outlen, out);
    /* DIR is absent or an earlier run folder of ours; anything else is refused now, before
    ** anything is written (checked again by the run just before it replaces DIR) */
    cp_rundir_state st;
    if ((rc = cp_rundir_check(final_dir, config_path, &st, &d)) != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    /* a fresh name: mkdtemp never takes one that exists */
    snprintf(partial, sizeof partial, "%s.partial-%ld-XXXXXX", final_dir, (long)getpid());
    if (make_parents(partial) != 0 || mkdtemp(partial) == NULL) {
        int e = errno;
        cp_diag_set(&d, CP_EIO, final_dir, 0, "cannot create the output folder: %s",
                    strerror(e));
        cp_cli_error(&d);
        return e == ENOSPC || e == EIO || e == EDQUOT ? CP_EXIT_RUNTIME : CP_EXIT_USAGE;
    }
    mode_t um = umask(0);
    umask(um);
    chmod(partial, 0777 & ~um); /* mkdtemp made it 0700 */

    /* The run happens in a child process: SUMO stops a broken simulation with abort()
    ** (its assertions are compiled in), which no C++ handler can catch. The parent then
    ** still removes the partial folder and says what happened in one line. SIGINT and
    ** SIGTERM stay blocked from before fork() until each side has its handler, so a signal
    ** in between waits instead of killing the parent with the run still going. */
    sigset_t block, prev;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigprocmask(SIG_BLOCK, &block, &prev);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        /* the handler is on_signal already (inherited), and so is the flag */
        sigprocmask(SIG_SETMASK, &prev, NULL);
        int crc = run_child(&cfg, trace, gui, partial, final_dir, config_path);
#if defined(__SANITIZE_ADDRESS__)
        exit(crc); /* LeakSanitizer checks at exit */
#else
        /* every output is written and closed (checked) by now: skip the exit handlers of
        ** the 220 libraries libsumo loads, a few percent of a run's CPU (issue 17) */
        fflush(NULL);
        _exit(crc);
#endif
    }
    if (pid < 0) {
        cp_rundir_remove(partial);
        fprintf(stderr, "cavplatoon: cannot start the run: %s\n", strerror(errno));
        return CP_EXIT_RUNTIME;
    }
    g_child = pid;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = forward_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigprocmask(SIG_SETMASK, &prev, NULL); /* a signal that came meanwhile is forwarded now */
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            fprintf(stderr, "cavplatoon: lost the run: %s\n", strerror(errno));
            return CP_EXIT_RUNTIME;
        }
    }
    if (WIFEXITED(status)) {
        return WEXITSTATUS(status);
    }
    char last[512] = "";
    char console[4300];
    snprintf(console, sizeof console, "%s/sumo-console.log", partial);
    FILE *cf = fopen(console, "r");
    if (cf != NULL) {
        char line[512];
        while (fgets(line, sizeof line, cf) != NULL) {
            /* SUMO's last error, not its last warning */
            if (strstr(line, "Error") != NULL || strstr(line, "Assertion") != NULL ||
                strstr(line, "terminate") != NULL) {
                snprintf(last, sizeof last, "%s", line);
            }
        }
        fclose(cf);
        last[strcspn(last, "\n")] = '\0';
    }
    cp_rundir_remove(partial);
    fprintf(stderr, "cavplatoon: the run died of signal %d (%s)%s%s\n", WTERMSIG(status),
            strsignal(WTERMSIG(status)), last[0] ? ": " : "", last);
    return CP_EXIT_RUNTIME;
}

/* The run itself, in the child process: writes everything into `partial` and puts it at
** final_dir when done (or beside it, interrupted). Returns the exit status. Every write of
** ours is checked and SUMO's FCD verified: a run whose outputs are not whole is a runtime
** failure (exit 1) that leaves nothing, whatever the simulation did. */
static int run_child(const cp_config *cfg_in, int trace, int gui, const char *partial,
                     const char *final_dir, const char *config_path) {
    cp_config cfg = *cfg_in;
    cp_diag d;
    cp_diag_clear(&d);
    int rc = CP_OK;
    json_t *j = NULL; /* the summary, once written */

    char path[8192];
    snprintf(path, sizeof path, "%s/config.ini", partial);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        rc = cp_diag_set(&d, CP_ERR, path, 0, "cannot write: %s", strerror(errno));
        goto fail;
    }
    int wrc = cp_config_write(&cfg, f);
    if ((rc = cp_rundir_close(f, path, &d)) != CP_OK ||
        (wrc != CP_OK && (rc = cp_diag_set(&d, CP_ERR, path, 0, "cannot write")) != CP_OK)) {
        goto fail;
    }
    FILE *trace_f = NULL;
    char trace_path[8192];
    if (trace) {
        snprintf(trace_path, sizeof trace_path, "%s/trace_automated.csv", partial);
        trace_f = fopen(trace_path, "w");
        if (trace_f == NULL) {
            rc = cp_diag_set(&d, CP_ERR, trace_path, 0, "cannot write: %s", strerror(errno));
            goto fail;
        }
    }
    /* on a terminal, a progress line (progress.h) on a copy of stderr, which SUMO's console
    ** output replaces below; not on a terminal, nothing: logs and tests stay as they were */
    cp_progress prog;
    FILE *tty = NULL;
    if (isatty(2)) {
        int tfd = dup(2);
        tty = tfd >= 0 ? fdopen(tfd, "w") : NULL;
        if (tty == NULL && tfd >= 0) {
            close(tfd);
        }
    }
    cp_progress_init(&prog, tty, cfg.run.duration_s, NULL, NULL);
    cp_sim_opts so = {.out_dir = partial, .gui = gui, .trace = trace_f, .progress = &prog};
    cp_run_result res;
    /* SUMO prints its warnings (emergency braking, ...) on stderr as well as into
    ** DIR/sumo.log; a headless run keeps the console for its own summary or error line and
    ** sends SUMO's console output to DIR/sumo-console.log (where a SUMO abort leaves its
    ** last words for the parent to report). */
    fflush(stderr);
    snprintf(path, sizeof path, "%s/sumo-console.log", partial);
    int saved_stderr = gui ? -1 : dup(2);
    int console = saved_stderr >= 0 ? open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666) : -1;
    if (console >= 0) {
        dup2(console, 2);
        close(console);
    }
    rc = cp_sim_run(&cfg, &so, &res, &d);
    cp_progress_finish(&prog); /* erased: the summary table or the error line follows */
    if (tty != NULL) {
        fclose(tty);
    }
    if (saved_stderr >= 0) {
        fflush(stderr);
        dup2(saved_stderr, 2);
        close(saved_stderr);
    }
    if (trace_f != NULL) {
        cp_diag td;
        int trc = cp_rundir_close(trace_f, trace_path, &td);
        if (trc != CP_OK && (rc == CP_OK || rc == CP_EINTR)) {
            rc = trc;
            d = td;
        }
    }
    int interrupted = rc == CP_EINTR;
    char why[sizeof d.msg];
    snprintf(why, sizeof why, "%s", d.msg);
    if (rc != CP_OK && !interrupted) {
        json_decref(res.details);
        goto fail;
    }
    /* SUMO's outputs are SUMO's to write, and it does not tell when a write failed: its log
    ** must end with its report and the FCD after the last timestep of the run, with every
    ** timestep in it. sumo-gui (--gui) is another process that closes its outputs after it
    ** answered TraCI's close, so a gui run looks again for up to 10 s. */
    for (int tries = 0;; tries++) {
        snprintf(path, sizeof path, "%s/sumo.log", partial);
        rc = cp_rundir_verify_log(path, &d);
        if (rc == CP_OK && cfg.run.fcd) {
            snprintf(path, sizeof path, "%s/%s", partial, cp_config_fcd_name(&cfg));
            rc = cp_rundir_verify_fcd(path, res.steps, cfg.run.step_s,
                                      cp_config_fcd_every(&cfg), res.sim_time_s, &d);
        }
        if (rc == CP_OK || !gui || tries == 100) {
            break;
        }
        struct timespec pause = {0, 100000000L};
        nanosleep(&pause, NULL);
    }
    if (rc != CP_OK) {
        json_decref(res.details);
        goto fail;
    }
    j = cp_summary_json(&cfg, &res, interrupted);
    json_decref(res.details);
    snprintf(path, sizeof path, "%s/summary.json", partial);
    rc = cp_rundir_write_json(j, path,
                              JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12),
                              &d);
    if (rc != CP_OK || (rc = cp_rundir_write_marker(partial, &d)) != CP_OK) {
        goto fail;
    }
    /* What is at final_dir now (checked again: time has passed since the parent looked). An
    ** interrupted run never replaces a complete one, which stays; it goes beside it. */
    cp_rundir_state now;
    rc = cp_rundir_check(final_dir, config_path, &now, &d);
    if (interrupted) {
        char beside[8300];
        const char *where = final_dir;
        if (rc == CP_OK && (!now.exists || !now.complete)) {
            rc = cp_rundir_place(partial, final_dir, now.exists, &d);
        }
        if (rc != CP_OK || now.complete) {
            /* DIR holds a complete run (or became something else): keep both */
            if ((rc = cp_rundir_place_beside(partial, final_dir, beside, sizeof beside, &d)) !=
                CP_OK) {
                goto fail;
            }
            where = beside;
        }
        char note[4300] = "";
        if (where != final_dir) {
            snprintf(note, sizeof note, "; %s %s", final_dir,
                     now.complete ? "keeps the complete run" : "was not free");
        } else if (now.tools[0] != '\0') {
            snprintf(note, sizeof note, "; it replaced an earlier interrupted run and its %s",
                     now.tools);
        }
        fprintf(stderr, "cavplatoon: %s; %s holds the incomplete run (status \"interrupted\")%s\n",
                why, where, note);
        json_decref(j);
        return CP_EXIT_INTERRUPTED;
    }
    if (rc != CP_OK || (rc = cp_rundir_place(partial, final_dir, now.exists, &d)) != CP_OK) {
        goto fail;
    }
    if (now.tools[0] != '\0') {
        printf("cavplatoon run: replaced the earlier run in %s, with its %s (they showed the "
               "earlier run)\n",
               final_dir, now.tools);
    }
    print_table(&cfg, &res, final_dir, j);
    json_decref(j);
    return CP_EXIT_OK;
fail:
    json_decref(j);
    cp_rundir_remove(partial);
    size_t np = strlen(partial);
    if (strncmp(d.file, partial, np) == 0) {
        /* name the file as the user knows it (DIR/...), not by the removed partial folder */
        char file[sizeof d.file];
        int n = snprintf(file, sizeof file, "%s%s", final_dir, d.file + np);
        if (n > 0 && (size_t)n < sizeof file) {
            memcpy(d.file, file, (size_t)n + 1);
        }
    }
    cp_cli_error(&d);
    return cp_cli_exit_code(rc);
}
