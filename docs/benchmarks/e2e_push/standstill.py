import os
FTCPG = os.environ.get("FTCPG_BIN", "target/release/ftcpg")
import tempfile
TMP = tempfile.mkdtemp()
import json,subprocess,csv
falls=0;n=0;bad=[]
for L in range(700,1000,5):
    ev=[{"step":100,"do":"command","vx":0.5,"vy":0.0,"wz":0.0},
        {"step":700,"do":"command","vx":0.0,"vy":0.0,"wz":0.0},
        {"step":L,"do":"joint","joint":"FL_calf","health":"lock"}]
    s={"version":1,"seed":7,"terrain":"flat","controller":"ft-cpg",
     "models":{"healthy":"bundled:healthy","fault":{"model":"bundled:fault_FL","scope":"FL"},"discriminator":{"model":"bundled:discriminator_FL","scope":"FL"}},
     "steps":L+1000,"events":ev}
    json.dump(s,open(os.path.join(TMP, "st.json"),"w"))
    out=json.loads(subprocess.run([FTCPG,"replay",os.path.join(TMP, "st.json"),"--models","models","--json"],capture_output=True,text=True).stdout)
    n+=1
    if out["fell"]: falls+=1; bad.append(L)
print("locks",n,"falls",falls,bad)
