/* v2v.c: V2V messages through a per-sender ring (see v2v.h, spec 3.1). */
#include "v2v.h"

#include <math.h>

/* Tick times are sums of dt; this absorbs their rounding when comparing times. */
#define CP_V2V_TIME_EPS_S 1e-9

cp_v2v_params cp_v2v_defaults(void) {
    cp_v2v_params p = {.gps_sd_m = 1.0, .latency_steps = 0, .loss_prob = 0.0,
                       .max_age_s = 0.3, .range_m = 300.0};
    return p;
}

int cp_v2v_check(const cp_v2v_params *p, cp_diag *d) {
    if (!(p->gps_sd_m >= 0.0 && p->gps_sd_m <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "v2v gps_sd_m = %g is outside [0, 10]",
                           p->gps_sd_m);
    }
    if (p->latency_steps < 0 || p->latency_steps > CP_V2V_RING - 2) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "v2v latency_steps = %d is outside [0, %d]", p->latency_steps,
                           CP_V2V_RING - 2);
    }
    if (!(p->loss_prob >= 0.0 && p->loss_prob <= 1.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "v2v loss_prob = %g is outside [0, 1]",
                           p->loss_prob);
    }
    if (!(p->max_age_s > 0.0 && p->max_age_s <= 10.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "v2v max_age_s = %g is outside (0, 10]",
                           p->max_age_s);
    }
    if (!(p->range_m > 0.0 && p->range_m <= 5000.0)) {
        return cp_diag_set(d, CP_EINVAL, NULL, 0, "v2v range_m = %g is outside (0, 5000]",
                           p->range_m);
    }
    return CP_OK;
}

void cp_v2v_channel_init(cp_v2v_channel *ch, const cp_v2v_params *p, int sender,
                         uint64_t run_seed, double dt_s) {
    ch->sender = sender;
    ch->latency_s = p->latency_steps * dt_s;
    ch->next = 0;
    ch->count = 0;
    for (int i = 0; i < CP_V2V_RING; i++) {
        ch->ring[i] = (cp_v2v_msg){.sender = sender};
    }
    cp_rng_seed(&ch->gps_rng, run_seed, cp_rng_stream(CP_RNG_GPS, (uint64_t)sender));
    cp_rng_seed(&ch->loss_rng, run_seed, cp_rng_stream(CP_RNG_V2V_LOSS, (uint64_t)sender));
}

int cp_v2v_send(cp_v2v_channel *ch, const cp_v2v_params *p, double t_s, double x_m,
                double y_m, double v_mps, double a_mps2, cp_v2v_msg *msg_out) {
    cp_v2v_msg m = {.sender = ch->sender, .t_send_s = t_s, .v_mps = v_mps,
                    .a_mps2 = a_mps2};
    m.x_m = x_m + p->gps_sd_m * cp_rng_normal(&ch->gps_rng);
    m.y_m = y_m + p->gps_sd_m * cp_rng_normal(&ch->gps_rng);
    /* Always draw, so that the loss stream advances once per tick whatever loss_prob is. */
    int lost = cp_rng_u01(&ch->loss_rng) < p->loss_prob;
    if (msg_out != NULL) {
        *msg_out = m;
    }
    if (lost) {
        return 0;
    }
    ch->ring[ch->next] = m;
    ch->next = (ch->next + 1) % CP_V2V_RING;
    if (ch->count < CP_V2V_RING) {
        ch->count++;
    }
    return 1;
}

int cp_v2v_latest(const cp_v2v_channel *ch, double t_s, cp_v2v_msg *out, double *age_s) {
    /* Walk from the newest message back; the first one already delivered is the answer. */
    for (int i = 1; i <= ch->count; i++) {
        const cp_v2v_msg *m = &ch->ring[(ch->next - i + CP_V2V_RING) % CP_V2V_RING];
        if (m->t_send_s + ch->latency_s <= t_s + CP_V2V_TIME_EPS_S) {
            *out = *m;
            *age_s = t_s - m->t_send_s;
            return CP_OK;
        }
    }
    return CP_ENOTFOUND;
}

int cp_v2v_is_fresh(const cp_v2v_params *p, double age_s) {
    return age_s <= p->max_age_s + CP_V2V_TIME_EPS_S;
}

int cp_v2v_receive_fresh(const cp_v2v_channel *ch, const cp_v2v_params *p, double t_s,
                         cp_v2v_msg *out) {
    cp_v2v_msg m;
    double age_s;
    if (cp_v2v_latest(ch, t_s, &m, &age_s) != CP_OK || !cp_v2v_is_fresh(p, age_s)) {
        return 0;
    }
    if (out != NULL) {
        *out = m;
    }
    return 1;
}

int cp_v2v_in_range(const cp_v2v_params *p, double x1_m, double y1_m, double x2_m,
                    double y2_m) {
    return hypot(x2_m - x1_m, y2_m - y1_m) <= p->range_m;
}
