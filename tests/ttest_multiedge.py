"""ttest_multiedge: plot-fcd, replay and cp_fcd.py on networks of several edges (issue 18 item 3).

Real SUMO runs of cavplatoon (traffic.source = routes):
  A. a 3-to-2-lane road built here with netconvert from plain nodes and edges (edges "ab",
     3 lanes, and "bc", 2 lanes: the left lane ends; straight along x, so the distance along
     the road is x), 45 s, the site's vTypes (humans change lanes),
     with SUMO's own --lanechange-output as the independent record of lane changes;
  B. the committed US-101 site (sumo_scenarios/us101_site: on-ramp, auxiliary lane,
     off-ramp), 60 s: its mainline runs along x from x = -100 m.
Checks:
  1. cp_fcd.load_run puts every row at its distance along the road: A's first edge at x, its
     second at x plus one constant (what the bent internal lanes of the junction add), B's
     mainline
     within 0.02 m of x + 100; every vehicle's distance never decreases from one row to the
     next, also across edge boundaries and internal lanes, and its step there is what its
     speed drove (within 0.5 m).
  2. Internal lanes (":node_...") are merged into the edge they leave: no row has an
     internal edge, and no figure of plot-fcd is named after one; on a network of several
     edges the figures are ts_lane<k>.png.
  3. Lane changes: cp_fcd's count equals SUMO's lanechange-output on A (an edge crossing is
     never one), and edge crossings happened (so there were crossings to confuse).
  4. Tracks on B: the on-ramp and off-ramp in track 0, the mainline's lanes 1..5 on up and
     down, aux 0..5.
  5. replay embeds distances (decoded from the page) that never decrease per vehicle and reach
     beyond the first edge, and draws the edges with their tracks; the page runs in headless
     chromium (tests/browser/replay_shot.js) without error and draws vehicles.
  6. The worked example (configs/example_merge.ini, 60 s): vType lengths from the user's
     route file, CHVs (of the user's vType "car") known from vehicles.csv, tracks.
  7. A one-edge corridor run (configs/default.ini, 10 s) is unchanged: positions are SUMO's
     lane positions, lanes its lane indices (its figures: ttest_plot_fcd).
  8. Bad input: the multi-edge FCD in a folder without config.ini exits 1 with one line that
     asks for the network; --net with another network (the corridor's) exits 1 naming the
     missing lane; neither leaves a figure behind.
"""

import base64
import json
import os
import re
import shutil
import sys
import xml.etree.ElementTree as ET

import numpy as np

import cp_ttest
from cp_ttest import BUILD, CLI, PY, SRC, check, failures

WORK = os.path.join(BUILD, "ttest_multiedge")
import cp_fcd  # noqa: E402


def run(cmd, **kw):
    return cp_ttest.run(cmd, timeout=300, **kw)


def build_lane_drop():
    """Net, routes and config of scenario A; returns the config path."""
    d = os.path.join(WORK, "lanedrop")
    os.makedirs(d)
    with open(os.path.join(d, "n.nod.xml"), "w") as f:
        f.write('<nodes>\n  <node id="a" x="0" y="0" type="priority"/>\n'
                '  <node id="b" x="400" y="0" type="priority"/>\n'
                '  <node id="c" x="900" y="0" type="priority"/>\n</nodes>\n')
    with open(os.path.join(d, "n.edg.xml"), "w") as f:
        f.write('<edges>\n  <edge id="ab" from="a" to="b" numLanes="3" speed="33.33"/>\n'
                '  <edge id="bc" from="b" to="c" numLanes="2" speed="33.33"/>\n</edges>\n')
    # The left lane ends: its vehicles must change right before b (lane changes to count).
    with open(os.path.join(d, "n.con.xml"), "w") as f:
        f.write('<connections>\n  <connection from="ab" to="bc" fromLane="0" toLane="0"/>\n'
                '  <connection from="ab" to="bc" fromLane="1" toLane="1"/>\n</connections>\n')
    r = run(["netconvert", "-n", "n.nod.xml", "-e", "n.edg.xml", "-x", "n.con.xml",
             "-o", "n.net.xml",
             "--no-turnarounds", "true", "--offset.disable-normalization", "true",
             "--no-warnings", "true"], cwd=d)
    check(r.returncode == 0, "netconvert builds the 3-to-2-lane network: %s" % r.stderr[-300:])
    veh = []
    for i in range(30):
        # in the ending lane the site's ramp type (stays human: SUMO's strategic lane change)
        veh.append('  <vehicle id="v%02d" type="%s" route="r" depart="%.1f" departLane="%d" '
                   'departSpeed="max"/>' % (i, "THV_RAMP" if i % 3 == 2 else "THV", 1.5 * i,
                                            i % 3))
    with open(os.path.join(d, "r.rou.xml"), "w") as f:
        f.write('<routes>\n  <route id="r" edges="ab bc"/>\n%s\n</routes>\n' % "\n".join(veh))
    # the site's vTypes: humans keep SUMO's lane changing there
    vtypes = os.path.join(SRC, "sumo_scenarios", "us101_site", "vtypes.add.xml")
    with open(os.path.join(d, "n.sumocfg"), "w") as f:
        f.write('<configuration>\n  <input>\n    <net-file value="n.net.xml"/>\n'
                '    <route-files value="r.rou.xml"/>\n'
                '    <additional-files value="%s"/>\n  </input>\n'
                '  <processing>\n    <step-method.ballistic value="true"/>\n'
                '    <time-to-teleport value="-1"/>\n'
                '    <collision.action value="warn"/>\n  </processing>\n'
                '  <report>\n    <no-step-log value="true"/>\n  </report>\n'
                '</configuration>\n' % vtypes)
    cfg = os.path.join(d, "lanedrop.ini")
    with open(cfg, "w") as f:
        f.write("[run]\nduration_s = 45\nstep_s = 0.1\n\n[scenario]\nsumo_cfg = n.sumocfg\n"
                "lanes = 3\nhumans_change_lanes = true\nsumo_args = --lanechange-output %s\n\n"
                "[traffic]\nsource = routes\ncav_share = 0.3\nchv_share = 0.2\nseed = 1\n\n"
                "[cav]\nfunctionality = CAVu\n" % os.path.join(d, "lanechanges.xml"))
    return cfg


def monotone(f, what):
    worst, jump = 0.0, 0.0
    dt = float(np.median(np.diff(f.times_s)))
    for k in range(len(f.ids)):
        r = f.by_vehicle(k)
        if len(r) < 2:
            continue
        dp = np.diff(f.pos_m[r])
        worst = min(worst, float(dp.min()))
        # the step from one row to the next is what the speed drove (ballistic update)
        drove = 0.5 * (f.v_mps[r][1:] + f.v_mps[r][:-1]) * np.diff(f.t_s[r])
        ok = np.diff(f.t_s[r]) <= 1.5 * dt
        if np.any(ok):
            jump = max(jump, float(np.max(np.abs(dp[ok] - drove[ok]))))
    check(worst >= -1e-6, "%s: no vehicle's distance decreases (worst step %.6f m)"
          % (what, worst))
    check(jump < 0.5, "%s: each step is what the speed drove, across edges too (worst "
          "%.3f m)" % (what, jump))


def plots(run_dir, extra=()):
    out = os.path.join(run_dir, "plots")
    r = run([PY, os.path.join(SRC, "tools", "plot-fcd"), run_dir, "--out", out] + list(extra))
    return r, (sorted(os.listdir(out)) if os.path.isdir(out) else [])


def replay_data(run_dir):
    page = os.path.join(run_dir, "replay.html")
    r = run([PY, os.path.join(SRC, "tools", "replay"), run_dir, "--out", page])
    check(r.returncode == 0, "replay writes the page of %s" % os.path.basename(run_dir))
    if r.returncode != 0:
        print(r.stderr)
        return None
    html = open(page, encoding="utf-8").read()
    m = re.search(r'<script id="data" type="application/json">(.*?)</script>', html, re.S)
    return json.loads(m.group(1).replace("<\\/", "</"))


def browser_check(page):
    """Opens a multi-edge page in headless chromium (tests/browser/replay_shot.js, which
    fails on any page error or unknown id) at t = 30 s following v01: the edge-drawing code
    runs only on such pages. npm ci of tests/browser into its own folder of the build (not
    ttest_replay's: ctest runs tests in parallel)."""
    deps = cp_ttest.browser_deps("browser-deps-multiedge")
    shot = os.path.join(WORK, "lanedrop_replay.png")
    r = cp_ttest.browser("replay_shot.js", [page, shot, os.path.join(WORK, "profile"), "30",
                                            "v01", "v02", "400"], deps)
    check(r.returncode == 0, "the page runs in chromium without error: %s" % r.stderr[-500:])
    if r.returncode == 0:
        drawn = json.loads(r.stdout.strip().splitlines()[-1])
        check(len(drawn) > 0 and os.path.getsize(shot) > 10000,
              "chromium drew %d vehicles at t = 30 s (%s)" % (len(drawn), shot))


def lane_drop():
    cfg = build_lane_drop()
    out = os.path.join(WORK, "lanedrop", "run")
    r = run([CLI, "run", cfg, "--out", out])
    check(r.returncode == 0, "cavplatoon runs the 3-to-2-lane network: %s" % r.stderr[-500:])
    if r.returncode != 0:
        return
    f = cp_fcd.load_run(out)
    check(f.multi_edge and f.edge_ids == ["ab", "bc"],
          "edges found: %s (internal lanes merged)" % f.edge_ids)
    internal = [n for n in f.lane_ids if n.startswith(":")]
    check(len(internal) > 0, "the FCD has internal lanes (%s)" % ", ".join(internal[:4]))
    check(not any(e.startswith(":") for e in f.edge_ids), "no row is on an internal edge")
    normal = np.array([not n.startswith(":") for n in f.lane_ids])[f.lane_code]
    on_ab = normal & (f.edge == 0)
    on_bc = normal & (f.edge == 1)
    err = float(np.nanmax(np.abs(f.pos_m[on_ab] - f.x_m[on_ab])))
    check(err < 0.01, "on ab the distance along the road is x (worst %.4f m)" % err)
    # On bc it is x plus what the junction's internal lanes are longer than the straight
    # line (they bend: the 2 lanes sit half a lane off the 3), the same for every row.
    extra = f.pos_m[on_bc] - f.x_m[on_bc]
    spread = float(np.nanmax(extra) - np.nanmin(extra)) if np.any(on_bc) else np.inf
    check(spread < 0.01 and 0.0 <= float(np.nanmin(extra)) < 1.5,
          "on bc the distance is x + %.3f m for every row (spread %.4f m)"
          % (float(np.nanmedian(extra)), spread))
    monotone(f, "3-to-2 lanes")
    sumo_lc = [e for e in ET.parse(os.path.join(WORK, "lanedrop", "lanechanges.xml"))
               .getroot().iter("change")]
    ours = int(f.lane_change_rows().sum())
    crossings = int(f.edge_change_rows().sum())
    check(ours > 0 and ours == len(sumo_lc), "lane changes: cp_fcd %d, SUMO's lanechange-output %d"
          % (ours, len(sumo_lc)))
    check(crossings >= 20, "vehicles crossed from ab to bc (%d crossings)" % crossings)
    # The old reading: any lane-index change between rows, internal lanes included.
    idx = np.array([cp_fcd.lane_index(n) for n in f.lane_ids])[f.lane_code]
    order = np.lexsort((f.step, f.vid))
    naive = int(np.sum((f.vid[order][1:] == f.vid[order][:-1])
                       & (idx[order][1:] != idx[order][:-1])))
    print("     (lane-index changes between rows, the old reading: %d)" % naive)
    r, figs = plots(out)
    check(r.returncode == 0, "plot-fcd runs: %s" % r.stderr[-300:])
    check(not any(":" in n for n in figs), "no figure named after an internal lane: %s"
          % figs)
    ts = [n for n in figs if n.startswith("ts_")]
    check(ts == ["ts_lane0.png", "ts_lane1.png", "ts_lane2.png"],
          "one time-space figure per track: %s" % ts)
    check(any(n.startswith("veh_") for n in figs), "vehicle figures of automated vehicles")
    data = replay_data(out)
    if data:
        nv, nf = len(data["ids"]), len(data["t_s"])
        pos = np.frombuffer(base64.b64decode(data["pos_cm"]), dtype="<i4").reshape(nf, nv)
        absent = pos == -(2 ** 31)
        worst = 0
        for v in range(nv):
            p = pos[~absent[:, v], v]
            if len(p) > 1:
                worst = min(worst, int(np.diff(p).min()))
        check(worst >= 0, "replay: no vehicle's distance decreases (worst %d cm)" % worst)
        bc = next(e for e in data["edges"] if e["id"] == "bc")
        check(pos[~absent].max() / 100.0 > bc["start_m"] + 50,
              "replay: vehicles reach beyond the first edge")
        check([(e["id"], e["lo"], e["hi"]) for e in data["edges"]]
              == [("ab", 0, 2), ("bc", 0, 1)], "replay draws ab in tracks 0-2, bc in 0-1")
        browser_check(os.path.join(out, "replay.html"))
    # 8. bad input: no config.ini, or another network
    bare = os.path.join(WORK, "bare")
    os.makedirs(bare)
    shutil.copy(os.path.join(out, "fcd.xml"), bare)
    r, figs = plots(bare)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    check(r.returncode == 1 and len(lines) == 1 and "network" in r.stderr and not figs,
          "no network: exit 1, one line, no figure (%d: %s)" % (r.returncode, r.stderr.strip()))
    corridor = os.path.join(SRC, "sumo_scenarios", "us101", "corridor.net.xml")
    r, figs = plots(bare, ["--net", corridor])
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    check(r.returncode == 1 and len(lines) == 1 and "not in the network" in r.stderr
          and not figs, "another network: exit 1, one line naming the lane (%d: %s)"
          % (r.returncode, r.stderr.strip()))
    r = run([PY, os.path.join(SRC, "tools", "replay"), bare, "--net",
             os.path.join(WORK, "lanedrop", "n.net.xml")])
    check(r.returncode == 0 and os.path.isfile(os.path.join(bare, "replay.html")),
          "--net with the right network works (replay)")


def site():
    out = os.path.join(WORK, "site")
    r = run([CLI, "run", os.path.join(SRC, "configs", "us101_site.ini"), "--set",
             "run.duration_s=60", "--out", out])
    check(r.returncode == 0, "cavplatoon runs the US-101 site: %s" % r.stderr[-500:])
    if r.returncode != 0:
        return
    f = cp_fcd.load_run(out)
    main = np.isin(f.edge, [f.edge_ids.index(e) for e in ("up", "aux", "down")])
    main &= np.array([not n.startswith(":") for n in f.lane_ids])[f.lane_code]
    err = float(np.nanmax(np.abs(f.pos_m[main] - (f.x_m[main] + 100.0))))
    # (the net's lengths have 2 decimals)
    check(err < 0.02, "site mainline: distance = x + 100 m (worst %.4f m)" % err)
    monotone(f, "site")
    tracks = {}
    for e, i, t in set(zip(f.edge.tolist(), f.lane_on_edge.tolist(), f.lane.tolist())):
        tracks.setdefault(f.edge_ids[e], set()).add(t - i)
    check(tracks.get("on") == {0} and tracks.get("up") == {1} and tracks.get("aux") == {0}
          and tracks.get("down") == {1} and tracks.get("off", {0}) == {0},
          "site tracks: on-ramp 0, up/down lanes +1, aux from 0: %s" % tracks)
    r, figs = plots(out)
    check(r.returncode == 0 and [n for n in figs if n.startswith("ts_")]
          == ["ts_lane%d.png" % k for k in range(6)], "site: ts_lane0..5.png (%s)" % figs)


def example():
    """The worked example (configs/example_merge.ini), 60 s: the user's vTypes live in the
    route file and a CHV keeps the user's vType ("car"), so lengths come from the route file
    and the CHV shade from vehicles.csv; up_0 ends, so track 0 is up only."""
    out = os.path.join(WORK, "example")
    r = run([CLI, "run", os.path.join(SRC, "configs", "example_merge.ini"), "--set",
             "run.duration_s=60", "--out", out])
    check(r.returncode == 0, "cavplatoon runs the worked example: %s" % r.stderr[-500:])
    if r.returncode != 0:
        return
    f = cp_fcd.load_run(out)
    lengths = dict(zip(f.types, f.length_m.tolist()))
    want = {vt.get("id"): float(vt.get("length")) for vt in ET.parse(os.path.join(
        SRC, "sumo_scenarios", "example_merge", "demand.rou.xml")).getroot().iter("vType")
        if vt.get("length")}
    check(all(lengths.get(t) == want[t] for t in want if t in lengths) and "truck" in lengths,
          "lengths of the user's vTypes from the route file: %s" % lengths)
    import csv
    kinds = {row["id"]: row["kind"] for row in csv.DictReader(open(os.path.join(
        out, "vehicles.csv")))}
    chv = sorted(i for i, k in kinds.items() if k == "chv")
    check(len(chv) > 0 and sorted(f.ids[k] for k in np.flatnonzero(f.is_chv)) == chv,
          "the %d CHVs of vehicles.csv are drawn as CHVs" % len(chv))
    check(int((f.ctrl_id < 0).sum()) == 0, "every row has a mode (humans of the user's vTypes "
          "back-filled from vehicles.csv)")
    on = sorted(set((f.edge_ids[e], int(t - i)) for e, i, t in
                    zip(f.edge.tolist(), f.lane_on_edge.tolist(), f.lane.tolist())))
    check(on == [("down", 1), ("mid", 1), ("up", 0)], "example tracks: up from 0, mid and "
          "down from 1 (up_1 -> mid_0): %s" % on)


def corridor():
    out = os.path.join(WORK, "corridor")
    r = run([CLI, "run", os.path.join(SRC, "configs", "default.ini"), "--set",
             "run.duration_s=10", "--out", out])
    check(r.returncode == 0, "the default corridor runs")
    if r.returncode != 0:
        return
    f = cp_fcd.load_run(out)
    raw = cp_fcd.Fcd(os.path.join(out, "fcd.xml"))
    check(not f.multi_edge and f.edge_ids == ["main"], "corridor: one edge, main")
    check(np.array_equal(f.pos_m, raw.pos_m) and np.array_equal(f.lane, raw.lane),
          "corridor: positions and lanes are SUMO's, unchanged")
    # (its figures, ts_main_<k>.png, are checked by ttest_plot_fcd)


def main():
    check(os.path.isfile(CLI), "the CLI is built: %s" % CLI)
    check(shutil.which("netconvert") is not None, "netconvert is installed")
    for tool in ("node", "npm"):
        check(shutil.which(tool) is not None, "%s is installed" % tool)
    check(os.path.isfile("/usr/bin/chromium"), "Debian chromium is installed")
    if failures:
        return 1
    cp_ttest.fresh_dir(os.path.basename(WORK))
    lane_drop()
    site()
    example()
    corridor()
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
