#!/usr/bin/env bash
# Times mocapsim against the reference implementations in ../shared/anchors (the paper's method
# on PyBullet and on MuJoCo) on the same capture, back to back, and prints the ratios.
#
#   scripts/compare-anchors.sh [FILE.bvh] [ROUNDS]
#
# Needs: a release build (cargo build --release) and `pip install pybullet mujoco numpy`.
# Each round runs, in turn: `mocapsim simulate` (whole run: parse, simulate, metrics; its own
# wall_seconds), MuJoCo's constrained model (its step time alone, us_step_only × frames) and
# PyBullet's (its whole Python loop). Medians over the rounds are compared.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
file=$(realpath "${1:-$here/../shared/data/bvh/cmu/01_01.bvh}")
rounds=${2:-5}
anchors=$here/../shared/anchors
bin=${CARGO_TARGET_DIR:-$here/target}/release/mocapsim
[ -x "$bin" ] || { echo "build first: cargo build --release" >&2; exit 2; }
python3 -c "import pybullet, mujoco, numpy" 2>/dev/null || { echo "needs: pip install pybullet mujoco numpy" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for r in $(seq "$rounds"); do
  "$bin" simulate "$file" --json > "$tmp/ours.$r.json"
  (cd "$anchors" && python3 mujoco_track.py "$file" --mode constrained --ctrl pd --kf 60) > "$tmp/mujoco.$r.json" 2>/dev/null
  (cd "$anchors" && python3 pybullet_track.py "$file" --mode constrained) > "$tmp/pybullet.$r.json" 2>/dev/null
done
python3 - "$tmp" "$rounds" "$file" <<'PY'
import json, statistics, sys
tmp, rounds, file = sys.argv[1], int(sys.argv[2]), sys.argv[3]
load = lambda name: [json.load(open(f"{tmp}/{name}.{r}.json")) for r in range(1, rounds + 1)]
ours, mj, pb = load("ours"), load("mujoco"), load("pybullet")
frames = ours[0]["frames"]
us = lambda xs: statistics.median(xs)
ours_us = us([o["wall_seconds"] * 1e6 / o["frames"] for o in ours])
mj_step = us([m["us_step_only"] for m in mj])
mj_loop = us([m["us_per_frame"] for m in mj])
pb_loop = us([p["us_per_frame"] for p in pb])
print(f"file {file}: {frames} simulated frames, {rounds} rounds, medians")
print(f"mocapsim whole run (parse+simulate+metrics): {ours_us:8.1f} us/frame   e2={ours[0]['mean_sq_err']:.5f} gap={ours[0]['max_joint_gap_mm']:.3f} mm")
print(f"MuJoCo step only:                            {mj_step:8.1f} us/frame   (its whole Python loop {mj_loop:.1f})   e2={mj[0]['mean_sq_err']:.5f}")
print(f"PyBullet whole loop (paper's method):        {pb_loop:8.1f} us/frame   e2={pb[0]['mean_sq_err']:.3f}")
print(f"ratio mocapsim / MuJoCo step only: {ours_us / mj_step:.2f}")
print(f"ratio mocapsim / PyBullet loop:    {ours_us / pb_loop:.3f}")
PY
