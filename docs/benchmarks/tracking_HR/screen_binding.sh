# The two states that decide between HR's tight-tracking π^f candidates, 300 validation robots
# each (--seed 0, robots 0-299): (2, 2, 2) from the start (survival) and (1, 1, 1) struck
# suddenly (median recovery), with the shipped discriminator's ẑ.
#   bash docs/benchmarks/tracking_HR/screen_binding.sh FAULT_MODEL OUT_PREFIX   # OUT_PREFIX_{start222,sudden111}.json
set -e
cd "$(dirname "$0")/../../.."
ev() { "${FTCPG_BIN:-target/release/ftcpg}" eval --controller ft-cpg --model models/healthy --fault-model "$1" \
  --discriminator models/discriminator_HR --leg HR --seed 0 --json --robots 300 "${@:3}" > "$2"; }
ev "$1" "$2_start222.json" --states 222
ev "$1" "$2_sudden111.json" --states 111 --sudden
