#!/usr/bin/env bash
# SUMO silently ignores a vType attribute it does not know (a misspelling, or one the chosen
# car-following model does not take). This test loads every vehicle-type file of the
# scenarios, lets SUMO save its state (which writes each vType as SUMO parsed it) and
# checks that every attribute of the file came back with the same value.
set -euo pipefail
: "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
net="$CP_SOURCE_DIR/sumo_scenarios/us101/corridor.net.xml"
printf '<routes><route id="r" edges="main"/></routes>\n' >"$work/r.rou.xml"
for types in "$CP_SOURCE_DIR"/sumo_scenarios/*/vtypes.add.xml; do
    sumo -n "$net" -a "$types" -r "$work/r.rou.xml" --end 2 --save-state.times 1 \
        --save-state.files "$work/state.xml" --no-step-log true >/dev/null 2>"$work/err" ||
        { cat "$work/err"; exit 1; }
    /usr/bin/python3 - "$types" "$work/state.xml" <<'PY'
import sys
import xml.etree.ElementTree as ET
src, state = sys.argv[1], sys.argv[2]
read = {t.get("id"): t.attrib for t in ET.parse(state).getroot().iter("vType")}
n = 0
for t in ET.parse(src).getroot().iter("vType"):
    tid = t.get("id")
    assert tid in read, "%s: vType %s not loaded by SUMO" % (src, tid)
    for key, value in t.attrib.items():
        got = read[tid].get(key)
        sf = read[tid].get("speedFactor", "")
        if key in ("speedFactor", "speedDev") and sf.startswith("normc("):
            # SUMO writes speedFactor and speedDev together as normc(mean,dev[,min,max])
            parts = sf[6:].rstrip(")").split(",")
            got = parts[0] if key == "speedFactor" else parts[1]
        if got is None:
            sys.exit("%s: vType %s attribute %s=%r was ignored by SUMO" % (src, tid, key, value))
        try:
            same = abs(float(got) - float(value)) < 1e-9
        except ValueError:
            same = got == value
        assert same, "%s: vType %s %s: file %r, SUMO %r" % (src, tid, key, value, got)
        n += 1
print("%s: all %d attributes read by SUMO" % (src, n))
PY
done
