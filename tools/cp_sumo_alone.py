#!/usr/bin/python3
"""cp_sumo_alone: the `sumo` binary alone on a cavplatoon run's scenario (issue 17 item 1).

usage: tools/cp_sumo_alone.py CONFIG [--set section.key=value]... --out DIR
                              [--cavplatoon PATH] [--run]

Writes DIR/alone.rou.xml (the run's vehicles as a route file, with their vTypes) and
DIR/command.txt (the `sumo` command line, one argument a line); --run also runs it. The
benchmark (tools/bench) and the FCD table (issue 17 item 3) import it:

    import cp_sumo_alone
    scn = cp_sumo_alone.prepare(cli, config, sets, workdir)
    argv = cp_sumo_alone.sumo_argv(scn)                 # no output files
    argv = cp_sumo_alone.sumo_argv(scn, fcd="x.xml")    # with our run's FCD options

What "the same scenario" means here:
- Network, vTypes file, options: the run's own sumocfg (net, routes, additional files, its
  processing options: ballistic steps, collision handling), the run's step length, end time
  (run.duration_s: the same number of steps as the run), SUMO seed (summary.json
  sumo_seed), scenario.sumo_args and --lanechange.duration when lc.duration_s > 0.
- Vehicles: exactly the ones our run inserts, with their lane, position, speed and departure
  time as SUMO recorded them (its --vehroute-output of a short run of ours, which writes
  what Vehicle.add asked for). The short run lasts until every vehicle has departed.
- Human drivers (THV, CHV): SUMO's EIDM as in our run ([human] model = sumo), each with its
  own time headway: their vehicle-specific vTypes ("THV@v012", made by our Vehicle.setTau)
  are copied from a --save-state of that short run, which writes every vType SUMO holds. A
  CHV keeps the type it had then (CHV or CHV_EXACT): SUMO alone cannot switch a CHV's
  perception when its leader's connectivity changes, as our loop does.
- Automated vehicles: SUMO's own CACC (vType SUMO_CACC of the scenario's vtypes file, the
  paper's headway), lane changes off: the same as [cav] controller = sumo-cacc, except that
  they are SUMO_CACC from the start (insertionChecks="none" so that SUMO accepts the exact
  placement, as our Vehicle.add of another type followed by setType does).
- Lane leaders: CHOICE. Without TraCI nothing can make a vehicle follow a speed profile
  (NGSIM or CSV): a variable speed sign would cap every vehicle of the lane, and <stop>s
  only stop. Each leader cruises instead at its departure speed (the profile's first
  sample): its own vType, SUMO's Krauss with sigma 0 and maxSpeed = that speed, lane changes
  off. The column behind it follows it with the same models, so SUMO computes the same
  vehicles with the same car-following models every step; only the leaders' speed history
  differs (constant instead of the NGSIM profile), which changes the traffic, not the work
  per vehicle and step.
Only traffic.source = fleet (the corridor column) is supported: with route-file traffic
SUMO alone is simply the sumocfg.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cp_io  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
AUTOMATED = {"AV", "CAV", "CAVu", "CAVu-LC", "SUMO_CACC"}


class Scenario:
    """What sumo_argv needs: the files and the run's settings."""

    def __init__(self, sumo_cfg, routes, step_s, duration_s, sumo_seed, sumo_args,
                 lc_duration_s, vehicles, workdir, late_types=0, refused=0):
        self.sumo_cfg = sumo_cfg          # the run's sumocfg (absolute)
        self.routes = routes              # the generated route file (absolute)
        self.step_s = step_s
        self.duration_s = duration_s
        self.sumo_seed = sumo_seed
        self.sumo_args = sumo_args        # list of extra SUMO arguments (scenario.sumo_args)
        self.lc_duration_s = lc_duration_s
        self.vehicles = vehicles          # how many vehicles the route file holds
        self.workdir = workdir
        self.late_types = late_types      # humans departed too late for their own vType
        self.refused = refused            # vehicles our run still held back at its end


def resolved_config(cli, config, sets):
    """The run's resolved configuration ({section: {key: value}}) from `cavplatoon config`."""
    cmd = [cli, "config", config]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       env=_env())
    if r.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (" ".join(cmd), r.returncode,
                                                       r.stderr.decode(errors="replace")
                                                       .strip()[-400:]))
    out, sec = {}, None
    for line in r.stdout.decode().splitlines():
        if line.startswith("[") and line.rstrip().endswith("]"):
            sec = out.setdefault(line.strip()[1:-1], {})
        elif sec is not None and " = " in line:
            k, v = line.split(" = ", 1)
            sec[k.strip()] = v.split("  ; ", 1)[0].strip()
    return out


def _env():
    env = dict(os.environ)
    env.setdefault("SUMO_HOME", "/usr/share/sumo")
    return env


def _fmt(x):
    return "%.17g" % x


def _short_run(cli, config, sets, cfg, work, seconds):
    """A run of ours of `seconds` that writes SUMO's vehroute output and a saved state at
    its last step; returns (vehroute path, state path, summary dict)."""
    out = os.path.join(work, "short")
    vr = os.path.join(work, "vehroute.xml")
    st = os.path.join(work, "state.xml")
    step = float(cfg["run"]["step_s"])
    extra = cfg["scenario"].get("sumo_args", "none")
    # --precision 17: positions, speeds and headways as exact as the doubles we gave SUMO
    mine = ("--vehroute-output %s --vehroute-output.write-unfinished true "
            "--save-state.times %s --save-state.files %s --precision 17"
            % (vr, _fmt(seconds - step), st))
    args = mine if extra == "none" else extra + " " + mine
    cmd = [cli, "run", config, "--out", out]
    for s in sets + ["run.fcd=false", "run.duration_s=%s" % _fmt(seconds),
                     "scenario.sumo_args=" + args]:
        cmd += ["--set", s]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=_env())
    if r.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (" ".join(cmd), r.returncode,
                                                       r.stderr.decode(errors="replace")
                                                       .strip()[-400:]))
    import json
    with open(os.path.join(out, "summary.json")) as f:
        summ = json.load(f)
    shutil.rmtree(out, ignore_errors=True)
    return vr, st, summ


def _vtype_xml(el):
    return ET.tostring(el, encoding="unicode").strip()


def prepare(cli, config, sets, workdir, settle_s=None):
    """Makes the route file of SUMO alone for the run `cli run config --set sets...` in
    workdir (which must exist); returns a Scenario. settle_s: length of the short run that
    reads the vehicles (default: until all departed, at most run.duration_s)."""
    cfg = resolved_config(cli, config, sets)
    if cfg.get("traffic", {}).get("source", "fleet") != "fleet":
        raise cp_io.InputError("%s: traffic.source = %s: only the corridor column (fleet) "
                               "has a route file to make" % (config, cfg["traffic"]["source"]))
    duration = float(cfg["run"]["duration_s"])
    step = float(cfg["run"]["step_s"])
    expected = int(cfg["traffic"]["vehicles"]) + int(cfg["scenario"]["lanes"])
    # SUMO inserts a lane's column over a few steps (1 s for the default corridor, ~20 s
    # for 5000 vehicles on 16 lanes): a short run that long, longer while vehicles wait.
    # A human's own vType is made after its departure step (Vehicle.setTau), so the state
    # saved at the last step holds those of vehicles that departed before it.
    seconds = settle_s or min(duration, 5.0)
    while True:
        vr, st, summ = _short_run(cli, config, sets, cfg, workdir, seconds)
        vehicles = ET.parse(vr).getroot().findall("vehicle")
        last = max([float(v.get("depart")) for v in vehicles] or [0.0])
        if (summ.get("insertion_refused", 0) == 0 and last < seconds - 1.5 * step) \
                or seconds >= duration:
            break
        seconds = min(duration, seconds * 4)
    state = ET.parse(st).getroot()
    types = {t.get("id"): t for t in state.findall("vType")}
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             "<!-- SUMO alone on the scenario of %s (tools/cp_sumo_alone.py): the vehicles "
             "of that run, automated ones as SUMO_CACC, lane leaders cruising at their "
             "departure speed. -->" % os.path.basename(config),
             "<routes>"]
    own_types, vehs, late = [], [], 0
    vehicles.sort(key=lambda v: (float(v.get("depart")), v.get("id")))
    for v in vehicles:
        vid, ty = v.get("id"), v.get("type")
        base = ty.split("@", 1)[0]
        attrs = {"id": vid, "depart": v.get("depart"), "departLane": v.get("departLane"),
                 "departPos": v.get("departPos"), "departSpeed": v.get("departSpeed")}
        if base in AUTOMATED:
            attrs["type"] = "SUMO_CACC"
            attrs["insertionChecks"] = "none"
        elif base == "LEAD":
            tid = "LEAD_ALONE@" + vid
            own_types.append('    <vType id="%s" vClass="passenger" length="5" width="1.8" '
                             'minGap="2" accel="4" decel="8" emergencyDecel="8" '
                             'maxSpeed="%s" speedFactor="1" speedDev="0" sigma="0" '
                             'carFollowModel="Krauss" lcStrategic="-1" lcSpeedGain="0" '
                             'lcKeepRight="0" lcCooperative="0"/>'
                             % (tid, v.get("departSpeed")))
            attrs["type"] = tid
        else:
            if "@" in ty and ty not in types:
                # departed in the run's last step (its own type came after the state):
                # the type's mean headway, for the last step only
                ty = base
                late += 1
            elif "@" in ty:
                own_types.append("    " + _vtype_xml(types[ty]))
            attrs["type"] = ty
        vehs.append("    <vehicle %s>\n        <route edges=\"%s\"/>\n    </vehicle>" % (
            " ".join('%s="%s"' % kv for kv in attrs.items()),
            v.find("route").get("edges")))
    lines += own_types + vehs + ["</routes>", ""]
    routes = os.path.join(os.path.abspath(workdir), "alone.rou.xml")
    cp_io.write_text(routes, "\n".join(lines))
    extra = cfg["scenario"].get("sumo_args", "none")
    return Scenario(sumo_cfg=cfg["scenario"]["sumo_cfg"], routes=routes, step_s=step,
                    duration_s=duration, sumo_seed=summ["sumo_seed"],
                    sumo_args=[] if extra == "none" else extra.split(),
                    lc_duration_s=float(cfg["lc"]["duration_s"]), vehicles=len(vehicles),
                    workdir=os.path.abspath(workdir), late_types=late,
                    refused=summ.get("insertion_refused", 0))


def sumo_argv(scn, fcd=None, fcd_args=None, extra=None, binary="sumo"):
    """The `sumo` command of SUMO alone. fcd: an FCD file to write with our run's FCD
    options (acceleration, precision 6; our per-vehicle parameters do not exist here), or
    fcd_args: your own FCD arguments instead; extra: more arguments, last."""
    argv = [binary, "-c", scn.sumo_cfg,
            # replaces the sumocfg's route files: ours name no route id (inline routes)
            "--route-files", scn.routes,
            "--seed", str(scn.sumo_seed), "--step-length", _fmt(scn.step_s),
            "--begin", "0", "--end", _fmt(scn.duration_s),
            "--log", os.path.join(scn.workdir, "sumo-alone.log"),
            "--no-warnings", "true"]
    if fcd is not None:
        argv += ["--fcd-output", fcd, "--fcd-output.acceleration", "true", "--precision", "6"]
    if fcd_args:
        argv += list(fcd_args)
    argv += scn.sumo_args
    if scn.lc_duration_s > 0:
        argv += ["--lanechange.duration", _fmt(scn.lc_duration_s)]
    return argv + list(extra or [])


def find_cli(arg=None):
    for c in [arg, os.environ.get("CAVPLATOON"), os.path.join(ROOT, "build", "cavplatoon")]:
        if c and os.access(c, os.X_OK):
            return c
    raise cp_io.InputError("no cavplatoon binary (give --cavplatoon PATH or set CAVPLATOON)")


def main(argv):
    ap = argparse.ArgumentParser(prog="cp_sumo_alone.py",
                                 description="the sumo binary alone on a run's scenario")
    ap.add_argument("config")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    ap.add_argument("--out", required=True, help="folder for alone.rou.xml and command.txt")
    ap.add_argument("--cavplatoon", help="CLI binary (default $CAVPLATOON, build/cavplatoon)")
    ap.add_argument("--run", action="store_true", help="also run sumo")
    a = ap.parse_args(argv)
    cli = find_cli(a.cavplatoon)
    if not os.path.isfile(a.config):
        raise cp_io.InputError("%s: no such file" % a.config)
    os.makedirs(a.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="cp-alone-")
    try:
        scn = prepare(cli, os.path.abspath(a.config), a.set, work)
        final = os.path.join(os.path.abspath(a.out), "alone.rou.xml")
        shutil.copyfile(scn.routes, final + ".tmp")
        os.replace(final + ".tmp", final)
        scn.routes, scn.workdir = final, os.path.abspath(a.out)
        argv_ = sumo_argv(scn)
        cp_io.write_text(os.path.join(a.out, "command.txt"), "\n".join(argv_) + "\n")
        print("%d vehicles -> %s (%d still waiting to enter at the end of the run; %d "
              "humans with their type's mean headway: departed in the last step)"
              % (scn.vehicles, final, scn.refused, scn.late_types))
        print(" ".join(argv_))
        if a.run:
            r = subprocess.run(argv_, env=_env())
            if r.returncode != 0:
                raise RuntimeError("sumo failed (exit %d)" % r.returncode)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    cp_io.run_main("cp_sumo_alone.py", main)
