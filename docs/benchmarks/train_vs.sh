#!/usr/bin/env bash
# `ftcpg bench train` of two builds in the same minutes, alternating: baseline, new, baseline,
# new, ... for each config. Prints one JSON report per run (with "binary" and "round" added)
# and then the per-config medians and the new/baseline ratio of samples_per_second.
#
#   docs/benchmarks/train_vs.sh BASELINE_FTCPG NEW_FTCPG ROUNDS ITERATIONS CONFIG...
#
# A baseline build of a commit: git worktree add /tmp/base REV && (cd /tmp/base && cargo build
# --release -p ftcpg), then /tmp/base/target/release/ftcpg.
set -euo pipefail
base=$1 new=$2 rounds=$3 iterations=$4
shift 4
out=$(mktemp)
for config in "$@"; do
  for round in $(seq 1 "$rounds"); do
    for which in baseline new; do
      bin=$base
      [ "$which" = new ] && bin=$new
      "$bin" bench train --config "$config" --iterations "$iterations" --json |
        python3 -c "import json,sys; r=json.load(sys.stdin); r['binary']='$which'; r['round']=$round; print(json.dumps(r))" |
        tee -a "$out"
    done
  done
done
python3 - "$out" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
summary = {}
for config in dict.fromkeys(r["config"] for r in runs):
    row = {}
    for which in ("baseline", "new"):
        rs = [r for r in runs if r["config"] == config and r["binary"] == which]
        row[which] = {k: statistics.median(r[k] for r in rs) for k in
                      ("samples_per_second", "collect_samples_per_second", "learn_samples_per_second")}
    row["ratio"] = row["new"]["samples_per_second"] / row["baseline"]["samples_per_second"]
    row["cpu_model"] = runs[-1]["cpu_model"]
    summary[config] = row
print(json.dumps({"summary": summary}))
PY
