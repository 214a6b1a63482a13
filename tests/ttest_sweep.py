"""ttest_sweep.py: tools/sweep with real GNU parallel and real cavplatoon runs.

Checks (short runs: 20-60 simulated seconds, no FCD):
  1. a tiny sweep fills results.sqlite with exactly the planned rows, the swept values reach
     the CLI (summary.json agrees), and the seeds are common random numbers;
  2. SIGTERM to the sweep's process group after some runs finished, then a restart, gives
     every run exactly once: nothing complete is rerun, nothing is missing;
  3. a run that fails (an invalid --set) is recorded as failed with its exit code and is
     retried, and then complete, on restart;
  4. --dry-run plans without running, and a different sweep into the same folder is refused.
A missing dependency (GNU parallel, the CLI) is a failure, never a skip.
"""
import collections
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import cp_ttest
from cp_ttest import CLI, PY, SRC, runs

SWEEP = os.path.join(SRC, "tools", "sweep")


def copy_project(folder):
    """configs/default.ini and the US-101 files it names, copied: the sweep refuses to resume
    when an input changes, and the work tree may be edited while the test runs."""
    scen = os.path.join(SRC, "sumo_scenarios", "us101")
    dst = os.path.join(folder, "proj", "sumo_scenarios", "us101")
    os.makedirs(os.path.join(dst, "data"))
    for name in ("us101.sumocfg", "corridor.net.xml", "routes.rou.xml", "vtypes.add.xml"):
        shutil.copy(os.path.join(scen, name), dst)
    shutil.copy(os.path.join(scen, "data", "ngsim_lane_vehicles.csv"),
                os.path.join(dst, "data"))
    os.makedirs(os.path.join(folder, "proj", "configs"))
    config = os.path.join(folder, "proj", "configs", "default.ini")
    shutil.copy(os.path.join(SRC, "configs", "default.ini"), config)
    return config


def write_sweep(folder, name, funcs, shares, seeds, duration_s):
    path = os.path.join(folder, name)
    config = os.path.join(folder, "proj", "configs", "default.ini")
    if not os.path.exists(config):
        copy_project(folder)
    rel = os.path.relpath(config, folder)
    with open(path, "w") as f:
        f.write("[sweep]\nconfig = %s\nfunctionalities = %s\ncv_shares = %s\nseeds = %s\n"
                "base_seed = 7\n[set]\nrun.duration_s = %g\nrun.fcd = false\n"
                % (rel, ", ".join(funcs), ", ".join(shares), seeds, duration_s))
    return path


def joblog_ids(out_dir, pattern="*.tsv"):
    ids = []
    for p in glob.glob(os.path.join(out_dir, "joblogs", pattern)):
        with open(p) as f:
            for line in f:
                if "CP_RUN_ID=" in line:
                    ids.append(line.split("CP_RUN_ID=")[1].split()[0])
    return ids


def complete(out_dir):
    done = {}
    for p in glob.glob(os.path.join(out_dir, "runs", "*", "summary.json")):
        with open(p) as f:
            if json.load(f).get("status") == "complete":
                done[os.path.basename(os.path.dirname(p))] = os.stat(p).st_mtime_ns
    return done


class SweepTest(unittest.TestCase):
    def setUp(self):
        self.assertIsNotNone(shutil.which("parallel"), "GNU parallel is required")
        self.assertTrue(os.access(CLI, os.X_OK), "CLI %s not built" % CLI)
        self.tmp = tempfile.mkdtemp(prefix="cp_ttest_sweep_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def sweep(self, args, cli=CLI, timeout=80):
        return subprocess.run([PY, SWEEP] + args, env=cp_ttest.env(CAVPLATOON=cli),
                              capture_output=True, text=True, timeout=timeout)

    def test_tiny_sweep_fills_database(self):
        sf = write_sweep(self.tmp, "tiny.ini", ["AV", "CAV"], ["0.1", "0.4"], 2, 20)
        out = os.path.join(self.tmp, "out")
        p = self.sweep([sf, "-j", "2", "--out", out])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = runs(out)
        expect = {"%s-cv%s-s%03d" % (f, s, i) for f in ("AV", "CAV") for s in ("0.1", "0.4")
                  for i in range(2)}
        self.assertEqual({x["run_id"] for x in r}, expect)
        self.assertEqual(len(r), 8)
        seeds = {}
        for x in r:
            self.assertEqual(x["status"], "ok")
            self.assertEqual(x["exit_code"], 0)
            self.assertEqual(x["attempts"], 1)
            self.assertGreater(x["run_wall_time_s"], 0.0)
            # the swept values reached the CLI: its own summary says so
            self.assertEqual(x["summary_functionality"], x["functionality"])
            self.assertAlmostEqual(x["cav_share"], x["cv_share"] / 2, places=12)
            self.assertAlmostEqual(x["summary_cav_share"], x["cv_share"] / 2, places=12)
            self.assertAlmostEqual(x["summary_chv_share"], x["cv_share"] / 2, places=12)
            # 100 vehicles: round(100 * share / 2) automated (5 or 20)
            self.assertEqual(x["vehicles_by_kind_automated"], round(50 * x["cv_share"]))
            self.assertAlmostEqual(x["sim_time_s"], 20.0, places=6)
            self.assertEqual(x["seed"], x["run_seed"])
            self.assertTrue(str(x["sumo_version"]).startswith("SUMO"))
            self.assertIsNotNone(x["sumo_seed"])
            self.assertEqual(x["run_duration_s"], "20")
            seeds.setdefault(x["seed_index"], set()).add(x["run_seed"])
        # common random numbers: one seed per index, shared by every functionality and share
        self.assertEqual(sorted(seeds), [0, 1])
        self.assertTrue(all(len(v) == 1 for v in seeds.values()))
        self.assertNotEqual(seeds[0], seeds[1])
        self.assertEqual(sorted(joblog_ids(out)), sorted(expect))
        with open(os.path.join(out, "results.csv")) as f:
            self.assertEqual(len(f.read().splitlines()), 9)
        # collecting again changes nothing and duplicates nothing
        p = self.sweep(["--collect", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(runs(out), r)
        # a second invocation has nothing to do
        p = self.sweep([sf, "-j", "2", "--out", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("8 complete, 0 to run", p.stdout)
        self.assertEqual(len(joblog_ids(out)), 8)

    def test_kill_and_restart(self):
        sf = write_sweep(self.tmp, "kill.ini", ["AV", "CAV"], ["0.1", "0.4"], 4, 60)
        out = os.path.join(self.tmp, "out")
        proc = subprocess.Popen([PY, SWEEP, sf, "-j", "1", "--out", out], env=cp_ttest.env(),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                start_new_session=True)
        deadline = time.time() + 60
        while len(complete(out)) < 3 and time.time() < deadline and proc.poll() is None:
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGTERM)
        text = proc.communicate(timeout=30)[0].decode()
        self.assertNotEqual(proc.returncode, 0, text)
        before = complete(out)
        self.assertGreaterEqual(len(before), 3, text)
        self.assertLess(len(before), 16, "the sweep finished before it could be killed")
        # an interrupted run leaves no folder that looks like a run
        time.sleep(0.2)
        self.assertEqual(glob.glob(os.path.join(out, "runs", "*.partial-*")), [])
        first_attempts = joblog_ids(out)
        p = self.sweep([sf, "-j", "2", "--out", out])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        after = complete(out)
        self.assertEqual(len(after), 16)
        for rid, mtime in before.items():
            self.assertEqual(after[rid], mtime, "%s was run again" % rid)
        r = runs(out)
        self.assertEqual(len(r), 16)
        self.assertEqual(len({x["run_id"] for x in r}), 16)
        self.assertTrue(all(x["status"] == "ok" for x in r))
        # the restart ran exactly the runs that were not complete, each once
        second = collections.Counter(joblog_ids(out)) - collections.Counter(first_attempts)
        self.assertEqual(set(second), set(after) - set(before))
        self.assertTrue(all(n == 1 for n in second.values()), second)

    def test_failed_run_is_recorded_and_retried(self):
        flag = os.path.join(self.tmp, "fail-s001")
        wrapper = os.path.join(self.tmp, "cli-wrapper")
        # while the flag exists, runs of seed index 1 get an out-of-range key: exit 2
        with open(wrapper, "w") as f:
            f.write('#!/bin/bash\nextra=()\ncase "$*" in *-s001*) [ -e %s ] && '
                    'extra=(--set traffic.vehicles=-5);; esac\nexec %s "$@" "${extra[@]}"\n'
                    % (flag, CLI))
        os.chmod(wrapper, 0o755)
        open(flag, "w").close()
        sf = write_sweep(self.tmp, "fail.ini", ["AV"], ["0.1", "0.4"], 2, 20)
        out = os.path.join(self.tmp, "out")
        p = self.sweep([sf, "-j", "2", "--out", out], cli=wrapper)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        r = {x["run_id"]: x for x in runs(out)}
        self.assertEqual(len(r), 4)
        for rid, x in r.items():
            if rid.endswith("-s001"):
                self.assertEqual(x["status"], "failed")
                self.assertEqual(x["exit_code"], 2)
                self.assertIn("vehicles", x["error"])
                self.assertIsNone(x["sumo_seed"])
                self.assertFalse(os.path.exists(os.path.join(out, "runs", rid)))
            else:
                self.assertEqual(x["status"], "ok")
        os.remove(flag)
        p = self.sweep([sf, "-j", "2", "--out", out], cli=wrapper)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("2 complete, 2 to run", p.stdout)
        r = {x["run_id"]: x for x in runs(out)}
        self.assertEqual(len(r), 4)
        for rid, x in r.items():
            self.assertEqual(x["status"], "ok")
            self.assertEqual(x["exit_code"], 0)
            self.assertEqual(x["attempts"], 2 if rid.endswith("-s001") else 1)
            self.assertIsNone(x["error"])

    def test_dry_run_and_changed_plan(self):
        sf = write_sweep(self.tmp, "plan.ini", ["CAVu", "CAVu-LC"], ["0.02", "0.8"], 3, 20)
        out = os.path.join(self.tmp, "out")
        p = self.sweep([sf, "--dry-run", "--out", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "commands.txt")) as f:
            cmds = f.read().splitlines()
        self.assertEqual(len(cmds), 12)
        self.assertEqual(len(p.stdout.splitlines()), 12)
        self.assertTrue(all("cavplatoon" in c or CLI in c for c in cmds))
        self.assertEqual(os.listdir(os.path.join(out, "runs")), [])
        with open(os.path.join(out, "runlist.txt")) as f:
            self.assertIn("CAVu-LC-cv0.02-s002", f.read().split())
        p = self.sweep(["--collect", out])
        self.assertEqual(p.returncode, 1)
        self.assertTrue(all(x["status"] == "pending" for x in runs(out)))
        other = write_sweep(self.tmp, "plan.ini", ["CAVu"], ["0.02"], 3, 30)
        p = self.sweep([other, "--dry-run", "--out", out])
        self.assertEqual(p.returncode, 2)
        self.assertIn("different sweep", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
