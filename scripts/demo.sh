#!/usr/bin/env bash
# The main job on the built-in twin (make demo): every experiment of the thesis on the twin,
# the robustness sweeps, and the report page that compares them and judges the claims.
set -euo pipefail
build=${1:-build}
bin="$build/apps/servopneu/servopneu"
out=out/demo
mkdir -p "$out"
for scenario in scenarios/open_loop/*.toml; do
  "$bin" run "$scenario" --out "$out/open_loop/$(basename "$scenario" .toml)"
done
"$bin" report scenarios/thesis --out "$out/report" \
  --sweep scenarios/robustness/default.toml --sweep scenarios/robustness/pid.toml \
  --sweep scenarios/robustness/smallest_step.toml \
  --compare scenarios/robustness/report_compare.toml
# Commissioning: one identification, and a small campaign of random twins (about a minute).
"$bin" identify scenarios/commissioning/dsnu25_pressure.toml --out "$out/identify/dsnu25_pressure"
"$bin" campaign --twins 4 --seed 1 --out "$out/campaign"
echo "demo: open $out/report/index.html in a browser (no server needed); campaign: $out/campaign/campaign.md"
