/*
** v2v.h: V2V basic safety messages and a per-sender channel (spec 3.1, 1.5 item 4).
**
** Every connected vehicle (CAV types and CHVs) broadcasts one message per tick: its index,
** the send time, a GPS fix of its front bumper (true position plus N(0, gps_sd_m^2) on each
** axis, spec 3.1), its exact speed and its exact acceleration. Each sender owns one
** cp_v2v_channel, a fixed ring of the last CP_V2V_RING messages that were not lost, plus
** its two random streams: GPS noise (CP_RNG_GPS, sender index) and loss (CP_RNG_V2V_LOSS,
** sender index), both seeded from the run seed, so one sender's draws never depend on
** another's.
** A message sent at tick k is delivered latency_steps ticks later (0 by default: the spec
** assumes no extra latency) and is dropped with probability loss_prob (0 by default).
**
** A receiver asks for the latest delivered message of a sender at time t together with its
** age; a message is fresh when its age is at most max_age_s. A planner whose message is
** stale or missing falls back to ACC (planner.h). Nothing is allocated after
** cp_v2v_channel_init; the channel is plain caller-owned memory.
*/
#ifndef CP_V2V_H
#define CP_V2V_H

#include <stdint.h>

#include "cp_err.h"
#include "cp_rng.h"

/* Messages a channel remembers; latency_steps must be at most CP_V2V_RING - 2 so that the
** newest deliverable message is always still in the ring. */
#define CP_V2V_RING 16

typedef struct cp_v2v_params {
    double gps_sd_m;    /* GPS error std per axis [m] [0, 10], paper III-B: 1 */
    int latency_steps;  /* delivery delay [ticks] [0, CP_V2V_RING - 2], spec 1.5: 0 */
    double loss_prob;   /* probability a message is lost [-] [0, 1], chosen: 0 */
    double max_age_s;   /* oldest message a planner still uses [s] (0, 10], chosen: 0.3 */
    double range_m;     /* communication range [m] (0, 5000], spec 3.3: 300 */
} cp_v2v_params;

/* One broadcast message (what the receiver sees). */
typedef struct cp_v2v_msg {
    int sender;         /* index of the sending vehicle [-] */
    double t_send_s;    /* simulation time the message was sent [s] */
    double x_m;         /* GPS x of the front bumper, with noise [m] */
    double y_m;         /* GPS y of the front bumper, with noise [m] */
    double v_mps;       /* exact speed [m/s] */
    double a_mps2;      /* exact acceleration [m/s^2] */
} cp_v2v_msg;

/* The channel of one sender. Fields are private to v2v.c; read them only through the
** functions below. */
typedef struct cp_v2v_channel {
    int sender;
    double latency_s;               /* latency_steps * dt [s] */
    cp_v2v_msg ring[CP_V2V_RING];   /* received messages, oldest overwritten first */
    int next;                       /* slot the next message goes into */
    int count;                      /* messages held, <= CP_V2V_RING */
    cp_rng gps_rng;                 /* stream CP_RNG_GPS, sender */
    cp_rng loss_rng;                /* stream CP_RNG_V2V_LOSS, sender */
} cp_v2v_channel;

/* The defaults: gps_sd_m 1, latency_steps 0, loss_prob 0, max_age_s 0.3, range_m 300. */
cp_v2v_params cp_v2v_defaults(void);

/* Checks every range above. Returns CP_OK or CP_EINVAL with the reason in d. */
int cp_v2v_check(const cp_v2v_params *p, cp_diag *d);

/* Initialises ch, empty, for vehicle `sender`, with its GPS and loss streams seeded from
** run_seed. dt_s is the tick length [s]. p must have passed cp_v2v_check. */
void cp_v2v_channel_init(cp_v2v_channel *ch, const cp_v2v_params *p, int sender,
                         uint64_t run_seed, double dt_s);

/* Broadcasts the sender's state at time t_s: true front-bumper position (x_m, y_m), speed
** and acceleration. Draws the two GPS errors and the loss decision every call (so the GPS
** sequence does not depend on losses). If msg_out is not NULL it receives the message as
** sent, GPS noise included. Returns 1 when the message entered the channel, 0 when it was
** lost. Calls must come with non-decreasing t_s. */
int cp_v2v_send(cp_v2v_channel *ch, const cp_v2v_params *p, double t_s, double x_m,
                double y_m, double v_mps, double a_mps2, cp_v2v_msg *msg_out);

/* Finds the newest message of this channel that has been delivered by time t_s (sent at
** or before t_s - latency). On success fills *out and *age_s = t_s - out->t_send_s [s] and
** returns CP_OK; returns CP_ENOTFOUND when no message has been delivered yet. */
int cp_v2v_latest(const cp_v2v_channel *ch, double t_s, cp_v2v_msg *out, double *age_s);

/* 1 when a message of age age_s [s] is fresh (age <= max_age_s, with a 1e-9 s allowance
** for rounding of tick times), else 0. */
int cp_v2v_is_fresh(const cp_v2v_params *p, double age_s);

/* Convenience for planners: 1 when the channel holds a fresh message at t_s (copied to
** *out, which may be NULL), 0 when the latest message is stale or there is none. */
int cp_v2v_receive_fresh(const cp_v2v_channel *ch, const cp_v2v_params *p, double t_s,
                         cp_v2v_msg *out);

/* 1 when two positions (e.g. two GPS fixes) are within range_m of each other, else 0. */
int cp_v2v_in_range(const cp_v2v_params *p, double x1_m, double y1_m, double x2_m,
                    double y2_m);

#endif
