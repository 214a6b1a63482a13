/*
** test_api.c: the public C API (cavplatoon.h) through libcavplatoon.so alone (this test
** links the shared library, not cp_core, and includes nothing else of ours): NULL handles,
** bad input, buffers too small, and two controllers in one process.
**
** The world the controller sees here is a small kinematic stand-in, not SUMO: every vehicle
** moves at the speed last commanded (humans keep their speed), leaders are the next vehicle
** of the same lane. It only has to be deterministic: the tests compare controllers with
** each other, never with traffic. The real SUMO loop is tests/itest_api_client.sh.
*/
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cavplatoon.h"

#define MAXV 128

static char config_path[4096];

static const char *const sets[] = {"run.duration_s=30", "traffic.vehicles=20",
                                   "cav.functionality=CAVu-LC", "traffic.cav_share=0.5",
                                   "traffic.chv_share=0.2"};
#define NSETS (sizeof sets / sizeof sets[0])

static cp_controller *make(void) {
    cp_controller *c = NULL;
    char msg[1024];
    int rc = cp_controller_create(&c, config_path, sets, NSETS, NULL, msg, sizeof msg);
    if (rc != CP_OK) {
        fail_msg("create: %s", msg);
    }
    return c;
}

/* The stand-in world of one controller. */
typedef struct world {
    cp_vehicle_init fleet[MAXV];
    size_t n;
    cp_vehicle_state st[MAXV];
    int present[MAXV];
    double v_cmd[MAXV];
    int has_cmd[MAXV];
    double t_s;
} world;

static void world_init(cp_controller *c, world *w) {
    memset(w, 0, sizeof *w);
    assert_int_equal(cp_controller_fleet(c, w->fleet, MAXV, &w->n), CP_OK);
    assert_true(w->n > 0);
}

/* Leaders: the nearest vehicle ahead in the same lane (quadratic, the fleet is small). */
static void world_leaders(world *w) {
    for (size_t i = 0; i < w->n; i++) {
        cp_vehicle_state *me = &w->st[i];
        me->has_leader = 0;
        me->leader[0] = '\0';
        me->gap_m = 0.0;
        double best = INFINITY;
        for (size_t j = 0; j < w->n; j++) {
            const cp_vehicle_state *o = &w->st[j];
            if (j == i || !w->present[j] || o->lane_index != me->lane_index ||
                o->lane_pos_m <= me->lane_pos_m) {
                continue;
            }
            double gap = o->lane_pos_m - o->length_m - me->lane_pos_m;
            if (gap < best && gap < 250.0) {
                best = gap;
                me->has_leader = 1;
                snprintf(me->leader, sizeof me->leader, "%s", o->id);
                me->gap_m = gap;
            }
        }
    }
}

/* Fills the compact array of present vehicles. */
static size_t world_present(world *w, cp_vehicle_state *out) {
    size_t k = 0;
    world_leaders(w);
    for (size_t i = 0; i < w->n; i++) {
        if (w->present[i]) {
            out[k++] = w->st[i];
        }
    }
    return k;
}

/* One step of the stand-in: every vehicle at its commanded (or own) speed. */
static void world_move(world *w, double dt) {
    for (size_t i = 0; i < w->n; i++) {
        cp_vehicle_state *s = &w->st[i];
        if (!w->present[i]) {
            continue;
        }
        double v = w->has_cmd[i] ? w->v_cmd[i] : s->v_mps;
        if (v < 0) {
            v = 0;
        }
        s->a_mps2 = (v - s->v_mps) / dt;
        s->v_mps = v;
        s->lane_pos_m += v * dt;
        s->x_m = s->lane_pos_m;
    }
}

static size_t find(const world *w, const char *id) {
    for (size_t i = 0; i < w->n; i++) {
        if (strcmp(w->fleet[i].id, id) == 0) {
            return i;
        }
    }
    fail_msg("command for unknown vehicle %s", id);
    return 0;
}

/* Applies commands to the stand-in (speed and lane; the rest is SUMO's business). */
static void world_apply(world *w, const cp_command *cmd, size_t n) {
    for (size_t k = 0; k < n; k++) {
        size_t i = find(w, cmd[k].id);
        if (cmd[k].flags & CP_CMD_SPEED) {
            assert_true(isfinite(cmd[k].v_mps));
            w->v_cmd[i] = cmd[k].v_mps;
            w->has_cmd[i] = 1;
        }
        if (cmd[k].flags & CP_CMD_LANE) {
            w->st[i].lane_index = cmd[k].lane_index;
            snprintf(w->st[i].lane, sizeof w->st[i].lane, "e_%d", cmd[k].lane_index);
        }
    }
}

/* The first step inserts every fleet vehicle; they depart at t = dt. */
static void world_depart(cp_controller *c, world *w, double dt) {
    w->t_s = dt;
    for (size_t i = 0; i < w->n; i++) {
        const cp_vehicle_init *f = &w->fleet[i];
        cp_vehicle_state *s = &w->st[i];
        snprintf(s->id, sizeof s->id, "%s", f->id);
        snprintf(s->lane, sizeof s->lane, "e_%d", f->lane_index);
        s->lane_index = f->lane_index;
        s->lane_pos_m = f->pos_m;
        s->x_m = f->pos_m;
        s->y_m = -3.2 * f->lane_index;
        s->v_mps = f->v_mps;
        s->length_m = 5.0;
        w->present[i] = 1;
        cp_departure dep = {.id = f->id, .type = f->type, .length_m = 0.0,
                            .role = CP_ROLE_DEFAULT};
        cp_command cmds[2];
        size_t nc = 0;
        int h = -2;
        assert_int_equal(cp_controller_depart(c, w->t_s, &dep, cmds, 2, &nc, &h), CP_OK);
        assert_int_equal(h, f->handle);
        assert_true(nc >= 1);
        world_apply(w, cmds, nc);
    }
}

/* Runs one tick; appends its commands to log (when not NULL). */
static void world_tick(cp_controller *c, world *w, double dt, cp_command *log, size_t *nlog) {
    cp_vehicle_state now[MAXV];
    cp_command cmds[MAXV];
    size_t n = world_present(w, now), nc = 0;
    assert_int_equal(cp_controller_step(c, w->t_s, now, n, cmds, MAXV, &nc), CP_OK);
    world_apply(w, cmds, nc);
    if (log != NULL) {
        memcpy(log + *nlog, cmds, nc * sizeof *cmds);
        *nlog += nc;
    }
    world_move(w, dt);
    w->t_s += dt;
}

static void null_handles(void **state) {
    (void)state;
    char buf[64];
    size_t n = 0;
    int x = 0;
    unsigned long long seed = 0;
    cp_command cmd[2];
    cp_departure dep = {.id = "a", .type = "THV"};
    assert_int_equal(cp_controller_step(NULL, 0.1, NULL, 0, NULL, 0, &n), CP_EINVAL);
    assert_int_equal(cp_controller_depart(NULL, 0.1, &dep, cmd, 2, &n, &x), CP_EINVAL);
    assert_int_equal(cp_controller_arrive(NULL, "a"), CP_EINVAL);
    assert_int_equal(cp_controller_collisions(NULL, 0.1, NULL, 0), CP_EINVAL);
    assert_int_equal(cp_controller_teleported(NULL, 0.1, "a"), CP_EINVAL);
    assert_int_equal(cp_controller_fault(NULL, 0.1, &x, buf, sizeof buf), CP_EINVAL);
    assert_int_equal(cp_controller_fleet(NULL, NULL, 0, &n), CP_EINVAL);
    assert_int_equal(cp_controller_check_network(NULL, "e", 0, NULL), CP_EINVAL);
    assert_int_equal(cp_controller_finish(NULL, 0, 0, 0, 0), CP_EINVAL);
    assert_int_equal(cp_controller_summary_json(NULL, buf, sizeof buf, &n), CP_EINVAL);
    assert_int_equal(cp_controller_config_get(NULL, "run.step_s", buf, sizeof buf, &n),
                     CP_EINVAL);
    assert_int_equal(cp_controller_sumo_seed(NULL, &seed), CP_EINVAL);
    assert_int_equal(cp_controller_set_simulator(NULL, "x"), CP_EINVAL);
    assert_string_equal(cp_controller_errmsg(NULL), "invalid handle");
    cp_controller_destroy(NULL);
    assert_int_equal(cp_controller_create(NULL, NULL, NULL, 0, NULL, buf, sizeof buf),
                     CP_EINVAL);
    assert_string_equal(cp_status_name(CP_ERANGE), "buffer too small");
    assert_int_equal(cp_api_version(), CAVPLATOON_API_VERSION);
    assert_string_equal(cp_mode_name(CP_MODE_CACCU), "CACCu");
    assert_null(cp_mode_name(99));
    assert_string_equal(cp_svis_param_name(3), "svis_right");
    assert_null(cp_svis_param_name(-1));
}

static void bad_configuration(void **state) {
    (void)state;
    cp_controller *c = (cp_controller *)&c; /* must come back NULL */
    char msg[1024];
    const char *bad_key[] = {"traffic.nope=1"};
    assert_int_equal(cp_controller_create(&c, config_path, bad_key, 1, NULL, msg, sizeof msg),
                     CP_EINVAL);
    assert_null(c);
    assert_non_null(strstr(msg, "nope"));
    const char *bad_val[] = {"traffic.cav_share=1.5"};
    assert_int_equal(cp_controller_create(&c, config_path, bad_val, 1, NULL, msg, sizeof msg),
                     CP_EINVAL);
    assert_non_null(strstr(msg, "cav_share"));
    assert_int_not_equal(cp_controller_create(&c, "/nonexistent/x.ini", NULL, 0, NULL, msg,
                                              sizeof msg),
                         CP_OK);
    assert_non_null(strstr(msg, "/nonexistent/x.ini"));
    /* an out_dir that does not exist: the files cannot be written */
    assert_int_not_equal(cp_controller_create(&c, config_path, sets, NSETS,
                                              "/nonexistent/dir", msg, sizeof msg),
                         CP_OK);
    assert_null(c);
    assert_non_null(strstr(msg, "/nonexistent/dir"));
}

static void config_and_fleet(void **state) {
    (void)state;
    cp_controller *c = make();
    char buf[64], tiny[2];
    size_t len = 0;
    assert_int_equal(cp_controller_config_get(c, "run.step_s", buf, sizeof buf, &len), CP_OK);
    assert_string_equal(buf, "0.1");
    assert_int_equal(len, 4);
    assert_int_equal(cp_controller_config_get(c, "cav.functionality", buf, sizeof buf, &len),
                     CP_OK);
    assert_string_equal(buf, "CAVu-LC");
    assert_int_equal(cp_controller_config_get(c, "run.step_s", tiny, sizeof tiny, &len),
                     CP_ERANGE);
    assert_int_equal(len, 4);
    assert_int_equal(cp_controller_config_get(c, "run.nope", buf, sizeof buf, &len),
                     CP_ENOTFOUND);
    assert_non_null(strstr(cp_controller_errmsg(c), "run.nope"));
    assert_int_equal(cp_controller_config_get(c, "nodot", buf, sizeof buf, &len),
                     CP_ENOTFOUND);

    size_t n = 0;
    assert_int_equal(cp_controller_fleet(c, NULL, 0, &n), CP_ERANGE);
    /* 20 vehicles and one leader per lane */
    assert_int_equal(cp_controller_config_get(c, "scenario.lanes", buf, sizeof buf, &len),
                     CP_OK);
    assert_int_equal(n, 20 + (size_t)atoi(buf));
    cp_vehicle_init fl[MAXV];
    size_t n2 = 0;
    assert_int_equal(cp_controller_fleet(c, fl, 3, &n2), CP_ERANGE);
    assert_int_equal(n2, n);
    assert_int_equal(cp_controller_fleet(c, fl, MAXV, &n2), CP_OK);
    int leads = 0, autos = 0;
    for (size_t i = 0; i < n2; i++) {
        leads += fl[i].role == CP_ROLE_LEAD;
        autos += fl[i].role == CP_ROLE_CAVU_LC;
        assert_true(fl[i].pos_m > 0 && fl[i].v_mps > 0);
    }
    assert_int_equal(leads, atoi(buf));
    assert_true(autos > 0);
    /* a network too short, and one with too few lanes */
    double len_ok[8] = {1e5, 1e5, 1e5, 1e5, 1e5, 1e5, 1e5, 1e5};
    double len_short[8] = {100, 100, 100, 100, 100, 100, 100, 100};
    assert_int_equal(cp_controller_check_network(c, "e", 8, len_ok), CP_OK);
    assert_int_equal(cp_controller_check_network(c, "e", 8, len_short), CP_EINVAL);
    assert_non_null(strstr(cp_controller_errmsg(c), "do not fit"));
    assert_int_equal(cp_controller_check_network(c, "e", 1, len_ok), CP_EINVAL);
    assert_non_null(strstr(cp_controller_errmsg(c), "lanes"));
    unsigned long long seed = 0;
    assert_int_equal(cp_controller_sumo_seed(c, &seed), CP_OK);
    assert_true(seed > 0 && seed < 2147483647ULL);
    cp_controller_destroy(c);
}

static void bad_input(void **state) {
    (void)state;
    cp_controller *c = make();
    world w;
    world_init(c, &w);
    world_depart(c, &w, 0.1);
    cp_vehicle_state now[MAXV + 1];
    cp_command cmds[MAXV];
    size_t n = world_present(&w, now), nc = 99;
    /* an unknown vehicle is ignored */
    memset(&now[n], 0, sizeof now[n]);
    snprintf(now[n].id, sizeof now[n].id, "stranger");
    now[n].v_mps = NAN; /* not looked at: not ours */
    /* too little room: CP_ERANGE with the room needed, nothing done */
    assert_int_equal(cp_controller_step(c, w.t_s, now, n + 1, cmds, 2, &nc), CP_ERANGE);
    assert_int_equal(nc, n);
    assert_non_null(strstr(cp_controller_errmsg(c), "needed"));
    /* a NaN speed of one of ours */
    double keep = now[1].v_mps;
    now[1].v_mps = NAN;
    assert_int_equal(cp_controller_step(c, w.t_s, now, n + 1, cmds, MAXV, &nc), CP_EINVAL);
    assert_non_null(strstr(cp_controller_errmsg(c), now[1].id));
    now[1].v_mps = keep;
    now[2].gap_m = INFINITY;
    now[2].has_leader = 1;
    assert_int_equal(cp_controller_step(c, w.t_s, now, n + 1, cmds, MAXV, &nc), CP_EINVAL);
    now[2].has_leader = 0; /* without a leader the gap is not read */
    assert_int_equal(cp_controller_step(c, NAN, now, n + 1, cmds, MAXV, &nc), CP_EINVAL);
    assert_int_equal(cp_controller_step(c, w.t_s, NULL, 3, cmds, MAXV, &nc), CP_EINVAL);
    assert_int_equal(cp_controller_step(c, w.t_s, now, n + 1, NULL, 5, &nc), CP_EINVAL);
    /* after all that, the tick works and commands every automated vehicle */
    assert_int_equal(cp_controller_step(c, w.t_s, now, n + 1, cmds, MAXV, &nc), CP_OK);
    assert_true(nc > 0 && nc <= n);
    for (size_t k = 0; k < nc; k++) {
        assert_string_not_equal(cmds[k].id, "stranger");
    }
    /* departures: too little room, an id too long, a role the run does not have */
    cp_command two[2];
    cp_departure dep = {.id = "other", .type = "THV"};
    int h = 5;
    assert_int_equal(cp_controller_depart(c, w.t_s, &dep, two, 1, &nc, &h), CP_ERANGE);
    assert_int_equal(nc, 2);
    assert_int_equal(cp_controller_depart(c, w.t_s, &dep, two, 2, &nc, &h), CP_OK);
    assert_int_equal(h, -1); /* not ours (source = fleet): SUMO drives it */
    assert_int_equal(nc, 0);
    char longid[100];
    memset(longid, 'x', sizeof longid - 1);
    longid[sizeof longid - 1] = '\0';
    dep.id = longid;
    assert_int_equal(cp_controller_depart(c, w.t_s, &dep, two, 2, &nc, &h), CP_EINVAL);
    dep.id = w.fleet[0].id;
    dep.role = CP_ROLE_THV; /* fleet[0] is a lane leader */
    assert_int_equal(cp_controller_depart(c, w.t_s, &dep, two, 2, &nc, &h), CP_EINVAL);
    dep.length_m = NAN;
    dep.role = CP_ROLE_DEFAULT;
    assert_int_equal(cp_controller_depart(c, w.t_s, &dep, two, 2, &nc, &h), CP_EINVAL);
    /* the summary only after finish; then steps give CP_ESTATE */
    size_t len = 0;
    char small[8];
    assert_int_equal(cp_controller_summary_json(c, small, sizeof small, &len), CP_ESTATE);
    assert_int_equal(cp_controller_finish(c, 0.2, 2, 0, 0), CP_OK);
    assert_int_equal(cp_controller_finish(c, 0.2, 2, 0, 0), CP_ESTATE);
    assert_int_equal(cp_controller_step(c, w.t_s, now, n, cmds, MAXV, &nc), CP_ESTATE);
    assert_int_equal(cp_controller_summary_json(c, small, sizeof small, &len), CP_ERANGE);
    assert_true(len > 100);
    char *text = malloc(len);
    assert_int_equal(cp_controller_summary_json(c, NULL, 0, &len), CP_ERANGE);
    assert_int_equal(cp_controller_summary_json(c, text, len, &len), CP_OK);
    assert_int_equal(strlen(text) + 1, len);
    assert_non_null(strstr(text, "\"steps\": 2"));
    assert_null(strstr(text, "wall_time_s"));
    free(text);
    cp_controller_destroy(c);
}

/* Runs a controller alone for `ticks` ticks and returns its command log. */
static size_t run_alone(int ticks, cp_command *log) {
    cp_controller *c = make();
    world w;
    world_init(c, &w);
    world_depart(c, &w, 0.1);
    size_t nlog = 0;
    for (int k = 0; k < ticks; k++) {
        world_tick(c, &w, 0.1, log, &nlog);
    }
    cp_controller_destroy(c);
    return nlog;
}

static void two_instances(void **state) {
    (void)state;
    const int ticks = 150;
    size_t cap = (size_t)ticks * MAXV;
    cp_command *alone = calloc(cap, sizeof *alone);
    cp_command *la = calloc(cap, sizeof *la), *lb = calloc(cap, sizeof *lb);
    size_t n_alone = run_alone(ticks, alone);
    assert_true(n_alone > (size_t)ticks); /* every tick commands vehicles */
    /* two controllers stepping interleaved, each with its own world */
    cp_controller *a = make(), *b = make();
    world *wa = calloc(1, sizeof *wa), *wb = calloc(1, sizeof *wb);
    world_init(a, wa);
    world_depart(a, wa, 0.1);
    world_init(b, wb);
    world_depart(b, wb, 0.1);
    size_t na = 0, nb = 0;
    for (int k = 0; k < ticks; k++) {
        world_tick(a, wa, 0.1, la, &na);
        world_tick(b, wb, 0.1, lb, &nb);
    }
    assert_int_equal(na, n_alone);
    assert_int_equal(nb, n_alone);
    for (size_t i = 0; i < n_alone; i++) {
        /* the same commands, bit for bit (the structs are zeroed where unused) */
        assert_memory_equal(&la[i], &alone[i], sizeof la[i]);
        assert_memory_equal(&lb[i], &alone[i], sizeof lb[i]);
    }
    /* and the same summaries */
    size_t len_a = 0, len_b = 0;
    assert_int_equal(cp_controller_finish(a, wa->t_s, ticks + 1, 0, 0), CP_OK);
    assert_int_equal(cp_controller_finish(b, wb->t_s, ticks + 1, 0, 0), CP_OK);
    cp_controller_summary_json(a, NULL, 0, &len_a);
    cp_controller_summary_json(b, NULL, 0, &len_b);
    assert_int_equal(len_a, len_b);
    char *sa = malloc(len_a), *sb = malloc(len_b);
    assert_int_equal(cp_controller_summary_json(a, sa, len_a, &len_a), CP_OK);
    assert_int_equal(cp_controller_summary_json(b, sb, len_b, &len_b), CP_OK);
    assert_string_equal(sa, sb);
    free(sa);
    free(sb);
    cp_controller_destroy(a);
    cp_controller_destroy(b);
    free(wa);
    free(wb);
    free(alone);
    free(la);
    free(lb);
}

/* The stand-in world as cp_controller_step_h sees it: by handles, the positions of the
** vehicles that do not need them every tick left out (has_pos = 0), given on request. */
typedef struct hctx {
    world *w;
    int calls;       /* position requests */
    int bad_calls;   /* requests for a vehicle whose position was given */
    int given[MAXV]; /* per handle: has_pos = 1 this tick */
} hctx;

static int hpos(void *ctx, int handle, double *x_m, double *y_m) {
    hctx *h = ctx;
    h->calls++;
    for (size_t i = 0; i < h->w->n; i++) {
        if (h->w->fleet[i].handle == handle && h->w->present[i]) {
            h->bad_calls += h->given[handle];
            *x_m = h->w->st[i].x_m;
            *y_m = h->w->st[i].y_m;
            return CP_OK;
        }
    }
    return CP_ENOTFOUND;
}

static size_t world_present_h(cp_controller *c, world *w, hctx *h, cp_vehicle_state_h *out) {
    cp_vehicle_state now[MAXV];
    size_t k = 0;
    world_present(w, now);
    for (size_t i = 0; i < w->n; i++) {
        if (!w->present[i]) {
            continue;
        }
        const cp_vehicle_state *s = &now[k];
        int handle = w->fleet[i].handle, needs = -1, lh = -1;
        assert_int_equal(cp_controller_needs_position(c, handle, &needs), CP_OK);
        assert_true(needs == 0 || needs == 1);
        for (size_t j = 0; s->has_leader && j < w->n; j++) {
            if (strcmp(w->fleet[j].id, s->leader) == 0) {
                lh = w->fleet[j].handle;
            }
        }
        h->given[handle] = needs;
        out[k] = (cp_vehicle_state_h){.handle = handle, .edge_key = 7,
                                      .lane_index = s->lane_index,
                                      .lane_pos_m = s->lane_pos_m, .has_pos = needs,
                                      .x_m = needs ? s->x_m : NAN,
                                      .y_m = needs ? s->y_m : NAN, .v_mps = s->v_mps,
                                      .a_mps2 = s->a_mps2, .length_m = s->length_m,
                                      .has_leader = s->has_leader, .leader_handle = lh,
                                      .gap_m = s->gap_m};
        k++;
    }
    return k;
}

/* cp_controller_step_h gives the same commands and summary as cp_controller_step, with
** the humans' positions only on request. */
static void handles_as_ids(void **state) {
    (void)state;
    const int ticks = 200;
    size_t cap = (size_t)ticks * MAXV;
    cp_command *by_id = calloc(cap, sizeof *by_id), *by_h = calloc(cap, sizeof *by_h);
    size_t n_id = run_alone(ticks, by_id);
    cp_controller *c = make();
    world *w = calloc(1, sizeof *w);
    hctx h = {.w = w};
    world_init(c, w);
    world_depart(c, w, 0.1);
    assert_int_equal(cp_controller_set_position_fn(c, hpos, &h), CP_OK);
    size_t nh = 0;
    int humans = 0, needing = 0;
    for (int k = 0; k < ticks; k++) {
        cp_vehicle_state_h now[MAXV];
        cp_command cmds[MAXV];
        size_t n = world_present_h(c, w, &h, now), nc = 0;
        for (size_t i = 0; i < n; i++) {
            humans += !now[i].has_pos;
            needing += now[i].has_pos;
        }
        assert_int_equal(cp_controller_step_h(c, w->t_s, now, n, cmds, MAXV, &nc), CP_OK);
        world_apply(w, cmds, nc);
        memcpy(by_h + nh, cmds, nc * sizeof *cmds);
        nh += nc;
        world_move(w, 0.1);
        w->t_s += 0.1;
    }
    assert_true(humans > 0 && needing > 0);
    assert_true(h.calls > 0);        /* radar targets among the humans */
    assert_int_equal(h.bad_calls, 0); /* never for a position it was given */
    assert_int_equal(nh, n_id);
    for (size_t i = 0; i < n_id; i++) {
        assert_memory_equal(&by_h[i], &by_id[i], sizeof by_h[i]);
    }
    /* the summary too (run_alone's controller is gone: a second one by ids) */
    cp_controller *r = make();
    world *wr = calloc(1, sizeof *wr);
    world_init(r, wr);
    world_depart(r, wr, 0.1);
    for (int k = 0; k < ticks; k++) {
        world_tick(r, wr, 0.1, NULL, NULL);
    }
    size_t la = 0, lb = 0;
    assert_int_equal(cp_controller_finish(c, w->t_s, ticks + 1, 0, 0), CP_OK);
    assert_int_equal(cp_controller_finish(r, wr->t_s, ticks + 1, 0, 0), CP_OK);
    cp_controller_summary_json(c, NULL, 0, &la);
    cp_controller_summary_json(r, NULL, 0, &lb);
    char *sa = malloc(la), *sb = malloc(lb);
    assert_int_equal(cp_controller_summary_json(c, sa, la, &la), CP_OK);
    assert_int_equal(cp_controller_summary_json(r, sb, lb, &lb), CP_OK);
    assert_string_equal(sa, sb);
    free(sa);
    free(sb);
    cp_controller_destroy(c);
    cp_controller_destroy(r);
    free(w);
    free(wr);
    free(by_id);
    free(by_h);
}

/* Bad input of the handle path: positions missing without a position function, one that
** fails, NaN, unknown handles and leaders, and the position query. */
static void handles_bad_input(void **state) {
    (void)state;
    cp_controller *c = make();
    world *w = calloc(1, sizeof *w);
    hctx h = {.w = w};
    world_init(c, w);
    world_depart(c, w, 0.1);
    cp_vehicle_state_h now[MAXV + 2];
    cp_command cmds[MAXV];
    size_t n = world_present_h(c, w, &h, now), nc = 0;
    int needs = -1, auto_h = -1, human_h = -1;
    assert_int_equal(cp_controller_needs_position(c, -1, &needs), CP_ENOTFOUND);
    assert_int_equal(cp_controller_needs_position(c, MAXV * 10, &needs), CP_ENOTFOUND);
    assert_int_equal(cp_controller_needs_position(c, 0, NULL), CP_EINVAL);
    assert_int_equal(cp_controller_needs_position(NULL, 0, &needs), CP_EINVAL);
    assert_int_equal(cp_controller_set_position_fn(NULL, hpos, &h), CP_EINVAL);
    for (size_t i = 0; i < n; i++) {
        if (now[i].has_pos && auto_h < 0 && strncmp(w->fleet[i].type, "CAV", 3) == 0) {
            auto_h = (int)i;
        }
        if (!now[i].has_pos && human_h < 0) {
            human_h = (int)i;
        }
    }
    assert_true(auto_h >= 0 && human_h >= 0);
    /* no position function: a vehicle that needs its position every tick fails the step */
    now[auto_h].has_pos = 0;
    assert_int_equal(cp_controller_step_h(c, w->t_s, now, n, cmds, MAXV, &nc), CP_EINVAL);
    assert_non_null(strstr(cp_controller_errmsg(c), w->fleet[auto_h].id));
    assert_non_null(strstr(cp_controller_errmsg(c), "position"));
    now[auto_h].has_pos = 1;
    /* a position given is checked; one left out is not */
    now[auto_h].x_m = NAN;
    assert_int_equal(cp_controller_step_h(c, w->t_s, now, n, cmds, MAXV, &nc), CP_EINVAL);
    now[auto_h].x_m = w->st[auto_h].x_m;
    assert_true(isnan(now[human_h].x_m));
    /* a function that fails: the step fails with its status, naming the vehicle */
    assert_int_equal(cp_controller_set_position_fn(c, hpos, &h), CP_OK);
    w->present[auto_h] = 0; /* hpos no longer finds it */
    now[auto_h].has_pos = 0;
    assert_int_equal(cp_controller_step_h(c, w->t_s, now, n, cmds, MAXV, &nc), CP_ENOTFOUND);
    assert_non_null(strstr(cp_controller_errmsg(c), w->fleet[auto_h].id));
    w->present[auto_h] = 1;
    now[auto_h].has_pos = 1;
    /* unknown handles are ignored, an unknown leader is no leader */
    now[n] = now[0];
    now[n].handle = MAXV * 10;
    now[n].v_mps = NAN; /* not looked at */
    now[n + 1] = now[0];
    now[n + 1].handle = -3;
    now[1].has_leader = 1;
    now[1].leader_handle = 1 << 20;
    now[1].gap_m = 30.0;
    assert_int_equal(cp_controller_step_h(c, w->t_s, now, n + 2, cmds, MAXV, &nc), CP_OK);
    assert_true(nc > 0 && nc <= n);
    assert_int_equal(cp_controller_step_h(c, w->t_s, NULL, 2, cmds, MAXV, &nc), CP_EINVAL);
    assert_int_equal(cp_controller_step_h(NULL, w->t_s, now, n, cmds, MAXV, &nc), CP_EINVAL);
    assert_int_equal(cp_controller_step_h(c, w->t_s, now, n, cmds, 1, &nc), CP_ERANGE);
    assert_int_equal(nc, n);
    cp_controller_destroy(c);
    free(w);
}

/* The id path interns every lane id's edge it is given: hundreds of edges (its map grows),
** ids without "_<index>", "_0" and "" (off a lane) all step. */
static void many_edges(void **state) {
    (void)state;
    cp_controller *c = make();
    world *w = calloc(1, sizeof *w);
    world_init(c, w);
    world_depart(c, w, 0.1);
    for (int k = 0; k < 120; k++) {
        cp_vehicle_state now[MAXV];
        cp_command cmds[MAXV];
        size_t n = world_present(w, now), nc = 0;
        for (size_t i = 0; i < n; i++) {
            int kind = (int)((i + (size_t)k) % 8);
            if (kind == 0) {
                snprintf(now[i].lane, sizeof now[i].lane, "%s", "");
            } else if (kind == 1) {
                snprintf(now[i].lane, sizeof now[i].lane, "%s", "_0");
            } else if (kind == 2) {
                snprintf(now[i].lane, sizeof now[i].lane, "plain%d", k);
            } else {
                snprintf(now[i].lane, sizeof now[i].lane, "edge%d_%zu_%d", k, i, now[i].lane_index);
            }
        }
        assert_int_equal(cp_controller_step(c, w->t_s, now, n, cmds, MAXV, &nc), CP_OK);
        world_apply(w, cmds, nc);
        world_move(w, 0.1);
        w->t_s += 0.1;
    }
    cp_controller_destroy(c);
    free(w);
}

int main(void) {
    const char *src = getenv("CP_SOURCE_DIR");
    snprintf(config_path, sizeof config_path, "%s/configs/default.ini", src ? src : ".");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(null_handles),     cmocka_unit_test(bad_configuration),
        cmocka_unit_test(config_and_fleet), cmocka_unit_test(bad_input),
        cmocka_unit_test(two_instances),    cmocka_unit_test(handles_as_ids),
        cmocka_unit_test(handles_bad_input), cmocka_unit_test(many_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
