# HR's from-the-start screen on validation robots (--seed 0): the three states in which the
# safe arm's average 14412-14712 fell walking sideways, 100 robots each, the shipped
# discriminator's ẑ. The robots are those of validate.sh's from-the-start run in these states.
#   bash docs/benchmarks/tracking_HR/screen_start.sh FAULT_MODEL OUT.json
set -e
cd "$(dirname "$0")/../../.."
. docs/benchmarks/tracking_HR/eval_validation.sh
ev "$1" "$2" --states 020,101,222 --robots 100
