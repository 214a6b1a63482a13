#!/usr/bin/env bash
# Regenerates scaled.net.xml from the plain XML (scaled.nod.xml, scaled.edg.xml), with the
# same netconvert options as ../us101/build-net.sh.
set -euo pipefail
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/scaled.net.xml}
netconvert --node-files "$here/scaled.nod.xml" --edge-files "$here/scaled.edg.xml" \
    --no-turnarounds true --offset.disable-normalization true --output-file "$out" \
    --no-warnings true >/dev/null
