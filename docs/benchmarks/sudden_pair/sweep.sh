#!/usr/bin/env bash
# The shipped discriminator recipe (configs/discriminator_FL.toml) at other [run] seeds: train
# from an empty folder, export, and evaluate with the shipped π^f on validation robots
# (--seed 0, 27 FL states x 100, sudden faults). Writes discriminator_FL_recipe_seedN_metrics.jsonl
# and FL_val100_recipe_seedN_sudden.json here; runs and models go to a temporary folder.
#   bash docs/benchmarks/sudden_pair/sweep.sh SEED...
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=${FTCPG_BIN:-target/release/ftcpg}
here=docs/benchmarks/sudden_pair
tmp=$(mktemp -d)
for s in "$@"; do
  printf 'extends = "%s/configs/discriminator_FL.toml"\n[run]\nseed = %s\n' "$PWD" "$s" > "$tmp/disc_s$s.toml"
  "$B" train --config "$tmp/disc_s$s.toml" --out "$tmp/run_s$s"
  "$B" export --run "$tmp/run_s$s" --out "$tmp/disc_s$s"
  cp "$tmp/run_s$s/metrics.jsonl" "$here/discriminator_FL_recipe_seed${s}_metrics.jsonl"
  "$B" eval --controller ft-cpg --model models/healthy --fault-model models/fault_FL \
    --discriminator "$tmp/disc_s$s" --leg FL --seed 0 --json --states all --robots 100 --sudden \
    > "$here/FL_val100_recipe_seed${s}_sudden.json"
  python3 "$here/summary.py" "$here/FL_val100_recipe_seed${s}_sudden.json"
done
