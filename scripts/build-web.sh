#!/usr/bin/env bash
# Builds the operating window's page (web/ -> web/dist) from the npm registry, pinned by
# web/package-lock.json. `servopneu serve` serves web/dist; nothing is fetched at run time.
set -euo pipefail
cd "$(dirname "$0")/../web"
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund
fi
npm run build
