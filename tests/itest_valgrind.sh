#!/usr/bin/env bash
# One short corridor run (configs/default.ini, 10 s, no FCD, CAVu-LC, 20 % automated and
# 20 % connected human-driven vehicles) under valgrind memcheck: no invalid read or write,
# no use of uninitialised memory, no definitely or indirectly lost block. The run uses
# cavplatoon-traci, the same sources with SUMO in a separate process: the libsumo binary
# cannot start under valgrind on this machine (see tests/valgrind.supp for why).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
cli="$(dirname "$CAVPLATOON")/cavplatoon-traci"
[ -x "$cli" ] || { echo "no $cli (built next to cavplatoon)"; exit 1; }
command -v valgrind >/dev/null || { echo "valgrind is missing (tools/debian-packages.txt)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
set +e
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
    --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect \
    --track-origins=yes --suppressions="$CP_SOURCE_DIR/tests/valgrind.supp" \
    --log-file="$work/valgrind.log" \
    "$cli" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/out" \
    --set run.duration_s=10 --set run.fcd=false --set cav.functionality=CAVu-LC \
    --set traffic.cav_share=0.2 --set traffic.chv_share=0.2 >"$work/o" 2>"$work/e"
rc=$?
set -e
if [ "$rc" -ne 0 ]; then
    echo "valgrind run: exit $rc"
    cat "$work/e"
    grep -v '^==[0-9]*== *$' "$work/valgrind.log" | head -80
    exit 1
fi
grep -q 'ERROR SUMMARY: 0 errors' "$work/valgrind.log" ||
    { cat "$work/valgrind.log"; exit 1; }
grep -qE 'definitely lost: 0 bytes|no leaks are possible' "$work/valgrind.log" ||
    { cat "$work/valgrind.log"; exit 1; }
grep -q '"status": "complete"' "$work/out/summary.json" ||
    { echo "the run did not complete"; exit 1; }
grep -q '"functionality": "CAVu-LC"' "$work/out/summary.json" || { echo "wrong run"; exit 1; }
grep -E 'in use at exit|ERROR SUMMARY|definitely lost|no leaks' "$work/valgrind.log" |
    sed 's/^==[0-9]*== *//'
echo "valgrind: clean"
