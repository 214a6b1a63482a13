/*
** cli_config.c: `cavplatoon config [CONFIG] [--set section.key=value]...`: prints the
** resolved configuration, every key with its unit, range and whether it is a default, in
** the INI form a run writes next to its outputs (DIR/config.ini). With no CONFIG it prints
** the defaults: the reference of every key (docs/CONFIG.md is made from it).
*/
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "config.h"

int cp_cmd_config(int argc, char **argv) {
    cp_config cfg;
    cp_diag d;
    cp_diag_clear(&d);
    cp_config_defaults(&cfg);
    int rc = CP_OK;
    for (int i = 1; i < argc && rc == CP_OK; i++) {
        if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            rc = cp_config_set(&cfg, argv[++i], &d);
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "cavplatoon: unknown option '%s'\n"
                            "usage: cavplatoon config [CONFIG] [--set section.key=value]...\n",
                    argv[i]);
            return CP_EXIT_USAGE;
        } else {
            rc = cp_config_load(&cfg, argv[i], &d);
        }
    }
    if (rc == CP_OK) {
        rc = cp_config_validate(&cfg, &d);
    }
    if (rc != CP_OK) {
        cp_cli_error(&d);
        return cp_cli_exit_code(rc);
    }
    return cp_config_write(&cfg, stdout) == CP_OK ? CP_EXIT_OK : CP_EXIT_RUNTIME;
}
