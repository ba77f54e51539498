# Validation robots only (--seed 0), 27 states of LEG (default FL) x ROBOTS (default 100):
# sudden faults (the protocol's onsets) and faults from the start, for the π^f in $1 with the
# discriminator in $2 (model folders), written to $3_sudden.json and $3_start.json.
#   [LEG=HR] bash docs/benchmarks/sudden_pair/validate.sh FAULT_MODEL DISCRIMINATOR OUT_PREFIX [ROBOTS]
set -e
cd "$(dirname "$0")/../../.."
B=${FTCPG_BIN:-target/release/ftcpg}
R=${4:-100}
ev() { "$B" eval --controller ft-cpg --model models/healthy --fault-model "$1" --discriminator "$2" --leg "${LEG:-FL}" --seed 0 --json --states all --robots "$R" "${@:4}" > "$3"; }
ev "$1" "$2" "$3_sudden.json" --sudden
ev "$1" "$2" "$3_start.json"
