# HR's sudden-fault screen on validation robots (--seed 0): the six states whose median
# recovery missed 1 s and the healthy leg, 100 robots each, the shipped discriminator's ẑ.
#   bash docs/benchmarks/tracking_HR/screen.sh FAULT_MODEL OUT.json
set -e
cd "$(dirname "$0")/../../.."
. docs/benchmarks/tracking_HR/eval_validation.sh
ev "$1" "$2" --states 000,010,011,110,111,201,211 --robots 100 --sudden
