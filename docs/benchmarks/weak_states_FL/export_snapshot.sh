# Export RUN's snapshot N (averaged with snapshots AVG… when given) to the model folder OUT.
#   bash docs/benchmarks/weak_states_FL/export_snapshot.sh RUN N OUT [AVG…]
set -e
cd "$(dirname "$0")/../../.."
run=$1; n=$2; out=$3; shift 3
tmp=$(mktemp -d)
mkdir "$tmp/run"
find "$run" -maxdepth 1 -type f -exec cp {} "$tmp/run/" \;
cp "$run/snapshots/$n.bin" "$tmp/run/checkpoint.bin"
avg=()
for a in "$@"; do avg+=(--average "$run/snapshots/$a.bin"); done
rm -rf "$out"
target/release/ftcpg export --run "$tmp/run" --out "$out" "${avg[@]}" | tail -1
rm -rf "$tmp"
