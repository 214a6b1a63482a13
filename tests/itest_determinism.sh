#!/usr/bin/env bash
# Same config and seed: identical summary.json (wall time aside), FCD body (after SUMO's
# dated header comment) and per-run CSV outputs, for every functionality (AV, CAV, CAVu,
# CAVu-LC) with 20 % automated and 20 % connected human-driven vehicles over 60 s. A
# different seed changes the FCD. Runs go two at a time (two cores).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { # run FUNCTIONALITY SEED NAME
    "$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$work/$3" \
        --set run.duration_s=60 --set run.fcd=true --set cav.functionality="$1" \
        --set traffic.cav_share=0.2 --set traffic.chv_share=0.2 --set traffic.seed="$2" \
        >/dev/null 2>"$work/$3.err" || { echo "$3: run failed"; cat "$work/$3.err"; exit 1; }
}
body() { sed -n '/^<fcd-export/,$p' "$1/fcd.xml"; }
nowall() { grep -v '"wall_time_s"' "$1/summary.json"; }
for f in AV CAV CAVu CAVu-LC; do
    run "$f" 5 "$f-a" &
    pa=$!
    run "$f" 5 "$f-b" &
    pb=$!
    wait "$pa" || exit 1
    wait "$pb" || exit 1
    run "$f" 6 "$f-c"
    a="$work/$f-a" b="$work/$f-b" c="$work/$f-c"
    grep -q "\"functionality\": \"$f\"" "$a/summary.json" ||
        { echo "$f: summary does not name the functionality"; exit 1; }
    [ "$(body "$a" | wc -l)" -gt 5000 ] || { echo "$f: FCD too short"; exit 1; }
    cmp <(body "$a") <(body "$b") || { echo "$f: FCD bodies differ for the same seed"; exit 1; }
    cmp <(nowall "$a") <(nowall "$b") || { echo "$f: summaries differ for the same seed"; exit 1; }
    for csv in "$a"/*.csv; do
        [ -e "$csv" ] || continue
        cmp "$csv" "$b/$(basename "$csv")" ||
            { echo "$f: $(basename "$csv") differs for the same seed"; exit 1; }
    done
    cmp -s <(body "$a") <(body "$c") && { echo "$f: a different seed gave the same FCD"; exit 1; }
    cmp -s <(nowall "$a" | grep -v '"seed"\|"sumo_seed"') \
        <(nowall "$c" | grep -v '"seed"\|"sumo_seed"') &&
        { echo "$f: a different seed gave the same summary"; exit 1; }
    echo "$f: same seed identical ($(body "$a" | wc -l) FCD lines), other seed differs"
    rm -rf "$a" "$b" "$c"
done
echo "determinism: every functionality reproducible, seed-sensitive"
