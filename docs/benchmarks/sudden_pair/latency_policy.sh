#!/usr/bin/env bash
# FL's latency-trained π^f (configs/experiments/fault_FL_sudden_delay.toml) made again from the
# shipped π^f's run, then judged with the true leg state k policy steps late on validation
# robots (--seed 0, 27 states x 100, sudden faults). DELAY_BIN is a build of this tree with
# oracle_delay.patch.txt applied (git apply, cargo build --release -p ftcpg, copy the binary,
# git checkout the file). Writes FL_val100_delay6600_retrain_oracle_delay{6,0}_sudden.json here.
#   DELAY_BIN=/tmp/ftcpg_delay bash docs/benchmarks/sudden_pair/latency_policy.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=${FTCPG_BIN:-target/release/ftcpg}
here=docs/benchmarks/sudden_pair
tmp=$(mktemp -d)
git archive 5ea6d77 runs/fault_FL | tar -x -C "$tmp"
R=$tmp/runs/fault_FL
for it in 6300 6400 6500 6600; do
  "$B" train --resume "$R" --config configs/experiments/fault_FL_sudden_delay.toml --iterations "$it"
  cp "$R/checkpoint.bin" "$R/snapshots/$it.bin"
done
"$B" export --run "$R" --out "$tmp/fault_FL_delay6600" --average "$R/snapshots/6300.bin" \
  --average "$R/snapshots/6400.bin" --average "$R/snapshots/6500.bin"
for k in 6 0; do
  FTCPG_ORACLE_DELAY=$k "$DELAY_BIN" eval --controller ft-cpg --oracle --model models/healthy \
    --fault-model "$tmp/fault_FL_delay6600" --leg FL --seed 0 --json --states all --robots 100 \
    --sudden > "$here/FL_val100_delay6600_retrain_oracle_delay${k}_sudden.json"
done
python3 "$here/summary.py" "$here"/FL_val100_delay6600_retrain_oracle_delay*_sudden.json
