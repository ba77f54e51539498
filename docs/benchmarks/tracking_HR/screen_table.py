"""summary.txt: one row per π^f screened, from NAME_screen.json (screen.sh, sudden) and, where
there is one, NAME_start3.json (screen_start.sh, from the start).
  python3 docs/benchmarks/tracking_HR/screen_table.py > docs/benchmarks/tracking_HR/summary.txt"""
import glob, json, os

here = os.path.dirname(os.path.abspath(__file__))


def load(name, kind):
    p = os.path.join(here, f"{name}_{kind}.json")
    return json.load(open(p))["states"] if os.path.exists(p) else None


def falls(states):
    return sum(len(s["falls"]) for s in states)


names = sorted({os.path.basename(p).rsplit("_", 1)[0] for k in ("screen", "start3") for p in glob.glob(os.path.join(here, f"*_{k}.json"))})
print("π^f | sudden falls / 700 | medians of the six states (s) | lowest survival % | states < 99 % | "
      "medians > 1 s | from the start (0, 2, 0), (1, 0, 1), (2, 2, 2) survival % | falls / 300")
for n in names:
    sud = load(n, "screen")
    start = load(n, "start3")
    st = " / ".join(f"{s['survival_pct']:.0f}" for s in start) if start else "–"
    if sud is None:
        print(f"{n} | – | – | – | – | – | {st} | {falls(start)}")
        continue
    six = [s for s in sud if s["state"] != "(0, 0, 0)"]
    med = [s["recovery"]["median_seconds"] for s in six]
    low = [s["state"] for s in sud if s["survival_pct"] < 99]
    slow = [s["state"] for s in six if s["recovery"]["median_seconds"] > 1]
    print(f"{n} | {falls(sud)} | {min(med):.2f}–{max(med):.2f} | {min(s['survival_pct'] for s in sud):.0f} | "
          f"{', '.join(low) or '–'} | {', '.join(slow) or '–'} | {st} | {falls(start) if start else '–'}")
