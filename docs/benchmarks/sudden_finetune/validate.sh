#!/usr/bin/env bash
# Validation only (--seed 0: terrains 0..399; the test seed 1000 uses 1000..1099): fault
# policy candidates for LEG (FL or HR), each with the shipped discriminator of that leg, on the
# sudden-fault protocol and with faults from the start, 27 states x 40 robots, plus (2,2,2) x
# 400 from the start. Usage: LEG=HR validate.sh MODEL_DIR...
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=${FTCPG:-target/release/ftcpg}
L=${LEG:?set LEG to FL or HR}
O=${OUT:-docs/benchmarks/sudden_finetune}
ev() {
  "$B" eval --controller ft-cpg --model models/healthy --fault-model "$1" \
    --discriminator "models/discriminator_$L" --leg "$L" --seed 0 --json "${@:3}" > "$2" 2>/dev/null
}
for m in "$@"; do
  n=$(basename "$m")
  ev "$m" "$O/${L}_val40_sudden_$n.json" --states all --robots 40 --sudden
  ev "$m" "$O/${L}_val40_start_$n.json" --states all --robots 40
  ev "$m" "$O/${L}_val400_222_$n.json" --states 222 --robots 400
  for f in sudden_val40 start_val40 222_val400; do
    mode=${f%%_*} size=${f#*_}
    python3 - "$O/${L}_${size}_${mode}_$n.json" "$m $L $mode x${size#val}" <<'PY' | tee -a "$O/summary_$L.txt"
import json, sys
d = json.load(open(sys.argv[1]))
low = sorted(d["states"], key=lambda s: s["survival_pct"])[:4]
falls = sum(len(s["falls"]) for s in d["states"])
print(sys.argv[2], round(d["total"]["survival_pct"], 2), "falls", falls,
      "lowest", [(s["state"], s["survival_pct"]) for s in low])
PY
  done
done
