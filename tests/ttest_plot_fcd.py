"""ttest_plot_fcd: the FCD reader tools/cp_fcd.py and tools/plot-fcd (issue 9).

1. A hand-written three-step FCD (values chosen here): every column, the mode back-fill of
   the first step (SUMO writes parameters from the next step), the "@id" type suffix, an
   extra parameter, the lane change, and the gaps x_{i-1} - L_{i-1} - x_i worked out by
   hand (MODELS.md section 0, L = 5 m). The same file with one element's attributes in
   another order and two elements on one line must give the same columns through the
   general path (the fast path must refuse that chunk).
2. A real 30 s run: the fast reader against xml.etree.ElementTree.iterparse on every row
   (time, id, type, lane, pos, speed, acceleration, ctrl_id), and against the general path.
3. tools/plot-fcd on that run writes one time-space PNG per lane and the default vehicle
   figures; --vehicles writes the chosen one; an unknown id exits 2; a folder without
   fcd.xml exits 1. On the hand-written run the lane change marks both lanes' figures.
"""

import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import cp_ttest
from cp_ttest import BUILD, CLI, SRC, check

WORK = os.path.join(BUILD, "ttest_plot_fcd")
import cp_fcd  # noqa: E402


def near(a, b, tol=1e-9):
    if isinstance(b, float) and math.isnan(b):
        return math.isnan(a)
    return abs(a - b) <= tol


HEAD = '<?xml version="1.0" encoding="UTF-8"?>\n<!-- hand-written -->\n<fcd-export>\n'


def veh(i, x, typ, v, lane, a, params=""):
    return ('        <vehicle id="%s" x="%s" y="0.000000" angle="90.000000" type="%s" '
            'speed="%s" pos="%s" lane="%s" slope="0.000000" acceleration="%s"%s/>\n'
            % (i, x, typ, v, x, lane, a, params))


def synthetic(weird):
    s = HEAD + '    <timestep time="0.00">\n'
    s += veh("lead0", "100.000000", "LEAD", "20.000000", "main_0", "0.000000")
    s += veh("a1", "80.000000", "AV", "19.000000", "main_0", "0.500000")
    s += veh("c1", "60.000000", "CAVu-LC", "18.000000", "main_0", "-0.250000")
    s += veh("h1", "90.000000", "THV@h1", "21.000000", "main_1", "0.000000")
    s += '    </timestep>\n    <timestep time="0.10">\n'
    s += veh("lead0", "102.000000", "LEAD", "20.000000", "main_0", "0.000000",
             ' ctrl="LEAD" ctrl_id="4"')
    s += veh("a1", "81.900000", "AV", "19.050000", "main_0", "0.500000",
             ' ctrl="ACC" ctrl_id="0"')
    s += veh("c1", "61.800000", "CAVu-LC", "17.975000", "main_0", "-0.250000",
             ' ctrl="CACCu" ctrl_id="2" svis_front="connected"')
    s += veh("h1", "92.100000", "THV@h1", "21.000000", "main_1", "0.000000",
             ' ctrl="HUMAN" ctrl_id="3"')
    s += '    </timestep>\n    <timestep time="0.20">\n'
    s += veh("lead0", "104.000000", "LEAD", "20.000000", "main_0", "0.000000",
             ' ctrl="LEAD" ctrl_id="4"')
    if weird:
        # Attributes in another order, and two elements on one line.
        s += ('        <vehicle lane="main_0" id="a1" pos="83.800000" speed="19.100000" '
              'type="AV" x="83.800000" acceleration="0.400000" ctrl_id="0" ctrl="ACC"/>'
              '<vehicle id="c1" x="63.000000" y="0" angle="90" type="CAVu-LC" '
              'speed="18.000000" pos="63.000000" lane="main_1" slope="0" '
              'acceleration="0.100000" ctrl="ACC" ctrl_id="0" svis_front="unknown"/>\n')
    else:
        s += veh("a1", "83.800000", "AV", "19.100000", "main_0", "0.400000",
                 ' ctrl="ACC" ctrl_id="0"')
        s += veh("c1", "63.000000", "CAVu-LC", "18.000000", "main_1", "0.100000",
                 ' ctrl="ACC" ctrl_id="0" svis_front="unknown"')
    s += veh("h1", "92.000000", "THV@h1", "21.000000", "main_1", "0.000000",
             ' ctrl="HUMAN" ctrl_id="3"')
    s += '    </timestep>\n</fcd-export>\n'
    return s


# Expected rows (t, id) -> (pos, v, a, lane index, ctrl_id, gap); gaps by hand with L = 5 m.
NAN = float("nan")
EXPECT = {
    (0.0, "lead0"): (100.0, 20.0, 0.0, 0, 4, NAN),
    (0.0, "a1"): (80.0, 19.0, 0.5, 0, 0, 100 - 5 - 80.0),
    (0.0, "c1"): (60.0, 18.0, -0.25, 0, 2, 80 - 5 - 60.0),
    (0.0, "h1"): (90.0, 21.0, 0.0, 1, 3, NAN),
    (0.1, "lead0"): (102.0, 20.0, 0.0, 0, 4, NAN),
    (0.1, "a1"): (81.9, 19.05, 0.5, 0, 0, 102 - 5 - 81.9),
    (0.1, "c1"): (61.8, 17.975, -0.25, 0, 2, 81.9 - 5 - 61.8),
    (0.1, "h1"): (92.1, 21.0, 0.0, 1, 3, NAN),
    (0.2, "lead0"): (104.0, 20.0, 0.0, 0, 4, NAN),
    (0.2, "a1"): (83.8, 19.1, 0.4, 0, 0, 104 - 5 - 83.8),
    (0.2, "c1"): (63.0, 18.0, 0.1, 1, 0, 92 - 5 - 63.0),
    (0.2, "h1"): (92.0, 21.0, 0.0, 1, 3, NAN),
}
EXPECT_TYPES = {"lead0": "LEAD", "a1": "AV", "c1": "CAVu-LC", "h1": "THV"}
EXPECT_SVIS = {(0.1, "c1"): "connected", (0.2, "c1"): "unknown"}


def check_synthetic(f, label):
    check(len(f) == len(EXPECT), "%s: %d rows (expected %d)" % (label, len(f), len(EXPECT)))
    gap = f.gap_m()
    svis = f.params.get("svis_front")
    check(svis is not None, "%s: the svis_front parameter is read" % label)
    for r in range(len(f)):
        key = (round(float(f.t_s[r]), 3), f.ids[f.vid[r]])
        e = EXPECT.get(key)
        if e is None:
            check(False, "%s: unexpected row %s" % (label, key))
            continue
        got = (f.pos_m[r], f.v_mps[r], f.a_mps2[r], int(f.lane[r]), int(f.ctrl_id[r]),
               gap[r])
        ok = all(near(g, x, 1e-9) for g, x in zip(got, e))
        check(ok, "%s: row %s = %s (expected %s)" % (label, key, got, e))
        if svis is not None:
            want = EXPECT_SVIS.get(key, "")
            check(svis[r].decode() == want, "%s: svis_front %s = %r" % (label, key, want))
    check({f.ids[k]: f.types[k] for k in range(len(f.ids))} == EXPECT_TYPES,
          "%s: base types without the @id suffix" % label)


def read_reference(path):
    """[(t, id, type, lane, pos, speed, accel, ctrl_id)] in file order, by iterparse."""
    rows, t = [], None
    for ev, el in ET.iterparse(path, events=("start", "end")):
        if ev == "start" and el.tag == "timestep":
            t = float(el.get("time"))
        elif ev == "end" and el.tag == "vehicle":
            rows.append((t, el.get("id"), el.get("type").split("@")[0], el.get("lane"),
                         float(el.get("pos")), float(el.get("speed")),
                         float(el.get("acceleration")), int(el.get("ctrl_id", "-1"))))
            el.clear()
    return rows


def rows_of(f):
    lanes = f.lane_ids
    return [(float(f.t_s[r]), f.ids[f.vid[r]], f.row_type[r], lanes[f.lane_code[r]],
             float(f.pos_m[r]), float(f.v_mps[r]), float(f.a_mps2[r]), int(f.ctrl_id[r]))
            for r in range(len(f))]


def plot(args):
    return cp_ttest.run([sys.executable, os.path.join(SRC, "tools", "plot-fcd")] + args,
                        timeout=120)


def is_png(path, min_bytes):
    return (os.path.isfile(path) and os.path.getsize(path) >= min_bytes
            and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n")


def main():
    cp_ttest.fresh_dir(os.path.basename(WORK))
    # 1. Hand-written FCD.
    for weird in (False, True):
        d = os.path.join(WORK, "synthetic_weird" if weird else "synthetic")
        os.makedirs(d)
        with open(os.path.join(d, "fcd.xml"), "w") as fh:
            fh.write(synthetic(weird))
        fast = cp_fcd.load_run(d)
        check(fast.fallback_chunks == (1 if weird else 0),
              "%s: fast path %s" % (os.path.basename(d),
                                    "refused the odd chunk" if weird else "used"))
        check_synthetic(fast, os.path.basename(d))
        check_synthetic(cp_fcd.load_run(d, force_general=True),
                        os.path.basename(d) + " (general path)")
    syn = os.path.join(WORK, "synthetic")
    r = plot([syn, "--out", os.path.join(syn, "plots"), "--vehicles", "c1"])
    check(r.returncode == 0, "plot-fcd on the hand-written run exits 0 (%s)" % r.stderr[-300:])
    for name in ("ts_main_0.png", "ts_main_1.png", "veh_c1.png"):
        check(is_png(os.path.join(syn, "plots", name), 5000), "wrote %s" % name)

    # 2. A real run against ElementTree.
    run_dir = os.path.join(WORK, "run")
    r = subprocess.run([CLI, "run", os.path.join(SRC, "configs", "default.ini"),
                        "--set", "run.duration_s=30", "--out", run_dir],
                       text=True, capture_output=True, timeout=120)
    check(r.returncode == 0, "a 30 s run completes (%s)" % r.stderr[-300:])
    if r.returncode != 0:
        return 1
    fcd = os.path.join(run_dir, "fcd.xml")
    ref = read_reference(fcd)
    fast = cp_fcd.Fcd(fcd)
    check(fast.fallback_chunks == 0, "the real FCD is read by the fast path")
    got = rows_of(fast)
    # The reader keeps time order; inside a step, compare as sets keyed by id.
    key = lambda row: (row[0], row[1])  # noqa: E731
    check(len(got) == len(ref), "%d rows read (ElementTree %d)" % (len(got), len(ref)))
    mism = [(a, b) for a, b in zip(sorted(got, key=key), sorted(ref, key=key)) if a != b]
    check(not mism, "every row equals ElementTree's (%d differ%s)"
          % (len(mism), ": %s" % (mism[:2],) if mism else ""))
    gen = rows_of(cp_fcd.Fcd(fcd, force_general=True))
    check(sorted(gen, key=key) == sorted(got, key=key), "the general path gives the same rows")
    check(len(set(r[1] for r in ref)) == 105, "105 vehicles in the run")

    # 3. plot-fcd on the real run.
    out = os.path.join(WORK, "plots")
    r = plot([run_dir, "--out", out])
    print(r.stdout, r.stderr)
    check(r.returncode == 0, "plot-fcd exits 0")
    for lane in range(5):
        check(is_png(os.path.join(out, "ts_main_%d.png" % lane), 20000),
              "time-space figure of main_%d" % lane)
    veh_pngs = sorted(p for p in os.listdir(out) if p.startswith("veh_"))
    types = {row[1]: row[2] for row in ref}
    check(len(veh_pngs) == 3 and all(types[p[4:-4]] in cp_fcd.AUTOMATED_TYPES
                                     for p in veh_pngs),
          "three default figures of automated vehicles: %s" % veh_pngs)
    r = plot([run_dir, "--out", out, "--vehicles", "v000"])
    check(r.returncode == 0 and is_png(os.path.join(out, "veh_v000.png"), 20000),
          "--vehicles v000 writes veh_v000.png")
    r = plot([run_dir, "--out", out, "--vehicles", "nosuch"])
    check(r.returncode == 2 and "nosuch" in r.stderr, "an unknown vehicle exits 2")
    empty = os.path.join(WORK, "empty")
    os.makedirs(empty)
    r = plot([empty])
    check(r.returncode == 1 and "fcd.xml" in r.stderr, "a folder without fcd.xml exits 1")
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
