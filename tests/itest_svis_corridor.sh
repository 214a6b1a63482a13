#!/usr/bin/env bash
# SUMO integration, issue 4: the corridor with SVIS on reports its statistics, makes no
# misidentification, and platoons at most as much as the same run with perfect
# identification (identification takes time, perfect SVIS none). Also: the per-event CSV
# and the verdicts in the FCD.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--set run.duration_s=300 --set cav.functionality=CAVu --set traffic.cav_share=0.2
        --set traffic.chv_share=0.2 --set traffic.seed=3)
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/svis" "${common[@]}" \
    --set svis.mode=svis >/dev/null
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/perfect" "${common[@]}" \
    --set svis.mode=perfect --set run.fcd=false >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import csv, json, sys
w = sys.argv[1]
s = json.load(open(w + "/svis/summary.json"))
p = json.load(open(w + "/perfect/summary.json"))
sv = s["svis"]
print("svis:", json.dumps(sv))
assert sv["mode"] == "svis" and p["svis"]["mode"] == "perfect"
assert sv["identifications"] > 5, sv
assert sv["misidentifications"] == 0 and sv["misidentification_rate"] == 0.0, sv
assert 2.0 < sv["front"]["mean_s"] < 15.0, sv["front"]
assert sv["second"]["identifications"] > 0, sv["second"]
for k in ("mean_s", "median_s", "p90_s"):
    assert sv["front"][k] is not None and sv["second"][k] is not None, k
assert p["svis"]["front"]["mean_s"] == 0.0, p["svis"]["front"]
u_svis = s["metrics"]["cav"]["platooning_utilization"]
u_perf = p["metrics"]["cav"]["platooning_utilization"]
print("platooning utilisation: svis %.4f, perfect %.4f" % (u_svis, u_perf))
assert 0.0 < u_svis <= u_perf, (u_svis, u_perf)
rows = list(csv.DictReader(open(w + "/svis/svis_events.csv")))
assert len(rows) == sv["verdicts"], (len(rows), sv["verdicts"])
assert all(r["correct"] == "1" for r in rows if r["verdict"] == "connected"), rows
PY
grep -q 'svis_front="connected"' "$work/svis/fcd.xml"
grep -q 'svis_second="' "$work/svis/fcd.xml"
echo "SVIS corridor checks passed"
