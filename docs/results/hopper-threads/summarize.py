# The table of docs/distributed.md from the window's files: per run and phase, the median over the repeats of
# iterations 1 and 2 (iteration 0 warms up) of each --profile phase, and the process times.
import glob
import os
import re
import statistics
rows={}
for f in sorted(glob.glob('*/*.profile')):
    who=os.path.dirname(f); name=os.path.basename(f)[:-8]; phase,mode,rep=name.split('-')
    for line in open(f):
        m=re.search(r'iteration (\d+), (\d) rank.*?(\d+) steps: rollout ([\d.]+) s \(env stepping ([\d.]+) s\), advantages ([\d.]+) s, critic ([\d.]+) s, policy ([\d.]+) s, (?:of which per-copy work over the threads ([\d.]+) s, )?(?:of which )?exchanges and reductions ([\d.]+) s', line)
        if not m or m.group(1)=='0': continue
        v=[float(x) if x is not None else float('nan') for x in m.groups()[3:]]
        rows.setdefault((who,phase,mode),[]).append([sum(v[0:1]+v[2:5])]+v)
    t=open(f[:-8]+'.time').read().split()
    rows.setdefault((who,phase,mode,'proc'),[]).append([float(x) for x in t[-3:]])
print('| binary | phase | run | s/iteration | rollout (env) | advantages | critic | policy | per-copy | exchanges | process wall, user+sys |')
print('|---|---|---|---|---|---|---|---|---|---|---|')
base={}
keys=sorted((k for k in rows if len(k)==3), key=lambda k:(k[0],k[1],{'t1':0,'t2':1,'r1':2,'r2':3}[k[2]]))
for key in keys:
    r=rows[key]; med=[statistics.median(c) for c in zip(*r)]
    p=rows[key+('proc',)]; wall=statistics.median(x[0] for x in p); cpu=statistics.median(x[1]+x[2] for x in p)
    if key[2]=='t1': base[key[:2]]=med[0]
    sp=base.get(key[:2],med[0])/med[0]
    print(f'| {key[0]} | {key[1]} | {key[2]} | {med[0]:.3f} ({sp:.2f}x) | {med[1]:.3f} ({med[2]:.3f}) | {med[3]:.3f} | {med[4]:.3f} | {med[5]:.3f} | {med[6]:.3f} | {med[7]:.4f} | {wall:.2f} s, {cpu:.2f} s |')
