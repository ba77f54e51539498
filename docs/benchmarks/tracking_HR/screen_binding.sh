# The two states that decide between HR's tight-tracking π^f candidates, 300 validation robots
# each (--seed 0, robots 0-299): (2, 2, 2) from the start (survival) and (1, 1, 1) struck
# suddenly (median recovery), with the shipped discriminator's ẑ.
#   bash docs/benchmarks/tracking_HR/screen_binding.sh FAULT_MODEL OUT_PREFIX   # OUT_PREFIX_{start222,sudden111}.json
set -e
cd "$(dirname "$0")/../../.."
. docs/benchmarks/tracking_HR/eval_validation.sh
ev "$1" "$2_start222.json" --robots 300 --states 222
ev "$1" "$2_sudden111.json" --robots 300 --states 111 --sudden
