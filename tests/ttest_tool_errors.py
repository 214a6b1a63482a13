"""ttest_tool_errors.py: every tool in tools/ on every class of bad input (issue 14, item 3).

For each (tool, class) case it runs the real tool and asserts the exit status that
docs/EXIT-STATUS.md gives, that stderr is exactly one line with no "Traceback", and that no
output file is left behind (the watched folders list the same files before and after, so
no temporary file either). Classes:
  missing   a file or folder that does not exist
  binary    bytes with NUL and invalid UTF-8 where text (CSV, INI, JSON, XML) is expected
  bom       a UTF-8 byte order mark before CSV/INI/XML text: dropped, as inih does for the
            CLI (the tool succeeds, or reports the bad row of the file at its own line)
  truncated an FCD cut mid-element (no </fcd-export>), a plan.json cut in half
  signal    SIGTERM or SIGINT while the tool works (blocked reading a FIFO, waiting for a
            child process, or reading a large FCD): exit 3
  full      the output on a 64 KiB tmpfs with 4 KiB free (root only; fails otherwise):
            exit 1, "no space left on device" or the tool's own write error
The inputs are real: a cavplatoon run (with FCD), `cavplatoon stitch`, rows of the raw
NGSIM file, the committed NGSIM pairs.
"""
import gzip
import os
import shutil
import signal
import sqlite3
import subprocess
import tempfile
import time
import unittest

import cp_ttest
from cp_ttest import CLI, PY, SRC

TOOLS = os.path.join(SRC, "tools")
RAW = os.path.join(SRC, "sumo_scenarios", "us101", "data", "ngsim",
                   "trajectories-0750am-first65535rows.csv.gz")
PAIRS = os.path.join(SRC, "sumo_scenarios", "us101", "data", "ngsim_pairs.csv")
BINARY = b"\x00\x01\xff\xfe garbage \x80\x81\n\x00" * 40
BOM = b"\xef\xbb\xbf"


def env():
    return cp_ttest.env(MPLBACKEND="Agg")


def tool(name, *args):
    path = os.path.join(TOOLS, name)
    with open(path, "rb") as f:
        python = b"python" in f.readline()
    return ([PY, path] if python else ["bash", path]) + list(args)


def listing(folders):
    out = set()
    for d in folders:
        for base, dirs, files in os.walk(d):
            out.update(os.path.join(base, n) for n in dirs + files)
    return out


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    return path


def slurp(path):
    with open(path, "rb") as f:
        return f.read()


def signal_caught(pid, signum):
    """True once the process has a handler for signum (its SigCgt mask in /proc)."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("SigCgt:"):
                    return bool(int(line.split()[1], 16) >> (signum - 1) & 1)
    except OSError:
        pass
    return False


def has_child(pid):
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                with open("/proc/%s/stat" % p) as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        return True
            except (OSError, IndexError, ValueError):
                pass
    return False


class ToolErrors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        assert os.access(CLI, os.X_OK), "CLI %s not built" % CLI
        cls.tmp = tempfile.mkdtemp(prefix="cp_ttest_tool_errors_")
        t = cls.tmp
        # a real run with FCD (small) and a large FCD made of it (for the signal cases)
        cls.run_dir = os.path.join(t, "run")
        p = subprocess.run([CLI, "run", os.path.join(SRC, "configs", "default.ini"), "--set",
                            "run.duration_s=10", "--set", "traffic.vehicles=10", "--set",
                            "scenario.lanes=2", "--out", cls.run_dir], env=env(),
                           capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        with open(os.path.join(cls.run_dir, "fcd.xml"), "rb") as f:
            cls.fcd = f.read()
        head, rest = cls.fcd.split(b"<timestep ", 1)
        body = b"<timestep " + rest[:rest.rindex(b"</fcd-export>")]
        cls.big_dir = os.path.join(t, "big")
        os.makedirs(cls.big_dir)
        shutil.copy(os.path.join(cls.run_dir, "config.ini"), cls.big_dir)
        with open(os.path.join(cls.big_dir, "fcd.xml"), "wb") as f:
            f.write(head)
            for k in range(40):  # the same steps again and again: ~25 MB
                f.write(body.replace(b'time="', b'time="%d' % (k + 1)))
            f.write(b"</fcd-export>\n")
        # the stitched profiles of a seed
        cls.stitch_dir = os.path.join(t, "stitch")
        p = subprocess.run([CLI, "stitch", "--seed", "1", "--out", cls.stitch_dir],
                           env=env(), capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        # 20000 rows of the raw NGSIM file
        with gzip.open(RAW, "rb") as f:
            cls.raw_lines = f.read().split(b"\n", 20001)[:20000]
        cls.raw = write(os.path.join(t, "raw", "raw.csv"), b"\n".join(cls.raw_lines) + b"\n")
        # a sweep file (the base config relative to it) and a small results database
        cls.sweep_file = write(os.path.join(t, "sweepfile", "s.ini"), (
            "[sweep]\nconfig = %s\nfunctionalities = AV, CAV\ncv_shares = 0.1, 0.2\n"
            "seeds = 40\n[set]\nrun.duration_s = 5\n"
            % os.path.join(SRC, "configs", "default.ini")).encode())
        cls.sweep_dir = os.path.join(t, "sweepdir")
        os.makedirs(cls.sweep_dir)
        con = sqlite3.connect(os.path.join(cls.sweep_dir, "results.sqlite"))
        con.execute("CREATE TABLE runs (run_id TEXT, functionality TEXT, cv_share REAL, "
                    "status TEXT, cav_accel_rms_mps2 REAL, all_accel_rms_mps2 REAL)")
        for i, (fn, share) in enumerate([(f, s) for f in ("AV", "CAV") for s in (0.1, 0.2)
                                         for _ in range(3)]):
            con.execute("INSERT INTO runs VALUES (?, ?, ?, 'ok', ?, ?)",
                        ("r%d" % i, fn, share, 0.1 * (i % 3) + share, 0.2 + share))
        con.commit()
        con.close()
        # a 64 KiB tmpfs with one page free (root only)
        cls.full = None
        if os.geteuid() == 0:
            d = os.path.join(t, "full")
            os.makedirs(d)
            if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", d],
                              capture_output=True).returncode == 0:
                cls.full = d
                fill = os.path.join(d, "fill")
                try:
                    with open(fill, "wb") as f:
                        while True:
                            f.write(b"\0" * 4096)
                            f.flush()
                except OSError:
                    pass
                os.truncate(fill, max(0, os.path.getsize(fill) - 4096))

    @classmethod
    def tearDownClass(cls):
        if cls.full:
            subprocess.run(["umount", cls.full])
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def dir_with(self, name, files):
        d = os.path.join(self.tmp, "case", name)
        for n, data in files.items():
            write(os.path.join(d, n), data)
        return d

    def check(self, what, cmd, status, watch, words=(), signum=None, ready=None, cwd=None):
        """Runs cmd; asserts status, one stderr line without a traceback, and the same files
        under the watched folders before and after."""
        with self.subTest(what):
            before = listing(watch)
            if signum is None:
                p = subprocess.run(cmd, env=env(), capture_output=True, text=True,
                                   timeout=120, cwd=cwd)
                rc, err = p.returncode, p.stderr
            else:
                proc = subprocess.Popen(cmd, env=env(), stdout=subprocess.DEVNULL,
                                        stderr=subprocess.PIPE, text=True, cwd=cwd)
                deadline = time.time() + 30
                while not (signal_caught(proc.pid, signal.SIGTERM) and ready(proc)):
                    self.assertIsNone(proc.poll(), "%s ended before the signal" % what)
                    self.assertLess(time.time(), deadline, what)
                    time.sleep(0.005)
                proc.send_signal(signum)
                err = proc.communicate(timeout=60)[1]
                rc = proc.returncode
            self.assertNotIn("Traceback", err, what)
            self.assertEqual(rc, status, "%s: %r" % (what, err))
            lines = err.splitlines()
            self.assertEqual(len(lines), 1, "%s: %r" % (what, err))
            for w in words:
                self.assertIn(w, lines[0], what)
            time.sleep(0.05)
            self.assertEqual(listing(watch), before, what + ": files left behind")

    # ---------------------------------------------------------------- missing files
    def test_missing(self):
        nothing = os.path.join(self.tmp, "does-not-exist")
        out = os.path.join(self.tmp, "out-missing")
        os.makedirs(out, exist_ok=True)
        w = [out, self.tmp + "/case"]
        self.check("sweep", tool("sweep", nothing + ".ini", "--out", out + "/s"), 2, [out])
        self.check("sweep --collect", tool("sweep", "--collect", nothing), 2, [out])
        self.check("plot-fcd", tool("plot-fcd", nothing, "--out", out + "/p"), 1, w)
        self.check("replay", tool("replay", nothing, "--out", out + "/r.html"), 1, w)
        self.check("plot-sweep", tool("plot-sweep", nothing, "--out", out + "/f"), 2, w)
        self.check("plot-stability", tool("plot-stability", nothing, out + "/s.png"), 2, w)
        self.check("plot-stitched", tool("plot-stitched", nothing, "0", out + "/t.png"), 2, w)
        self.check("validate-humans", tool("validate-humans", nothing, "--out", out + "/v"),
                   2, w)
        self.check("ngsim-extract", tool("ngsim-extract", "--raw", nothing, "--out", out),
                   2, w)
        self.check("ngsim-site-demand", tool("ngsim-site-demand", "--raw", nothing, "--out",
                                             out + "/d.rou.xml"), 2, w)
        self.check("sweep-slurm", tool("sweep-slurm", nothing), 2, w)
        e = dict(os.environ)
        self.check("make-config-doc", ["env", "CAVPLATOON=" + nothing] +
                   tool("make-config-doc", out + "/CONFIG.md"), 1, w)
        self.check("bench", ["env", "CAVPLATOON=" + nothing] +
                   tool("bench", "--quick", "--cavplatoon", nothing), 1, w)
        del e

    # ---------------------------------------------------------------- binary input
    def test_binary(self):
        out = os.path.join(self.tmp, "out-binary")
        os.makedirs(out, exist_ok=True)
        d = self.dir_with("binary", {
            "s.ini": BINARY, "p.csv": BINARY, "raw.csv": BINARY, "raw.csv.gz": BINARY,
            "run/fcd.xml": BINARY, "run/config.ini": BINARY, "sw/results.sqlite": BINARY,
            "sw2/plan.json": BINARY, "st/lane0.csv": BINARY,
            "st/segments.csv": slurp(os.path.join(self.stitch_dir, "segments.csv"))})
        w = [out, d]
        self.check("sweep", tool("sweep", d + "/s.ini", "--out", out + "/s"), 2, [d],
                   ["s.ini"])
        self.check("sweep --collect", tool("sweep", "--collect", d + "/sw2"), 2, w,
                   ["plan.json"])
        self.check("plot-fcd", tool("plot-fcd", d + "/run", "--out", out + "/p"), 1, w,
                   ["fcd.xml"])
        self.check("replay", tool("replay", d + "/run", "--out", out + "/r.html"), 1, w,
                   ["fcd.xml"])
        self.check("plot-sweep", tool("plot-sweep", d + "/sw", "--out", out + "/f"), 2, w)
        self.check("plot-stability", tool("plot-stability", d + "/p.csv", out + "/s.png"), 2,
                   w, ["p.csv"])
        self.check("plot-stitched", tool("plot-stitched", d + "/st", "0", out + "/t.png"), 2,
                   w, ["lane0.csv"])
        self.check("validate-humans", tool("validate-humans", d + "/p.csv", "--out",
                                           out + "/v"), 2, w, ["p.csv"])
        for raw in ("raw.csv", "raw.csv.gz"):
            self.check("ngsim-extract " + raw, tool("ngsim-extract", "--raw", d + "/" + raw,
                                                    "--out", out), 2, w, [raw])
        self.check("ngsim-site-demand", tool("ngsim-site-demand", "--raw", d + "/raw.csv",
                                             "--out", out + "/d.rou.xml"), 2, w, ["raw.csv"])

    # ---------------------------------------------------------------- byte order mark
    def test_bom(self):
        out = os.path.join(self.tmp, "out-bom")
        os.makedirs(out, exist_ok=True)
        with open(self.sweep_file, "rb") as f:
            sweep_text = f.read()
        stab = b"w_rad_s,acc,cacc\n0.1,0.9,0.8\n1,0.7,0.6\n10,0.2,0.1\n"
        d = self.dir_with("bom", {
            "s.ini": BOM + sweep_text,
            "stab.csv": BOM + stab,
            "pairs.csv": BOM + b"pair_id,t_s,x_leader_m,v_leader_mps,leader_length_m,"
                               b"x_follower_m,v_follower_mps\n1,0.0,x,1,1,1,1\n",
            "raw.csv": BOM + self.raw_lines[0] + b"\n" + self.raw_lines[1].replace(
                b",", b",x", 1) + b"\n",
            "run/fcd.xml": BOM + self.fcd,
            "run/config.ini": BOM + slurp(os.path.join(self.run_dir, "config.ini")),
            "st/lane0.csv": BOM + slurp(os.path.join(self.stitch_dir, "lane0.csv")),
            "st/segments.csv": BOM + slurp(os.path.join(self.stitch_dir, "segments.csv"))})
        # the tools read past the mark: a successful run, or the bad row named at its line
        for what, cmd, made in (
                ("sweep", tool("sweep", d + "/s.ini", "--dry-run", "--out", out + "/s"),
                 out + "/s/plan.json"),
                ("plot-stability", tool("plot-stability", d + "/stab.csv", out + "/s.png"),
                 out + "/s.png"),
                ("plot-stitched", tool("plot-stitched", d + "/st", "0", out + "/t.png"),
                 out + "/t.png"),
                ("plot-fcd", tool("plot-fcd", d + "/run", "--out", out + "/p"),
                 out + "/p/ts_main_0.png"),
                ("replay", tool("replay", d + "/run", "--out", out + "/r.html"),
                 out + "/r.html")):
            with self.subTest(what):
                p = subprocess.run(cmd, env=env(), capture_output=True, text=True,
                                   timeout=120)
                self.assertEqual(p.returncode, 0, "%s: %s" % (what, p.stderr))
                self.assertNotIn("Traceback", p.stderr)
                self.assertTrue(os.path.isfile(made), what)
        with open(out + "/s/commands.txt") as f:
            self.assertEqual(len(f.read().splitlines()), 160)
        w = [out, d]
        self.check("validate-humans", tool("validate-humans", d + "/pairs.csv"), 2, w,
                   ["pairs.csv:2:", "x_leader_m"])
        self.check("ngsim-extract", tool("ngsim-extract", "--raw", d + "/raw.csv", "--out",
                                         out), 2, w, ["raw.csv:2:"])

    # ---------------------------------------------------------------- truncated files
    def test_truncated(self):
        out = os.path.join(self.tmp, "out-trunc")
        os.makedirs(out, exist_ok=True)
        cut = self.fcd[:len(self.fcd) // 2]
        cut = cut[:cut.rindex(b'speed="') + 9]  # mid-element
        d = self.dir_with("trunc", {
            "run/fcd.xml": cut,
            "run/config.ini": slurp(os.path.join(self.run_dir, "config.ini")),
            "run2/fcd.xml": self.fcd[:self.fcd.rindex(b"</fcd-export>")]})
        w = [out, d]
        for run in ("run", "run2"):
            self.check("plot-fcd " + run, tool("plot-fcd", d + "/" + run, "--out",
                                               out + "/p"), 1, w, ["truncated"])
            self.check("replay " + run, tool("replay", d + "/" + run, "--out",
                                             out + "/r.html"), 1, w, ["truncated"])
        # plan.json cut in half: collect and resume refuse it in one line
        sw = os.path.join(out, "sw")
        p = subprocess.run(tool("sweep", self.sweep_file, "--dry-run", "--out", sw),
                           env=env(), capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        plan = os.path.join(sw, "plan.json")
        with open(plan, "rb") as f:
            text = f.read()
        with open(plan, "wb") as f:
            f.write(text[:len(text) // 2])
        self.check("sweep --collect", tool("sweep", "--collect", sw), 2, w, ["plan.json"])
        self.check("sweep resume", tool("sweep", self.sweep_file, "--out", sw), 2, w,
                   ["plan.json"])

    # ---------------------------------------------------------------- signals
    def test_signals(self):
        out = os.path.join(self.tmp, "out-signal")
        os.makedirs(out, exist_ok=True)
        d = os.path.join(self.tmp, "case", "signal")
        os.makedirs(d, exist_ok=True)
        w = [out, d]
        # a CLI that never answers: the tool waits for its child
        slow = write(os.path.join(self.tmp, "slowcli", "cavplatoon"),
                     b"#!/bin/sh\nexec sleep 60\n")
        os.chmod(slow, 0o755)
        child = has_child
        self.check("sweep SIGTERM", ["env", "CAVPLATOON=" + slow] +
                   tool("sweep", self.sweep_file, "--out", out + "/s"), 3, [out],
                   ["interrupted"], signal.SIGTERM, lambda p: child(p.pid))
        self.check("validate-humans SIGINT", tool(
            "validate-humans", PAIRS, "--model", "paper", "--max-pairs", "1",
            "--cavplatoon", slow, "--out", out + "/v"), 3, w, ["interrupted"],
            signal.SIGINT, lambda p: child(p.pid))
        # blocked reading a FIFO
        for what, name, cmd_of, signum in (
                ("plot-stability", "stab.csv", lambda f: tool("plot-stability", f,
                                                              out + "/s.png"),
                 signal.SIGTERM),
                ("plot-stitched", "st/lane0.csv",
                 lambda f: tool("plot-stitched", os.path.dirname(f), "0", out + "/t.png"),
                 signal.SIGINT),
                ("ngsim-extract", "raw.csv", lambda f: tool("ngsim-extract", "--raw", f,
                                                            "--out", out), signal.SIGTERM),
                ("ngsim-site-demand", "raw2.csv",
                 lambda f: tool("ngsim-site-demand", "--raw", f, "--out", out + "/d.rou.xml"),
                 signal.SIGINT)):
            fifo = os.path.join(d, name)
            os.makedirs(os.path.dirname(fifo), exist_ok=True)
            os.mkfifo(fifo)
            opened = []

            def ready(p, fifo=fifo, opened=opened):
                if not opened:
                    # succeeds once the tool waits in open() for its end (ENXIO before);
                    # a few bytes and no end of file keep it blocked in read()
                    try:
                        fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
                    except OSError:
                        return False
                    os.write(fd, b"w_rad_s")
                    opened.append(fd)
                    time.sleep(0.1)
                return True

            try:
                self.check(what + " " + signal.Signals(signum).name, cmd_of(fifo), 3, w,
                           ["interrupted"], signum, ready)
            finally:
                for fd in opened:
                    os.close(fd)
                os.unlink(fifo)
        # reading a large FCD
        self.check("plot-fcd SIGTERM", tool("plot-fcd", self.big_dir, "--out", out + "/p"),
                   3, [out, self.big_dir], ["interrupted"], signal.SIGTERM,
                   lambda p: _has_open(p.pid, "fcd.xml"))
        self.check("replay SIGINT", tool("replay", self.big_dir, "--out", out + "/r.html"),
                   3, [out, self.big_dir], ["interrupted"], signal.SIGINT,
                   lambda p: _has_open(p.pid, "fcd.xml"))

    # ---------------------------------------------------------------- disk full
    def test_disk_full(self):
        if not self.full:
            self.fail("needs root to mount a small tmpfs (CI runs as root)")
        f = self.full
        w = [f]
        self.check("sweep --dry-run", tool("sweep", self.sweep_file, "--dry-run", "--out",
                                           f + "/s"), 1, [f], ["no space left"])
        self.check("plot-fcd", tool("plot-fcd", self.run_dir, "--out", f + "/p"), 1, w,
                   ["no space left"])
        self.check("replay", tool("replay", self.run_dir, "--out", f + "/r.html"), 1, w,
                   ["no space left"])
        self.check("plot-sweep", tool("plot-sweep", self.sweep_dir, "--out", f + "/fig"), 1,
                   w, ["no space left"])
        stab = write(os.path.join(self.tmp, "case", "full", "stab.csv"),
                     b"w_rad_s,acc\n0.1,0.9\n1,0.7\n10,0.2\n")
        self.check("plot-stability", tool("plot-stability", stab, f + "/s.png"), 1, w,
                   ["no space left"])
        self.check("plot-stitched", tool("plot-stitched", self.stitch_dir, "0",
                                         f + "/t.png"), 1, w, ["no space left"])
        self.check("ngsim-extract", tool("ngsim-extract", "--raw", self.raw, "--out", f), 1,
                   w, ["no space left"])
        self.check("ngsim-site-demand", tool("ngsim-site-demand", "--raw", self.raw, "--out",
                                             f + "/d.rou.xml"), 1, w, ["no space left"])
        self.check("make-synthetic-profiles", tool("make-synthetic-profiles", f), 1, w,
                   ["no space left"])
        self.check("make-config-doc", tool("make-config-doc", f + "/CONFIG.md"), 1, w,
                   ["cannot write"])


def _has_open(pid, name):
    try:
        for fd in os.listdir("/proc/%d/fd" % pid):
            try:
                if os.readlink("/proc/%d/fd/%s" % (pid, fd)).endswith("/" + name):
                    return True
            except OSError:
                pass
    except OSError:
        pass
    return False


if __name__ == "__main__":
    unittest.main(verbosity=2)
