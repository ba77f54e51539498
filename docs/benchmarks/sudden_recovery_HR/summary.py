"""Median / 95th-percentile recovery (s) and survival per state, ẑ against the true leg state."""
import json
import sys
from pathlib import Path

here = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent)
segments = {"3.25": "forward", "7.25": "sideways", "12.25": "turning"}
print("onset       state       ẑ: survival  median  p95   true state: survival  median  p95")
for at, segment in segments.items():
    runs = {m: json.loads((here / f"HR_at{at}_{m}.json").read_text())["states"]
            for m in ("discriminator", "oracle")}
    for disc, oracle in zip(runs["discriminator"], runs["oracle"]):
        cells = []
        for s in (disc, oracle):
            r = s["recovery"]
            t = [r.get(k) for k in ("median_seconds", "p95_seconds")]
            t = ["    –" if v is None else f"{v:5.2f}" for v in t]
            cells.append(f"{s['survival_pct']:5.0f} %  {t[0]}  {t[1]}")
        print(f"{at:>5} s {segment:<9} {disc['state']:<10}  {cells[0]}        {cells[1]}")
