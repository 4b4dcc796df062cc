#!/usr/bin/env bash
# make bench: every benchmark, each printing its figures as ratios against a baseline
# measured in the same run. Timing figures depend on the machine and its load.
set -euo pipefail
build=${1:-build}
for bench in "$build"/bench/*_bench; do
  [ -x "$bench" ] || continue
  echo "== $(basename "$bench")"
  "$bench"
done
echo "== servopneu run vs the same physics in python3 + scipy LSODA (whole processes)"
/usr/bin/python3 bench/run_vs_lsoda.py "$build/apps/servopneu/servopneu" 5
if [ -d "$build/python/servopneu" ]; then
  echo "== long steps in closed loop: outcomes per seed, replayed commands (docs/twin.md)"
  PYTHONPATH="$build/python" /usr/bin/python3 bench/long_steps_closed_loop.py 30
fi
echo "== modbus (60 s at 1000 requests/s)"
/usr/bin/python3 bench/modbus_bench.py "$build/apps/servopneu/servopneu" 60 1000
if [ -f web/bench-web.mjs ] || [ -x scripts/bench-web.sh ]; then
  echo "== operating window"
  bash scripts/bench-web.sh "$build" || true
fi
