#!/usr/bin/env bash
# HR's slow recoveries from sudden faults: the shipped pair against the same π^f masked by the
# true leg state, for the states whose median recovery misses 1 s (docs/results.md) and the
# healthy leg, with the fault at one moment of each command segment (forward, sideways,
# turning) for every robot. Validation seed 0, 50 robots per state; writes JSON here and
# prints the median and 95th-percentile recovery per state.
#   docs/benchmarks/sudden_recovery_HR/run.sh [FTCPG]
set -euo pipefail
ftcpg=${1:-target/release/ftcpg}
here=$(dirname "$0")
states=000,010,011,110,111,201,211
for at in 3.25 7.25 12.25; do
  for mask in discriminator oracle; do
    flag=(--discriminator models/discriminator_HR)
    [ "$mask" = oracle ] && flag=(--oracle)
    "$ftcpg" eval --controller ft-cpg --model models/healthy --fault-model models/fault_HR \
      "${flag[@]}" --leg HR --seed 0 --json --states "$states" --robots 50 --fault-at "$at" \
      > "$here/HR_at${at}_${mask}.json"
  done
done
python3 "$here/summary.py" "$here"
