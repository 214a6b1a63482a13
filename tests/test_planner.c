/* test_planner.c: spec 4 mode choice, equilibrium, bumpless entry and V2V fallback. */
#include "test_util.h"

#include "planner.h"
#include "v2v.h"

#define DT 0.1
#define U CP_VERDICT_UNKNOWN
#define C CP_VERDICT_CONNECTED
#define N CP_VERDICT_UNCONNECTED

static cp_planner_state fresh(void) {
    cp_acc_params acc = cp_acc_defaults();
    cp_pt_params pt = cp_pt_defaults();
    cp_caccu_params cu = cp_caccu_defaults();
    cp_planner_state st;
    cp_planner_init(&st, &acc, &pt, &cu, DT);
    return st;
}

/* The choice table, written out by hand from spec 4 for every functionality. */
static void test_choice_table(void **state) {
    (void)state;
    struct {
        cp_functionality f;
        cp_verdict pred;
        int pf;
        cp_verdict pred2;
        int p2f;
        cp_ctrl expect;
    } rows[] = {
        /* AV: always ACC */
        {CP_FUNC_AV, C, 1, C, 1, CP_CTRL_ACC},
        {CP_FUNC_AV, N, 1, C, 1, CP_CTRL_ACC},
        {CP_FUNC_AV, U, 0, U, 0, CP_CTRL_ACC},
        /* CAV: CACC with a connected, fresh leader; never CACCu */
        {CP_FUNC_CAV, C, 1, U, 0, CP_CTRL_CACC},
        {CP_FUNC_CAV, C, 1, C, 1, CP_CTRL_CACC},
        {CP_FUNC_CAV, C, 0, C, 1, CP_CTRL_ACC},
        {CP_FUNC_CAV, N, 1, C, 1, CP_CTRL_ACC},
        {CP_FUNC_CAV, U, 1, C, 1, CP_CTRL_ACC},
        /* CAVu and CAVu-LC: CACC first, then CACCu behind an UNCONNECTED leader */
        {CP_FUNC_CAVU, C, 1, C, 1, CP_CTRL_CACC},
        {CP_FUNC_CAVU, C, 1, N, 0, CP_CTRL_CACC},
        {CP_FUNC_CAVU, N, 0, C, 1, CP_CTRL_CACCU},
        {CP_FUNC_CAVU, N, 0, C, 0, CP_CTRL_ACC},    /* second's message stale */
        {CP_FUNC_CAVU, U, 0, C, 1, CP_CTRL_ACC},    /* leader not yet classified */
        {CP_FUNC_CAVU, C, 0, C, 1, CP_CTRL_ACC},    /* connected leader, stale message */
        {CP_FUNC_CAVU, N, 0, U, 1, CP_CTRL_ACC},
        {CP_FUNC_CAVU, N, 0, N, 1, CP_CTRL_ACC},
        {CP_FUNC_CAVU_LC, C, 1, U, 0, CP_CTRL_CACC},
        {CP_FUNC_CAVU_LC, N, 1, C, 1, CP_CTRL_CACCU},
        {CP_FUNC_CAVU_LC, U, 1, C, 1, CP_CTRL_ACC},
        {CP_FUNC_CAVU_LC, N, 1, C, 0, CP_CTRL_ACC},
        {CP_FUNC_CAVU_LC, U, 0, U, 0, CP_CTRL_ACC},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        cp_planner_links l = {rows[i].pred, rows[i].pf, rows[i].pred2, rows[i].p2f};
        if (cp_planner_choose(rows[i].f, &l) != rows[i].expect) {
            fail_msg("row %zu: got %s, expected %s", i,
                     cp_ctrl_names[cp_planner_choose(rows[i].f, &l)],
                     cp_ctrl_names[rows[i].expect]);
        }
    }
}

/* Zero command at r + T_h v, matched speeds, zero accelerations, for every planner. */
static void test_equilibrium_every_mode(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_ctrl modes[] = {CP_CTRL_ACC, CP_CTRL_CACC, CP_CTRL_CACCU};
    for (int m = 0; m < 3; m++) {
        for (double v = 0.0; v <= 24.0; v += 6.0) {
            cp_planner_state st = fresh();
            cp_planner_input in = {.leader = {1, 2.0 + 1.2 * v, 0.0}, .v_mps = v};
            for (int k = 0; k < 30; k++) {
                cp_planner_out out;
                cp_planner_command(&st, &acc, modes[m], &in, &out);
                assert_int_equal(out.mode, modes[m]);
                assert_near(out.u_mps2, 0.0, 1e-12);
                assert_near(out.ff_mps2, 0.0, 1e-12);
            }
        }
    }
}

/* ACC -> CACC -> CACCu -> ACC at equilibrium: the command never moves. */
static void test_switch_at_equilibrium(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_planner_state st = fresh();
    cp_planner_input in = {.leader = {1, 26.0, 0.0}, .v_mps = 20.0};
    cp_ctrl seq[] = {CP_CTRL_ACC, CP_CTRL_CACC, CP_CTRL_CACC, CP_CTRL_CACCU, CP_CTRL_ACC};
    int entered[] = {0, 1, 0, 1, 1};
    for (int k = 0; k < 5; k++) {
        cp_planner_out out;
        cp_planner_command(&st, &acc, seq[k], &in, &out);
        assert_int_equal(out.entered, entered[k]);
        assert_near(out.u_mps2, 0.0, 1e-12);
    }
}

/* Entering at steady state with a nonzero acceleration: the first command after entry is
** the one a filter that had run for a long time on the same input would give (no start-up
** transient), and the commands after it are continuous (constant). */
static void test_entry_has_no_transient(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    double a = -1.5;
    /* a gap 1 m short, closing at 0.2 m/s, ego braking at a */
    cp_planner_input in = {.leader = {1, 25.0, -0.2}, .v_mps = 20.0, .a_mps2 = a,
                           .a_pred_mps2 = a, .a_pred2_mps2 = a};
    double fb = 0.3 * (-1.0) + 0.7 * (-0.2 - 1.2 * a);
    cp_ctrl modes[] = {CP_CTRL_CACC, CP_CTRL_CACCU};
    for (int m = 0; m < 2; m++) {
        cp_planner_state st = fresh(), warm = fresh();
        cp_planner_out out, ref;
        /* the warm planner has run in this mode for 100 s on the same input */
        for (int k = 0; k < 1000; k++) {
            cp_planner_command(&warm, &acc, modes[m], &in, &ref);
        }
        cp_planner_command(&st, &acc, CP_CTRL_ACC, &in, &out);
        assert_near(out.u_mps2, fb, 1e-12);
        for (int k = 0; k < 20; k++) {
            cp_planner_command(&st, &acc, modes[m], &in, &out);
            cp_planner_command(&warm, &acc, modes[m], &in, &ref);
            assert_int_equal(out.entered, k == 0);
            assert_near(out.u_mps2, ref.u_mps2, 1e-9);
            assert_near(out.u_mps2, fb + a, 1e-9);
            assert_near(out.ff_mps2, a, 1e-9);
        }
    }
}

/* CACC -> CACCu in a uniformly accelerating string (the predecessor is reclassified, the
** second predecessor is connected and accelerates like everyone): the command is
** continuous across the switch. */
static void test_cacc_to_caccu_continuous(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    double a = 0.8;
    cp_planner_input in = {.leader = {1, 26.0, 1.2 * a}, .v_mps = 20.0, .a_mps2 = a,
                           .a_pred_mps2 = a, .a_pred2_mps2 = a};
    cp_planner_state st = fresh();
    cp_planner_out before, after;
    for (int k = 0; k < 50; k++) {
        cp_planner_command(&st, &acc, CP_CTRL_CACC, &in, &before);
    }
    cp_planner_command(&st, &acc, CP_CTRL_CACCU, &in, &after);
    assert_int_equal(after.entered, 1);
    assert_near(after.u_mps2, before.u_mps2, 1e-12);
    assert_near(after.u_mps2, a, 1e-9); /* feedback 0: e = 0 and de/dt = 1.2 a - 1.2 a */
}

/* The planner gives the same commands as the module-level command functions. */
static void test_matches_modules(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_pt_params pt = cp_pt_defaults();
    cp_caccu_params cu = cp_caccu_defaults();
    cp_planner_state st = fresh();
    cp_cacc_state cacc;
    cp_caccu_state caccu;
    cp_cacc_init(&cacc, &acc, &pt, DT);
    cp_caccu_init(&caccu, &cu, &acc, &pt, DT);
    for (int k = 0; k < 200; k++) {
        double t = k * DT;
        cp_planner_input in = {.leader = {1, 26.0 + sin(t), 0.5 * cos(t)}, .v_mps = 20.0,
                               .a_mps2 = 0.3 * sin(0.7 * t), .a_pred_mps2 = sin(0.5 * t),
                               .a_pred2_mps2 = cos(0.3 * t)};
        cp_ctrl m = k < 100 ? CP_CTRL_CACC : CP_CTRL_CACCU;
        if (k == 0) {
            cp_cacc_enter(&cacc, in.a_pred_mps2);
        }
        if (k == 100) {
            cp_caccu_enter(&caccu, in.a_pred2_mps2);
        }
        double expect = m == CP_CTRL_CACC
                            ? cp_cacc_command(&acc, &cacc, &in.leader, in.v_mps, in.a_mps2,
                                              in.a_pred_mps2)
                            : cp_caccu_command(&acc, &caccu, &in.leader, in.v_mps, in.a_mps2,
                                               in.a_pred2_mps2);
        cp_planner_out out;
        cp_planner_command(&st, &acc, m, &in, &out);
        assert_near(out.u_mps2, expect, 1e-12);
    }
}

/* A lost or stale message makes the choice ACC, and the ACC command is cp_acc_command. */
static void test_lost_and_stale_fall_back(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_v2v_params lossy = cp_v2v_defaults(), late = cp_v2v_defaults();
    lossy.loss_prob = 1.0;
    late.latency_steps = 4; /* 0.4 s old > max_age_s 0.3 */
    cp_v2v_channel ch_lossy, ch_late;
    cp_v2v_channel_init(&ch_lossy, &lossy, 1, 77, DT);
    cp_v2v_channel_init(&ch_late, &late, 1, 77, DT);
    cp_planner_state st = fresh();
    for (int k = 0; k < 30; k++) {
        double t = k * DT;
        cp_v2v_send(&ch_lossy, &lossy, t, 0.0, 0.0, 20.0, -2.0, NULL);
        cp_v2v_send(&ch_late, &late, t, 0.0, 0.0, 20.0, -2.0, NULL);
        cp_planner_links l1 = {C, cp_v2v_receive_fresh(&ch_lossy, &lossy, t, NULL), U, 0};
        cp_planner_links l2 = {C, cp_v2v_receive_fresh(&ch_late, &late, t, NULL), U, 0};
        cp_planner_links l3 = {N, 0, C, cp_v2v_receive_fresh(&ch_late, &late, t, NULL)};
        assert_int_equal(cp_planner_choose(CP_FUNC_CAV, &l1), CP_CTRL_ACC);
        assert_int_equal(cp_planner_choose(CP_FUNC_CAVU, &l2), CP_CTRL_ACC);
        assert_int_equal(cp_planner_choose(CP_FUNC_CAVU_LC, &l3), CP_CTRL_ACC);
        cp_planner_input in = {.leader = {1, 24.0, -0.5}, .v_mps = 20.0, .a_mps2 = -1.0,
                               .a_pred_mps2 = -2.0};
        cp_planner_out out;
        cp_planner_command(&st, &acc, cp_planner_choose(CP_FUNC_CAV, &l1), &in, &out);
        assert_int_equal(out.mode, CP_CTRL_ACC);
        assert_near(out.u_mps2, cp_acc_command(&acc, &in.leader, 20.0, -1.0), 1e-12);
        assert_near(out.ff_mps2, 0.0, 0.0);
    }
    /* with a fresh message (latency 3 = 0.3 s) the same links give CACC */
    cp_v2v_params ok = cp_v2v_defaults();
    ok.latency_steps = 3;
    cp_v2v_channel ch_ok;
    cp_v2v_channel_init(&ch_ok, &ok, 1, 77, DT);
    for (int k = 0; k < 5; k++) {
        cp_v2v_send(&ch_ok, &ok, k * DT, 0.0, 0.0, 20.0, -2.0, NULL);
    }
    cp_planner_links l = {C, cp_v2v_receive_fresh(&ch_ok, &ok, 0.4, NULL), U, 0};
    assert_int_equal(cp_planner_choose(CP_FUNC_CAV, &l), CP_CTRL_CACC);
}

/* No leader in radar range: ACC (cruise), whatever was asked. */
static void test_no_leader(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_planner_state st = fresh();
    cp_planner_input in = {.leader = {.found = 0}, .v_mps = 15.0, .a_pred_mps2 = 3.0};
    cp_planner_out out;
    cp_planner_command(&st, &acc, CP_CTRL_CACC, &in, &out);
    assert_int_equal(out.mode, CP_CTRL_ACC);
    assert_near(out.u_mps2, 0.4 * (25.0 - 15.0), 1e-12);
}

/* Far behind a connected leader: feedback + feed-forward 0.3 * 20 + 1 = 7 m/s^2 is capped by
** the cruise law 0.4 * (25 - 20) = 2 m/s^2 in every mode, as in cp_acc_command. */
static void test_cruise_cap(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_ctrl modes[] = {CP_CTRL_ACC, CP_CTRL_CACC, CP_CTRL_CACCU};
    for (int m = 0; m < 3; m++) {
        cp_planner_state st = fresh();
        cp_planner_input in = {.leader = {1, 46.0, 0.0}, .v_mps = 20.0, .a_pred_mps2 = 1.0,
                               .a_pred2_mps2 = 1.0};
        cp_planner_out out;
        cp_planner_command(&st, &acc, modes[m], &in, &out);
        assert_near(out.u_mps2, 2.0, 1e-12);
        assert_near(out.ff_mps2, m == 0 ? 0.0 : 1.0, 1e-12);
    }
}

/* After a retarget, CACC restarts its filter from the new predecessor's acceleration. */
static void test_retarget(void **state) {
    (void)state;
    cp_acc_params acc = cp_acc_defaults();
    cp_planner_state st = fresh();
    cp_planner_input in = {.leader = {1, 26.0, 0.0}, .v_mps = 20.0, .a_pred_mps2 = 0.0};
    cp_planner_out out;
    for (int k = 0; k < 10; k++) {
        cp_planner_command(&st, &acc, CP_CTRL_CACC, &in, &out);
    }
    in.a_pred_mps2 = -2.0;  /* a new, braking predecessor */
    cp_planner_retarget(&st);
    cp_planner_command(&st, &acc, CP_CTRL_CACC, &in, &out);
    assert_int_equal(out.entered, 1);
    assert_near(out.ff_mps2, -2.0, 1e-12);
    cp_planner_command(&st, &acc, CP_CTRL_CACC, &in, &out);
    assert_int_equal(out.entered, 0);
    /* without a retarget the filter would still be near 0: f = 0.4167 * (-2) + ... */
    cp_planner_state st2 = fresh();
    in.a_pred_mps2 = 0.0;
    for (int k = 0; k < 10; k++) {
        cp_planner_command(&st2, &acc, CP_CTRL_CACC, &in, &out);
    }
    in.a_pred_mps2 = -2.0;
    cp_planner_command(&st2, &acc, CP_CTRL_CACC, &in, &out);
    assert_near(out.ff_mps2, -2.0 * 0.5 / 1.2, 1e-12);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_choice_table),
        cmocka_unit_test(test_equilibrium_every_mode),
        cmocka_unit_test(test_switch_at_equilibrium),
        cmocka_unit_test(test_entry_has_no_transient),
        cmocka_unit_test(test_cacc_to_caccu_continuous),
        cmocka_unit_test(test_matches_modules),
        cmocka_unit_test(test_lost_and_stale_fall_back),
        cmocka_unit_test(test_no_leader),
        cmocka_unit_test(test_cruise_cap),
        cmocka_unit_test(test_retarget),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
