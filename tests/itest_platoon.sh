#!/usr/bin/env bash
# SUMO integration, issue 3: the one-lane platoon scenario (sumo_scenarios/platoon) for
# each planner and for a mixed string. No run collides; CACC's maximum unsafe spacing error
# is well below ACC's for the same leader and it does not amplify the leader's speed dip;
# in the mixed string (A T A T ...) CACCu behind humans beats ACC behind humans; the FCD
# shows the modes.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cfg="$CP_SOURCE_DIR/configs/platoon/string.ini"
"$CAVPLATOON" run "$cfg" --out "$work/acc" --set cav.functionality=AV >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/cacc" --set cav.functionality=CAV >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/mixed_acc" --set traffic.pattern=ATATATAT >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/mixed_caccu" --set traffic.pattern=ATATATAT \
    --set cav.functionality=CAVu >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
runs = {n: json.load(open("%s/%s/summary.json" % (w, n)))
        for n in ("acc", "cacc", "mixed_acc", "mixed_caccu")}
for n, s in runs.items():
    assert s["status"] == "complete" and s["collisions"] == 0, (n, s["collisions"])
    assert len(s["string"]) == 8, n

def col(n, key, kind=None):
    return [f[key] for f in runs[n]["string"] if kind is None or f["kind"] == kind]

acc_e, cacc_e = col("acc", "max_unsafe_spacing_error_m"), col("cacc", "max_unsafe_spacing_error_m")
print("ACC  max unsafe spacing error per follower:", " ".join("%.2f" % x for x in acc_e))
print("CACC max unsafe spacing error per follower:", " ".join("%.2f" % x for x in cacc_e))
print("ACC  speed amplification:", " ".join("%.2f" % x for x in col("acc", "speed_amplification")))
print("CACC speed amplification:", " ".join("%.2f" % x for x in col("cacc", "speed_amplification")))
assert max(cacc_e) < 0.5 * min(acc_e), (acc_e, cacc_e)
# ACC amplifies the leader's dip down the string; CACC does not
acc_amp = col("acc", "speed_amplification")
assert acc_amp[-1] > 1.3 and all(b > a for a, b in zip(acc_amp, acc_amp[1:])), acc_amp
assert max(col("cacc", "speed_amplification")) < 1.05, col("cacc", "speed_amplification")
assert runs["cacc"]["mode_share"]["CACC"] > 0.9, runs["cacc"]["mode_share"]

ma = col("mixed_acc", "max_unsafe_spacing_error_m", "automated")
mc = col("mixed_caccu", "max_unsafe_spacing_error_m", "automated")
print("mixed, automated behind humans, ACC  :", " ".join("%.2f" % x for x in ma))
print("mixed, automated behind humans, CACCu:", " ".join("%.2f" % x for x in mc))
# followers 3, 5, 7 follow a human with a connected vehicle ahead of it: CACCu
assert runs["mixed_caccu"]["mode_share"]["CACCu"] > 0.5, runs["mixed_caccu"]["mode_share"]
assert all(c < a for a, c in zip(ma[1:], mc[1:])), (ma, mc)
PY
# the FCD shows the modes
grep -q 'ctrl="CACC"' "$work/cacc/fcd.xml"
grep -q 'ctrl="CACCu"' "$work/mixed_caccu/fcd.xml"
grep -q 'svis_front="connected"' "$work/cacc/fcd.xml"
echo "platoon checks passed"
