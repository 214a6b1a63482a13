#!/usr/bin/env bash
# The committed corridor network is what build-net.sh makes from the plain XML.
set -euo pipefail
: "${CP_SOURCE_DIR:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dir="$CP_SOURCE_DIR/sumo_scenarios/us101"
"$dir/build-net.sh" "$work/net.xml"
strip() { sed -e '/<!-- generated on/,/-->/d' "$1"; }
cmp <(strip "$dir/corridor.net.xml") <(strip "$work/net.xml") ||
    { echo "corridor.net.xml is stale: run sumo_scenarios/us101/build-net.sh"; exit 1; }
echo "network regenerates identically"
