"""ttest_sweep_resume.py: a sweep never mixes configurations (issue 14, item 3).

Real tools/sweep, GNU parallel and cavplatoon runs of 5 simulated seconds (no FCD), on a copy
of the US-101 scenario in a temporary folder so that its files can be edited:
  1. editing the base config, a file the sumocfg names (vtypes.add.xml) or a leader profile
     between a sweep and its resume is refused with one line naming the file, exit 2, and
     nothing is run (the old code said "complete, 0 to run" and kept the old results);
     --rerun-changed sets the earlier runs aside in DIR/stale-<time>/ and makes them again;
  2. relative paths in [set] are relative to the sweep file's folder, for the check and for
     the runs alike, whatever the working directory;
  3. an axis value with spaces (scenario.sumo_args = --collision.action teleport, none) is
     two runs, and the run gets the value with its inner space;
  4. a second sweep on a folder in use (sweep.lock held) gets exit 2 and one line;
  5. a truncated or edited plan.json gives exit 2 and one line, no traceback.
"""
import fcntl
import json
import os
import shutil
import subprocess
import tempfile
import unittest

from cp_ttest import CLI, PY, SRC

SWEEP = os.path.join(SRC, "tools", "sweep")
SCEN = os.path.join(SRC, "sumo_scenarios", "us101")


class SweepResumeTest(unittest.TestCase):
    def setUp(self):
        self.assertIsNotNone(shutil.which("parallel"), "GNU parallel is required")
        self.assertTrue(os.access(CLI, os.X_OK), "CLI %s not built" % CLI)
        self.tmp = tempfile.mkdtemp(prefix="cp_ttest_sweep_resume_")
        # the scenario's SUMO files and two leader profiles, copied so they can be edited
        self.scen = os.path.join(self.tmp, "scen")
        os.makedirs(os.path.join(self.scen, "profiles"))
        for name in ("us101.sumocfg", "corridor.net.xml", "routes.rou.xml", "vtypes.add.xml"):
            shutil.copy(os.path.join(SCEN, name), self.scen)
        for lane in (0, 1):
            shutil.copy(os.path.join(SCEN, "profiles", "synthetic", "lane%d.csv" % lane),
                        os.path.join(self.scen, "profiles"))
        self.sweep_dir = os.path.join(self.tmp, "sweeps")
        os.makedirs(self.sweep_dir)
        with open(os.path.join(self.sweep_dir, "base.ini"), "w") as f:
            f.write("[run]\nduration_s = 5\nfcd = false\n[scenario]\nsumo_cfg = "
                    "../scen/us101.sumocfg\nlanes = 2\nleader_source = csv\n"
                    "[traffic]\nvehicles = 10\n")
        self.out = os.path.join(self.tmp, "out")
        self.elsewhere = os.path.join(self.tmp, "elsewhere")
        os.makedirs(self.elsewhere)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def write_sweep(self, extra_sweep="", extra_set=""):
        path = os.path.join(self.sweep_dir, "s.ini")
        with open(path, "w") as f:
            f.write("[sweep]\nconfig = base.ini\nfunctionalities = AV\ncv_shares = 0.2\n"
                    "seeds = 1\nbase_seed = 3\n%s[set]\n"
                    "scenario.leader_profile_dir = ../scen/profiles\n%s"
                    % (extra_sweep, extra_set))
        return path

    def sweep(self, args, cwd=None):
        env = dict(os.environ, CAVPLATOON=CLI)
        env.setdefault("SUMO_HOME", "/usr/share/sumo")
        return subprocess.run([PY, SWEEP] + args, env=env, capture_output=True, text=True,
                              timeout=120, cwd=cwd or self.elsewhere)

    def assert_one_line(self, p, status, *words):
        self.assertEqual(p.returncode, status, p.stdout + p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertNotIn("Traceback", p.stderr)
        for w in words:
            self.assertIn(w, lines[0])

    def summaries(self):
        out = {}
        runs = os.path.join(self.out, "runs")
        for rid in sorted(os.listdir(runs)):
            with open(os.path.join(runs, rid, "summary.json")) as f:
                out[rid] = (json.load(f), os.stat(os.path.join(runs, rid, "summary.json"))
                            .st_mtime_ns)
        return out

    def test_changed_inputs_are_refused(self):
        sf = self.write_sweep()
        p = self.sweep([sf, "-j", "2", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        before = self.summaries()
        self.assertEqual(len(before), 1)
        # the relative [set] path reached the run resolved against the sweep file's folder
        rid = next(iter(before))
        with open(os.path.join(self.out, "runs", rid, "config.ini")) as f:
            cfg = f.read()
        self.assertIn("leader_profile_dir = %s " % os.path.realpath(
            os.path.join(self.scen, "profiles")), cfg)
        with open(os.path.join(self.out, "plan.json")) as f:
            inputs = json.load(f)["inputs"]
        for name in ("base.ini", "us101.sumocfg", "vtypes.add.xml", "routes.rou.xml",
                     "lane0.csv", "lane1.csv"):
            self.assertTrue(any(k.endswith("/" + name) for k in inputs), (name, inputs))
        # unchanged: nothing to run
        p = self.sweep([sf, "-j", "2", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("1 complete, 0 to run", p.stdout)
        # each edit is refused, naming the file; restoring it makes the sweep resumable
        for path in (os.path.join(self.sweep_dir, "base.ini"),
                     os.path.join(self.scen, "vtypes.add.xml"),
                     os.path.join(self.scen, "profiles", "lane1.csv")):
            with open(path, "rb") as f:
                orig = f.read()
            with open(path, "ab") as f:
                f.write(b"\n" if path.endswith(".csv") else b"\n<!-- edited -->\n"
                        if path.endswith(".xml") else b"; edited\n")
            p = self.sweep([sf, "-j", "2", "--out", self.out])
            self.assert_one_line(p, 2, os.path.basename(path), "changed")
            self.assertEqual(self.summaries(), before)
            with open(path, "wb") as f:
                f.write(orig)
        p = self.sweep([sf, "-j", "2", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("1 complete, 0 to run", p.stdout)
        # --rerun-changed: the earlier run is set aside (kept) and every run made again
        with open(os.path.join(self.scen, "profiles", "lane0.csv"), "a") as f:
            f.write("\n")
        p = self.sweep([sf, "-j", "2", "--out", self.out, "--rerun-changed"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("lane0.csv", p.stdout)
        self.assertIn("0 complete, 1 to run", p.stdout)
        stale = [d for d in os.listdir(self.out) if d.startswith("stale-")]
        self.assertEqual(len(stale), 1, os.listdir(self.out))
        old = os.path.join(self.out, stale[0], "runs", rid, "summary.json")
        self.assertEqual(os.stat(old).st_mtime_ns, before[rid][1])
        self.assertNotEqual(self.summaries()[rid][1], before[rid][1])
        p = self.sweep([sf, "-j", "2", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("1 complete, 0 to run", p.stdout)

    def test_relative_set_paths_follow_the_sweep_file(self):
        # from the sweep folder or from elsewhere: the same plan, valid both times
        sf = self.write_sweep()
        p = self.sweep([sf, "--dry-run", "--out", self.out], cwd=self.sweep_dir)
        self.assertEqual(p.returncode, 0, p.stderr)
        p = self.sweep([sf, "--dry-run", "--out", self.out], cwd=self.elsewhere)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(self.out, "commands.txt")) as f:
            cmd = f.read()
        self.assertTrue(cmd.startswith("cd %s " % self.sweep_dir), cmd)
        # the inputs checked are the sweep-relative ones, not a folder of the working dir
        with open(os.path.join(self.out, "plan.json")) as f:
            inputs = json.load(f)["inputs"]
        self.assertIn(os.path.join(self.scen, "profiles", "lane0.csv"), inputs)
        self.assertFalse(any(k.startswith(self.elsewhere) for k in inputs), inputs)

    def test_axis_values_keep_inner_spaces(self):
        sf = self.write_sweep(extra_sweep="scenario.sumo_args = --collision.action teleport,"
                                          " none\n")
        p = self.sweep([sf, "-j", "2", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        s = self.summaries()
        self.assertEqual(len(s), 2, list(s))
        args = set()
        for rid in s:
            with open(os.path.join(self.out, "runs", rid, "config.ini")) as f:
                for line in f:
                    if line.startswith("sumo_args = "):
                        args.add(line.split("  ;")[0][len("sumo_args = "):])
        self.assertEqual(args, {"--collision.action teleport", "none"})

    def test_lock_and_damaged_plan(self):
        sf = self.write_sweep()
        p = self.sweep([sf, "--dry-run", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(self.out, "sweep.lock"), "a") as lk:
            fcntl.flock(lk, fcntl.LOCK_EX)
            p = self.sweep([sf, "--dry-run", "--out", self.out])
            self.assert_one_line(p, 2, "in use")
        plan_path = os.path.join(self.out, "plan.json")
        with open(plan_path) as f:
            text = f.read()
        for damaged in (text[:len(text) // 2], text.replace('"AV"', '"CAV"', 1)):
            with open(plan_path, "w") as f:
                f.write(damaged)
            for args in ([sf, "--dry-run", "--out", self.out], ["--collect", self.out]):
                p = self.sweep(args)
                self.assert_one_line(p, 2, "plan.json")
        with open(plan_path, "w") as f:
            f.write(text)
        p = self.sweep([sf, "--dry-run", "--out", self.out])
        self.assertEqual(p.returncode, 0, p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
