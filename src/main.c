/*
** main.c: the cavplatoon command line.
**
**   cavplatoon COMMAND [OPTION]...     cavplatoon --help     cavplatoon --version
**
** Each subcommand lives in its own cli_<name>.c; this file only dispatches, and answers
** `cavplatoon COMMAND --help` from the table below before the command sees its arguments
** (so a help request never runs anything or creates a file).
*/
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "sumo_shim.h"

typedef struct command {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *usage; /* the synopsis, after "cavplatoon " */
    const char *help;  /* what it does and every option, for `cavplatoon NAME --help` */
} command;

static const command commands[] = {
    {"run", cp_cmd_run,
     "run CONFIG [--set section.key=value]... [--out DIR] [--trace] [--gui]",
     "Runs one simulation of CONFIG (an INI file, docs/CONFIG.md) with SUMO and writes its\n"
     "outputs into DIR (docs/OUTPUTS.md): fcd.xml (fcd.xml.gz with run.fcd_format = gz,\n"
     "docs/FCD.md), config.ini, summary.json, vehicles.csv, svis_events.csv, lc_blocked.csv,\n"
     "sumo.log. DIR appears only when the run completed (an interrupted one is kept,\n"
     "marked so); a failed run leaves nothing. On a terminal a\n"
     "progress line shows the simulated time, the rate and the time left.\n"
     "\n"
     "  CONFIG                    the configuration file\n"
     "  --set section.key=value   override one key (repeatable, applied after CONFIG)\n"
     "  --out DIR                 output folder (default out/<CONFIG name without .ini>);\n"
     "                            must be absent or an earlier run folder of ours\n"
     "  --trace                   also write trace_automated.csv (per tick and automated\n"
     "                            vehicle: mode, command, acceleration, speed)\n"
     "  --gui                     drive sumo-gui instead of sumo (needs DISPLAY)\n"
     "\n"
     "Exit status: 0 completed, 1 runtime failure, 2 bad command line, configuration or\n"
     "input, 3 interrupted (docs/EXIT-STATUS.md)."},
    {"svis-mc", cp_cmd_svis_mc,
     "svis-mc --trials N --seed S [--threads T] [--config FILE] "
     "[--set section.key=value]...",
     "Monte Carlo of the SVIS identification logic alone (no SUMO): per trial a connected\n"
     "front and second predecessor with a parallel impostor, and an unconnected\n"
     "predecessor. Prints one JSON object on stdout (time to identify, identified share,\n"
     "misidentification and unusability rates); writes no file.\n"
     "\n"
     "  --trials N                trials per scenario, 1 to 1e8 (required)\n"
     "  --seed S                  run seed, an unsigned 64-bit integer (required)\n"
     "  --threads T               worker threads, 1 to 64 (default 1; the result does not\n"
     "                            depend on it)\n"
     "  --config FILE             take [svis], [v2v] and [sensors] from FILE\n"
     "  --set section.key=value   override one key (repeatable)"},
    {"stability", cp_cmd_stability,
     "stability [--set section.key=value]... [--plot FILE.png]",
     "String stability of the planners (ACC, CACC, ACC and CACCu behind a human): peak gain\n"
     "of the frequency response over 0.01-10 rad/s and the maximum unsafe spacing error of\n"
     "a braking test, as one JSON object on stdout.\n"
     "\n"
     "  --set section.key=value   override one key of the default configuration (repeatable)\n"
     "  --plot FILE.png           also write the gains to FILE.csv (w_rad_s and one gain\n"
     "                            column per case) and draw FILE.png (tools/plot-stability)"},
    {"stitch", cp_cmd_stitch,
     "stitch --seed S [--lanes 5] [--duration-s 1200] [--data FILE] [--config FILE] "
     "--out DIR",
     "The lane-leader speed profiles stitched from NGSIM for one seed (spec 9), as a run\n"
     "with scenario.leader_source = ngsim makes them. Writes DIR/lane<i>.csv (t_s, v_mps)\n"
     "and DIR/segments.csv (the pieces) and prints one JSON object on stdout (per lane: its pieces and NGSIM share).\n"
     "\n"
     "  --seed S                  run seed (required)\n"
     "  --lanes N                 lanes, 1 to 5 (default 5)\n"
     "  --duration-s D            profile length [s], (0, 1e6] (default 1200)\n"
     "  --data FILE               NGSIM lane vehicles CSV (default ngsim.vehicles_csv)\n"
     "  --config FILE             take [ngsim] and run.duration_s from FILE\n"
     "  --out DIR                 output folder, made if absent (required)"},
    {"follow", cp_cmd_follow,
     "follow --pairs PAIRS.csv --delay-s D [--seed S] [--errors on|off] [--t-s T] "
     "[--out FILE]",
     "The paper's human driver replayed behind recorded NGSIM leaders (validation of the\n"
     "human model): one simulated follower per pair of PAIRS.csv (tools/ngsim-extract's\n"
     "ngsim_pairs.csv). Writes CSV pair_id,t_s,x_follower_m,v_follower_mps,\n"
     "a_follower_mps2,gap_m,emergency.\n"
     "\n"
     "  --pairs PAIRS.csv         leader-follower pairs (required)\n"
     "  --delay-s D               reaction delay tau_r [s], whole 0.1 s steps (required)\n"
     "  --seed S                  seed of the estimation errors (default 1)\n"
     "  --errors on|off           the perception errors of the model (default on)\n"
     "  --t-s T                   the follower's time headway [s], (0, 5] (default 1.5)\n"
     "  --out FILE                write the CSV to FILE (default stdout)"},
    {"config", cp_cmd_config, "config [CONFIG] [--set section.key=value]...",
     "Prints the resolved configuration in INI form, every key with its unit, range and a\n"
     "(default) mark, as a run writes it to DIR/config.ini. Without CONFIG: the defaults,\n"
     "the reference of every key (docs/CONFIG.md). Checks CONFIG as a run would (exit 2\n"
     "with file:line on an error); writes no file.\n"
     "\n"
     "  CONFIG                    a configuration file to load first\n"
     "  --set section.key=value   override one key (repeatable)"},
    {"acc-replay", cp_cmd_acc_replay,
     "acc-replay FILE... [--params PARAMS.json] [--fit | --fit-settings-only] "
     "[--traces DIR]",
     "Our ACC replayed behind the commercial ACC platoons of OpenACC files: per follower the\n"
     "replay behind the recorded predecessor, the platoon from the recorded leader, the\n"
     "perturbation, the stability peak. Prints one JSON document on stdout.\n"
     "\n"
     "  FILE...                   OpenACC CSV files (up to 64)\n"
     "  --params PARAMS.json      parameters per car and setting (the \"fit\" object of --fit;\n"
     "                            default the paper's)\n"
     "  --fit                     fit (k_p, k_d, T_h, tau, t_d) per setting and per car on\n"
     "                            alternate files, test on the others\n"
     "  --fit-settings-only       the same without the per-car fits (quicker)\n"
     "  --traces DIR              write DIR/<file stem>.csv: measured and simulated speed and\n"
     "                            gap per row and follower"},
    /* new subcommands go above this line (with their help: tests/ttest_help.py checks it) */
};

#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *f) {
    fprintf(f, "usage:\n");
    for (size_t i = 0; i < N_COMMANDS; i++) {
        fprintf(f, "  cavplatoon %s\n", commands[i].usage);
    }
    fprintf(f, "  cavplatoon --version   print the versions of cavplatoon and of the linked SUMO\n"
               "\n"
               "`cavplatoon COMMAND --help` describes a command and its options.\n");
}

/* --version: ours (CMake's project version) and the SUMO we are linked against. */
static int version(void) {
    char sumo[64];
    if (sv_lib_version(sumo, sizeof sumo) != CP_OK) {
        snprintf(sumo, sizeof sumo, "SUMO version unknown");
    }
    printf("cavplatoon %s (%s)\n", CP_VERSION, sumo);
    return CP_EXIT_OK;
}

/* "--help" or "-h" anywhere among a command's arguments: its help, exit 0, nothing run. */
static int wants_help(int argc, char **argv) {
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            return 1;
        }
    }
    return 0;
}

void cp_cli_error(const cp_diag *d) {
    char line[1024];
    cp_diag_format(d, line, sizeof line);
    fprintf(stderr, "cavplatoon: %s\n", line);
}

int cp_cli_parse_opts(int argc, char **argv, const cp_cli_opt *opts, int n,
                      const char *name, const char *usage) {
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("%s\n", usage);
            return 1;
        }
        const cp_cli_opt *o = NULL;
        for (int k = 0; k < n && o == NULL; k++) {
            if (strcmp(argv[i], opts[k].name) == 0) {
                o = &opts[k];
            }
        }
        if (o == NULL || i + 1 >= argc) {
            fprintf(stderr, "cavplatoon: %s: %s '%.200s'\n%s\n", name,
                    o == NULL ? "unknown argument" : "no value for", argv[i], usage);
            return CP_EXIT_USAGE;
        }
        *o->value = argv[++i];
    }
    return 0;
}

int cp_cli_exit_code(int status) {
    switch (status) {
    case CP_OK:
        return CP_EXIT_OK;
    case CP_EINVAL:
    case CP_EIO:
    case CP_ENOTFOUND:
        return CP_EXIT_USAGE;
    case CP_EINTR:
        return CP_EXIT_INTERRUPTED;
    default:
        return CP_EXIT_RUNTIME;
    }
}

int main(int argc, char **argv) {
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? CP_EXIT_USAGE : CP_EXIT_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        return version();
    }
    for (size_t i = 0; i < N_COMMANDS; i++) {
        if (strcmp(argv[1], commands[i].name) == 0) {
            if (wants_help(argc, argv)) {
                printf("usage: cavplatoon %s\n\n%s\n", commands[i].usage, commands[i].help);
                return CP_EXIT_OK;
            }
            return commands[i].fn(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "cavplatoon: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return CP_EXIT_USAGE;
}
