"""ttest_python_example.py: the arguments and errors of the Python binding's worked example,
tools/examples/python_loop.py (issue 19 items 2-3).

- Bad input (a missing or bad configuration, an unknown --set key, an --out folder that
  exists, SUMO refusing an option): one line on stderr, no traceback, exit 2, nothing left
  behind (the --out folder it made is removed).
- --compare against a run of another seed exits 1 and names the values that differ.
- --help.
"""
import os
import subprocess
import tempfile
import unittest

from cp_ttest import CLI, PY, SRC, lib_env as env

EXAMPLE = os.path.join(SRC, "tools", "examples", "python_loop.py")
DEFAULT = os.path.join(SRC, "configs", "default.ini")


class Example(unittest.TestCase):
    def test_compare_fails_on_a_difference(self):
        """--compare against a run of another seed must exit 1 and name differing keys."""
        with tempfile.TemporaryDirectory() as d:
            c_out = os.path.join(d, "c")
            subprocess.run([CLI, "run", DEFAULT, "--set", "run.duration_s=10", "--set",
                            "traffic.seed=7", "--set", "run.fcd=false", "--out", c_out],
                           check=True, env=env(), capture_output=True)
            p = subprocess.run([PY, EXAMPLE, DEFAULT, "--set", "run.duration_s=10",
                                "--compare", os.path.join(c_out, "summary.json")],
                               env=env(), capture_output=True, text=True)
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("seed", p.stdout)

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.ini")
            with open(bad, "w") as f:
                f.write("[traffic]\nvehicles = many\n")
            existing = os.path.join(d, "exists")
            os.mkdir(existing)
            cases = [
                ([os.path.join(d, "missing.ini")], "missing.ini"),
                ([bad], "bad.ini:2"),
                ([DEFAULT, "--set", "run.nope=1"], "nope"),
                ([DEFAULT, "--out", existing], "exists"),
                ([DEFAULT, "--set", "scenario.sumo_args=--bogus-opt", "--out",
                  os.path.join(d, "o")], "bogus-opt"),
            ]
            for args, needle in cases:
                with self.subTest(args=args):
                    p = subprocess.run([PY, EXAMPLE] + args, env=env(), capture_output=True,
                                       text=True)
                    self.assertEqual(p.returncode, 2, p.stderr)
                    lines = p.stderr.strip().splitlines()
                    self.assertEqual(len(lines), 1, p.stderr)
                    self.assertIn(needle, lines[0])
                    self.assertNotIn("Traceback", p.stderr)
            self.assertEqual(sorted(os.listdir(d)), ["bad.ini", "exists"])
            self.assertEqual(os.listdir(existing), [])

    def test_help(self):
        p = subprocess.run([PY, EXAMPLE, "--help"], env=env(), capture_output=True, text=True)
        self.assertEqual(p.returncode, 0)
        self.assertIn("--traci", p.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
