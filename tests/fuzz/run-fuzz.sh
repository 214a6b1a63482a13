#!/usr/bin/env bash
# One libFuzzer target, bounded: every regression input in tests/fuzz/regress/<reader>/
# once (each was a crash, leak or UB once and must stay fixed), then fuzzing from the seed
# corpus tests/fuzz/seed/<reader>/ for CP_FUZZ_SECONDS (default 30) seconds. Any finding
# fails the test and is left, with its input, in a temporary folder that is printed.
# The corpus grown while fuzzing is thrown away: the repository keeps only the seeds.
#   usage: run-fuzz.sh FUZZ_BINARY READER
set -euo pipefail
: "${CP_SOURCE_DIR:?}"
bin=$1 reader=$2
seconds=${CP_FUZZ_SECONDS:-30}
seed="$CP_SOURCE_DIR/tests/fuzz/seed/$reader"
regress="$CP_SOURCE_DIR/tests/fuzz/regress/$reader"
[ -x "$bin" ] || { echo "run-fuzz: $bin is not built (cmake --build ... --target cp_fuzz)"; exit 1; }
[ -n "$(ls -A "$seed")" ] || { echo "run-fuzz: empty seed corpus $seed"; exit 1; }
work=$(mktemp -d)
keep=0
trap '[ "$keep" -eq 1 ] || rm -rf "$work"' EXIT
mkdir "$work/corpus" "$work/artifacts"
export TMPDIR="$work"

# 1. regressions (and the seeds): each input run once; libFuzzer exits non-zero on a finding
# (git keeps no empty folder: a reader without regressions yet has no regress/<reader>/)
dirs=("$seed")
[ ! -d "$regress" ] || dirs+=("$regress")
mapfile -t inputs < <(find "${dirs[@]}" -type f ! -name '.*' | sort)
if ! "$bin" -artifact_prefix="$work/artifacts/" "${inputs[@]}" >"$work/regress.log" 2>&1; then
    keep=1
    tail -40 "$work/regress.log"
    echo "run-fuzz: $reader: a regression or seed input fails; log in $work/regress.log"
    exit 1
fi
echo "run-fuzz: $reader: ${#inputs[@]} seed and regression inputs ran clean"

# 2. bounded fuzzing, with the reader's dictionary of header, key and enum tokens
dict=()
[ ! -f "$CP_SOURCE_DIR/tests/fuzz/$reader.dict" ] || dict=(-dict="$CP_SOURCE_DIR/tests/fuzz/$reader.dict")
if ! "$bin" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
        -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
        "$work/corpus" "$seed" >"$work/fuzz.log" 2>&1; then
    keep=1
    tail -60 "$work/fuzz.log"
    echo "run-fuzz: $reader: finding in $work/artifacts/ (copy the input into $regress/)"
    exit 1
fi
grep -E '^stat::(number_of_executed_units|new_units_added|peak_rss_mb)' "$work/fuzz.log" || true
grep -E '^#[0-9]+.*DONE' "$work/fuzz.log" | tail -1 || true
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log")
[ "${execs:-0}" -gt 0 ] || { echo "run-fuzz: $reader: no inputs executed"; exit 1; }
echo "run-fuzz: $reader: $execs inputs in ${seconds} s, no finding"
