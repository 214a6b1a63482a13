"""ttest_validate_acc: tools/validate-acc and `cavplatoon acc-replay` (issue 20).

Checks, in a few seconds:
  - the tool on one real OpenACC file (dynamic_part7, 6 vehicles, setting S) with the
    paper's ACC: the JSON has "overall" with finite positive spacing and speed RMSE, one
    follower entry per follower with finite RMSEs, the platoon with its perturbation (a
    minimum and a range per position, measured and simulated, finite gains); table.md and
    platoons.png are written; the same call twice gives byte-identical JSON;
  - --fit on two real files (dynamic_part7, dynamic_part21: both S, so one fits and one
    tests) writes PARAMS.json whose setting S beats the paper's on its fitting RMSE, and
    --params PARAMS.json reads it back (the pooled spacing RMSE of the fitting file with
    the fitted values is below the paper's);
  - bad input: a text file that is not OpenACC, a .gz cut short, a missing file and a bad
    option give exit status 2 and one line on stderr (file:line for the files), and no
    output folder is left behind.
"""

import json
import math
import os
import sys
import tempfile

import cp_ttest
from cp_ttest import SRC, check, run

TOOL = os.path.join(SRC, "tools", "validate-acc")
DATA = os.path.join(SRC, "data", "openacc-zalazone")
P7 = os.path.join(DATA, "dynamic_part7.csv.gz")
P21 = os.path.join(DATA, "dynamic_part21.csv.gz")


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def main():
    with tempfile.TemporaryDirectory(prefix="ttest_validate_acc.") as tmp:
        out = os.path.join(tmp, "va")
        r = run([sys.executable, TOOL, P7, "--model", "paper", "--plot", "1", "--out", out])
        check(r.returncode == 0, "validate-acc on dynamic_part7 exits 0 (%s)" % r.stderr.strip())
        res = json.loads(r.stdout) if r.returncode == 0 else {}
        o = res.get("overall", {})
        check(finite(o.get("spacing_rmse_m")) and o["spacing_rmse_m"] > 0
              and finite(o.get("speed_rmse_mps")) and o["speed_rmse_mps"] > 0,
              "overall spacing and speed RMSE finite and positive: %s" % o)
        files = res.get("files", [])
        check(len(files) == 1 and files[0]["setting"] == "S"
              and len(files[0]["vehicles"]) == 6, "one file, setting S, 6 vehicles")
        fol = files[0]["followers"] if files else []
        check(len(fol) == 5 and [p["position"] for p in fol] == [2, 3, 4, 5, 6],
              "one entry per follower, positions 2-6")
        check(all(finite(p.get("spacing_rmse_m")) and finite(p.get("speed_rmse_mps"))
                  and p["samples"] > 500 for p in fol), "every follower's RMSE finite")
        pl = files[0]["platoon"] if files else {}
        pe = pl.get("perturbation", {})
        check(pl.get("followers") == 5 and finite(pl.get("spacing_rmse_m")),
              "the platoon from the leader alone covers the 5 followers")
        for kind in ("measured", "simulated"):
            s = pe.get(kind, {})
            check(len(s.get("v_min_mps", [])) == 6 and len(s.get("v_range_mps", [])) == 6
                  and all(finite(x) for x in s["v_min_mps"] + s["v_range_mps"])
                  and finite(s.get("gain_per_car")),
                  "%s perturbation: a minimum and a range per position, a gain" % kind)
        check(abs(pe.get("measured", {}).get("v_min_mps", [0])[0] - 4.36) < 0.01,
              "the leader's recorded minimum speed 4.36 m/s (data README: part7)")
        check(finite(res.get("paper_peak_gain")) and abs(res["paper_peak_gain"] - 1.139) < 2e-3,
              "the paper's peak gain 1.139 (README, stability tool)")
        check(os.path.isfile(os.path.join(out, "table.md"))
              and os.path.getsize(os.path.join(out, "platoons.png")) > 10000,
              "table.md and platoons.png written")
        r2 = run([sys.executable, TOOL, P7])
        check(r2.returncode == 0 and r2.stdout == r.stdout, "the same call gives the same JSON")

        params = os.path.join(tmp, "params.json")
        r = run([sys.executable, TOOL, P21, P7, "--fit", "--out", params])
        check(r.returncode == 0 and os.path.isfile(params),
              "--fit writes PARAMS.json (%s)" % r.stderr.strip())
        fit = json.load(open(params)) if os.path.isfile(params) else {}
        s = fit.get("settings", {}).get("S", {})
        check(s.get("fit_files") == ["dynamic_part7.csv.gz"]
              and s.get("test_files") == ["dynamic_part21.csv.gz"],
              "alternate split in name order: part7 fits, part21 tests")
        check(all(finite(s.get(k)) for k in ("kp_per_s2", "kd_per_s", "th_s", "tau_s", "td_s",
                                             "test_spacing_rmse_paper_m",
                                             "test_spacing_rmse_setting_fit_m")),
              "fitted values and test RMSEs finite")
        check(finite(s.get("fit_spacing_rmse_m")) and
              s["fit_spacing_rmse_m"] < s["fit_spacing_rmse_paper_m"],
              "the fit beats the paper's on its fitting file: %s < %s" % (
                  s.get("fit_spacing_rmse_m"), s.get("fit_spacing_rmse_paper_m")))
        r = run([sys.executable, TOOL, P7, "--params", params])
        res2 = json.loads(r.stdout) if r.returncode == 0 else {}
        check(r.returncode == 0 and res2.get("model") == "params"
              and res2["overall"]["spacing_rmse_m"] < o.get("spacing_rmse_m", 0),
              "--params reads it back, lower RMSE on the fitting file than the paper's")

        bad = os.path.join(tmp, "bad.csv")
        with open(bad, "w") as f:
            f.write("Date,8,10,2019\nVehicle_order,A,B,\nNumber_of_vehicles,2\nACC,1\n"
                    "Distance_setting,S\nTime,Speed1,Speed2,IVS1\n0.0,1,1,5\n0.1,1,1\n")
        cut = os.path.join(tmp, "cut.csv.gz")
        with open(P7, "rb") as f, open(cut, "wb") as g:
            g.write(f.read()[:50000])
        for args, needle in (([bad], "bad.csv:8:"), ([cut], "cut.csv.gz:"),
                             ([os.path.join(tmp, "none.csv")], "none.csv"),
                             ([P7, "--bogus"], "")):
            outd = os.path.join(tmp, "out-bad")
            r = run([sys.executable, TOOL] + args + ["--out", outd])
            lines = r.stderr.strip().splitlines()
            check(r.returncode == 2 and len(lines) == 1 and needle in lines[0]
                  and not os.path.exists(outd),
                  "bad input %s: exit 2, one line, nothing written (%d: %s)" % (
                      os.path.basename(args[-1]), r.returncode, r.stderr.strip()))
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
