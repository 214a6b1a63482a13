"""ttest_outputs_doc.py: docs/OUTPUTS.md lists what the programs really write (issue 18 item 4).

Short real runs with every output on, together covering every conditional key: the default
corridor (NGSIM leaders, CAVu-LC, --trace, run.profile), the worked example with [vtypes],
a prescribed string on hard leader profiles without the safety layer (collisions, with
teleports), the same with the safety layer (its take-overs) and a removed vehicle, and
field leaders. Then the other writers of CSVs: `cavplatoon stitch`, `follow`, `stability --plot`,
`acc-replay --traces`, `tools/field-profiles --csv`, the committed outputs of
tools/ngsim-extract and tools/make-synthetic-profiles, and tools/sweep's own result columns
and flattening rule (its code, applied to these runs' summaries).

Fails when a summary key or a CSV column is written that OUTPUTS.md does not list, when a
listed key marked "always" is missing from a run, when a conditional one never appears in
any of the runs (the doc would be stale), when a CSV's columns differ from its table (order
included), when a file of a run folder is not in the files table, or when a table has no
check here.
"""
import csv
import json
import os
import re
import subprocess
import tempfile
import unittest

import cp_ttest
from cp_ttest import CLI, PY, SRC

DOC = os.path.join(SRC, "docs", "OUTPUTS.md")
HARD = os.path.join(SRC, "sumo_scenarios", "platoon", "profiles-hard")
STRING = os.path.join(SRC, "configs", "platoon", "string.ini")
DEFAULT = os.path.join(SRC, "configs", "default.ini")


def parse_doc():
    """{section title: [(name, present, unit), ...]} for every table, in order."""
    sections, title = {}, None
    with open(DOC) as f:
        for line in f:
            m = re.match(r"^## (.+?)\s*$", line)
            if m:
                title = m.group(1)
                continue
            if title is None or not line.startswith("| `"):
                continue
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            names = re.findall(r"`([^`]+)`", cells[0])
            present = cells[2] if len(cells) > 2 else ""
            if title == "Files of a run folder":
                present = cells[1]
            for n in names:
                sections.setdefault(title, []).append((n, present, cells[1]))
    return sections


def flatten(obj, path=""):
    """Every leaf, list and empty object of a summary as a path ("a.b", "l[]", "l[].k")."""
    out = set()
    if isinstance(obj, dict):
        if not obj and path:
            out.add(path)
        for k, v in obj.items():
            out |= flatten(v, path + "." + k if path else k)
    elif isinstance(obj, list):
        out.add(path)
        for e in obj:
            if isinstance(e, (dict, list)):
                out |= flatten(e, path + "[]")
    else:
        out.add(path)
    return out


def pattern(key):
    """A documented key as a regex; <name> stands for any key (dots allowed: by_role.R)."""
    parts = re.split(r"(<[^>]+>)", key)
    rx = "".join(r"[^\[\]]+?" if p.startswith("<") else re.escape(p) for p in parts)
    return re.compile(rx + r"(?=$|\.|\[\])")


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, timeout=300, **kw)
    if r.returncode != 0:
        raise AssertionError("%s: exit %d\n%s%s" % (" ".join(args), r.returncode, r.stdout,
                                                    r.stderr))
    return r


def header(path):
    with open(path, newline="") as f:
        return next(csv.reader(f))


class OutputsDoc(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        w = cls.w = cls.tmp.name
        env = dict(os.environ, MPLBACKEND="Agg")
        env.setdefault("SUMO_HOME", "/usr/share/sumo")
        cls.env = env
        runs = {
            "corridor": [DEFAULT, "--trace", "--set", "run.duration_s=60",
                         "--set", "run.profile=true"],
            "vtypes": [os.path.join(SRC, "configs", "example_merge.ini"),
                       "--set", "run.duration_s=60"],
            "crash": [STRING, "--set", "scenario.leader_profile_dir=" + HARD,
                      "--set", "acc.safety=none",
                      "--set", "scenario.sumo_args=--collision.action teleport"],
            "safety": [STRING, "--set", "scenario.leader_profile_dir=" + HARD,
                       "--set", "faults.remove_id=v000", "--set", "faults.remove_at_s=20"],
            "field": [DEFAULT, "--set", "scenario.leader_source=field",
                      "--set", "traffic.vehicles=20", "--set", "run.duration_s=30"],
        }
        cls.dirs = {}
        for name, args in runs.items():
            d = os.path.join(w, name)
            run([CLI, "run"] + args + ["--out", d], env=env)
            cls.dirs[name] = d
        cls.summaries = {}
        for name, d in cls.dirs.items():
            with open(os.path.join(d, "summary.json")) as f:
                cls.summaries[name] = json.load(f)
        cls.doc = parse_doc()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def table(self, title):
        self.assertIn(title, self.doc, "OUTPUTS.md has no table '## %s'" % title)
        return self.doc[title]

    def test_summary_keys(self):
        rows = self.table("`summary.json`")
        pats = [(k, pattern(k), present) for k, present, _ in rows]
        seen = {k: False for k, _, _ in pats}
        for name, s in self.summaries.items():
            keys = flatten(s)
            for key in sorted(keys):
                hits = [k for k, rx, _ in pats if rx.match(key) and rx.match(key).end() ==
                        len(key)]
                self.assertTrue(hits, "%s run: summary key %s is not in docs/OUTPUTS.md"
                                % (name, key))
            for k, rx, present in pats:
                found = any(rx.match(key) for key in keys)
                seen[k] |= found
                if present == "always":
                    self.assertTrue(found, "%s run: documented key %s (always) is missing"
                                    % (name, k))
        never = [k for k, v in seen.items() if not v]
        self.assertEqual(never, [], "documented keys that no run wrote")
        # the names say what they count: the two the issue asked about are explained
        text = dict((k, None) for k, _, _ in rows)
        self.assertIn("svis.identifications", text)
        self.assertIn("lane_changes.waited_unsafe_s", text)

    def test_controller_recorded(self):
        s = self.summaries["corridor"]
        self.assertEqual(s["controller"], "cavplatoon")
        self.assertEqual(s["functionality"], "CAVu-LC")
        d = os.path.join(self.w, "sumo-cacc")
        run([CLI, "run", DEFAULT, "--set", "run.duration_s=10", "--set", "run.fcd=false",
             "--set", "cav.controller=sumo-cacc", "--out", d], env=self.env)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        self.assertEqual((s["controller"], s["functionality"]), ("sumo-cacc", "n/a"))

    def check_csv(self, title, path):
        cols = [n for n, _, _ in self.table(title)]
        self.assertEqual(header(path), cols, "%s: the columns of %s differ from OUTPUTS.md"
                         % (title, path))

    def test_run_files_and_csvs(self):
        files = {n for n, _, _ in self.table("Files of a run folder")}
        tables = {"vehicles.csv": "`vehicles.csv`", "svis_events.csv": "`svis_events.csv`",
                  "lc_blocked.csv": "`lc_blocked.csv`",
                  "trace_automated.csv": "`trace_automated.csv`"}
        for name, d in self.dirs.items():
            for f in os.listdir(d):
                self.assertIn(f, files, "%s run: %s is not in the files table" % (name, f))
                if f.endswith(".csv"):
                    self.assertIn(f, tables, "%s run: %s has no table" % (name, f))
                    self.check_csv(tables[f], os.path.join(d, f))
        # joinable: svis_events.csv and lc_blocked.csv name vehicles as vehicles.csv does
        d = self.dirs["corridor"]
        with open(os.path.join(d, "vehicles.csv"), newline="") as f:
            ids = {r["id"] for r in csv.DictReader(f)}
        with open(os.path.join(d, "svis_events.csv"), newline="") as f:
            ev = list(csv.DictReader(f))
        self.assertTrue(ev)
        for r in ev:
            for c in ("ego", "target", "sender", "true_sender"):
                self.assertTrue(r[c] == "" and c in ("sender", "true_sender") or r[c] in ids,
                                (c, r))
            self.assertEqual(r["connected"] == "1", r["true_sender"] != "", r)
        with open(os.path.join(d, "lc_blocked.csv"), newline="") as f:
            lc = list(csv.DictReader(f))
        self.assertTrue(lc)
        self.assertTrue(all(r["vehicle"] in ids for r in lc))

    def test_stitch(self):
        d = os.path.join(self.w, "stitch")
        run([CLI, "stitch", "--seed", "3", "--lanes", "2", "--duration-s", "60", "--out", d],
            env=self.env)
        self.check_csv("`stitch`: `DIR/lane<i>.csv`", os.path.join(d, "lane0.csv"))
        self.check_csv("`stitch`: `DIR/lane<i>.csv`", os.path.join(
            SRC, "sumo_scenarios", "us101", "profiles", "synthetic", "lane0.csv"))
        self.check_csv("`stitch`: `DIR/segments.csv`", os.path.join(d, "segments.csv"))

    def test_follow(self):
        pairs = os.path.join(SRC, "sumo_scenarios", "us101", "data", "ngsim_pairs.csv")
        small = os.path.join(self.w, "pairs.csv")
        with open(pairs) as f, open(small, "w") as g:
            head = f.readline()
            g.write(head)
            first = None
            for line in f:
                pid = line.split(",", 1)[0]
                if first is None:
                    first = pid
                if pid != first:
                    break
                g.write(line)
        out = os.path.join(self.w, "follow.csv")
        run([CLI, "follow", "--pairs", small, "--delay-s", "0.5", "--out", out], env=self.env)
        self.check_csv("`follow`: CSV", out)

    def test_stability(self):
        png = os.path.join(self.w, "stab.png")
        run([CLI, "stability", "--plot", png], env=self.env)
        self.check_csv("`stability`: `FILE.csv`", os.path.join(self.w, "stab.csv"))

    def test_acc_replay(self):
        d = os.path.join(self.w, "traces")
        os.mkdir(d)
        run([CLI, "acc-replay", os.path.join(SRC, "data", "openacc-zalazone",
                                             "dynamic_part7.csv.gz"), "--traces", d],
            env=self.env)
        self.check_csv("`acc-replay`: `DIR/<file stem>.csv`",
                       os.path.join(d, "dynamic_part7.csv"))

    def test_field_profiles(self):
        d = os.path.join(self.w, "fieldcsv")
        run([PY, os.path.join(SRC, "tools", "field-profiles"), self.dirs["field"], "--csv", d],
            env=self.env)
        self.check_csv("`field-profiles`: `DIR/lane<i>.csv`", os.path.join(d, "lane0.csv"))

    def test_ngsim_extract(self):
        data = os.path.join(SRC, "sumo_scenarios", "us101", "data")
        for name in ("ngsim_lane_vehicles.csv", "ngsim_pairs.csv", "ngsim_pairs_index.csv"):
            self.check_csv("`ngsim-extract`: `%s`" % name, os.path.join(data, name))

    def test_sweep_columns(self):
        sweep = cp_ttest.load_tool("sweep", "cp_sweep_tool")
        title = "`sweep`: `DIR/results.csv` (and table `runs` of `DIR/results.sqlite`)"
        self.assertEqual([n for n, _, _ in self.table(title)], sweep.OWN_COLUMNS)
        # the flattening rule as OUTPUTS.md states it, against the sweep's own code
        for name, s in self.summaries.items():
            got = {}
            sweep.flatten(s, "", got)
            want = set()
            for key in flatten(s):
                if "[]" in key or key in ("vtypes",) or key.endswith("field"):
                    continue  # arrays (and an empty object) are left out
                value = s
                for part in key.split("."):
                    value = value[part] if isinstance(value, dict) else None
                if isinstance(value, (list, dict)):
                    continue
                if key.startswith("metrics."):
                    rest = key[len("metrics."):]
                    col = rest if "." in rest else "metrics_" + rest
                else:
                    col = key
                want.add(re.sub(r"[^A-Za-z0-9_]", "_", col))
            self.assertEqual(set(got), want, "%s run: the sweep's columns differ from the "
                             "rule in OUTPUTS.md" % name)

    def test_every_table_checked(self):
        checked = {"Files of a run folder", "`summary.json`", "`vehicles.csv`",
                   "`svis_events.csv`", "`lc_blocked.csv`", "`trace_automated.csv`",
                   "`stitch`: `DIR/lane<i>.csv`", "`stitch`: `DIR/segments.csv`",
                   "`follow`: CSV", "`stability`: `FILE.csv`",
                   "`acc-replay`: `DIR/<file stem>.csv`", "`field-profiles`: `DIR/lane<i>.csv`",
                   "`ngsim-extract`: `ngsim_lane_vehicles.csv`",
                   "`ngsim-extract`: `ngsim_pairs.csv`",
                   "`ngsim-extract`: `ngsim_pairs_index.csv`",
                   "`sweep`: `DIR/results.csv` (and table `runs` of `DIR/results.sqlite`)"}
        self.assertEqual(set(self.doc), checked)
        for title, rows in self.doc.items():
            for n, present, unit in rows:
                self.assertTrue(present, "%s: %s has no 'present' entry" % (title, n))
                if title != "Files of a run folder":
                    self.assertTrue(unit, "%s: %s has no unit" % (title, n))


if __name__ == "__main__":
    unittest.main()
