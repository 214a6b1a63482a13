#!/usr/bin/env bash
# SUMO integration: the corridor for 3 simulated minutes with 30 % ACC vehicles.
# Checks: zero collisions; every automated vehicle carries ctrl=ACC in the FCD; the speeds
# SUMO applied (FCD) equal the powertrain's (the run's --trace), every vehicle, every step.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/run" --trace \
    --set run.duration_s=180 --set traffic.cav_share=0.3 --set traffic.chv_share=0.1 \
    --set traffic.seed=11 --set cav.functionality=AV >"$work/stdout"
/usr/bin/python3 - "$work/run" <<'PY'
import json, re, sys
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
assert s["status"] == "complete", s
assert s["collisions"] == 0, s["collisions"]
assert s["insertion_refused"] == 0, s
assert s["vehicles_by_kind"]["automated"] == 30, s["vehicles_by_kind"]
assert abs(s["sim_time_s"] - 180.0) < 1e-6, s["sim_time_s"]
assert s["speed_tracking_max_error_mps"] < 1e-9, s["speed_tracking_max_error_mps"]

# powertrain speeds by (time, id) from the trace
pt = {}
with open(run + "/trace_automated.csv") as f:
    assert f.readline().strip() == "t_s,id,ctrl,u_mps2,a_mps2,v_mps"
    for line in f:
        t, vid, ctrl, u, a, v = line.rstrip("\n").split(",")
        pt[(round(float(t), 1), vid)] = float(v)
assert len(pt) > 30 * 1700, len(pt)

veh = re.compile(r'<vehicle id="([^"]+)"[^>]*? type="([^"]+)" speed="([^"]+)"[^>]*>')
ctrl = re.compile(r' ctrl="([^"]+)"')
t = None
auto_ids, with_ctrl, compared, worst = set(), set(), 0, 0.0
with open(run + "/fcd.xml") as f:
    for line in f:
        line = line.strip()
        if line.startswith("<timestep"):
            t = round(float(re.search(r'time="([^"]+)"', line).group(1)), 1)
        elif line.startswith("<vehicle"):
            m = veh.match(line)
            assert m, line
            vid, vtype, speed = m.group(1), m.group(2), float(m.group(3))
            if vtype == "AV":
                auto_ids.add(vid)
                if (t, vid) in pt:
                    worst = max(worst, abs(speed - pt[(t, vid)]))
                    compared += 1
                c = ctrl.search(line)
                if c:  # SUMO shows a parameter from the step after it is set
                    assert c.group(1) == "ACC", (t, vid, c.group(1))
                    with_ctrl.add(vid)
assert len(auto_ids) == 30, len(auto_ids)
assert with_ctrl == auto_ids, auto_ids - with_ctrl
assert compared > 30 * 1700, compared
# FCD is written with 6 decimals: agreement to rounding
assert worst <= 5e-7 + 1e-9, worst
print("corridor: %d automated, %d speed samples compared, max |v_fcd - v_pt| = %.2g m/s"
      % (len(auto_ids), compared, worst))
PY
