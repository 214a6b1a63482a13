#!/usr/bin/env bash
# Regenerates site.net.xml from the plain XML (site.nod.xml, site.edg.xml, site.con.xml).
# The committed net is this script's output; tests/itest_net_regenerates.sh checks that
# running it again gives the same network (below netconvert's dated header).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/site.net.xml}
netconvert --node-files "$here/site.nod.xml" --edge-files "$here/site.edg.xml" \
    --connection-files "$here/site.con.xml" --no-turnarounds true \
    --offset.disable-normalization true --output-file "$out" --no-warnings true >/dev/null
