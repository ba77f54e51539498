"""Per state of each `ftcpg eval --json` record: survival %, median and p95 recovery (s) where
there is an onset, RMSE.
  python3 docs/benchmarks/tracking_HR/screen_summary.py FILE.json ..."""
import json,sys
for p in sys.argv[1:]:
    d=json.load(open(p))
    print(p, round(d['total']['survival_pct'],2))
    for s in d['states']:
        r=s.get('recovery')  # absent from the start: there is no onset to recover from
        rec=['med',round(r['median_seconds'],2),'p95',round(r['p95_seconds'],2)] if r else []
        print('  ',s['state'],s['survival_pct'],*rec,'rmse',[round(x,3) for x in s['rmse']])
