/* ngsim.c: reader of the NGSIM lane-vehicles CSV (see ngsim.h). */
#include "ngsim.h"

#include "cp_buf.h"
#include "cp_lines.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HEADER "vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m"
#define N_FIELDS 7
#define T_TOL_S 1e-6 /* the file's t_s has one decimal; this absorbs the rounding */

void cp_ngsim_free(cp_ngsim_data *data) {
    if (data == NULL) {
        return;
    }
    for (size_t i = 0; i < data->n_vehicles; i++) {
        free(data->vehicles[i].v_mps);
        free(data->vehicles[i].a_mps2);
    }
    free(data->vehicles);
    memset(data, 0, sizeof *data);
}

/* Splits a line into N_FIELDS numbers. Returns the index of the first bad field, or -1. */
static int parse_fields(char *buf, double *x) {
    char *p = buf;
    for (int i = 0; i < N_FIELDS; i++) {
        char *end = NULL;
        errno = 0;
        x[i] = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(x[i])) {
            return i;
        }
        if (i < N_FIELDS - 1) {
            if (*end != ',') {
                return i;
            }
            p = end + 1;
        } else {
            while (*end == '\r' || *end == '\n' || *end == ' ' || *end == '\t') {
                end++;
            }
            if (*end != '\0') {
                return i;
            }
        }
    }
    return -1;
}

static int push_vehicle(cp_ngsim_data *data, size_t *cap) {
    if (data->n_vehicles == *cap) {
        size_t nc = *cap ? *cap * 2 : 64;
        cp_ngsim_vehicle *nv = realloc(data->vehicles, nc * sizeof *nv);
        if (nv == NULL) {
            return CP_ENOMEM;
        }
        data->vehicles = nv;
        *cap = nc;
    }
    memset(&data->vehicles[data->n_vehicles], 0, sizeof data->vehicles[0]);
    data->n_vehicles++;
    return CP_OK;
}

static int push_sample(cp_ngsim_vehicle *v, size_t *cap, double v_mps, double a_mps2) {
    return cp_buf_push2(&v->v_mps, &v->a_mps2, &v->n, cap, 512, v_mps, a_mps2);
}

static int seen_before(const cp_ngsim_data *data, int id) {
    for (size_t i = 0; i + 1 < data->n_vehicles; i++) {
        if (data->vehicles[i].id == id) {
            return 1;
        }
    }
    return 0;
}

int cp_ngsim_load(cp_ngsim_data *data, const char *path, cp_diag *d) {
    static const char *const names[N_FIELDS] = {"vehicle_id", "ngsim_lane", "t_s", "y_m",
                                                "v_mps", "a_mps2", "length_m"};
    memset(data, 0, sizeof *data);
    cp_lines r;
    int rc = cp_lines_open(&r, path, d);
    if (rc != CP_OK) {
        return rc;
    }
    char *buf = r.buf;
    int line = 0;
    size_t vcap = 0, scap = 0;
    for (;;) {
        rc = cp_lines_next(&r, d);
        if (rc <= 0) {
            break;
        }
        line = r.line;
        if (line == 1) {
            if (strncmp(buf, HEADER, strlen(HEADER)) != 0 ||
                strspn(buf + strlen(HEADER), "\r\n") != strlen(buf + strlen(HEADER))) {
                rc = cp_diag_set(d, CP_EINVAL, path, line, "expected the header '%s'",
                                 HEADER);
                goto fail;
            }
            continue;
        }
        if (buf[0] == '\n' || buf[0] == '\r') {
            continue;
        }
        double x[N_FIELDS];
        int bad = parse_fields(buf, x);
        if (bad >= 0) {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "field %d (%s) is missing or not a "
                             "finite number; expected %d comma-separated numbers", bad + 1,
                             names[bad], N_FIELDS);
            goto fail;
        }
        /* Range first: converting a double outside int's range is undefined behaviour
        ** (found by tests/fuzz/fuzz_ngsim.c). */
        if (!(x[0] >= (double)INT_MIN && x[0] <= (double)INT_MAX) ||
            !(x[1] >= 1.0 && x[1] <= (double)CP_NGSIM_LANES)) {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "vehicle_id must be an integer and "
                             "ngsim_lane one of 1..%d", CP_NGSIM_LANES);
            goto fail;
        }
        int id = (int)x[0], lane = (int)x[1];
        if (x[0] != (double)id || x[1] != (double)lane || lane < 1 ||
            lane > CP_NGSIM_LANES) {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "vehicle_id must be an integer and "
                             "ngsim_lane one of 1..%d", CP_NGSIM_LANES);
            goto fail;
        }
        if (x[4] < 0.0 || x[6] <= 0.0) {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "negative speed or non-positive "
                             "length");
            goto fail;
        }
        cp_ngsim_vehicle *cur =
            data->n_vehicles ? &data->vehicles[data->n_vehicles - 1] : NULL;
        if (cur == NULL || cur->id != id) {
            rc = push_vehicle(data, &vcap);
            if (rc != CP_OK) {
                cp_diag_set(d, rc, path, line, "out of memory");
                goto fail;
            }
            if (seen_before(data, id)) {
                rc = cp_diag_set(d, CP_EINVAL, path, line, "the rows of vehicle %d are not "
                                 "contiguous", id);
                goto fail;
            }
            cur = &data->vehicles[data->n_vehicles - 1];
            cur->id = id;
            cur->lane = lane;
            cur->length_m = x[6];
            scap = 0;
        }
        if (lane != cur->lane) {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "vehicle %d changes lane", id);
            goto fail;
        }
        if (fabs(x[2] - (double)cur->n * CP_NGSIM_DT_S) > T_TOL_S) {
            rc = cp_diag_set(d, CP_EINVAL, path, line,
                             "vehicle %d: t_s = %g, expected %.1f (samples every %g s)", id,
                             x[2], (double)cur->n * CP_NGSIM_DT_S, CP_NGSIM_DT_S);
            goto fail;
        }
        rc = push_sample(cur, &scap, x[4], x[5]);
        if (rc != CP_OK) {
            cp_diag_set(d, rc, path, line, "out of memory");
            goto fail;
        }
    }
    if (rc < 0) {
        goto fail;
    }
    if (data->n_vehicles == 0) {
        rc = cp_diag_set(d, CP_EINVAL, path, r.line, "no data rows");
        goto fail;
    }
    cp_lines_close(&r);
    return CP_OK;
fail:
    cp_lines_close(&r);
    cp_ngsim_free(data);
    return rc;
}

size_t cp_ngsim_lane_vehicles(const cp_ngsim_data *data, int lane,
                              const cp_ngsim_vehicle **out, size_t cap) {
    size_t n = 0;
    for (size_t i = 0; i < data->n_vehicles; i++) {
        if (data->vehicles[i].lane == lane) {
            if (n < cap) {
                out[n] = &data->vehicles[i];
            }
            n++;
        }
    }
    return n;
}
