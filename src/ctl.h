/*
** ctl.h: what cavplatoon's own SUMO loop (sim.c) needs of the controller beyond the public
** cavplatoon.h: creation from a parsed configuration, the trace stream, the structured
** diagnostic (file:line) and the run's result. Not installed.
*/
#ifndef CP_CTL_H
#define CP_CTL_H

#include <stdio.h>

#include "cavplatoon.h"
#include "config.h"
#include "cp_err.h"
#include "sim.h"

/* Creates a controller for a copy of cfg (validated by the caller). out_dir as in
** cp_controller_create; trace, when not NULL, receives the per-tick trace rows of the
** automated vehicles (the caller writes its header and closes it). On failure *out is NULL
** and d is filled. */
int cp_ctl_create_cfg(cp_controller **out, const cp_config *cfg, const char *out_dir,
                             FILE *trace, cp_diag *d);

/* The diagnostic of the last failure on c. */
const cp_diag *cp_ctl_diag(const cp_controller *c);

/* Adds seconds to the run.profile timing bin k (0 SUMO step, 1 snapshot, 2 modules,
** 3 commands). */
void cp_ctl_add_time(cp_controller *c, int k, double s);

/* Copies the run's result into r; r->details (after cp_controller_finish) passes to the
** caller, who frees it. */
void cp_ctl_take_result(cp_controller *c, cp_run_result *r);

/* The summary object (summary.json) of cfg and r: cli_run writes it, and
** cp_controller_summary_json formats it without its timing keys. New reference. */
json_t *cp_summary_json(const cp_config *c, const cp_run_result *r, int interrupted);

#endif
