"""ttest_plot_sweep.py: tools/plot-sweep on a real sweep database and on degenerate ones.

Checks: (1) a real tiny sweep with svis.mode swept (svis, perfect) gives cav_metrics.png,
all_metrics.png and svis_comparison.png, valid PNG files; (2) the mean and the 10-90 % band
of the series match values computed by hand; (3) a database without metric columns falls
back to the summary columns with a message, and a missing database is an error (exit 2).
"""
import os
import shutil
import sqlite3
import subprocess
import tempfile
import unittest

import cp_ttest
from cp_ttest import CLI, PY, SRC

PLOT = os.path.join(SRC, "tools", "plot-sweep")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == PNG_MAGIC and os.path.getsize(path) > 1000


class PlotSweepTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="cp_ttest_plot_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_real_sweep_with_svis_axis(self):
        self.assertTrue(os.access(CLI, os.X_OK), "CLI %s not built" % CLI)
        self.assertIsNotNone(shutil.which("parallel"), "GNU parallel is required")
        sf = os.path.join(self.tmp, "s.ini")
        rel = os.path.relpath(os.path.join(SRC, "configs", "default.ini"), self.tmp)
        with open(sf, "w") as f:
            f.write("[sweep]\nconfig = %s\nfunctionalities = AV, CAV\ncv_shares = 0.2, 0.6\n"
                    "seeds = 2\nsvis.mode = svis, perfect\n[set]\nrun.duration_s = 20\n"
                    "run.fcd = false\n" % rel)
        out = os.path.join(self.tmp, "out")
        p = subprocess.run([PY, os.path.join(SRC, "tools", "sweep"), sf, "-j", "2", "--out",
                            out], env=cp_ttest.env(), capture_output=True, text=True, timeout=80)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        p = subprocess.run([PY, PLOT, out], capture_output=True, text=True, timeout=80)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        for name in ("cav_metrics.png", "all_metrics.png", "svis_comparison.png"):
            self.assertTrue(is_png(os.path.join(out, "figures", name)), name)
        self.assertNotIn("summary columns instead", p.stdout)

    def test_band_and_mean(self):
        mod = cp_ttest.load_tool("plot-sweep")
        rows = [{"functionality": "CAV", "cv_share": 0.2, "cav_x": v}
                for v in (5, 1, 4, 2, 3)]
        rows.append({"functionality": "CAV", "cv_share": 0.4, "cav_x": None})
        rows.append({"functionality": "CAV", "cv_share": 0.4, "cav_x": 7.0})
        s = mod.series(rows, "cav_x", "10-90")
        x, mean, lo, hi = s["CAV"]
        self.assertEqual(list(x), [20.0, 40.0])
        # 1..5: mean 3; linear-interpolated 10th percentile at rank 0.4 -> 1.4, 90th at 3.6
        self.assertAlmostEqual(mean[0], 3.0)
        self.assertAlmostEqual(lo[0], 1.4)
        self.assertAlmostEqual(hi[0], 4.6)
        self.assertAlmostEqual(mean[1], 7.0)  # the missing value is ignored
        x, mean, lo, hi = mod.series(rows, "cav_x", "minmax")["CAV"]
        self.assertEqual((lo[0], hi[0]), (1.0, 5.0))

    def test_no_metric_columns_and_missing_db(self):
        out = os.path.join(self.tmp, "old")
        os.makedirs(out)
        con = sqlite3.connect(os.path.join(out, "results.sqlite"))
        con.execute("CREATE TABLE runs (run_id TEXT PRIMARY KEY, functionality TEXT, "
                    "cv_share REAL, status TEXT, collisions INTEGER)")
        con.executemany("INSERT INTO runs VALUES (?, ?, ?, ?, ?)",
                        [("a", "AV", 0.1, "ok", 0), ("b", "AV", 0.4, "ok", 2),
                         ("c", "CAV", 0.1, "failed", None)])
        con.commit()
        con.close()
        p = subprocess.run([PY, PLOT, out], capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("no cav_* metric columns", p.stdout)
        self.assertIn("summary columns instead: collisions", p.stdout)
        self.assertIn("no svis_mode column", p.stdout)
        self.assertTrue(is_png(os.path.join(out, "figures", "summary_metrics.png")))
        self.assertFalse(os.path.exists(os.path.join(out, "figures", "cav_metrics.png")))
        p = subprocess.run([PY, PLOT, os.path.join(self.tmp, "nothing")],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2)
        self.assertIn("not found", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
