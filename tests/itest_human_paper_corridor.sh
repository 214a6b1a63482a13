#!/usr/bin/env bash
# SUMO integration, issue 6: the corridor with the paper's human model computed in C
# ([human] model = paper: delayed noisy IDM imposed through the shim) runs with zero
# collisions, and the humans really are driven by it (their metrics differ from the
# SUMO-native run of the same seed).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--set run.duration_s=600 --set run.fcd=false --set traffic.seed=2)
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/paper" "${common[@]}" \
    --set human.model=paper >/dev/null
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/sumo" "${common[@]}" >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
p = json.load(open(w + "/paper/summary.json"))
s = json.load(open(w + "/sumo/summary.json"))
assert p["human_model"] == "paper" and s["human_model"] == "sumo"
assert p["collisions"] == 0, p["collision_events"]
assert p["metrics"]["all"]["accel_rms_mps2"] != s["metrics"]["all"]["accel_rms_mps2"]
print("paper model: 0 collisions; accel RMS all %.3f (SUMO EIDM %.3f) m/s^2, min speed %.2f (%.2f) m/s"
      % (p["metrics"]["all"]["accel_rms_mps2"], s["metrics"]["all"]["accel_rms_mps2"],
         p["metrics"]["all"]["min_speed_mps"], s["metrics"]["all"]["min_speed_mps"]))
PY
