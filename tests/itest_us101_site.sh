#!/usr/bin/env bash
# The US-101 site (sumo_scenarios/us101_site/, configs/us101_site.ini), issue 7 item 4:
# - the committed demand is what tools/ngsim-site-demand makes from the raw NGSIM rows;
# - SUMO alone runs the demand to the end: every complete NGSIM vehicle departs and
#   arrives (tripinfo), none collides;
# - cavplatoon runs configs/us101_site.ini ([traffic] source = routes): it completes with
#   zero collisions, summary.json "vehicles" equals the number of complete NGSIM records in
#   the raw file (counted here from the .gz: rows = Total_Frames, consecutive frames), some
#   vehicles were automated, and the FCD shows the on-ramp, the auxiliary lane and the
#   off-ramp in use.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
site="$CP_SOURCE_DIR/sumo_scenarios/us101_site"
raw="$CP_SOURCE_DIR/sumo_scenarios/us101/data/ngsim/trajectories-0750am-first65535rows.csv.gz"

/usr/bin/python3 "$CP_SOURCE_DIR/tools/ngsim-site-demand" --check ||
    { echo "demand.rou.xml is stale: run tools/ngsim-site-demand"; exit 1; }

sumo -c "$site/site.sumocfg" --seed 1 --end 1000 --tripinfo-output "$work/trip.xml" \
    --collision-output "$work/coll.xml" --no-warnings true >"$work/sumo.out" 2>&1 ||
    { echo "sumo failed"; cat "$work/sumo.out"; exit 1; }

"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/us101_site.ini" --out "$work/run" >/dev/null

/usr/bin/python3 - "$work" "$raw" "$site/demand.rou.xml" <<'PY'
import collections, csv, gzip, json, re, sys
work, raw, demand = sys.argv[1:]

# complete NGSIM records, counted from the raw rows
frames = collections.defaultdict(list)
total = {}
with gzip.open(raw, "rt", newline="") as f:
    for row in csv.DictReader(f):
        vid = int(row["Vehicle_ID"])
        frames[vid].append(int(row["Frame_ID"]))
        total[vid] = int(row["Total_Frames"])
complete = set()
for vid, fr in frames.items():
    fr.sort()
    if len(fr) == total[vid] and fr[-1] - fr[0] == len(fr) - 1:
        complete.add(vid)
n = len(complete)
assert n > 0
ids = set(re.findall(r'<vehicle id="ngsim(\d+)"', open(demand).read()))
assert {int(i) for i in ids} == complete, "demand ids differ from the complete records"

# SUMO alone
arrived = set(re.findall(r'<tripinfo id="([^"]+)"', open(work + "/trip.xml").read()))
assert len(arrived) == n, ("sumo alone: arrived", len(arrived), "of", n)
coll = re.findall(r"<collision ", open(work + "/coll.xml").read())
assert not coll, ("sumo alone: collisions", len(coll))

# cavplatoon
s = json.load(open(work + "/run/summary.json"))
assert s["status"] == "complete", s["status"]
assert s["collisions"] == 0, s["collisions"]
assert s["vehicles"] == n, (s["vehicles"], n)
assert s["vehicles_by_kind"]["automated"] > 0, s["vehicles_by_kind"]
lanes = collections.Counter()
for line in open(work + "/run/fcd.xml"):
    m = re.search(r' lane="([^"]+)"', line)
    if m:
        lanes[m.group(1)] += 1
for lane in ("on_0", "aux_0", "off_0"):
    assert lanes[lane] > 0, (lane, "never used", dict(lanes))
print("site: %d complete NGSIM vehicles; sumo alone: %d arrived, 0 collisions; "
      "cavplatoon: vehicles %d, by kind %s, collisions 0; FCD samples on_0 %d, aux_0 %d, "
      "off_0 %d" % (n, len(arrived), s["vehicles"], s["vehicles_by_kind"], lanes["on_0"],
                    lanes["aux_0"], lanes["off_0"]))
PY
