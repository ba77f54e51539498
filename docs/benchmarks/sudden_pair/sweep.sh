#!/usr/bin/env bash
# The shipped discriminator recipe (configs/discriminator_FL.toml) at other [run] seeds: train
# from an empty folder, export, and evaluate with the shipped π^f on validation robots
# (--seed 0, 27 FL states x 100, sudden faults). Writes discriminator_FL_TAG_seedN_metrics.jsonl
# and FL_val100_TAG_seedN_sudden.json here; runs and models go to a temporary folder.
#   bash docs/benchmarks/sudden_pair/sweep.sh SEED...                 (TAG recipe)
# With a throwaway build of torque.patch.txt or motor_torque.patch.txt (the motors' torques
# after s^h in each step of the window, 850 inputs), built in a worktree, not this target dir:
#   git worktree add /tmp/wt HEAD && cd /tmp/wt && git apply PATCH
#   CARGO_TARGET_DIR=/tmp/wt_target cargo build --release -p ftcpg
#   FTCPG_BIN=/tmp/wt_target/release/ftcpg FTCPG_TAG=torque|motor_torque bash docs/benchmarks/sudden_pair/sweep.sh SEED...
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=${FTCPG_BIN:-target/release/ftcpg}
tag=${FTCPG_TAG:-recipe}
here=docs/benchmarks/sudden_pair
tmp=$(mktemp -d)
for s in "$@"; do
  printf 'extends = "%s/configs/discriminator_FL.toml"\n[run]\nseed = %s\n' "$PWD" "$s" > "$tmp/disc_s$s.toml"
  "$B" train --config "$tmp/disc_s$s.toml" --out "$tmp/run_s$s"
  "$B" export --run "$tmp/run_s$s" --out "$tmp/disc_s$s"
  cp "$tmp/run_s$s/metrics.jsonl" "$here/discriminator_FL_${tag}_seed${s}_metrics.jsonl"
  "$B" eval --controller ft-cpg --model models/healthy --fault-model models/fault_FL \
    --discriminator "$tmp/disc_s$s" --leg FL --seed 0 --json --states all --robots 100 --sudden \
    > "$here/FL_val100_${tag}_seed${s}_sudden.json"
  python3 "$here/summary.py" "$here/FL_val100_${tag}_seed${s}_sudden.json"
done
