# Validation robots only (--seed 0), 27 states x 40, with the shipped FL discriminator:
# sudden faults (the protocol's onsets) and faults from the start, for the candidate in $1
# (a model folder), written to $2_sudden.json and $2_start.json.
set -e
cd "$(dirname "$0")/../../.."
B=${FTCPG_BIN:-target/release/ftcpg}
ev() { "$B" eval --controller ft-cpg --model models/healthy --fault-model "$1" --discriminator models/discriminator_FL --leg FL --seed 0 --json --states all --robots 40 "${@:3}" > "$2"; }
ev "$1" "$2_sudden.json" --sudden
ev "$1" "$2_start.json"
