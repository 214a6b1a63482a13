"""ttest_python_binding.py: the Python binding (tools/python/cavplatoon), issue 19 items 2-3.

- The ctypes structures have the sizes and field offsets the C compiler gives cavplatoon.h's
  (tests/api_layout.c), the same flag values and API version.
- The package imports from the build tree (build/python) and an install tree (cmake
  --install), each finding its own library; a wrong $CAVPLATOON_LIB fails the import.
- Error paths raise exceptions carrying the library's message: an unknown configuration
  key, a closed controller, a bad configuration file (file:line) or --set override, a call
  out of order (step after finish, summary before it), a NaN in the world state.
- Two controllers in one process are independent: interleaved, they give what one gives.
The worked example, tools/examples/python_loop.py: tests/ttest_python_example.py (its
arguments and errors) and tests/ttest_python_loop.py (its runs against `cavplatoon run`).
"""
import ctypes
import json
import os
import subprocess
import sys
import tempfile
import unittest

from cp_ttest import BUILD, LIB, PY, SRC

EXAMPLE = os.path.join(SRC, "tools", "examples", "python_loop.py")
DEFAULT = os.path.join(SRC, "configs", "default.ini")

os.environ.setdefault("CAVPLATOON_LIB", LIB)
sys.path.insert(0, os.path.join(SRC, "tools", "python"))
import cavplatoon  # noqa: E402


class Layout(unittest.TestCase):
    def test_structures_match_the_header(self):
        out = subprocess.run([os.path.join(BUILD, "tests", "api_layout")], check=True,
                             capture_output=True, text=True).stdout
        c = json.loads(out)
        self.assertEqual(c["api_version"], cavplatoon.API_VERSION)
        self.assertEqual(c["id_max"], cavplatoon.ID_MAX)
        for name, py in cavplatoon.STRUCTS.items():
            with self.subTest(struct=name):
                self.assertEqual(ctypes.sizeof(py), c[name]["size"])
                fields = [f[0] for f in py._fields_]
                self.assertEqual(sorted(fields), sorted(c[name]["fields"]))
                for f in fields:
                    self.assertEqual(getattr(py, f).offset, c[name]["fields"][f], f)
        for flag, value in c["flags"].items():
            self.assertEqual(getattr(cavplatoon.Cmd, flag), value, flag)
        for role, value in c["roles"].items():
            self.assertEqual(getattr(cavplatoon.Role, role), value, role)
        for mode, value in c["modes"].items():
            self.assertEqual(getattr(cavplatoon.Mode, mode), value, mode)


class Trees(unittest.TestCase):
    """The package imports from the build tree and from an install tree (cmake --install),
    each finding its own tree's library with no environment variable."""

    PROBE = ("import cavplatoon, sys; c = cavplatoon.Controller(sys.argv[1]); "
             "print(cavplatoon.library_path()); print(cavplatoon.__file__); "
             "print(c.config('run.step_s')); c.close()")

    def probe(self, pythonpath, cwd):
        e = {k: v for k, v in os.environ.items() if k not in ("CAVPLATOON_LIB", "PYTHONPATH")}
        e["PYTHONPATH"] = pythonpath
        p = subprocess.run([PY, "-c", self.PROBE, DEFAULT], env=e, cwd=cwd,
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout.split()

    def test_build_tree(self):
        with tempfile.TemporaryDirectory() as cwd:
            lib, init, step = self.probe(os.path.join(BUILD, "python"), cwd)
        self.assertEqual(os.path.realpath(lib), os.path.realpath(LIB))
        self.assertEqual(init, os.path.join(BUILD, "python", "cavplatoon", "__init__.py"))
        self.assertEqual(step, "0.1")

    def test_install_tree(self):
        with tempfile.TemporaryDirectory() as prefix:
            subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix], check=True,
                           capture_output=True)
            site = os.path.join(prefix, "lib", "python3", "dist-packages")
            lib, init, step = self.probe(site, prefix)
            self.assertEqual(lib, os.path.join(prefix, "lib", "libcavplatoon.so.1"))
            self.assertEqual(init, os.path.join(site, "cavplatoon", "__init__.py"))
            self.assertEqual(step, "0.1")

    def test_a_wrong_library_path_fails_the_import(self):
        e = dict(os.environ, CAVPLATOON_LIB="/nonexistent/libcavplatoon.so",
                 PYTHONPATH=os.path.join(BUILD, "python"))
        p = subprocess.run([PY, "-c", "import cavplatoon"], env=e, capture_output=True,
                           text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("ImportError", p.stderr)
        self.assertIn("/nonexistent/libcavplatoon.so", p.stderr)


class Errors(unittest.TestCase):
    def test_unknown_key_raises_with_the_message(self):
        with cavplatoon.Controller(DEFAULT) as c:
            self.assertEqual(c.config("run.step_s"), "0.1")
            with self.assertRaises(cavplatoon.NotFoundError) as e:
                c.config("run.no_such_key")
            self.assertEqual(e.exception.status, cavplatoon.ENOTFOUND)
            self.assertIn("no_such_key", str(e.exception))
            self.assertEqual(c.config("run.step_s"), "0.1")  # still usable

    def test_closed_controller_raises(self):
        c = cavplatoon.Controller(DEFAULT)
        c.close()
        self.assertTrue(c.closed)
        for call in (lambda: c.config("run.step_s"), c.fleet, c.sumo_seed,
                     lambda: c.step(0.1, []), lambda: c.arrive("v000"), c.summary):
            with self.assertRaises(cavplatoon.ClosedError) as e:
                call()
            self.assertIn("closed", str(e.exception))
        c.close()  # twice is fine

    def test_bad_configuration_file_names_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.ini")
            with open(path, "w") as f:
                f.write("[run]\nstep_s = 0.1\nbogus_key = 3\n")
            with self.assertRaises(cavplatoon.ConfigError) as e:
                cavplatoon.Controller(path)
            self.assertIn("bad.ini:3", str(e.exception))
            self.assertIn("bogus_key", str(e.exception))

    def test_bad_override_and_missing_file(self):
        with self.assertRaises(cavplatoon.ConfigError) as e:
            cavplatoon.Controller(DEFAULT, set=["run.step_s=-1"])
        self.assertIn("step_s", str(e.exception))
        with self.assertRaises(cavplatoon.ConfigError) as e:
            cavplatoon.Controller("/nonexistent/x.ini")
        self.assertIn("/nonexistent/x.ini", str(e.exception))

    def test_an_id_too_long_or_a_bad_entry_raises_before_the_library(self):
        with cavplatoon.Controller(DEFAULT, set=["run.duration_s=1"]) as c:
            long_id = ("x" * cavplatoon.ID_MAX, "a_0", 0, 1.0, 1.0, 0.0, 20.0, 0.0, 5.0, False,
                       "", 0.0)
            with self.assertRaises(cavplatoon.RangeError) as e:
                c.step(0.1, [long_id])
            self.assertIn("64 bytes", str(e.exception))
            with self.assertRaises(cavplatoon.InvalidArgumentError) as e:
                c.step(0.1, [("v000", "a_0", 0, "not a number", 1.0, 0.0, 20.0, 0.0, 5.0, False,
                              "", 0.0)])
            self.assertIn("world state 0", str(e.exception))
            self.assertEqual(c.step(0.1, []), [])  # still usable

    def test_calls_out_of_order_and_nan(self):
        with cavplatoon.Controller(DEFAULT, set=["run.duration_s=1"]) as c:
            with self.assertRaises(cavplatoon.StateError):
                c.summary()
            fleet = c.fleet()
            h, cmds = c.depart(0.1, fleet[0].id, fleet[0].type)
            self.assertEqual(h, fleet[0].handle)
            bad = cavplatoon.VehicleState(fleet[0].id, "a_0", 0, float("nan"), 0, 0, 20, 0, 5)
            with self.assertRaises(cavplatoon.InvalidArgumentError) as e:
                c.step(0.2, [bad])
            self.assertEqual(e.exception.status, cavplatoon.EINVAL)
            self.assertTrue(str(e.exception))
            c.finish(0.2, 2, 0)
            with self.assertRaises(cavplatoon.StateError):
                c.step(0.3, [])
            self.assertEqual(c.summary()["steps"], 2)


class TwoControllers(unittest.TestCase):
    def test_interleaved_controllers_match_a_single_one(self):
        """Three controllers: a and b (different seeds) interleaved call by call, and a2
        alone with a's configuration: a2's commands equal a's, b's differ somewhere."""
        def world(c, fleet, t):
            # a fixed, plausible world: every vehicle at its insertion place, 0.5 m/s faster
            return [cavplatoon.VehicleState(f.id, "E0_%d" % f.lane_index, f.lane_index,
                                            f.pos_m + t * f.v_mps, f.pos_m + t * f.v_mps,
                                            -1.6 * f.lane_index, f.v_mps + 0.5, 0.0, 5.0)
                    for f in fleet]

        def drive(ctls, steps=30):
            fleets = [c.fleet() for c in ctls]
            out = [[] for _ in ctls]
            for i, c in enumerate(ctls):
                for f in fleets[i]:
                    c.depart(0.1, f.id, f.type)
            for k in range(1, steps):
                t = 0.1 * (k + 1)
                for i, c in enumerate(ctls):
                    out[i].append([(m.id, m.flags, m.v_mps) for m in
                                   c.step(t, world(c, fleets[i], t))])
            return out

        sets = ["run.duration_s=10", "run.fcd=false"]
        with cavplatoon.Controller(DEFAULT, sets) as a, \
                cavplatoon.Controller(DEFAULT, sets + ["traffic.seed=2"]) as b:
            ra, rb = drive([a, b])
        with cavplatoon.Controller(DEFAULT, sets) as a2:
            (ra2,) = drive([a2])
        self.assertEqual(ra, ra2)
        self.assertNotEqual(ra, rb)
        self.assertTrue(any(flags & cavplatoon.Cmd.SPEED for step in ra for _, flags, _ in step))


if __name__ == "__main__":
    unittest.main(verbosity=2)
