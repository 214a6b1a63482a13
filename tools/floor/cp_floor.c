/*
** cp_floor.c: the cost floor of any libsumo client, for tools/bench (issue 17).
**
**   cp_floor step|read STEPS SUMO_ARGS...
**
** Opens SUMO through our shim with SUMO_ARGS (as `sumo` takes them, e.g. the sumo-alone
** command of tools/cp_sumo_alone.py without its first word) and makes STEPS steps:
**   step  only Simulation.step(): what loading libsumo and stepping through it costs;
**   read  and before every step the snapshot a controller cannot do without, the shim's
**         cheapest: each vehicle's lane (from the lanes' vehicle lists), position on it and
**         speed, no strings, no x/y (SV_SNAP_NO_STRINGS | SV_SNAP_BOUND_POSITIONS with no
**         vehicle bound): nothing is computed from it.
** The traffic is SUMO's own (no vehicle is commanded), so its step costs what it costs in
** `sumo` alone on the same route file. Prints one line: steps, vehicles at the end.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sumo_shim.h"

int main(int argc, char **argv) {
    if (argc >= 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0)) {
        printf("usage: cp_floor step|read STEPS SUMO_ARGS...\n"
               "  step  libsumo's step only\n"
               "  read  and each vehicle's lane, lane position and speed before each step\n");
        return 0;
    }
    if (argc < 4 || (strcmp(argv[1], "step") != 0 && strcmp(argv[1], "read") != 0)) {
        fprintf(stderr, "cp_floor: usage: cp_floor step|read STEPS SUMO_ARGS...\n");
        return 2;
    }
    int reads = strcmp(argv[1], "read") == 0;
    char *end = NULL;
    long steps = strtol(argv[2], &end, 10);
    if (end == argv[2] || *end != '\0' || steps < 1) {
        fprintf(stderr, "cp_floor: STEPS must be a positive whole number, not '%s'\n", argv[2]);
        return 2;
    }
    /* argv[3..] are SUMO's arguments; sv_open wants the binary's name first */
    const char **sargv = calloc((size_t)argc, sizeof *sargv);
    if (sargv == NULL) {
        fprintf(stderr, "cp_floor: out of memory\n");
        return 1;
    }
    int sargc = 0;
    sargv[sargc++] = "sumo";
    for (int i = 3; i < argc; i++) {
        sargv[sargc++] = argv[i];
    }
    cp_diag d;
    cp_diag_clear(&d);
    sv_sim *s = NULL;
    if (sv_open(&s, sargc, sargv, &d) != CP_OK) {
        fprintf(stderr, "cp_floor: SUMO: %s\n", d.msg);
        free(sargv);
        return 1;
    }
    size_t cap = 1 << 16, n = 0;
    sv_vehicle *snap = reads ? calloc(cap, sizeof *snap) : NULL;
    int rc = reads && snap == NULL ? CP_ENOMEM : CP_OK;
    for (long k = 0; k < steps && rc == CP_OK; k++) {
        if (reads && k > 0) {
            rc = sv_snapshot(s, snap, cap, &n, 0.0, SV_SNAP_NO_STRINGS | SV_SNAP_BOUND_POSITIONS);
        }
        if (rc == CP_OK) {
            rc = sv_step(s);
        }
    }
    if (rc != CP_OK) {
        fprintf(stderr, "cp_floor: SUMO: %s\n", sv_errmsg(s));
    } else {
        printf("%ld steps, %zu vehicles read at the last\n", steps, n);
    }
    sv_close(s);
    free(snap);
    free(sargv);
    return rc == CP_OK ? 0 : 1;
}
