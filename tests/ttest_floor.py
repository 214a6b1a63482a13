#!/usr/bin/python3
"""ttest_floor.py: build/cp_floor, the libsumo floor rows of tools/bench (issue 17): it
steps a real scenario through the shim, reads the vehicles in `read` mode, and refuses bad
arguments with one line and exit 2 (a SUMO that cannot start: exit 1)."""
import os
import re
import subprocess
import sys

import cp_ttest as t

FLOOR = os.path.join(t.BUILD, "cp_floor")
CFG = os.path.join(t.SRC, "sumo_scenarios", "us101_site", "site.sumocfg")
WORK = t.fresh_dir("floor")


def run(*args):
    return subprocess.run([FLOOR] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          env=t.env(), cwd=WORK)


def main():
    quiet = ["--no-step-log", "true", "--no-warnings", "true", "--duration-log.disable", "true"]
    for mode in ("step", "read"):
        r = run(mode, "600", "-c", CFG, *quiet)
        out = r.stdout.decode()
        t.check(r.returncode == 0, "%s: exit 0 (%d: %s)" % (mode, r.returncode,
                                                            r.stderr.decode()[-200:]))
        m = re.match(r"600 steps, (\d+) vehicles read at the last", out)
        t.check(m is not None, "%s: prints the steps and vehicles (%r)" % (mode, out))
        if m:
            n = int(m.group(1))
            t.check(n > 0 if mode == "read" else n == 0,
                    "%s: %d vehicles read (read mode reads the site's vehicles)" % (mode, n))
    for args, code, what in [(["fly", "10", "-c", CFG], 2, "an unknown mode"),
                             (["read", "0", "-c", CFG], 2, "zero steps"),
                             (["read", "ten", "-c", CFG], 2, "steps that are no number"),
                             (["read", "10"], 2, "no SUMO arguments"),
                             (["read", "10", "-c", CFG + ".missing"], 1, "a SUMO that cannot start")]:
        r = run(*args)
        err = r.stderr.decode().strip().splitlines()
        t.check(r.returncode == code, "%s: exit %d (got %d)" % (what, code, r.returncode))
        t.check(any(line.startswith("cp_floor: ") for line in err),
                "%s: a cp_floor: line on stderr (%r)" % (what, err[-1:] if err else err))
        t.check(r.stdout == b"", "%s: nothing on stdout" % what)
    r = run("--help")
    t.check(r.returncode == 0 and b"usage: cp_floor" in r.stdout, "--help: usage, exit 0")
    return t.summary()


if __name__ == "__main__":
    sys.exit(main())
