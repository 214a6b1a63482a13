/* profile.c: lane-leader speed profiles from CSV (see profile.h). */
#include "profile.h"

#include "cp_buf.h"
#include "cp_lines.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cp_profile_free(cp_profile *p) {
    free(p->t_s);
    free(p->v_mps);
    memset(p, 0, sizeof *p);
}

static int push(cp_profile *p, size_t *cap, double t, double v) {
    return cp_buf_push2(&p->t_s, &p->v_mps, &p->n, cap, 1024, t, v);
}

static int check_sample(const cp_profile *p, double t, double v, const char *path, int line,
                        cp_diag *d) {
    if (!isfinite(t) || !isfinite(v) || v < 0.0 || v > 100.0) {
        return cp_diag_set(d, CP_EINVAL, path, line, "speed %g m/s at t = %g s is not in "
                           "[0, 100]", v, t);
    }
    if (p->n == 0 && fabs(t) > 1e-9) {
        return cp_diag_set(d, CP_EINVAL, path, line, "profile must start at t = 0, not %g", t);
    }
    if (p->n > 0 && !(t > p->t_s[p->n - 1])) {
        return cp_diag_set(d, CP_EINVAL, path, line, "time %g s does not increase", t);
    }
    return CP_OK;
}

int cp_profile_load(cp_profile *p, const char *path, cp_diag *d) {
    memset(p, 0, sizeof *p);
    cp_lines r;
    int rc = cp_lines_open(&r, path, d);
    if (rc != CP_OK) {
        return rc;
    }
    char *buf = r.buf;
    int line = 0;
    size_t cap = 0;
    for (;;) {
        rc = cp_lines_next(&r, d);
        if (rc <= 0) {
            break;
        }
        line = r.line;
        if (line == 1) {
            if (strncmp(buf, "t_s,v_mps", 9) != 0) {
                rc = cp_diag_set(d, CP_EINVAL, path, line, "expected the header 't_s,v_mps'");
                goto fail;
            }
            continue;
        }
        if (buf[0] == '\n' || buf[0] == '\r' || buf[0] == '#') {
            continue;
        }
        char *end = NULL;
        double t = strtod(buf, &end);
        if (end == buf || *end != ',') {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "expected 't_s,v_mps' numbers");
            goto fail;
        }
        char *start = end + 1;
        double v = strtod(start, &end);
        while (*end == ' ' || *end == '\r' || *end == '\n' || *end == '\t') {
            end++;
        }
        if (end == start || *end != '\0') {
            rc = cp_diag_set(d, CP_EINVAL, path, line, "expected 't_s,v_mps' numbers");
            goto fail;
        }
        rc = check_sample(p, t, v, path, line, d);
        if (rc != CP_OK) {
            goto fail;
        }
        rc = push(p, &cap, t, v);
        if (rc != CP_OK) {
            cp_diag_set(d, rc, path, line, "out of memory");
            goto fail;
        }
    }
    if (rc < 0) {
        goto fail;
    }
    if (p->n == 0) {
        rc = cp_diag_set(d, CP_EINVAL, path, r.line, "no samples");
        goto fail;
    }
    cp_lines_close(&r);
    return CP_OK;
fail:
    cp_lines_close(&r);
    cp_profile_free(p);
    return rc;
}

int cp_profile_from_arrays(cp_profile *p, const double *t_s, const double *v_mps, size_t n,
                           cp_diag *d) {
    memset(p, 0, sizeof *p);
    size_t cap = 0;
    for (size_t i = 0; i < n; i++) {
        int rc = check_sample(p, t_s[i], v_mps[i], NULL, 0, d);
        if (rc == CP_OK) {
            rc = push(p, &cap, t_s[i], v_mps[i]);
        }
        if (rc != CP_OK) {
            cp_profile_free(p);
            return rc;
        }
    }
    if (n == 0) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "no samples");
    }
    return CP_OK;
}

double cp_profile_speed(const cp_profile *p, double t_s) {
    if (t_s <= p->t_s[0]) {
        return p->v_mps[0];
    }
    if (t_s >= p->t_s[p->n - 1]) {
        return p->v_mps[p->n - 1];
    }
    /* binary search for the last sample at or before t */
    size_t lo = 0, hi = p->n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (p->t_s[mid] <= t_s) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    double w = (t_s - p->t_s[lo]) / (p->t_s[hi] - p->t_s[lo]);
    return p->v_mps[lo] + w * (p->v_mps[hi] - p->v_mps[lo]);
}

double cp_profile_duration(const cp_profile *p) {
    return p->n ? p->t_s[p->n - 1] : 0.0;
}
