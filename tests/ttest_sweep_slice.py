"""ttest_sweep_slice.py: tools/sweep --slice K/N (issue 17 item 4).

Real tools/sweep, GNU parallel and cavplatoon runs of 5 simulated seconds (no FCD):
  - slice 1/2 of a 2-functionality x 2-share x 4-seed sweep runs, in every cell, the seeds at
    positions 0 and 2 (8 of 16 runs), exit 0; the database holds all 16 planned runs, the
    other 8 pending; the rate line is printed;
  - slice 2/2 into the same folder runs the other 8; the whole sweep afterwards has nothing
    to run, and its database equals that of the same sweep run whole in one go
    (tools/sweep-diff, wall-clock columns aside);
  - an explicit seed list slices by position in the list;
  - bad slices (0/2, 3/2, 1/0, x, an empty slice) and --slice with --plan: exit 2, one line.
"""
import os
import shutil
import sqlite3
import subprocess
import tempfile
import unittest

from cp_ttest import CLI, PY, SRC, table

SWEEP = os.path.join(SRC, "tools", "sweep")
DIFF = os.path.join(SRC, "tools", "sweep-diff")


class SweepSliceTest(unittest.TestCase):
    def setUp(self):
        self.assertIsNotNone(shutil.which("parallel"), "GNU parallel is required")
        self.assertTrue(os.access(CLI, os.X_OK), "CLI %s not built" % CLI)
        self.tmp = tempfile.mkdtemp(prefix="cp_ttest_sweep_slice_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def write(self, seeds):
        path = os.path.join(self.tmp, "s.ini")
        rel = os.path.relpath(os.path.join(SRC, "configs", "default.ini"), self.tmp)
        with open(path, "w") as f:
            f.write("[sweep]\nconfig = %s\nfunctionalities = AV, CAV\ncv_shares = 0.2, 0.6\n"
                    "seeds = %s\nbase_seed = 2\n[set]\nrun.duration_s = 5\nrun.fcd = false\n"
                    "traffic.vehicles = 10\n" % (rel, seeds))
        return path

    def sweep(self, args):
        env = dict(os.environ, CAVPLATOON=CLI)
        env.setdefault("SUMO_HOME", "/usr/share/sumo")
        return subprocess.run([PY, SWEEP] + args, env=env, capture_output=True, text=True,
                              timeout=300, cwd=self.tmp)

    def test_slices_add_up_to_the_whole(self):
        sf = self.write("4")
        whole, part = os.path.join(self.tmp, "whole"), os.path.join(self.tmp, "part")
        p = self.sweep([sf, "-j", "2", "--out", whole])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        p = self.sweep([sf, "-j", "2", "--slice", "1/2", "--out", part])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("slice 1/2: 8 runs, 0 complete, 8 to run", p.stdout)
        self.assertRegex(p.stdout, r"8 runs complete in \d+ s wall \(-j 2\): \d+ runs/hour; "
                                   r"the plan's 16 runs: [\d.]+ h at this rate; [\d.]+ s CPU "
                                   r"per run: [\d.]+ h on 2 idle cores")
        rows = table(part)
        self.assertEqual(len(rows), 16)
        ok = sorted(r for r, v in rows.items() if v["status"] == "ok")
        self.assertEqual(ok, sorted("%s-cv%s-s%03d" % (f, c, s) for f in ("AV", "CAV")
                                    for c in ("0.2", "0.6") for s in (0, 2)))
        self.assertEqual({v["status"] for r, v in rows.items() if r not in ok}, {"pending"})
        p = self.sweep([sf, "-j", "2", "--slice", "2/2", "--out", part])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("slice 2/2: 8 runs, 0 complete, 8 to run", p.stdout)
        p = self.sweep([sf, "-j", "2", "--out", part])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("16 runs, 16 complete, 0 to run", p.stdout)
        d = subprocess.run([PY, DIFF, whole, part], capture_output=True, text=True)
        self.assertEqual(d.returncode, 0, d.stdout + d.stderr)
        self.assertIn("identical: 16 runs", d.stdout)
        # sweep-diff sees a changed value
        con = sqlite3.connect(os.path.join(part, "results.sqlite"))
        con.execute("UPDATE runs SET collisions = collisions + 1 WHERE run_id = 'AV-cv0.2-s001'")
        con.commit()
        con.close()
        d = subprocess.run([PY, DIFF, whole, part], capture_output=True, text=True)
        self.assertEqual(d.returncode, 1, d.stdout)
        self.assertIn("AV-cv0.2-s001 collisions", d.stdout)

    def test_seed_list_slices_by_position(self):
        sf = self.write("7, 3, 9")
        out = os.path.join(self.tmp, "list")
        p = self.sweep([sf, "-j", "2", "--slice", "2/2", "--out", out])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        ok = {v["seed_index"] for v in table(out).values() if v["status"] == "ok"}
        self.assertEqual(ok, {3})

    def test_bad_slices(self):
        sf = self.write("3")
        for bad, words in (("0/2", "1 <= K <= N"), ("3/2", "1 <= K <= N"),
                           ("1/0", "1 <= K <= N"), ("x", "K/N"), ("1/", "K/N"),
                           ("4/5", "is empty: the sweep has 3 seeds")):
            p = self.sweep([sf, "--slice", bad, "--out", os.path.join(self.tmp, "bad")])
            self.assertEqual(p.returncode, 2, bad + p.stdout + p.stderr)
            lines = p.stderr.splitlines()
            self.assertEqual(len(lines), 1, p.stderr)
            self.assertIn(words, lines[0])
            self.assertNotIn("Traceback", p.stderr)
        p = self.sweep([sf, "--slice", "1/2", "--plan", "--out", os.path.join(self.tmp, "pl")])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--plan writes the whole plan", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
