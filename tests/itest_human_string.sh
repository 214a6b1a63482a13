#!/usr/bin/env bash
# SUMO integration, issue 6 item 4: humans-only strings (traffic.pattern=TTTTTTTT in
# configs/platoon/string.ini: 8 THVs behind a leader that brakes from 20 to 14 m/s) for
# both human models. summary.json "string" gives each follower's speed amplification (its
# speed dip over the leader's). Every run must be collision-free.
#
# Measured (speed amplification, first -> last follower, seeds 1-5):
#   paper model, T ~ U[1, 2] (default)  seed 1 1.05 -> 2.11, seed 5 1.07 -> 2.10, but
#                                       seeds 2-4 0.83-1.03 -> 0.62-0.74: whether the
#                                       string amplifies depends on the headway draws
#   paper model, T = 1 s for everyone   1.13-1.22 -> 1.99-2.29 on every seed
#   paper model, T = 1.5 s              seed 1 1.04 -> 2.12, seeds 2-5 0.92-1.36 at the end
#   SUMO EIDM, T ~ U[1, 2] (default)    0.93-1.02 -> 0.66-0.82 on every seed (damped)
#   SUMO EIDM, T = 1 s                  1.00-1.01 -> 0.94-0.98 (about neutral)
# So the checks are:
# - SUMO EIDM (the spec 6.6 mapping, default): the dip reaches every follower (> 0.5) and is
#   damped down the string (last < first). It does not amplify: SUMO's treaction is an
#   action-point interval on the IIDM, not a dead time (spec 6.6 calls the mapping
#   qualitative). Asserted so that a change in this behaviour is noticed.
# - the paper's driver (human.model=paper: IDM + 0.9 s dead time + estimation errors): the
#   run reports "human_model": "paper" (a key the step loop ignores cannot pass), and with
#   every driver at T = 1 s (the short end of U[1, 2]) the disturbance grows along the
#   string (last > first, last > 1.5) and grows more than SUMO EIDM's at the same T. With
#   the default U[1, 2] draws growth is seed-dependent (above), so it is printed, not
#   asserted.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cfg="$CP_SOURCE_DIR/configs/platoon/string.ini"
humans=(--set traffic.pattern=TTTTTTTT)
t1=(--set human.t_min_s=1 --set human.t_max_s=1)
"$CAVPLATOON" run "$cfg" --out "$work/eidm" "${humans[@]}" >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/eidm_t1" "${humans[@]}" "${t1[@]}" >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/paper" "${humans[@]}" --set human.model=paper \
    >/dev/null
"$CAVPLATOON" run "$cfg" --out "$work/paper_t1" "${humans[@]}" "${t1[@]}" \
    --set human.model=paper >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
failures = []

def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)

names = ("eidm", "eidm_t1", "paper", "paper_t1")
runs = {n: json.load(open("%s/%s/summary.json" % (w, n))) for n in names}
amp = {}
for n, s in runs.items():
    check(s["status"] == "complete", "%s: run complete" % n)
    check(s["collisions"] == 0, "%s: no collision (%s)" % (n, s["collisions"]))
    check(len(s["string"]) == 8 and all(f["kind"] == "thv" for f in s["string"]),
          "%s: 8 THV followers" % n)
    amp[n] = [f["speed_amplification"] for f in s["string"]]
    print("%-8s speed amplification per follower: %s"
          % (n, " ".join("%.3f" % a for a in amp[n])))

# SUMO EIDM: the dip reaches everyone, and is damped down the string (see the header)
e = amp["eidm"]
check(min(e) > 0.5, "eidm: every follower dips by more than half the leader's dip")
check(e[-1] < e[0], "eidm: the last follower's dip is below the first's (%.3f < %.3f)"
      % (e[-1], e[0]))

# the paper's driver: the runs really used it, and at T = 1 s the disturbance grows
for n in ("paper", "paper_t1"):
    model = runs[n].get("human_model")
    check(model == "paper", "%s: summary.json has human_model = paper (got %r)" % (n, model))
p = amp["paper_t1"]
check(p[-1] > p[0] and p[-1] > 1.5,
      "paper, T = 1 s: the disturbance grows along the string (last %.3f > first %.3f, "
      "> 1.5)" % (p[-1], p[0]))
check(p[-1] > amp["eidm_t1"][-1] + 0.3,
      "paper, T = 1 s: the last follower's amplification %.3f exceeds SUMO EIDM's %.3f"
      % (p[-1], amp["eidm_t1"][-1]))
if failures:
    sys.exit("%d check(s) failed" % len(failures))
PY
echo "human string checks passed"
