#!/usr/bin/env bash
# The main job on the built-in twin (make demo): the thesis's experiments and their report.
set -euo pipefail
build=${1:-build}
bin="$build/apps/servopneu/servopneu"
out=out/demo
mkdir -p "$out"
for scenario in scenarios/open_loop/*.toml; do
  name=$(basename "$scenario" .toml)
  "$bin" run "$scenario" --out "$out/$name"
done
echo "demo: results in $out/"
