/* cli.h: the cavplatoon subcommands (one cli_<name>.c each) and shared CLI helpers. */
#ifndef CP_CLI_H
#define CP_CLI_H

#include "cp_err.h"

/* Exit statuses of every subcommand (README "Exit statuses"). */
enum {
    CP_EXIT_OK = 0,          /* the run or command completed */
    CP_EXIT_RUNTIME = 1,     /* SUMO or the system failed during the run */
    CP_EXIT_USAGE = 2,       /* bad command line, configuration or input file */
    CP_EXIT_INTERRUPTED = 3  /* stopped by SIGINT or SIGTERM; outputs not kept */
};

int cp_cmd_run(int argc, char **argv);
int cp_cmd_svis_mc(int argc, char **argv);
int cp_cmd_stability(int argc, char **argv);
int cp_cmd_stitch(int argc, char **argv);
int cp_cmd_follow(int argc, char **argv);
int cp_cmd_config(int argc, char **argv);
/* new subcommands go above this line */

/* Prints "cavplatoon: <diag>" as one line on stderr. */
void cp_cli_error(const cp_diag *d);

/* Maps a status to an exit code (CP_EINVAL, CP_EIO -> usage; CP_EINTR -> interrupted). */
int cp_cli_exit_code(int status);

#endif
