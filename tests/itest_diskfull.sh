#!/usr/bin/env bash
# SUMO integration, issue 14 item 2: a run is complete only when its outputs are. On a small
# tmpfs (needs root to mount, as CI has; without root the test fails, it does not skip):
#   a disk too small for fcd.xml, or for fcd.xml.gz         exit 1, one line, nothing left
#   disks too small for each of config.ini, svis_events.csv, vehicles.csv, summary.json and
#     the marker in turn (run.fcd = false, sizes 4 to 28 KiB)  exit 1, one line, nothing left;
#     the first size that holds them all: exit 0, complete
#   a disk that fills for a moment (a background job fills it while SUMO writes the FCD and
#     frees it 0.3 s later; fcd.xml.gz 2 s)                  exit 1, one line, nothing left
#   an earlier run at DIR stays intact when the re-run fails on a full disk
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
if [ "$(id -u)" -ne 0 ]; then
    echo "itest_diskfull: mounting a small tmpfs needs root (CI runs as root)" >&2
    exit 1
fi
work=$(mktemp -d)
mnt="$work/mnt"
mkdir "$mnt"
cleanup() {
    umount "$mnt" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
cfg="$CP_SOURCE_DIR/configs/platoon/string.ini"
fail() { echo "FAIL: $*"; exit 1; }
listing() { (cd "$mnt" && find . -printf '%p %s\n' | sort | md5sum); }

# one run on the mounted tmpfs that must fail: exit 1, one line, the tmpfs as before
must_fail() { # NAME ARGS...
    local name=$1 before rc
    shift
    before=$(listing)
    set +e
    "$CAVPLATOON" run "$@" >"$work/out" 2>"$work/err"
    rc=$?
    set -e
    [ "$rc" -eq 1 ] || fail "$name: exit $rc, expected 1 ($(cat "$work/err"))"
    [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$name: not one line: $(cat "$work/err")"
    [ "$(listing)" = "$before" ] || fail "$name: left $(ls -A "$mnt")"
    echo "$name: exit 1: $(cat "$work/err")"
}

# fcd.xml (2.2 MB) does not fit in 1 MiB
mount -t tmpfs -o size=1m tmpfs "$mnt"
must_fail "1 MiB disk, FCD" "$cfg" --out "$mnt/r"
umount "$mnt"
# nor fcd.xml.gz (run.fcd_format = gz, 220 KB) in 128 KiB, nor in 224 KiB (the disk fills
# at the last blocks of the gzip stream)
for k in 128 224; do
    mount -t tmpfs -o size=${k}k tmpfs "$mnt"
    must_fail "$k KiB disk, FCD gz" "$cfg" --out "$mnt/r" --set run.fcd_format=gz
    umount "$mnt"
done

# without FCD the outputs take 8 pages of 4 KiB: every smaller disk fails at some file
ok_at=""
for k in 4 8 12 16 20 24 28 32 36 40; do
    mount -t tmpfs -o size=${k}k tmpfs "$mnt"
    set +e
    "$CAVPLATOON" run "$cfg" --out "$mnt/r" --set cav.functionality=CAV --set run.fcd=false \
        >"$work/out" 2>"$work/err"
    rc=$?
    set -e
    if [ "$rc" -eq 0 ]; then
        grep -q '"status": "complete"' "$mnt/r/summary.json" || fail "$k KiB: exit 0, not complete"
        for f in config.ini svis_events.csv vehicles.csv summary.json sumo.log .cavplatoon-run; do
            [ -s "$mnt/r/$f" ] || fail "$k KiB: exit 0 without $f"
        done
        ok_at=${ok_at:-$k}
        echo "$k KiB: exit 0"
    else
        [ "$rc" -eq 1 ] || fail "$k KiB: exit $rc ($(cat "$work/err"))"
        [ -z "$ok_at" ] || fail "$k KiB failed after $ok_at KiB succeeded"
        [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$k KiB: not one line: $(cat "$work/err")"
        [ -z "$(ls -A "$mnt")" ] || fail "$k KiB: left $(ls -A "$mnt")"
        echo "$k KiB: exit 1: $(cat "$work/err")"
    fi
    umount "$mnt"
done
[ -n "$ok_at" ] || fail "no disk size was enough"
[ "$ok_at" -ge 16 ] || fail "a run succeeded on a $ok_at KiB disk (outputs take more)"

# a disk that fills for a moment, while SUMO writes the FCD (fcd.xml, then fcd.xml.gz); and an
# earlier run stays intact
mount -t tmpfs -o size=48m tmpfs "$mnt"
"$CAVPLATOON" run "$cfg" --out "$mnt/r" >/dev/null
echo "my notes" >"$mnt/notes.txt"
moment_full() { # FCD-NAME BYTES (the FCD's size when the filler strikes) HOLD-S ARGS...
    local name=$1 at=$2 hold=$3 attempt rc filler before
    shift 3
    for attempt in 1 2 3; do
        (
            for _ in $(seq 1 1000); do
                f=$(ls "$mnt"/r.partial-*/"$name" 2>/dev/null | head -1 || true)
                if [ -n "$f" ] && [ "$(stat -c %s "$f" 2>/dev/null || echo 0)" -gt "$at" ]; then
                    dd if=/dev/zero of="$mnt/fill" bs=64k 2>/dev/null || true
                    sleep "$hold"
                    rm -f "$mnt/fill"
                    echo filled >"$work/filled"
                    exit 0
                fi
                sleep 0.01
            done
        ) &
        filler=$!
        rm -f "$work/filled"
        before=$(listing)
        set +e
        "$CAVPLATOON" run "$CP_SOURCE_DIR/configs/default.ini" --out "$mnt/r" \
            --set run.duration_s=40 "$@" >"$work/out" 2>"$work/err"
        rc=$?
        set -e
        wait "$filler"
        if [ ! -f "$work/filled" ]; then
            echo "$name attempt $attempt: the run ended before the filler struck (exit $rc); again"
            continue
        fi
        [ "$rc" -eq 1 ] || fail "$name: disk full for a moment: exit $rc, expected 1 ($(cat "$work/err"))"
        [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$name: disk full for a moment: $(cat "$work/err")"
        [ "$(listing)" = "$before" ] ||
            fail "$name: disk full for a moment: the tmpfs changed: $(ls -A "$mnt")"
        grep -q '"status": "complete"' "$mnt/r/summary.json" || fail "earlier run damaged"
        echo "$name: disk full for a moment: exit 1: $(cat "$work/err")"
        return 0
    done
    fail "$name: the filler never struck during the run"
}
moment_full fcd.xml 1000000 0.3
# SUMO's gzip stream writes in blocks: a moment of 0.3 s can fall between two of them (the
# run is then whole), 2 s cannot
moment_full fcd.xml.gz 300000 2 --set run.fcd_format=gz
echo "diskfull: ok"
