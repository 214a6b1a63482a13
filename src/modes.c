/* modes.c: names of control modes and verdicts (see modes.h). */
#include "modes.h"

const char *const cp_ctrl_names[] = {"ACC", "CACC", "CACCu", "HUMAN", "LEAD"};
const char *const cp_verdict_names[] = {"unknown", "connected", "unconnected"};
