/*
** cli_follow.c: `cavplatoon follow`: the paper's human driver (human.h, spec 6.1-6.3)
** replayed behind real NGSIM leaders, for validating the model against the followers the
** data recorded (tools/validate-humans, issue 6 item 3).
**
**   cavplatoon follow --pairs PAIRS.csv --delay-s D [--seed S] [--errors on|off]
**                     [--t-s T] [--out FILE]
**
** PAIRS.csv is tools/ngsim-extract's ngsim_pairs.csv: a header naming at least the columns
** pair_id, t_s, x_leader_m, v_leader_mps, leader_length_m, x_follower_m,
** v_follower_mps (any order), then one row per pair and 0.1 s step, each pair's rows together and in time
** order. For every pair the leader is replayed exactly as recorded (its positions are not
** re-integrated from its speeds) and one simulated follower starts from the recorded
** follower's first position and speed; each step it sees the true gap
** s = x_leader - leader_length - x_follower and the leader's recorded speed (spec 0).
**
** The model is the [human] section's defaults (paper Table III) with tau_r = D, which must
** be a whole number of 0.1 s steps. Nothing is fitted: the follower's own headway T is the
** mean of U[t_min, t_max] = U[1, 2] s, 1.5 s, unless --t-s gives another. With --errors on
** (the default, the paper's model) the estimation errors run from the follower's own stream
** cp_rng_stream(CP_RNG_HUMAN, pair_id) of seed S (default 1); with --errors off the driver
** perceives s and dv exactly (the delay and the emergency mode stay).
**
** Writes CSV to FILE or stdout: pair_id,t_s,x_follower_m,v_follower_mps,a_follower_mps2,
** gap_m,emergency, one row per input row (the first row of a pair is the recorded start;
** a_follower_mps2 is the acceleration applied over the step that starts at that row).
** A malformed file gives one line "file:line: why" and exit status 2.
*/
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "config.h"
#include "cp_rng.h"
#include "human.h"
#include "idm.h"

/* The NGSIM sampling step, which is also the simulation step (spec 0) [s]. */
#define FOLLOW_DT_S 0.1
/* How far a time step in the file may stray from FOLLOW_DT_S [s] (rounding of t_s). */
#define FOLLOW_DT_TOL_S 1e-6
/* Longest line of the pairs file [characters]. */
#define FOLLOW_LINE_MAX 1024

static const char *const USAGE =
    "usage: cavplatoon follow --pairs PAIRS.csv --delay-s D [--seed S] [--errors on|off] "
    "[--t-s T] [--out FILE]";

/* The columns the command reads, in the order of the row struct below. */
enum { COL_PAIR, COL_T, COL_XL, COL_VL, COL_LEN, COL_XF, COL_VF, N_COLS };
static const char *const COLUMN_NAMES[N_COLS] = {
    "pair_id", "t_s", "x_leader_m", "v_leader_mps", "leader_length_m", "x_follower_m",
    "v_follower_mps"};

/* One recorded step of one pair. */
typedef struct follow_row {
    long pair_id;
    double t_s;
    double x_leader_m;
    double v_leader_mps;
    double leader_length_m;
    double x_follower_m;
    double v_follower_mps;
} follow_row;

typedef struct follow_data {
    follow_row *rows;
    size_t n;
    size_t cap;
} follow_data;

static int usage_error(const char *why) {
    fprintf(stderr, "cavplatoon: follow: %s\n%s\n", why, USAGE);
    return CP_EXIT_USAGE;
}

/* Strips a trailing newline (and carriage return). */
static void chomp(char *s) {
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r')) {
        s[--n] = '\0';
    }
}

/* Splits line in place at commas into at most cap fields; returns the field count. */
static int split_fields(char *line, char **fields, int cap) {
    int n = 0;
    char *p = line;
    for (;;) {
        if (n < cap) {
            fields[n] = p;
        }
        n++;
        char *comma = strchr(p, ',');
        if (comma == NULL) {
            break;
        }
        *comma = '\0';
        p = comma + 1;
    }
    return n;
}

/* Parses a whole field as a finite number. Returns 0 on success. */
static int parse_number(const char *text, double *out) {
    char *end = NULL;
    errno = 0;
    double x = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        return -1;
    }
    *out = x;
    return 0;
}

static int push_row(follow_data *data, const follow_row *r) {
    if (data->n == data->cap) {
        size_t cap = data->cap == 0 ? 4096 : 2 * data->cap;
        follow_row *grown = realloc(data->rows, cap * sizeof *grown);
        if (grown == NULL) {
            return -1;
        }
        data->rows = grown;
        data->cap = cap;
    }
    data->rows[data->n++] = *r;
    return 0;
}

/* Reads and checks the pairs file: every required column present, every value a finite
** number, pair_id a positive integer, each pair's rows contiguous and 0.1 s apart, speeds
** and lengths not negative. Returns CP_OK, or CP_EIO / CP_EINVAL with file:line in d. */
static int load_pairs(follow_data *data, const char *path, cp_diag *d) {
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return cp_diag_set(d, CP_EIO, path, 0, "cannot open: %s", strerror(errno));
    }
    char line[FOLLOW_LINE_MAX];
    char *fields[64];
    int col[N_COLS];
    int n_header = 0;
    int rc = CP_OK;
    int lineno = 0;
    if (fgets(line, sizeof line, f) == NULL) {
        rc = cp_diag_set(d, CP_EINVAL, path, 1, "empty file, expected a header line");
        goto done;
    }
    lineno = 1;
    chomp(line);
    n_header = split_fields(line, fields, 64);
    if (n_header > 64) {
        rc = cp_diag_set(d, CP_EINVAL, path, 1, "more than 64 columns");
        goto done;
    }
    for (int c = 0; c < N_COLS; c++) {
        col[c] = -1;
        for (int k = 0; k < n_header; k++) {
            if (strcmp(fields[k], COLUMN_NAMES[c]) == 0) {
                col[c] = k;
            }
        }
        if (col[c] < 0) {
            rc = cp_diag_set(d, CP_EINVAL, path, 1, "missing column '%s'", COLUMN_NAMES[c]);
            goto done;
        }
    }
    long last_pair = 0;
    double last_t = 0.0;
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            rc = cp_diag_set(d, CP_EINVAL, path, lineno, "line longer than %d characters",
                             FOLLOW_LINE_MAX - 2);
            goto done;
        }
        chomp(line);
        if (line[0] == '\0') {
            continue;
        }
        int n = split_fields(line, fields, 64);
        if (n != n_header) {
            rc = cp_diag_set(d, CP_EINVAL, path, lineno, "%d fields, the header has %d", n,
                             n_header);
            goto done;
        }
        double v[N_COLS];
        for (int c = 0; c < N_COLS; c++) {
            if (parse_number(fields[col[c]], &v[c]) != 0) {
                rc = cp_diag_set(d, CP_EINVAL, path, lineno, "%s = '%.40s' is not a number",
                                 COLUMN_NAMES[c], fields[col[c]]);
                goto done;
            }
        }
        follow_row r = {.pair_id = lround(v[COL_PAIR]),
                        .t_s = v[COL_T],
                        .x_leader_m = v[COL_XL],
                        .v_leader_mps = v[COL_VL],
                        .leader_length_m = v[COL_LEN],
                        .x_follower_m = v[COL_XF],
                        .v_follower_mps = v[COL_VF]};
        if ((double)r.pair_id != v[COL_PAIR] || r.pair_id < 1) {
            rc = cp_diag_set(d, CP_EINVAL, path, lineno,
                             "pair_id = %g is not a positive integer", v[COL_PAIR]);
            goto done;
        }
        if (r.v_leader_mps < 0.0 || r.v_follower_mps < 0.0 || r.leader_length_m < 0.0) {
            rc = cp_diag_set(d, CP_EINVAL, path, lineno,
                             "speeds and the leader length must not be negative");
            goto done;
        }
        if (r.pair_id == last_pair) {
            if (fabs(r.t_s - last_t - FOLLOW_DT_S) > FOLLOW_DT_TOL_S) {
                rc = cp_diag_set(d, CP_EINVAL, path, lineno,
                                 "t_s = %g is not %g s after the pair's previous row (%g)",
                                 r.t_s, FOLLOW_DT_S, last_t);
                goto done;
            }
        } else {
            for (size_t k = 0; k < data->n; k++) {
                if (data->rows[k].pair_id == r.pair_id) {
                    rc = cp_diag_set(d, CP_EINVAL, path, lineno,
                                     "pair %ld appears again after other pairs' rows",
                                     r.pair_id);
                    goto done;
                }
            }
        }
        if (push_row(data, &r) != 0) {
            rc = cp_diag_set(d, CP_ENOMEM, path, lineno, "out of memory");
            goto done;
        }
        last_pair = r.pair_id;
        last_t = r.t_s;
    }
    if (ferror(f)) {
        rc = cp_diag_set(d, CP_EIO, path, lineno, "read error");
        goto done;
    }
    if (data->n == 0) {
        rc = cp_diag_set(d, CP_EINVAL, path, lineno, "no data rows");
    }
done:
    fclose(f);
    return rc;
}

/* Simulates the follower of the pair in rows[0 .. n-1] and writes one CSV row per step. */
static void follow_pair(FILE *out, const follow_row *rows, size_t n,
                        const cp_human_params *p, double t_s, int errors, uint64_t seed) {
    cp_rng rng;
    cp_rng_seed(&rng, seed, cp_rng_stream(CP_RNG_HUMAN, (uint64_t)rows[0].pair_id));
    double x = rows[0].x_follower_m;
    double v = rows[0].v_follower_mps;
    double gap0 = rows[0].x_leader_m - rows[0].leader_length_m - x;
    /* The delay line starts full of the IDM command of the recorded initial state, so the
    ** first D steps neither jump to 0 nor wait for data the driver never saw. */
    cp_idm_params idm = p->idm;
    idm.t_s = t_s;
    double a0 = cp_idm_accel(&idm, v, gap0, v - rows[0].v_leader_mps, 1);
    if (a0 < -p->b_e_mps2) {
        a0 = -p->b_e_mps2;
    }
    cp_human_state st;
    cp_human_init(&st, p, t_s, FOLLOW_DT_S, a0, &rng);
    for (size_t k = 0; k < n; k++) {
        double gap = rows[k].x_leader_m - rows[k].leader_length_m - x;
        cp_human_input in = {.has_leader = 1,
                             .gap_m = gap,
                             .v_lead_mps = rows[k].v_leader_mps,
                             .exact = !errors};
        cp_human_info info;
        double a = cp_human_step(p, &st, &in, v, &rng, FOLLOW_DT_S, &info);
        fprintf(out, "%ld,%.1f,%.6f,%.6f,%.6f,%.6f,%d\n", rows[k].pair_id, rows[k].t_s, x,
                v, a, gap, info.emergency);
        double v_next = cp_human_next_speed(v, a, FOLLOW_DT_S);
        /* Ballistic update (spec 0). When the car stops inside the step it travels its
        ** stopping distance v^2 / (2 |a|) and stays, as SUMO's ballistic update does; the
        ** spec's x + v dt + a dt^2 / 2 would roll it backwards. */
        if (v + a * FOLLOW_DT_S < 0.0) {
            x += v * v / (-2.0 * a);
        } else {
            x += v * FOLLOW_DT_S + 0.5 * a * FOLLOW_DT_S * FOLLOW_DT_S;
        }
        v = v_next;
    }
}

int cp_cmd_follow(int argc, char **argv) {
    const char *pairs_path = NULL, *delay_text = NULL, *seed_text = NULL;
    const char *errors_text = NULL, *t_text = NULL, *out_path = NULL;
    const cp_cli_opt opts[] = {
        {"--pairs", &pairs_path},
        {"--delay-s", &delay_text},
        {"--seed", &seed_text},
        {"--errors", &errors_text},
        {"--t-s", &t_text},
        {"--out", &out_path},
    };
    int prc = cp_cli_parse_opts(argc, argv, opts, (int)(sizeof opts / sizeof opts[0]),
                                "follow", USAGE);
    if (prc != 0) {
        return prc == 1 ? CP_EXIT_OK : prc;
    }
    if (pairs_path == NULL || delay_text == NULL) {
        return usage_error("--pairs and --delay-s are required");
    }

    cp_config cfg;
    cp_config_defaults(&cfg);
    cp_human_params p = cp_human_params_from_cfg(&cfg.human);
    char *end = NULL;
    p.tau_r_s = strtod(delay_text, &end);
    if (end == delay_text || *end != '\0') {
        return usage_error("--delay-s must be a number of seconds");
    }
    double t_s = p.idm.t_s; /* the mean of [t_min_s, t_max_s]: 1.5 s by default */
    if (t_text != NULL) {
        t_s = strtod(t_text, &end);
        if (end == t_text || *end != '\0' || !(t_s > 0.0 && t_s <= 5.0)) {
            return usage_error("--t-s must be a headway in (0, 5] s");
        }
    }
    unsigned long long seed = 1;
    if (seed_text != NULL) {
        errno = 0;
        seed = strtoull(seed_text, &end, 10);
        if (seed_text[0] == '-' || end == seed_text || *end != '\0' || errno == ERANGE) {
            return usage_error("--seed must be an unsigned 64-bit integer");
        }
    }
    int errors = 1;
    if (errors_text != NULL) {
        if (strcmp(errors_text, "on") == 0) {
            errors = 1;
        } else if (strcmp(errors_text, "off") == 0) {
            errors = 0;
        } else {
            return usage_error("--errors must be on or off");
        }
    }

    cp_diag d;
    cp_diag_clear(&d);
    int rc = cp_human_check(&p, FOLLOW_DT_S, &d);
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    follow_data data = {NULL, 0, 0};
    rc = load_pairs(&data, pairs_path, &d);
    if (rc != CP_OK) {
        free(data.rows);
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    FILE *out = stdout;
    if (out_path != NULL) {
        out = fopen(out_path, "w");
        if (out == NULL) {
            cp_diag_set(&d, CP_EIO, out_path, 0, "cannot write: %s", strerror(errno));
            free(data.rows);
            cp_cli_error(&d);
            return CP_EXIT_USAGE;
        }
    }
    fprintf(out,
            "pair_id,t_s,x_follower_m,v_follower_mps,a_follower_mps2,gap_m,emergency\n");
    size_t start = 0;
    while (start < data.n) {
        size_t stop = start + 1;
        while (stop < data.n && data.rows[stop].pair_id == data.rows[start].pair_id) {
            stop++;
        }
        follow_pair(out, data.rows + start, stop - start, &p, t_s, errors, (uint64_t)seed);
        start = stop;
    }
    free(data.rows);
    int bad = ferror(out);
    if (out != stdout) {
        bad = (fclose(out) != 0) || bad;
    } else {
        bad = (fflush(out) != 0) || bad;
    }
    if (bad) {
        fprintf(stderr, "cavplatoon: follow: write error\n");
        return CP_EXIT_RUNTIME;
    }
    return CP_EXIT_OK;
}
