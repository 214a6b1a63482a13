"""ttest_python_loop.py: the Python binding's worked example, tools/examples/python_loop.py (a
plain Python libsumo loop driven by the controller), against `cavplatoon run` (issue 19).

- On the default corridor shortened to 60 s it gives the same summary.json as `cavplatoon
  run` of the same configuration and seed (every value but the wall time, exactly), and the
  same vehicles.csv, svis_events.csv, lc_blocked.csv and fcd.xml body; through TraCI
  (--traci, vehicle subscriptions) too, on 20 s; and on configs/lanechange/join.ini, where a
  CAVu-LC vehicle changes lanes.
(Its arguments, errors and --compare failing: tests/ttest_python_example.py.)
"""
import json
import os
import subprocess
import tempfile
import unittest

from cp_ttest import CLI, PY, SRC, fcd_body, lib_env as env

EXAMPLE = os.path.join(SRC, "tools", "examples", "python_loop.py")
DEFAULT = os.path.join(SRC, "configs", "default.ini")
JOIN = os.path.join(SRC, "configs", "lanechange", "join.ini")


def leaves(j, prefix=""):
    if isinstance(j, dict):
        out = {}
        for k, v in j.items():
            out.update(leaves(v, prefix + k + "."))
        return out
    if isinstance(j, list):
        out = {}
        for i, v in enumerate(j):
            out.update(leaves(v, "%s%d." % (prefix, i)))
        return out
    return {prefix[:-1]: j}


class Example(unittest.TestCase):
    def run_pair(self, duration, traci=False, config=DEFAULT):
        d = tempfile.mkdtemp(prefix="ttest_pybind_")
        sets = ["--set", "run.duration_s=%g" % duration] if duration else []
        c_out, py_out = os.path.join(d, "c"), os.path.join(d, "py")
        subprocess.run([CLI, "run", config] + sets + ["--out", c_out], check=True,
                       env=env(), capture_output=True)
        cmd = [PY, EXAMPLE, config] + sets + ["--out", py_out, "--compare",
                                              os.path.join(c_out, "summary.json")]
        p = subprocess.run(cmd + (["--traci"] if traci else []), env=env(),
                           capture_output=True, text=True)
        return d, c_out, py_out, p

    def check_same(self, c_out, py_out, p):
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("summary values equal", p.stdout)
        with open(os.path.join(c_out, "summary.json")) as f:
            cs = json.load(f)
        with open(os.path.join(py_out, "summary.json")) as f:
            ps = json.load(f)
        # the example's own comparison is checked independently here
        cl, pl = leaves(cs), leaves(ps)
        for k in ("wall_time_s",):
            cl.pop(k, None)
            pl.pop(k, None)
        cl = {k: v for k, v in cl.items() if not k.startswith(("timing.", "profile."))}
        pl = {k: v for k, v in pl.items() if not k.startswith(("timing.", "profile."))}
        self.assertEqual(pl, cl)
        self.assertGreater(cs["metrics"]["cav"]["platooning_utilization"], 0)
        self.assertGreater(cs["svis"]["identifications"], 0)
        for name in ("vehicles.csv", "svis_events.csv", "lc_blocked.csv"):
            with open(os.path.join(c_out, name), "rb") as a, \
                    open(os.path.join(py_out, name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)
        self.assertEqual(fcd_body(os.path.join(c_out, "fcd.xml")),
                         fcd_body(os.path.join(py_out, "fcd.xml")))

    def test_libsumo_loop_equals_cavplatoon_run(self):
        d, c_out, py_out, p = self.run_pair(60)
        self.check_same(c_out, py_out, p)
        subprocess.run(["rm", "-rf", d])

    def test_lane_changes_equal_cavplatoon_run(self):
        """configs/lanechange/join.ini (90 s): a CAVu-LC vehicle changes lanes to join a
        platoon (the lane-change commands, lc_blocked.csv), through libsumo."""
        d, c_out, py_out, p = self.run_pair(None, config=JOIN)
        self.check_same(c_out, py_out, p)
        with open(os.path.join(py_out, "summary.json")) as f:
            self.assertGreater(json.load(f)["lane_changes"]["total"], 0)
        subprocess.run(["rm", "-rf", d])

    def test_traci_loop_equals_cavplatoon_run(self):
        d, c_out, py_out, p = self.run_pair(20, traci=True)
        self.check_same(c_out, py_out, p)
        subprocess.run(["rm", "-rf", d])


if __name__ == "__main__":
    unittest.main(verbosity=2)
