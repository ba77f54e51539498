#!/usr/bin/env bash
# Every table of docs/results.md on the test seed 1000 (robot r gets terrain 1000 + r; no
# choice of model, snapshot or recipe used it). Writes one JSON per table beside this script;
# `python3 docs/results/tables.py` prints the tables from them. Pass table names to re-run
# only those (e.g. `run.sh HR HL`).
set -euo pipefail
cd "$(dirname "$0")/../.."
B=${FTCPG:-target/release/ftcpg}
out=docs/results
eval_() { local name=$1; shift; "$B" eval --seed 1000 --json "$@" > "$out/$name.json"; }
pair() { echo --model models/healthy --fault-model "models/fault_$1" --discriminator "models/discriminator_$1"; }
run() {
  case $1 in
    FL | HR) eval_ "$1" --controller ft-cpg $(pair "$1") --leg "$1" --states all --robots 100 ;;
    FR) eval_ FR --controller ft-cpg $(pair FL) --leg FR --states all --robots 100 ;;
    HL) eval_ HL --controller ft-cpg $(pair HR) --leg HL --states all --robots 100 ;;
    *_baseline) eval_ "$1" --controller healthy --model models/healthy --leg "${1%_*}" --states all --robots 20 ;;
    *_no_residual) eval_ "$1" --controller ft-cpg $(pair "${1%%_*}") --leg "${1%%_*}" --states all --robots 20 --no-residual ;;
    *_no_fault_cpg) eval_ "$1" --controller ft-cpg $(pair "${1%%_*}") --leg "${1%%_*}" --states all --robots 20 --no-fault-cpg ;;
    *_oracle) eval_ "$1" --controller ft-cpg --oracle --model models/healthy --fault-model "models/fault_${1%_*}" --leg "${1%_*}" --states all --robots 20 ;;
    *_sudden) eval_ "$1" --controller ft-cpg $(pair "${1%_*}") --leg "${1%_*}" --states all --sudden --robots 100 ;;
    *) echo "unknown table $1" >&2; exit 2 ;;
  esac
}
tables=("$@")
[ ${#tables[@]} -gt 0 ] || tables=(FL HR FL_sudden HR_sudden FL_baseline HR_baseline FL_no_residual
  HR_no_residual FL_no_fault_cpg HR_no_fault_cpg FL_oracle HR_oracle FR HL)
for t in "${tables[@]}"; do
  start=$(date +%s)
  run "$t"
  echo "$t: $(( $(date +%s) - start )) s"
done
