#!/usr/bin/env bash
# HR pi^f fine-tune with a fixed step (/tmp/hr_ft.toml: config.toml here with LR = 1e-4 or 1e-5), chunks of STEP
# iterations from the shipped snapshot 11853 (run folder built as ../hr_finetune_contacts/finetune.sh
# says); each chunk scored on validation terrains only
# (--seed 0): (2,2,2) x 100 robots and all 27 states x 20.
set -euo pipefail
cd "$(dirname "$0")/../../.."
R=/tmp/hr_ft
B=target/release/ftcpg
step=${STEP:-150}
end=${END:-12453}
O=/tmp/hrft_out
mkdir -p $O
n=$(python3 -c "import json; print(max(json.loads(l)['iteration'] for l in open('$R/metrics.jsonl')))")
while [ "$n" -lt "$end" ]; do
  n=$((n + step))
  $B train --resume $R --config /tmp/hr_ft.toml --iterations $n > $O/train_$n.log 2>&1
  cp $R/checkpoint.bin $O/$n.bin
  rm -rf $O/model_$n && $B export --run $R --out $O/model_$n > /dev/null 2>&1
  for st in 222 all; do
    robots=100; [ $st = all ] && robots=20
    $B eval --controller ft-cpg --model models/healthy --fault-model $O/model_$n \
      --discriminator models/discriminator_HR --leg HR --states $st --robots $robots --seed 0 --json \
      > $O/val_${n}_$st.json 2>/dev/null
  done
  python3 -c "
import json
a=json.load(open('$O/val_${n}_222.json'))['total']['survival_pct']
b=json.load(open('$O/val_${n}_all.json'))
print($n, '222:', a, 'all:', round(b['total']['survival_pct'],2), 'min:', min(s['survival_pct'] for s in b['states']))" >> $O/summary.txt
done
