#!/usr/bin/env bash
# Regenerates the measurements behind docs/results.md into docs/measurements/ (release build,
# the shared captures beside the checkout, and `pip install pybullet mujoco numpy`).
#   scripts/measure-results.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
cargo build --release --bin mocapsim
bin=${CARGO_TARGET_DIR:-$here/target}/release/mocapsim
cmu=$(realpath "$here/../shared/data/bvh/cmu")
out=$here/docs/measurements
mkdir -p "$out"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# Table 2 layout: file × model → ē²ρ, σ²ρ, for the paper's law in BVH units and the default.
table() {
  echo "| file | model | ē²ρ (units²) | σ²ρ | mean error (mm) | max joint gap (mm) | diverged | growth (units²/s) |"
  echo "|---|---|---|---|---|---|---|---|"
  for f in 141_02 01_01 01_14 02_01 12_01; do
    for m in independent skeleton constrained; do
      "$bin" simulate "$cmu/$f.bvh" --model "$m" "$@" --json > "$tmp/t.json" || true
      python3 - "$tmp/t.json" "$f" "$m" <<'PY'
import json, sys
v = json.load(open(sys.argv[1])); f, m = sys.argv[2], sys.argv[3]
gap = "–" if v["max_joint_gap_mm"] is None else "%.3f" % v["max_joint_gap_mm"]
div = "frame %s" % v["diverged_at_frame"] if v["diverged"] else "no"
print("| %s | %s | %.4g | %.4g | %.3f | %s | %s | %.3g |" % (f, m, v["mean_sq_err"], v["var"], v["mpjpe_mm"], gap, div, v["growth"]["slope_per_s"]))
PY
    done
  done
}
table --controller paper --unit-scale 1 > "$out/table2_paper_units.md"
table --controller paper > "$out/table2_paper_metres.md"
table > "$out/table2_pd.md"

# Speed against the references, back to back.
for f in "$cmu/01_01.bvh" "$here/fixtures/bvh/12_01.bvh" "$here/fixtures/bvh/141_02.bvh"; do
  scripts/compare-anchors.sh "$f" 5
done > "$out/anchors_speed.txt" 2>&1

# The paper's search size: 100 points × orders 3..19 = 900 simulations on 141_02, 1 and 2 threads,
# against PyBullet's constrained run of the same file × 900.
# Pruned (the default) and --exhaustive (every candidate simulated to the end).
for t in 1 2; do
  "$bin" tune "$here/fixtures/bvh/141_02.bvh" --controller paper --unit-scale 1 --model constrained \
    --points 100 --max-order 19 --seed 1 --threads "$t" --out "$tmp/tuned$t.json" --force 2> "$tmp/tune$t.err" > /dev/null
  "$bin" tune "$here/fixtures/bvh/141_02.bvh" --controller paper --unit-scale 1 --model constrained \
    --points 100 --max-order 19 --seed 1 --threads "$t" --exhaustive --out "$tmp/tuned${t}x.json" --force 2> "$tmp/tune${t}x.err" > /dev/null
done
(cd "$here/../shared/anchors" && for r in 1 2 3; do python3 pybullet_track.py "$here/fixtures/bvh/141_02.bvh" --mode constrained --scale 1; done) > "$tmp/pb.jsonl" 2>/dev/null
python3 - "$tmp" > "$out/tune_speed.txt" <<'PY'
import json, statistics, sys
tmp = sys.argv[1]
t1, t2 = (json.load(open(f"{tmp}/tuned{t}.json")) for t in (1, 2))
x1, x2 = (json.load(open(f"{tmp}/tuned{t}x.json")) for t in (1, 2))
pb = [json.loads(l) for l in open(f"{tmp}/pb.jsonl")]
pb_run = statistics.median(p["seconds_total"] for p in pb)
print(f"900 simulations of 141_02 (paper law, constrained, BVH units): 1 thread {t1['wall_seconds']:.2f} s, 2 threads {t2['wall_seconds']:.2f} s")
print(f"identical answers: {t1['kf'] == t2['kf'] and t1['kvc'] == t2['kvc'] and t1['order'] == t2['order'] and t1['mean_sq_err'] == t2['mean_sq_err']}")
print(f"best: kf {t1['kf']:.4f} kvc {t1['kvc']:.4f} n {t1['order']} -> e2 {t1['mean_sq_err']:.4f}")
print(f"PyBullet one constrained run {pb_run:.4f} s (its loop) x 900 = {pb_run * 900:.1f} s")
print(f"ratio 2 threads / PyBullet x900 = {t2['wall_seconds'] / (pb_run * 900):.4f}; 1 thread = {t1['wall_seconds'] / (pb_run * 900):.4f}")
print(f"pruned: {t1['pruned']} of {t1['evaluations']} candidates stopped early, {t1['failed']} failed")
print(f"exhaustive (--exhaustive): 1 thread {x1['wall_seconds']:.2f} s, 2 threads {x2['wall_seconds']:.2f} s, {x1['failed']} failed")
print(f"same answer exhaustive: {all(x[k] == t1[k] for x in (x1, x2) for k in ('kf', 'kvc', 'order', 'mean_sq_err'))}")
print(f"ratio exhaustive 2 threads / PyBullet x900 = {x2['wall_seconds'] / (pb_run * 900):.4f}; 1 thread = {x1['wall_seconds'] / (pb_run * 900):.4f}")
PY

# Best parameters per shared CMU file (Nelder-Mead), paper's law in BVH units and the default.
: > "$out/tuned_per_file.md"
for f in 141_02 01_01 01_14 02_01 12_01; do
  for c in "paper --unit-scale 1" "pd"; do
    "$bin" tune "$cmu/$f.bvh" --controller $c --method nelder-mead --points 25 --max-order 19 --out "$tmp/b.json" --force > /dev/null 2>&1
    python3 -c "import json; v=json.load(open('$tmp/b.json')); print('| $f | %s | %.4f | %.4f | %d | %.6g | %d |' % ('$c', v['kf'], v['kvc'], v['order'], v['mean_sq_err'], v['evaluations']))" >> "$out/tuned_per_file.md"
  done
done

# Convergence of both methods on 141_02.
"$bin" tune "$here/fixtures/bvh/141_02.bvh" --controller paper --unit-scale 1 --points 100 --max-order 19 --seed 1 \
  --method both --exhaustive --plot "$here/docs/tune_convergence.png" --out "$tmp/both.json" --force > "$out/tune_methods.txt" 2>&1
python3 -c "import json; v=json.load(open('$tmp/both.json')); [print(m['method'], m['evaluations'], m['best']) for m in v['methods']]" >> "$out/tune_methods.txt"
# Generated animations: each example scenario against the unscaled run (kick_base.toml) on a
# shared file: the Table 3 figures, the error of each run against the capture, how far the
# generated motion moved from the unscaled one, and stills (ghost = capture, orange = generated).
scenario() { # name file frames
  local name=$1 file=$2 frames=$3 sc=examples/scenarios
  "$bin" compare "$sc/kick_base.toml" "$sc/$name.toml" "$file" --out "$tmp/cmp.json" --force > /dev/null
  for s in kick_base "$name"; do
    "$bin" simulate "$file" --scenario "$sc/$s.toml" --metrics "$tmp/$s.json" --positions-out "$tmp/$s.csv" --force > /dev/null || true
  done
  "$bin" render "$file" --scenario "$sc/$name.toml" --frames "$frames" --size 360x360 --out "$here/docs/scenario_$name.png" --force
  python3 - "$tmp" "$name" "$file" <<'PY'
import csv, json, sys, collections
tmp, name, file = sys.argv[1:]
cmp = json.load(open(f"{tmp}/cmp.json"))
base, other = (json.load(open(f"{tmp}/{s}.json")) for s in ("kick_base", name))
def pos(s):
    return {(r["frame"], r["joint"]): tuple(float(r[k]) for k in "xyz") for r in csv.DictReader(open(f"{tmp}/{s}.csv"))}
pb, po = pos("kick_base"), pos(name)
moved = collections.defaultdict(list)
for key, p in po.items():
    if key in pb:
        moved[key[1]].append(sum((a - b) ** 2 for a, b in zip(p, pb[key])))
per_joint = {j: sum(v) / len(v) for j, v in moved.items()}
print(f"## {name} on {file.split('/')[-1]} ({cmp['frames']} frames; forces in {cmp['force_unit']}, torques in {cmp['torque_unit']})")
print(f"error against the capture: unscaled e2 {base['mean_sq_err']:.4g} units², gap {base['max_joint_gap_mm']:.3f} mm; {name} e2 {other['mean_sq_err']:.4g} units², gap {other['max_joint_gap_mm']:.3f} mm, diverged {other['diverged']}")
print(f"generated vs unscaled simulated positions: mean over joints {sum(per_joint.values()) / len(per_joint):.4g} units²")
print("| joint | F̄² diff | τ̄² diff | generated − unscaled position, mean sq (units²) |")
print("|---|---|---|---|")
for j in cmp["joints"]:
    print(f"| {j['name']} | {j['force_sq_diff']:.4g} | {j['torque_sq_diff']:.4g} | {per_joint.get(j['name'], float('nan')):.4g} |")
print()
PY
}
{
  scenario kick_harder "$cmu/variants/martial_04_daz.bvh" 360,380,400
  scenario asymmetric "$cmu/02_01.bvh" 100,200,300
  scenario zombie "$cmu/02_01.bvh" 100,200,300
} > "$out/scenarios.md"
echo "wrote $out"
