#!/usr/bin/env bash
# The worked example of README "Your own scenario" (issue 18 items 1-2), run with the
# README's commands on the committed files:
# - configs/example_merge.ini maps the user's vTypes (car = draw, truck = THV, auto = CAVu):
#   in the FCD every `auto` is automated (ctrl ACC/CACC/CACCu) in every row, every truck is
#   HUMAN, a car is automated in all its rows or in none; summary.json counts the roles as
#   the FCD shows them (CAVu = the autos, CAV = the automated cars), each vehicle keeps its
#   own vType (no project type appears), and crossing from edge to edge is no lane change;
# - a misspelled mapped id is exit 2 naming the config file and line; a vehicle of an
#   unmapped vType, or of SUMO's DEFAULT_VEHTYPE (no type), stops the run with exit 2 when it
#   enters, naming it and its vType; nothing is left at --out; a vTypeDistribution's
#   members are mapped, its own id needs no entry;
# - a route vehicle of type="CAVu" (our type name, defined by the user) is driven as CAVu,
#   one of type="CHV" is a CHV that keeps the user's vType (the project's CHV_EXACT, which
#   the CHV rule switches to, is not loaded);
# - with [human] model = paper the user's trucks still merge (SUMO's lane changing kept);
#   cav.controller = sumo-cacc without the project's SUMO_CACC vType is exit 2.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ex="$CP_SOURCE_DIR/sumo_scenarios/example_merge"
cfg="$CP_SOURCE_DIR/configs/example_merge.ini"

# README: the network regenerates (tests/itest_net_regenerates.sh compares it), then the run
"$ex/build-net.sh" "$work/merge.net.xml"
"$CAVPLATOON" run "$cfg" --out "$work/run" >"$work/run.out"
grep -q "vehicles by role" "$work/run.out"

/usr/bin/python3 - "$work/run" <<'PY'
import collections, json, sys
import xml.etree.ElementTree as ET
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
ctrl = collections.defaultdict(set)
vtype = {}
for _, el in ET.iterparse(run + "/fcd.xml"):
    if el.tag == "vehicle":
        vid = el.get("id")
        # the departure step's row has no ctrl yet (the controller learns of a departure
        # after that step); every later row has one
        if el.get("ctrl") is None:
            assert vid not in vtype, (vid, "a row without ctrl after its first")
        else:
            ctrl[vid].add(el.get("ctrl"))
        vtype.setdefault(vid, set()).add(el.get("type"))
    elif el.tag == "timestep":
        el.clear()
auto = {"ACC", "CACC", "CACCu"}
kinds = collections.Counter()
for vid, modes in ctrl.items():
    (t,) = vtype[vid]  # one vType per vehicle: the user's, never switched
    assert t in ("car", "truck", "auto"), (vid, t)
    if t == "auto":
        assert modes <= auto, (vid, modes)
        kinds["CAVu"] += 1
    elif t == "truck":
        assert modes == {"HUMAN"}, (vid, modes)
        kinds["truck"] += 1
    else:
        assert modes <= auto or modes == {"HUMAN"}, (vid, modes)
        kinds["car_auto" if modes <= auto else "car_human"] += 1
r = s["vehicles_by_role"]
assert s["vtypes"] == {"car": "draw", "truck": "THV", "auto": "CAVu"}, s["vtypes"]
assert r["CAVu"] == kinds["CAVu"] > 0, (r, kinds)
assert r["CAV"] == kinds["car_auto"] > 0, (r, kinds)
assert r["THV"] + r["CHV"] == kinds["truck"] + kinds["car_human"], (r, kinds)
assert r["CHV"] > 0 and r["AV"] == 0 and r["CAVu-LC"] == 0, r
assert sum(r.values()) == s["vehicles"] == len(ctrl), (r, s["vehicles"], len(ctrl))
assert s["vehicles_by_kind"]["automated"] == r["CAV"] + r["CAVu"], s["vehicles_by_kind"]
by = s["metrics"]["by_role"]
assert by["CAVu"]["vehicles"] == r["CAVu"] and by["CAV"]["vehicles"] == r["CAV"], by
assert by["THV"]["platooning_utilization"] is None and by["AV"]["vehicles"] == 0, by
assert 0 < by["CAVu"]["platooning_utilization"] <= 1, by["CAVu"]
# vehicles.csv: one row per vehicle, its role as counted
import csv
rows = list(csv.DictReader(open(run + "/vehicles.csv")))
assert collections.Counter(row["role"] for row in rows) == collections.Counter(
    {k: v for k, v in r.items() if v}), rows[:3]
for row in rows:
    t = row["id"].split(".")[0]
    assert row["role"] == {"auto": "CAVu", "truck": "THV"}.get(t, row["role"]), row
    assert (row["role"] in ("CAV", "CAVu")) == (row["kind"] == "automated"), row
# the automated vehicles never change lanes here (CAV, CAVu): edge crossings do not count
assert s["lane_changes"]["total"] == 0, s["lane_changes"]
assert s["collisions"] == 0 and s["insertion_refused"] == 0, s
print("example_merge: roles", r, "FCD", dict(kinds))
PY

# [human] model = paper replaces the car-following of the user's humans only: they keep
# SUMO's lane changing, so the trucks starting in the lane that ends get past the merge
"$CAVPLATOON" run "$cfg" --set human.model=paper --set run.duration_s=40 \
    --out "$work/paper" >/dev/null
/usr/bin/python3 - "$work/paper" <<'PY'
import sys
import xml.etree.ElementTree as ET
last = {}
for _, el in ET.iterparse(sys.argv[1] + "/fcd.xml"):
    if el.tag == "vehicle" and el.get("id").startswith("truck."):
        last[el.get("id")] = el.get("lane")
# truck.0 departs at 0 s on up_0 and reaches the merge (600 m) at about 25 s
assert last["truck.0"].startswith(("mid_", "down_", ":")), last
print("model = paper: truck.0 got past the merge, on", last["truck.0"])
PY

expect_fail() { # name, expected stderr text, cavplatoon arguments...
    local name=$1 want=$2
    shift 2
    set +e
    "$CAVPLATOON" run "$@" --out "$work/$name" >"$work/$name.out" 2>"$work/$name.err"
    local rc=$?
    set -e
    [ "$rc" -eq 2 ] || { echo "$name: exit $rc, expected 2"; cat "$work/$name.err"; exit 1; }
    grep -qF -- "$want" "$work/$name.err" ||
        { echo "$name: stderr lacks: $want"; cat "$work/$name.err"; exit 1; }
    [ "$(wc -l <"$work/$name.err")" -eq 1 ] || { echo "$name: not one line"; exit 1; }
    [ ! -e "$work/$name" ] || { echo "$name: left $work/$name"; exit 1; }
    ls "$work" | grep -q "^$name\.partial" && { echo "$name: left a partial folder"; exit 1; }
    echo "$name: $(cat "$work/$name.err")"
}

# a misspelled vType id in [vtypes]: exit 2 at the config's line
sed -e "s|^sumo_cfg = .*|sumo_cfg = $ex/merge.sumocfg|" -e 's/^truck = THV/truk = THV/' \
    "$cfg" >"$work/typo.ini"
line=$(grep -n '^truk = THV' "$work/typo.ini" | cut -d: -f1)
expect_fail typo "$work/typo.ini:$line: [vtypes] truk = THV: the scenario has no vType 'truk'" \
    "$work/typo.ini"
# the same from --set: named as the override
expect_fail typo_set "--set [vtypes] bus = THV: the scenario has no vType 'bus'" "$cfg" \
    --set vtypes.bus=THV
# sumo-cacc needs the project's SUMO_CACC vType, which the user's scenario lacks
expect_fail sumocacc "cav.controller = sumo-cacc hands the automated vehicles to the project's vType SUMO_CACC" \
    "$cfg" --set cav.controller=sumo-cacc
# an unmapped vType of the scenario
grep -v '^truck = THV' "$work/typo.ini" | sed -e '/^truk/d' >"$work/unmapped.ini"
expect_fail unmapped "vehicle 'truck.0' (t = 0.0 s) has vType 'truck', which is not mapped in [vtypes] and not one of ours" \
    "$work/unmapped.ini"

# a vTypeDistribution: its vehicles enter with a member's vType; the members are mapped
cat >"$work/dist.rou.xml" <<'XML'
<routes>
    <vTypeDistribution id="mix">
        <vType id="carA" probability="0.5"/>
        <vType id="carB" probability="0.5"/>
    </vTypeDistribution>
    <route id="main" edges="up mid down"/>
    <flow id="f" type="mix" route="main" begin="0" end="20" vehsPerHour="1800" departLane="best"/>
</routes>
XML
# a vehicle without a type (SUMO's DEFAULT_VEHTYPE) fails when it enters, naming it
cat >"$work/notype.rou.xml" <<'XML'
<routes>
    <vType id="CAVu" length="5"/>
    <vType id="CHV" length="5"/>
    <route id="main" edges="up mid down"/>
    <vehicle id="ours" type="CAVu" route="main" depart="0" departLane="1"/>
    <vehicle id="chv" type="CHV" route="main" depart="2" departLane="1"/>
    <vehicle id="plain" route="main" depart="3" departLane="best"/>
</routes>
XML
cat >"$work/notype.sumocfg" <<XML
<configuration><input><net-file value="$ex/merge.net.xml"/>
<route-files value="$work/notype.rou.xml"/></input>
<processing><step-method.ballistic value="true"/><collision.action value="warn"/></processing>
<report><no-step-log value="true"/></report></configuration>
XML
printf '[run]\nduration_s = 60\n[scenario]\nsumo_cfg = %s\nlanes = 3\n[traffic]\nsource = routes\n' \
    "$work/notype.sumocfg" >"$work/notype.ini"
expect_fail notype "vehicle 'plain' (t = 3.0 s) has vType 'DEFAULT_VEHTYPE', which is not mapped" \
    "$work/notype.ini"

sed -e "s|notype.rou.xml|dist.rou.xml|" "$work/notype.sumocfg" >"$work/dist.sumocfg"
printf '[run]\nduration_s = 30\n[scenario]\nsumo_cfg = %s\nlanes = 3\n[traffic]\nsource = routes\n[vtypes]\ncarA = CAV\ncarB = THV\n' \
    "$work/dist.sumocfg" >"$work/dist.ini"
"$CAVPLATOON" run "$work/dist.ini" --out "$work/dist" >/dev/null
/usr/bin/python3 - "$work/dist" <<'PY'
import json, sys
import xml.etree.ElementTree as ET
run = sys.argv[1]
r = json.load(open(run + "/summary.json"))["vehicles_by_role"]
types = {}
for _, el in ET.iterparse(run + "/fcd.xml"):
    if el.tag == "vehicle" and el.get("ctrl") is not None:
        types.setdefault(el.get("type"), set()).add(el.get("ctrl"))
assert types["carA"] <= {"ACC", "CACC", "CACCu"} and types["carB"] == {"HUMAN"}, types
assert r["CAV"] > 0 and r["THV"] > 0 and r["CAV"] + r["THV"] == sum(r.values()), r
print("vTypeDistribution members mapped:", r)
PY

# our type name in the user's routes: driven as CAVu (DEFAULT_VEHTYPE mapped to THV)
"$CAVPLATOON" run "$work/notype.ini" --set vtypes.DEFAULT_VEHTYPE=THV --out "$work/ours" \
    >/dev/null
/usr/bin/python3 - "$work/ours" <<'PY'
import json, sys
import xml.etree.ElementTree as ET
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
modes = {}
for _, el in ET.iterparse(run + "/fcd.xml"):
    if el.tag == "vehicle" and el.get("ctrl") is not None:
        modes.setdefault(el.get("id"), set()).add(el.get("ctrl"))
assert modes["ours"] <= {"ACC", "CACC", "CACCu"}, modes
assert modes["plain"] == {"HUMAN"} and modes["chv"] == {"HUMAN"}, modes
r = s["vehicles_by_role"]
assert r["CAVu"] == 1 and r["THV"] == 1 and r["CHV"] == 1, r
print("type=\"CAVu\" in the user's routes: automated", sorted(modes["ours"]))
PY
