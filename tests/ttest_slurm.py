"""ttest_slurm.py: tools/sweep-slurm on a real one-node Slurm = the GNU parallel results.

Starts munged (unless one already answers), slurmctld and slurmd with a slurm.conf in a
temporary folder (own ports, state, spool, logs; /work/shared/ENV-NOTES.md), plans a tiny
sweep, submits it as a job array (sbatch --wait), collects it with tools/sweep --collect and
checks that every run_id has the same status and the same summary values (everything but
wall times) as the same sweep run through GNU parallel. The daemons this test started are
stopped by pid at the end. Missing Slurm or munge binaries are a failure, not a skip.
"""
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

from cp_ttest import CLI, PY, SRC, table

DAEMONS = ["munged", "munge", "unmunge", "slurmctld", "slurmd", "sbatch", "sinfo"]
# differ between two executions of the same run
TIMING = {"run_wall_time_s", "wall_time_s"}


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def munge_ok():
    try:
        enc = sh(["munge", "-n"], timeout=10)
        if enc.returncode != 0:
            return False
        return sh(["unmunge"], input=enc.stdout, timeout=10).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def read_pid(path, timeout_s=15):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        try:
            with open(path) as f:
                return int(f.read().split()[0])
        except (OSError, ValueError, IndexError):
            time.sleep(0.1)
    return None


def stop_pid(pid):
    if pid is None:
        return
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    for _ in range(100):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.1)
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


class SlurmTest(unittest.TestCase):
    pids = []

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cp_ttest_slurm_")
        cls.pids = []
        try:
            cls.start_daemons()
        except BaseException:
            cls.tearDownClass()  # unittest does not call it when setUpClass fails
            raise

    @classmethod
    def start_daemons(cls):
        missing = [d for d in DAEMONS if shutil.which(d) is None]
        if missing:
            raise AssertionError("missing %s (Debian packages slurm-wlm munge)"
                                 % ", ".join(missing))
        if not munge_ok():
            for d in ("/run/munge", "/var/log/munge", "/var/lib/munge"):
                os.makedirs(d, exist_ok=True)
            sh(["chown", "-R", "munge:munge", "/run/munge", "/var/log/munge",
                "/var/lib/munge", "/etc/munge"])
            p = sh(["runuser", "-u", "munge", "--", "munged"], timeout=30)
            if p.returncode != 0:
                raise AssertionError("munged did not start: " + p.stderr)
            cls.pids.append(read_pid("/run/munge/munged.pid"))
            deadline = time.time() + 15
            while not munge_ok() and time.time() < deadline:
                time.sleep(0.2)
            if not munge_ok():
                raise AssertionError("munge does not answer")
        host = sh(["hostname", "-s"]).stdout.strip()
        port = 20000 + os.getpid() % 20000
        t = cls.tmp
        for d in ("state", "spool"):
            os.makedirs(os.path.join(t, d))
        conf = os.path.join(t, "slurm.conf")
        with open(conf, "w") as f:
            f.write("\n".join([
                "ClusterName=cptest%d" % os.getpid(),
                "SlurmctldHost=%s" % host,
                "SlurmctldPort=%d" % port,
                "SlurmdPort=%d" % (port + 1),
                "AuthType=auth/munge",
                "SlurmUser=root",
                "SlurmdUser=root",
                "ProctrackType=proctrack/linuxproc",
                "TaskPlugin=task/none",
                "SelectType=select/cons_tres",
                "SelectTypeParameters=CR_Core",
                "ReturnToService=2",
                "MpiDefault=none",
                "JobAcctGatherType=jobacct_gather/none",
                "StateSaveLocation=%s/state" % t,
                "SlurmdSpoolDir=%s/spool" % t,
                "SlurmctldPidFile=%s/slurmctld.pid" % t,
                "SlurmdPidFile=%s/slurmd.pid" % t,
                "SlurmctldLogFile=%s/slurmctld.log" % t,
                "SlurmdLogFile=%s/slurmd.log" % t,
                "NodeName=%s CPUs=%d State=UNKNOWN" % (host, os.cpu_count() or 1),
                "PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP",
                ""]))
        os.environ["SLURM_CONF"] = conf
        for daemon, pidfile in (("slurmctld", "slurmctld.pid"), ("slurmd", "slurmd.pid")):
            p = sh([daemon], timeout=30)
            if p.returncode != 0:
                raise AssertionError("%s did not start: %s" % (daemon, p.stderr))
            cls.pids.append(read_pid(os.path.join(t, pidfile)))
        deadline = time.time() + 40
        while time.time() < deadline:
            state = sh(["sinfo", "-h", "-o", "%t"]).stdout.strip()
            if state.startswith("idle"):
                break
            time.sleep(0.5)
        else:
            raise AssertionError("the node did not become idle (sinfo: %r)" % state)

    @classmethod
    def tearDownClass(cls):
        for pid in reversed(cls.pids):
            stop_pid(pid)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_array_matches_parallel(self):
        self.assertTrue(os.access(CLI, os.X_OK), "CLI %s not built" % CLI)
        self.assertIsNotNone(shutil.which("parallel"), "GNU parallel is required")
        sf = os.path.join(self.tmp, "tiny.ini")
        rel = os.path.relpath(os.path.join(SRC, "configs", "default.ini"), self.tmp)
        with open(sf, "w") as f:
            f.write("[sweep]\nconfig = %s\nfunctionalities = AV, CAV\ncv_shares = 0.1, 0.4\n"
                    "seeds = 2\n[set]\nrun.duration_s = 20\nrun.fcd = false\n" % rel)
        env = dict(os.environ, CAVPLATOON=CLI)
        env.setdefault("SUMO_HOME", "/usr/share/sumo")
        sweep = os.path.join(SRC, "tools", "sweep")
        par, slu = os.path.join(self.tmp, "par"), os.path.join(self.tmp, "slurm")
        p = sh([PY, sweep, sf, "-j", "2", "--out", par], env=env, timeout=80)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        p = sh([PY, sweep, sf, "--plan", "--out", slu], env=env, timeout=30)
        self.assertEqual(p.returncode, 0, p.stderr)
        p = sh(["bash", os.path.join(SRC, "tools", "sweep-slurm"), slu, "--wait"], env=env,
               timeout=85)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        p = sh([PY, sweep, "--collect", slu], env=env, timeout=30)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        a, b = table(par), table(slu)
        self.assertEqual(len(a), 8)
        self.assertEqual(set(a), set(b))
        self.assertEqual(len(os.listdir(os.path.join(slu, "slurm"))), 8)
        for rid in a:
            self.assertEqual(b[rid]["status"], "ok", rid)
            self.assertEqual(b[rid]["attempts"], 1, rid)
            self.assertGreater(b[rid]["run_wall_time_s"], 0.0)
            same = {k: v for k, v in a[rid].items() if k not in TIMING}
            other = {k: v for k, v in b[rid].items() if k not in TIMING}
            self.assertEqual(same, other, rid)
        metric_like = [k for k in a[rid] if k.startswith(("cav_", "all_", "mode_share"))]
        self.assertTrue(metric_like, "no metric columns to compare")
        # the same verdict from the tool the README documents for this comparison
        d = sh([PY, os.path.join(SRC, "tools", "sweep-diff"), par, slu])
        self.assertEqual(d.returncode, 0, d.stdout + d.stderr)
        self.assertIn("identical: 8 runs", d.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
