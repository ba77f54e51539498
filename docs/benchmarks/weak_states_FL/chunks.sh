# Resume RUN with CONFIG to iterations FIRST, FIRST+STEP, … LAST, copying the checkpoint to
# RUN/snapshots/N.bin after each chunk (the trainer records each command in RUN/commands.txt).
#   bash docs/benchmarks/weak_states_FL/chunks.sh RUN CONFIG FIRST LAST STEP
set -eo pipefail  # a killed or failed chunk stops here instead of being copied as finished
cd "$(dirname "$0")/../../.."
run=$1; cfg=$2
mkdir -p "$run/snapshots"
for n in $(seq "$3" "$5" "$4"); do
  target/release/ftcpg train --resume "$run" --config "$cfg" --iterations "$n" 2>&1 | tail -1
  cp "$run/checkpoint.bin" "$run/snapshots/$n.bin"
done
