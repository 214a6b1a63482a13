#!/usr/bin/env bash
# SUMO integration, issue 5 (configs/lanechange/join.ini, two lanes of the corridor):
# - open: a CAVu-LC behind a human, a connected leader ahead in the left lane: the ego
#   changes lanes once SVIS has identified both, and CACC engages at once (the verdict on
#   the adjacent leader carries over), within the identification time;
# - blocked: the connected vehicle starts alongside the ego (its target gap is occupied):
#   the ego stays in its lane until the gap ahead has opened, then changes and engages CACC.
# No collisions; the FCD shows the change (lane) and the mode.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cfg="$CP_SOURCE_DIR/configs/lanechange/join.ini"
"$CAVPLATOON" run "$cfg" --out "$work/open" --trace >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/blocked" --trace --set traffic.pattern=T.AC >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import csv, json, re, sys
w = sys.argv[1]

def analyse(name, target):
    d = "%s/%s" % (w, name)
    s = json.load(open(d + "/summary.json"))
    assert s["collisions"] == 0, (name, s["collisions"])
    assert s["lane_changes"]["total"] == 1, (name, s["lane_changes"])
    ev = [r for r in csv.DictReader(open(d + "/svis_events.csv"))
          if r["role"] == "left" and r["verdict"] == "connected" and r["target"] == target]
    assert ev, (name, "left leader never identified")
    t_id = float(ev[0]["t_s"])
    # lane and gap of the ego (v002) per FCD time step
    lanes, pos, t = {}, {}, None
    for line in open(d + "/fcd.xml"):
        m = re.search(r'<timestep time="([^"]+)"', line)
        if m:
            t = round(float(m.group(1)), 1)
            continue
        m = re.search(r'id="([^"]+)".*? pos="([^"]+)" lane="([^"]+)"', line)
        if m:
            pos[(t, m.group(1))] = float(m.group(2))
            if m.group(1) == "v002":
                lanes[t] = m.group(3)
                assert 'ctrl="' in line or t == 0.0
    times = sorted(lanes)
    t_lc = next(x for x in times if lanes[x] == "main_1")
    assert all(lanes[x] == "main_1" for x in times if x >= t_lc), name
    modes = [(round(float(r["t_s"]), 1), r["ctrl"]) for r in
             csv.DictReader(open(d + "/trace_automated.csv")) if r["id"] == "v002"]
    t_cacc = next(x for x, m in modes if m == "CACC")
    assert t_cacc >= t_lc, (name, t_cacc, t_lc)
    tid = {"1": "lead1", "5": "v003"}[target]
    gap_at_change = pos[(t_lc, tid)] - 5.0 - pos[(t_lc, "v002")]
    print("%s: left leader identified at %.1f s, lane change at %.1f s, CACC from %.1f s, "
          "gap to the new leader %.1f m" % (name, t_id, t_lc, t_cacc, gap_at_change))
    assert gap_at_change > 10.0, gap_at_change
    return t_id, t_lc, t_cacc, pos

t_id, t_lc, t_cacc, _ = analyse("open", "1")
assert t_lc - t_id <= 0.3, (t_id, t_lc)          # changes as soon as the verdict is in
assert t_cacc - t_lc <= 0.3, (t_lc, t_cacc)      # and CACC engages at once
assert t_cacc <= 2 * 3.4 + 0.5, t_cacc           # within the identification time

b_id, b_lc, b_cacc, pos = analyse("blocked", "5")
gap0 = pos[(0.0, "v003")] - 5.0 - pos[(0.0, "v002")]
assert gap0 < 0.0, gap0                           # the target gap was occupied at first
assert b_lc > t_lc, (b_lc, t_lc)                  # so the ego waited
assert b_cacc - b_lc <= 0.3, (b_lc, b_cacc)
PY
echo "lane-change checks passed"
