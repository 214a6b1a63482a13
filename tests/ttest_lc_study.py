"""tools/lc-study (issue 16) on planted results databases: per group and share the mean and sd
of utilisation, lane changes (sum), summed collisions, the largest unsafe spacing error, a
column filter (LABEL=DIR:COLUMN=VALUE), runs not ok left out and counted, the figure and the
table written; exit 2 with one line for a folder without results or a filter that keeps
nothing."""
import os
import subprocess
import tempfile

import cp_ttest

src = os.environ["CP_SOURCE_DIR"]
tool = os.path.join(src, "tools", "lc-study")
COLS = ["run_id", "cv_share", "status", "lc_strategy", "cav_platooning_utilization",
        "lane_changes_total", "collisions", "cav_max_unsafe_spacing_error_m",
        "cav_accel_rms_mps2", "all_fuel_l_per_100km", "lane_changes_align_manoeuvres",
        "lane_changes_align_yield_requests"]


def db(d, rows, cols=COLS):
    cp_ttest.write_runs(d, cols, rows)


with tempfile.TemporaryDirectory() as w:
    a, b = os.path.join(w, "a"), os.path.join(w, "b")
    db(a, [("p0", 0.06, "ok", "paper", 0.10, 1, 0, 1.0, 0.2, 5.0, 0, 0),
           ("p1", 0.06, "ok", "paper", 0.30, 3, 0, 2.0, 0.4, 6.0, 0, 0),
           ("c0", 0.06, "ok", "cooperative", 0.50, 4, 1, 3.0, 0.3, 5.5, 2, 6),
           ("c1", 0.06, "failed", "cooperative", 0.90, 9, 9, 9.0, 0.9, 9.0, 9, 9)])
    db(b, [("u0", 0.06, "ok", 0.05, 0, 0, 0.5, 0.1, 4.0, None, None)],
       cols=COLS[:3] + COLS[4:10] + ["lc_strategy", "x"])
    md, png = os.path.join(w, "t.md"), os.path.join(w, "f.png")
    p = subprocess.run([tool, "paper=%s:lc_strategy=paper" % a,
                        "coop=%s:lc_strategy=cooperative" % a, "CAVu=%s" % b,
                        "--md", md, "--plot", png], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert os.path.getsize(png) > 10000
    t = open(md).read()
    assert t == p.stdout
    rows = {l.split("|")[1].strip(): [c.strip() for c in l.strip("|").split("|")]
            for l in t.splitlines()[2:] if "not ok" not in l}
    assert rows["paper"][1:] == ["6 %", "2", "20.0 +- 14.1", "2.0 (4)", "0", "1.50 / 2.00",
                                 "0.300", "5.50", "0.0", "0.0"], rows["paper"]
    assert rows["coop"][2:6] == ["1", "50.0 +- 0.0", "4.0 (4)", "1"], rows["coop"]
    assert rows["coop"][9:] == ["2.0", "6.0"], rows["coop"]
    assert rows["CAVu"][3] == "5.0 +- 0.0", rows["CAVu"]
    assert "| coop | | 1 runs not ok left out |" in t, t
    p = subprocess.run([tool, "x=%s" % os.path.join(w, "none"), "--md", md, "--plot", png],
                       capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "no results.sqlite" in p.stderr
    p = subprocess.run([tool, "x=%s:lc_strategy=align" % a, "--md", md, "--plot", png],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "no run ended ok" in p.stderr, p.stderr
print("lc-study checks passed")
