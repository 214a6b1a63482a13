/*
** svis.h: the Surrounding Vehicle Identification System (spec 3, paper section II-A
** "Surrounding Vehicle Identification System", Eqs. SVIS_thrh_d and SVIS_thrh_v).
**
** A CAV must learn which V2V sender, if any, is the vehicle its radar tracks. Every step it
** compares the radar's relative position and range rate of one target with every candidate
** sender's GPS-derived relative position (sender GPS - ego GPS) and speed difference:
**
**   (d_x / delta_x)^2 + (d_y / delta_y)^2 < chi2_{2, 1 - alpha_1}        (position region)
**   (d_v / delta_v)^2                    < chi2_{1, 1 - alpha_2}        (speed region)
**
** with delta_x = delta_y = sqrt(2 sd_gps^2 + sd_radar^2) and delta_v = sd_radar_rate
** (spec 3.2). The thresholds are upper-tail quantiles computed with GSL. A candidate that
** passes both tests n consecutive times identifies the target (CONNECTED, first to n wins);
** every miss restarts that candidate's streak and counts a failure, and k failures eliminate
** it. When every candidate is eliminated, or no candidate has existed for k consecutive
** tests, the target is UNCONNECTED (spec 3.3 pseudo-code). The second predecessor is tested
** at a reduced rate (every second_rate_div-th step, spec 3.3: "about twice as long").
**
** Readings where spec 3.3 is silent (MODELS.md 3.6.5): ties at n go to the lowest sender
** index; a sender missing from a step (out of range, lost message) keeps its failures but
** restarts its streak; "all candidates eliminated" counts every remembered sender, and with
** no live candidate the target is UNCONNECTED after k tests. The identification time counts
** the measurement steps consumed, t_verdict - t_start + dt (34 steps -> 3.4 s), which is
** what the spec's expected 4.5 s and 9.0 s count.
**
** Memory: one caller-owned cp_svis_target per (ego, role), fixed capacity, nothing is
** allocated in the step; the cost of a step is linear in the number of candidates. Nothing
** here prints or reads a clock; noise comes from a caller's cp_rng.
**
** Use from a step loop (one ego, one role):
**   cp_svis_params p;   cp_svis_params_derive(&p, &cfg.svis, gps_sd, radar_sd, rate_sd, d);
**   if (target changed)  cp_svis_target_reset(&st, target, role, t_s);
**   build radar (cp_svis_radar_measure) and candidates (cp_svis_cand_make from GPS fixes
**   drawn with cp_svis_gps_fix), prefiltered to the V2V range;
**   v = p.perfect ? cp_svis_target_perfect(&st, true_sender, t_s)
**                 : cp_svis_target_step(&st, &p, &radar, cands, n, t_s, dt_s);
**   if (cp_svis_target_event(&st, ego, true_sender, &ev)) { cp_svis_stats_add(&stats, &ev);
**                                                           cp_svis_event_csv_row(f, &ev, id_of, ctx); }
*/
#ifndef CP_SVIS_H
#define CP_SVIS_H

#include <stdio.h>

#include "cp_err.h"
#include "cp_rng.h"
#include "modes.h"

/* Candidate slots per target: distinct senders remembered at once. 128 covers 300 m of V2V
** range on 5 lanes at jam density with a 20 % connected share (spec 3.3, V2V range). */
#define CP_SVIS_MAX_CANDS 128

/* [svis] mode: the model, or the "perfect SVIS" baseline (spec 3.3, Fig. SVIS_sim). */
typedef enum cp_svis_mode { CP_SVIS_MODE_SVIS = 0, CP_SVIS_MODE_PERFECT = 1 } cp_svis_mode;

extern const char *const cp_svis_mode_names[]; /* "svis", "perfect", NULL */

/* Which radar target a state classifies (spec 3.3). */
typedef enum cp_svis_role {
    CP_SVIS_ROLE_FRONT = 0,  /* immediate predecessor */
    CP_SVIS_ROLE_SECOND = 1, /* second predecessor (CAVu types), tested at reduced rate */
    CP_SVIS_ROLE_LEFT = 2,   /* nearest vehicle ahead in the left lane (CAVu-LC) */
    CP_SVIS_ROLE_RIGHT = 3   /* nearest vehicle ahead in the right lane (CAVu-LC) */
} cp_svis_role;

#define CP_SVIS_ROLE_COUNT 4

extern const char *const cp_svis_role_names[]; /* "front", "second", "left", "right", NULL */

/* The [svis] configuration section (config.c schema rows). */
typedef struct cp_svis_cfg {
    int mode;            /* cp_svis_mode */
    double alpha1;       /* P(true target outside the position region) [-] (0, 1), 0.011 */
    double alpha2;       /* P(true target outside the speed region) [-] (0, 1), 0.0049 */
    int n_match;         /* consecutive matches that identify, n [-] [1, 10000], 34 */
    int k_fail;          /* failures that eliminate a candidate, k [-] [1, 10000], 6 */
    int second_rate_div; /* second predecessor tested every div-th step [-] [1, 100], 2 */
} cp_svis_cfg;

/* Derived parameters, computed once by cp_svis_params_derive. */
typedef struct cp_svis_params {
    int perfect;              /* 1: the perfect-SVIS baseline (cp_svis_target_perfect) */
    int n_match;              /* n [-] */
    int k_fail;               /* k [-] */
    int second_rate_div;      /* test period of the second predecessor [steps] */
    double gps_sd_m;          /* GPS error std per axis per fix [m], spec 3.1: 1 */
    double radar_pos_sd_m;    /* radar relative-position error std per axis [m]: 0.1 */
    double radar_rate_sd_mps; /* radar range-rate error std [m/s]: 0.1 */
    double delta_x_m;         /* sqrt(2 gps^2 + radar^2) [m], spec 3.2: 1.4177 */
    double delta_y_m;         /* same as delta_x_m [m] */
    double delta_v_mps;       /* radar_rate_sd_mps [m/s], spec 3.2: 0.1 */
    double chi2_pos;          /* chi2 upper-tail quantile, dof 2, alpha1 [-]: 9.0197 */
    double chi2_speed;        /* chi2 upper-tail quantile, dof 1, alpha2 [-]: 7.9160 */
} cp_svis_params;

/* What the ego radar measures of the target this step, noise included. */
typedef struct cp_svis_radar {
    double rel_x_m;        /* target - ego along the road [m] */
    double rel_y_m;        /* target - ego lateral, left positive [m] */
    double range_rate_mps; /* v_target - v_ego [m/s] */
} cp_svis_radar;

/* One V2V candidate this step. Positions must refer to the same vehicle point as the radar
** (the caller converts bumpers and antennas). */
typedef struct cp_svis_cand {
    int sender;            /* sender index (>= 0), the loop's vehicle index */
    double rel_x_m;        /* sender GPS - ego GPS along the road [m] */
    double rel_y_m;        /* sender GPS - ego GPS lateral [m] */
    double rel_v_mps;      /* sender speed - ego speed, both exact (spec 3.1) [m/s] */
} cp_svis_cand;

/* Per-candidate counters, keyed by sender. */
typedef struct cp_svis_counter {
    int sender;     /* sender index */
    int streak;     /* consecutive matches m_c [-] */
    int fails;      /* mismatches f_c [-] */
    int eliminated; /* 1 once fails reached k */
} cp_svis_counter;

/* Classification of one radar target by one ego, in one role. Caller-owned; a plain
** struct copy duplicates it. Fields are read-only outside svis.c. */
typedef struct cp_svis_target {
    int target;            /* physical vehicle index the radar tracks; -1: none */
    int role;              /* cp_svis_role */
    cp_verdict verdict;    /* UNKNOWN until decided; then persists until reset */
    int sender;            /* identified sender when CONNECTED, else -1 */
    double t_start_s;      /* time of the reset that started this identification [s] */
    double t_verdict_s;    /* time of the step that decided (valid once decided) [s] */
    double time_taken_s;   /* t_verdict - t_start + dt: measurement time consumed [s] */
    long steps;            /* step calls since reset (rate division counts these) [-] */
    long tests;            /* steps on which the test actually ran [-] */
    int empty_tests;       /* consecutive tests with no live candidate [-] */
    int just_decided;      /* 1 only right after the step call that reached the verdict */
    int adopted;           /* 1 when the verdict came over by cp_svis_target_adopt */
    long overflow;         /* candidates ignored because every slot was in use [-] */
    int n_slots;           /* used entries of slot[cur] */
    int cur;               /* which of the two slot buffers is current */
    cp_svis_counter slot[2][CP_SVIS_MAX_CANDS]; /* sorted by sender; double-buffered */
} cp_svis_target;

/* One verdict, as the loop writes it to CSV. */
typedef struct cp_svis_event {
    double t_s;            /* time of the verdict [s] */
    int ego;               /* ego vehicle index */
    int target;            /* physical target vehicle index */
    int role;              /* cp_svis_role */
    cp_verdict verdict;    /* CONNECTED or UNCONNECTED */
    int sender;            /* identified sender, -1 when UNCONNECTED */
    int true_sender;       /* the target's own sender index, -1 when truly unconnected */
    double time_taken_s;   /* identification time [s] */
    int correct;           /* 1 when the verdict matches the truth */
} cp_svis_event;

/* A store of identification-time samples; the caller owns buf. Samples beyond cap are
** counted in n_dropped and still enter the mean (sum_s), not the quantiles. */
typedef struct cp_svis_samples {
    double *buf;      /* caller's array, or NULL with cap 0 (mean only) */
    size_t cap;       /* capacity of buf [-] */
    size_t n;         /* samples stored [-] */
    long n_total;     /* samples offered [-] */
    long n_dropped;   /* samples not stored (buf full) [-] */
    double sum_s;     /* sum of all offered samples [s] */
} cp_svis_samples;

/* Counts over many verdicts, per role. Rates: Er = misidentified / connected verdicts;
** Ur = unusable / verdicts on truly connected targets (cp_svis_stats_rates). */
typedef struct cp_svis_stats {
    long verdicts[CP_SVIS_ROLE_COUNT];       /* decided targets (adopted ones excluded) */
    long identified[CP_SVIS_ROLE_COUNT];     /* CONNECTED verdicts */
    long misidentified[CP_SVIS_ROLE_COUNT];  /* CONNECTED with sender != true sender */
    long unconnected[CP_SVIS_ROLE_COUNT];    /* UNCONNECTED verdicts */
    long unusable[CP_SVIS_ROLE_COUNT];       /* UNCONNECTED although truly connected */
    long truly_connected[CP_SVIS_ROLE_COUNT];/* verdicts whose target was connected */
    cp_svis_samples time[CP_SVIS_ROLE_COUNT];/* time_taken_s of CONNECTED verdicts */
} cp_svis_stats;

/* A summary of one sample store. Fields are NAN when there is no sample. */
typedef struct cp_svis_summary {
    long n;           /* samples offered [-] */
    double mean_s;    /* over every offered sample [s] */
    double median_s;  /* over the stored samples [s] */
    double p90_s;     /* 90th percentile of the stored samples [s] */
} cp_svis_summary;

/* The spec 3.5 defaults: mode svis, alpha1 0.011, alpha2 0.0049, n 34, k 6, div 2. */
cp_svis_cfg cp_svis_cfg_defaults(void);

/* Fills p from the configuration and the sensor errors: gps_sd_m per axis per fix (spec 3.1:
** 1 m; [v2v] gps_sd_m), radar_pos_sd_m per axis (0.1 m; [sensors] radar_range_sd_m serves
** for both the longitudinal and the lateral axis) and radar_rate_sd_mps (0.1 m/s; [sensors]
** radar_rate_sd_mps). The thresholds are
** gsl_cdf_chisq_Qinv(alpha1, 2) and gsl_cdf_chisq_Qinv(alpha2, 1). Returns CP_OK, or
** CP_EINVAL with the reason in d when a value is out of range (alphas in (0, 1), n, k and
** div >= 1, sds >= 0, delta_x and delta_v > 0). */
int cp_svis_params_derive(cp_svis_params *p, const cp_svis_cfg *cfg, double gps_sd_m,
                          double radar_pos_sd_m, double radar_rate_sd_mps, cp_diag *d);

/* Returns 1 when candidate c passes both the position and the speed test against the radar
** measurement r this step (strict inequalities, spec 3.2), else 0. */
int cp_svis_match(const cp_svis_params *p, const cp_svis_radar *r, const cp_svis_cand *c);

/* Restarts the classification of st for a new target or role: target_vehicle (-1 for none),
** role (cp_svis_role), at time t_s. Every counter is cleared and the verdict is UNKNOWN. */
void cp_svis_target_reset(cp_svis_target *st, int target_vehicle, int role, double t_s);

/* Runs one SVIS step of dt_s at time t_s and returns the verdict. radar is the measured
** target, cands[0..n_cands-1] the senders within V2V range (the caller prefilters; senders
** behind the ego may be left in). cands is reordered in place into increasing sender order
** when it is not sorted already, and a repeated sender is used once. Once the verdict is
** CONNECTED or UNCONNECTED the call does nothing and returns it; with no target (-1) it
** returns UNKNOWN. In role SECOND the test runs only on every second_rate_div-th call after
** the reset (the calls in between only count time). A sender that is absent on a test keeps
** its failures, but its streak restarts (its matches are no longer consecutive). When all
** slots are taken by present senders, extra senders are ignored and counted in st->overflow.
** Cost: O(n_cands + slots), or O(n log n) when cands must be sorted. */
cp_verdict cp_svis_target_step(cp_svis_target *st, const cp_svis_params *p,
                               const cp_svis_radar *radar, cp_svis_cand *cands, int n_cands,
                               double t_s, double dt_s);

/* The perfect-SVIS baseline: decides at once, without error, from the truth. true_sender is
** the target's own sender index, or -1 when the target is unconnected. The time taken is 0.
** Returns the verdict (UNKNOWN with no target). */
cp_verdict cp_svis_target_perfect(cp_svis_target *st, int true_sender, double t_s);

/* Carries a classification over from src to dst when the vehicle src tracks becomes dst's
** target, e.g. the adjacent-lane leader that becomes the predecessor after a lane change
** (spec 3.3). dst keeps its role; it takes src's target, verdict, sender, times and, when
** src is still undecided, its counters, so the identification continues where it was.
** dst->adopted is set when the verdict was already decided, so that statistics do not count
** it twice. dst and src may not be the same object. */
void cp_svis_target_adopt(cp_svis_target *dst, const cp_svis_target *src);

/* Adds N(0, radar sd) noise to a true relative position and range rate, in that order of
** draws from rng, and writes the measurement to out. */
void cp_svis_radar_measure(cp_svis_radar *out, const cp_svis_params *p, double rel_x_m,
                           double rel_y_m, double range_rate_mps, cp_rng *rng);

/* Draws one GPS fix: adds N(0, gps_sd) to *x_m and then to *y_m, from rng. */
void cp_svis_gps_fix(const cp_svis_params *p, double *x_m, double *y_m, cp_rng *rng);

/* Builds a candidate from the sender's and the ego's GPS fixes (in the ego frame) and their
** exact speeds. */
cp_svis_cand cp_svis_cand_make(int sender, double sender_x_m, double sender_y_m,
                               double sender_v_mps, double ego_x_m, double ego_y_m,
                               double ego_v_mps);

/* Fills ev and returns 1 when the last step or perfect call on st reached a verdict (not
** one that came over by adoption); otherwise returns 0 and leaves ev untouched. ego and
** true_sender (-1: the target is unconnected) come from the loop's ground truth. */
int cp_svis_target_event(const cp_svis_target *st, int ego, int true_sender,
                         cp_svis_event *ev);

/* Clears s; sample stores start without buffers (mean only). */
void cp_svis_stats_init(cp_svis_stats *s);

/* Gives the sample store of role a caller-owned buffer of cap doubles (kept until the caller
** frees it; stats never frees). Call before the first cp_svis_stats_add for that role. */
void cp_svis_stats_set_buffer(cp_svis_stats *s, int role, double *buf, size_t cap);

/* Counts one verdict. */
void cp_svis_stats_add(cp_svis_stats *s, const cp_svis_event *ev);

/* Adds one sample to a store. */
void cp_svis_samples_add(cp_svis_samples *s, double x_s);

/* Mean over all offered samples, median and 90th percentile (gsl_stats_quantile_from_sorted_
** data, linear interpolation) over the stored ones. Sorts the stored samples in place. */
cp_svis_summary cp_svis_samples_summary(cp_svis_samples *s);

/* Misidentification rate Er (misidentified / identified) and unusability rate Ur (unusable
** / verdicts on truly connected targets) over every role, or over one role when role >= 0.
** A rate with a zero denominator is 0. */
void cp_svis_stats_rates(const cp_svis_stats *s, int role, double *er, double *ur);

/* Writes the CSV header line of cp_svis_event_csv_row to f. Returns CP_OK or CP_EIO. */
int cp_svis_event_csv_header(FILE *f);

/* The vehicle id (SUMO's) of vehicle index i >= 0, for the CSV; ctx is the caller's. */
typedef const char *(*cp_svis_id_fn)(int i, void *ctx);

/* Writes ev as one CSV line: t_s,ego,target,role,verdict,sender,true_sender,connected,
** time_taken_s,correct. The vehicles (ego, target, sender, true_sender) are named by
** id_of(index, ctx), so that the file joins with the FCD and vehicles.csv (quoted when an
** id holds a comma, cp_csv.h); with id_of NULL by their indices. A sender that does not
** exist (-1: no sender identified, or a truly unconnected target) is an empty field.
** Returns CP_OK or CP_EIO. */
int cp_svis_event_csv_row(FILE *f, const cp_svis_event *ev, cp_svis_id_fn id_of, void *ctx);

#endif
