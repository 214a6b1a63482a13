"""ttest_sweep_progress.py: tools/sweep's progress line (issue 18 item 5).

The line itself (runs done of the list, failures, ETA) from a joblog as GNU parallel writes
it; then a real three-run sweep under a pseudo-terminal (util-linux `script`) shows it,
with runs done out of the list and an ETA, erased before the summary lines, and the same
sweep off a terminal prints no such line.
"""
import os
import shlex
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cp_ttest  # noqa: E402
import ttest_sweep as ts  # noqa: E402  (the project copy and the sweep file)

sweep = cp_ttest.load_tool("sweep", "cp_sweep_tool")

HEAD = "Seq\tHost\tStarttime\tJobRuntime\tSend\tReceive\tExitval\tSignal\tCommand\n"


class Line(unittest.TestCase):
    def test_text(self):
        self.assertEqual(sweep.progress_text(2, 0, 0, 8, 0.5),
                         "sweep: 2/10 runs done, ETA ?, 0:00:00 elapsed")
        # 3 of 8 in 90 s: 5 more at 30 s each
        self.assertEqual(sweep.progress_text(2, 3, 1, 8, 90.0),
                         "sweep: 5/10 runs done (1 failed), ETA 0:02:30, 0:01:30 elapsed")
        self.assertEqual(sweep.progress_text(0, 8, 0, 8, 3700.0),
                         "sweep: 8/8 runs done, 1:01:40 elapsed")

    def test_joblog_counts(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "log.tsv")
            self.assertEqual(sweep.joblog_counts(p), (0, 0))  # not written yet
            with open(p, "w") as f:
                f.write(HEAD)
                f.write("1\t:\t1.0\t2.0\t0\t0\t0\t0\tcmd a\n")
                f.write("2\t:\t1.0\t2.0\t0\t0\t1\t0\tcmd b\n")
                f.write("3\t:\t1.0\t2.0\t0\t0\t0\t15\tcmd c\n")
                f.write("4\t:\t1.0")  # a row being written
            self.assertEqual(sweep.joblog_counts(p), (3, 2))


class OnTerminal(unittest.TestCase):
    def test_sweep_shows_progress_on_a_terminal_only(self):
        with tempfile.TemporaryDirectory() as w:
            sf = ts.write_sweep(w, "p.ini", ["CAV"], ["0.2"], 3, 60)
            env = cp_ttest.env()
            cmd = " ".join(shlex.quote(a) for a in
                           [ts.PY, ts.SWEEP, sf, "-j", "1", "--out", os.path.join(w, "tty")])
            typescript = os.path.join(w, "typescript")
            r = subprocess.run(["script", "-qec", cmd, typescript], env=env,
                               stdin=subprocess.DEVNULL, capture_output=True, timeout=300)
            with open(typescript, errors="replace") as f:
                shown = f.read().replace("\r", "")
            self.assertEqual(r.returncode, 0, shown)
            self.assertRegex(shown, r"\x1b\[Ksweep: [0-2]/3 runs done, ETA [0-9:?]+")
            # erased: the rate line (stdout, same terminal) starts where the progress was
            self.assertRegex(shown, r"\x1b\[Ksweep: [0-9]+ runs complete")
            r = subprocess.run([ts.PY, ts.SWEEP, sf, "-j", "1", "--out",
                                os.path.join(w, "pipe")], env=env, capture_output=True,
                               text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertNotIn("runs done", r.stdout + r.stderr)


if __name__ == "__main__":
    unittest.main()
