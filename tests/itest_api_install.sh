#!/bin/bash
# issue 19: the installed C API. `cmake --install` into a fresh prefix gives the library
# (SONAME with the API version, no libsumo, only the API's symbols exported), the header
# (compiles alone as C99 and C++, no SUMO type in it), cavplatoon.pc and the CMake package;
# a program built out of tree with `pkg-config --cflags --libs cavplatoon`, and one with
# find_package(cavplatoon), create a controller from configs/default.ini and list its fleet.
set -euo pipefail
work=$(mktemp -d /tmp/cp_itest_api_install_XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$CP_BUILD_DIR" --prefix "$work/p" >/dev/null
p="$work/p"
for f in include/cavplatoon.h lib/pkgconfig/cavplatoon.pc lib/cmake/cavplatoon/cavplatoonConfig.cmake \
         lib/cmake/cavplatoon/cavplatoonConfigVersion.cmake lib/cmake/cavplatoon/cavplatoonTargets.cmake; do
    [ -f "$p/$f" ] || fail "missing $f"
done
so=$(ls "$p"/lib/libcavplatoon.so.*.*.* | head -1)
[ -n "$so" ] || fail "no versioned libcavplatoon.so"
[ -L "$p/lib/libcavplatoon.so" ] || fail "no libcavplatoon.so link"
soname=$(readelf -d "$so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
api=$(sed -n 's/^#define CAVPLATOON_API_VERSION \([0-9]*\)$/\1/p' "$p/include/cavplatoon.h")
[ "$soname" = "libcavplatoon.so.$api" ] || fail "SONAME '$soname', expected libcavplatoon.so.$api"
if readelf -d "$so" | grep NEEDED | grep -qi sumo; then fail "the library links SUMO"; fi
# exported functions: the API's only
bad=$(nm -D --defined-only "$so" | awk '$2 ~ /[TDBR]/ {print $3}' | sed 's/@.*//' |
      grep -v -E '^(cp_controller_[a-z_]+|cp_status_name|cp_api_version|cp_mode_name|cp_svis_param_name|CAVPLATOON_[0-9]+)$' || true)
[ -z "$bad" ] || fail "exports beyond the API: $bad"
nm -D --defined-only "$so" | grep -q ' cp_controller_step' || fail "cp_controller_step not exported"
# the header alone: C99 and C++, no SUMO in it
# (only <stddef.h> included, no shim type or header named)
if grep -n -E 'sumo_shim|\bsv_[a-z_]+|libsumo/|^#include [^<]|^#include <[^s]' "$p/include/cavplatoon.h"; then
    fail "the public header names SUMO's or our internal headers or types"
fi
[ "$(grep -c '^#include' "$p/include/cavplatoon.h")" = 1 ] || fail "the header includes more than <stddef.h>"
echo '#include <cavplatoon.h>' > "$work/h.c"
cc -std=c99 -Wall -Wextra -pedantic -Werror -fsyntax-only -I"$p/include" "$work/h.c" || fail "not C99"
c++ -Wall -Werror -fsyntax-only -x c++ -I"$p/include" "$work/h.c" || fail "not C++"

# an ASan + UBSan tree (CP_SANITIZE, tools/quickstart) makes a sanitized library: its
# clients are built sanitized too (the ASan runtime must come first)
san=""
if readelf -d "$so" | grep NEEDED | grep -q libasan; then san="-fsanitize=address,undefined"; fi
cat > "$work/list.c" <<'C'
#include <stdio.h>
#include <stdlib.h>
#include <cavplatoon.h>
int main(int argc, char **argv) {
    cp_controller *c = NULL;
    char msg[512];
    const char *set[] = {"traffic.vehicles=30"};
    if (cp_controller_create(&c, argv[1], set, 1, NULL, msg, sizeof msg) != CP_OK) {
        fprintf(stderr, "create: %s\n", msg);
        return 1;
    }
    size_t n = 0;
    if (cp_controller_fleet(c, NULL, 0, &n) != CP_ERANGE) return 2;
    cp_vehicle_init *v = calloc(n, sizeof *v);
    if (cp_controller_fleet(c, v, n, &n) != CP_OK) return 3;
    char step[32];
    cp_controller_config_get(c, "run.step_s", step, sizeof step, NULL);
    printf("%zu %s %s %d\n", n, v[0].id, step, cp_api_version());
    free(v);
    cp_controller_destroy(c);
    return argc > 2;
}
C
export PKG_CONFIG_PATH="$p/lib/pkgconfig"
cc $san -o "$work/list" "$work/list.c" $(pkg-config --cflags --libs cavplatoon) || fail "pkg-config build"
out=$(LD_LIBRARY_PATH="$p/lib" "$work/list" "$CP_SOURCE_DIR/configs/default.ini")
lanes=$(sed -n 's/^lanes *= *\([0-9]*\).*/\1/p' "$CP_SOURCE_DIR/configs/default.ini" | head -1)
[ "$out" = "$((30 + lanes)) lead0 0.1 $api" ] || fail "pkg-config program printed '$out'"

mkdir -p "$work/cm"
cp "$work/list.c" "$work/cm/"
cat > "$work/cm/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.18)
project(list C)
find_package(cavplatoon 1 REQUIRED)
add_executable(list list.c)
target_link_libraries(list PRIVATE cavplatoon::cavplatoon)
CM
cmake -S "$work/cm" -B "$work/cm/b" -DCMAKE_PREFIX_PATH="$p" -DCMAKE_C_FLAGS="$san" \
    >/dev/null || fail "find_package"
cmake --build "$work/cm/b" >/dev/null || fail "find_package build"
out2=$("$work/cm/b/list" "$CP_SOURCE_DIR/configs/default.ini")  # the imported target's rpath
[ "$out2" = "$out" ] || fail "find_package program printed '$out2'"
echo "ok: installed API (SONAME $soname, pkg-config and find_package clients)"
