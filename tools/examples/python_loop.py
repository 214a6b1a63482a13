#!/usr/bin/python3
"""python_loop.py: a plain Python libsumo (or TraCI) loop driven by the cavplatoon controller.

The worked example of the Python binding (tools/python/cavplatoon, docs/API.md "Python"):
the loop below is the user's own SUMO script; cavplatoon only decides. It does, call for
call, what `cavplatoon run` does with SUMO (src/sim.c, shim/sumo_shim.cpp), so that for the
same configuration and seed it gives the same summary metrics:

  start     sumo -c scenario.sumo_cfg --seed <controller's SUMO seed> --step-length run.step_s
            (--log, --fcd-output with the controller's FCD parameters when --out is given and
            run.fcd is on; scenario.sumo_args; --lanechange.duration with lc.duration_s > 0)
  insert    the controller's fleet list: Vehicle.add(id, route, type, "now", lane, pos, speed)
  each step (from the second on) take the snapshot of every vehicle (getIDList; lane, lane
            index, lane position, position, speed, acceleration; length and minGap read once
            per vehicle and type), find each vehicle's leader (the next vehicle of the same
            lane in the snapshot sorted by lane index, position and handle; a lane's front
            vehicle asks getLeader), hand it to the controller and apply its commands;
            step; report departures, arrivals, teleports, the [faults] removal and
            collisions, in that order.
  end       the vehicles SUMO still holds back, finish, summary.

  python_loop.py configs/default.ini --set run.duration_s=60 --out /tmp/py60
  python_loop.py configs/default.ini --traci                 # TraCI over a socket instead
  python_loop.py configs/default.ini --no-controller         # the same SUMO calls, no controller

--out DIR (created; must not exist) receives what `cavplatoon run` writes there: summary.json,
vehicles.csv, svis_events.csv, lc_blocked.csv, fcd.xml, sumo.log and sumo-console.log (SUMO's
warnings; without --out they stay on stderr, as in any libsumo script). --compare SUMMARY.json
prints every number of the two summaries that differs (exit 1 when one does).
--no-controller is the benchmark baseline (tools/examples/bench_python_loop): the same
snapshot, leader and event calls and a setSpeed for every vehicle the controller would
command (to its current speed), the same take-over at departure, no controller call.

Exit status (docs/EXIT-STATUS.md): 0 done, 1 SUMO or the controller failed during the run
(or --compare found a difference), 2 bad arguments or configuration, 3 interrupted.
"""

import argparse
import contextlib
import io
import json
import math
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # tools/cp_io.py

import cp_io  # noqa: E402  (first: a signal from here on exits with status 3)

FCD_PARAMS = "ctrl,ctrl_id,svis_front,svis_second,svis_left,svis_right"
# keys of summary.json that measure the machine, not the run
TIMING_KEYS = ("wall_time_s", "timing", "profile")


def import_binding():
    """The binding: the one on the Python path (PYTHONPATH=build/python, an install), else
    this source tree's tools/python (which finds the library by $CAVPLATOON_LIB or in
    build/)."""
    try:
        import cavplatoon
    except ImportError:
        sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
        try:
            import cavplatoon
        except ImportError as e:
            raise RuntimeError(str(e))
    return cavplatoon


def sumo_module(traci):
    """libsumo (in-process) or traci (socket to a sumo it starts): the same API."""
    sys.path.append(os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
    if traci:
        import traci as mod
    else:
        import libsumo as mod
    return mod


class Sumo:
    """The SUMO side of the loop: the calls `cavplatoon run` makes (shim/sumo_shim.cpp)."""

    def __init__(self, mod, args, traci, subscriptions):
        self.t = mod
        self.traci = traci
        c = mod.constants
        self.subs = [c.VAR_LANE_ID, c.VAR_LANE_INDEX, c.VAR_LANEPOSITION, c.VAR_POSITION,
                     c.VAR_SPEED, c.VAR_ACCELERATION] if subscriptions else None
        self.v = mod.vehicle
        self.sim = mod.simulation
        self.info = {}  # id -> (length, minGap), read once (cleared by setType, setLength)
        self.types = None
        if traci:
            try:
                # sumo is another process, with its own stderr; traci prints its connection
                # retries on stdout, which is the summary's: they are dropped
                with contextlib.redirect_stdout(io.StringIO()):
                    mod.start(args)
            except Exception as e:
                raise RuntimeError("SUMO did not start: %s" % e)
            return
        # As the shim does: SUMO prints why it cannot start ("No option with the name
        # 'bogus-opt' exists.") on stderr and then throws a generic "Could not parse
        # commandline options."; catch its stderr while it starts and keep its "Error:"
        # lines for the one-line message. On success the text is passed on.
        sys.stderr.flush()
        with tempfile.TemporaryFile() as caught:
            saved = os.dup(2)
            os.dup2(caught.fileno(), 2)
            err = None
            try:
                mod.start(args)
            except Exception as e:
                err = e
            finally:
                os.dup2(saved, 2)
                os.close(saved)
            caught.seek(0)
            text = caught.read().decode(errors="replace")
        if err is None:
            sys.stderr.write(text)
            return
        reasons = [ln[6:].strip() for ln in text.splitlines() if ln.startswith("Error:")]
        if str(err) and str(err) not in " ".join(reasons):
            reasons.append(str(err))
        # SUMO refusing its options or scenario is bad input (exit 2), as for `run`
        raise cp_io.InputError("SUMO did not start: %s" % " ".join(reasons))

    def close(self):
        try:
            self.t.close()
        except Exception:
            pass

    def version(self):
        # libsumo: simulation.getVersion(); traci: traci.getVersion() (the same pair)
        get = self.t.getVersion if self.traci else self.sim.getVersion
        return get()[1]

    def static(self, vid):
        si = self.info.get(vid)
        if si is None:
            si = self.info[vid] = (self.v.getLength(vid), self.v.getMinGap(vid))
        return si

    def subscribe(self, vid):
        """With subscriptions: the snapshot's six values of vid come with every step."""
        if self.subs is not None:
            self.v.subscribe(vid, self.subs)

    def snapshot(self):
        """[id, lane, lane_index, lane_pos, x, y, v, a, length, has_leader, leader, gap]
        per vehicle, getIDList's order; the leader fields are filled by leaders()."""
        v = self.v
        out = []
        if self.subs is not None:
            res = v.getAllSubscriptionResults()
            c = self.t.constants
            for vid in v.getIDList():
                r = res[vid]
                x, y = r[c.VAR_POSITION]
                out.append([vid, r[c.VAR_LANE_ID], r[c.VAR_LANE_INDEX], r[c.VAR_LANEPOSITION],
                            x, y, r[c.VAR_SPEED], r[c.VAR_ACCELERATION], self.static(vid)[0],
                            False, "", math.inf])
            return out
        for vid in v.getIDList():
            x, y = v.getPosition(vid)
            out.append([vid, v.getLaneID(vid), v.getLaneIndex(vid), v.getLanePosition(vid),
                        x, y, v.getSpeed(vid), v.getAcceleration(vid), self.static(vid)[0],
                        False, "", math.inf])
        return out

    def sumo_leader(self, s, range_m):
        """getLeader with shim's gap convention (+ the ego's minGap) and range filter."""
        ld = self.v.getLeader(s[0], range_m)
        if ld is None or not ld[0]:
            s[9], s[10], s[11] = False, "", math.inf
            return
        gap = ld[1] + self.static(s[0])[1]
        if gap > range_m:
            s[9], s[10], s[11] = False, "", math.inf
        else:
            s[9], s[10], s[11] = True, ld[0], gap

    def apply(self, c, Cmd):
        """One controller command, its parts in the header's order."""
        f, vid, v = c.flags, c.id, self.v
        if f & Cmd.TYPE:
            if f & Cmd.TYPE_IF_DEFINED:
                if self.types is None:
                    self.types = set(self.t.vehicletype.getIDList())
                ok = c.type in self.types
            else:
                ok = True
            if ok:
                v.setType(vid, c.type)
                self.info.pop(vid, None)
        if f & Cmd.LENGTH:
            v.setLength(vid, c.length_m)
            self.info.pop(vid, None)
        if f & Cmd.TAKE_CONTROL:
            v.setSpeedMode(vid, 0)
            v.setLaneChangeMode(vid, 512)
        if f & Cmd.OWN_LANE_CHANGES:
            v.setLaneChangeMode(vid, 1621)
        if f & Cmd.FREEZE_LANES:
            v.setLaneChangeMode(vid, 0)
        if f & Cmd.TAU:
            v.setTau(vid, c.tau_s)
        if f & Cmd.MODE:
            v.setParameter(vid, "ctrl", c.mode_name)
            v.setParameter(vid, "ctrl_id", str(c.mode))
            v.setColor(vid, c.rgba)
        if f & Cmd.SVIS:
            for key, val in c.svis_params.items():
                v.setParameter(vid, key, val)
        if f & Cmd.LANE:
            v.changeLane(vid, c.lane_index, c.lane_hold_s)
        if f & Cmd.SPEED:
            v.setSpeed(vid, c.v_mps)


def leaders_from_table(sumo, snap, handle_of, range_m):
    """Every known vehicle's leader as src/sim.c leaders_from_table: the next vehicle of the
    same lane in the snapshot sorted by (lane index, lane position, handle), when it is on
    the same lane id; a lane's front vehicle asks SUMO."""
    table = [s for s in snap if s[0] in handle_of]
    table.sort(key=lambda s: (s[2], s[3], handle_of[s[0]]))
    n = len(table)
    for k, me in enumerate(table):
        ld = table[k + 1] if k + 1 < n else None
        if ld is not None and ld[2] == me[2] and ld[1] == me[1]:
            gap = ld[3] - ld[8] - me[3]
            if gap <= range_m:
                me[9], me[10], me[11] = True, ld[0], gap
            else:
                me[9], me[10], me[11] = False, "", math.inf
            continue
        sumo.sumo_leader(me, range_m)


def route_length(text):
    """A route file's ngsim_length_m parameter as a length, 0 when absent or not a positive
    finite number (src/sim.c after_step)."""
    t = text.lstrip()  # strtod skips leading blanks; anything after the number rejects it
    if not t or t != t.rstrip() or "_" in t:
        return 0.0
    try:
        if t.lstrip("+-")[:2].lower() == "0x":
            x = float.fromhex(t)  # strtod reads C99 hex floats too
        else:
            x = float(t)
    except ValueError:
        return 0.0
    return x if math.isfinite(x) and x > 0 else 0.0


def sumo_args(ctl, out_dir):
    """SUMO's command line as src/sim.c open_sumo() builds it."""
    args = ["sumo", "-c", ctl.config("scenario.sumo_cfg"), "--seed", str(ctl.sumo_seed()),
            "--step-length", "%.17g" % ctl.config_float("run.step_s")]
    if out_dir is not None:
        args += ["--log", os.path.join(out_dir, "sumo.log")]
        if ctl.config("run.fcd") == "true":
            # the name and sampling of src/config.c cp_config_fcd_name / cp_config_fcd_every
            name = "fcd.xml.gz" if ctl.config("run.fcd_format") == "gz" else "fcd.xml"
            args += ["--fcd-output", os.path.join(out_dir, name),
                     "--fcd-output.acceleration", "true", "--fcd-output.params", FCD_PARAMS,
                     "--precision", "6"]
            step_s, period_s = ctl.config_float("run.step_s"), ctl.config_float("run.fcd_period_s")
            every = max(int(math.floor(period_s / step_s + 0.5)), 1) if period_s > 0 else 1
            if every > 1:
                args += ["--device.fcd.period", "%.17g" % (every * step_s)]
    extra = ctl.config("scenario.sumo_args")
    if extra != "none":
        args += extra.split()
    lc_duration = ctl.config_float("lc.duration_s")
    if lc_duration > 0:
        args += ["--lanechange.duration", "%.17g" % lc_duration]
    return args


def insert_fleet(sumo, ctl, fleet):
    """Checks the route's first edge holds the fleet, then inserts it exactly."""
    if not fleet:
        return
    cavplatoon = import_binding()
    route = ctl.config("scenario.route")
    try:
        edges = sumo.t.route.getEdges(route)
    except Exception as e:
        raise cp_io.InputError("scenario.route = '%s': %s" % (route, e))
    if not edges:
        raise cp_io.InputError("scenario.route = '%s': route has no edges" % route)
    edge = edges[0]
    n_lanes = sumo.t.edge.getLaneNumber(edge)
    lengths = [sumo.t.lane.getLength("%s_%d" % (edge, i)) for i in range(n_lanes)]
    try:
        ctl.check_network(edge, lengths)
    except cavplatoon.Error as e:
        raise cp_io.InputError(str(e))
    for f in fleet:
        sumo.v.add(f.id, f.route, f.type, "now", str(f.lane_index), "%.17g" % f.pos_m,
                   "%.17g" % f.v_mps)


def run(config, sets, out_dir=None, traci=False, controller=True, subscriptions=None):
    """Runs the configuration through a Python SUMO loop; returns (summary dict or None for
    --no-controller, steps, wall seconds of the loop)."""
    cavplatoon = import_binding()
    Cmd = cavplatoon.Cmd
    mod = sumo_module(traci)  # loading libsumo is the process's start, as for the C program
    wall0 = time.monotonic()  # as run's wall_time_s: from the configuration to the summary
    try:
        ctl = cavplatoon.Controller(config, sets, out_dir)
    except cavplatoon.Error as e:
        raise cp_io.InputError(str(e))
    sumo = None
    try:
        dt = ctl.config_float("run.step_s")
        steps = int(math.floor(ctl.config_float("run.duration_s") / dt + 0.5))  # lround
        range_m = ctl.config_float("sensors.radar_max_range_m")
        sumo_leaders = ctl.config_float("lc.duration_s") > 0  # vehicles may sit on two lanes
        routes = ctl.config("traffic.source") == "routes"
        fleet = ctl.fleet()
        args = sumo_args(ctl, out_dir)
        if subscriptions is None:
            subscriptions = traci  # one round trip per step instead of six per vehicle
        sumo = Sumo(mod, args, traci, subscriptions)
        ctl.set_simulator(sumo.version())
        insert_fleet(sumo, ctl, fleet)
        if routes:
            try:  # [vtypes] against the vTypes SUMO has read
                ctl.check_vtypes(sumo.t.vehicletype.getIDList())
            except cavplatoon.Error as e:
                raise cp_io.InputError(str(e))
        handle_of = {}       # vehicles the controller knows (departed, not arrived)
        commanded = set()    # --no-controller: the vehicles the controller would command
        drives = {cavplatoon.Role.LEAD, cavplatoon.Role.AV, cavplatoon.Role.CAV,
                  cavplatoon.Role.CAVU, cavplatoon.Role.CAVU_LC}
        role_of = {f.id: f.role for f in fleet}
        v, simu = sumo.v, sumo.sim
        t = 0.0
        for k in range(steps):
            if k > 0:
                snap = sumo.snapshot()
                if sumo_leaders:
                    for s in snap:
                        if s[0] in handle_of:
                            sumo.sumo_leader(s, range_m)
                else:
                    leaders_from_table(sumo, snap, handle_of, range_m)
                if controller:
                    for c in ctl.step(t, snap):
                        sumo.apply(c, Cmd)
                else:
                    for s in snap:
                        if s[0] in commanded:
                            v.setSpeed(s[0], s[6])
            simu.step()
            t = simu.getTime()
            # events of the step, in src/sim.c after_step()'s order
            for vid in simu.getDepartedIDList():
                sumo.subscribe(vid)
                if controller:
                    vtype, length, tau, min_gap = "", 0.0, 0.0, 0.0
                    if routes and vid not in handle_of:
                        # a vehicle of the route files enters: its type, the measured
                        # length a route file may carry (the site's NGSIM vehicles), its
                        # vType's spacing policy (for the user's own vTypes' humans)
                        vtype = v.getTypeID(vid)
                        length = route_length(v.getParameter(vid, "ngsim_length_m"))
                        tau = sumo.t.vehicletype.getTau(vtype)
                        min_gap = sumo.t.vehicletype.getMinGap(vtype)
                    handle, cmds = ctl.depart(t, vid, vtype, length, type_tau_s=tau,
                                              type_min_gap_m=min_gap)
                    if handle >= 0:
                        handle_of[vid] = handle
                    for c in cmds:
                        sumo.apply(c, Cmd)
                elif vid in role_of:
                    handle_of[vid] = len(handle_of)
                    if role_of[vid] in drives:
                        v.setSpeedMode(vid, 0)
                        v.setLaneChangeMode(vid, 512)
                        commanded.add(vid)
            for vid in simu.getArrivedIDList():
                sumo.info.pop(vid, None)
                handle_of.pop(vid, None)
                commanded.discard(vid)
                if controller:
                    ctl.arrive(vid)
            tele = simu.getStartingTeleportIDList()
            if controller:
                for vid in tele:
                    ctl.teleported(t, vid)
                rid = ctl.fault(t)
                if rid is not None:
                    v.remove(rid)
            cols = simu.getCollisions()
            if controller and cols:
                ctl.collisions(t, cols)
        refused = len(simu.getPendingVehicles())
        sumo.close()
        sumo = None
        if not controller:
            return None, steps, time.monotonic() - wall0
        ctl.finish(t, steps, refused, False)
        summary = ctl.summary()
        return summary, steps, time.monotonic() - wall0
    except cavplatoon.Error as e:
        raise RuntimeError("controller: %s" % e)
    except (mod.TraCIException, mod.FatalTraCIError) as e:
        raise RuntimeError("SUMO: %s" % e)  # a runtime failure (exit 1), as for `run`
    finally:
        if sumo is not None:
            sumo.close()
        ctl.close()


def numbers(j, prefix=""):
    """Every leaf of a JSON value, as {dotted.path: value}, timing keys left out."""
    out = {}
    if isinstance(j, dict):
        for k, val in j.items():
            if not prefix and k in TIMING_KEYS:
                continue
            out.update(numbers(val, prefix + k + "."))
    elif isinstance(j, list):
        for i, val in enumerate(j):
            out.update(numbers(val, "%s%d." % (prefix, i)))
    else:
        out[prefix[:-1]] = j
    return out


def compare(a, b):
    """[(key, a, b)] of every leaf that differs (or is missing on one side)."""
    na, nb = numbers(a), numbers(b)
    return [(k, na.get(k), nb.get(k)) for k in sorted(set(na) | set(nb))
            if na.get(k) != nb.get(k)]


def main(argv):
    ap = argparse.ArgumentParser(
        prog="python_loop.py", description=__doc__.split("\n\n")[0],
        epilog="See the module comment (head of this file) and docs/API.md, section Python.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("config", help="cavplatoon configuration (e.g. configs/default.ini)")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="override a configuration key, as cavplatoon run --set")
    ap.add_argument("--out", metavar="DIR",
                    help="write summary.json, the controller's files, fcd.xml and sumo.log "
                         "into DIR (created; must not exist)")
    ap.add_argument("--traci", action="store_true",
                    help="drive SUMO through TraCI (a sumo process and a socket) instead of "
                         "in-process libsumo")
    ap.add_argument("--subscriptions", choices=("on", "off"),
                    help="read the snapshot through vehicle subscriptions (one call per step) "
                         "instead of six getters per vehicle (default: on with --traci, off "
                         "with libsumo, as cavplatoon run)")
    ap.add_argument("--no-controller", action="store_true",
                    help="benchmark baseline: the same SUMO calls without the controller")
    ap.add_argument("--compare", metavar="SUMMARY_JSON",
                    help="compare the summary with this one (e.g. cavplatoon run's); exit 1 "
                         "when a number differs")
    ap.add_argument("--quiet", action="store_true", help="print only the wall time line")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else cp_io.EXIT_INPUT
    if not os.path.isfile(a.config):
        raise cp_io.InputError("%s: no such file" % a.config)
    if a.compare is not None and a.no_controller:
        raise cp_io.InputError("--compare needs the controller (no --no-controller)")
    ref = None
    if a.compare is not None:
        try:
            ref = json.loads(cp_io.read_text(a.compare))
        except ValueError as e:
            raise cp_io.InputError("%s: not JSON: %s" % (a.compare, e))
    if a.out is not None:
        if os.path.lexists(a.out):
            raise cp_io.InputError("%s: exists (give a new folder)" % a.out)
        os.mkdir(a.out)
    saved = None
    try:
        if a.out is not None:
            # as `run`: SUMO's console (warnings such as emergency braking) goes to
            # DIR/sumo-console.log, the terminal keeps ours
            sys.stderr.flush()
            saved = os.dup(2)
            fd = os.open(os.path.join(a.out, "sumo-console.log"),
                         os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
            os.dup2(fd, 2)
            os.close(fd)
        subs = None if a.subscriptions is None else a.subscriptions == "on"
        try:
            summary, steps, wall = run(a.config, a.set, a.out, a.traci, not a.no_controller,
                                       subs)
        finally:
            if saved is not None:
                sys.stderr.flush()
                os.dup2(saved, 2)
                os.close(saved)
    except BaseException:
        if a.out is not None:  # nothing half-written: the folder is ours, made above
            import shutil
            shutil.rmtree(a.out, ignore_errors=True)
        raise
    backend = ("traci" if a.traci else "libsumo") + (
        ", subscriptions" if (a.traci if a.subscriptions is None else a.subscriptions == "on")
        else "")
    print("python_loop: %s, %s: %d steps in %.2f s wall" %
          (backend, "no controller" if a.no_controller else "controller", steps, wall))
    if summary is None:
        return 0
    if a.out is not None:
        summary_out = dict(summary, wall_time_s=wall)
        cp_io.write_text(os.path.join(a.out, "summary.json"),
                         json.dumps(summary_out, indent=2) + "\n")
    if not a.quiet:
        m = summary.get("metrics", {})
        keys = ["collisions", "steps", "sim_time_s", "mode_share", "svis.identifications",
                "lane_changes.total"]
        flat = numbers(summary)
        for k in keys:
            vals = {p: val for p, val in flat.items() if p == k or p.startswith(k + ".")}
            for p in sorted(vals):
                print("  %-40s %s" % (p, vals[p]))
        for p in sorted(numbers(m)):
            if p.startswith(("all.", "cav.")):
                print("  %-40s %s" % ("metrics." + p, numbers(m)[p]))
    if ref is not None:
        diff = compare(summary, ref)
        if diff:
            print("python_loop: %d of %d summary values differ from %s:" %
                  (len(diff), len(numbers(summary)), a.compare))
            for k, x, y in diff:
                print("  %-50s python %r  reference %r" % (k, x, y))
            return cp_io.EXIT_RUNTIME
        print("python_loop: all %d summary values equal %s (timing keys aside)" %
              (len(numbers(summary)), a.compare))
    return 0


if __name__ == "__main__":
    cp_io.run_main("python_loop.py", main)
