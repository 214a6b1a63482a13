/* lanechange.c: Algorithm 1 for CAVu-LC (spec 5.2) and the per-tick neighbour finder. */
#include "lanechange.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const cp_lc_strategy_names[] = {"paper", "align", "cooperative", NULL};

/* Gap alignment defaults (issue 16, the project's choice, not the paper's): comfort limits
** of 1 m/s^2 up and 1.5 m/s^2 down (below the IDM's comfortable b); gains that close a
** position error with a damping ratio of about 1 (k_v^2 ~ 4 k_x) in ~10 s. */
cp_lc_params cp_lc_defaults(void) {
    cp_lc_params p = {.mobil = cp_mobil_defaults(), .strategy = CP_LC_STRATEGY_PAPER,
                      .align_accel_mps2 = 1.0, .align_decel_mps2 = 1.5,
                      .align_kx_per_s2 = 0.1, .align_kv_per_s = 0.6, .align_margin_m = 2.0,
                      .min_interval_s = 3.0, .duration_s = 0.0};
    return p;
}

static double clamp(double x, double lo, double hi) {
    return x < lo ? lo : x > hi ? hi : x;
}

/* Largest need used when lining up: an infinite one (no gap is safe) counts as 1 km. */
#define LC_NEED_MAX_M 1000.0

double cp_lc_align_accel(const cp_lc_params *p, const cp_lc_gap *g, double *x_star_m,
                         int *fits) {
    *x_star_m = g->ego_pos_m;
    *fits = 0;
    if (!g->has_target) {
        return p->align_accel_mps2;
    }
    /* the largest x: the gap the incentive wants (at least the margin) behind the target */
    double lead = g->need_lead_m < LC_NEED_MAX_M ? g->need_lead_m : LC_NEED_MAX_M;
    double front = g->target_pos_m - g->target_length_m -
                   (lead > p->align_margin_m ? lead : p->align_margin_m);
    double x = front, v_gap = g->target_v_mps;
    if (g->has_follower) {
        double need = g->need_follow_m < LC_NEED_MAX_M ? g->need_follow_m : LC_NEED_MAX_M;
        /* the least x: the need and margin behind the ego's rear */
        double back = g->follower_pos_m + need + p->align_margin_m + g->ego_length_m;
        *fits = back <= front;
        x = 0.5 * (back + front);
        v_gap = 0.5 * (g->target_v_mps + g->follower_v_mps);
    } else {
        *fits = g->ego_pos_m <= front;
    }
    *x_star_m = x;
    double a = p->align_kx_per_s2 * (x - g->ego_pos_m) +
               p->align_kv_per_s * (v_gap - g->ego_v_mps);
    return clamp(a, -p->align_decel_mps2, p->align_accel_mps2);
}

double cp_lc_yield_accel(const cp_lc_params *p, double gap_m, double need_follow_m,
                         double v_follow_mps, double v_ego_mps) {
    double need = need_follow_m < LC_NEED_MAX_M ? need_follow_m : LC_NEED_MAX_M;
    double a = p->align_kx_per_s2 * (gap_m - need - p->align_margin_m) +
               p->align_kv_per_s * (v_ego_mps - v_follow_mps);
    return clamp(a, -p->align_decel_mps2, p->align_accel_mps2);
}

int cp_lc_check(const cp_lc_params *p, cp_diag *d) {
    int rc = cp_mobil_check(&p->mobil, d);
    if (rc != CP_OK) {
        return rc;
    }
    if (!(p->min_interval_s >= 0.0 && p->min_interval_s <= 600.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "lc min_interval_s = %g is outside [0, 600]",
                           p->min_interval_s);
    }
    if (p->strategy < CP_LC_STRATEGY_PAPER || p->strategy > CP_LC_STRATEGY_COOPERATIVE) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "lc strategy = %d is not a strategy",
                           p->strategy);
    }
    const double lim[4][2] = {{p->align_accel_mps2, 4}, {p->align_decel_mps2, 4},
                              {p->align_kx_per_s2, 10}, {p->align_kv_per_s, 10}};
    static const char *const names[4] = {"align_accel_mps2", "align_decel_mps2",
                                         "align_kx_per_s2", "align_kv_per_s"};
    for (int k = 0; k < 4; k++) {
        if (!(lim[k][0] > 0.0 && lim[k][0] <= lim[k][1])) {
            return cp_diag_set(d, CP_EINVAL, NULL, 0, "lc %s = %g is outside (0, %g]",
                               names[k], lim[k][0], lim[k][1]);
        }
    }
    if (!(p->align_margin_m >= 0.0 && p->align_margin_m <= 50.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "lc align_margin_m = %g is outside [0, 50]",
                           p->align_margin_m);
    }
    if (!(p->duration_s >= 0.0 && p->duration_s <= 30.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "lc duration_s = %g is outside [0, 30]",
                           p->duration_s);
    }
    return CP_OK;
}

void cp_lc_init(cp_lc_state *st) {
    st->last_change_s = -INFINITY;
    st->pending = 0;
}

void cp_lc_observe(cp_lc_state *st, int lane_changed) {
    if (lane_changed) {
        st->pending = 0;
    }
}

const char *const cp_lc_why_names[CP_LC_WHY_COUNT] = {
    "requested", "no_leader", "unidentified", "unconnected", "gap",
    "safety",    "incentive", "other_lane",   "min_interval", "sumo_refused"};

int cp_lc_why_not(const cp_lc_decision *dec, const cp_lc_lane lanes[3], int j) {
    const cp_lc_lane *cur = &lanes[CP_LC_CURRENT], *l = &lanes[j];
    int con0 = cur->n_ahead > 0 && cur->leader_verdict == CP_VERDICT_CONNECTED;
    if (!l->exists || con0) {
        return CP_LC_WHY_NA;
    }
    if (l->n_ahead == 0 || l->leader_verdict != CP_VERDICT_CONNECTED) {
        if (l->n_ahead == 0 || (!l->leader_sensed && l->leader_verdict == CP_VERDICT_UNKNOWN)) {
            return CP_LC_WHY_NO_LEADER;
        }
        return l->leader_verdict == CP_VERDICT_UNKNOWN ? CP_LC_WHY_UNIDENTIFIED
                                                       : CP_LC_WHY_UNCONNECTED;
    }
    const cp_mobil_result *m = &dec->lanes[j].mobil;
    if (!m->gaps_ok) {
        return CP_LC_WHY_GAP;
    }
    if (!m->safe) {
        return CP_LC_WHY_SAFETY;
    }
    if (!m->incentive_ok) {
        return CP_LC_WHY_INCENTIVE;
    }
    if (dec->best != j) {
        return CP_LC_WHY_OTHER_LANE; /* the other side scored higher */
    }
    if (dec->lane == j) {
        return CP_LC_WHY_REQUESTED;
    }
    return dec->pending ? CP_LC_WHY_SUMO : CP_LC_WHY_INTERVAL;
}

int cp_lc_platoon_size(cp_verdict leader_verdict, const cp_nb_entry *ahead, int n_ahead) {
    if (n_ahead <= 0 || leader_verdict != CP_VERDICT_CONNECTED) {
        return 0;
    }
    int s = 1;
    while (s < n_ahead && ahead[s].connected) {
        s++;
    }
    return s;
}

/* Whether candidate a beats the best so far b: higher score, then larger incentive. Left is
** examined first, so an exact tie keeps left. */
static int better(const cp_lc_score *a, const cp_lc_score *b) {
    if (a->score != b->score) {
        return a->score > b->score;
    }
    return a->mobil.incentive_mps2 > b->mobil.incentive_mps2;
}

cp_lc_decision cp_lc_decide(const cp_lc_params *p, cp_lc_state *st, const cp_lc_lane lanes[3],
                            double now_s) {
    cp_lc_decision out;
    memset(&out, 0, sizeof out);
    out.lane = CP_LC_CURRENT;
    for (int j = 0; j < 3; j++) {
        out.lanes[j].score = CP_LC_NONE;
        if (lanes[j].exists) {
            out.lanes[j].platoon_size = cp_lc_platoon_size(lanes[j].leader_verdict,
                                                           lanes[j].ahead, lanes[j].n_ahead);
        }
    }
    /* con_0: only a leader classified CONNECTED counts as 1 (spec 5.2 item 2). */
    const cp_lc_lane *cur = &lanes[CP_LC_CURRENT];
    int con0 = cur->n_ahead > 0 && cur->leader_verdict == CP_VERDICT_CONNECTED;

    int best = CP_LC_CURRENT;
    for (int j = CP_LC_LEFT; j <= CP_LC_RIGHT; j++) {
        const cp_lc_lane *l = &lanes[j];
        cp_lc_score *sc = &out.lanes[j];
        if (!l->exists) {
            continue;
        }
        sc->mobil = cp_mobil_decide(&p->mobil, &l->mobil);
        int conj = l->n_ahead > 0 && l->leader_verdict == CP_VERDICT_CONNECTED;
        if (conj && p->platoon_bonus_mps2 > 0.0) {
            /* spec 5.3's alternative f(.): a platoon bonus c_S S_ij in the incentive, S_ij
            ** the connected run ahead (issue 16). The lexicographic score below still ranks
            ** the lanes (spec 5.3 keeps it); the bonus only lowers the incentive MOBIL asks
            ** of a lane with a connected leader. Safety is untouched. */
            sc->mobil.incentive_mps2 += p->platoon_bonus_mps2 * sc->platoon_size;
            sc->mobil.incentive_ok = sc->mobil.incentive_mps2 > p->mobil.delta_a_th_mps2;
            sc->mobil.change = sc->mobil.safe && sc->mobil.incentive_ok;
        }
        sc->eligible = !con0 && conj;
        if (sc->eligible && sc->mobil.change) {
            sc->score = sc->platoon_size;
        }
        if (sc->score != CP_LC_NONE &&
            (best == CP_LC_CURRENT || better(sc, &out.lanes[best]))) {
            best = j;
        }
    }
    out.best = best;
    if (best != CP_LC_CURRENT) {
        /* A manoeuvre in progress also blocks a new decision. */
        double wait_s = p->min_interval_s > p->duration_s ? p->min_interval_s : p->duration_s;
        if (now_s - st->last_change_s < wait_s) {
            out.held = 1;
            /* a request still not carried out once its manoeuvre time is over */
            out.pending = st->pending && now_s - st->last_change_s >= p->duration_s;
        } else {
            out.lane = best;
            st->last_change_s = now_s;
            st->pending = 1;
        }
    }
    return out;
}

static int entry_cmp(const void *pa, const void *pb) {
    const cp_nb_entry *a = pa, *b = pb;
    if (a->lane != b->lane) {
        return a->lane < b->lane ? -1 : 1;
    }
    if (a->pos_m != b->pos_m) {
        return a->pos_m < b->pos_m ? -1 : 1;
    }
    return (a->id > b->id) - (a->id < b->id);
}

/* The sort below is an introsort on the entries themselves, not glibc's qsort: qsort
** allocates a merge buffer with malloc whenever the array exceeds 1024 bytes (22 entries),
** i.e. on every tick of every corridor (tests/itest_no_alloc.sh found it, issue 10), and
** gsl_heapsort, allocation-free, swaps byte by byte and measured 8 times slower than qsort
** at 5000 entries. entry_cmp is a total order (ids are unique), so every correct sort gives
** the same table as qsort did. */
static void entry_swap(cp_nb_entry *a, cp_nb_entry *b) {
    cp_nb_entry t = *a;
    *a = *b;
    *b = t;
}

static void insertion_sort(cp_nb_entry *e, size_t n) {
    for (size_t i = 1; i < n; i++) {
        cp_nb_entry x = e[i];
        size_t j = i;
        for (; j > 0 && entry_cmp(&x, &e[j - 1]) < 0; j--) {
            e[j] = e[j - 1];
        }
        e[j] = x;
    }
}

static void sift_down(cp_nb_entry *e, size_t root, size_t n) {
    for (size_t child; (child = 2 * root + 1) < n; root = child) {
        if (child + 1 < n && entry_cmp(&e[child], &e[child + 1]) < 0) {
            child++;
        }
        if (entry_cmp(&e[root], &e[child]) >= 0) {
            return;
        }
        entry_swap(&e[root], &e[child]);
    }
}

static void heap_sort(cp_nb_entry *e, size_t n) {
    for (size_t i = n / 2; i-- > 0;) {
        sift_down(e, i, n);
    }
    for (size_t end = n; end-- > 1;) {
        entry_swap(&e[0], &e[end]);
        sift_down(e, 0, end);
    }
}

/* Quicksort with the median of three as pivot, recursing into the smaller part (stack depth
** at most log2 n) and handing a part to heap_sort once depth_left runs out (O(n log n) in
** every case); parts of up to 16 entries are left for one final insertion sort. */
static void intro_sort(cp_nb_entry *e, size_t n, int depth_left) {
    while (n > 16) {
        if (depth_left-- == 0) {
            heap_sort(e, n);
            return;
        }
        size_t mid = n / 2, last = n - 1;
        if (entry_cmp(&e[mid], &e[0]) < 0) {
            entry_swap(&e[mid], &e[0]);
        }
        if (entry_cmp(&e[last], &e[0]) < 0) {
            entry_swap(&e[last], &e[0]);
        }
        if (entry_cmp(&e[last], &e[mid]) < 0) {
            entry_swap(&e[last], &e[mid]);
        }
        cp_nb_entry pivot = e[mid];
        size_t i = 0, j = last;
        for (;;) { /* Hoare partition: e[0..j] <= pivot <= e[j+1..n-1] */
            while (entry_cmp(&e[i], &pivot) < 0) {
                i++;
            }
            while (entry_cmp(&pivot, &e[j]) < 0) {
                j--;
            }
            if (i >= j) {
                break;
            }
            entry_swap(&e[i++], &e[j--]);
        }
        size_t left = j + 1;
        if (left < n - left) {
            intro_sort(e, left, depth_left);
            e += left;
            n -= left;
        } else {
            intro_sort(e + left, n - left, depth_left);
            n = left;
        }
    }
}

void cp_nb_sort(cp_nb_entry *e, size_t n) {
    int depth = 0;
    for (size_t m = n; m > 1; m /= 2) {
        depth += 2;
    }
    intro_sort(e, n, depth);
    insertion_sort(e, n);
}

void cp_nb_sort_nearly(cp_nb_entry *e, size_t n) {
    size_t budget = 4 * n + 64, moves = 0;
    for (size_t i = 1; i < n; i++) {
        if (entry_cmp(&e[i], &e[i - 1]) >= 0) {
            continue;
        }
        cp_nb_entry x = e[i];
        size_t j = i;
        for (; j > 0 && entry_cmp(&x, &e[j - 1]) < 0; j--) {
            e[j] = e[j - 1];
        }
        e[j] = x;
        moves += i - j;
        if (moves > budget) {
            cp_nb_sort(e, n); /* a shuffled table: still a permutation of it */
            return;
        }
    }
}

int cp_nb_order_init(cp_nb_order *o, int cap) {
    memset(o, 0, sizeof *o);
    o->prev = calloc((size_t)cap + 1, sizeof *o->prev);
    o->built = calloc((size_t)cap + 1, sizeof *o->built);
    if (o->prev == NULL || o->built == NULL) {
        cp_nb_order_free(o);
        return CP_ENOMEM;
    }
    o->cap = cap;
    return CP_OK;
}

void cp_nb_order_free(cp_nb_order *o) {
    free(o->prev);
    free(o->built);
    memset(o, 0, sizeof *o);
}

/* Puts id in table e (length *n) unless it is in already or fill() leaves it out. */
static void nb_take(cp_nb_order *o, cp_nb_entry *e, size_t *n, int id, cp_nb_fill_fn fill,
                    void *ctx) {
    if (o->built[id] != o->builds && fill(ctx, id, &e[*n])) {
        o->built[id] = o->builds;
        e[*n].id = id;
        (*n)++;
    }
}

size_t cp_nb_build(cp_nb_order *o, cp_nb_entry *e, int n_ids, cp_nb_fill_fn fill, void *ctx) {
    size_t n = 0;
    o->builds++;
    n_ids = n_ids < o->cap ? n_ids : o->cap;
    for (size_t k = 0; k < o->nprev; k++) {
        nb_take(o, e, &n, o->prev[k], fill, ctx);
    }
    for (int id = 0; id < n_ids; id++) {
        nb_take(o, e, &n, id, fill, ctx);
    }
    cp_nb_sort_nearly(e, n);
    for (size_t k = 0; k < n; k++) {
        o->prev[k] = e[k].id;
    }
    o->nprev = n;
    return n;
}

/* First index whose (lane, pos) is after (lane, pos_m): lane greater, or the same lane and
** pos strictly greater. */
static size_t upper_bound(const cp_nb_entry *e, size_t n, int lane, double pos_m) {
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int after = e[mid].lane > lane || (e[mid].lane == lane && e[mid].pos_m > pos_m);
        if (after) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    return lo;
}

/* First index of a lane greater than `lane`. */
static size_t lane_end(const cp_nb_entry *e, size_t n, int lane) {
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (e[mid].lane > lane) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    return lo;
}

cp_nb_hit cp_nb_find(const cp_nb_entry *e, size_t n, int lane, double pos_m, int self) {
    cp_nb_hit h = {.leader = -1, .follower = -1, .n_ahead = 0};
    size_t i = upper_bound(e, n, lane, pos_m);
    /* self sits at or behind pos_m, so it is never at i or beyond. */
    if (i < n && e[i].lane == lane) {
        h.leader = (int)i;
        h.n_ahead = (int)(lane_end(e, n, lane) - i);
    }
    size_t j = i;
    if (j > 0 && (int)(j - 1) == self) {
        j--;
    }
    if (j > 0 && e[j - 1].lane == lane) {
        h.follower = (int)(j - 1);
    }
    return h;
}

static cp_mobil_vehicle as_vehicle(const cp_nb_entry *e, int idx) {
    cp_mobil_vehicle v = {0};
    if (idx >= 0) {
        v.exists = 1;
        v.pos_m = e[idx].pos_m;
        v.v_mps = e[idx].v_mps;
        v.length_m = e[idx].length_m;
        v.automated = e[idx].automated;
    }
    return v;
}

void cp_nb_mobil_scene(cp_mobil_scene *out, const cp_nb_entry *e, size_t n, int self,
                       int target_lane) {
    const cp_nb_entry *me = &e[self];
    cp_nb_hit own = cp_nb_find(e, n, me->lane, me->pos_m, self);
    cp_nb_hit tgt = cp_nb_find(e, n, target_lane, me->pos_m, -1);
    out->ego = as_vehicle(e, self);
    out->lead = as_vehicle(e, own.leader);
    out->old_follow = as_vehicle(e, own.follower);
    out->new_lead = as_vehicle(e, tgt.leader);
    out->new_follow = as_vehicle(e, tgt.follower);
}

void cp_lc_lane_fill(cp_lc_lane *out, const cp_nb_entry *e, size_t n, int self, int lane,
                     int lanes, cp_verdict leader_verdict, cp_mobil_cf_fn cf, void *payload) {
    memset(out, 0, sizeof *out);
    out->leader_verdict = leader_verdict;
    if (lane < 0 || lane >= lanes) {
        return;
    }
    out->exists = 1;
    cp_nb_hit h = cp_nb_find(e, n, lane, e[self].pos_m, lane == e[self].lane ? self : -1);
    if (h.leader >= 0) {
        out->ahead = &e[h.leader];
        out->n_ahead = h.n_ahead;
    }
    if (lane != e[self].lane) {
        cp_mobil_scene sc;
        cp_nb_mobil_scene(&sc, e, n, self, lane);
        cp_mobil_fill(&out->mobil, &sc, cf, payload);
    }
}
