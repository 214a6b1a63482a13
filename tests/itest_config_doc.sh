#!/usr/bin/env bash
# docs/CONFIG.md lists every configuration key as the CLI knows it (tools/make-config-doc).
set -euo pipefail
: "${CAVPLATOON:?}" "${CP_SOURCE_DIR:?}"
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
CAVPLATOON="$CAVPLATOON" "$CP_SOURCE_DIR/tools/make-config-doc" "$tmp"
diff -u "$CP_SOURCE_DIR/docs/CONFIG.md" "$tmp" ||
    { echo "docs/CONFIG.md is stale: run tools/make-config-doc"; exit 1; }
echo "docs/CONFIG.md is up to date"
