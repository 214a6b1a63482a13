/*
** cli_stability.c: `cavplatoon stability [--set section.key=value]... [--plot FILE.png]`.
**
** Prints, as one JSON object on stdout, the string-stability peaks of the implemented
** planners (stability.h) over w in [0.01, 10] rad/s and the maximum unsafe spacing error of
** each in the braking test, for the default configuration with any --set overrides:
**   {"acc": {"peak_gain", "peak_rad_s", "max_unsafe_spacing_error_m"}, "cacc": {...},
**    "acc_behind_human": {...}, "caccu_behind_human": {...}}
** With --plot FILE.png the gains are also written to FILE.csv (FILE.png with .csv in place
** of its extension) and drawn by /usr/bin/python3 tools/plot-stability CSV PNG.
*/
#define _XOPEN_SOURCE 700
#include <jansson.h>
#include <libgen.h>
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "config.h"
#include "stability.h"

#define MAX_SETS 256
#define N_FREQ 2000
#define W_LO_RAD_S 0.01
#define W_HI_RAD_S 10.0
#define PLOT_SCRIPT "tools/plot-stability"
#define PYTHON "/usr/bin/python3"

extern char **environ;

/* The cases printed in the JSON, in order. */
static const cp_stab_case json_cases[] = {CP_STAB_ACC, CP_STAB_CACC, CP_STAB_ACC_HUMAN,
                                          CP_STAB_CACCU_HUMAN};
#define N_JSON_CASES ((int)(sizeof json_cases / sizeof json_cases[0]))

static int usage_error(const char *msg) {
    fprintf(stderr, "cavplatoon: %s\n", msg);
    fprintf(stderr, "usage: cavplatoon stability [--set section.key=value]... "
                    "[--plot FILE.png]\n");
    return CP_EXIT_USAGE;
}

/* Finds tools/plot-stability: under $CP_SOURCE_DIR, next to the binary's parent folder
** (a build folder inside the source tree), or under the working directory. */
static int find_script(char *out, size_t cap) {
    const char *src = getenv("CP_SOURCE_DIR");
    if (src != NULL && src[0] != '\0') {
        snprintf(out, cap, "%s/%s", src, PLOT_SCRIPT);
        if (access(out, R_OK) == 0) {
            return 0;
        }
    }
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        char *dir = dirname(exe);
        snprintf(out, cap, "%s/../%s", dir, PLOT_SCRIPT);
        if (access(out, R_OK) == 0) {
            return 0;
        }
    }
    snprintf(out, cap, "%s", PLOT_SCRIPT);
    return access(out, R_OK) == 0 ? 0 : -1;
}

static int write_csv(const char *path, const cp_stab_params *p) {
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return -1;
    }
    double w[N_FREQ], g[CP_STAB_CASE_COUNT][N_FREQ]; /* 96 kB on the stack */
    for (int c = 0; c < CP_STAB_CASE_COUNT; c++) {
        cp_stab_peak peak;
        cp_stab_sweep(p, (cp_stab_case)c, W_LO_RAD_S, W_HI_RAD_S, N_FREQ, w, g[c], &peak);
    }
    fprintf(f, "w_rad_s");
    for (int c = 0; c < CP_STAB_CASE_COUNT; c++) {
        fprintf(f, ",%s", cp_stab_case_names[c]);
    }
    fprintf(f, "\n");
    for (int i = 0; i < N_FREQ; i++) {
        fprintf(f, "%.9g", w[i]);
        for (int c = 0; c < CP_STAB_CASE_COUNT; c++) {
            fprintf(f, ",%.9g", g[c][i]);
        }
        fprintf(f, "\n");
    }
    int bad = ferror(f);
    return (fclose(f) != 0 || bad) ? -1 : 0;
}

static int run_plot(const char *csv, const char *png) {
    char script[PATH_MAX + 64];
    if (find_script(script, sizeof script) != 0) {
        fprintf(stderr, "cavplatoon: cannot find %s (set CP_SOURCE_DIR)\n", PLOT_SCRIPT);
        return -1;
    }
    char *args[] = {PYTHON, script, (char *)csv, (char *)png, NULL};
    pid_t pid;
    if (posix_spawn(&pid, PYTHON, NULL, NULL, args, environ) != 0) {
        fprintf(stderr, "cavplatoon: cannot start %s\n", PYTHON);
        return -1;
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "cavplatoon: %s %s failed\n", PYTHON, script);
        return -1;
    }
    return 0;
}

int cp_cmd_stability(int argc, char **argv) {
    const char *plot = NULL;
    const char *sets[MAX_SETS];
    int nsets = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            if (nsets == MAX_SETS) {
                return usage_error("too many --set options");
            }
            sets[nsets++] = argv[++i];
        } else if (strcmp(argv[i], "--plot") == 0 && i + 1 < argc) {
            plot = argv[++i];
        } else {
            return usage_error("unexpected argument");
        }
    }
    cp_config cfg;
    cp_diag d;
    cp_diag_clear(&d);
    cp_config_defaults(&cfg);
    for (int i = 0; i < nsets; i++) {
        int rc = cp_config_set(&cfg, sets[i], &d);
        if (rc != CP_OK) {
            cp_cli_error(&d);
            return cp_cli_exit_code(rc);
        }
    }
    int rc = cp_config_validate(&cfg, &d);
    cp_stab_params p = cp_stab_defaults();
    p.acc = cfg.acc;
    p.pt = cfg.powertrain;
    p.caccu = cfg.caccu;
    p.dt_s = cfg.run.step_s;
    if (rc == CP_OK) {
        rc = cp_stab_check(&p, &d);
    }
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    cp_stab_scenario brake = cp_stab_brake_scenario();
    json_t *root = json_object();
    for (int k = 0; k < N_JSON_CASES; k++) {
        cp_stab_case c = json_cases[k];
        cp_stab_peak peak;
        cp_stab_sweep(&p, c, W_LO_RAD_S, W_HI_RAD_S, N_FREQ, NULL, NULL, &peak);
        cp_stab_sim_result sim;
        rc = cp_stab_platoon_sim(&p, c, &brake, &sim, &d);
        if (rc != CP_OK) {
            json_decref(root);
            cp_cli_error(&d);
            return cp_cli_exit_code(rc);
        }
        json_t *o = json_object();
        json_object_set_new(o, "peak_gain", json_real(peak.peak_gain));
        json_object_set_new(o, "peak_rad_s", json_real(peak.peak_rad_s));
        json_object_set_new(o, "max_unsafe_spacing_error_m", json_real(sim.max_unsafe_m));
        json_object_set_new(root, cp_stab_case_names[c], o);
    }
    char *text =
        json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(9));
    json_decref(root);
    if (text == NULL) {
        fprintf(stderr, "cavplatoon: out of memory\n");
        return CP_EXIT_RUNTIME;
    }
    printf("%s\n", text);
    free(text);
    fflush(stdout);
    if (plot != NULL) {
        char csv[PATH_MAX];
        const char *dot = strrchr(plot, '.');
        const char *slash = strrchr(plot, '/');
        int stem = (dot != NULL && (slash == NULL || dot > slash)) ? (int)(dot - plot)
                                                                   : (int)strlen(plot);
        if (snprintf(csv, sizeof csv, "%.*s.csv", stem, plot) >= (int)sizeof csv ||
            strcmp(csv, plot) == 0) {
            return usage_error("--plot FILE.png: bad file name");
        }
        if (write_csv(csv, &p) != 0) {
            fprintf(stderr, "cavplatoon: cannot write %s\n", csv);
            return CP_EXIT_USAGE;
        }
        if (run_plot(csv, plot) != 0) {
            return CP_EXIT_RUNTIME;
        }
    }
    return CP_EXIT_OK;
}
