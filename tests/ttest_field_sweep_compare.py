"""tools/sweep-compare (issue 15) on two planted results databases: means over seeds, the
lowest minimum speed, summed collisions, runs not ok left out and counted, only the cells
both sweeps have, and exit 2 with one line for a folder without results."""
import os
import subprocess
import tempfile

import cp_ttest

src = os.environ["CP_SOURCE_DIR"]
tool = os.path.join(src, "tools", "sweep-compare")
COLS = ["run_id", "functionality", "cv_share", "status", "cav_platooning_utilization",
        "cav_accel_rms_mps2", "all_accel_rms_mps2", "all_fuel_l_per_100km",
        "all_min_speed_mps", "all_distance_m", "sim_time_s", "collisions"]


def db(d, rows):
    cp_ttest.write_runs(d, COLS, rows)


with tempfile.TemporaryDirectory() as w:
    a, b = os.path.join(w, "a"), os.path.join(w, "b")
    db(a, [("AV-0", "AV", 0.2, "ok", 0.0, 0.2, 0.4, 8.0, 3.0, 600.0, 60.0, 1),
           ("AV-1", "AV", 0.2, "ok", 0.0, 0.4, 0.6, 10.0, 1.5, 1200.0, 60.0, 2),
           ("AV-2", "AV", 0.2, "failed", 0.0, 9.0, 9.0, 99.0, 0.0, 0.0, 60.0, 50),
           ("CAV-0", "CAV", 0.4, "ok", 0.5, 0.1, 0.1, 5.0, 4.0, 600.0, 60.0, 0)])
    db(b, [("AV-0", "AV", 0.2, "ok", 0.0, 0.1, 0.2, 6.0, 9.0, 900.0, 60.0, 0)])
    p = subprocess.run([tool, a, b, "--labels", "jam,free"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    row = [l for l in p.stdout.splitlines() if l.startswith("| AV |")]
    assert len(row) == 1, p.stdout
    cells = [c.strip() for c in row[0].strip("|").split("|")]
    assert cells[2:] == ["0.0 / 0.0", "0.300 / 0.100", "0.500 / 0.200", "9.00 / 6.00",
                         "1.50 / 9.00", "15.00 / 15.00", "3 / 0"], cells
    assert "| CAV |" not in p.stdout  # only in one sweep
    assert "Runs not ok: jam 1, free 0." in p.stdout, p.stdout
    p = subprocess.run([tool, a, os.path.join(w, "none")], capture_output=True, text=True)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
print("sweep-compare: means, minima, sums, failed runs")
