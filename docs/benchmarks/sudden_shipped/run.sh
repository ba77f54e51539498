#!/usr/bin/env bash
# The sudden-fault protocol on the shipped FT-CPG models, 27 states x 100 robots per leg, on
# the test seed 1000 (no choice used it). Writes FL.json and HR.json beside this script.
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=docs/benchmarks/sudden_shipped
for leg in FL HR; do
  target/release/ftcpg eval --controller ft-cpg --model models/healthy \
    --fault-model "models/fault_$leg" --discriminator "models/discriminator_$leg" \
    --leg "$leg" --states all --sudden --robots 100 --seed 1000 --json > "$out/$leg.json"
done
