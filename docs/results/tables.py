#!/usr/bin/env python3
"""docs/results.md's tables from the JSON records beside this script (run.sh makes them).

`tables.py` prints every table, `tables.py FL HR_sudden` only those; `tables.py --update
docs/results.md` rewrites each block between `<!-- table: NAME -->` and `<!-- /table -->` there
from the records, so the page always shows what the records hold."""
import contextlib
import io
import json
import pathlib
import re
import sys

here = pathlib.Path(__file__).parent


def load(name):
    return json.loads((here / f"{name}.json").read_text())


def pct(v):
    return f"{v:.2f}"


def wilson(survived, n, z=1.959963984540054):
    """The 95 % Wilson interval in percent, as `ftcpg eval` computes it (records made before
    that field existed lack it)."""
    p = survived / n
    d = 1 + z * z / n
    centre, half = (p + z * z / (2 * n)) / d, z * (p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5 / d
    return [100 * max(centre - half, 0.0), 100 * min(centre + half, 1.0)]


def ci(s):
    lo, hi = s.get("survival_ci95_pct") or wilson(round(s["survival_pct"] * s["robots"] / 100), s["robots"])
    return f"{lo:.1f}–{hi:.1f}"


def secs(v):
    return "–" if v is None else f"{v:.2f}"


def by_joints(d):
    print("| faulty joints | states | survival % | RMSE v_x | RMSE v_y | RMSE ω_z | RMSE avg |")
    print("|---|---|---|---|---|---|---|")
    for g in d["groups"] + [dict(d["total"], faulty_joints="all")]:
        r = g["rmse"]
        print(f"| {g['faulty_joints']} | {g['states']} | {pct(g['survival_pct'])} | {r[0]:.4f} | "
              f"{r[1]:.4f} | {r[2]:.4f} | {g['rmse_avg']:.4f} |")
    print()


def per_state(d, rows=None):
    rows = d["states"] if rows is None else rows
    print("| leg state | survival % | 95 % interval | RMSE v_x | RMSE v_y | RMSE ω_z | RMSE avg | falls at (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for s in rows:
        r = s["rmse"]
        falls = ", ".join(f"{f['at_s']:.1f}" for f in s["falls"]) or "–"
        print(f"| {s['state']} | {s['survival_pct']:.0f} | {ci(s)} | {r[0]:.4f} | {r[1]:.4f} | "
              f"{r[2]:.4f} | {s['rmse_avg']:.4f} | {falls} |")
    print()


def seed_text(d):
    kind = d.get("seed_set")
    return f"{kind} seed {d['seed']}" if kind in ("test", "validation") else f"seed {d['seed']}"


def headline(d):
    t = d["total"]
    worst = min(d["states"], key=lambda s: s["survival_pct"])
    below = [s["state"] for s in d["states"] if s["survival_pct"] < 99.0]
    faulty = [s["rmse_avg"] for s in d["states"] if s["faulty_joints"] > 0]
    lowest = (f"every state 100 %" if worst["survival_pct"] == 100.0 else
              f"lowest {worst['state']} {worst['survival_pct']:.0f} %; states below 99 %: {', '.join(below) or 'none'}")
    extra = ", robots randomised" if d.get("randomized") else ""
    print(f"{d['leg']}, {d['robots_per_state']} robots per state, {seed_text(d)}{extra}: "
          f"**{pct(t['survival_pct'])} %** over {t['states']} states; {lowest}; "
          f"mean RMSE avg of the faulty states {sum(faulty) / len(faulty):.3f}.\n")


def from_start(d):
    """Tables I/II: the groups, then only the states that miss ≥ 99 % (the JSON has all 27)."""
    headline(d)
    by_joints(d)
    below = [s for s in d["states"] if s["survival_pct"] < 99.0]
    if below:
        print("States below 99 %:\n")
        per_state(d, below)


def summary(d):
    """One line per record, and the states below 99 % if there are any (the JSON has the rest)."""
    headline(d)
    below = [s for s in d["states"] if s["survival_pct"] < 99.0]
    if below:
        per_state(d, below)


def sudden(d):
    headline(d)
    slow = [s["state"] for s in d["states"] if (s["recovery"]["median_seconds"] or 99) > 1.0]
    print(f"Median recovery over 1 s: {', '.join(slow) or 'none'}. "
          f"Recovered: {sum(s['recovery']['recovered'] for s in d['states'])} of "
          f"{sum(s['recovery']['robots'] for s in d['states'])} robots; median recovery per state "
          f"{min(secs(s['recovery']['median_seconds']) for s in d['states'])}–"
          f"{max(secs(s['recovery']['median_seconds']) for s in d['states'])} s.\n")
    by_joints(d)
    missed = [s for s in d["states"]
              if s["survival_pct"] < 99.0 or (s["recovery"]["median_seconds"] or 99) > 1.0]
    if not missed:
        return
    if len(missed) > 8:
        print("States that miss a target (survival ≥ 99 %, median recovery ≤ 1 s), survival % and "
              "median recovery s: " + " · ".join(
                  f"{s['state']} {s['survival_pct']:.0f}, {secs(s['recovery']['median_seconds'])}"
                  for s in missed) + ".\n")
        return
    print("States that miss a target (survival ≥ 99 %, median recovery ≤ 1 s):\n")
    print("| leg state | survival % | 95 % interval | RMSE avg | recovered | median s | 95th pct s | falls at (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for s in missed:
        r = s["recovery"]
        falls = ", ".join(f"{f['at_s']:.1f}" for f in s["falls"]) or "–"
        print(f"| {s['state']} | {s['survival_pct']:.0f} | {ci(s)} | {s['rmse_avg']:.3f} | "
              f"{r['recovered']}/{r['robots']} | {secs(r['median_seconds'])} | {secs(r['p95_seconds'])} | {falls} |")
    print()


PAPER = {  # Tables I and II of the paper: survival %, RMSE avg for 0-3 faulty joints and "Avg".
    ("FL", "baseline"): ([100.00, 66.67, 31.08, 24.25, 40.67], [0.1720, 0.3540, 0.4235, 0.4715]),
    ("FL", "no_residual"): ([100.00, 43.33, 27.42, 12.38, 27.71], [0.2062, 0.4310, 0.4471, 0.4592]),
    ("FL", "no_fault_cpg"): ([100.00, 69.33, 45.17, 24.63, 46.38], [0.2205, 0.3001, 0.3605, 0.4005]),
    ("FL", "ft_cpg"): ([100.00, 100.00, 100.00, 100.00, 100.00], [0.1706, 0.1711, 0.1808, 0.1906]),
    ("HR", "baseline"): ([100.00, 63.50, 55.17, 39.88, 52.85], [0.1720, 0.3980, 0.4517, 0.4409]),
    ("HR", "no_residual"): ([100.00, 40.67, 25.58, 16.00, 27.42], [0.2062, 0.5141, 0.4712, 0.4538]),
    ("HR", "no_fault_cpg"): ([100.00, 48.33, 36.92, 18.83, 34.38], [0.2205, 0.3460, 0.3871, 0.3835]),
    ("HR", "ft_cpg"): ([100.00, 100.00, 100.00, 100.00, 100.00], [0.1706, 0.1656, 0.1704, 0.1781]),
}
COLUMNS = [  # (record suffix, paper column, heading); a record that is missing is left out.
    ("baseline_pd", "baseline", "baseline: joint-position policy"),
    ("baseline", "baseline", "baseline: π^h alone"),
    ("no_residual", "no_residual", "no residual Δq, retrained"),
    ("minus_residual", "no_residual", "FT-CPG − Δq at evaluation"),
    ("no_fault_cpg", "no_fault_cpg", "no fault CPG input, retrained"),
    ("minus_fault_cpg", "no_fault_cpg", "FT-CPG − CPG offsets at evaluation"),
    ("ft_cpg", "ft_cpg", "FT-CPG"),
]


def columns(leg):
    def record(suffix):
        path = here / (f"{leg}_{suffix}.json" if suffix != "ft_cpg" else f"{leg}.json")
        return json.loads(path.read_text()) if path.exists() else None

    cols = [(paper, head, r) for suffix, paper, head in COLUMNS if (r := record(suffix))]
    print("Robots per state: " + ", ".join(f"{head} {r['robots_per_state']}" for _, head, r in cols) + ".\n")
    head = " | ".join(h for _, h, _ in cols)
    for what in ["survival", "rmse"]:
        print(f"{'Survival %' if what == 'survival' else 'RMSE avg'}, ours (paper's):\n")
        print(f"| faulty joints ({leg}) | {head} |")
        print("|---|" + "---|" * len(cols))
        rows = range(5) if what == "survival" else range(4)
        for k in rows:
            cells = []
            for paper, _, run in cols:
                groups = run["groups"]
                surv, rmse = PAPER[(leg, paper)]
                if what == "survival":
                    ours = (sum(g["survival_pct"] for g in groups[1:]) / 3 if k == 4
                            else groups[k]["survival_pct"])
                    cells.append(f"{ours:.2f} ({surv[k]:.2f})")
                else:
                    cells.append(f"{groups[k]['rmse_avg']:.4f} ({rmse[k]:.4f})")
            print(f"| {'avg' if k == 4 else k} | " + " | ".join(cells) + " |")
        print()


TABLES = {
    "FL": lambda: from_start(load("FL")),
    "HR": lambda: from_start(load("HR")),
    "FL_states": lambda: per_state(load("FL")),
    "HR_states": lambda: per_state(load("HR")),
    "FL_columns": lambda: columns("FL"),
    "HR_columns": lambda: columns("HR"),
    "FL_sudden": lambda: sudden(load("FL_sudden")),
    "HR_sudden": lambda: sudden(load("HR_sudden")),
    "FL_randomized": lambda: summary(load("FL_randomized")),
    "HR_randomized": lambda: summary(load("HR_randomized")),
    "FL_oracle": lambda: summary(load("FL_oracle")),
    "HR_oracle": lambda: summary(load("HR_oracle")),
    "FR": lambda: summary(load("FR")),
    "HL": lambda: summary(load("HL")),
}

def rendered(name):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        TABLES[name]()
    return out.getvalue()


if sys.argv[1:2] == ["--update"]:
    page = pathlib.Path(sys.argv[2])
    block = re.compile(r"(<!-- table: (\w+) -->\n).*?(<!-- /table -->)", re.S)
    text = block.sub(lambda m: m[1] + "\n" + rendered(m[2]) + m[3], page.read_text())
    page.write_text(text)
else:
    for name in sys.argv[1:] or TABLES:
        print(f"<!-- {name} -->\n")
        print(rendered(name), end="")
