#!/usr/bin/env bash
# SUMO integration, issue 5 (configs/lanechange/join.ini, two lanes of the corridor):
# - open: a CAVu-LC behind a human, a connected leader ahead in the left lane: the ego
#   changes lanes once SVIS has identified both, and CACC engages at once (the verdict on
#   the adjacent leader carries over), within the identification time;
# - blocked: the connected vehicle starts alongside the ego (its target gap is occupied):
#   the ego stays in its lane until the gap ahead has opened, then changes and engages CACC.
# - issue 16: lc_blocked.csv names why each tick's change did not happen (one row per run
#   of ticks with the same criterion), its totals are summary.json's lane_changes.blocked;
#   with perfect identification the blocked run is held by the gap, then changes.
# No collisions; the FCD shows the change (lane) and the mode.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cfg="$CP_SOURCE_DIR/configs/lanechange/join.ini"
"$CAVPLATOON" run "$cfg" --out "$work/open" --trace >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/blocked" --trace --set traffic.pattern=T.AC >/dev/null
# the same with instant identification: the occupied gap, not SVIS, holds the change
"$CAVPLATOON" run "$cfg" --out "$work/perfect" --set traffic.pattern=T.AC \
    --set svis.mode=perfect >/dev/null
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
    # svis_events.csv names vehicles by their SUMO ids, as the FCD does
    gap_at_change = pos[(t_lc, target)] - 5.0 - pos[(t_lc, "v002")]
    print("%s: left leader identified at %.1f s, lane change at %.1f s, CACC from %.1f s, "
          "gap to the new leader %.1f m" % (name, t_id, t_lc, t_cacc, gap_at_change))
    assert gap_at_change > 10.0, gap_at_change
    return t_id, t_lc, t_cacc, pos

t_id, t_lc, t_cacc, _ = analyse("open", "lead1")
assert t_lc - t_id <= 0.3, (t_id, t_lc)          # changes as soon as the verdict is in
assert t_cacc - t_lc <= 0.3, (t_lc, t_cacc)      # and CACC engages at once
assert t_cacc <= 2 * 3.4 + 0.5, t_cacc           # within the identification time

b_id, b_lc, b_cacc, pos = analyse("blocked", "v003")
gap0 = pos[(0.0, "v003")] - 5.0 - pos[(0.0, "v002")]
assert gap0 < 0.0, gap0                           # the target gap was occupied at first
assert b_lc > t_lc, (b_lc, t_lc)                  # so the ego waited
assert b_cacc - b_lc <= 0.3, (b_lc, b_cacc)

# issue 16: why the change waited (lc_blocked.csv, one row per event) and the totals
def blocked(name):
    d = "%s/%s" % (w, name)
    rows = list(csv.DictReader(open(d + "/lc_blocked.csv")))
    tot = json.load(open(d + "/summary.json"))["lane_changes"]["blocked"]
    for crit, b in tot.items():
        mine = [r for r in rows if r["criterion"] == crit]
        assert len(mine) == b["events"], (name, crit, len(mine), b)
        assert abs(sum(float(r["duration_s"]) for r in mine) - b["s"]) < 1e-6, (name, crit)
    for r in rows:
        assert r["vehicle"] == "v002" and r["side"] == "left", r  # lane 0: no right lane
        assert float(r["t_end_s"]) - float(r["t_start_s"]) >= float(r["duration_s"]) - 1e-9
    return rows, tot

rows, tot = blocked("open")
assert tot["requested"]["events"] == 1, tot
assert [r["criterion"] for r in rows][-1] == "requested", rows
assert tot["gap"]["s"] == 0 and tot["safety"]["s"] == 0, tot  # the gap was free
rows, tot = blocked("blocked")
assert tot["requested"]["events"] == 1, tot
assert rows[0]["criterion"] == "unidentified", rows
rows, tot = blocked("perfect")
assert tot["requested"]["events"] == 1 and tot["unidentified"]["s"] == 0, tot
# identified at once: first the connected vehicle alongside (no positive gap behind the
# ego: what it has against what MOBIL's safety needs), then a change once it is ahead
first = rows[0]
assert first["criterion"] == "gap" and first["new_follower"] == "v003", first
assert float(first["gap_follow_m"]) <= 0 < float(first["need_follow_m"]), first
assert float(first["best_margin_m"]) < 0, first
assert rows[-1]["criterion"] == "requested" and rows[-1]["target"] == "v003", rows
assert float(rows[-1]["t_start_s"]) >= float(first["t_end_s"]), rows
print("perfect-SVIS blocked run: " + ", ".join("%s %.1f s" % (k, v["s"]) for k, v in tot.items() if v["s"]))
PY
echo "lane-change checks passed"
