/*
** modes.h: control modes and connectivity verdicts shared by planners, SVIS and the loop.
*/
#ifndef CP_MODES_H
#define CP_MODES_H

/* The control mode of a vehicle, as written to FCD (parameter ctrl and numeric ctrl_id). */
typedef enum cp_ctrl {
    CP_CTRL_ACC = 0,
    CP_CTRL_CACC = 1,
    CP_CTRL_CACCU = 2,
    CP_CTRL_HUMAN = 3,
    CP_CTRL_LEAD = 4
} cp_ctrl;

#define CP_CTRL_COUNT 5

/* Names indexed by cp_ctrl: "ACC", "CACC", "CACCu", "HUMAN", "LEAD". */
extern const char *const cp_ctrl_names[];

/* What a CAV believes about the connectivity of one target vehicle (spec 3.3). */
typedef enum cp_verdict {
    CP_VERDICT_UNKNOWN = 0,     /* not yet classified: the planner treats it as unconnected */
    CP_VERDICT_CONNECTED = 1,   /* identified as the sender of a V2V stream */
    CP_VERDICT_UNCONNECTED = 2  /* every candidate failed k times */
} cp_verdict;

/* Names indexed by cp_verdict: "unknown", "connected", "unconnected". */
extern const char *const cp_verdict_names[];

#endif
