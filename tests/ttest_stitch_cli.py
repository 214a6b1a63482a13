"""Tool test of `cavplatoon stitch` and tools/plot-stitched (spec 9).

Checks that the committed reference set profiles/ngsim-seed1 is what the CLI makes for seed
1 (byte for byte), that the printed NGSIM shares agree with the written segment list, that
the usable-vehicle counts agree with the lane-vehicles file, that bad arguments exit 2 with
one line, and that the plot tool writes a PNG.
"""
import collections
import csv
import json
import os
import shutil
import sys
import tempfile

import cp_ttest
from cp_ttest import CLI, SRC, check

REF = os.path.join(SRC, "sumo_scenarios", "us101", "profiles", "ngsim-seed1")
VEH = os.path.join(SRC, "sumo_scenarios", "us101", "data", "ngsim_lane_vehicles.csv")


def run(args, **kw):
    return cp_ttest.run(args, timeout=120, cwd=SRC, **kw)


def main():
    tmp = tempfile.mkdtemp(prefix="ttest-stitch-")
    try:
        out = os.path.join(tmp, "s1")
        p = run([CLI, "stitch", "--seed", "1", "--out", out])
        check(p.returncode == 0, "stitch --seed 1 runs (%s)" % p.stderr.strip())
        j = json.loads(p.stdout)
        for name in ["lane%d.csv" % i for i in range(5)] + ["segments.csv"]:
            with open(os.path.join(out, name), "rb") as a, \
                    open(os.path.join(REF, name), "rb") as b:
                check(a.read() == b.read(), "%s equals the committed reference" % name)

        # shares from the segment list: real time over 1200 s
        real = collections.defaultdict(float)
        with open(os.path.join(out, "segments.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            if r["kind"] == "real":
                real[int(r["lane"])] += float(r["t1_s"]) - float(r["t0_s"])
        for i in range(5):
            check(abs(j["ngsim_share"][i] - real[i] / 1200.0) < 1e-5,
                  "lane %d: share %.6f = real time / 1200 s" % (i, j["ngsim_share"][i]))
            check(0.5 < j["ngsim_share"][i] <= 1.0, "lane %d: share above 50 %%" % i)
        check(j["ngsim_lane"] == [5, 4, 3, 2, 1], "lane 0 = NGSIM lane 5 ... lane 4 = 1")

        # usable vehicles per simulated lane, counted here from the lane-vehicles file
        lane_of = {}
        with open(VEH, newline="") as f:
            for r in csv.DictReader(f):
                lane_of[r["vehicle_id"]] = int(r["ngsim_lane"])
        counts = collections.Counter(lane_of.values())
        check(j["usable_vehicles"] == [counts[5 - i] for i in range(5)],
              "usable vehicles per lane %s" % j["usable_vehicles"])
        # every piece of lane i comes from NGSIM lane 5 - i
        check(all(lane_of[r["vehicle_id"]] == 5 - int(r["lane"]) for r in rows),
              "pieces come from the mapped NGSIM lane")

        # profile files: t_s,v_mps, 0.1 s, 0 .. 1200 s
        for i in range(5):
            with open(os.path.join(out, "lane%d.csv" % i), newline="") as f:
                r = list(csv.reader(f))
            check(r[0] == ["t_s", "v_mps"] and len(r) == 12002
                  and r[1][0] == "0.0" and r[-1][0] == "1200.0", "lane%d.csv format" % i)

        # another seed differs; shorter duration and fewer lanes work
        p = run([CLI, "stitch", "--seed", "2", "--lanes", "3", "--duration-s", "300",
                 "--out", os.path.join(tmp, "s2")])
        check(p.returncode == 0 and len(json.loads(p.stdout)["ngsim_share"]) == 3,
              "stitch --lanes 3 --duration-s 300")
        with open(os.path.join(tmp, "s2", "lane0.csv")) as f:
            l2 = f.read().splitlines()
        with open(os.path.join(out, "lane0.csv")) as f:
            l1 = f.read().splitlines()[:len(l2)]
        check(len(l2) == 3002 and l1 != l2, "seed 2 gives another profile")

        # bad arguments and input: exit 2, one line
        for args, what in [(["--out", tmp], "no --seed"),
                           (["--seed", "1", "--lanes", "6", "--out", tmp], "--lanes 6"),
                           (["--seed", "x", "--out", tmp], "--seed x"),
                           (["--seed", "1", "--data", os.path.join(tmp, "none.csv"),
                             "--out", tmp], "missing data")]:
            p = run([CLI, "stitch"] + args)
            check(p.returncode == 2 and p.stderr.startswith("cavplatoon:"),
                  "%s: exit 2 (%d)" % (what, p.returncode))
        p = run([CLI, "stitch", "--seed", "1", "--data", os.path.join(tmp, "none.csv"),
                 "--out", tmp])
        check(len(p.stderr.strip().splitlines()) == 1 and "none.csv" in p.stderr,
              "missing data: one line naming the file")

        # the plot tool
        png = os.path.join(tmp, "lane2.png")
        p = run(["/usr/bin/python3", os.path.join(SRC, "tools", "plot-stitched"), out, "2",
                 png, "--t0", "0", "--t1", "300"])
        check(p.returncode == 0, "plot-stitched runs (%s)" % p.stderr.strip())
        with open(png, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", "plot-stitched writes a PNG")
        p = run(["/usr/bin/python3", os.path.join(SRC, "tools", "plot-stitched"), out, "9",
                 png])
        check(p.returncode == 2, "plot-stitched: a lane without data exits 2")
    finally:
        shutil.rmtree(tmp)
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
