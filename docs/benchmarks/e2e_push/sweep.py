import os
FTCPG = os.environ.get("FTCPG_BIN", "target/release/ftcpg")
import tempfile
TMP = tempfile.mkdtemp()
import json,subprocess,csv,sys,itertools
res=[]
for L,G in itertools.product(range(700,800,12),[60,300]):
    P=L+100+G+40
    ev=[{"step":100,"do":"command","vx":0.5,"vy":0.0,"wz":0.0},
        {"step":700,"do":"command","vx":0.0,"vy":0.0,"wz":0.0},
        {"step":L,"do":"joint","joint":"FL_calf","health":"lock"},
        {"step":L+100,"do":"guard","leg":"FR"},
        {"step":L+100+G,"do":"guard","leg":"FL"},
        {"step":P,"do":"push","fx":0.0,"fy":100.0,"fz":0.0,"steps":20}]
    s={"version":1,"seed":7,"terrain":"flat","controller":"ft-cpg",
     "models":{"healthy":"bundled:healthy","fault":{"model":"bundled:fault_FL","scope":"FL"},"discriminator":{"model":"bundled:discriminator_FL","scope":"FL"}},
     "steps":P+220,"events":ev}
    json.dump(s,open(os.path.join(TMP, "sw.json"),"w"))
    out=subprocess.run([FTCPG,"replay",os.path.join(TMP, "sw.json"),"--models","models","--json","--csv",os.path.join(TMP, "sw.csv")],capture_output=True,text=True).stdout
    r=list(csv.DictReader(open(os.path.join(TMP, "sw.csv"))))
    dy=float(r[P+200]["y"])-float(r[P-1]["y"])
    print(L,G,"dy %.3f"%dy,"minz %.3f"%min(float(x["z"]) for x in r[L:]),json.loads(out)["fell"],flush=True)
