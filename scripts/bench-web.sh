#!/usr/bin/env bash
# The operating window's bench figures (server CPU share, tick-to-pixel latency with 1 and
# 5 pages): scripts/bench-web.sh [BUILD_DIR] [SECONDS_PER_PHASE]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build=${1:-build}
bash "$root/scripts/build-web.sh" > /dev/null
node "$root/web/bench.mjs" "$build/apps/servopneu/servopneu" "${2:-10}"
