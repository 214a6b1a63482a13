/*
** mode_colours.h: one colour per control mode, the same everywhere a run is shown: sumo-gui
** (src/sim.c sets it on each vehicle, src/gui_view.c writes the GUI's legend), tools/plot-fcd
** and tools/replay (tools/cp_fcd.py MODE_RGB). tests/ttest_mode_colours.py checks that the
** Python table holds these values, so change both together.
*/
#ifndef CP_MODE_COLOURS_H
#define CP_MODE_COLOURS_H

#include "modes.h"

/* Index: cp_ctrl (0..CP_CTRL_COUNT-1), then CP_COLOUR_CHV for a human driving a CHV (the
** HUMAN mode of a connected human, drawn apart from THVs). */
#define CP_COLOUR_CHV CP_CTRL_COUNT
#define CP_COLOUR_COUNT (CP_CTRL_COUNT + 1)

static const int cp_mode_rgb[CP_COLOUR_COUNT][3] = {
    {232, 113, 10},  /* ACC: orange */
    {26, 115, 232},  /* CACC: blue */
    {24, 128, 56},   /* CACCu: green */
    {176, 176, 176}, /* HUMAN, THV: light grey */
    {0, 0, 0},       /* LEAD: black */
    {123, 94, 167},  /* HUMAN, CHV: purple */
};

/* Legend labels, same index. */
static const char *const cp_mode_label[CP_COLOUR_COUNT] = {
    "ACC", "CACC", "CACCu", "HUMAN (THV)", "LEAD", "HUMAN (CHV)",
};

#endif
