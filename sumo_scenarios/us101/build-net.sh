#!/usr/bin/env bash
# Regenerates corridor.net.xml from the plain XML (corridor.nod.xml, corridor.edg.xml).
# The committed net is this script's output; tests/itest_net_regenerates.sh checks that
# running it again gives the same network (below netconvert's dated header).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/corridor.net.xml}
netconvert --node-files "$here/corridor.nod.xml" --edge-files "$here/corridor.edg.xml" \
    --no-turnarounds true --offset.disable-normalization true --output-file "$out" \
    --no-warnings true >/dev/null
