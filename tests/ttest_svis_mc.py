#!/usr/bin/python3
"""ttest_svis_mc.py: `cavplatoon svis-mc` against the exact law of the SVIS counters.

The true target passes each test independently with p = (1 - alpha1)(1 - alpha2) (the
normalising deviations equal the noise std, spec 3.2). Its counters are a Markov chain on
(streak, failures): a pass moves the streak up, a miss resets it and adds a failure; n passes
in a row identify, k failures eliminate. The chain is solved here by dynamic programming,
independently of the C code, for the identified share, and the mean and quantiles of the
number of tests to identify (x 0.1 s for the front, x 0.2 s for the second predecessor).
The Monte Carlo must agree within 5 standard errors. The parallel impostor must never be
identified, and the unconnected predecessor must always end UNCONNECTED.
"""
import json
import math
import os
import subprocess
import sys

CLI = os.environ["CAVPLATOON"]
TRIALS = 20000
ALPHA1, ALPHA2, N, K = 0.011, 0.0049, 34, 6


def chain(p, n, k, eps=1e-15):
    """Returns (P(identified), {tests: probability of identifying at that test})."""
    mass = {(0, 0): 1.0}
    at = {}
    t = 0
    while sum(mass.values()) > eps:
        t += 1
        nxt = {}
        for (m, f), w in mass.items():
            if m + 1 == n:
                at[t] = at.get(t, 0.0) + w * p
            else:
                nxt[(m + 1, f)] = nxt.get((m + 1, f), 0.0) + w * p
            if f + 1 < k:
                nxt[(0, f + 1)] = nxt.get((0, f + 1), 0.0) + w * (1 - p)
        mass = nxt
    return sum(at.values()), at


def quantile(at, total, q):
    """Smallest t with P(T <= t | identified) >= q."""
    acc = 0.0
    for t in sorted(at):
        acc += at[t] / total
        if acc >= q - 1e-12:
            return t
    return max(at)


def run(*args):
    r = subprocess.run([CLI, "svis-mc", *args], capture_output=True, text=True, timeout=80)
    return r.returncode, r.stdout, r.stderr


def main():
    failures = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            failures.append(what)

    rc, out, err = run("--trials", str(TRIALS), "--seed", "11")
    check(rc == 0, f"svis-mc exits 0 (stderr: {err.strip()})")
    res = json.loads(out)
    keys = list(res.keys())[:5]
    check(keys == ["front", "second", "misidentification_rate", "unusability_rate",
                   "impostor_identified"], f"key order {keys}")

    p = (1 - ALPHA1) * (1 - ALPHA2)
    share, at = chain(p, N, K)
    mean_t = sum(t * w for t, w in at.items()) / share
    var_t = sum(t * t * w for t, w in at.items()) / share - mean_t ** 2
    print(f"exact: p = {p:.6f}, identified share {share:.6f}, mean tests {mean_t:.4f}, "
          f"sd {math.sqrt(var_t):.4f}, median {quantile(at, share, 0.5)}, "
          f"p90 {quantile(at, share, 0.9)}")
    se_share = math.sqrt(share * (1 - share) / TRIALS)
    for role, period in (("front", 0.1), ("second", 0.2)):
        r = res[role]
        se_mean = period * math.sqrt(var_t / (TRIALS * share))
        check(abs(r["identified_share"] - share) <= 5 * se_share + 1e-12,
              f"{role} identified share {r['identified_share']} vs exact {share:.5f}")
        check(abs(r["mean_s"] - period * mean_t) <= 5 * se_mean,
              f"{role} mean {r['mean_s']:.4f} s vs exact {period * mean_t:.4f} s")
        check(abs(r["median_s"] - period * quantile(at, share, 0.5)) < 1e-9,
              f"{role} median {r['median_s']} s")
        # the sample p90 may sit on either side of a step of the discrete law
        lo = period * quantile(at, share, 0.9 - 0.01)
        hi = period * quantile(at, share, 0.9 + 0.01)
        check(lo - 1e-9 <= r["p90_s"] <= hi + 1e-9,
              f"{role} p90 {r['p90_s']} s in [{lo:.2f}, {hi:.2f}]")
    ur = 1 - share
    se_ur = math.sqrt(ur * (1 - ur) / (2 * TRIALS))
    check(abs(res["unusability_rate"] - ur) <= 5 * se_ur,
          f"unusability {res['unusability_rate']} vs exact {ur:.5f}")
    check(res["impostor_identified"] == 0, "the parallel impostor is never identified")
    check(res["misidentification_rate"] == 0.0, "no misidentification")
    check(res["unconnected"]["unconnected_share"] == 1.0,
          "the unconnected predecessor always ends UNCONNECTED")
    check(res["unconnected"]["mean_s"] >= 0.6 - 1e-9,
          "UNCONNECTED takes at least k = 6 tests")

    rc2, out2, _ = run("--trials", str(TRIALS), "--seed", "11", "--threads", "2")
    check(rc2 == 0 and out2 == out, "same output with --threads 2")
    rc3, out3, _ = run("--trials", str(TRIALS), "--seed", "12")
    check(rc3 == 0 and out3 != out, "another seed gives other draws")

    rc, out, _ = run("--trials", "100", "--seed", "1", "--set", "svis.mode=perfect")
    r = json.loads(out) if rc == 0 else {}
    check(rc == 0 and r["front"]["mean_s"] == 0.0 and r["front"]["identified_share"] == 1.0
          and r["unusability_rate"] == 0.0, "perfect mode: instant and error-free")

    rc, _, err = run("--seed", "1")
    check(rc == 2 and "--trials" in err, "missing --trials is a usage error")
    rc, _, err = run("--trials", "10", "--seed", "1", "--set", "svis.n_match=0")
    check(rc == 2 and "n_match" in err, f"n_match = 0 is rejected ({err.strip()})")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
