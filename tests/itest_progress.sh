#!/usr/bin/env bash
# The progress line of `cavplatoon run` (src/progress.c, issue 18 item 5): on a terminal (a
# pseudo-terminal from util-linux `script`) the run shows "run: t = ... sim s/wall s, ETA"
# rewritten in place and erased before the summary table; not on a terminal stderr stays
# empty; the outputs are the same either way (summary wall time aside, every CSV).
# A 600 s run takes a few wall seconds here, several times the 0.25 s before the first line.
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=("$CP_SOURCE_DIR/configs/default.ini" --set run.duration_s=600 --set run.fcd=false)

# on a terminal: stdin, stdout and stderr are the pty; the typescript records what it showed
cmd=$(printf '%q ' "$CAVPLATOON" run "${args[@]}" --out "$work/tty")
script -qec "$cmd" "$work/typescript" >/dev/null </dev/null ||
    { echo "the run on a terminal failed"; cat "$work/typescript"; exit 1; }
ts=$(tr -d '\r' <"$work/typescript" | sed 's/\x1b\[K/<EL>/g')
grep -Eq '<EL>run: t = [0-9.]+ / 600\.0 s \([0-9]+ %\), [0-9.]+ sim s/wall s, ETA [0-9:]+' \
    <<<"$ts" || { echo "no progress line on a terminal:"; cat -v "$work/typescript"; exit 1; }
# the line is erased (not left half on screen) right before the summary table starts
grep -q '<EL>cavplatoon run: ' <<<"$ts" ||
    { echo "the progress line is not erased before the table"; cat -v "$work/typescript"; exit 1; }
# rewritten in place: every progress update is on the one line of the table's first row
[ "$(grep -c 'sim s/wall s' <<<"$ts")" -eq 1 ] ||
    { echo "progress updates on more than one line"; cat -v "$work/typescript"; exit 1; }

# not on a terminal: nothing on stderr, the table on stdout unchanged
"$CAVPLATOON" run "${args[@]}" --out "$work/pipe" >"$work/stdout" 2>"$work/stderr"
[ ! -s "$work/stderr" ] || { echo "stderr is not empty off a terminal:"; cat "$work/stderr"; exit 1; }
grep -q '^cavplatoon run: ' "$work/stdout" || { echo "no summary table"; exit 1; }
grep -q 'sim s/wall s' "$work/stdout" && { echo "progress on stdout"; exit 1; }

# the display changes nothing the run writes
cmp <(grep -v '"wall_time_s"' "$work/tty/summary.json") \
    <(grep -v '"wall_time_s"' "$work/pipe/summary.json") ||
    { echo "summary differs with the progress line"; exit 1; }
for csv in "$work/tty"/*.csv; do
    cmp "$csv" "$work/pipe/$(basename "$csv")" || { echo "$(basename "$csv") differs"; exit 1; }
done
echo "progress: shown on a terminal, quiet otherwise, outputs identical"
