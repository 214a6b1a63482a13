#!/usr/bin/env bash
# SUMO integration, issue 11: faults in the middle of a run never crash it; each is recorded
# in summary.json and the exit status says what happened.
#   collision            recorded with its vehicles (collision_events), run complete, exit 0
#   teleport             SUMO teleports the colliders (--collision.action teleport): recorded
#   removal              a vehicle removed mid-run ([faults] remove_id): recorded, no crash
#   refused insertion    SUMO cannot insert a vehicle: counted in insertion_refused
#   SIGINT, SIGTERM      the run stops at the next tick: exit 3, folder kept, "interrupted"
#   abort                the run process dies (as SUMO's assertions abort): exit 1, one
#                        line, nothing left behind
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cfg="$CP_SOURCE_DIR/configs/platoon/string.ini"
hard="$CP_SOURCE_DIR/sumo_scenarios/platoon/profiles-hard"
py() { /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); $2" "$1"; }

# collision: 8 ACC vehicles behind a leader braking hard collide at the tail under the
# paper's pure law (acc.safety = none); the default safety layer avoids it (checked below)
"$CAVPLATOON" run "$cfg" --out "$work/coll" --set scenario.leader_profile_dir="$hard" \
    --set acc.safety=none >/dev/null
py "$work/coll/summary.json" '
assert s["status"] == "complete" and s["collisions"] > 0 and s["collision_pairs"] >= 1, s
e = s["collision_events"][0]
assert e["collider"].startswith("v") and e["victim"].startswith("v") and e["lane"], e
print("collision:", e)'

# teleport on collision
"$CAVPLATOON" run "$cfg" --out "$work/tele" --set scenario.leader_profile_dir="$hard" \
    --set acc.safety=none \
    --set "scenario.sumo_args=--collision.action teleport" >/dev/null
py "$work/tele/summary.json" '
assert s["status"] == "complete" and s["teleports"] >= 1, s
print("teleport:", s["teleport_events"][0])'

# the same hard braking with the default safety layer: no collision, the layer acted
"$CAVPLATOON" run "$cfg" --out "$work/safe" --set scenario.leader_profile_dir="$hard" >/dev/null
py "$work/safe/summary.json" '
assert s["status"] == "complete" and s["collisions"] == 0, s["collisions"]
assert s["safety"]["mode"] == "ca" and s["safety"]["activations"] > 0, s["safety"]
print("safety: 0 collisions,", s["safety"]["activations"], "activations")'

# a vehicle removed mid-run (here the leader of an automated vehicle: v000 leads v002)
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/rm" --set run.fcd=false \
    --set run.duration_s=60 --set faults.remove_id=v000 --set faults.remove_at_s=20 >/dev/null
py "$work/rm/summary.json" '
assert s["status"] == "complete" and s["removed_vehicles"] == [{"t_s": 20.0, "id": "v000"}], s
print("removal:", s["removed_vehicles"])'

# refused insertion: a stopped vehicle occupies the departure place of a second one. Both
# are of the user's own Krauss vType (SUMO 1.15's EIDM aborts on a stop under ballistic
# integration) mapped to THV, so SUMO drives them and keeps the stop (a vehicle of one of
# our automated type names, e.g. type="AV", is driven by our controller since [vtypes]).
cat >"$work/block.rou.xml" <<'XML'
<routes>
    <vType id="krauss" carFollowModel="Krauss"/>
    <route id="corridor" edges="main"/>
    <vehicle id="blocker" type="krauss" route="corridor" depart="0" departLane="0" departPos="100">
        <stop lane="main_0" endPos="105" duration="1000"/>
    </vehicle>
    <vehicle id="late" type="krauss" route="corridor" depart="1" departLane="0" departPos="100"/>
</routes>
XML
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/ins" --set run.fcd=false \
    --set run.duration_s=30 --set traffic.source=routes --set traffic.cav_share=0 \
    --set traffic.chv_share=0 --set "scenario.sumo_args=--route-files $work/block.rou.xml" \
    --set vtypes.krauss=THV >/dev/null
py "$work/ins/summary.json" '
assert s["status"] == "complete" and s["insertion_refused"] == 1 and s["vehicles"] == 1, s
print("refused insertion: insertion_refused =", s["insertion_refused"])'

# SIGINT and SIGTERM: stop cleanly, keep the folder marked interrupted, exit 3
for sig in INT TERM; do
    "$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/sig$sig" \
        --set run.duration_s=1200 >/dev/null 2>"$work/err$sig" &
    pid=$!
    sleep 3
    kill -s "$sig" "$pid"
    set +e
    wait "$pid"
    rc=$?
    set -e
    [ "$rc" -eq 3 ] || { echo "SIG$sig: exit $rc, expected 3"; cat "$work/err$sig"; exit 1; }
    [ "$(wc -l <"$work/err$sig")" -eq 1 ] || { cat "$work/err$sig"; exit 1; }
    py "$work/sig$sig/summary.json" '
assert s["status"] == "interrupted" and 0 < s["sim_time_s"] < 1200, s
print("interrupted:", s["status"], s["sim_time_s"])'
    tail -1 "$work/sig$sig/fcd.xml" | grep -q "</fcd-export>"
done

# the run process dies: one line, exit 1, no folder
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/abrt" \
    --set run.duration_s=1200 >/dev/null 2>"$work/errABRT" &
pid=$!
sleep 3
kill -s ABRT "$(pgrep -P "$pid" | head -1)"
set +e
wait "$pid"
rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "abort: exit $rc, expected 1"; cat "$work/errABRT"; exit 1; }
[ "$(wc -l <"$work/errABRT")" -eq 1 ] && grep -q "died of signal 6" "$work/errABRT"
if ls -d "$work"/abrt* >/dev/null 2>&1; then echo "abort: output left"; exit 1; fi
echo "abort: $(cat "$work/errABRT")"
echo "fault checks passed"
