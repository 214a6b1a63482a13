#!/usr/bin/python3
"""ttest_compare_builds.py: tools/compare-builds finds a build identical to itself, finds a
"build" whose outputs differ (the same CLI behind a wrapper that changes the seed) and says
so with exit 1, and refuses bad arguments with exit 2."""
import os
import stat
import subprocess
import sys

import cp_ttest as t

TOOL = os.path.join(t.TOOLS, "compare-builds")
WORK = t.fresh_dir("compare_builds")


def run(*args):
    return subprocess.run([t.PY, TOOL] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, env=t.env(), cwd=WORK)


def main():
    r = run(t.CLI, t.CLI, "--only", "platoon string")
    out = r.stdout.decode()
    t.check(r.returncode == 0, "same build: exit 0 (%d: %s)" % (r.returncode, r.stderr.decode()[-300:]))
    t.check("platoon string" in out and "identical" in out, "same build: identical (%r)" % out)
    t.check(out.count("\n") == 1, "--only: one run compared")
    # another seed: the same binary, other outputs
    other = os.path.join(WORK, "other-seed")
    with open(other, "w") as f:
        f.write('#!/bin/sh\nexec "%s" "$@" --set traffic.seed=7\n' % t.CLI)
    os.chmod(other, os.stat(other).st_mode | stat.S_IXUSR)
    r = run(t.CLI, other, "--only", "platoon string")
    out = r.stdout.decode()
    t.check(r.returncode == 1, "other seed: exit 1 (%d)" % r.returncode)
    t.check("DIFFERENT" in out and "fcd body" in out, "other seed: DIFFERENT, FCD named (%r)" % out)
    # a build that fails
    broken = os.path.join(WORK, "broken")
    with open(broken, "w") as f:
        f.write("#!/bin/sh\necho no >&2\nexit 1\n")
    os.chmod(broken, os.stat(broken).st_mode | stat.S_IXUSR)
    r = run(t.CLI, broken, "--only", "platoon string")
    t.check(r.returncode == 1 and b"FAILED" in r.stdout, "a build that fails: FAILED, exit 1")
    for args, what in [((t.CLI, os.path.join(WORK, "none")), "a missing binary"),
                       ((t.CLI, t.CLI, "--only", "no such run"), "--only naming no run"),
                       ((t.CLI, t.CLI, "--jobs", "0"), "--jobs 0")]:
        r = run(*args)
        err = r.stderr.decode().strip().splitlines()
        t.check(r.returncode == 2, "%s: exit 2 (%d)" % (what, r.returncode))
        t.check(len(err) == 1 and err[0].startswith("compare-builds: "),
                "%s: one compare-builds: line (%r)" % (what, err))
    return t.summary()


if __name__ == "__main__":
    sys.exit(main())
