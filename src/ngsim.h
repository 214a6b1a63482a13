/*
** ngsim.h: the NGSIM US-101 lane vehicles, as the stitching of lane-leader profiles reads
** them (spec 9, paper III-C).
**
** Input is sumo_scenarios/us101/data/ngsim_lane_vehicles.csv, written by
** tools/ngsim-extract: header `vehicle_id,ngsim_lane,t_s,y_m,v_mps,a_mps2,length_m`, one
** row per vehicle and 0.1 s frame, a vehicle's rows contiguous and t_s = 0, 0.1, 0.2, ...
** from its first frame.
** Speeds and accelerations are already smoothed (Savitzky-Golay on the positions, see the
** tool). Only vehicles that stay in one mainline lane for their whole record are in the
** file. NGSIM lanes are numbered 1 = leftmost .. 5 = rightmost. The stitching (stitch.h)
** uses v_mps; a_mps2 is kept for other readers. Reference: FHWA (2007), NGSIM US-101
** dataset, FHWA-HRT-07-030.
*/
#ifndef CP_NGSIM_H
#define CP_NGSIM_H

#include <stddef.h>

#include "cp_err.h"

#define CP_NGSIM_DT_S 0.1     /* NGSIM frame period [s] */
#define CP_NGSIM_LANES 5      /* mainline lanes, NGSIM Lane_ID 1..5 */

/* One vehicle's smoothed speed series, sampled every CP_NGSIM_DT_S from its first frame. */
typedef struct cp_ngsim_vehicle {
    int id;          /* NGSIM Vehicle_ID [-] */
    int lane;        /* NGSIM Lane_ID 1 (leftmost) .. 5 (rightmost) [-] */
    double length_m; /* vehicle length [m] */
    size_t n;        /* samples [-] */
    double *v_mps;   /* speed [m/s], n samples, owned */
    double *a_mps2;  /* acceleration [m/s^2], n samples, owned */
} cp_ngsim_vehicle;

/* Every vehicle of a lane-vehicles file, in file order. */
typedef struct cp_ngsim_data {
    size_t n_vehicles;
    cp_ngsim_vehicle *vehicles; /* owned */
} cp_ngsim_data;

/* Reads the lane-vehicles CSV at path into data (overwritten; free it with cp_ngsim_free).
** Returns CP_OK; CP_EIO when the file cannot be read; CP_EINVAL for a bad header or row (d
** names path:line: a non-numeric or non-finite field, a lane outside 1..5, a negative
** speed, a time that does not continue the vehicle's series, a vehicle whose rows are
** split, or no rows); CP_ENOMEM. On failure data is left empty. */
int cp_ngsim_load(cp_ngsim_data *data, const char *path, cp_diag *d);

/* Frees everything cp_ngsim_load allocated and zeroes data. Accepts a zeroed struct. */
void cp_ngsim_free(cp_ngsim_data *data);

/* Stores pointers to the vehicles of NGSIM lane `lane` (1..5), in file order, into out[0 ..
** cap-1] and returns how many the lane has (which may exceed cap; out may be NULL when cap
** is 0). The pointers borrow from data. */
size_t cp_ngsim_lane_vehicles(const cp_ngsim_data *data, int lane,
                              const cp_ngsim_vehicle **out, size_t cap);

#endif
