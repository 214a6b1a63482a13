#!/usr/bin/env bash
# The step loop's fast snapshot (issue 17 item 2: the shim's own vehicle list, lane keys,
# positions on demand, acceleration from the speeds) against the plain way (getIDList and
# one libsumo getter per value, as before): with CP_SHIM_CHECK=1 the shim reads every
# snapshot both ways and fails the run at the first difference, and the run's outputs
# (FCD body, summary without wall time, CSVs) must equal those of the same run without the
# check. Scenarios: the default corridor with 20 % automated and 20 % connected, the
# lane-change manoeuvre (getLeader path, lc.duration_s = 3), the US-101 site (route-file
# traffic: entries, exits, ramps, several edges) and stop-and-go without the safety layer
# and with collision.action teleport (collisions, teleporting vehicles off the lanes).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
body() { sed -n '/^<fcd-export/,$p' "$1/fcd.xml"; }
nowall() { grep -v '"wall_time_s"' "$1/summary.json"; }
check() { # check NAME CONFIG SET...
    local name=$1 cfg=$2
    shift 2
    local sets=()
    for s in "$@"; do sets+=(--set "$s"); done
    CP_SHIM_CHECK=1 "$CAVPLATOON" run "$CP_SOURCE_DIR/$cfg" --out "$work/$name-check" \
        --set run.fcd=true "${sets[@]}" >/dev/null 2>"$work/$name-check.err" ||
        { echo "$name: the checked run failed:"; cat "$work/$name-check.err"; exit 1; }
    "$CAVPLATOON" run "$CP_SOURCE_DIR/$cfg" --out "$work/$name" --set run.fcd=true \
        "${sets[@]}" >/dev/null 2>"$work/$name.err" ||
        { echo "$name: run failed:"; cat "$work/$name.err"; exit 1; }
    local a="$work/$name-check" b="$work/$name"
    [ "$(body "$a" | wc -l)" -gt 1000 ] || { echo "$name: FCD too short"; exit 1; }
    cmp <(body "$a") <(body "$b") || { echo "$name: FCD bodies differ"; exit 1; }
    cmp <(nowall "$a") <(nowall "$b") || { echo "$name: summaries differ"; exit 1; }
    for csv in "$a"/*.csv; do
        cmp "$csv" "$b/$(basename "$csv")" || { echo "$name: $(basename "$csv") differs"; exit 1; }
    done
    if [ "$name" = teleport ]; then
        grep -q '"collisions": [1-9]' "$a/summary.json" ||
            { echo "teleport: no collision (nothing teleported): the scenario tests nothing"; exit 1; }
    fi
    echo "$name: fast and plain snapshots equal every tick, outputs identical" \
        "($(body "$a" | wc -l) FCD lines)"
    rm -rf "$a" "$b"
}
check default configs/default.ini run.duration_s=60 traffic.cav_share=0.2 traffic.chv_share=0.2
check lc-manoeuvre configs/default.ini run.duration_s=60 lc.duration_s=3
check site configs/us101_site.ini run.duration_s=90
check teleport configs/stopgo/stopgo.ini run.duration_s=120 acc.safety=none \
    "scenario.sumo_args=--collision.action teleport"
echo "shim check: every scenario equal"
