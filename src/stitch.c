/*
** stitch.c: extended lane-leader profiles from NGSIM vehicles (see stitch.h; spec 9).
**
** Bridge geometry. A bridge of duration T ramps the acceleration at the jerk limit J from
** a0 to a plateau p, holds p for h >= 0 and ramps to a1, with |p| <= A. With u = sign(p -
** a0) and w = sign(p - a1) its speed change is
**   dv = u (p^2 - a0^2)/(2J) + p h + w (p^2 - a1^2)/(2J),
**   h = T - (u (p - a0) + w (p - a1))/J,
** i.e. -(u + w)/(2J) p^2 + (T + (u a0 + w a1)/J) p - (u a0^2 + w a1^2)/(2J) - dv = 0.
** For T = N dt, N = 1, 2, ..., each sign pair (u, w) is solved and the first root that is
** consistent with its signs, within [-A, A] and with h >= 0 is the bridge: the shortest
** whole-sample bridge. For a0 = a1 = 0 this is spec 9's trapezoid (u = w = sign(dv)) with
** its plateau lowered just enough to end on a sample, or its triangle (h = 0, peak
** sqrt(J |dv|)); the other sign pairs cover boundary accelerations that would make the
** plain pulse overshoot (a dip before a rise, or a monotone ramp through p).
*/
#include "stitch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const int CP_STITCH_NGSIM_LANE_OF[CP_STITCH_MAX_LANES] = {5, 4, 3, 2, 1};

#define EPS 1e-12

cp_stitch_params cp_stitch_defaults(void) {
    cp_stitch_params p = {.window_mps = 1.0,
                          .min_segment_s = 10.0,
                          .bridge_a_mps2 = 0.2,
                          .bridge_jerk_mps3 = 0.2,
                          .duration_s = 1200.0,
                          .dt_s = CP_NGSIM_DT_S};
    return p;
}

cp_stitch_params cp_stitch_params_from_cfg(const cp_ngsim_cfg *c, double duration_s) {
    cp_stitch_params p = {.window_mps = c->window_mps,
                          .min_segment_s = c->min_segment_s,
                          .bridge_a_mps2 = c->bridge_a_mps2,
                          .bridge_jerk_mps3 = c->bridge_jerk_mps3,
                          .duration_s = duration_s,
                          .dt_s = CP_NGSIM_DT_S};
    return p;
}

int cp_stitch_check(const cp_stitch_params *p, cp_diag *d) {
    if (!(p->window_mps > 0.0 && p->window_mps <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "window_mps = %g is outside (0, 10]",
                           p->window_mps);
    }
    if (!(p->min_segment_s >= 0.0 && p->min_segment_s <= 600.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "min_segment_s = %g is outside [0, 600]",
                           p->min_segment_s);
    }
    if (!(p->bridge_a_mps2 > 0.0 && p->bridge_a_mps2 <= 5.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "bridge_a_mps2 = %g is outside (0, 5]",
                           p->bridge_a_mps2);
    }
    if (!(p->bridge_jerk_mps3 > 0.0 && p->bridge_jerk_mps3 <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "bridge_jerk_mps3 = %g is outside (0, 10]", p->bridge_jerk_mps3);
    }
    if (!(p->duration_s > 0.0 && p->duration_s <= 1e6)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "duration_s = %g is outside (0, 1e6]",
                           p->duration_s);
    }
    if (!(fabs(p->dt_s - CP_NGSIM_DT_S) < 1e-9)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "stitching works at the NGSIM period "
                           "%g s, not dt_s = %g", CP_NGSIM_DT_S, p->dt_s);
    }
    return CP_OK;
}

void cp_stitch_free(cp_stitch_result *r) {
    if (r == NULL) {
        return;
    }
    free(r->t_s);
    free(r->v_mps);
    free(r->segments);
    memset(r, 0, sizeof *r);
}

double cp_stitch_share(const cp_stitch_segment *segs, size_t n_segments,
                       double duration_s) {
    double real_s = 0.0;
    for (size_t i = 0; i < n_segments; i++) {
        if (segs[i].kind != CP_STITCH_REAL) {
            continue;
        }
        double t0 = fmax(segs[i].t0_s, 0.0), t1 = fmin(segs[i].t1_s, duration_s);
        if (t1 > t0) {
            real_s += t1 - t0;
        }
    }
    return real_s / duration_s;
}

/* A planned bridge: a ramp from a0 to the plateau p, a hold, a ramp from p to a1. */
typedef struct bridge_plan {
    int n_steps;      /* duration = n_steps dt [-] */
    double a0, p;     /* start and plateau acceleration [m/s^2] */
    double u, w;      /* sign(p - a0), sign(p - a1) [-] */
    double t1, h, t3; /* ramp, hold, ramp [s] */
    double jerk;      /* J [m/s^3] */
} bridge_plan;

/* Plans the shortest whole-sample bridge from acceleration a0 to a1 (both in [-A, A]) with
** speed change dv (see the file comment). Returns 1 when one exists within max_steps. */
static int plan_bridge(bridge_plan *b, double a0, double a1, double dv, double A, double J,
                       double dt, int max_steps) {
    static const double signs[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
    for (int n = 1; n <= max_steps; n++) {
        double T = n * dt;
        for (int c = 0; c < 4; c++) {
            double u = signs[c][0], w = signs[c][1];
            double al = -(u + w) / (2.0 * J), be = T + (u * a0 + w * a1) / J;
            double ga = -(u * a0 * a0 + w * a1 * a1) / (2.0 * J) - dv;
            double roots[2];
            int nr = 0;
            if (al == 0.0) {
                roots[nr++] = -ga / be;
            } else {
                double disc = be * be - 4.0 * al * ga;
                if (disc < 0.0) {
                    continue;
                }
                double q = sqrt(disc);
                roots[nr++] = (-be + q) / (2.0 * al);
                roots[nr++] = (-be - q) / (2.0 * al);
            }
            for (int k = 0; k < nr; k++) {
                double p = roots[k];
                if (!isfinite(p) || fabs(p) > A + EPS || u * (p - a0) < -EPS ||
                    w * (p - a1) < -EPS) {
                    continue;
                }
                double t1 = fabs(p - a0) / J, t3 = fabs(p - a1) / J, h = T - t1 - t3;
                if (h < -1e-9) {
                    continue;
                }
                *b = (bridge_plan){.n_steps = n, .a0 = a0, .p = p, .u = u, .w = w, .t1 = t1,
                                   .h = fmax(h, 0.0), .t3 = t3, .jerk = J};
                return 1;
            }
        }
    }
    return 0;
}

/* Speed change [m/s] of a planned bridge over its first tau seconds. */
static double bridge_dv(const bridge_plan *b, double tau) {
    double u = fmin(tau, b->t1);
    double dv = b->a0 * u + 0.5 * b->u * b->jerk * u * u;
    if (tau > b->t1) {
        u = fmin(tau - b->t1, b->h);
        dv += b->p * u;
    }
    if (tau > b->t1 + b->h) {
        u = fmin(tau - b->t1 - b->h, b->t3);
        dv += b->p * u - 0.5 * b->w * b->jerk * u * u;
    }
    return dv;
}

/* The acceleration [m/s^2] of the sample interval after sample k (the start of a piece)
** and before it (the end of a piece). Junctions use these, not the file's a_mps2, so that
** a bridge starts and ends at exactly the acceleration the profile's samples have. */
static double a_after(const cp_ngsim_vehicle *v, size_t k, double dt) {
    return k + 1 < v->n ? (v->v_mps[k + 1] - v->v_mps[k]) / dt : 0.0;
}

static double a_before(const cp_ngsim_vehicle *v, size_t k, double dt) {
    return k > 0 ? (v->v_mps[k] - v->v_mps[k - 1]) / dt : 0.0;
}

/* Growing sample and segment buffers of a profile under construction. */
typedef struct builder {
    double *v;
    size_t n, cap;
    cp_stitch_segment *seg;
    size_t n_seg, seg_cap;
} builder;

static int push_v(builder *b, double v) {
    if (b->n == b->cap) {
        size_t nc = b->cap ? b->cap * 2 : 16384;
        double *nv = realloc(b->v, nc * sizeof *nv);
        if (nv == NULL) {
            return CP_ENOMEM;
        }
        b->v = nv;
        b->cap = nc;
    }
    b->v[b->n++] = v;
    return CP_OK;
}

static int push_seg(builder *b, cp_stitch_segment s) {
    if (b->n_seg == b->seg_cap) {
        size_t nc = b->seg_cap ? b->seg_cap * 2 : 64;
        cp_stitch_segment *ns = realloc(b->seg, nc * sizeof *ns);
        if (ns == NULL) {
            return CP_ENOMEM;
        }
        b->seg = ns;
        b->seg_cap = nc;
    }
    b->seg[b->n_seg++] = s;
    return CP_OK;
}

/* The random vehicle order: a shuffled permutation, reshuffled when used up, never
** starting with the vehicle that ended the previous permutation. */
typedef struct order {
    size_t *idx;
    size_t n, pos;
    long last; /* last drawn index, -1 before the first draw */
} order;

static size_t draw(order *o, cp_rng *rng) {
    if (o->pos == o->n) {
        for (size_t i = o->n - 1; i > 0; i--) {
            size_t j = (size_t)(cp_rng_u01(rng) * (double)(i + 1));
            size_t t = o->idx[i];
            o->idx[i] = o->idx[j];
            o->idx[j] = t;
        }
        if (o->last >= 0 && o->idx[0] == (size_t)o->last) {
            size_t j = 1 + (size_t)(cp_rng_u01(rng) * (double)(o->n - 1));
            o->idx[0] = o->idx[j];
            o->idx[j] = (size_t)o->last;
        }
        o->pos = 0;
    }
    size_t r = o->idx[o->pos++];
    o->last = (long)r;
    return r;
}

/* Where vehicle j's segment goes, given the profile's end (v_e, a_e): [s, e] and the
** bridge. Returns 1 when j can be used. */
static int match(const cp_stitch_params *p, double W, const cp_ngsim_vehicle *j,
                 double v_e, double a_e, long min_steps, size_t *s_out, size_t *e_out,
                 bridge_plan *bp) {
    const double A = p->bridge_a_mps2, J = p->bridge_jerk_mps3;
    /* generous: two full ramps each way, and a plateau for the window plus ramp losses */
    const int max_steps = (int)ceil((8.0 * A / J + (2.0 * W + 4.0 * A * A / J) / A) /
                                    p->dt_s) + 10;
    long kmin = -1, kmax = -1;
    for (size_t k = 0; k < j->n; k++) {
        if (fabs(j->v_mps[k] - v_e) <= W) {
            if (kmin < 0) {
                kmin = (long)k;
            }
            kmax = (long)k;
        }
    }
    if (kmin < 0 || kmax - kmin < min_steps) {
        return 0;
    }
    long e = kmax;
    while (e > kmin && (fabs(a_before(j, (size_t)e, p->dt_s)) > A ||
                        fabs(j->v_mps[e] - v_e) > W)) {
        e--;
    }
    for (long s = kmin; e - s >= min_steps; s++) {
        double a_s = a_after(j, (size_t)s, p->dt_s);
        if (fabs(j->v_mps[s] - v_e) > W || fabs(a_s) > A) {
            continue;
        }
        if (plan_bridge(bp, a_e, a_s, j->v_mps[s] - v_e, A, J, p->dt_s,
                        max_steps)) {
            *s_out = (size_t)s;
            *e_out = (size_t)e;
            return 1;
        }
    }
    return 0;
}

/* Ends the profile's last real piece (from vehicle v) CP_STITCH_PULL_BACK_S earlier, or
** further back to a sample with |a| <= A, keeping it at least min_steps long. Returns 1
** when it did, with *a_e the acceleration at the new end. */
static int pull_back(builder *b, const cp_ngsim_vehicle *v, const cp_stitch_params *p,
                     long min_steps, double *a_e) {
    cp_stitch_segment *seg = &b->seg[b->n_seg - 1];
    const double dt = p->dt_s;
    long src0 = llround(seg->src_t0_s / dt);
    long len = llround((seg->t1_s - seg->t0_s) / dt);
    long cut = llround(CP_STITCH_PULL_BACK_S / dt);
    while (len - cut >= min_steps &&
           fabs(a_before(v, (size_t)(src0 + len - cut), dt)) > p->bridge_a_mps2) {
        cut++;
    }
    if (len - cut < min_steps || len - cut < 1) {
        return 0;
    }
    b->n -= (size_t)cut;
    seg->t1_s = seg->t0_s + (double)(len - cut) * dt;
    *a_e = a_before(v, (size_t)(src0 + len - cut), dt);
    return 1;
}

int cp_stitch_lane(cp_stitch_result *out, const cp_stitch_params *p,
                   const cp_ngsim_vehicle *const *vehicles, size_t n_vehicles, cp_rng *rng,
                   cp_diag *d) {
    memset(out, 0, sizeof *out);
    int rc = cp_stitch_check(p, d);
    if (rc != CP_OK) {
        return rc;
    }
    if (n_vehicles < 2) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "stitching needs at least two vehicles "
                           "in the lane, found %zu", n_vehicles);
    }
    const double dt = p->dt_s, A = p->bridge_a_mps2;
    const size_t n_total = (size_t)floor(p->duration_s / dt + 1e-9) + 1;
    const long min_steps = (long)ceil(p->min_segment_s / dt - 1e-9);
    builder b = {0};
    order o = {.n = n_vehicles, .pos = n_vehicles, .last = -1};
    o.idx = malloc(n_vehicles * sizeof *o.idx);
    unsigned char *tried = calloc(n_vehicles, 1);
    if (o.idx == NULL || tried == NULL) {
        rc = cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
        goto fail;
    }
    for (size_t i = 0; i < n_vehicles; i++) {
        o.idx[i] = i;
    }

    /* The first vehicle's whole record, cut after its last sample with |a| <= A. */
    size_t last_used = 0, n_tried = 0;
    for (;;) {
        size_t j = draw(&o, rng);
        const cp_ngsim_vehicle *v = vehicles[j];
        long e = (long)v->n - 1;
        while (e >= 1 && fabs(a_before(v, (size_t)e, dt)) > A) {
            e--;
        }
        if (e >= min_steps && e >= 1) {
            for (long k = 0; k <= e; k++) {
                rc = push_v(&b, v->v_mps[k]);
                if (rc != CP_OK) {
                    goto nomem;
                }
            }
            cp_stitch_segment seg = {.kind = CP_STITCH_REAL, .vehicle_id = v->id,
                                     .t0_s = 0.0, .t1_s = (double)e * dt, .src_t0_s = 0.0};
            rc = push_seg(&b, seg);
            if (rc != CP_OK) {
                goto nomem;
            }
            last_used = j;
            break;
        }
        if (!tried[j]) {
            tried[j] = 1;
            n_tried++;
        }
        if (n_tried == n_vehicles) {
            rc = cp_diag_set(d, CP_ENOTFOUND, NULL, 0, "no vehicle has %g s with |a| <= %g "
                             "m/s^2 to start the profile", p->min_segment_s, A);
            goto fail;
        }
    }

    memset(tried, 0, n_vehicles);
    n_tried = 0;
    int widen = 1; /* the window in use is widen * window_mps */
    size_t n_widened = 0, n_pulled = 0;
    double a_e = a_before(vehicles[last_used], (size_t)llround(b.seg[0].t1_s / dt), dt);
    while (b.n < n_total) {
        size_t j = draw(&o, rng);
        double v_e = b.v[b.n - 1];
        size_t s = 0, e = 0;
        bridge_plan bp;
        if (j == last_used || !match(p, widen * p->window_mps, vehicles[j], v_e, a_e,
                                     min_steps, &s, &e, &bp)) {
            if (!tried[j]) {
                tried[j] = 1;
                n_tried++;
            }
            if (n_tried == n_vehicles && widen == 1 &&
                pull_back(&b, vehicles[last_used], p, min_steps, &a_e)) {
                /* Nothing matches: end the last real piece earlier and try again. */
                n_pulled++;
                memset(tried, 0, n_vehicles);
                n_tried = 0;
            } else if (n_tried == n_vehicles) {
                /* Nothing matches at this window: widen it for this junction only. */
                if (widen == CP_STITCH_MAX_WIDEN) {
                    rc = cp_diag_set(d, CP_ENOTFOUND, NULL, 0,
                                     "at t = %.1f s no vehicle of the lane matches "
                                     "v = %.2f m/s within %g m/s for %g s",
                                     (double)(b.n - 1) * dt, v_e, widen * p->window_mps,
                                     p->min_segment_s);
                    goto fail;
                }
                widen++;
                memset(tried, 0, n_vehicles);
                n_tried = 0;
            }
            continue;
        }
        if (widen > 1) {
            n_widened++;
        }
        const cp_ngsim_vehicle *v = vehicles[j];
        double t_e = (double)(b.n - 1) * dt;
        for (int k = 1; k < bp.n_steps; k++) {
            rc = push_v(&b, fmax(0.0, v_e + bridge_dv(&bp, k * dt)));
            if (rc != CP_OK) {
                goto nomem;
            }
        }
        double t_s0 = t_e + bp.n_steps * dt;
        cp_stitch_segment br = {.kind = CP_STITCH_BRIDGE, .vehicle_id = v->id, .t0_s = t_e,
                                .t1_s = t_s0, .src_t0_s = 0.0};
        cp_stitch_segment re = {.kind = CP_STITCH_REAL, .vehicle_id = v->id, .t0_s = t_s0,
                                .t1_s = t_s0 + (double)(e - s) * dt,
                                .src_t0_s = (double)s * dt};
        rc = push_seg(&b, br);
        if (rc == CP_OK) {
            rc = push_seg(&b, re);
        }
        for (size_t k = s; rc == CP_OK && k <= e; k++) {
            rc = push_v(&b, v->v_mps[k]);
        }
        if (rc != CP_OK) {
            goto nomem;
        }
        a_e = a_before(v, e, dt);
        last_used = j;
        memset(tried, 0, n_vehicles);
        n_tried = 0;
        widen = 1;
    }

    /* Truncate to the duration. */
    b.n = n_total;
    double t_end = (double)(n_total - 1) * dt;
    size_t keep = 0;
    while (keep < b.n_seg && b.seg[keep].t0_s < t_end - 1e-9) {
        keep++;
    }
    if (keep == 0) {
        keep = 1; /* a one-sample profile: its only piece */
    }
    b.n_seg = keep;
    b.seg[keep - 1].t1_s = fmin(b.seg[keep - 1].t1_s, t_end);

    out->t_s = malloc(n_total * sizeof *out->t_s);
    if (out->t_s == NULL) {
        goto nomem;
    }
    for (size_t k = 0; k < n_total; k++) {
        out->t_s[k] = (double)k * dt;
    }
    out->n = n_total;
    out->v_mps = b.v;
    out->segments = b.seg;
    out->n_segments = b.n_seg;
    out->n_widened = n_widened;
    out->n_pulled_back = n_pulled;
    out->ngsim_share = t_end > 0.0 ? cp_stitch_share(b.seg, b.n_seg, t_end) : 1.0;
    free(o.idx);
    free(tried);
    return CP_OK;
nomem:
    rc = cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
fail:
    free(b.v);
    free(b.seg);
    free(o.idx);
    free(tried);
    cp_stitch_free(out);
    return rc;
}

int cp_stitch_lanes(cp_stitch_result *results, const cp_ngsim_data *data, int lanes,
                    uint64_t seed, const cp_stitch_params *p, cp_diag *d) {
    if (lanes < 1 || lanes > CP_STITCH_MAX_LANES) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "lanes = %d: NGSIM stitching covers 1 to "
                           "%d lanes", lanes, CP_STITCH_MAX_LANES);
    }
    for (int i = 0; i < lanes; i++) {
        memset(&results[i], 0, sizeof results[i]);
    }
    const cp_ngsim_vehicle **vs = malloc(data->n_vehicles * sizeof *vs);
    if (vs == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    int rc = CP_OK;
    for (int i = 0; i < lanes && rc == CP_OK; i++) {
        int ngsim_lane = CP_STITCH_NGSIM_LANE_OF[i];
        size_t n = cp_ngsim_lane_vehicles(data, ngsim_lane, vs, data->n_vehicles);
        cp_rng r;
        cp_rng_seed(&r, seed, cp_rng_stream(CP_RNG_STITCH, (uint64_t)i));
        rc = cp_stitch_lane(&results[i], p, vs, n, &r, d);
        if (rc != CP_OK) {
            char msg[sizeof d->msg];
            snprintf(msg, sizeof msg, "%s", d != NULL ? d->msg : "");
            cp_diag_set(d, rc, NULL, 0, "lane %d (NGSIM lane %d), seed %llu: %.400s", i,
                        ngsim_lane, (unsigned long long)seed, msg);
        }
    }
    free(vs);
    if (rc != CP_OK) {
        for (int i = 0; i < lanes; i++) {
            cp_stitch_free(&results[i]);
        }
    }
    return rc;
}

/* Linear interpolation of a stitched profile at time t_s. */
static double interp(const cp_stitch_result *r, double dt, double t_s) {
    double x = t_s / dt;
    if (fabs(x - nearbyint(x)) < 1e-9) {
        x = nearbyint(x); /* on a sample: its value exactly */
    }
    size_t k = (size_t)floor(x);
    if (k + 1 >= r->n) {
        return r->v_mps[r->n - 1];
    }
    double f = x - (double)k;
    return r->v_mps[k] + f * (r->v_mps[k + 1] - r->v_mps[k]);
}

int cp_ngsim_lane_profiles_p(const char *vehicles_csv, int lanes, uint64_t seed,
                             const cp_stitch_params *p, double dt_s, cp_profile *out,
                             double *ngsim_share_out, cp_diag *d) {
    if (lanes < 1 || lanes > CP_STITCH_MAX_LANES) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "lanes = %d: NGSIM stitching covers 1 to "
                           "%d lanes", lanes, CP_STITCH_MAX_LANES);
    }
    if (!(dt_s > 0.0 && dt_s <= p->duration_s)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "dt_s = %g is outside (0, duration]",
                           dt_s);
    }
    for (int i = 0; i < lanes; i++) {
        memset(&out[i], 0, sizeof out[i]);
    }
    cp_ngsim_data data;
    int rc = cp_ngsim_load(&data, vehicles_csv, d);
    if (rc != CP_OK) {
        return rc;
    }
    cp_stitch_result res[CP_STITCH_MAX_LANES];
    rc = cp_stitch_lanes(res, &data, lanes, seed, p, d);
    cp_ngsim_free(&data);
    if (rc != CP_OK) {
        return rc;
    }
    size_t n = (size_t)floor(p->duration_s / dt_s + 1e-9) + 1;
    double *t = malloc(n * sizeof *t), *v = malloc(n * sizeof *v);
    if (t == NULL || v == NULL) {
        rc = cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    for (int i = 0; i < lanes && rc == CP_OK; i++) {
        for (size_t k = 0; k < n; k++) {
            t[k] = (double)k * dt_s;
            v[k] = interp(&res[i], p->dt_s, t[k]);
        }
        rc = cp_profile_from_arrays(&out[i], t, v, n, d);
        if (ngsim_share_out != NULL) {
            ngsim_share_out[i] = res[i].ngsim_share;
        }
    }
    free(t);
    free(v);
    for (int i = 0; i < lanes; i++) {
        cp_stitch_free(&res[i]);
        if (rc != CP_OK) {
            cp_profile_free(&out[i]);
        }
    }
    return rc;
}

int cp_ngsim_lane_profiles(const char *vehicles_csv, int lanes, uint64_t seed,
                           double duration_s, double dt_s, cp_profile *out,
                           double *ngsim_share_out, cp_diag *d) {
    cp_stitch_params p = cp_stitch_defaults();
    p.duration_s = duration_s;
    return cp_ngsim_lane_profiles_p(vehicles_csv, lanes, seed, &p, dt_s, out,
                                    ngsim_share_out, d);
}
