"""Tool test of tools/cp_sumo_alone.py (issue 17 item 1): the `sumo` binary alone on a run's
scenario.

On the default corridor shortened to 20 s: the route file holds every vehicle of the run
(lane leaders, automated, CHV, THV as summary.json counts them), automated ones as
SUMO_CACC, each human with its own vType whose headway lies in [human] t_min_s..t_max_s
(and not all equal), each leader cruising at its departure speed; the departure lanes,
positions and speeds are those of our own run's first FCD appearance of each vehicle; `sumo`
runs the command with every vehicle inserted and none arrived. A configuration with
traffic.source = routes is refused with one line and exit 2.
"""
import json
import os
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET

import cp_ttest
from cp_ttest import CLI, SRC, check

TOOL = os.path.join(SRC, "tools", "cp_sumo_alone.py")


def run(args, **kw):
    return cp_ttest.run(args, timeout=300, cwd=SRC, **kw)


def main():
    tmp = tempfile.mkdtemp(prefix="ttest-alone-")
    try:
        cfg = os.path.join(SRC, "configs", "default.ini")
        sets = ["--set", "run.duration_s=20"]
        out = os.path.join(tmp, "alone")
        p = run(["/usr/bin/python3", TOOL, cfg] + sets + ["--out", out])
        check(p.returncode == 0, "the generator runs (%s)" % p.stderr.strip())
        if p.returncode != 0:
            return
        routes = ET.parse(os.path.join(out, "alone.rou.xml")).getroot()
        types = {t.get("id"): t for t in routes.findall("vType")}
        vehs = {v.get("id"): v for v in routes.findall("vehicle")}

        # our own run, with FCD: its vehicles and their first appearance
        run_out = os.path.join(tmp, "ours")
        p = run([CLI, "run", cfg] + sets + ["--out", run_out])
        check(p.returncode == 0, "our run (%s)" % p.stderr.strip())
        with open(os.path.join(run_out, "summary.json")) as f:
            summ = json.load(f)
        kinds = summ["vehicles_by_kind"]
        check(len(vehs) == summ["vehicles"], "route file holds %d vehicles, the run %d" %
              (len(vehs), summ["vehicles"]))
        n_cacc = sum(v.get("type") == "SUMO_CACC" for v in vehs.values())
        check(n_cacc == kinds.get("automated"), "SUMO_CACC vehicles %d, automated %s" %
              (n_cacc, kinds.get("automated")))
        check(all(vehs[v].get("insertionChecks") == "none" for v in vehs
                  if vehs[v].get("type") == "SUMO_CACC"), "CACC insertion checks off")
        humans = [v for v in vehs.values() if v.get("type").split("@")[0] in ("THV", "CHV",
                                                                              "CHV_EXACT")]
        check(len(humans) == kinds.get("thv", 0) + kinds.get("chv", 0),
              "humans %d, THV + CHV %s" % (len(humans), kinds))
        taus = []
        for h in humans:
            t = types.get(h.get("type"))
            check(t is not None, "human %s has its own vType" % h.get("id"))
            if t is not None:
                taus.append(float(t.get("tau")))
                check(t.get("carFollowModel") == "EIDM", "%s is EIDM" % h.get("id"))
        check(taus and all(1.0 <= x <= 2.0 for x in taus), "headways within [1, 2] s")
        check(len(set(taus)) > len(taus) // 2, "headways are the drivers' own")
        leaders = [v for v in vehs.values() if v.get("id").startswith("lead")]
        check(len(leaders) == kinds.get("lane_leaders"), "one cruising leader per lane")
        for ld in leaders:
            t = types.get(ld.get("type"))
            check(t is not None and t.get("maxSpeed") == ld.get("departSpeed"),
                  "%s cruises at its departure speed" % ld.get("id"))

        first = {}
        t_now = None
        for ev, el in ET.iterparse(os.path.join(run_out, "fcd.xml"), events=("start",)):
            if el.tag == "timestep":
                t_now = float(el.get("time"))
                if t_now > 3.0:
                    break
            elif el.tag == "vehicle" and el.get("id") not in first:
                first[el.get("id")] = (t_now, el.get("lane"), float(el.get("pos")),
                                       float(el.get("speed")))
        bad = []
        for vid, v in vehs.items():
            f = first.get(vid)
            if f is None or abs(f[0] - float(v.get("depart"))) > 1e-9 or \
                    f[1] != "main_" + v.get("departLane") or \
                    abs(f[2] - float(v.get("departPos"))) > 1e-5 or \
                    abs(f[3] - float(v.get("departSpeed"))) > 1e-5:
                bad.append(vid)
        check(not bad, "departures equal our run's first FCD rows (differ: %s)" % bad[:5])

        with open(os.path.join(out, "command.txt")) as f:
            argv = [line for line in f.read().split("\n") if line]
        summ_xml = os.path.join(tmp, "alone-summary.xml")
        p = run(argv + ["--summary-output", summ_xml])
        check(p.returncode == 0, "sumo runs the command (%s)" % p.stderr.strip()[-300:])
        if p.returncode == 0:
            last = ET.parse(summ_xml).getroot().findall("step")[-1]
            check(last.get("inserted") == str(len(vehs)) and last.get("arrived") == "0",
                  "sumo inserted all %d (%s), none arrived" % (len(vehs), last.attrib))
            check(abs(float(last.get("time")) - 19.9) < 1e-6, "sumo ran to the end")

        # route-file traffic has no column to write: refused in one line, exit 2
        p = run(["/usr/bin/python3", TOOL, cfg, "--set", "traffic.source=routes",
                 "--out", os.path.join(tmp, "no")])
        check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1,
              "traffic.source = routes: exit 2, one line (%d: %s)" % (p.returncode, p.stderr))
        p = run(["/usr/bin/python3", TOOL, os.path.join(tmp, "missing.ini"), "--out",
                 os.path.join(tmp, "no2")])
        check(p.returncode == 2 and "missing.ini" in p.stderr, "a missing config: exit 2")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
    sys.exit(cp_ttest.summary("ok"))
