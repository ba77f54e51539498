#!/usr/bin/env bash
# Fine-tune HR's pi^f on the new contacts in chunks; after each chunk keep the checkpoint and
# score it on validation terrains (--seed 0: terrains 0..99; the test seed 1000 is untouched).
# Appends "ITERATION 222: % all: % min: %" to /tmp/hrsnap/summary.txt (kept here as summary.txt).
#
# The run folder was made from the shipped model's run at commit 0551886:
#   git archive 0551886 runs/fault_HR_fall_penalty | tar -x -C /tmp/hrsrc
#   cp /tmp/hrsrc/runs/fault_HR_fall_penalty/{commands.txt,config.toml,healthy_policy.nnef.tar} R/
#   cp /tmp/hrsrc/runs/fault_HR_fall_penalty/snapshots/11853.bin R/checkpoint.bin  # the shipped pi^f
#   metrics.jsonl cut to iterations <= 11853; commands.txt without its 11953 chunk;
#   curriculum.json with zero counts at iteration 11853 (the saved counts were of 11863)
# then run as: STEP=150 END=20000 bash finetune.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."
R=runs/fault_HR_contacts
B=target/release/ftcpg
step=${STEP:-150}
end=${END:-14000}
mkdir -p /tmp/hrsnap
n=$(python3 -c "import json; print(max(json.loads(l)['iteration'] for l in open('$R/metrics.jsonl')))")
while [ "$n" -lt "$end" ]; do
  n=$((n + step))
  $B train --resume $R --config configs/fault_HR_fall_penalty.toml --iterations $n > /tmp/hrsnap/train_$n.log 2>&1
  cp $R/checkpoint.bin /tmp/hrsnap/$n.bin
  rm -rf /tmp/hrsnap/model_$n && $B export --run $R --out /tmp/hrsnap/model_$n > /dev/null 2>&1
  for st in 222 all; do
    robots=100; [ $st = all ] && robots=20
    $B eval --controller ft-cpg --model models/healthy --fault-model /tmp/hrsnap/model_$n \
      --discriminator models/discriminator_HR --leg HR --states $st --robots $robots --seed 0 --json \
      > /tmp/hrsnap/val_${n}_$st.json 2>/dev/null
  done
  python3 -c "
import json
a=json.load(open('/tmp/hrsnap/val_${n}_222.json'))['total']['survival_pct']
b=json.load(open('/tmp/hrsnap/val_${n}_all.json'))
print($n, '222:', a, 'all:', round(b['total']['survival_pct'],2), 'min:', min(s['survival_pct'] for s in b['states']))" >> /tmp/hrsnap/summary.txt
done
