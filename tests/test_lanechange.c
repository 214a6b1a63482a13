/* test_lanechange.c: Algorithm 1 for CAVu-LC (spec 5.2) and the neighbour finder. */
#include "test_util.h"

#include <string.h>

#include "config.h"
#include "cp_rng.h"
#include "lanechange.h"

/* MOBIL inputs with a given incentive (p does not enter: the followers gain nothing). */
static cp_mobil_accels worth(double incentive) {
    cp_mobil_accels x = {0.0, incentive, 0, 0, 0, 0, 20, 20};
    return x;
}

/* The new follower would have to brake at 5 m/s^2 > b_safe. */
static cp_mobil_accels unsafe(void) {
    cp_mobil_accels x = {0.0, 2.0, 0, -5.0, 0, 0, 20, 20};
    return x;
}

/* A list of vehicles ahead from a pattern of connectivity flags, "1101" nearest first. */
static int ahead_list(cp_nb_entry *e, const char *flags) {
    int n = (int)strlen(flags);
    for (int i = 0; i < n; i++) {
        memset(&e[i], 0, sizeof e[i]);
        e[i].pos_m = 100.0 + 20.0 * i;
        e[i].connected = flags[i] == '1';
    }
    return n;
}

typedef struct road {
    cp_nb_entry cur[8], left[8], right[8];
    cp_lc_lane lanes[3];
} road;

/* Current lane with leader verdict vc and pattern fc; left and right likewise, each with
** its MOBIL inputs. An empty pattern means no vehicle ahead. */
static void make(road *r, cp_verdict vc, const char *fc, cp_verdict vl, const char *fl,
                 cp_mobil_accels ml, cp_verdict vr, const char *fr, cp_mobil_accels mr) {
    memset(r, 0, sizeof *r);
    cp_lc_lane cur = {.exists = 1, .leader_verdict = vc, .ahead = r->cur,
                      .n_ahead = ahead_list(r->cur, fc)};
    cp_lc_lane left = {.exists = 1, .leader_verdict = vl, .ahead = r->left,
                       .n_ahead = ahead_list(r->left, fl), .mobil = ml};
    cp_lc_lane right = {.exists = 1, .leader_verdict = vr, .ahead = r->right,
                        .n_ahead = ahead_list(r->right, fr), .mobil = mr};
    r->lanes[CP_LC_CURRENT] = cur;
    r->lanes[CP_LC_LEFT] = left;
    r->lanes[CP_LC_RIGHT] = right;
}

static cp_lc_decision decide(road *r, double now_s) {
    cp_lc_params p = cp_lc_defaults();
    cp_lc_state st;
    cp_lc_init(&st);
    return cp_lc_decide(&p, &st, r->lanes, now_s);
}

static void test_platoon_size(void **state) {
    (void)state;
    cp_nb_entry e[8];
    int n = ahead_list(e, "01101");
    /* the first one's own flag is ignored: the verdict decides */
    assert_int_equal(cp_lc_platoon_size(CP_VERDICT_CONNECTED, e, n), 3);
    assert_int_equal(cp_lc_platoon_size(CP_VERDICT_UNKNOWN, e, n), 0);
    assert_int_equal(cp_lc_platoon_size(CP_VERDICT_UNCONNECTED, e, n), 0);
    assert_int_equal(cp_lc_platoon_size(CP_VERDICT_CONNECTED, e, 0), 0);
    n = ahead_list(e, "1");
    assert_int_equal(cp_lc_platoon_size(CP_VERDICT_CONNECTED, e, n), 1);
    n = ahead_list(e, "11111111");
    assert_int_equal(cp_lc_platoon_size(CP_VERDICT_CONNECTED, e, n), 8);
}

/* No change while the current leader is classified CONNECTED, however attractive. */
static void test_no_change_behind_connected(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_CONNECTED, "1", CP_VERDICT_CONNECTED, "11111", worth(3.0),
         CP_VERDICT_CONNECTED, "1111", worth(3.0));
    cp_lc_decision d = decide(&r, 0);
    assert_int_equal(d.lane, CP_LC_CURRENT);
    assert_int_equal(d.lanes[CP_LC_LEFT].eligible, 0);
    assert_int_equal(d.lanes[CP_LC_LEFT].score, CP_LC_NONE);
    assert_int_equal(d.lanes[CP_LC_RIGHT].score, CP_LC_NONE);
    assert_int_equal(d.lanes[CP_LC_CURRENT].platoon_size, 1);
    assert_int_equal(d.lanes[CP_LC_LEFT].platoon_size, 5);
    /* the same road behind an UNCONNECTED leader: the longer run on the left wins */
    r.lanes[CP_LC_CURRENT].leader_verdict = CP_VERDICT_UNCONNECTED;
    d = decide(&r, 0);
    assert_int_equal(d.lane, CP_LC_LEFT);
    /* reading of spec 5.2 item 2: a leader not yet classified counts as con = 0 */
    r.lanes[CP_LC_CURRENT].leader_verdict = CP_VERDICT_UNKNOWN;
    assert_int_equal(decide(&r, 0).lane, CP_LC_LEFT);
    /* and so does having no leader at all */
    r.lanes[CP_LC_CURRENT].n_ahead = 0;
    assert_int_equal(decide(&r, 0).lane, CP_LC_LEFT);
}

/* The lane with the longer connected run wins, even with the smaller incentive. */
static void test_longer_run_wins(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "110", worth(2.0),
         CP_VERDICT_CONNECTED, "11110", worth(0.5));
    cp_lc_decision d = decide(&r, 0);
    assert_int_equal(d.lanes[CP_LC_LEFT].score, 2);
    assert_int_equal(d.lanes[CP_LC_RIGHT].score, 4);
    assert_int_equal(d.lane, CP_LC_RIGHT);
    assert_int_equal(d.held, 0);
    /* mirrored */
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "1111", worth(0.5),
         CP_VERDICT_CONNECTED, "1", worth(2.0));
    assert_int_equal(decide(&r, 0).lane, CP_LC_LEFT);
}

/* The prospective leader must itself be classified CONNECTED (ground truth is not enough). */
static void test_prospective_leader_verdict(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "1", worth(0.5),
         CP_VERDICT_UNKNOWN, "1111", worth(2.0));
    cp_lc_decision d = decide(&r, 0);
    assert_int_equal(d.lanes[CP_LC_RIGHT].eligible, 0);
    assert_int_equal(d.lanes[CP_LC_RIGHT].platoon_size, 0);
    assert_int_equal(d.lane, CP_LC_LEFT);
    r.lanes[CP_LC_RIGHT].leader_verdict = CP_VERDICT_UNCONNECTED;
    assert_int_equal(decide(&r, 0).lane, CP_LC_LEFT);
    /* an empty target lane has no leader to platoon with */
    r.lanes[CP_LC_LEFT].n_ahead = 0;
    assert_int_equal(decide(&r, 0).lane, CP_LC_CURRENT);
}

/* No change into an unsafe gap, or one that is not worth it. */
static void test_unsafe_gap(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "11", worth(0.5),
         CP_VERDICT_CONNECTED, "1111", unsafe());
    cp_lc_decision d = decide(&r, 0);
    assert_int_equal(d.lanes[CP_LC_RIGHT].eligible, 1);
    assert_int_equal(d.lanes[CP_LC_RIGHT].mobil.safe, 0);
    assert_int_equal(d.lanes[CP_LC_RIGHT].score, CP_LC_NONE);
    assert_int_equal(d.lane, CP_LC_LEFT);
    /* both unsafe: stay */
    r.lanes[CP_LC_LEFT].mobil = unsafe();
    assert_int_equal(decide(&r, 0).lane, CP_LC_CURRENT);
    /* overlapping the new leader (negative gap): stay */
    r.lanes[CP_LC_LEFT].mobil = worth(1.0);
    r.lanes[CP_LC_LEFT].mobil.gap_new_lead_m = -1.0;
    assert_int_equal(decide(&r, 0).lane, CP_LC_CURRENT);
    /* safe, but the incentive 0.05 is below delta_a_th = 0.1: stay */
    r.lanes[CP_LC_LEFT].mobil = worth(0.05);
    d = decide(&r, 0);
    assert_int_equal(d.lanes[CP_LC_LEFT].mobil.incentive_ok, 0);
    assert_int_equal(d.lane, CP_LC_CURRENT);
}

/* Equal platoon sizes: the larger MOBIL incentive, then left over right. */
static void test_ties(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "111", worth(0.5),
         CP_VERDICT_CONNECTED, "1110", worth(0.8));
    assert_int_equal(decide(&r, 0).lane, CP_LC_RIGHT);
    r.lanes[CP_LC_LEFT].mobil = worth(0.9);
    assert_int_equal(decide(&r, 0).lane, CP_LC_LEFT);
    r.lanes[CP_LC_LEFT].mobil = worth(0.8);
    assert_int_equal(decide(&r, 0).lane, CP_LC_LEFT);
}

/* lc.platoon_bonus_mps2 (spec 5.3's alternative f(.)): a small incentive plus c_S times the
** connected run passes delta_a_th for a connected leader only; it never overrides safety. */
static void test_platoon_bonus(void **state) {
    (void)state;
    road r;
    cp_lc_params p = cp_lc_defaults();
    cp_lc_state st;
    assert_true(p.platoon_bonus_mps2 == 0.0);
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "11", worth(0.05),
         CP_VERDICT_UNCONNECTED, "1111", worth(0.05));
    cp_lc_init(&st);
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 0).lane, CP_LC_CURRENT);
    p.platoon_bonus_mps2 = 0.1;
    cp_lc_init(&st);
    cp_lc_decision d = cp_lc_decide(&p, &st, r.lanes, 0);
    assert_int_equal(d.lane, CP_LC_LEFT);
    assert_near(d.lanes[CP_LC_LEFT].mobil.incentive_mps2, 0.05 + 0.1 * 2, 1e-12);
    assert_int_equal(d.lanes[CP_LC_LEFT].mobil.incentive_ok, 1);
    /* not for an unconnected leader */
    assert_near(d.lanes[CP_LC_RIGHT].mobil.incentive_mps2, 0.05, 1e-12);
    assert_int_equal(d.lanes[CP_LC_RIGHT].mobil.incentive_ok, 0);
    /* a bonus too small still leaves it below delta_a_th = 0.1: 0.05 + 0.02 * 2 */
    p.platoon_bonus_mps2 = 0.02;
    cp_lc_init(&st);
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 0).lane, CP_LC_CURRENT);
    /* never past safety */
    p.platoon_bonus_mps2 = 5.0;
    r.lanes[CP_LC_LEFT].mobil = unsafe();
    cp_lc_init(&st);
    d = cp_lc_decide(&p, &st, r.lanes, 0);
    assert_int_equal(d.lanes[CP_LC_LEFT].mobil.change, 0);
    assert_int_equal(d.lane, CP_LC_CURRENT);
}

/* A lane that does not exist is never chosen. */
static void test_missing_lane(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "11111", worth(3.0),
         CP_VERDICT_CONNECTED, "1", worth(0.5));
    r.lanes[CP_LC_LEFT].exists = 0;
    cp_lc_decision d = decide(&r, 0);
    assert_int_equal(d.lanes[CP_LC_LEFT].score, CP_LC_NONE);
    assert_int_equal(d.lane, CP_LC_RIGHT);
    r.lanes[CP_LC_RIGHT].exists = 0;
    assert_int_equal(decide(&r, 0).lane, CP_LC_CURRENT);
}

/* At most one change per min_interval_s (and none before a manoeuvre has finished). */
static void test_min_interval(void **state) {
    (void)state;
    road r;
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "11", worth(1.0),
         CP_VERDICT_UNKNOWN, "", worth(0));
    cp_lc_params p = cp_lc_defaults();
    assert_near(p.min_interval_s, 3.0, 0);
    assert_int_equal(cp_lc_check(&p, NULL), CP_OK);
    cp_lc_state st;
    cp_lc_init(&st);
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 10.0).lane, CP_LC_LEFT);
    assert_near(st.last_change_s, 10.0, 0);
    cp_lc_decision d = cp_lc_decide(&p, &st, r.lanes, 12.9);
    assert_int_equal(d.lane, CP_LC_CURRENT);
    assert_int_equal(d.held, 1);
    assert_int_equal(d.lanes[CP_LC_LEFT].score, 2); /* still scored, only held */
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 13.0).lane, CP_LC_LEFT);
    assert_near(st.last_change_s, 13.0, 0);
    /* a 5 s manoeuvre holds longer than the 3 s interval */
    p.duration_s = 5.0;
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 17.9).lane, CP_LC_CURRENT);
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 18.0).lane, CP_LC_LEFT);
    /* a held step does not restart the clock */
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 20.0).held, 1);
    assert_int_equal(cp_lc_decide(&p, &st, r.lanes, 23.0).lane, CP_LC_LEFT);
    p.min_interval_s = -1;
    assert_int_equal(cp_lc_check(&p, NULL), CP_EINVAL);
}

/* Brute force: nearest ahead (pos > q) and nearest at or behind (pos <= q, not self), in
** the sorted order (ties by id). */
static cp_nb_hit brute(const cp_nb_entry *e, int n, int lane, double q, int self) {
    cp_nb_hit h = {-1, -1, 0};
    for (int j = 0; j < n; j++) {
        if (e[j].lane != lane || j == self) {
            continue;
        }
        if (e[j].pos_m > q) {
            h.n_ahead++;
            if (h.leader < 0 || e[j].pos_m < e[h.leader].pos_m) {
                h.leader = j;
            }
        } else if (h.follower < 0 || e[j].pos_m >= e[h.follower].pos_m) {
            h.follower = j;
        }
    }
    return h;
}

/* cp_nb_sort_nearly gives cp_nb_sort's table: from last tick's order with a few vehicles
** moved (the insertion sort), and from a shuffled table (its hand-over). */
static void test_sort_nearly(void **state) {
    (void)state;
    enum { MAXN = 600 };
    static cp_nb_entry a[MAXN], b[MAXN];
    cp_rng rng;
    cp_rng_seed(&rng, 23, cp_rng_stream(CP_RNG_TEST, 2));
    for (int trial = 0; trial < 300; trial++) {
        int n = (int)(cp_rng_u01(&rng) * MAXN);
        int coarse = trial % 4 == 0; /* ties broken by id */
        for (int i = 0; i < n; i++) {
            a[i].lane = (int)(cp_rng_u01(&rng) * 4);
            a[i].pos_m = cp_rng_uniform(&rng, 0, coarse ? 40 : 3000);
            if (coarse) {
                a[i].pos_m = floor(a[i].pos_m);
            }
            a[i].id = i;
            a[i].length_m = 5;
        }
        cp_nb_sort(a, (size_t)n);
        /* the next tick: everyone moves on a little, some change lanes or are new */
        int kind = trial % 3; /* 0: small moves, 1: lane changes, 2: shuffled */
        for (int i = 0; i < n; i++) {
            a[i].pos_m += cp_rng_uniform(&rng, 0, kind == 0 ? 3.0 : 1.0);
            if (kind == 1 && cp_rng_u01(&rng) < 0.05) {
                a[i].lane = (int)(cp_rng_u01(&rng) * 4);
            }
        }
        for (int i = 0; kind == 2 && i + 1 < n; i++) {
            int j = i + (int)(cp_rng_u01(&rng) * (n - i));
            cp_nb_entry t = a[i];
            a[i] = a[j];
            a[j] = t;
        }
        memcpy(b, a, (size_t)n * sizeof *a);
        cp_nb_sort(a, (size_t)n);
        cp_nb_sort_nearly(b, (size_t)n);
        assert_memory_equal(a, b, (size_t)n * sizeof *a);
    }
}

/* cp_nb_build: the table of the ids fill() takes, as cp_nb_sort makes it, tick after tick
** while vehicles move, leave and come (in last tick's order, then the newcomers). */
typedef struct build_world {
    int present[300];
    double pos[300];
    int lane[300];
} build_world;

static int build_fill(void *ctx, int id, cp_nb_entry *e) {
    const build_world *w = ctx;
    if (!w->present[id]) {
        return 0;
    }
    memset(e, 0, sizeof *e);
    e->lane = w->lane[id];
    e->pos_m = w->pos[id];
    e->length_m = 5;
    return 1;
}

static void test_nb_build(void **state) {
    (void)state;
    static build_world w;
    static cp_nb_entry got[300], want[300];
    cp_nb_order o;
    assert_int_equal(cp_nb_order_init(&o, 300), CP_OK);
    cp_rng rng;
    cp_rng_seed(&rng, 29, cp_rng_stream(CP_RNG_TEST, 3));
    for (int tick = 0; tick < 200; tick++) {
        int n_ids = tick < 100 ? 150 + tick : 300; /* ids appear over time */
        for (int i = 0; i < n_ids; i++) {
            if (cp_rng_u01(&rng) < 0.03) {
                w.present[i] = !w.present[i];
                w.lane[i] = (int)(cp_rng_u01(&rng) * 3);
            }
            w.pos[i] += cp_rng_uniform(&rng, 0, 2.0);
        }
        size_t n = cp_nb_build(&o, got, n_ids, build_fill, &w), m = 0;
        for (int i = 0; i < n_ids; i++) {
            if (build_fill(&w, i, &want[m])) {
                want[m++].id = i;
            }
        }
        cp_nb_sort(want, m);
        assert_int_equal(n, m);
        assert_memory_equal(got, want, n * sizeof *got);
    }
    cp_nb_order_free(&o);
    cp_nb_order_free(&o); /* a zeroed one is fine */
}

static void test_neighbour_finder(void **state) {
    (void)state;
    enum { MAXN = 400 };
    static cp_nb_entry e[MAXN];
    cp_rng rng;
    cp_rng_seed(&rng, 17, cp_rng_stream(CP_RNG_TEST, 1));
    long queries = 0, with_leader = 0, with_follower = 0;
    for (int trial = 0; trial < 200; trial++) {
        int n = (int)(cp_rng_u01(&rng) * MAXN);
        int lanes = 1 + (int)(cp_rng_u01(&rng) * 5);
        int coarse = trial % 3 == 0; /* whole-metre positions: ties happen */
        for (int i = 0; i < n; i++) {
            e[i].lane = (int)(cp_rng_u01(&rng) * lanes);
            e[i].pos_m = cp_rng_uniform(&rng, 0, coarse ? 60 : 2000);
            if (coarse) {
                e[i].pos_m = floor(e[i].pos_m);
            }
            e[i].id = i;
            e[i].length_m = 5;
        }
        cp_nb_sort(e, (size_t)n);
        for (int i = 1; i < n; i++) {
            assert_true(e[i - 1].lane < e[i].lane ||
                        (e[i - 1].lane == e[i].lane && e[i - 1].pos_m <= e[i].pos_m));
        }
        for (int i = 0; i < n; i++) {
            for (int l = e[i].lane - 1; l <= e[i].lane + 1; l++) {
                int self = l == e[i].lane ? i : -1;
                cp_nb_hit got = cp_nb_find(e, (size_t)n, l, e[i].pos_m, self);
                cp_nb_hit want = brute(e, n, l, e[i].pos_m, self);
                assert_int_equal(got.leader, want.leader);
                assert_int_equal(got.follower, want.follower);
                assert_int_equal(got.n_ahead, want.n_ahead);
                queries++;
                with_leader += got.leader >= 0;
                with_follower += got.follower >= 0;
            }
        }
        /* arbitrary query positions, off any vehicle */
        for (int k = 0; k < 20; k++) {
            int l = (int)(cp_rng_u01(&rng) * lanes);
            double q = cp_rng_uniform(&rng, -10, 2010);
            cp_nb_hit got = cp_nb_find(e, (size_t)n, l, q, -1);
            cp_nb_hit want = brute(e, n, l, q, -1);
            assert_int_equal(got.leader, want.leader);
            assert_int_equal(got.follower, want.follower);
            assert_int_equal(got.n_ahead, want.n_ahead);
        }
    }
    /* the random sets exercised both found and not-found cases */
    assert_true(queries > 10000);
    assert_true(with_leader > queries / 4 && with_leader < queries);
    assert_true(with_follower > queries / 4 && with_follower < queries);
}

/* The table-driven path end to end: a CAVu-LC ego in the middle of three lanes. */
static void test_from_table(void **state) {
    (void)state;
    cp_nb_entry e[] = {
        /* lane, pos, v, length, connected, automated, id */
        {1, 100, 20, 5, 1, 1, 0}, /* ego (CAVu-LC) */
        {1, 125, 18, 5, 0, 0, 1}, /* its THV leader, gap 20 */
        {1, 60, 20, 5, 0, 0, 2},  /* its follower */
        {2, 160, 22, 5, 1, 1, 3}, /* left: a CAV, gap 55 */
        {2, 200, 22, 5, 1, 0, 4}, /* then a CHV */
        {2, 240, 22, 5, 0, 0, 5}, /* then a THV */
        {2, 40, 20, 5, 0, 0, 6},  /* left follower, gap 55 */
    };
    size_t n = sizeof e / sizeof e[0];
    cp_nb_sort(e, n);
    int self = -1;
    for (size_t i = 0; i < n; i++) {
        if (e[i].id == 0) {
            self = (int)i;
        }
    }
    assert_true(self >= 0);
    cp_mobil_scene sc;
    cp_nb_mobil_scene(&sc, e, n, self, 2);
    assert_near(sc.lead.pos_m, 125, 0);
    assert_near(sc.old_follow.pos_m, 60, 0);
    assert_near(sc.new_lead.pos_m, 160, 0);
    assert_near(sc.new_follow.pos_m, 40, 0);

    cp_idm_params h = cp_idm_defaults();
    cp_mobil_idm m = cp_mobil_idm_make(&h, 1.5, 1.2);
    cp_lc_lane lanes[3];
    cp_lc_lane_fill(&lanes[CP_LC_CURRENT], e, n, self, 1, 3, CP_VERDICT_UNCONNECTED,
                    cp_mobil_idm_cf, &m);
    cp_lc_lane_fill(&lanes[CP_LC_LEFT], e, n, self, 2, 3, CP_VERDICT_CONNECTED,
                    cp_mobil_idm_cf, &m);
    cp_lc_lane_fill(&lanes[CP_LC_RIGHT], e, n, self, 0, 3, CP_VERDICT_UNKNOWN,
                    cp_mobil_idm_cf, &m);
    assert_int_equal(lanes[CP_LC_CURRENT].n_ahead, 1);
    assert_int_equal(lanes[CP_LC_LEFT].n_ahead, 3);
    assert_int_equal(lanes[CP_LC_LEFT].ahead[0].id, 3);
    assert_near(lanes[CP_LC_LEFT].mobil.gap_new_lead_m, 55, 1e-12);
    assert_near(lanes[CP_LC_LEFT].mobil.gap_new_follow_m, 55, 1e-12);
    assert_int_equal(lanes[CP_LC_RIGHT].exists, 1);
    assert_int_equal(lanes[CP_LC_RIGHT].n_ahead, 0);
    cp_lc_params p = cp_lc_defaults();
    cp_lc_state st;
    cp_lc_init(&st);
    cp_lc_decision d = cp_lc_decide(&p, &st, lanes, 0);
    assert_int_equal(d.lanes[CP_LC_LEFT].platoon_size, 2);
    assert_int_equal(d.lanes[CP_LC_RIGHT].score, CP_LC_NONE);
    assert_int_equal(d.lane, CP_LC_LEFT);
    /* on the top lane there is no left lane */
    cp_lc_lane_fill(&lanes[CP_LC_LEFT], e, n, self, 3, 2, CP_VERDICT_CONNECTED,
                    cp_mobil_idm_cf, &m);
    assert_int_equal(lanes[CP_LC_LEFT].exists, 0);
}

/* The [lc] config defaults are the module's, and --set reaches them. */
static void test_config_section(void **state) {
    (void)state;
    cp_config c;
    cp_config_defaults(&c);
    cp_lc_params d = cp_lc_defaults();
    assert_near(c.lc.mobil.p, d.mobil.p, 0);
    assert_near(c.lc.mobil.b_safe_mps2, d.mobil.b_safe_mps2, 0);
    assert_near(c.lc.mobil.delta_a_th_mps2, d.mobil.delta_a_th_mps2, 0);
    assert_near(c.lc.min_interval_s, d.min_interval_s, 0);
    assert_near(c.lc.duration_s, 0, 0);
    cp_diag dg;
    assert_int_equal(cp_config_set(&c, "lc.delta_a_th_mps2=-0.2", &dg), CP_OK);
    assert_near(c.lc.mobil.delta_a_th_mps2, -0.2, 0);
    assert_int_not_equal(cp_config_set(&c, "lc.p=1.5", &dg), CP_OK);
    assert_int_equal(cp_lc_check(&c.lc, NULL), CP_OK);
}

/* Issue 16: the criterion named for a lane not taken, in the documented order. */
static void test_why_not(void **state) {
    (void)state;
    road r;
    cp_lc_params p = cp_lc_defaults();
    cp_lc_state st;
    /* behind a CONNECTED leader nothing counts; a missing lane never does */
    make(&r, CP_VERDICT_CONNECTED, "1", CP_VERDICT_CONNECTED, "1", worth(3.0),
         CP_VERDICT_CONNECTED, "1", worth(3.0));
    r.lanes[CP_LC_RIGHT].exists = 0;
    cp_lc_decision d = decide(&r, 10.0);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_LEFT), CP_LC_WHY_NA);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_NA);
    /* no vehicle ahead; one out of radar range; one not classified yet; one unconnected */
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_UNKNOWN, "", worth(3.0),
         CP_VERDICT_UNKNOWN, "1", worth(3.0));
    d = decide(&r, 10.0);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_LEFT), CP_LC_WHY_NO_LEADER);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_NO_LEADER);
    r.lanes[CP_LC_RIGHT].leader_sensed = 1;
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_UNIDENTIFIED);
    r.lanes[CP_LC_RIGHT].leader_verdict = CP_VERDICT_UNCONNECTED;
    d = decide(&r, 10.0);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_UNCONNECTED);
    /* an unclassified current leader counts as 0: its lanes count */
    cp_mobil_accels g = worth(3.0);
    g.gap_new_follow_m = -0.5;
    make(&r, CP_VERDICT_UNKNOWN, "1", CP_VERDICT_CONNECTED, "1", g, CP_VERDICT_CONNECTED,
         "1", unsafe());
    d = decide(&r, 10.0);
    assert_int_equal(d.lane, CP_LC_CURRENT);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_LEFT), CP_LC_WHY_GAP);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_SAFETY);
    /* not worth it, and the other side scored higher */
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "1", worth(0.05),
         CP_VERDICT_CONNECTED, "1", worth(1.0));
    d = decide(&r, 10.0);
    assert_int_equal(d.lane, CP_LC_RIGHT);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_LEFT), CP_LC_WHY_INCENTIVE);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_REQUESTED);
    make(&r, CP_VERDICT_UNCONNECTED, "0", CP_VERDICT_CONNECTED, "1", worth(1.0),
         CP_VERDICT_CONNECTED, "11", worth(0.5));
    d = decide(&r, 10.0);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_LEFT), CP_LC_WHY_OTHER_LANE);
    /* a request not carried out: SUMO refused it; once seen carried out: the interval */
    cp_lc_init(&st);
    d = cp_lc_decide(&p, &st, r.lanes, 10.0);
    assert_int_equal(d.lane, CP_LC_RIGHT);
    cp_lc_observe(&st, 0);
    d = cp_lc_decide(&p, &st, r.lanes, 10.1);
    assert_int_equal(d.lane, CP_LC_CURRENT);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_SUMO);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_LEFT), CP_LC_WHY_OTHER_LANE);
    cp_lc_observe(&st, 1);
    d = cp_lc_decide(&p, &st, r.lanes, 10.2);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_INTERVAL);
    d = cp_lc_decide(&p, &st, r.lanes, 13.0);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_REQUESTED);
    /* a 2 s manoeuvre under way is the interval, not SUMO; after it, SUMO */
    p.duration_s = 2.0;
    cp_lc_observe(&st, 0);
    d = cp_lc_decide(&p, &st, r.lanes, 14.0);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_INTERVAL);
    d = cp_lc_decide(&p, &st, r.lanes, 15.5);
    assert_int_equal(cp_lc_why_not(&d, r.lanes, CP_LC_RIGHT), CP_LC_WHY_SUMO);
    for (int w = 0; w < CP_LC_WHY_COUNT; w++) {
        assert_non_null(cp_lc_why_names[w]);
    }
    assert_string_equal(cp_lc_why_names[CP_LC_WHY_SUMO], "sumo_refused");
}

/* Issue 16: the gap-alignment law (x*, fit, clamps) and the V2V yield law. */
static void test_align(void **state) {
    (void)state;
    cp_lc_params p = cp_lc_defaults();
    assert_int_equal(p.strategy, CP_LC_STRATEGY_PAPER);
    assert_string_equal(cp_lc_strategy_names[CP_LC_STRATEGY_COOPERATIVE], "cooperative");
    double x;
    int fits;
    /* no target: no ceiling */
    cp_lc_gap g = {.ego_pos_m = 100, .ego_v_mps = 20, .ego_length_m = 5};
    assert_near(cp_lc_align_accel(&p, &g, &x, &fits), p.align_accel_mps2, 0);
    assert_int_equal(fits, 0);
    /* target rear at 195, follower front at 100: room [100 + 20 + 2 + 5, 195 - 30] =
    ** [127, 165], x* = 146; all at 20 m/s: a = 0.1 (146 - 100) = 4.6, clamped to 1 */
    g.has_target = 1;
    g.target_pos_m = 200;
    g.target_v_mps = 20;
    g.target_length_m = 5;
    g.has_follower = 1;
    g.follower_pos_m = 100;
    g.follower_v_mps = 20;
    g.need_follow_m = 20;
    g.need_lead_m = 30;
    assert_near(cp_lc_align_accel(&p, &g, &x, &fits), 1.0, 1e-12);
    assert_near(x, 146, 1e-9);
    assert_int_equal(fits, 1);
    /* the ego just ahead of x*, slower than the gap: a = 0.1 (-2) + 0.6 (1) = 0.4 */
    g.ego_pos_m = 148;
    g.ego_v_mps = 19;
    g.follower_v_mps = 21;
    g.target_v_mps = 19;
    assert_near(cp_lc_align_accel(&p, &g, &x, &fits), 0.1 * -2 + 0.6 * 1, 1e-12);
    /* far ahead of the gap: braking, clamped to the comfort limit */
    g.ego_pos_m = 260;
    assert_near(cp_lc_align_accel(&p, &g, &x, &fits), -p.align_decel_mps2, 1e-12);
    /* a gap too short for the ego: it does not fit, x* is still its middle */
    g.need_follow_m = 60;
    cp_lc_align_accel(&p, &g, &x, &fits);
    assert_int_equal(fits, 0);
    assert_near(x, 0.5 * (100 + 60 + 2 + 5 + 165), 1e-9);
    /* an infinite need counts as 1 km; a need ahead below the margin keeps the margin */
    g.need_follow_m = INFINITY;
    g.need_lead_m = 0.5;
    cp_lc_align_accel(&p, &g, &x, &fits);
    assert_near(x, 0.5 * (100 + 1000 + 2 + 5 + 193), 1e-9);
    /* no follower: just behind the target's rear with the wanted gap */
    g.has_follower = 0;
    g.need_lead_m = 30;
    g.ego_pos_m = 150;
    cp_lc_align_accel(&p, &g, &x, &fits);
    assert_near(x, 165, 1e-9);
    assert_int_equal(fits, 1);
    /* yield: a follower at 20 m of an ego that needs 25 (+2) brakes, clamped */
    assert_near(cp_lc_yield_accel(&p, 20, 25, 20, 20), 0.1 * (20 - 27), 1e-12);
    assert_near(cp_lc_yield_accel(&p, -5, 25, 22, 20), -p.align_decel_mps2, 1e-12);
    assert_near(cp_lc_yield_accel(&p, 80, 25, 20, 20), p.align_accel_mps2, 1e-12);
    /* the ranges */
    assert_int_equal(cp_lc_check(&p, NULL), CP_OK);
    p.align_decel_mps2 = 0;
    assert_int_equal(cp_lc_check(&p, NULL), CP_EINVAL);
    p = cp_lc_defaults();
    p.strategy = 3;
    assert_int_equal(cp_lc_check(&p, NULL), CP_EINVAL);
    p = cp_lc_defaults();
    p.align_margin_m = 51;
    assert_int_equal(cp_lc_check(&p, NULL), CP_EINVAL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_platoon_size),
        cmocka_unit_test(test_no_change_behind_connected),
        cmocka_unit_test(test_longer_run_wins),
        cmocka_unit_test(test_prospective_leader_verdict),
        cmocka_unit_test(test_unsafe_gap),
        cmocka_unit_test(test_platoon_bonus), cmocka_unit_test(test_ties),
        cmocka_unit_test(test_missing_lane),
        cmocka_unit_test(test_min_interval),
        cmocka_unit_test(test_neighbour_finder),
        cmocka_unit_test(test_from_table),
        cmocka_unit_test(test_config_section),
        cmocka_unit_test(test_why_not),
        cmocka_unit_test(test_align),
        cmocka_unit_test(test_sort_nearly),
        cmocka_unit_test(test_nb_build),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
