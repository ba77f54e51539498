#!/usr/bin/env bash
# Validation only (--seed 0: terrains 0..399; the test seed 1000 uses 1000..1099): HR's shipped
# pi^f with each discriminator, (2,2,2) x 400 robots and all 27 states x 40.
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=target/release/ftcpg
O=${OUT:-/tmp/disc_val}
mkdir -p $O
for d in "$@"; do
  n=$(basename $d)
  $B eval --controller ft-cpg --model models/healthy --fault-model models/fault_HR --discriminator $d \
    --leg HR --states 222 --robots 400 --seed 0 --json > $O/val400_222_$n.json 2>/dev/null
  $B eval --controller ft-cpg --model models/healthy --fault-model models/fault_HR --discriminator $d \
    --leg HR --states all --robots 40 --seed 0 --json > $O/val40_all_$n.json 2>/dev/null
  python3 -c "
import json
a=json.load(open('$O/val400_222_$n.json'))['total']['survival_pct']
b=json.load(open('$O/val40_all_$n.json'))
print('$d', '(2,2,2)x400:', a, 'all x40:', round(b['total']['survival_pct'],2), 'lowest:', min(s['survival_pct'] for s in b['states']))" | tee -a $O/summary.txt
done
