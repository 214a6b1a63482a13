#!/usr/bin/env bash
# A bad key or value in a config gives one line naming file:line, exit status 2, and no
# output folder (not even a partial one).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check() { # name, expected line number, expected text, config text
    local name=$1 line=$2 text=$3
    printf '%s' "$4" >"$work/$name.ini"
    set +e
    "$CAVPLATOON" run "$work/$name.ini" --out "$work/out-$name" >"$work/o" 2>"$work/e"
    local rc=$?
    set -e
    [ "$rc" -eq 2 ] || { echo "$name: exit $rc, expected 2"; cat "$work/e"; exit 1; }
    [ "$(wc -l <"$work/e")" -eq 1 ] || { echo "$name: not one line:"; cat "$work/e"; exit 1; }
    grep -qF "$work/$name.ini:$line: " "$work/e" || { echo "$name: no file:line"; cat "$work/e"; exit 1; }
    grep -qF "$text" "$work/e" || { echo "$name: no '$text'"; cat "$work/e"; exit 1; }
    if ls -d "$work"/out-"$name"* >/dev/null 2>&1; then echo "$name: output left"; exit 1; fi
    echo "$name: $(cat "$work/e")"
}
check badkey 3 "unknown key 'cav_sharee'" $'[traffic]\nvehicles = 10\ncav_sharee = 0.1\n'
check badvalue 2 "outside [0, 1]" $'[traffic]\ncav_share = 2\n'
check badtype 4 "not a number" $'[traffic]\n\n[acc]\nth_s = fast\n'
check badsection 2 "unknown section [trafic]" $'[trafic]\nseed = 1\n'
check badenum 2 "not one of" $'[cav]\nfunctionality = XYZ\n'
# a value that is only wrong at run time (missing profile folder) also leaves nothing
printf '[scenario]\nleader_source = csv\nleader_profile_dir = /nonexistent\n' >"$work/noprof.ini"
set +e
"$CAVPLATOON" run "$work/noprof.ini" --out "$work/out-noprof" >/dev/null 2>"$work/e"
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "noprof: exit $rc"; cat "$work/e"; exit 1; }
grep -q "/nonexistent/lane0.csv" "$work/e" || { cat "$work/e"; exit 1; }
if ls -d "$work"/out-noprof* >/dev/null 2>&1; then echo "noprof: output left"; exit 1; fi
# a bad --set names the override
set +e
"$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --set traffic.seed=x \
    --out "$work/out-set" >/dev/null 2>"$work/e"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- "--set traffic.seed=x" "$work/e" || { cat "$work/e"; exit 1; }
echo "bad-config checks passed"
