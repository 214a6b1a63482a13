/*
** rundir.h: the output folder of `cavplatoon run`: which folder may receive a run, the marker
** that makes a run folder recognisable, checked writes, the check of SUMO's FCD before a run
** counts as complete, and the atomic placing of the finished folder (README "Outputs").
**
** A run folder of ours holds the marker file CP_RUNDIR_MARKER, written last, listing every
** file the run wrote. `--out DIR` accepts DIR only when it is absent or such a folder holding
** nothing but the listed files and the known tool outputs (plots/ with only .png files from
** tools/plot-fcd, replay.html from tools/replay); anything else is refused before the run.
*/
#ifndef CP_RUNDIR_H
#define CP_RUNDIR_H

#include <stdio.h>

#include <jansson.h>

#include "cp_err.h"

#define CP_RUNDIR_MARKER ".cavplatoon-run"

/* What cp_rundir_check found at DIR. */
typedef struct cp_rundir_state {
    int exists;       /* DIR is an earlier run folder of ours (else DIR is absent) */
    int complete;     /* ... whose summary.json says "status": "complete" */
    char tools[64];   /* the tool outputs it holds ("plots/", "replay.html", both), or "" */
} cp_rundir_state;

/* Checks that `dir` may receive a run whose configuration file is config_path (may be
** NULL): refuses '', '.', '..', '/', a symbolic link, anything that is not a folder, a mount
** point, a folder holding the working directory or config_path, and any folder that is not
** a run folder of ours. Returns CP_OK with *st filled, or CP_EINVAL with d naming dir and
** the reason (exit 2: nothing has been written). */
int cp_rundir_check(const char *dir, const char *config_path, cp_rundir_state *st, cp_diag *d);

/* Writes dir/CP_RUNDIR_MARKER listing the regular files in dir. CP_ERR with d on failure. */
int cp_rundir_write_marker(const char *dir, cp_diag *d);

/* Closes f (which may be NULL) and returns CP_ERR with d naming path when any write to it
** failed (ferror) or the close did: a disk that filled for a moment leaves a stream with
** rows missing in the middle, which only its error flag tells. */
int cp_rundir_close(FILE *f, const char *path, cp_diag *d);

/* Writes j to path (jansson flags), every write and the close checked. */
int cp_rundir_write_json(const json_t *j, const char *path, size_t flags, cp_diag *d);

/* Checks SUMO's FCD at path (plain, or gzip as SUMO writes a name ending in .gz): it ends
** with </fcd-export> after a complete last timestep, and holds the timesteps SUMO writes for
** a run of `steps` steps of step_s sampled every `every` steps (1: all; SUMO's
** --device.fcd.period), i.e. ceil(steps / every) timesteps every * step_s apart from 0, the
** last at the last sampled start of a step before end_s (SUMO writes the state at the start
** of each step). A cut or corrupt gzip stream is incomplete too. CP_ERR with d saying what is
** wrong. Streams the file (no DOM). */
int cp_rundir_verify_fcd(const char *path, long steps, double step_s, long every, double end_s,
                         cp_diag *d);

/* Checks SUMO's log at path: it ends with SUMO's "Simulation ended at time: ..." report
** (SUMO writes its log without telling anyone when a write fails). */
int cp_rundir_verify_log(const char *path, cp_diag *d);

/* Puts the finished folder `partial` at `dir`. replace = 0: only when dir is absent (never
** over anything); replace = 1: atomically exchanges partial and dir (an earlier run folder
** of ours, checked by the caller just before) and removes the earlier run. CP_ERR with d on
** failure (partial is then left for the caller to remove). */
int cp_rundir_place(const char *partial, const char *dir, int replace, cp_diag *d);

/* Places `partial` beside `dir` as dir.interrupted-<n>, the smallest n >= 1 that is free;
** the name chosen goes into out (cap bytes). */
int cp_rundir_place_beside(const char *partial, const char *dir, char *out, size_t cap,
                           cp_diag *d);

/* Removes the folder tree at path (no symbolic link followed). */
void cp_rundir_remove(const char *path);

#endif
