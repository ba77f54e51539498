#!/usr/bin/env bash
# The shipped discriminator recipe (configs/discriminator_FL.toml) at [run] seed N, each step's
# input s^h followed by the 12 motors' torques (73 + 12 = 85 per step, 850 per window), from a
# throwaway build of one of two patches (the schema's discriminator input becomes 850):
#   torque.patch.txt: the recorder and FtCpg push Sensors::torque, the torque the simulation
#     applies (zero for locked and for unpowered joints);          FTCPG_TAG=torque
#   motor_torque.patch.txt: they push a new Sensors::motor_torque, what a Go1 motor reports from
#     its current (the PD command for healthy and for locked joints, zero without power; the
#     physics is unchanged);                                        FTCPG_TAG=motor_torque
# Trains from an empty folder, exports and evaluates with the shipped π^f on validation robots
# (--seed 0, 27 FL states x 100, sudden faults). Build in a worktree, not this target dir:
#   git worktree add /tmp/wt HEAD && cd /tmp/wt && git apply PATCH
#   CARGO_TARGET_DIR=/tmp/wt_target cargo build --release -p ftcpg
#   FTCPG_BIN=/tmp/wt_target/release/ftcpg FTCPG_TAG=TAG bash docs/benchmarks/sudden_pair/torque_sweep.sh SEED...
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=${FTCPG_BIN:?a throwaway build of torque.patch.txt or motor_torque.patch.txt}
here=docs/benchmarks/sudden_pair
tmp=${FTCPG_TMP:-$(mktemp -d)}
tag=${FTCPG_TAG:-torque}
for s in "$@"; do
  printf 'extends = "%s/configs/discriminator_FL.toml"\n[run]\nseed = %s\n' "$PWD" "$s" > "$tmp/disc_s$s.toml"
  "$B" train --config "$tmp/disc_s$s.toml" --out "$tmp/${tag}_run_s$s"
  "$B" export --run "$tmp/${tag}_run_s$s" --out "$tmp/${tag}_disc_s$s"
  cp "$tmp/${tag}_run_s$s/metrics.jsonl" "$here/discriminator_FL_${tag}_seed${s}_metrics.jsonl"
  "$B" eval --controller ft-cpg --model models/healthy --fault-model models/fault_FL \
    --discriminator "$tmp/${tag}_disc_s$s" --leg FL --seed 0 --json --states all --robots 100 --sudden \
    > "$here/FL_val100_${tag}_seed${s}_sudden.json"
  python3 "$here/summary.py" "$here/FL_val100_${tag}_seed${s}_sudden.json"
done
