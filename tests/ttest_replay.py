"""ttest_replay: tools/replay in a real browser (issue 9).

Runs a short real run (30 s of configs/default.ini), writes its replay page, and opens it in
Debian's /usr/bin/chromium driven by playwright-core (pinned in tests/browser/package.json
and package-lock.json, installed with `npm ci` into $CP_BUILD_DIR/browser-deps). The
driver tests/browser/replay_check.js reports what it saw; this script checks it against the
FCD, read here independently with xml.etree.ElementTree.iterparse:
  - the page is one file: it makes no request other than itself and has no script error;
  - at frame 0 the canvas shows exactly the vehicles whose body [pos - 5 m, pos] meets the
    200 m window centred on the followed vehicle (the first automated one), and a pixel at
    the centre of each drawn rectangle is not road colour;
  - moving the slider to the middle frame changes the time to that frame's FCD time and
    moves the vehicles to their FCD positions at that time (to 1 cm);
  - clicking a vehicle rectangle selects it, and the info panel shows its id, type, mode,
    speed (FCD, to 0.01 m/s) and the gap to its leader computed from the FCD positions;
  - Play advances the frame;
  - a second page, made from a copy of the FCD with an extra svis_front parameter, shows
    that parameter in the info panel.
Screenshots are kept as $CP_BUILD_DIR/ttest_replay/replay.png and replay_params.png.
Missing chromium, node or playwright-core is a failure, never a skip.
"""

import json
import os
import re
import shutil
import sys
import xml.etree.ElementTree as ET

import cp_ttest
from cp_ttest import BUILD, CLI, SRC, check, failures, run

WORK = os.path.join(BUILD, "ttest_replay")
AUTOMATED = ("AV", "CAV", "CAVu", "CAVu-LC")
LENGTH_M = 5.0     # every vType in sumo_scenarios/us101/vtypes.add.xml is 5 m long
WINDOW_M = 200.0   # the page's default window
FRAME_S = 0.5      # tools/replay default: one frame per 0.5 s


def read_fcd(path):
    """{time: {id: dict(attrs)}} of an FCD file, by ElementTree.iterparse."""
    steps = {}
    cur = None
    for ev, el in ET.iterparse(path, events=("start", "end")):
        if ev == "start" and el.tag == "timestep":
            cur = steps.setdefault(round(float(el.get("time")), 3), {})
        elif ev == "end" and el.tag == "vehicle":
            cur[el.get("id")] = dict(el.attrib)
            el.clear()
        elif ev == "end" and el.tag == "timestep":
            el.clear()
    return steps


def drive(page, shot, deps):
    """Runs the browser driver on one page; returns its observations (or None)."""
    profile = os.path.join(WORK, "profile-" + os.path.basename(shot).split(".")[0])
    shutil.rmtree(profile, ignore_errors=True)
    r = cp_ttest.browser("replay_check.js", [page, shot, profile], deps)
    check(r.returncode == 0, "the browser driver ran on %s" % os.path.basename(page))
    if r.returncode != 0:
        return None
    return json.loads(r.stdout.strip().splitlines()[-1])


def info_value(info, key):
    m = re.search(r"^%s\s+(.*)$" % re.escape(key), info, re.M)
    return m.group(1).strip() if m else None


def main():
    check(os.path.isfile("/usr/bin/chromium"), "Debian chromium is installed (/usr/bin/chromium)")
    check(shutil.which("node") is not None, "node is installed")
    check(shutil.which("npm") is not None, "npm is installed")
    if failures:
        return 1
    cp_ttest.fresh_dir(os.path.basename(WORK))
    rundir = os.path.join(WORK, "run")
    r = run([CLI, "run", os.path.join(SRC, "configs", "default.ini"),
             "--set", "run.duration_s=30", "--out", rundir])
    check(r.returncode == 0, "a 30 s run completes (exit %d: %s)" % (r.returncode,
                                                                   r.stderr.strip()[-300:]))
    fcd_path = os.path.join(rundir, "fcd.xml")
    check(os.path.isfile(fcd_path), "the run wrote fcd.xml")
    if failures:
        return 1
    page = os.path.join(WORK, "replay.html")
    r = run([sys.executable, os.path.join(SRC, "tools", "replay"), rundir, "--out", page])
    print(r.stdout, r.stderr)
    check(r.returncode == 0 and os.path.isfile(page), "tools/replay writes the page")
    if failures:
        return 1
    html = open(page, encoding="utf-8").read()
    check(re.search(r"(src|href)\s*=\s*[\"']?(https?:)?//", html) is None,
          "the page references no external script, style or image")
    print("page size %d bytes" % len(html.encode()))

    steps = read_fcd(fcd_path)
    times = sorted(steps)
    deps = cp_ttest.browser_deps("browser-deps")
    if failures:
        return 1
    obs = drive(page, os.path.join(WORK, "replay.png"), deps)
    if obs is None:
        return 1
    check(not obs["page_errors"] and not obs["console_errors"],
          "no script errors (%s %s)" % (obs["page_errors"], obs["console_errors"]))
    others = [u for u in obs["requests"] if not u.startswith("file://")]
    check(others == [], "no network request (%s)" % others)
    n_frames = len(range(0, len(times), int(round(FRAME_S / (times[1] - times[0])))))
    check(obs["frame_count"] == n_frames, "%d frames (expected %d)" % (obs["frame_count"],
                                                                       n_frames))

    # Frame 0: which vehicles should be inside the window around the followed vehicle.
    first = steps[times[0]]
    ids = sorted({i for s in steps.values() for i in s})
    types = {}
    for t in times:
        for i, a in steps[t].items():
            types.setdefault(i, a["type"].split("@")[0])
    follow = next(i for i in ids if types[i] in AUTOMATED)
    c = float(first[follow]["pos"])
    expect0 = sorted(i for i, a in first.items()
                     if float(a["pos"]) >= c - WINDOW_M / 2 - 1
                     and float(a["pos"]) - LENGTH_M <= c + WINDOW_M / 2 + 1)
    drawn0 = sorted(d["id"] for d in obs["drawn0"])
    check(obs["visible0"] > 0, "vehicles are drawn at frame 0 (%d)" % obs["visible0"])
    check(drawn0 == expect0, "frame 0 draws the vehicles in the window around %s: %s vs %s"
          % (follow, drawn0, expect0))

    # After the slider.
    target = obs["frame_count"] // 2
    t1 = times[target * int(round(FRAME_S / (times[1] - times[0])))]
    check(obs["frame1"] == target, "the slider moved to frame %d (%s)" % (target, obs["frame1"]))
    check(abs(obs["time1"] - t1) < 1e-6, "time after the slider %.3f s (FCD %.3f s)"
          % (obs["time1"], t1))
    moved = 0
    for d in obs["drawn1"]:
        a = steps[t1].get(d["id"])
        check(a is not None and abs(d["pos_m"] - float(a["pos"])) <= 0.006,
              "%s drawn at %.2f m = FCD pos at %.1f s" % (d["id"], d["pos_m"], t1))
        d0 = next((x for x in obs["drawn0"] if x["id"] == d["id"]), None)
        if d0 is not None and abs(d0["pos_m"] - d["pos_m"]) > 1.0:
            moved += 1
    check(obs["visible1"] > 0 and moved > 0, "positions changed after the slider (%d moved)"
          % moved)
    check(obs["pixel_hits"] == obs["visible1"],
          "every drawn rectangle shows non-road pixels (%d of %d)" % (obs["pixel_hits"],
                                                                      obs["visible1"]))

    # The clicked vehicle and its info panel.
    vid = obs["clicked"]
    check(vid is not None and obs["selected"] == vid, "clicking selects %s (%s)"
          % (vid, obs["selected"]))
    info = obs["info"]
    print(info)
    a = steps[t1][vid]
    check(info_value(info, "id") == vid, "info shows the id")
    check(info_value(info, "type") == types[vid], "info shows the type %s" % types[vid])
    mode = a.get("ctrl", "")
    shown_mode = info_value(info, "mode") or ""
    check(mode != "" and shown_mode.startswith(mode), "info shows mode %s (%s)" % (mode,
                                                                               shown_mode))
    sp = info_value(info, "speed") or ""
    m = re.match(r"([-\d.]+) m/s", sp)
    check(m is not None and abs(float(m.group(1)) - float(a["speed"])) <= 0.011,
          "info speed %s = FCD %s" % (sp, a["speed"]))
    lane = a["lane"]
    p = float(a["pos"])
    ahead = [(float(b["pos"]), j) for j, b in steps[t1].items()
             if b["lane"] == lane and float(b["pos"]) > p]
    gap_txt = info_value(info, "gap to leader")
    if ahead:
        lp, lid = min(ahead)
        gap = lp - LENGTH_M - p
        m = re.match(r"([-\d.]+) m", gap_txt or "")
        check(m is not None and abs(float(m.group(1)) - gap) <= 0.03,
              "info gap %s = %.3f m to %s from the FCD" % (gap_txt, gap, lid))
        check((info_value(info, "leader") or "").startswith(lid), "info leader is %s" % lid)
    else:
        check(gap_txt is None and "none in this lane" in info, "info: no leader")
    check(obs["playing"] and obs["frame_after_play"] > obs["frame1"],
          "Play advances the frame (%d -> %d)" % (obs["frame1"], obs["frame_after_play"]))
    shot = os.path.join(WORK, "replay.png")
    check(os.path.isfile(shot) and open(shot, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
          and os.path.getsize(shot) > 10000, "screenshot kept: %s" % shot)

    # Extra FCD parameters (e.g. SVIS states) are shown when present.
    prun = os.path.join(WORK, "run_params")
    os.makedirs(prun, exist_ok=True)
    shutil.copy(os.path.join(rundir, "config.ini"), prun)
    with open(fcd_path) as src, open(os.path.join(prun, "fcd.xml"), "w") as dst:
        for line in src:
            if "<vehicle " in line:
                line = line.replace("/>", ' svis_front="connected"/>', 1)
            dst.write(line)
    ppage = os.path.join(WORK, "replay_params.html")
    r = run([sys.executable, os.path.join(SRC, "tools", "replay"), prun, "--out", ppage])
    check(r.returncode == 0, "tools/replay reads an FCD with an extra parameter")
    pobs = drive(ppage, os.path.join(WORK, "replay_params.png"), deps)
    if pobs is not None:
        check(info_value(pobs["info"], "svis_front") == "connected",
              "info shows the svis_front parameter")
    print("screenshots: %s %s" % (shot, os.path.join(WORK, "replay_params.png")))
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
