/*
** cli_svis_mc.c: `cavplatoon svis-mc`: Monte Carlo of the SVIS identification logic alone
** (svis.h, spec 3), without SUMO.
**
**   cavplatoon svis-mc --trials N --seed S [--threads T] [--config FILE] [--set s.k=v]...
**
** Every trial runs three scenarios on a straight road, all vehicles at 20 m/s, dt = 0.1 s,
** one GPS fix per vehicle per step (N(0, gps_sd) per axis) and radar noise on the target:
**   (a) front: a connected predecessor 30 m ahead in the ego lane, and the "parallel
**       impostor" (spec 3.4): a connected vehicle alongside it in the adjacent lane, 3.7 m
**       to the side, at the same speed, as a second candidate;
**   (b) second: the same at 60 m with the role SECOND (half-rate test);
**   (c) unconnected: an unconnected predecessor 30 m ahead; the candidates are the impostor
**       alongside it and a connected vehicle 120 m ahead in the ego lane. It must end
**       UNCONNECTED.
** A trial stops at its verdict or after 120 s simulated. Each trial and scenario draws from
** its own streams of the seed, so the output does not depend on --threads. The result is
** one JSON object on stdout. Parameters are the configuration's ([svis], [v2v] gps_sd_m,
** [sensors] radar sds); nothing here is tuned.
*/
#include <jansson.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "config.h"
#include "svis.h"

#define MC_MAX_SETS 64
#define MC_MAX_THREADS 64
#define MC_DT_S 0.1           /* SVIS step [s], spec 0 */
#define MC_V_MPS 20.0         /* speed of every vehicle [m/s] */
#define MC_FRONT_GAP_M 30.0   /* predecessor ahead of the ego [m] */
#define MC_SECOND_GAP_M 60.0  /* second predecessor ahead of the ego [m] */
#define MC_FAR_GAP_M 120.0    /* far connected vehicle of scenario (c) [m] */
#define MC_LANE_W_M 3.7       /* lateral offset of the impostor [m], spec 3.4 */
#define MC_T_MAX_S 120.0      /* cap per trial [s] */

/* Vehicle and sender indices within a scenario. */
enum { VEH_EGO = 0, VEH_TARGET = 1, VEH_IMPOSTOR = 2, VEH_FAR = 3, VEH_COUNT = 4 };
enum { SC_FRONT = 0, SC_SECOND = 1, SC_UNCONNECTED = 2, SC_COUNT = 3 };

typedef struct mc_outcome {
    cp_verdict verdict; /* UNKNOWN when the cap was reached */
    int sender;
    double time_s;
} mc_outcome;

typedef struct mc_job {
    const cp_svis_params *p;
    uint64_t seed;
    long first, end;      /* trials [first, end) */
    mc_outcome *out;      /* SC_COUNT per trial */
} mc_job;

/* One scenario of one trial. */
static mc_outcome run_scenario(const cp_svis_params *p, uint64_t seed, long trial, int sc) {
    double x[VEH_COUNT] = {0.0, MC_FRONT_GAP_M, MC_FRONT_GAP_M, MC_FAR_GAP_M};
    double y[VEH_COUNT] = {0.0, 0.0, MC_LANE_W_M, 0.0};
    if (sc == SC_SECOND) {
        x[VEH_TARGET] = x[VEH_IMPOSTOR] = MC_SECOND_GAP_M;
    }
    /* senders: the target in (a) and (b), the impostor always, the far CV in (c) */
    int senders[VEH_COUNT], n_senders = 0;
    if (sc != SC_UNCONNECTED) {
        senders[n_senders++] = VEH_TARGET;
    }
    senders[n_senders++] = VEH_IMPOSTOR;
    if (sc == SC_UNCONNECTED) {
        senders[n_senders++] = VEH_FAR;
    }
    uint64_t base = ((uint64_t)trial * SC_COUNT + (uint64_t)sc) * VEH_COUNT;
    cp_rng radar_rng, gps_rng[VEH_COUNT];
    cp_rng_seed(&radar_rng, seed, cp_rng_stream(CP_RNG_RADAR, base));
    for (int v = 0; v < VEH_COUNT; v++) {
        cp_rng_seed(&gps_rng[v], seed, cp_rng_stream(CP_RNG_GPS, base + (uint64_t)v));
    }
    cp_svis_target st;
    cp_svis_target_reset(&st, VEH_TARGET, sc == SC_SECOND ? CP_SVIS_ROLE_SECOND
                                                          : CP_SVIS_ROLE_FRONT, 0.0);
    int true_sender = sc == SC_UNCONNECTED ? -1 : VEH_TARGET;
    long max_steps = (long)(MC_T_MAX_S / MC_DT_S + 0.5);
    for (long k = 0; k < max_steps; k++) {
        double t_s = (double)k * MC_DT_S;
        cp_verdict v;
        if (p->perfect) {
            v = cp_svis_target_perfect(&st, true_sender, t_s);
        } else {
            double ex = x[VEH_EGO], ey = y[VEH_EGO];
            cp_svis_gps_fix(p, &ex, &ey, &gps_rng[VEH_EGO]);
            cp_svis_cand cands[VEH_COUNT];
            for (int i = 0; i < n_senders; i++) {
                int s = senders[i];
                double sx = x[s], sy = y[s];
                cp_svis_gps_fix(p, &sx, &sy, &gps_rng[s]);
                cands[i] = cp_svis_cand_make(s, sx, sy, MC_V_MPS, ex, ey, MC_V_MPS);
            }
            cp_svis_radar r;
            cp_svis_radar_measure(&r, p, x[VEH_TARGET] - x[VEH_EGO],
                                  y[VEH_TARGET] - y[VEH_EGO], 0.0, &radar_rng);
            v = cp_svis_target_step(&st, p, &r, cands, n_senders, t_s, MC_DT_S);
        }
        if (v != CP_VERDICT_UNKNOWN) {
            mc_outcome o = {v, st.sender, st.time_taken_s};
            return o;
        }
        for (int i = 0; i < VEH_COUNT; i++) {
            x[i] += MC_V_MPS * MC_DT_S; /* everyone at the same speed: the geometry holds */
        }
    }
    mc_outcome o = {CP_VERDICT_UNKNOWN, -1, MC_T_MAX_S};
    return o;
}

static void *run_job(void *arg) {
    mc_job *j = arg;
    for (long t = j->first; t < j->end; t++) {
        for (int sc = 0; sc < SC_COUNT; sc++) {
            j->out[t * SC_COUNT + sc] = run_scenario(j->p, j->seed, t, sc);
        }
    }
    return NULL;
}

static int usage_error(const char *msg) {
    fprintf(stderr, "cavplatoon: %s\n", msg);
    fprintf(stderr, "usage: cavplatoon svis-mc --trials N --seed S [--threads T] "
                    "[--config FILE] [--set section.key=value]...\n");
    return CP_EXIT_USAGE;
}

/* Parses an unsigned decimal integer; returns 0 on success. */
static int parse_u64(const char *s, uint64_t *out) {
    char *end = NULL;
    if (s[0] == '\0' || s[0] == '-') {
        return -1;
    }
    unsigned long long x = strtoull(s, &end, 10);
    if (*end != '\0') {
        return -1;
    }
    *out = (uint64_t)x;
    return 0;
}

static json_t *num_or_null(double x) {
    return x == x ? json_real(x) : json_null();
}

/* {"mean_s", "median_s", "p90_s", "identified_share"} of one connected scenario. */
static json_t *role_json(cp_svis_samples *s, long correct, long trials) {
    cp_svis_summary sm = cp_svis_samples_summary(s);
    json_t *j = json_object();
    json_object_set_new(j, "mean_s", num_or_null(sm.mean_s));
    json_object_set_new(j, "median_s", num_or_null(sm.median_s));
    json_object_set_new(j, "p90_s", num_or_null(sm.p90_s));
    json_object_set_new(j, "identified_share", json_real((double)correct / (double)trials));
    return j;
}

int cp_cmd_svis_mc(int argc, char **argv) {
    uint64_t trials = 0, seed = 0, threads = 1;
    int have_trials = 0, have_seed = 0;
    const char *config_path = NULL;
    const char *sets[MC_MAX_SETS];
    int nsets = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--trials") == 0 && i + 1 < argc) {
            if (parse_u64(argv[++i], &trials) != 0 || trials < 1 || trials > 100000000) {
                return usage_error("--trials must be an integer in [1, 1e8]");
            }
            have_trials = 1;
        } else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
            if (parse_u64(argv[++i], &seed) != 0) {
                return usage_error("--seed must be an unsigned 64-bit integer");
            }
            have_seed = 1;
        } else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
            if (parse_u64(argv[++i], &threads) != 0 || threads < 1 ||
                threads > MC_MAX_THREADS) {
                return usage_error("--threads must be an integer in [1, 64]");
            }
        } else if (strcmp(argv[i], "--config") == 0 && i + 1 < argc) {
            config_path = argv[++i];
        } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            if (nsets == MC_MAX_SETS) {
                return usage_error("too many --set options");
            }
            sets[nsets++] = argv[++i];
        } else {
            char msg[256];
            snprintf(msg, sizeof msg, "unknown or incomplete option '%s'", argv[i]);
            return usage_error(msg);
        }
    }
    if (!have_trials || !have_seed) {
        return usage_error("--trials and --seed are required");
    }
    cp_config cfg;
    cp_diag d;
    cp_diag_clear(&d);
    cp_config_defaults(&cfg);
    int rc = config_path != NULL ? cp_config_load(&cfg, config_path, &d) : CP_OK;
    for (int i = 0; rc == CP_OK && i < nsets; i++) {
        rc = cp_config_set(&cfg, sets[i], &d);
    }
    cp_svis_params p;
    if (rc == CP_OK) {
        rc = cp_svis_params_derive(&p, &cfg.svis, cfg.v2v.gps_sd_m,
                                   cfg.sensors.radar_range_sd_m,
                                   cfg.sensors.radar_rate_sd_mps, &d);
    }
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }

    long n = (long)trials;
    mc_outcome *out = malloc((size_t)n * SC_COUNT * sizeof *out);
    double *buf_front = malloc((size_t)n * sizeof *buf_front);
    double *buf_second = malloc((size_t)n * sizeof *buf_second);
    if (out == NULL || buf_front == NULL || buf_second == NULL) {
        free(out);
        free(buf_front);
        free(buf_second);
        fprintf(stderr, "cavplatoon: out of memory for %ld trials\n", n);
        return CP_EXIT_RUNTIME;
    }
    int nt = (int)threads;
    if (nt > n) {
        nt = (int)n;
    }
    mc_job jobs[MC_MAX_THREADS];
    pthread_t tid[MC_MAX_THREADS];
    int started = 0;
    for (int t = 0; t < nt; t++) {
        jobs[t] = (mc_job){.p = &p, .seed = seed, .first = n * t / nt,
                           .end = n * (t + 1) / nt, .out = out};
        if (t > 0) {
            if (pthread_create(&tid[t], NULL, run_job, &jobs[t]) != 0) {
                break;
            }
            started = t;
        }
    }
    run_job(&jobs[0]);
    for (int t = 1; t <= started; t++) {
        pthread_join(tid[t], NULL);
    }
    for (int t = started + 1; t < nt; t++) {
        run_job(&jobs[t]); /* a thread that could not start: run its share here */
    }

    /* Aggregate in trial order, so that the result does not depend on the threads. */
    cp_svis_stats conn, unconn;
    cp_svis_stats_init(&conn);
    cp_svis_stats_init(&unconn);
    cp_svis_stats_set_buffer(&conn, CP_SVIS_ROLE_FRONT, buf_front, (size_t)n);
    cp_svis_stats_set_buffer(&conn, CP_SVIS_ROLE_SECOND, buf_second, (size_t)n);
    long correct[SC_COUNT] = {0}, undecided[SC_COUNT] = {0}, impostor[SC_COUNT] = {0};
    long impostor_trials = 0;
    cp_svis_samples unconn_time = {0};
    for (long t = 0; t < n; t++) {
        int imp = 0;
        for (int sc = 0; sc < SC_COUNT; sc++) {
            const mc_outcome *o = &out[t * SC_COUNT + sc];
            if (o->verdict == CP_VERDICT_UNKNOWN) {
                undecided[sc]++;
                continue;
            }
            cp_svis_event ev = {.t_s = o->time_s, .ego = VEH_EGO, .target = VEH_TARGET,
                                .role = sc == SC_SECOND ? CP_SVIS_ROLE_SECOND
                                                        : CP_SVIS_ROLE_FRONT,
                                .verdict = o->verdict, .sender = o->sender,
                                .true_sender = sc == SC_UNCONNECTED ? -1 : VEH_TARGET,
                                .time_taken_s = o->time_s};
            ev.correct = o->verdict == CP_VERDICT_CONNECTED ? o->sender == ev.true_sender
                                                             : ev.true_sender < 0;
            cp_svis_stats_add(sc == SC_UNCONNECTED ? &unconn : &conn, &ev);
            correct[sc] += ev.correct;
            if (o->verdict == CP_VERDICT_CONNECTED && o->sender == VEH_IMPOSTOR) {
                impostor[sc]++;
                imp = 1;
            }
            if (sc == SC_UNCONNECTED && o->verdict == CP_VERDICT_UNCONNECTED) {
                cp_svis_samples_add(&unconn_time, o->time_s);
            }
        }
        impostor_trials += imp;
    }
    long ident = 0, mis = 0;
    for (int r = 0; r < CP_SVIS_ROLE_COUNT; r++) {
        ident += conn.identified[r] + unconn.identified[r];
        mis += conn.misidentified[r] + unconn.misidentified[r];
    }
    /* Ur over (a) and (b); the Er reported counts the verdicts of (c) too (above) */
    double er_ab, ur;
    cp_svis_stats_rates(&conn, -1, &er_ab, &ur);

    json_t *j = json_object();
    json_object_set_new(j, "front", role_json(&conn.time[CP_SVIS_ROLE_FRONT],
                                              correct[SC_FRONT], n));
    json_object_set_new(j, "second", role_json(&conn.time[CP_SVIS_ROLE_SECOND],
                                               correct[SC_SECOND], n));
    json_object_set_new(j, "misidentification_rate",
                        json_real(ident > 0 ? (double)mis / (double)ident : 0.0));
    json_object_set_new(j, "unusability_rate", json_real(ur));
    json_object_set_new(j, "impostor_identified", json_integer(impostor_trials));
    /* details after the agreed keys */
    json_object_set_new(j, "trials", json_integer(n));
    json_object_set_new(j, "seed", json_integer((json_int_t)seed));
    json_t *u = json_object();
    double unconn_share = (double)unconn.unconnected[CP_SVIS_ROLE_FRONT] / (double)n;
    json_object_set_new(u, "unconnected_share", json_real(unconn_share));
    cp_svis_summary unconn_sm = cp_svis_samples_summary(&unconn_time);
    json_object_set_new(u, "mean_s", num_or_null(unconn_sm.mean_s));
    json_object_set_new(j, "unconnected", u);
    json_t *det = json_object();
    static const char *const sc_names[SC_COUNT] = {"front", "second", "unconnected"};
    for (int sc = 0; sc < SC_COUNT; sc++) {
        json_t *s = json_object();
        json_object_set_new(s, "correct", json_integer(correct[sc]));
        json_object_set_new(s, "undecided_at_cap", json_integer(undecided[sc]));
        json_object_set_new(s, "impostor_identified", json_integer(impostor[sc]));
        json_object_set_new(det, sc_names[sc], s);
    }
    json_object_set_new(j, "scenarios", det);
    json_t *par = json_object();
    json_object_set_new(par, "mode", json_string(cp_svis_mode_names[cfg.svis.mode]));
    json_object_set_new(par, "chi2_pos", json_real(p.chi2_pos));
    json_object_set_new(par, "chi2_speed", json_real(p.chi2_speed));
    json_object_set_new(par, "delta_x_m", json_real(p.delta_x_m));
    json_object_set_new(par, "delta_v_mps", json_real(p.delta_v_mps));
    json_object_set_new(par, "n_match", json_integer(p.n_match));
    json_object_set_new(par, "k_fail", json_integer(p.k_fail));
    json_object_set_new(par, "second_rate_div", json_integer(p.second_rate_div));
    json_object_set_new(j, "parameters", par);

    char *text =
        json_dumps(j, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(10));
    json_decref(j);
    free(out);
    free(buf_front);
    free(buf_second);
    if (text == NULL) {
        fprintf(stderr, "cavplatoon: cannot format the result\n");
        return CP_EXIT_RUNTIME;
    }
    int ok = printf("%s\n", text) >= 0 && fflush(stdout) == 0;
    free(text);
    return ok ? CP_EXIT_OK : CP_EXIT_RUNTIME;
}
