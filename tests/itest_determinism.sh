#!/usr/bin/env bash
# Same config and seed: identical summary.json (wall time aside) and FCD body (after SUMO's
# dated header comment). A different seed changes the results.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { "$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/$1" \
        --set run.duration_s=90 --set traffic.cav_share=0.3 --set traffic.seed="$2" >/dev/null; }
run a 5
run b 5
run c 6
body() { sed -n '/^<fcd-export/,$p' "$1/fcd.xml"; }
nowall() { grep -v '"wall_time_s"' "$1/summary.json"; }
cmp <(body "$work/a") <(body "$work/b") || { echo "FCD bodies differ for the same seed"; exit 1; }
cmp <(nowall "$work/a") <(nowall "$work/b") || { echo "summaries differ for the same seed"; exit 1; }
cmp -s <(body "$work/a") <(body "$work/c") && { echo "a different seed gave the same FCD"; exit 1; }
[ "$(body "$work/a" | wc -l)" -gt 10000 ] || { echo "FCD too short"; exit 1; }
echo "determinism: same seed identical, other seed differs"
