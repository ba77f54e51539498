"""One line per `ftcpg eval --json` record: survival, falls, the states below 99 % and the
largest median recovery time, with the states whose median is over 1 s.  python3 docs/benchmarks/sudden_pair/summary.py FILE.json ..."""

import json
import sys

for path in sys.argv[1:]:
    with open(path) as f:
        record = json.load(f)
    states = record["states"]
    falls = sum(round(s["robots"] * (100 - s["survival_pct"]) / 100) for s in states)
    robots = sum(s["robots"] for s in states)
    low = sorted((s["survival_pct"], s["state"]) for s in states if s["survival_pct"] < 99)
    medians = [s["recovery"]["median_seconds"] for s in states if s.get("recovery")]
    slow = [s["state"] for s in states if s.get("recovery") and s["recovery"]["median_seconds"] > 1]
    worst = ", ".join(f"{name} {pct:g} %" for pct, name in low[:4])
    recovery = f", median recovery ≤ {max(medians):.2f} s" if medians else ""
    if medians:
        recovery += f", {len(slow)} states > 1 s ({', '.join(slow)})"
    print(
        f"{path}: {record['total']['survival_pct']:.2f} %, {falls} falls / {robots}, "
        f"{len(low)} states < 99 % ({worst}){recovery}"
    )
