/*
** cli_stitch.c: `cavplatoon stitch`: the stitched NGSIM lane-leader profiles of one seed
** (stitch.h, spec 9), written as files the runtime and tools/plot-stitched read.
**
**   cavplatoon stitch --seed S [--lanes 5] [--duration-s 1200] [--data FILE]
**                     [--config FILE] --out DIR
**
** Writes DIR/lane<i>.csv (t_s,v_mps at 0.1 s, like profiles/synthetic) and DIR/segments.csv
** (lane,index,kind,vehicle_id,t0_s,t1_s,src_t0_s), and prints one JSON object on stdout
** with each lane's NGSIM lane, its usable vehicles, its pieces, how often a piece's end was
** pulled back and a window widened (stitch.h), and its share of real NGSIM time.
** --config takes the [ngsim] section (and run.duration_s) of a configuration file; the
** flags override it.
*/
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "config.h"
#include "ngsim.h"
#include "stitch.h"

static const char *const USAGE =
    "usage: cavplatoon stitch --seed S [--lanes 5] [--duration-s 1200] [--data FILE] "
    "[--config FILE] --out DIR";

static int usage_error(const char *why) {
    fprintf(stderr, "cavplatoon: stitch: %s\n%s\n", why, USAGE);
    return CP_EXIT_USAGE;
}

/* mkdir -p. */
static int make_dirs(const char *path) {
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        return -1;
    }
    for (char *p = buf + 1; *p != '\0'; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                return -1;
            }
            *p = '/';
        }
    }
    return (mkdir(buf, 0777) != 0 && errno != EEXIST) ? -1 : 0;
}

static int write_lane(const char *dir, int lane, const cp_stitch_result *r, cp_diag *d) {
    char path[4200];
    snprintf(path, sizeof path, "%s/lane%d.csv", dir, lane);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return cp_diag_set(d, CP_EIO, path, 0, "cannot write: %s", strerror(errno));
    }
    fprintf(f, "t_s,v_mps\n");
    for (size_t k = 0; k < r->n; k++) {
        fprintf(f, "%.1f,%.4f\n", r->t_s[k], r->v_mps[k]);
    }
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        return cp_diag_set(d, CP_EIO, path, 0, "write error");
    }
    return CP_OK;
}

static int write_segments(const char *dir, const cp_stitch_result *res, int lanes,
                          cp_diag *d) {
    char path[4200];
    snprintf(path, sizeof path, "%s/segments.csv", dir);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return cp_diag_set(d, CP_EIO, path, 0, "cannot write: %s", strerror(errno));
    }
    fprintf(f, "lane,index,kind,vehicle_id,t0_s,t1_s,src_t0_s\n");
    for (int i = 0; i < lanes; i++) {
        for (size_t k = 0; k < res[i].n_segments; k++) {
            const cp_stitch_segment *s = &res[i].segments[k];
            fprintf(f, "%d,%zu,%s,%d,%.1f,%.1f,%.1f\n", i, k,
                    s->kind == CP_STITCH_REAL ? "real" : "bridge", s->vehicle_id, s->t0_s,
                    s->t1_s, s->src_t0_s);
        }
    }
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        return cp_diag_set(d, CP_EIO, path, 0, "write error");
    }
    return CP_OK;
}

int cp_cmd_stitch(int argc, char **argv) {
    const char *seed_text = NULL, *out_dir = NULL, *data_path = NULL, *config_path = NULL;
    const char *lanes_text = NULL, *duration_text = NULL;
    const cp_cli_opt opts[] = {
        {"--seed", &seed_text},
        {"--lanes", &lanes_text},
        {"--duration-s", &duration_text},
        {"--data", &data_path},
        {"--config", &config_path},
        {"--out", &out_dir},
    };
    int prc = cp_cli_parse_opts(argc, argv, opts, (int)(sizeof opts / sizeof opts[0]),
                                "stitch", USAGE);
    if (prc != 0) {
        return prc == 1 ? CP_EXIT_OK : prc;
    }
    if (seed_text == NULL || out_dir == NULL) {
        return usage_error("--seed and --out are required");
    }
    char *end = NULL;
    errno = 0;
    unsigned long long seed = strtoull(seed_text, &end, 10);
    if (seed_text[0] == '-' || end == seed_text || *end != '\0' || errno == ERANGE) {
        return usage_error("--seed must be an unsigned 64-bit integer");
    }

    cp_diag d;
    cp_diag_clear(&d);
    cp_config cfg;
    cp_config_defaults(&cfg);
    if (config_path != NULL) {
        int rc = cp_config_load(&cfg, config_path, &d);
        if (rc != CP_OK) {
            cp_cli_error(&d);
            return cp_cli_exit_code(rc);
        }
    }
    cp_stitch_params p = cp_stitch_params_from_cfg(&cfg.ngsim, cfg.run.duration_s);
    int lanes = CP_STITCH_MAX_LANES;
    if (lanes_text != NULL) {
        long x = strtol(lanes_text, &end, 10);
        if (end == lanes_text || *end != '\0' || x < 1 || x > CP_STITCH_MAX_LANES) {
            return usage_error("--lanes must be 1 to 5 (NGSIM US-101 has five mainline "
                               "lanes)");
        }
        lanes = (int)x;
    }
    if (duration_text != NULL) {
        p.duration_s = strtod(duration_text, &end);
        if (end == duration_text || *end != '\0' || !(p.duration_s > 0.0) ||
            p.duration_s > 1e6) {
            return usage_error("--duration-s must be a number in (0, 1e6]");
        }
    }
    if (data_path == NULL) {
        data_path = cfg.ngsim.vehicles_csv;
    }
    int rc = cp_stitch_check(&p, &d);
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }

    cp_ngsim_data data;
    rc = cp_ngsim_load(&data, data_path, &d);
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    cp_stitch_result res[CP_STITCH_MAX_LANES];
    rc = cp_stitch_lanes(res, &data, lanes, (uint64_t)seed, &p, &d);
    if (rc != CP_OK) {
        cp_ngsim_free(&data);
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    if (make_dirs(out_dir) != 0) {
        rc = cp_diag_set(&d, CP_EIO, out_dir, 0, "cannot create the folder: %s",
                         strerror(errno));
    }
    for (int i = 0; i < lanes && rc == CP_OK; i++) {
        rc = write_lane(out_dir, i, &res[i], &d);
    }
    if (rc == CP_OK) {
        rc = write_segments(out_dir, res, lanes, &d);
    }
    if (rc == CP_OK) {
        json_t *j = json_object();
        json_object_set_new(j, "seed", json_integer((json_int_t)seed));
        json_object_set_new(j, "lanes", json_integer(lanes));
        json_object_set_new(j, "duration_s", json_real(p.duration_s));
        json_object_set_new(j, "data", json_string(data_path));
        json_t *nl = json_array(), *nv = json_array(), *sh = json_array(),
               *ns = json_array(), *nw = json_array(),
               *np = json_array();
        for (int i = 0; i < lanes; i++) {
            int lane = CP_STITCH_NGSIM_LANE_OF[i];
            json_array_append_new(nl, json_integer(lane));
            json_array_append_new(
                nv, json_integer((json_int_t)cp_ngsim_lane_vehicles(&data, lane, NULL, 0)));
            json_array_append_new(sh, json_real(res[i].ngsim_share));
            json_array_append_new(ns, json_integer((json_int_t)res[i].n_segments));
            json_array_append_new(nw, json_integer((json_int_t)res[i].n_widened));
            json_array_append_new(np, json_integer((json_int_t)res[i].n_pulled_back));
        }
        json_object_set_new(j, "ngsim_lane", nl);
        json_object_set_new(j, "usable_vehicles", nv);
        json_object_set_new(j, "segments", ns);
        json_object_set_new(j, "widened_junctions", nw);
        json_object_set_new(j, "pull_backs", np);
        json_object_set_new(j, "ngsim_share", sh);
        char *text = json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(6));
        if (text != NULL) {
            printf("%s\n", text);
            free(text);
        }
        json_decref(j);
    }
    for (int i = 0; i < lanes; i++) {
        cp_stitch_free(&res[i]);
    }
    cp_ngsim_free(&data);
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    return CP_EXIT_OK;
}
