#!/usr/bin/env bash
# SUMO integration, issue 5: on the corridor at a low penetration (10 % connected: 5 %
# CAVu-LC, 5 % CHV), CAVu-LC platoons more than CAVu for the same seed because it changes
# lanes to follow connected leaders; the lane changes are reported. The seed is the sweep
# seed of configs/studies/lane-change-low-mpr.ini index 2 (the study behind the closing
# note: over its 5 seeds CAVu-LC was never below CAVu and above it where a change happened).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--set run.fcd=false --set traffic.cav_share=0.05 --set traffic.chv_share=0.05
        --set traffic.seed=4384777280886605419)
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/u" "${common[@]}" \
    --set cav.functionality=CAVu >/dev/null
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/lc" "${common[@]}" \
    --set cav.functionality=CAVu-LC >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
u = json.load(open(w + "/u/summary.json"))
lc = json.load(open(w + "/lc/summary.json"))
assert u["collisions"] == 0 and lc["collisions"] == 0
assert u["lane_changes"]["total"] == 0, u["lane_changes"]
assert lc["lane_changes"]["total"] >= 1, lc["lane_changes"]
uu, ul = u["metrics"]["cav"]["platooning_utilization"], lc["metrics"]["cav"]["platooning_utilization"]
print("platooning utilisation CAVu %.3f, CAVu-LC %.3f; lane changes %s"
      % (uu, ul, json.dumps(lc["lane_changes"])))
assert ul > uu, (uu, ul)
PY
