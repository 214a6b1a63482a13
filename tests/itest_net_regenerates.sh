#!/usr/bin/env bash
# The committed networks (the corridor, the US-101 site, the platoon and scaled corridors,
# the worked example of README "Your own scenario") are what their build-net.sh makes from
# the plain XML.
set -euo pipefail
: "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
strip() { sed -e '/<!-- generated on/,/-->/d' "$1"; }
check() { # scenario folder, committed net file
    local dir="$CP_SOURCE_DIR/sumo_scenarios/$1"
    "$dir/build-net.sh" "$work/$1.net.xml"
    cmp <(strip "$dir/$2") <(strip "$work/$1.net.xml") ||
        { echo "$2 is stale: run sumo_scenarios/$1/build-net.sh"; exit 1; }
    echo "$2: network regenerates identically"
}
check us101 corridor.net.xml
check us101_site site.net.xml
check platoon platoon.net.xml
check scaled scaled.net.xml
check example_merge merge.net.xml
