#!/usr/bin/env python3
"""Exact against rigid exports: per capture and run (independent, constrained, torque), how many
joints the default export writes as moving, and how far each export is from the simulation.
  cargo build --release && scripts/export-survey.py FILE.bvh...   (MOCAPSIM_BIN overrides the binary)
Output layout: docs/measurements/exports_exact_2026-12-21.txt."""
import subprocess, sys, csv, os, tempfile, json, shutil
B=os.environ.get('MOCAPSIM_BIN', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'target', 'release', 'mocapsim'))
files=sys.argv[1:]
def pos(path):
    d={}
    with open(path) as f:
        r=csv.reader(f); next(r)
        for row in r: d[(int(row[0]),row[2])]=tuple(map(float,row[3:6]))
    return d
def moving_joints(bvh_text):
    # joints below the root whose CHANNELS line has position channels
    n, kind = 0, None
    for line in bvh_text.splitlines():
        w = line.split()
        if not w: continue
        if w[0] in ('ROOT', 'JOINT', 'End'): kind = w[0]
        elif w[0] == 'CHANNELS' and kind == 'JOINT' and 'position' in line: n += 1
        elif w[0] == 'MOTION': break
    return n
def worst(a,b,shift):
    w=0
    for (f,j),p in a.items():
        q=b.get((f+shift,j))
        if q is None: continue
        w=max(w,sum((x-y)**2 for x,y in zip(p,q))**.5)
    return w
print(f"{'file':<48} {'run':<12} {'joints':>6} {'moving':>6} {'exact mm':>9} {'rigid mm':>9}")
for fpath in files:
    info=json.loads(subprocess.run([B,'info',fpath,'--json'],capture_output=True,text=True).stdout)
    mpu=info['units']['metres_per_unit']*1000
    njoints=sum(1 for l in open(fpath,errors='replace') if l.strip().startswith(('JOINT','ROOT')))
    for name,flags in [('independent',['--model','independent']),('constrained',['--model','constrained']),('torque',['--controller','torque'])]:
        d=tempfile.mkdtemp()
        res={}
        ok=True
        for how in ['exact','rigid']:
            out=f'{d}/{how}.bvh'; sim=f'{d}/sim.csv'
            r=subprocess.run([B,'simulate',fpath,*flags,'--export-joints',how,'--out',out,'--positions-out',sim,'--force','--json'],capture_output=True,text=True)
            if r.returncode!=0: ok=False; break
            subprocess.run([B,'positions',out,'--tpose','keep','--out',f'{d}/{how}.csv','--force'],check=True,capture_output=True)
            moving=moving_joints(open(out).read())
            s=pos(sim); e=pos(f'{d}/{how}.csv')
            first=min(f for f,_ in s); nexp=len({f for f,_ in e}); nsim=len({f for f,_ in s})
            shift=(nexp-nsim)-first
            res[how]=(moving,worst(s,e,shift)*mpu)
        shutil.rmtree(d)
        if not ok: print(f"{os.path.basename(fpath):<48} {name:<12} diverged/failed: {r.stderr.strip()[:80]}"); continue
        print(f"{os.path.basename(fpath):<48} {name:<12} {njoints:>6} {res['exact'][0]:>6} {res['exact'][1]:>9.3f} {res['rigid'][1]:>9.3f}", flush=True)
