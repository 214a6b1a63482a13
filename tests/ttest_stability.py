#!/usr/bin/python3
"""Tool test of `cavplatoon stability [--set ...] [--plot FILE.png]`.

Checks the JSON layout (exact keys, in order), the spec 1.3 / 2.2 design properties of the
printed numbers, that --plot writes the CSV next to the PNG and a real PNG, that the CSV
agrees with the JSON peaks, that --set reaches the analysis, and that a bad --set is a
usage error (exit 2).
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

CLI = os.environ["CAVPLATOON"]
CASES = ["acc", "cacc", "acc_behind_human", "caccu_behind_human"]
FIELDS = ["peak_gain", "peak_rad_s", "max_unsafe_spacing_error_m"]


def run(*args):
    return subprocess.run([CLI, "stability", *args], capture_output=True, text=True,
                          timeout=60)


def check(cond, msg):
    if not cond:
        sys.stderr.write("FAIL: %s\n" % msg)
        sys.exit(1)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        png = os.path.join(tmp, "gains.png")
        r = run("--plot", png)
        check(r.returncode == 0, "exit status %d: %s" % (r.returncode, r.stderr))
        pairs = json.loads(r.stdout, object_pairs_hook=lambda kv: kv)
        check([k for k, _ in pairs] == CASES, "top-level keys %s" % [k for k, _ in pairs])
        for name, obj in pairs:
            check([k for k, _ in obj] == FIELDS, "%s keys %s" % (name, obj))
        j = json.loads(r.stdout)
        check(j["acc"]["peak_gain"] > 1.0,
              "ACC peak %g should exceed 1" % j["acc"]["peak_gain"])
        check(j["cacc"]["peak_gain"] <= 1.0 + 1e-6, "CACC peak %g" % j["cacc"]["peak_gain"])
        check(j["caccu_behind_human"]["peak_gain"] < j["acc_behind_human"]["peak_gain"],
              "CACCu behind human should amplify less than ACC behind human")
        e_cacc = j["cacc"]["max_unsafe_spacing_error_m"]
        check(e_cacc < j["acc"]["max_unsafe_spacing_error_m"],
              "CACC unsafe spacing error should be below ACC's")
        for name in CASES:
            check(0.01 <= j[name]["peak_rad_s"] <= 10.0, "%s peak frequency" % name)

        csv_path = os.path.join(tmp, "gains.csv")
        check(os.path.exists(csv_path), "CSV next to the PNG")
        with open(png, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", "PNG signature")
        with open(csv_path, newline="") as f:
            rows = list(csv.DictReader(f))
        check(len(rows) == 2000, "CSV rows %d" % len(rows))
        check(abs(float(rows[0]["w_rad_s"]) - 0.01) < 1e-12, "first frequency")
        check(abs(float(rows[-1]["w_rad_s"]) - 10.0) < 1e-6, "last frequency")
        for name in CASES:
            grid_max = max(float(row[name]) for row in rows)
            peak = j[name]["peak_gain"]
            # the JSON peak is refined between grid points, so it may only be a bit higher
            check(grid_max <= peak + 1e-9 and peak - grid_max < 1e-4,
                  "%s: CSV max %g vs JSON peak %g" % (name, grid_max, peak))

    r = run("--set", "acc.th_s=3.0")
    check(r.returncode == 0, "--set run: %s" % r.stderr)
    j3 = json.loads(r.stdout)
    check(j3["acc"]["peak_gain"] <= 1.0 + 1e-6,
          "ACC at T_h = 3 s should not amplify (peak %g)" % j3["acc"]["peak_gain"])

    r = run("--set", "caccu.alpha_per_s=-1")
    check(r.returncode == 2, "bad --set exit status %d" % r.returncode)
    check("alpha_per_s" in r.stderr, "bad --set message: %s" % r.stderr)
    print("ttest_stability: ok")


if __name__ == "__main__":
    main()
