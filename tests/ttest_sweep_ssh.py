"""ttest_sweep_ssh.py: tools/sweep --sshloginfile over a real sshd = the local sweep (issue 17).

Starts its own OpenSSH server (Debian openssh-server) as root on a free high port, with a host
key, a client key, authorized_keys and known_hosts generated in a temporary folder, listening
on 127.0.0.1 and 127.0.0.2: two "hosts" for GNU parallel. The results come back by GNU
parallel's --return (each job runs in its own folder under the remote ~/.parallel/tmp/, so
nothing is shared through DIR), and tools/sweep-diff checks that the database is the local
run's cell by cell (wall-clock columns aside). Then:
  - both hosts ran jobs (joblog Host column);
  - a resume over ssh after one run's folder is removed runs that run only (attempts 2);
  - a host whose copy of an input differs (a second sshd in a private mount namespace where
    the base config is another file, like a node with another checkout) stops the sweep
    before any run: exit 2, one line naming the host and the file;
  - an unreachable host and a local ':' sshlogin: exit 2, one line.
The sshd processes are stopped at the end. Not root, or sshd/ssh/rsync/unshare missing: the
test fails (exit 1) and says why; it never skips (CI runs as root with the packages of
tools/debian-packages.txt).
"""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

from cp_ttest import CLI, PY, SRC, table

SWEEP = os.path.join(SRC, "tools", "sweep")
DIFF = os.path.join(SRC, "tools", "sweep-diff")
SSHD = "/usr/sbin/sshd"
HOSTS = ["127.0.0.1", "127.0.0.2"]


def why_cannot_run():
    if os.geteuid() != 0:
        return "not root (the test starts its own sshd and logs in as root)"
    for tool in (SSHD, "ssh", "ssh-keygen", "rsync", "unshare", "mount"):
        if shutil.which(tool) is None:
            return "%s missing (Debian packages openssh-server openssh-client rsync)" % tool
    return None


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def free_port():
    """A port free on every address the test listens on."""
    for _ in range(50):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        ok = True
        for host in HOSTS:
            t = socket.socket()
            try:
                t.bind((host, port))
            except OSError:
                ok = False
            finally:
                t.close()
        if ok and port > 1024:
            return port
    raise AssertionError("no free port")


def wait_listen(host, port, proc, log, timeout_s=20):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        if proc.poll() is not None:
            with open(log) as f:
                raise AssertionError("sshd ended: " + f.read())
        try:
            socket.create_connection((host, port), timeout=1).close()
            return
        except OSError:
            time.sleep(0.1)
    raise AssertionError("sshd does not listen on %s:%d" % (host, port))


class SweepSshTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.procs = []
        cls.tmp = tempfile.mkdtemp(prefix="cp_ttest_sweep_ssh_")
        try:
            cls.start()
        except BaseException:
            cls.tearDownClass()  # unittest does not call it when setUpClass fails
            raise

    @classmethod
    def sshd(cls, name, listen, port, prefix=()):
        t = cls.tmp
        conf = os.path.join(t, name + ".conf")
        with open(conf, "w") as f:
            f.write("".join("ListenAddress %s:%d\n" % (h, port) for h in listen))
            f.write("HostKey %s/hostkey\nAuthorizedKeysFile %s/authorized_keys\n"
                    "PidFile %s/%s.pid\nPermitRootLogin prohibit-password\n"
                    "PasswordAuthentication no\nKbdInteractiveAuthentication no\n"
                    "UsePAM no\nStrictModes no\nPrintMotd no\n"
                    "KexAlgorithms curve25519-sha256\n" % (t, t, t, name))
        log = os.path.join(t, name + ".log")
        with open(log, "w") as lf:
            proc = subprocess.Popen(list(prefix) + [SSHD, "-D", "-e", "-f", conf],
                                    stdout=lf, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL)
        cls.procs.append(proc)
        for h in listen:
            wait_listen(h, port, proc, log)

    @classmethod
    def start(cls):
        t = cls.tmp
        # sshd refuses to start without its privilege separation folder; the Debian service
        # makes it at boot, which a container does not have (left in place: shared, empty)
        os.makedirs("/run/sshd", mode=0o755, exist_ok=True)
        for key in ("hostkey", "userkey"):
            p = sh(["ssh-keygen", "-q", "-t", "ed25519", "-N", "", "-f",
                    os.path.join(t, key)])
            assert p.returncode == 0, p.stderr
        shutil.copy(os.path.join(t, "userkey.pub"), os.path.join(t, "authorized_keys"))
        with open(os.path.join(t, "hostkey.pub")) as f:
            hostkey = " ".join(f.read().split()[:2])
        cls.port = free_port()
        cls.alt_port = free_port()
        while cls.alt_port == cls.port:
            cls.alt_port = free_port()
        with open(os.path.join(t, "known_hosts"), "w") as f:
            for h in HOSTS:
                f.write("[%s]:%d %s\n" % (h, cls.port, hostkey))
            f.write("[127.0.0.1]:%d %s\n" % (cls.alt_port, hostkey))
        # the sweep's base config: the default corridor, paths absolute, in the temp folder
        cls.base = os.path.join(t, "base.ini")
        scen = os.path.join(SRC, "sumo_scenarios", "us101")
        with open(cls.base, "w") as f:
            f.write("[run]\nduration_s = 10\nfcd = false\n[scenario]\nsumo_cfg = %s\n"
                    "lanes = 5\nleader_source = ngsim\n[ngsim]\nvehicles_csv = %s\n"
                    "[traffic]\nvehicles = 30\n"
                    % (os.path.join(scen, "us101.sumocfg"),
                       os.path.join(scen, "data", "ngsim_lane_vehicles.csv")))
        cls.sweep_file = os.path.join(t, "tiny.ini")
        with open(cls.sweep_file, "w") as f:
            f.write("[sweep]\nconfig = base.ini\nfunctionalities = AV, CAV\n"
                    "cv_shares = 0.2, 0.6\nseeds = 1\nbase_seed = 5\n")
        cls.sshd("sshd", HOSTS, cls.port)
        # a host with another checkout: the same machine seen through a private mount
        # namespace in which base.ini is another file
        alt = os.path.join(t, "base-other.ini")
        with open(cls.base) as f, open(alt, "w") as g:
            g.write(f.read().replace("vehicles = 30", "vehicles = 31"))
        cls.sshd("alt", ["127.0.0.1"], cls.alt_port,
                 ["unshare", "-m", "--propagation", "private", "sh", "-c",
                  'mount --bind "$1" "$2" && shift 2 && exec "$@"', "sh", alt, cls.base])

    @classmethod
    def tearDownClass(cls):
        for proc in reversed(cls.procs):
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def login(self, host, port):
        return ("ssh -p %d -i %s/userkey -o IdentitiesOnly=yes -o UserKnownHostsFile=%s/"
                "known_hosts -o StrictHostKeyChecking=yes -o BatchMode=yes root@%s"
                % (port, self.tmp, self.tmp, host))

    def loginfile(self, name, logins):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write("# two hosts, one job each\n")
            for login in logins:
                f.write("1/%s\n" % login)
        return path

    def sweep(self, args, timeout=300):
        env = dict(os.environ, CAVPLATOON=CLI)
        env.setdefault("SUMO_HOME", "/usr/share/sumo")
        return sh([PY, SWEEP] + args, env=env, timeout=timeout, cwd=self.tmp)

    def assert_one_line(self, p, *words):
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        for w in words:
            self.assertIn(w, lines[0])

    def test_ssh_equals_local(self):
        self.assertTrue(os.access(CLI, os.X_OK), "CLI %s not built" % CLI)
        loc, rem = os.path.join(self.tmp, "local"), os.path.join(self.tmp, "ssh")
        p = self.sweep([self.sweep_file, "-j", "2", "--out", loc])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        slf = self.loginfile("hosts", [self.login(h, self.port) for h in HOSTS])
        p = self.sweep([self.sweep_file, "-j", "1", "--sshloginfile", slf, "--out", rem])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        d = sh([PY, DIFF, loc, rem])
        self.assertEqual(d.returncode, 0, d.stdout + d.stderr)
        self.assertIn("identical: 4 runs", d.stdout)
        rows = table(rem)
        self.assertEqual(len(rows), 4)
        for rid, row in rows.items():
            self.assertEqual((row["status"], row["attempts"]), ("ok", 1), rid)
            self.assertTrue(os.path.isfile(os.path.join(rem, "logs", rid + ".log")), rid)
        hosts = set()
        for name in os.listdir(os.path.join(rem, "joblogs")):
            with open(os.path.join(rem, "joblogs", name)) as f:
                hosts |= {ln.split("\t")[1].split("@")[-1] for ln in f
                          if not ln.startswith("Seq")}
        self.assertEqual(hosts, set(HOSTS))

        # resume over ssh: only the run whose folder is gone is made again
        gone = sorted(rows)[1]
        shutil.rmtree(os.path.join(rem, "runs", gone))
        p = self.sweep([self.sweep_file, "-j", "1", "--sshloginfile", slf, "--out", rem])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("4 runs, 3 complete, 1 to run", p.stdout)
        again = table(rem)
        self.assertEqual(again[gone]["attempts"], 2)
        self.assertEqual(sum(r["attempts"] for r in again.values()), 5)
        d = sh([PY, DIFF, loc, rem])
        self.assertEqual(d.returncode, 1, d.stdout)  # attempts differ, and nothing else
        self.assertEqual(d.stdout.splitlines()[0],
                         "sweep-diff: %s attempts: A 1, B 2" % gone, d.stdout)
        self.assertIn("1 differences", d.stdout)

    def test_host_with_other_inputs_is_refused(self):
        out = os.path.join(self.tmp, "mixed")
        slf = self.loginfile("mixed.hosts", [self.login("127.0.0.1", self.port),
                                       self.login("127.0.0.1", self.alt_port)])
        p = self.sweep([self.sweep_file, "--sshloginfile", slf, "--out", out])
        self.assert_one_line(p, "-p %d " % self.alt_port, self.base, "differs")
        self.assertEqual(os.listdir(os.path.join(out, "runs")), [])

    def test_bad_logins(self):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            closed = s.getsockname()[1]  # nothing listens there once closed
        slf = self.loginfile("down.hosts", [self.login("127.0.0.1", closed)])
        p = self.sweep([self.sweep_file, "--sshloginfile", slf, "--out",
                        os.path.join(self.tmp, "down")])
        self.assert_one_line(p, "no answer", str(closed))
        slf = self.loginfile("local.hosts", [":"])
        p = self.sweep([self.sweep_file, "--sshloginfile", slf, "--out",
                        os.path.join(self.tmp, "localonly")])
        self.assert_one_line(p, "local", "-j N")


if __name__ == "__main__":
    reason = why_cannot_run()
    if reason:
        print("ttest_sweep_ssh: FAIL: cannot run: %s" % reason)
        sys.exit(1)
    unittest.main(verbosity=2)
