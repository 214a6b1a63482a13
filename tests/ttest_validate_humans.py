"""ttest_validate_humans: tools/validate-humans and `cavplatoon follow` (issue 6 item 3).

Checks, on a small subset so it stays well under 90 s on two cores:
  - the tool on 5 real NGSIM pairs and 2 delays, both models: the JSON has the keys "eidm",
    "paper", "paper_errors_off", "best_delay_s" in that order, one entry per delay, one per
    pair, and every RMSE is finite and positive; the best delay is one of those swept; the
    PNG is written;
  - `cavplatoon follow` at equilibrium: a leader at a constant 15 m/s and a follower at the
    IDM equilibrium gap s_e = (s0 + T v) / sqrt(1 - (v / v_d)^4) (Table III values, written
    out here) keeps its speed and gap, and the gap column is x_leader - L - x_follower;
  - delay recovery: a synthetic "measured" follower made by `cavplatoon follow --errors off
    --delay-s 0.9` behind 5 real leaders is fitted by the tool (paper model, errors off)
    with near-zero RMSE at 0.9 s and clearly larger RMSE at 0.5 s and 1.3 s, and 0.9 s is
    its best delay;
  - bad input (a missing column, a non-numeric value) gives exit status 2 and one line
    "file:line: why" on stderr, from the tool and from `cavplatoon follow` alike.
"""

import json
import math
import os
import sys
import tempfile

import cp_ttest
from cp_ttest import CLI, SRC, check, run

TOOL = os.path.join(SRC, "tools", "validate-humans")
PAIRS = os.path.join(SRC, "sumo_scenarios", "us101", "data", "ngsim_pairs.csv")
HEADER = "pair_id,t_s,x_leader_m,v_leader_mps,leader_length_m,x_follower_m,v_follower_mps"


def first_pairs(n):
    """The header and the rows of the first n pairs of the real file, as text lines."""
    out = []
    seen = []
    with open(PAIRS) as f:
        header = f.readline().rstrip("\n")
        for line in f:
            pid = line.split(",", 1)[0]
            if pid not in seen:
                if len(seen) == n:
                    break
                seen.append(pid)
            out.append(line.rstrip("\n"))
    return header, out


def read_csv(text):
    lines = text.strip().splitlines()
    cols = lines[0].split(",")
    return [dict(zip(cols, ln.split(","))) for ln in lines[1:]]


def positive_finite(x):
    return isinstance(x, float) and math.isfinite(x) and x > 0


def test_structure(work):
    out = os.path.join(work, "real")
    r = run([sys.executable, TOOL, PAIRS, "--max-pairs", "5", "--delay-s", "0.5", "0.9",
             "--out", out, "--plot", "2"])
    check(r.returncode == 0, "tool on 5 real pairs exits 0 (%d: %s)"
          % (r.returncode, r.stderr.strip()[-300:]))
    if r.returncode != 0:
        return
    res = json.loads(r.stdout)
    check(list(res) == ["eidm", "paper", "paper_errors_off", "best_delay_s"],
          "top-level keys in order: %s" % list(res))
    for model in ("eidm", "paper", "paper_errors_off"):
        entry = res.get(model, {})
        check(list(entry) == ["0.5", "0.9"], "%s has one entry per delay" % model)
        for d, e in entry.items():
            check(list(e)[:3] == ["spacing_rmse_m", "speed_rmse_mps", "pairs"],
                  "%s %s keys %s" % (model, d, list(e)))
            check(positive_finite(e["spacing_rmse_m"])
                  and positive_finite(e["speed_rmse_mps"]),
                  "%s %s overall RMSEs finite and positive (%r, %r)"
                  % (model, d, e["spacing_rmse_m"], e["speed_rmse_mps"]))
            check(len(e["pairs"]) == 5, "%s %s has 5 pairs" % (model, d))
            ok = all(positive_finite(p["spacing_rmse_m"])
                     and positive_finite(p["speed_rmse_mps"]) for p in e["pairs"].values())
            check(ok, "%s %s per-pair RMSEs finite and positive" % (model, d))
            # the pooled RMSE lies between the smallest and largest per-pair RMSE
            per = [p["spacing_rmse_m"] for p in e["pairs"].values()]
            check(min(per) - 1e-9 <= e["spacing_rmse_m"] <= max(per) + 1e-9,
                  "%s %s pooled spacing RMSE within the per-pair range" % (model, d))
    check(all(res["best_delay_s"].get(m) in (0.5, 0.9)
              for m in ("eidm", "paper", "paper_errors_off")),
          "best delays are swept delays: %s" % res["best_delay_s"])
    png = os.path.join(out, "pairs.png")
    check(os.path.isfile(png) and os.path.getsize(png) > 10000, "PNG written: " + png)
    saved = json.load(open(os.path.join(out, "validate-humans.json")))
    check(saved == res, "validate-humans.json equals stdout")


def test_equilibrium(work):
    v, t_h, s0, v_d = 15.0, 1.5, 2.0, 25.0   # paper Table III, T = mean of U[1, 2]
    s_e = (s0 + t_h * v) / math.sqrt(1.0 - (v / v_d) ** 4)
    length = 4.5
    path = os.path.join(work, "equilibrium.csv")
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for k in range(300):
            xl = 100.0 + v * 0.1 * k
            f.write("7,%.1f,%.6f,%.4f,%.3f,%.6f,%.4f\n"
                    % (0.1 * k, xl, v, length, 100.0 - length - s_e if k == 0 else 0.0, v))
    r = run([CLI, "follow", "--pairs", path, "--delay-s", "0.9", "--errors", "off"])
    check(r.returncode == 0, "follow at equilibrium exits 0 (%s)" % r.stderr.strip())
    if r.returncode != 0:
        return
    rows = read_csv(r.stdout)
    check(len(rows) == 300, "one output row per input row")
    dv = max(abs(float(x["v_follower_mps"]) - v) for x in rows)
    dgap = max(abs(float(x["gap_m"]) - s_e) for x in rows)
    check(dv < 1e-6 and dgap < 1e-5, "equilibrium kept: |dv| %.2g m/s, |dgap| %.2g m"
          % (dv, dgap))
    gap_ok = all(abs(float(x["gap_m"]) - (100.0 + v * float(x["t_s"]) - length
                                          - float(x["x_follower_m"]))) < 1e-5 for x in rows)
    check(gap_ok, "gap column = x_leader - leader_length - x_follower")


def test_delay_recovery(work):
    header, lines = first_pairs(5)
    real = os.path.join(work, "real5.csv")
    with open(real, "w") as f:
        f.write(header + "\n" + "\n".join(lines) + "\n")
    r = run([CLI, "follow", "--pairs", real, "--delay-s", "0.9", "--errors", "off"])
    check(r.returncode == 0, "follow on 5 real pairs exits 0 (%s)" % r.stderr.strip())
    if r.returncode != 0:
        return
    sim = read_csv(r.stdout)
    check(len(sim) == len(lines), "follow gives one row per input row")
    cols = header.split(",")
    ix, iv = cols.index("x_follower_m"), cols.index("v_follower_mps")
    synth = os.path.join(work, "synthetic.csv")
    with open(synth, "w") as f:
        f.write(header + "\n")
        for line, s in zip(lines, sim):
            fields = line.split(",")
            fields[ix] = s["x_follower_m"]
            fields[iv] = s["v_follower_mps"]
            f.write(",".join(fields) + "\n")
    r = run([sys.executable, TOOL, synth, "--model", "paper", "--delay-s", "0.5", "0.9",
             "1.3"])
    check(r.returncode == 0, "tool on the synthetic pairs exits 0 (%s)" % r.stderr.strip())
    if r.returncode != 0:
        return
    res = json.loads(r.stdout)
    check(list(res) == ["paper", "paper_errors_off", "best_delay_s"],
          "--model paper keys %s" % list(res))
    off = res["paper_errors_off"]
    at = off["0.9"]
    print("synthetic, errors off: spacing RMSE 0.5 s %.4g, 0.9 s %.4g, 1.3 s %.4g m"
          % (off["0.5"]["spacing_rmse_m"], at["spacing_rmse_m"],
             off["1.3"]["spacing_rmse_m"]))
    # the synthetic follower was written with 6 decimals, so the replay can only differ by
    # rounding of its initial state
    check(at["spacing_rmse_m"] < 1e-3 and at["speed_rmse_mps"] < 1e-3,
          "true delay 0.9 s recovered with near-zero RMSE (%.3g m, %.3g m/s)"
          % (at["spacing_rmse_m"], at["speed_rmse_mps"]))
    for d in ("0.5", "1.3"):
        worse = off[d]["spacing_rmse_m"]
        check(worse > 0.05 and worse > 100 * at["spacing_rmse_m"],
              "delay %s s fits clearly worse (%.3g m)" % (d, off[d]["spacing_rmse_m"]))
    check(res["best_delay_s"]["paper_errors_off"] == 0.9,
          "best delay (errors off) is the true 0.9 s: %s" % res["best_delay_s"])


def expect_one_error(r, path, line, what):
    err = r.stderr.strip().splitlines()
    check(r.returncode == 2, "%s: exit 2 (got %d)" % (what, r.returncode))
    check(len(err) == 1 and ("%s:%d:" % (path, line)) in err[0],
          "%s: one line naming %s:%d (%s)" % (what, path, line, err))


def test_bad_input(work):
    header, lines = first_pairs(1)
    missing = os.path.join(work, "missing.csv")
    with open(missing, "w") as f:
        cols = header.split(",")
        keep = [i for i, c in enumerate(cols) if c != "v_leader_mps"]
        f.write(",".join(cols[i] for i in keep) + "\n")
        for ln in lines[:20]:
            fields = ln.split(",")
            f.write(",".join(fields[i] for i in keep) + "\n")
    nonnum = os.path.join(work, "nonnumeric.csv")
    with open(nonnum, "w") as f:
        f.write(header + "\n")
        for k, ln in enumerate(lines[:20]):
            fields = ln.split(",")
            if k == 6:
                fields[header.split(",").index("x_follower_m")] = "12.x"
            f.write(",".join(fields) + "\n")
    cases = ((missing, 1, "missing column"), (nonnum, 8, "non-numeric value"))
    for path, line, what in cases:
        expect_one_error(run([sys.executable, TOOL, path, "--model", "paper"]), path, line,
                         "tool, " + what)
        expect_one_error(run([CLI, "follow", "--pairs", path, "--delay-s", "0.9"]), path,
                         line, "follow, " + what)
    r = run([CLI, "follow", "--pairs", PAIRS, "--delay-s", "0.95"])
    check(r.returncode == 2 and "0.95" in r.stderr, "follow rejects a delay of 0.95 s")


def main():
    with tempfile.TemporaryDirectory(prefix="ttest_validate_humans-") as work:
        test_structure(work)
        test_equilibrium(work)
        test_delay_recovery(work)
        test_bad_input(work)
    sys.exit(cp_ttest.summary("validate-humans checks passed"))


if __name__ == "__main__":
    main()
