#!/bin/bash
# issue 19 "must show": an out-of-tree C program (tests/api_client/: its own libsumo loop,
# built with make and `pkg-config --cflags --libs cavplatoon` against the library installed
# by `cmake --install` into a fresh prefix) drives the controller, and its summary equals
# `cavplatoon run`'s for the same configuration and seed (apart from the timing keys), on
# the corridor (fleet inserted from the controller's list) and on the US-101 site (vehicles
# from SUMO's route files, registered at departure).
set -euo pipefail
work=$(mktemp -d /tmp/cp_itest_api_client_XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$CP_BUILD_DIR" --prefix "$work/p" >/dev/null
export PKG_CONFIG_PATH="$work/p/lib/pkgconfig"
mkdir -p "$work/b"
# a sanitized library (CP_SANITIZE tree) needs a sanitized client (the ASan runtime first)
san=""
if readelf -d "$work/p/lib/libcavplatoon.so.1" | grep NEEDED | grep -q libasan; then
    san="-fsanitize=address,undefined"
fi
make -s -C "$CP_SOURCE_DIR/tests/api_client" OUT="$work/b" SAN="$san" >/dev/null || fail "client build"
lib=$(ldd "$work/b/api_client" | awk '/libcavplatoon/ {print $3}')
[ "$(realpath "$lib")" = "$(realpath "$work/p/lib/libcavplatoon.so.1")" ] ||
    fail "the client does not load the installed library (it loads '$lib')"

compare() { # name config sets...
    local name=$1 cfg=$2
    shift 2
    local sets=() runsets=()
    for s in "$@"; do sets+=("$s"); runsets+=(--set "$s"); done
    "$work/b/api_client" "$cfg" "${sets[@]}" >"$work/$name.client.json" 2>"$work/$name.client.err" ||
        { cat "$work/$name.client.err" >&2; fail "$name: client failed"; }
    "$CAVPLATOON" run "$cfg" "${runsets[@]}" --out "$work/$name.run" >/dev/null ||
        fail "$name: cavplatoon run failed"
    "$PYTHON" - "$work/$name.client.json" "$work/$name.run/summary.json" "$name" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
for k in ("wall_time_s", "profile"):
    b.pop(k, None)
if a != b:
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            print("  %s: client %s, run %s" % (k, str(a.get(k))[:120], str(b.get(k))[:120]))
    sys.exit("FAIL: %s: the client's summary differs from run's" % sys.argv[3])
m = a["metrics"]["all"]
print("%s: client == run: %d steps, %d vehicles, utilisation %.4f, accel RMS %.4f, "
      "%d SVIS identifications" % (sys.argv[3], a["steps"], a["vehicles"],
      a["metrics"]["cav"]["platooning_utilization"] or 0.0, m["accel_rms_mps2"],
      a["svis"]["identifications"]))
PY
}
compare corridor "$CP_SOURCE_DIR/configs/default.ini" run.duration_s=60
compare site "$CP_SOURCE_DIR/configs/us101_site.ini" run.duration_s=60
echo "ok: the out-of-tree client's summaries equal cavplatoon run's"
