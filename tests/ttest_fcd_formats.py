"""ttest_fcd_formats: compressed and sampled FCD (run.fcd_format, run.fcd_period_s; issue 17
item 3, docs/FCD.md) in real SUMO runs and in every reader of ours.

Four 30 s runs of configs/default.ini with the same seed: xml every step (the reference),
gz every step, gz every 1 s, xml every 0.5 s. Checked:
  - the file is fcd.xml.gz (gzip magic bytes) or fcd.xml, the other absent, the marker
    lists it; the gz body decompressed is the xml body byte for byte (SUMO's dated header
    aside);
  - a sampled FCD holds ceil(steps / every) timesteps at 0, P, 2P, ... and each of them is
    the reference's timestep at that time line for line (positions, speeds, the ctrl /
    ctrl_id parameters);
  - tools/cp_fcd.py reads the gz into the same columns as the xml, and a sampled file into
    the reference's rows at its times; tools/replay reads the gz and the sampled gz
    (one frame per sampled step), tools/plot-fcd the sampled gz;
  - copies of the gz cut short (half, 4 bytes short: inside gzip's CRC trailer) make
    plot-fcd and replay exit 1 with one line and write nothing;
  - a gz sampled run stopped by SIGTERM: exit 3, kept as interrupted, its .gz whole (the
    run's own check passed: the timesteps up to where it stopped);
  - run.fcd_period_s = 0.15 (no whole number of 0.1 s steps) exits 2, nothing written;
  - tools/field-profiles reads a field run's gz and refuses a sampled one (exit 2).
"""

import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import cp_ttest
from cp_ttest import CLI, PY, SRC, check, failures, fcd_body, run

import cp_fcd  # noqa: E402

import numpy as np  # noqa: E402


def steps(path):
    """{time string: [lines]} of a FCD file, in file order."""
    out, cur = {}, None
    for line in fcd_body(path).split(b"\n"):
        m = re.match(rb'\s*<timestep time="([^"]+)"', line)
        if m:
            cur = m.group(1).decode()
            out[cur] = []
        elif cur is not None and b"<vehicle" in line:
            out[cur].append(line)
    return out


def main():
    w = tempfile.mkdtemp(prefix="ttest_fcd_formats-")
    cfg = os.path.join(SRC, "configs", "default.ini")
    common = ["--set", "run.duration_s=30", "--set", "traffic.seed=5"]
    runs = {"xml": ("xml", "0"), "gz": ("gz", "0"), "gz1": ("gz", "1"), "xml05": ("xml", "0.5")}
    try:
        for name, (fmt, period) in runs.items():
            r = run([CLI, "run", cfg, "--out", os.path.join(w, name)] + common +
                    ["--set", "run.fcd_format=" + fmt, "--set", "run.fcd_period_s=" + period])
            check(r.returncode == 0, "%s: the run exits 0 (%s)" % (name, r.stderr.strip()))
        if failures:
            return 1
        files = {}
        for name, (fmt, _) in runs.items():
            d = os.path.join(w, name)
            want = "fcd.xml.gz" if fmt == "gz" else "fcd.xml"
            other = "fcd.xml" if fmt == "gz" else "fcd.xml.gz"
            files[name] = os.path.join(d, want)
            with open(os.path.join(d, ".cavplatoon-run")) as f:
                listed = [ln.strip() for ln in f if not ln.startswith("#")]
            check(os.path.isfile(files[name]) and not os.path.exists(os.path.join(d, other))
                  and want in listed and other not in listed,
                  "%s: %s written and listed in the marker, no %s" % (name, want, other))
            with open(files[name], "rb") as f:
                magic = f.read(2)
            check((magic == b"\x1f\x8b") == (fmt == "gz"),
                  "%s: gzip magic bytes %s" % (name, "present" if fmt == "gz" else "absent"))
        check(fcd_body(files["gz"]) == fcd_body(files["xml"]),
              "gz: the decompressed body is the xml body byte for byte")
        print("sizes: xml %d, gz %d, gz1 %d, xml05 %d bytes" %
              tuple(os.path.getsize(files[n]) for n in ("xml", "gz", "gz1", "xml05")))
        ref = steps(files["xml"])
        check(len(ref) == 300, "xml: 300 timesteps (%d)" % len(ref))
        for name, every in (("gz1", 10), ("xml05", 5)):
            s = steps(files[name])
            times = sorted(float(t) for t in s)
            want = [round(k * every * 0.1, 3) for k in range(math.ceil(300 / every))]
            check(len(s) == len(want) and all(abs(a - b) < 1e-9 for a, b in zip(times, want)),
                  "%s: %d timesteps at 0, %g, ... (%d)" % (name, len(want), every * 0.1, len(s)))
            check(all(s[t] == ref.get(t) for t in s),
                  "%s: every sampled timestep is the reference's at that time, line for line"
                  % name)
            check(any(b'ctrl_id="' in ln for t in s for ln in s[t]),
                  "%s: the sampled rows carry the ctrl_id parameter" % name)

        # tools/cp_fcd.py
        a = cp_fcd.load_run(os.path.join(w, "xml"))
        g = cp_fcd.load_run(os.path.join(w, "gz"))
        cols = ("t_s", "x_m", "pos_m", "v_mps", "a_mps2", "ctrl_id", "lane")
        check(len(a) == len(g) and a.ids == g.ids and
              all(np.array_equal(getattr(a, k), getattr(g, k), equal_nan=True) for k in cols),
              "cp_fcd: the gz reads into the xml's columns (%d rows)" % len(a))
        s = cp_fcd.load_run(os.path.join(w, "gz1"))
        keep = np.isin(np.round(a.t_s, 3), np.round(s.times_s, 3))
        ka = np.lexsort((a.vid, a.t_s))
        ka = ka[keep[ka]]
        ks = np.lexsort((s.vid, s.t_s))
        same = (len(ka) == len(ks) and
                all(np.array_equal(getattr(a, k)[ka], getattr(s, k)[ks], equal_nan=True)
                    for k in ("t_s", "x_m", "v_mps", "a_mps2", "lane")) and
                [a.ids[i] for i in a.vid[ka]] == [s.ids[i] for i in s.vid[ks]])
        check(same, "cp_fcd: the sampled gz reads into the reference's rows at its %d times"
              % len(s.times_s))

        # replay and plot-fcd
        for name in ("gz", "gz1"):
            out = os.path.join(w, name + ".html")
            r = run([PY, os.path.join(SRC, "tools", "replay"), os.path.join(w, name),
                     "--out", out])
            check(r.returncode == 0 and os.path.getsize(out) > 10000,
                  "replay reads %s (%s)" % (name, (r.stdout + r.stderr).strip()))
            if name == "gz1":
                check("30 frames every 1 steps" in r.stdout,
                      "replay: one frame per sampled step of the sampled gz")
        plots = os.path.join(w, "plots")
        r = run([PY, os.path.join(SRC, "tools", "plot-fcd"), os.path.join(w, "gz1"),
                 "--out", plots])
        check(r.returncode == 0 and any(f.startswith("ts_") for f in os.listdir(plots)),
              "plot-fcd reads the sampled gz (%s)" % r.stderr.strip())

        # cut copies of the gz
        with open(files["gz"], "rb") as f:
            data = f.read()
        for label, n in (("half", len(data) // 2), ("4 bytes short", len(data) - 4)):
            d = os.path.join(w, "cut")
            shutil.rmtree(d, ignore_errors=True)
            os.makedirs(d)
            with open(os.path.join(d, "fcd.xml.gz"), "wb") as f:
                f.write(data[:n])
            for tool, args in (("replay", ["--out", os.path.join(d, "r.html")]),
                               ("plot-fcd", ["--out", os.path.join(d, "p")])):
                r = run([PY, os.path.join(SRC, "tools", tool), d] + args)
                err = r.stderr.strip().split("\n")
                check(r.returncode == 1 and len(err) == 1 and "truncated" in err[0] and
                      sorted(os.listdir(d)) == ["fcd.xml.gz"],
                      "%s on a gz cut %s: exit 1, one line, nothing written (%s)"
                      % (tool, label, r.stderr.strip()))

        # SIGTERM during a gz sampled run
        out = os.path.join(w, "sig")
        p = subprocess.Popen([CLI, "run", cfg, "--out", out, "--set", "run.fcd_format=gz",
                              "--set", "run.fcd_period_s=0.5"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        for _ in range(300):  # until the run's folder exists, then 2 s of running
            time.sleep(0.1)
            if [f for f in os.listdir(w) if f.startswith("sig.partial")]:
                time.sleep(2)
                break
        p.send_signal(signal.SIGTERM)
        err = p.communicate()[1]
        check(p.returncode == 3 and os.path.isfile(os.path.join(out, "fcd.xml.gz")),
              "SIGTERM: exit 3, the folder kept with its fcd.xml.gz (%s)" % err.strip())
        if os.path.isfile(os.path.join(out, "fcd.xml.gz")):
            s = steps(os.path.join(out, "fcd.xml.gz"))
            with open(os.path.join(out, "summary.json")) as f:
                summ = json.load(f)
            want = math.ceil(summ["steps"] / 5)
            check(summ["status"] == "interrupted" and len(s) == want and
                  fcd_body(os.path.join(out, "fcd.xml.gz")).rstrip().endswith(b"</fcd-export>"),
                  "SIGTERM: the gz is whole, %d timesteps of 0.5 s for the run's %d steps"
                  % (len(s), summ["steps"]))

        # a period that is no whole number of steps
        out = os.path.join(w, "bad")
        r = run([CLI, "run", cfg, "--out", out, "--set", "run.fcd_period_s=0.15"])
        check(r.returncode == 2 and "not a whole number" in r.stderr and
              not os.path.exists(out), "run.fcd_period_s = 0.15: exit 2, nothing written (%s)"
              % r.stderr.strip())

        # field-profiles: the gz read, a sampled FCD refused
        fcfg = os.path.join(SRC, "configs", "us101_congested.ini")
        for name, period in (("field_gz", "0"), ("field_gz1", "1")):
            out = os.path.join(w, name)
            r = run([CLI, "run", fcfg, "--out", out, "--set", "traffic.vehicles=0",
                     "--set", "run.duration_s=20", "--set", "run.fcd_format=gz",
                     "--set", "run.fcd_period_s=" + period])
            check(r.returncode == 0, "%s: the field run exits 0 (%s)" % (name, r.stderr))
            r = run([PY, os.path.join(SRC, "tools", "field-profiles"), out])
            if period == "0":
                check(r.returncode == 0 and "lane 0:" in r.stdout,
                      "field-profiles reads the field run's gz (%s)" % r.stderr.strip())
            else:
                check(r.returncode == 2 and "run.fcd_period_s" in r.stderr,
                      "field-profiles refuses a sampled FCD, exit 2 (%s)" % r.stderr.strip())
    finally:
        shutil.rmtree(w, ignore_errors=True)
    return cp_ttest.summary("fcd formats: ok")


if __name__ == "__main__":
    sys.exit(main())
