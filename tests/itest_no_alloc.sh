#!/usr/bin/env bash
# Issue 10 "must show": the step loop makes no heap allocation after start-up.
#
# tests/alloc_count.c (an LD_PRELOAD library, built here with cc) counts the malloc, calloc,
# realloc and operator new calls whose first caller outside the C/C++ runtime lies in the
# cavplatoon executable (our C code and the shim; libsumo's own allocations are not ours).
# 1. Control: a small program that allocates 100 times itself, once through libc (strdup)
#    and 50 times through a shared library of its own must count exactly 101 as its own,
#    and at least 151 in all: the counter sees our allocations and leaves others' out.
# 2. CAVu-LC with SVIS, no FCD, on the default corridor (synthetic csv leaders, so that the
#    start-up does not depend on the duration) for 30 s and 60 s, and on the 500-vehicle
#    scaled corridor (configs/bench/scaled-500.ini) for 20 s and 40 s: start-up allocates
#    (count > 0), and the 300 (200) extra ticks of the longer run add at most NO_ALLOC_SLACK
#    allocations (per-tick allocation would add at least one per tick). Growing call sites
#    are printed with addr2line (a call tail-called into libc, like qsort from cp_nb_sort,
#    shows as its caller's line).
set -euo pipefail
: "${CP_SOURCE_DIR:?}" "${CAVPLATOON:?}"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
slack=${NO_ALLOC_SLACK:-10}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cc=${CC:-cc}

"$cc" -shared -fPIC -O2 -fexceptions -Wall -Wextra -Werror -o "$work/alloc_count.so" \
    "$CP_SOURCE_DIR/tests/alloc_count.c" -ldl -lpthread

# --- 1. control --------------------------------------------------------------------------
cat >"$work/other.c" <<'EOF'
#include <stdlib.h>
void *other_alloc(void) { return malloc(24); }
EOF
cat >"$work/ctl.c" <<'EOF'
#include <stdlib.h>
#include <string.h>
void *other_alloc(void);
int main(void) {
    void *p[100];
    for (int i = 0; i < 100; i++) { p[i] = malloc(16 + (size_t)i); }
    for (int i = 0; i < 100; i++) { free(p[i]); }
    char *s = strdup("through libc");
    free(s);
    for (int i = 0; i < 50; i++) { free(other_alloc()); }
    return 0;
}
EOF
"$cc" -shared -fPIC -O0 -o "$work/libother.so" "$work/other.c"
"$cc" -O0 -o "$work/ctl" "$work/ctl.c" -L"$work" -lother -Wl,-rpath,"$work"
# the library appends one block per process: sums over the blocks
sum() { awk -v k="$1" '$1 == k {n += $2} END {print n + 0}' "$2"; }
sites() { awk '$1 == "site" {n[$2] += $3} END {for (s in n) print s, n[s]}' "$1" | sort; }
LD_PRELOAD="$work/alloc_count.so" ALLOC_COUNT_OUT="$work/ctl.txt" "$work/ctl"
ctl_ours=$(sum ours "$work/ctl.txt")
ctl_total=$(sum total "$work/ctl.txt")
echo "control: ours $ctl_ours (expect 101), total $ctl_total (expect >= 151)"
[ "$ctl_ours" -eq 101 ] || { echo "FAIL: the counter misattributes the control's calls"; exit 1; }
[ "$ctl_total" -ge 151 ] || { echo "FAIL: the counter misses calls"; exit 1; }

# --- 2. the step loop --------------------------------------------------------------------
fail=0
# check NAME CONFIG D1 D2 [--set ...]: runs CONFIG for D1 and D2 simulated seconds
check() {
    local name=$1 cfg=$2 d1=$3 d2=$4
    shift 4
    local d
    for d in "$d1" "$d2"; do
        rm -f "$work/$name-$d.txt"
        LD_PRELOAD="$work/alloc_count.so" ALLOC_COUNT_OUT="$work/$name-$d.txt" \
            "$CAVPLATOON" run "$cfg" --out "$work/out-$name-$d" "$@" \
            --set cav.functionality=CAVu-LC --set svis.mode=svis --set run.fcd=false \
            --set run.duration_s="$d" >/dev/null
    done
    local f1="$work/$name-$d1.txt" f2="$work/$name-$d2.txt"
    local o1 o2 t1 t2 ticks
    o1=$(sum ours "$f1")
    o2=$(sum ours "$f2")
    t1=$(sum total "$f1")
    t2=$(sum total "$f2")
    ticks=$(awk -v a="$d1" -v b="$d2" 'BEGIN {printf "%d", (b - a) * 10}')
    echo "$name: $d1 s: ours $o1 of $t1 allocation calls; $d2 s: ours $o2 of $t2"
    echo "$name: growth from $ticks more ticks: ours $((o2 - o1)), libsumo and the rest" \
         "$(( (t2 - o2) - (t1 - o1) ))"
    # call sites whose count grew, with their source lines
    join -a1 -a2 -e 0 -o 0,1.2,2.2 <(sites "$f1") <(sites "$f2") |
        while read -r off n1 n2; do
            if [ "$n2" -gt "$n1" ]; then
                where=$(addr2line -f -i -C -e "$CAVPLATOON" "$off" 2>/dev/null |
                        paste -sd' ' || true)
                echo "  grows: $off $n1 -> $n2  $where"
            fi
        done
    if [ "$o1" -le 0 ]; then
        echo "FAIL: $name: no start-up allocation seen: the counter is blind"
        fail=1
    elif [ $((o2 - o1)) -gt "$slack" ]; then
        echo "FAIL: $name: our code allocates during the run ($((o2 - o1)) more calls in" \
             "$ticks ticks)"
        fail=1
    else
        echo "$name: no per-tick heap allocation from our code (growth $((o2 - o1)) <= $slack)"
    fi
}
# 100 vehicles on 5 lanes
check default "$CP_SOURCE_DIR/configs/default.ini" 30 60 \
    --set scenario.leader_source=csv \
    --set scenario.leader_profile_dir="$CP_SOURCE_DIR/sumo_scenarios/us101/profiles/synthetic"
# 500 vehicles on 16 lanes: more than 64 connected vehicles and 32 V2V candidates, where
# glibc's qsort switches from alloca to malloc (its buffer exceeds 1024 bytes)
check scaled500 "$CP_SOURCE_DIR/configs/bench/scaled-500.ini" 20 40
exit "$fail"
