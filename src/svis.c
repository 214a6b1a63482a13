/*
** svis.c: the Surrounding Vehicle Identification System (spec 3; see svis.h).
**
** The per-target candidate table is kept sorted by sender index in one of two buffers; each
** test merges it with the (sorted) candidates of the step into the other buffer, so a step
** costs O(candidates + slots) and never allocates.
*/
#include "svis.h"
#include "cp_csv.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const cp_svis_mode_names[] = {"svis", "perfect", NULL};
const char *const cp_svis_role_names[] = {"front", "second", "left", "right", NULL};

cp_svis_cfg cp_svis_cfg_defaults(void) {
    cp_svis_cfg c = {.mode = CP_SVIS_MODE_SVIS, .alpha1 = 0.011, .alpha2 = 0.0049,
                     .n_match = 34, .k_fail = 6, .second_rate_div = 2};
    return c;
}

int cp_svis_params_derive(cp_svis_params *p, const cp_svis_cfg *cfg, double gps_sd_m,
                          double radar_pos_sd_m, double radar_rate_sd_mps, cp_diag *d) {
    if (!(cfg->alpha1 > 0.0 && cfg->alpha1 < 1.0) ||
        !(cfg->alpha2 > 0.0 && cfg->alpha2 < 1.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "svis: alpha1 = %g and alpha2 = %g must "
                           "lie in (0, 1)", cfg->alpha1, cfg->alpha2);
    }
    if (cfg->n_match < 1 || cfg->k_fail < 1 || cfg->second_rate_div < 1) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "svis: n_match = %d, k_fail = %d and "
                           "second_rate_div = %d must be at least 1", cfg->n_match,
                           cfg->k_fail, cfg->second_rate_div);
    }
    if (cfg->mode != CP_SVIS_MODE_SVIS && cfg->mode != CP_SVIS_MODE_PERFECT) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "svis: unknown mode %d", cfg->mode);
    }
    if (!(gps_sd_m >= 0.0) || !(radar_pos_sd_m >= 0.0) || !(radar_rate_sd_mps > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "svis: sensor errors gps %g m, radar %g m "
                           "must be >= 0 and radar rate %g m/s > 0", gps_sd_m, radar_pos_sd_m,
                           radar_rate_sd_mps);
    }
    memset(p, 0, sizeof *p);
    p->perfect = cfg->mode == CP_SVIS_MODE_PERFECT;
    p->n_match = cfg->n_match;
    p->k_fail = cfg->k_fail;
    p->second_rate_div = cfg->second_rate_div;
    p->gps_sd_m = gps_sd_m;
    p->radar_pos_sd_m = radar_pos_sd_m;
    p->radar_rate_sd_mps = radar_rate_sd_mps;
    /* d_x = e_gps,c - e_gps,ego - e_radar: two independent GPS fixes and one radar error */
    p->delta_x_m = sqrt(2.0 * gps_sd_m * gps_sd_m + radar_pos_sd_m * radar_pos_sd_m);
    p->delta_y_m = p->delta_x_m;
    /* d_v = (v_c - v_ego) - dv_radar: V2V speeds are exact, only the radar rate is noisy */
    p->delta_v_mps = radar_rate_sd_mps;
    if (!(p->delta_x_m > 0.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "svis: GPS and radar position errors are "
                           "both 0, the position region is empty");
    }
    /* alpha is the probability of the true target falling outside the region, so the
    ** threshold is the upper-tail quantile (spec 3.2, 3.6.1) */
    p->chi2_pos = gsl_cdf_chisq_Qinv(cfg->alpha1, 2.0);
    p->chi2_speed = gsl_cdf_chisq_Qinv(cfg->alpha2, 1.0);
    return CP_OK;
}

int cp_svis_match(const cp_svis_params *p, const cp_svis_radar *r, const cp_svis_cand *c) {
    double zx = (c->rel_x_m - r->rel_x_m) / p->delta_x_m;
    double zy = (c->rel_y_m - r->rel_y_m) / p->delta_y_m;
    double zv = (c->rel_v_mps - r->range_rate_mps) / p->delta_v_mps;
    return zx * zx + zy * zy < p->chi2_pos && zv * zv < p->chi2_speed;
}

void cp_svis_target_reset(cp_svis_target *st, int target_vehicle, int role, double t_s) {
    st->target = target_vehicle < 0 ? -1 : target_vehicle;
    st->role = role;
    st->verdict = CP_VERDICT_UNKNOWN;
    st->sender = -1;
    st->t_start_s = t_s;
    st->t_verdict_s = NAN;
    st->time_taken_s = NAN;
    st->steps = 0;
    st->tests = 0;
    st->empty_tests = 0;
    st->just_decided = 0;
    st->adopted = 0;
    st->overflow = 0;
    st->n_slots = 0;
    st->cur = 0;
}

/* Sorts cands by sender when they are not sorted yet (an O(n) check first: the loop usually
** builds them in vehicle order). A Shell sort in place (gaps of Ciura, 2001), not glibc's
** qsort: qsort allocates a merge buffer with malloc above 1024 bytes (32 candidates), which
** tests/itest_no_alloc.sh found on every tick of the 500-vehicle corridor (issue 10). The
** senders are distinct, so the order is the one qsort gave. */
static void sort_cands(cp_svis_cand *cands, int n) {
    /* gaps suited to n <= CP_SVIS_MAX_CANDS (128); the final gap 1 sorts any n */
    static const int gaps[] = {57, 23, 10, 4, 1};
    int sorted = 1;
    for (int i = 1; i < n && sorted; i++) {
        sorted = cands[i].sender >= cands[i - 1].sender;
    }
    if (sorted) {
        return;
    }
    for (size_t g = 0; g < sizeof gaps / sizeof gaps[0]; g++) {
        int gap = gaps[g];
        for (int i = gap; i < n; i++) {
            cp_svis_cand x = cands[i];
            int j = i;
            for (; j >= gap && cands[j - gap].sender > x.sender; j -= gap) {
                cands[j] = cands[j - gap];
            }
            cands[j] = x;
        }
    }
}

static void decide(cp_svis_target *st, cp_verdict v, int sender, double t_s, double dt_s) {
    st->verdict = v;
    st->sender = sender;
    st->t_verdict_s = t_s;
    st->time_taken_s = t_s - st->t_start_s + dt_s;
    st->just_decided = 1;
}

/* Tests one present, kept slot; returns 1 when it reaches n matches. */
static int test_slot(cp_svis_counter *s, const cp_svis_params *p, const cp_svis_radar *r,
                     const cp_svis_cand *c) {
    if (s->eliminated) {
        return 0;
    }
    if (cp_svis_match(p, r, c)) {
        s->streak++;
        return s->streak >= p->n_match;
    }
    /* every miss ends the current attempt of the inner loop (spec 3.3) */
    s->streak = 0;
    s->fails++;
    if (s->fails >= p->k_fail) {
        s->eliminated = 1;
    }
    return 0;
}

cp_verdict cp_svis_target_step(cp_svis_target *st, const cp_svis_params *p,
                               const cp_svis_radar *radar, cp_svis_cand *cands, int n_cands,
                               double t_s, double dt_s) {
    st->just_decided = 0;
    if (st->target < 0 || st->verdict != CP_VERDICT_UNKNOWN) {
        return st->target < 0 ? CP_VERDICT_UNKNOWN : st->verdict;
    }
    st->steps++;
    long div = st->role == CP_SVIS_ROLE_SECOND ? p->second_rate_div : 1;
    if (st->steps % div != 0) {
        return CP_VERDICT_UNKNOWN;
    }
    st->tests++;
    if (n_cands < 0) {
        n_cands = 0;
    }
    sort_cands(cands, n_cands);

    /* Pass 1: count present senders that have a slot (kept first), new senders (kept while
    ** there is room) and absent slots (kept in what room is left). */
    const cp_svis_counter *old = st->slot[st->cur];
    int n_old = st->n_slots;
    int with_slot = 0, fresh = 0, absent = 0;
    {
        int i = 0, j = 0, last = -1;
        while (i < n_old || j < n_cands) {
            if (j < n_cands && (cands[j].sender < 0 || cands[j].sender == last)) {
                j++; /* a negative or repeated sender is skipped */
                continue;
            }
            if (j >= n_cands || (i < n_old && old[i].sender < cands[j].sender)) {
                absent++;
                i++;
            } else if (i >= n_old || cands[j].sender < old[i].sender) {
                last = cands[j].sender;
                fresh++;
                j++;
            } else {
                last = cands[j].sender;
                with_slot++;
                i++;
                j++;
            }
        }
    }
    int room_fresh = CP_SVIS_MAX_CANDS - with_slot;
    int keep_fresh = fresh < room_fresh ? fresh : room_fresh;
    int room_absent = room_fresh - keep_fresh;
    int keep_absent = absent < room_absent ? absent : room_absent;
    st->overflow += fresh - keep_fresh;

    /* Pass 2: merge into the other buffer, testing every present, kept sender. */
    cp_svis_counter *out = st->slot[1 - st->cur];
    int n_out = 0, live_present = 0, all_eliminated = 1, winner = -1;
    {
        int i = 0, j = 0, last = -1;
        while (i < n_old || j < n_cands) {
            if (j < n_cands && (cands[j].sender < 0 || cands[j].sender == last)) {
                j++;
                continue;
            }
            cp_svis_counter s;
            const cp_svis_cand *c = NULL;
            if (j >= n_cands || (i < n_old && old[i].sender < cands[j].sender)) {
                s = old[i++];
                if (keep_absent == 0) {
                    continue; /* forgotten: no room left */
                }
                keep_absent--;
                /* not heard this test: its matches are no longer consecutive */
                s.streak = 0;
            } else if (i >= n_old || cands[j].sender < old[i].sender) {
                last = cands[j].sender;
                c = &cands[j++];
                if (keep_fresh == 0) {
                    continue; /* no slot for it: counted in overflow */
                }
                keep_fresh--;
                s.sender = c->sender;
                s.streak = 0;
                s.fails = 0;
                s.eliminated = 0;
            } else {
                last = cands[j].sender;
                s = old[i++];
                c = &cands[j++];
            }
            if (c != NULL && winner < 0 && test_slot(&s, p, radar, c)) {
                winner = s.sender; /* first to n wins (spec 3.6.5) */
            }
            if (c != NULL && !s.eliminated) {
                live_present++;
            }
            if (!s.eliminated) {
                all_eliminated = 0;
            }
            out[n_out++] = s;
        }
    }
    st->cur = 1 - st->cur;
    st->n_slots = n_out;

    if (winner >= 0) {
        decide(st, CP_VERDICT_CONNECTED, winner, t_s, dt_s);
        return st->verdict;
    }
    st->empty_tests = live_present == 0 ? st->empty_tests + 1 : 0;
    if ((n_out > 0 && all_eliminated) || st->empty_tests >= p->k_fail) {
        decide(st, CP_VERDICT_UNCONNECTED, -1, t_s, dt_s);
    }
    return st->verdict;
}

cp_verdict cp_svis_target_perfect(cp_svis_target *st, int true_sender, double t_s) {
    st->just_decided = 0;
    if (st->target < 0) {
        return CP_VERDICT_UNKNOWN;
    }
    if (st->verdict == CP_VERDICT_UNKNOWN) {
        decide(st, true_sender >= 0 ? CP_VERDICT_CONNECTED : CP_VERDICT_UNCONNECTED,
               true_sender >= 0 ? true_sender : -1, t_s, 0.0);
        st->time_taken_s = 0.0;
    }
    return st->verdict;
}

void cp_svis_target_adopt(cp_svis_target *dst, const cp_svis_target *src) {
    int role = dst->role;
    *dst = *src;
    dst->role = role;
    dst->just_decided = 0;
    dst->adopted = src->verdict != CP_VERDICT_UNKNOWN;
}

void cp_svis_radar_measure(cp_svis_radar *out, const cp_svis_params *p, double rel_x_m,
                           double rel_y_m, double range_rate_mps, cp_rng *rng) {
    out->rel_x_m = rel_x_m + p->radar_pos_sd_m * cp_rng_normal(rng);
    out->rel_y_m = rel_y_m + p->radar_pos_sd_m * cp_rng_normal(rng);
    out->range_rate_mps = range_rate_mps + p->radar_rate_sd_mps * cp_rng_normal(rng);
}

void cp_svis_gps_fix(const cp_svis_params *p, double *x_m, double *y_m, cp_rng *rng) {
    *x_m += p->gps_sd_m * cp_rng_normal(rng);
    *y_m += p->gps_sd_m * cp_rng_normal(rng);
}

cp_svis_cand cp_svis_cand_make(int sender, double sender_x_m, double sender_y_m,
                               double sender_v_mps, double ego_x_m, double ego_y_m,
                               double ego_v_mps) {
    cp_svis_cand c = {.sender = sender,
                      .rel_x_m = sender_x_m - ego_x_m,
                      .rel_y_m = sender_y_m - ego_y_m,
                      .rel_v_mps = sender_v_mps - ego_v_mps};
    return c;
}

int cp_svis_target_event(const cp_svis_target *st, int ego, int true_sender,
                         cp_svis_event *ev) {
    if (!st->just_decided) {
        return 0;
    }
    ev->t_s = st->t_verdict_s;
    ev->ego = ego;
    ev->target = st->target;
    ev->role = st->role;
    ev->verdict = st->verdict;
    ev->sender = st->sender;
    ev->true_sender = true_sender < 0 ? -1 : true_sender;
    ev->time_taken_s = st->time_taken_s;
    ev->correct = st->verdict == CP_VERDICT_CONNECTED ? st->sender == ev->true_sender
                                                       : ev->true_sender < 0;
    return 1;
}

void cp_svis_stats_init(cp_svis_stats *s) {
    memset(s, 0, sizeof *s);
}

void cp_svis_stats_set_buffer(cp_svis_stats *s, int role, double *buf, size_t cap) {
    if (role < 0 || role >= CP_SVIS_ROLE_COUNT) {
        return;
    }
    s->time[role].buf = buf;
    s->time[role].cap = buf != NULL ? cap : 0;
    s->time[role].n = 0;
}

void cp_svis_samples_add(cp_svis_samples *s, double x_s) {
    s->n_total++;
    s->sum_s += x_s;
    if (s->n < s->cap) {
        s->buf[s->n++] = x_s;
    } else {
        s->n_dropped++;
    }
}

void cp_svis_stats_add(cp_svis_stats *s, const cp_svis_event *ev) {
    int r = ev->role;
    if (r < 0 || r >= CP_SVIS_ROLE_COUNT) {
        return;
    }
    s->verdicts[r]++;
    if (ev->true_sender >= 0) {
        s->truly_connected[r]++;
    }
    if (ev->verdict == CP_VERDICT_CONNECTED) {
        s->identified[r]++;
        if (ev->sender != ev->true_sender) {
            s->misidentified[r]++;
        }
        cp_svis_samples_add(&s->time[r], ev->time_taken_s);
    } else if (ev->verdict == CP_VERDICT_UNCONNECTED) {
        s->unconnected[r]++;
        if (ev->true_sender >= 0) {
            s->unusable[r]++;
        }
    }
}

cp_svis_summary cp_svis_samples_summary(cp_svis_samples *s) {
    cp_svis_summary out = {.n = s->n_total, .mean_s = NAN, .median_s = NAN, .p90_s = NAN};
    if (s->n_total > 0) {
        out.mean_s = s->sum_s / (double)s->n_total;
    }
    if (s->n > 0) {
        gsl_sort(s->buf, 1, s->n);
        out.median_s = gsl_stats_median_from_sorted_data(s->buf, 1, s->n);
        out.p90_s = gsl_stats_quantile_from_sorted_data(s->buf, 1, s->n, 0.9);
    }
    return out;
}

void cp_svis_stats_rates(const cp_svis_stats *s, int role, double *er, double *ur) {
    long ident = 0, mis = 0, conn = 0, unus = 0;
    for (int r = 0; r < CP_SVIS_ROLE_COUNT; r++) {
        if (role >= 0 && r != role) {
            continue;
        }
        ident += s->identified[r];
        mis += s->misidentified[r];
        conn += s->truly_connected[r];
        unus += s->unusable[r];
    }
    *er = ident > 0 ? (double)mis / (double)ident : 0.0;
    *ur = conn > 0 ? (double)unus / (double)conn : 0.0;
}

int cp_svis_event_csv_header(FILE *f) {
    int n = fprintf(f, "t_s,ego,target,role,verdict,sender,true_sender,connected,"
                       "time_taken_s,correct\n");
    return n < 0 ? CP_EIO : CP_OK;
}

/* ",<vehicle>": its id, its index without id_of, nothing for -1. */
static int put_vehicle(FILE *f, int i, cp_svis_id_fn id_of, void *ctx, int comma) {
    if (comma && fputc(',', f) == EOF) {
        return -1;
    }
    if (i < 0) {
        return 0;
    }
    if (id_of == NULL) {
        return fprintf(f, "%d", i) < 0 ? -1 : 0;
    }
    return cp_csv_field(f, id_of(i, ctx));
}

int cp_svis_event_csv_row(FILE *f, const cp_svis_event *ev, cp_svis_id_fn id_of, void *ctx) {
    const char *role = ev->role >= 0 && ev->role < CP_SVIS_ROLE_COUNT
                           ? cp_svis_role_names[ev->role] : "?";
    int bad = fprintf(f, "%.3f", ev->t_s) < 0;
    bad |= put_vehicle(f, ev->ego, id_of, ctx, 1) != 0;
    bad |= put_vehicle(f, ev->target, id_of, ctx, 1) != 0;
    bad |= fprintf(f, ",%s,%s", role, cp_verdict_names[ev->verdict]) < 0;
    bad |= put_vehicle(f, ev->sender, id_of, ctx, 1) != 0;
    bad |= put_vehicle(f, ev->true_sender, id_of, ctx, 1) != 0;
    bad |= fprintf(f, ",%d,%.3f,%d\n", ev->true_sender >= 0, ev->time_taken_s, ev->correct) < 0;
    return bad ? CP_EIO : CP_OK;
}
