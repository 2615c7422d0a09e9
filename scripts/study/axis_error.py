# Per-axis position error of a TUM trajectory against a TUM ground truth (translation offset
# removed), plain python: axis_error.py GT.tum EST.tum [EVERY_N] prints x/y/z RMS about the mean.
import sys, bisect, math
def load(p):
    rows=[]
    for l in open(p):
        if l.startswith('#') or not l.strip(): continue
        v=[float(x) for x in l.split()]
        rows.append(v)
    return rows
gt=load(sys.argv[1]); est=load(sys.argv[2])
gt_t=[r[0] for r in gt]
pairs=[]
for r in est:
    t=r[0]; i=bisect.bisect_left(gt_t,t)
    if i<=0 or i>=len(gt): continue
    a,b=gt[i-1],gt[i]; w=(t-a[0])/(b[0]-a[0])
    g=[a[k]+(b[k]-a[k])*w for k in (1,2,3)]
    pairs.append((t,[r[1]-g[0],r[2]-g[1],r[3]-g[2]]))
n=len(pairs)
mean=[sum(p[1][k] for p in pairs)/n for k in range(3)]
rms=[math.sqrt(sum((p[1][k]-mean[k])**2 for p in pairs)/n) for k in range(3)]
print("n=%d  rms about mean (cm): x %.2f y %.2f z %.2f  |3d %.2f"%(n,*[100*x for x in rms],100*math.sqrt(sum(x*x for x in rms))))
if len(sys.argv)>3:
    for t,e in pairs[::int(sys.argv[3])]:
        print("%.2f %+.2f %+.2f %+.2f"%(t,*[100*(e[k]-mean[k]) for k in range(3)]))
