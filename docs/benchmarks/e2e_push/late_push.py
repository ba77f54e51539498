# A 100 N push to the left for 20 steps, 200-500 steps after the FL calf locks at a standstill
# (lock at steps 700-800; `PUSH_N=0` for the drift without a push): the trunk's leftward travel
# in the 200 steps after it.
import os, json, subprocess, csv, tempfile, itertools
FTCPG = os.environ.get("FTCPG_BIN", "target/release/ftcpg")
TMP = tempfile.mkdtemp()
for L, D in itertools.product(range(700, 820, 20), [200, 350, 500]):
    P = L + D
    ev = [{"step": 100, "do": "command", "vx": 0.5, "vy": 0.0, "wz": 0.0},
          {"step": 700, "do": "command", "vx": 0.0, "vy": 0.0, "wz": 0.0},
          {"step": L, "do": "joint", "joint": "FL_calf", "health": "lock"},
          {"step": P, "do": "push", "fx": 0.0, "fy": float(os.environ.get("PUSH_N", "100")), "fz": 0.0, "steps": 20}]
    s = {"version": 1, "seed": 7, "terrain": "flat", "controller": "ft-cpg",
         "models": {"healthy": "bundled:healthy", "fault": {"model": "bundled:fault_FL", "scope": "FL"},
                    "discriminator": {"model": "bundled:discriminator_FL", "scope": "FL"}},
         "steps": P + 220, "events": ev}
    f = os.path.join(TMP, "sw.json"); c = os.path.join(TMP, "sw.csv")
    json.dump(s, open(f, "w"))
    out = subprocess.run([FTCPG, "replay", f, "--models", "models", "--json", "--csv", c], capture_output=True, text=True).stdout
    r = list(csv.DictReader(open(c)))
    dy = float(r[P + 200]["y"]) - float(r[P - 1]["y"])
    print(L, D, "dy %.3f" % dy, json.loads(out)["fell"], flush=True)
