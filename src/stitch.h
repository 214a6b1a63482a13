/*
** stitch.h: extended lane-leader speed profiles stitched from NGSIM vehicles (spec 9,
** paper III-C "Extended NGSIM-Based Simulation for Long-Distance Travel").
**
** For one simulated lane and one seed, the lane's NGSIM vehicles are put in a random order
** (stream CP_RNG_STITCH, index = simulated lane; when the order is used up it is
** reshuffled, and the same vehicle never comes twice in a row). The profile P starts with
** the first vehicle's whole record. Then, while P is shorter than the duration, with
** (v_e, a_e) the last speed and acceleration of P and j the next vehicle:
**   K = {k : |v_j[k] - v_e| <= window}; skip j when K is empty or spans < min_segment;
**   S = v_j[min K .. max K];
**   B = a bridge from (v_e, a_e) to (S[0], a_j at S[0]): the acceleration ramps at the jerk
**       limit to a plateau of at most the bridge acceleration, holds, and ramps to a_S[0]
**       (a trapezoid, or a triangle when the speed step is too small for a full plateau);
**   when the boundary accelerations make every such pulse overshoot, the start of S is
**       advanced sample by sample (the paper's "adjust the initial speed of vehicle i");
**   P = P + B + S.
** P is truncated to the duration. Bridges last a whole number of samples, so every real
** sample of S keeps its NGSIM value exactly.
**
** Chosen readings, which depart from spec 9 where it is silent or inconsistent:
**  - a_e and a_S[0] are the accelerations of the sample intervals next to the junction
**    (speed differences over dt), not the file's a_mps2 column, so that the acceleration
**    is continuous across a junction to within J dt / 2.
**  - A bridge must start at a_e and end at a_S[0] with |a| <= bridge_a_mps2 throughout, so
**    both must satisfy |a| <= bridge_a_mps2: the segment's start is advanced (within K) to
**    the first sample where that holds, and its end pulled back from max K to the last
**    sample of K where it holds (the first vehicle's record is cut likewise). The segment must
**    still be at least min_segment_s long. Spec 9 leaves |a| > 0.2 m/s^2 at a boundary
**    unspecified; without this the bridge limits could not hold, or the acceleration would
**    jump at every junction.
**  - The pulse's plateau is lowered (or the triangle's peak) so that the bridge lasts the
**    smallest whole number of samples that fits; the other shapes with one plateau (a dip
**    before a rise, a monotone ramp through the plateau) are tried too, which avoids long
**    bridges and advances when the boundary accelerations are near the limit.
**  - A vehicle that was the last one used is skipped when it comes up again right away (so
**    no vehicle follows itself in P even across a skipped draw).
**  - When no vehicle of the lane matches (every one tried), spec 9 does not say what to
**    do. It happens on the US-101 data: a lane has only 16-24 usable vehicles, most of
**    them speed up along the 640 m, and the end speed random-walks towards the top of
**    their speed range. First the end of P's last real piece is pulled back by
**    CP_STITCH_PULL_BACK_S (further, to a sample with |a| <= bridge_a_mps2) and the match
**    retried, as long as that piece stays min_segment_s long (the paper's "adjust the
**    final ... of vehicle j"). When that is exhausted, the window is widened to 2, 3, ...
**    times window_mps for that one junction (a longer bridge; the segment's end is then
**    the last sample within the widened window) and reset afterwards. Only beyond
**    CP_STITCH_MAX_WIDEN windows does the call fail, with CP_ENOTFOUND.
*/
#ifndef CP_STITCH_H
#define CP_STITCH_H

#include <stddef.h>
#include <stdint.h>

#include "config.h"
#include "cp_err.h"
#include "cp_rng.h"
#include "ngsim.h"
#include "profile.h"

/* Simulated lane i (0 = rightmost) takes its leader from NGSIM lane
** CP_STITCH_NGSIM_LANE_OF[i]: 0 -> 5 (rightmost) .. 4 -> 1 (leftmost). There is no
** configuration key for this mapping. */
#define CP_STITCH_MAX_LANES CP_NGSIM_LANES
#define CP_STITCH_MAX_WIDEN 10 /* widest window, in multiples of window_mps [-] */
#define CP_STITCH_PULL_BACK_S 1.0 /* step of pulling a piece's end back [s] */
extern const int CP_STITCH_NGSIM_LANE_OF[CP_STITCH_MAX_LANES];

typedef struct cp_stitch_params {
    double window_mps;       /* matching window on |v_j - v_e| [m/s] (0, 10], paper: 1 */
    double min_segment_s;    /* shortest real segment [s] [0, 600], paper: 10 */
    double bridge_a_mps2;    /* bridge |a| limit [m/s^2] (0, 5], paper: 0.2 */
    double bridge_jerk_mps3; /* bridge |jerk| limit [m/s^3] (0, 10], paper: 0.2 */
    double duration_s;       /* profile length [s] (0, 1e6], paper: 1200 (20 min) */
    double dt_s;             /* sample period [s]; must be the data's, CP_NGSIM_DT_S */
} cp_stitch_params;

typedef enum cp_stitch_kind { CP_STITCH_REAL = 0, CP_STITCH_BRIDGE = 1 } cp_stitch_kind;

/* One piece of a stitched profile. Times are profile times; a piece covers [t0_s, t1_s]. */
typedef struct cp_stitch_segment {
    int kind;            /* cp_stitch_kind */
    int vehicle_id;      /* REAL: the source NGSIM vehicle; BRIDGE: the one it leads to */
    double t0_s, t1_s;   /* profile time [s] */
    double src_t0_s;     /* REAL: time in the source record of the sample at t0_s [s];
                            BRIDGE: 0 */
} cp_stitch_segment;

/* A stitched profile and where each piece came from. */
typedef struct cp_stitch_result {
    size_t n;                      /* samples [-]; t_s[k] = k dt_s */
    double *t_s;                   /* owned */
    double *v_mps;                 /* owned */
    size_t n_segments;
    cp_stitch_segment *segments;   /* owned, in time order, covering [0, t_s[n-1]] */
    double ngsim_share;            /* share of [0, t_s[n-1]] in REAL segments [-] */
    size_t n_widened;              /* junctions that needed a widened window [-] */
    size_t n_pulled_back;          /* times a real piece's end was pulled back [-] */
} cp_stitch_result;

/* The paper's values: window 1 m/s, segments >= 10 s, bridges 0.2 m/s^2 and 0.2 m/s^3,
** 1200 s at 0.1 s. */
cp_stitch_params cp_stitch_defaults(void);

/* The parameters of a [ngsim] configuration section, for a profile of duration_s (sampled
** at the NGSIM period). */
cp_stitch_params cp_stitch_params_from_cfg(const cp_ngsim_cfg *c, double duration_s);

/* Checks ranges (and that dt_s is the NGSIM period); CP_OK or CP_EINVAL with d set. */
int cp_stitch_check(const cp_stitch_params *p, cp_diag *d);

/* Stitches one lane's profile from vehicles[0 .. n_vehicles-1] (at least two; each sampled
** at p->dt_s), drawing the order from rng. out is overwritten; free it with
** cp_stitch_free. Returns CP_OK, CP_EINVAL (bad parameters or fewer than two vehicles),
** CP_ENOTFOUND (no vehicle matches the profile's end speed; see the header comment) or
** CP_ENOMEM; on failure out is left empty. */
int cp_stitch_lane(cp_stitch_result *out, const cp_stitch_params *p,
                   const cp_ngsim_vehicle *const *vehicles, size_t n_vehicles, cp_rng *rng,
                   cp_diag *d);

/* Share [-] of [0, duration_s] that REAL segments cover: the sum of their lengths (clipped
** to [0, duration_s]) over duration_s (> 0). */
double cp_stitch_share(const cp_stitch_segment *segs, size_t n_segments, double duration_s);

/* Frees a result; accepts a zeroed one. */
void cp_stitch_free(cp_stitch_result *r);

/* Stitches lanes 0 .. lanes-1 for a run seed: lane i from NGSIM lane
** CP_STITCH_NGSIM_LANE_OF[i], rng stream cp_rng_stream(CP_RNG_STITCH, i). results[i] is
** overwritten (lanes entries); on failure every entry is left empty. */
int cp_stitch_lanes(cp_stitch_result *results, const cp_ngsim_data *data, int lanes,
                    uint64_t seed, const cp_stitch_params *p, cp_diag *d);

/* The runtime's entry: reads vehicles_csv and fills out[0 .. lanes-1] (zeroed or freed
** profiles; free each with cp_profile_free) with lane profiles of duration_s sampled every
** dt_s, and ngsim_share_out[i] (may be NULL) with each lane's share of real NGSIM time.
** Uses the default stitching parameters (cp_stitch_defaults); cp_ngsim_lane_profiles_p
** takes them from the caller (e.g. cp_stitch_params_from_cfg; its duration_s is used, its
** dt_s must be the NGSIM period). Stitching runs at the NGSIM period; another dt_s is
** served by interpolating the stitched samples linearly.
** lanes is 1..CP_STITCH_MAX_LANES. On failure every out[i] is left empty. */
int cp_ngsim_lane_profiles(const char *vehicles_csv, int lanes, uint64_t seed,
                           double duration_s, double dt_s, cp_profile *out,
                           double *ngsim_share_out, cp_diag *d);
int cp_ngsim_lane_profiles_p(const char *vehicles_csv, int lanes, uint64_t seed,
                             const cp_stitch_params *p, double dt_s, cp_profile *out,
                             double *ngsim_share_out, cp_diag *d);

#endif
