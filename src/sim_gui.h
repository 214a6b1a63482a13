/*
** sim_gui.h: what `cavplatoon run --gui` shows in sumo-gui (issue 18 item 3): a view that
** follows a vehicle from the start (the first automated vehicle once one is on the road,
** the first vehicle before that), a legend of the mode colours (src/mode_colours.h) and
** view settings that make both readable. Only called with --gui.
*/
#ifndef CP_SIM_GUI_H
#define CP_SIM_GUI_H

#include "cp_err.h"
#include "sumo_shim.h"

/* Height of the followed window [m] (a wide window shows about twice as much along the
** road): a few vehicles with their gaps at highway speed, each some 25 px long. */
#define CP_GUI_WINDOW_M 100.0

typedef struct cp_gui_view {
    int following; /* 0: nothing yet, 1: a human-driven vehicle, 2: an automated one */
    int legend;    /* the legend's POIs were added */
    char path[4096]; /* the view settings file, "" until written */
} cp_gui_view;

/* Writes the view settings (POI types shown as text at a constant size, the road lighter
** than the near-black lane leaders) to dir/gui-settings.xml; the path goes to g->path. */
int cp_gui_write_settings(cp_gui_view *g, const char *dir, cp_diag *d);

/* A vehicle departed: follow it if nothing is followed yet, or if it is the first
** automated one. */
int cp_gui_departed(cp_gui_view *g, sv_sim *sumo, const char *id, int automated);

/* Once per step: keeps the legend in the view's corner. */
int cp_gui_step(cp_gui_view *g, sv_sim *sumo);

/* Removes the settings file (not an output of the run). */
void cp_gui_done(cp_gui_view *g);

#endif
