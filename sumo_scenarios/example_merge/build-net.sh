#!/usr/bin/env bash
# Regenerates merge.net.xml from the plain XML (merge.nod.xml, merge.edg.xml,
# merge.con.xml): the netconvert command of README "Your own scenario". The committed net
# is this script's output; tests/itest_net_regenerates.sh checks that running it again
# gives the same network (below netconvert's dated header).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$(realpath -m "${1:-$here/merge.net.xml}")
cd "$here" # relative input names: the net's header then names no folder of this machine
netconvert --node-files merge.nod.xml --edge-files merge.edg.xml \
    --connection-files merge.con.xml --no-turnarounds true \
    --offset.disable-normalization true --output-file "$out" --no-warnings true >/dev/null
