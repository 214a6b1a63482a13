"""Tool test of tools/ngsim-extract: units, lane filtering, pairs, --check, bad input.

Expected values are derived here from the raw NGSIM file itself (read independently with
gzip/csv), not copied from the tool's output: feet converted to metres, the lanes a
vehicle's rows report, the Preceding column, the record's start and end positions.
"""
import collections
import csv
import gzip
import os
import shutil
import sys
import tempfile

import cp_ttest
from cp_ttest import PY, SRC, check

TOOL = os.path.join(SRC, "tools", "ngsim-extract")
DATA = os.path.join(SRC, "sumo_scenarios", "us101", "data")
RAW = os.path.join(DATA, "ngsim", "trajectories-0750am-first65535rows.csv.gz")
FT = 0.3048


def close(err):
    """Smoothed positions follow the raw ones (ft -> m): median |error| under 0.3 m and 90 %
    of the samples within 1 m. NGSIM positions carry about a foot of noise and some glitches
    (vehicle 59 stalls for 1 s and then jumps 7 m in 0.3 s), which smoothing must not
    follow."""
    a = sorted(abs(e) for e in err)
    return a[len(a) // 2] < 0.3 and a[int(0.90 * (len(a) - 1))] < 1.0


def run(*args):
    return cp_ttest.run([PY, TOOL] + list(args), timeout=120)


def raw_vehicles():
    rows = collections.defaultdict(list)
    with gzip.open(RAW, "rt", newline="") as f:
        r = csv.DictReader(f)
        for row in r:
            rows[int(row["Vehicle_ID"])].append(row)
    for v in rows.values():
        v.sort(key=lambda x: int(x["Frame_ID"]))
    return rows


def read_csv(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        return header, list(r)


def main():
    raw = raw_vehicles()

    # --check: the committed files are what the tool makes from the committed raw file
    p = run("--check")
    check(p.returncode == 0, "--check passes on the committed files (%d: %s)"
          % (p.returncode, p.stderr.strip()))

    header, rows = read_csv(os.path.join(DATA, "ngsim_lane_vehicles.csv"))
    check(header == ["vehicle_id", "ngsim_lane", "t_s", "y_m", "v_mps", "a_mps2",
                     "length_m"], "lane-vehicles header")
    out = collections.defaultdict(list)
    for row in rows:
        out[int(row[0])].append(row)

    # lane filtering, derived from the raw rows
    complete = {vid: v for vid, v in raw.items()
                if len(v) == int(v[0]["Total_Frames"])
                and all(int(b["Frame_ID"]) - int(a["Frame_ID"]) == 1 for a, b in zip(v, v[1:]))}
    check(len(complete) == 148, "148 complete vehicles in the raw file (README)")
    check(233 in raw and 233 not in complete, "vehicle 233 is cut off in the raw file")
    check(233 not in out, "the incomplete vehicle 233 is excluded")
    keep = {vid for vid, v in complete.items()
            if len({r["Lane_ID"] for r in v}) == 1 and v[0]["Lane_ID"] in "12345"}
    check(set(out) == keep, "exactly the complete one-mainline-lane vehicles are kept")
    changers = [vid for vid, v in complete.items() if len({r["Lane_ID"] for r in v}) > 1]
    check(len(changers) > 0 and not any(vid in out for vid in changers),
          "lane-changing vehicles (e.g. %s) are excluded" % changers[:3])
    ramp = [vid for vid, v in complete.items() if {r["Lane_ID"] for r in v} <= {"6", "7", "8"}]
    check(not any(vid in out for vid in ramp), "auxiliary/ramp-only vehicles are excluded")
    per_lane = collections.Counter(int(complete[vid][0]["Lane_ID"]) for vid in keep)
    check([per_lane[i] for i in range(1, 6)] == [24, 23, 16, 18, 17],
          "usable vehicles per NGSIM lane 1..5: %s" % [per_lane[i] for i in range(1, 6)])

    # units and values of a few vehicles, by hand from the raw rows
    for vid in sorted(keep)[:5] + [sorted(keep)[-1]]:
        rv, ov = complete[vid], out[vid]
        check(len(ov) == len(rv), "vehicle %d: one row per frame" % vid)
        check(all(int(r[1]) == int(rv[0]["Lane_ID"]) for r in ov),
              "vehicle %d: its NGSIM lane" % vid)
        check(all(r[2] == "%.1f" % (0.1 * k) for k, r in enumerate(ov)),
              "vehicle %d: t_s = 0.0, 0.1, ... from its first frame" % vid)
        length = "%.3f" % (float(rv[0]["v_Length"]) * FT)
        check(all(r[6] == length for r in ov),
              "vehicle %d: length %s ft -> %s m" % (vid, rv[0]["v_Length"], length))
        y_raw = [float(r["Local_Y"]) * FT for r in rv]
        y_out = [float(r[3]) for r in ov]
        err = [a - b for a, b in zip(y_out, y_raw)]
        check(close(err), "vehicle %d: smoothed y follows Local_Y * 0.3048" % vid)
        check(abs(sum(err) / len(err)) < 0.05, "vehicle %d: smoothing is unbiased" % vid)
        # mean speed = distance / time from the raw end positions (ft -> m)
        mean_raw = (y_raw[-1] - y_raw[0]) / (0.1 * (len(y_raw) - 1))
        v_out = [float(r[4]) for r in ov]
        mean_out = sum(v_out[:-1]) / (len(v_out) - 1)
        check(abs(mean_out - mean_raw) < 0.15,
              "vehicle %d: mean speed %.3f m/s vs raw %.3f m/s" % (vid, mean_out, mean_raw))
        check(min(v_out) >= 0.0, "vehicle %d: no negative speed" % vid)
        # raw v_Vel in ft/s, converted, agrees on average (it is noisy sample by sample)
        vel = sum(float(r["v_Vel"]) for r in rv) * FT / len(rv)
        check(abs(vel - sum(v_out) / len(v_out)) < 0.5,
              "vehicle %d: mean v_Vel * 0.3048 = %.2f m/s" % (vid, vel))

    # pairs: the exact columns; each pair checked against the raw Preceding and Lane_ID
    header, prow = read_csv(os.path.join(DATA, "ngsim_pairs.csv"))
    check(header == ["pair_id", "t_s", "x_leader_m", "v_leader_mps", "leader_length_m",
                     "x_follower_m", "v_follower_mps"], "pairs header, exactly")
    _, index = read_csv(os.path.join(DATA, "ngsim_pairs_index.csv"))
    check(len(index) > 10, "more than 10 leader-follower pairs (%d)" % len(index))
    by_pair = collections.defaultdict(list)
    for r in prow:
        by_pair[int(r[0])].append(r)
    for pid, lid, fid, lane, first, n in ([int(x) for x in r] for r in index):
        frames = range(first, first + n)
        fr = {int(r["Frame_ID"]): r for r in raw[fid]}
        lr = {int(r["Frame_ID"]): r for r in raw[lid]}
        ok = all(k in fr and k in lr and int(fr[k]["Preceding"]) == lid
                 and fr[k]["Lane_ID"] == lr[k]["Lane_ID"] == str(lane) for k in frames)
        check(ok, "pair %d: follower %d has Preceding %d in lane %d over the overlap"
              % (pid, fid, lid, lane))
        check(first == max(min(fr), min(lr)) and first + n - 1 == min(max(fr), max(lr)),
              "pair %d: the whole overlap" % pid)
        check((n - 1) * 0.1 >= 20.0 - 1e-9, "pair %d: at least 20 s" % pid)
        rows_p = by_pair[pid]
        check(len(rows_p) == n and rows_p[0][1] == "0.0", "pair %d: 10 Hz rows from 0" % pid)
        check(rows_p[0][4] == "%.3f" % (float(lr[first]["v_Length"]) * FT),
              "pair %d: leader length in m" % pid)
        el = [float(r[2]) - float(lr[first + k]["Local_Y"]) * FT for k, r in enumerate(rows_p)]
        ef = [float(r[5]) - float(fr[first + k]["Local_Y"]) * FT for k, r in enumerate(rows_p)]
        check(close(el) and close(ef), "pair %d: positions are Local_Y in m" % pid)
        check(all(float(r[2]) > float(r[5]) for r in rows_p), "pair %d: leader ahead" % pid)

    tmp = tempfile.mkdtemp(prefix="ttest-ngsim-")
    try:
        # regenerating gives the same bytes; --check notices a changed byte
        p = run("--out", tmp)
        check(p.returncode == 0, "extraction into a folder")
        for name in ("ngsim_lane_vehicles.csv", "ngsim_pairs.csv", "ngsim_pairs_index.csv"):
            with open(os.path.join(tmp, name), "rb") as f1, \
                    open(os.path.join(DATA, name), "rb") as f2:
                check(f1.read() == f2.read(), "%s regenerates byte for byte" % name)
        path = os.path.join(tmp, "ngsim_pairs.csv")
        with open(path, "r+b") as f:
            f.seek(200)
            c = f.read(1)
            f.seek(200)
            f.write(b"7" if c != b"7" else b"8")
        p = run("--check", "--out", tmp)
        check(p.returncode == 1 and "ngsim_pairs.csv" in p.stderr,
              "--check exits 1 and names the changed file (%d)" % p.returncode)

        # bad input: one line naming file:line, exit 2
        p = run("--raw", os.path.join(tmp, "missing.csv.gz"), "--out", tmp)
        check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
              and "missing.csv.gz" in p.stderr, "a missing raw file: exit 2, one line")
        with gzip.open(RAW, "rt", newline="") as f:
            head = [next(f) for _ in range(3)]
        bad = os.path.join(tmp, "bad.csv")
        fields = head[2].rstrip("\n").split(",")
        fields[5] = "12x.5"
        with open(bad, "w") as f:
            f.write(head[0] + head[1] + ",".join(fields) + "\n")
        p = run("--raw", bad, "--out", tmp)
        check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
              and (bad + ":3:") in p.stderr and "Local_Y" in p.stderr,
              "a malformed row: exit 2, one line naming file:3 (%s)" % p.stderr.strip())
        with open(bad, "w") as f:
            f.write(head[0] + head[1] + ",".join(fields[:10]) + "\n")
        p = run("--raw", bad, "--out", tmp)
        check(p.returncode == 2 and (bad + ":3:") in p.stderr, "a short row: exit 2")

        # a vehicle rolling backwards: its speed is clipped to 0, never negative
        back = os.path.join(tmp, "back.csv")
        n = 80
        with open(back, "w") as f:
            f.write(head[0])
            for k in range(n):
                f.write("900,%d,%d,0,10.0,%.3f,0,0,15.0,6.0,2,0.0,0.0,3,0,0,0.0,0.0\n"
                        % (100 + k, n, 500.0 - 0.5 * k))
        p = run("--raw", back, "--out", tmp)
        check(p.returncode == 0, "extraction of the hand-made file (%s)" % p.stderr.strip())
        _, rows = read_csv(os.path.join(tmp, "ngsim_lane_vehicles.csv"))
        check(len(rows) == n and all(float(r[4]) == 0.0 for r in rows),
              "backwards motion (-1.524 m/s) is clipped to 0 m/s")
        check(rows[0][6] == "4.572", "15 ft = 4.572 m")
        check(abs(float(rows[0][3]) - 500.0 * FT) < 1e-3 and
              abs(float(rows[-1][3]) - (500.0 - 0.5 * (n - 1)) * FT) < 1e-3,
              "a straight line is smoothed onto itself (ft -> m)")
    finally:
        shutil.rmtree(tmp)

    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
