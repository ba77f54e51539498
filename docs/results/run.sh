#!/usr/bin/env bash
# Every table of docs/results.md on the test seed 2027 (`ftcpg_eval::TEST_SEED`: each robot's
# terrain, command signs and physics come from (2027, robot); no choice of model, snapshot or
# recipe uses it, choices use seeds 0-99). Writes one JSON per table beside this script and
# Fig. 4 as docs/fig4_FL.svg; `python3 docs/results/tables.py` prints the tables from them.
# Pass table names to re-run only those (e.g. `run.sh HR HL`).
set -euo pipefail
cd "$(dirname "$0")/../.."
B=${FTCPG:-target/release/ftcpg}
out=docs/results
seed=2027
eval_() { local name=$1; shift; "$B" eval --seed $seed --json "$@" > "$out/$name.json"; }
pair() { echo --model models/healthy --fault-model "models/fault_$1" --discriminator "models/discriminator_$1"; }
run() {
  case $1 in
    FL | HR) eval_ "$1" --controller ft-cpg $(pair "$1") --leg "$1" --states all --robots 100 ;;
    FR) eval_ FR --controller ft-cpg $(pair FL) --leg FR --states all --robots 100 ;;
    HL) eval_ HL --controller ft-cpg $(pair HR) --leg HL --states all --robots 100 ;;
    *_baseline_pd) # the paper's Baseline [30] retrained: configs/baseline_pd.toml, healthy robots only
      eval_ "$1" --controller baseline-pd --model models/baseline_pd --leg "${1%%_*}" --states all --robots 100 --update-card ;;
    *_baseline) eval_ "$1" --controller healthy --model models/healthy --leg "${1%_*}" --states all --robots 20 ;;
    *_minus_residual) eval_ "$1" --controller ft-cpg $(pair "${1%%_*}") --leg "${1%%_*}" --states all --robots 20 --no-residual ;;
    *_minus_fault_cpg) eval_ "$1" --controller ft-cpg $(pair "${1%%_*}") --leg "${1%%_*}" --states all --robots 20 --no-fault-cpg ;;
    *_no_residual | *_no_fault_cpg) # the ablation retrained (models/fault_LEG_no_...), with the leg's discriminator
      eval_ "$1" --controller ft-cpg --model models/healthy --fault-model "models/fault_$1" \
        --discriminator "models/discriminator_${1%%_*}" --leg "${1%%_*}" --states all --robots 100 --update-card ;;
    *_oracle) eval_ "$1" --controller ft-cpg --oracle --model models/healthy --fault-model "models/fault_${1%_*}" --leg "${1%_*}" --states all --robots 20 ;;
    *_sudden) eval_ "$1" --controller ft-cpg $(pair "${1%_*}") --leg "${1%_*}" --states all --sudden --robots 100 ;;
    *_randomized) eval_ "$1" --controller ft-cpg $(pair "${1%_*}") --leg "${1%_*}" --states all --randomize --robots 100 ;;
    fig4) "$B" eval --seed $seed --controller ft-cpg $(pair FL) --leg FL --states 000,200,220,222 --robots 10 --plot docs/fig4_FL.svg > /dev/null ;;
    *) echo "unknown table $1" >&2; exit 2 ;;
  esac
}
tables=("$@")
[ ${#tables[@]} -gt 0 ] || tables=(FL HR FL_sudden HR_sudden FL_randomized HR_randomized FL_baseline_pd
  HR_baseline_pd FL_baseline HR_baseline FL_minus_residual HR_minus_residual FL_minus_fault_cpg HR_minus_fault_cpg
  FL_no_residual FL_no_fault_cpg FL_oracle HR_oracle FR HL fig4)
for t in "${tables[@]}"; do
  start=$(date +%s)
  run "$t"
  echo "$t: $(( $(date +%s) - start )) s"
done
