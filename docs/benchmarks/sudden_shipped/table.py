#!/usr/bin/env python3
"""Markdown tables of the sudden-fault protocol from FL.json and HR.json beside this script."""
import json
import pathlib

here = pathlib.Path(__file__).parent


def secs(v):
    return "–" if v is None else f"{v:.2f}"


for leg in ["FL", "HR"]:
    d = json.loads((here / f"{leg}.json").read_text())
    t = d["total"]
    worst = min(d["states"], key=lambda s: s["survival_pct"])
    below = [s["state"] for s in d["states"] if s["survival_pct"] < 99.0]
    slow = [s["state"] for s in d["states"] if (s["recovery"]["median_seconds"] or 99) > 1.0]
    print(f"### {leg}: {t['survival_pct']:.2f} % over {t['states']} states, RMSE avg {t['rmse_avg']:.3f}; "
          f"lowest {worst['state']} {worst['survival_pct']:.0f} %\n")
    print(f"States below 99 %: {', '.join(below) or 'none'}. Median recovery over 1 s: {', '.join(slow) or 'none'}.\n")
    print("| leg state | survival % | RMSE avg | recovered | median s | 95th pct s |")
    print("|---|---|---|---|---|---|")
    for s in d["states"]:
        r = s["recovery"]
        print(f"| {s['state']} | {s['survival_pct']:.0f} | {s['rmse_avg']:.3f} | {r['recovered']}/{r['robots']} "
              f"| {secs(r['median_seconds'])} | {secs(r['p95_seconds'])} |")
    print()
