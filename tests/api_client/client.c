/*
** client.c: an out-of-tree C program that drives cavplatoon's controller (libcavplatoon,
** cavplatoon.h, found with pkg-config) from its own libsumo loop (sumo.h, the client's own
** glue), and prints the controller's summary (summary.json's content) on stdout.
**
**   api_client CONFIG [section.key=value ...] > summary.json
**
** It does what `cavplatoon run` does, through the public API only: start SUMO with the
** configuration's scenario, seed and step; insert the fleet the controller lists; every step
** hand over the state of every vehicle present and apply the commands; report departures,
** arrivals, teleports, collisions; finish. Leaders as `run` finds them (docs/API.md): the
** next vehicle of the same lane among the controller's vehicles, getLeader for each lane's
** front vehicle (or for every vehicle when lc.duration_s > 0). No FCD or log files.
*/
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cavplatoon.h>

#include "sumo.h"

#define MAXV 4096

static cp_controller *ctl;

static int die(const char *what, const char *why) {
    fprintf(stderr, "api_client: %s: %s\n", what, why);
    cp_controller_destroy(ctl);
    sumo_close();
    exit(1);
}

static void get(const char *key, char *buf, size_t cap) {
    if (cp_controller_config_get(ctl, key, buf, cap, NULL) != CP_OK) {
        die(key, cp_controller_errmsg(ctl));
    }
}

/* the controller's vehicles: id -> handle (linear search is enough for an example) */
static sumo_id known[MAXV];
static int handle_of[MAXV], driving[MAXV], nknown;

static int find(const char *id) {
    for (int i = 0; i < nknown; i++) {
        if (strcmp(known[i], id) == 0) {
            return i;
        }
    }
    return -1;
}

static void apply(const cp_command *c) {
    const char *id = c->id;
    int rc = 0;
    if (c->flags & CP_CMD_TYPE) {
        int yes = 1;
        if (c->flags & CP_CMD_TYPE_IF_DEFINED) {
            rc |= sumo_has_type(c->type, &yes);
        }
        if (yes) {
            rc |= sumo_set_type(id, c->type);
        }
    }
    if (c->flags & CP_CMD_LENGTH) rc |= sumo_set_length(id, c->length_m);
    if (c->flags & CP_CMD_TAKE_CONTROL) {
        rc |= sumo_set_speed_mode(id, 0);
        rc |= sumo_set_lc_mode(id, 512);
    }
    if (c->flags & CP_CMD_OWN_LANE_CHANGES) rc |= sumo_set_lc_mode(id, 1621);
    if (c->flags & CP_CMD_FREEZE_LANES) rc |= sumo_set_lc_mode(id, 0);
    if (c->flags & CP_CMD_TAU) rc |= sumo_set_tau(id, c->tau_s);
    if (c->flags & CP_CMD_MODE) {
        char num[8];
        snprintf(num, sizeof num, "%d", c->mode);
        rc |= sumo_set_param(id, "ctrl", c->mode_name);
        rc |= sumo_set_param(id, "ctrl_id", num);
        rc |= sumo_set_color(id, c->rgba[0], c->rgba[1], c->rgba[2], c->rgba[3]);
    }
    for (int t = 0; t < CP_SVIS_TARGETS && (c->flags & CP_CMD_SVIS); t++) {
        if (c->svis_changed & (1u << t)) rc |= sumo_set_param(id, cp_svis_param_name(t), c->svis_name[t]);
    }
    if (c->flags & CP_CMD_LANE) rc |= sumo_change_lane(id, c->lane_index, c->lane_hold_s);
    if (c->flags & CP_CMD_SPEED) rc |= sumo_set_speed(id, c->v_mps);
    if (rc != 0) {
        die(id, sumo_error());
    }
}

/* (lane index, position, handle) order, as run's neighbour table */
static const cp_vehicle_state *g_world;
static const int *g_hw;
static int by_lane(const void *pa, const void *pb) {
    int a = *(const int *)pa, b = *(const int *)pb;
    const cp_vehicle_state *x = &g_world[a], *y = &g_world[b];
    if (x->lane_index != y->lane_index) return x->lane_index < y->lane_index ? -1 : 1;
    if (x->lane_pos_m != y->lane_pos_m) return x->lane_pos_m < y->lane_pos_m ? -1 : 1;
    return (g_hw[a] > g_hw[b]) - (g_hw[a] < g_hw[b]);
}

static void leader(cp_vehicle_state *w, double min_gap, double range) {
    int found = 0;
    double d = 0;
    if (sumo_leader(w->id, range, &found, w->leader, &d) != 0) die("leader", sumo_error());
    double gap = d + min_gap; /* getLeader leaves out the ego's minGap */
    w->has_leader = found && gap <= range;
    w->gap_m = w->has_leader ? gap : INFINITY;
    if (!w->has_leader) w->leader[0] = '\0';
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: api_client CONFIG [section.key=value ...]\n");
        return 2;
    }
    char msg[1024];
    int rc = cp_controller_create(&ctl, argv[1], (const char *const *)argv + 2,
                                  (size_t)(argc - 2), NULL, msg, sizeof msg);
    if (rc != CP_OK) {
        fprintf(stderr, "api_client: %s\n", msg);
        return 2;
    }
    char cfg[4096], step[64], dur[64], range_s[64], lcdur[64], extra[4096], source[32];
    get("scenario.sumo_cfg", cfg, sizeof cfg);
    get("run.step_s", step, sizeof step);
    get("run.duration_s", dur, sizeof dur);
    get("sensors.radar_max_range_m", range_s, sizeof range_s);
    get("lc.duration_s", lcdur, sizeof lcdur);
    get("scenario.sumo_args", extra, sizeof extra);
    get("traffic.source", source, sizeof source);
    double dt = strtod(step, NULL), range = strtod(range_s, NULL);
    int sumo_leaders = strtod(lcdur, NULL) > 0;
    unsigned long long seed = 0;
    cp_controller_sumo_seed(ctl, &seed);
    char seed_s[32];
    snprintf(seed_s, sizeof seed_s, "%llu", seed);
    const char *sargv[64] = {"sumo", "-c", cfg, "--seed", seed_s, "--step-length", step,
                             "--no-step-log", "true", "--log", "/dev/null"};
    int sargc = 11;
    char *save = NULL;
    for (char *tok = strcmp(extra, "none") ? strtok_r(extra, " ", &save) : NULL;
         tok != NULL && sargc < 56; tok = strtok_r(NULL, " ", &save)) {
        sargv[sargc++] = tok;
    }
    if (sumo_leaders) {
        sargv[sargc++] = "--lanechange.duration";
        sargv[sargc++] = lcdur;
    }
    if (sumo_start(sargc, sargv) != 0) die("SUMO", sumo_error());
    char version[64];
    sumo_version(version, sizeof version);
    cp_controller_set_simulator(ctl, version);

    /* the fleet the configuration inserts */
    static cp_vehicle_init fleet[MAXV];
    size_t nf = 0;
    if (cp_controller_fleet(ctl, fleet, MAXV, &nf) != CP_OK) die("fleet", cp_controller_errmsg(ctl));
    if (nf > 0) {
        char edge[ID_MAX], lane[ID_MAX + 8];
        int lanes = 0;
        if (sumo_route_first_edge(fleet[0].route, edge, &lanes) != 0) die("route", sumo_error());
        double len[64] = {0};
        for (int l = 0; l < lanes && l < 64; l++) {
            snprintf(lane, sizeof lane, "%s_%d", edge, l);
            if (sumo_lane_length(lane, &len[l]) != 0) die("lane", sumo_error());
        }
        if (cp_controller_check_network(ctl, edge, lanes, len) != CP_OK) die("network", cp_controller_errmsg(ctl));
    }
    for (size_t i = 0; i < nf; i++) {
        const cp_vehicle_init *f = &fleet[i];
        if (sumo_add(f->id, f->route, f->type, f->lane_index, f->pos_m, f->v_mps) != 0) die(f->id, sumo_error());
        snprintf(known[nknown], ID_MAX, "%s", f->id);
        handle_of[nknown++] = f->handle;
    }
    static sumo_id ids[MAXV];
    size_t n = 0;
    if (strcmp(source, "routes") == 0) {
        if (sumo_vtypes(ids, MAXV, &n) != 0) die("vtypes", sumo_error());
        if (cp_controller_check_vtypes(ctl, (const char (*)[CP_ID_MAX])ids, n) != CP_OK)
            die("vtypes", cp_controller_errmsg(ctl));
    }

    static cp_vehicle_state world[MAXV];
    static double min_gap[MAXV];
    static int hw[MAXV], order[MAXV];
    static cp_command cmds[MAXV];
    static char co[1024][ID_MAX], vi[1024][ID_MAX], la[1024][ID_MAX];
    static double cpos[1024], cv[1024], vv[1024];
    static cp_collision_info col[1024];
    long steps = lround(strtod(dur, NULL) / dt), k;
    double t = 0;
    for (k = 0; k < steps; k++) {
        if (k > 0) {
            /* the controller's vehicles present, in SUMO's order */
            if (sumo_vehicles(ids, MAXV, &n) != 0) die("vehicles", sumo_error());
            size_t nw = 0;
            for (size_t i = 0; i < n && i < MAXV; i++) {
                int j = find(ids[i]);
                if (j < 0 || !driving[j]) continue;
                cp_vehicle_state *w = &world[nw];
                memset(w, 0, sizeof *w);
                snprintf(w->id, sizeof w->id, "%s", ids[i]);
                if (sumo_state(w->id, w->lane, &w->lane_index, &w->lane_pos_m, &w->x_m, &w->y_m,
                               &w->v_mps, &w->a_mps2, &w->length_m, &min_gap[nw]) != 0)
                    die(w->id, sumo_error());
                hw[nw] = handle_of[j];
                order[nw] = (int)nw;
                nw++;
            }
            if (sumo_leaders) {
                for (size_t i = 0; i < nw; i++) leader(&world[i], min_gap[i], range);
            } else {
                g_world = world;
                g_hw = hw;
                qsort(order, nw, sizeof *order, by_lane);
                for (size_t q = 0; q < nw; q++) {
                    cp_vehicle_state *me = &world[order[q]];
                    const cp_vehicle_state *ld = q + 1 < nw ? &world[order[q + 1]] : NULL;
                    if (ld != NULL && ld->lane_index == me->lane_index && strcmp(ld->lane, me->lane) == 0) {
                        double gap = ld->lane_pos_m - ld->length_m - me->lane_pos_m;
                        me->has_leader = gap <= range;
                        me->gap_m = me->has_leader ? gap : INFINITY;
                        snprintf(me->leader, sizeof me->leader, "%s", me->has_leader ? ld->id : "");
                    } else {
                        leader(me, min_gap[order[q]], range);
                    }
                }
            }
            size_t nc = 0;
            if (cp_controller_step(ctl, t, world, nw, cmds, MAXV, &nc) != CP_OK) die("step", cp_controller_errmsg(ctl));
            for (size_t i = 0; i < nc; i++) apply(&cmds[i]);
        }
        if (sumo_step(&t) != 0) die("step", sumo_error());
        if (sumo_departed(ids, MAXV, &n) != 0) die("departed", sumo_error());
        for (size_t i = 0; i < n && i < MAXV; i++) {
            char type[ID_MAX] = "", len[64] = "";
            double length = 0, tau = 0, mg = 0;
            if (strcmp(source, "routes") == 0 && find(ids[i]) < 0) {
                if (sumo_type_of(ids[i], type) != 0 || sumo_param(ids[i], "ngsim_length_m", len, sizeof len) != 0 ||
                    sumo_type_tau_mingap(type, &tau, &mg) != 0)
                    die(ids[i], sumo_error());
                length = len[0] ? strtod(len, NULL) : 0;
            }
            cp_departure dep = {.id = ids[i], .type = type, .length_m = length, .role = CP_ROLE_DEFAULT,
                                .type_tau_s = tau, .type_min_gap_m = mg};
            size_t nc = 0;
            int h = -1;
            if (cp_controller_depart(ctl, t, &dep, cmds, MAXV, &nc, &h) != CP_OK) die(ids[i], cp_controller_errmsg(ctl));
            for (size_t c = 0; c < nc; c++) apply(&cmds[c]);
            int j = find(ids[i]);
            if (h >= 0 && j < 0 && nknown < MAXV) {
                memcpy(known[nknown], ids[i], ID_MAX);
                handle_of[nknown] = h;
                j = nknown++;
            }
            if (h >= 0) driving[j] = 1;
        }
        if (sumo_arrived(ids, MAXV, &n) != 0) die("arrived", sumo_error());
        for (size_t i = 0; i < n && i < MAXV; i++) {
            int j = find(ids[i]);
            if (j >= 0) driving[j] = 0;
            cp_controller_arrive(ctl, ids[i]);
        }
        if (sumo_teleported(ids, MAXV, &n) != 0) die("teleports", sumo_error());
        for (size_t i = 0; i < n && i < MAXV; i++) cp_controller_teleported(ctl, t, ids[i]);
        int remove = 0;
        char rid[CP_ID_MAX];
        cp_controller_fault(ctl, t, &remove, rid, sizeof rid);
        if (remove && sumo_remove(rid) != 0) die(rid, sumo_error());
        if (sumo_collisions(co, vi, la, cpos, cv, vv, 1024, &n) != 0) die("collisions", sumo_error());
        size_t m = n < 1024 ? n : 1024;
        for (size_t i = 0; i < m; i++) {
            snprintf(col[i].collider, ID_MAX, "%s", co[i]);
            snprintf(col[i].victim, ID_MAX, "%s", vi[i]);
            snprintf(col[i].lane, ID_MAX, "%s", la[i]);
            col[i].pos_m = cpos[i];
            col[i].collider_v_mps = cv[i];
            col[i].victim_v_mps = vv[i];
        }
        cp_controller_collisions(ctl, t, col, m);
    }
    size_t pending = 0;
    sumo_pending(&pending);
    if (cp_controller_finish(ctl, t, k, (int)pending, 0) != CP_OK) die("finish", cp_controller_errmsg(ctl));
    size_t len = 0;
    cp_controller_summary_json(ctl, NULL, 0, &len);
    char *text = malloc(len);
    if (text == NULL || cp_controller_summary_json(ctl, text, len, &len) != CP_OK) die("summary", "failed");
    puts(text);
    free(text);
    cp_controller_destroy(ctl);
    sumo_close();
    return 0;
}
