#!/usr/bin/env bash
# Regenerates platoon.net.xml from platoon.nod.xml and platoon.edg.xml (netconvert).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/platoon.net.xml}
netconvert --node-files "$here/platoon.nod.xml" --edge-files "$here/platoon.edg.xml" \
    --no-turnarounds true --offset.disable-normalization true --output-file "$out" \
    --no-warnings true >/dev/null
