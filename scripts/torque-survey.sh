#!/usr/bin/env bash
# The torque controller on the shared captures (docs/results.md, section 6): per file, with the
# residual on, then off, the figures of the table there. Release build, shared data beside the
# checkout; run on a quiet machine for the "× real time" column.
#   scripts/torque-survey.sh > docs/measurements/torque_survey.md
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${MOCAPSIM_BIN:-${CARGO_TARGET_DIR:-$here/target}/release/mocapsim}
data=$(realpath "$here/../shared/data/bvh")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "| file | fps | residual on: mm / residual % weight / ground % / gap mm / pen mm (frames below) / skate sim/capture mm / × real time | residual off: frames survived / mm |"
echo "|---|---|---|---|"
for f in cmu/variants/002_03_iclone_ccbase cmu/01_01 cmu/01_14 cmu/02_01 cmu/variants/02_01_leeds_reexport \
  cmu/variants/05_06_leeds_reexport cmu/12_01 cmu/variants/131_01_3dsmax cmu/variants/131_03_3dsmax cmu/141_02 \
  cmu/variants/jumping_jacks_animdrawings_cmu1 cmu/variants/martial_04_daz other/mass_walk \
  cmu/variants/pfnn_hierarchy_fairmotion cmu/variants/salsa_10_daz other/animdrawings_fair1_dab; do
  "$bin" simulate "$data/$f.bvh" --controller torque --residual on --json > "$tmp/on.json" 2>/dev/null || true
  "$bin" simulate "$data/$f.bvh" --controller torque --residual off --json > "$tmp/off.json" 2>/dev/null || true
  python3 - "$tmp/on.json" "$tmp/off.json" "$f" <<'PY'
import json, sys
on, off = (json.load(open(p)) for p in sys.argv[1:3])
name = sys.argv[3].split('/')[-1]
dt = on['run']['frame_time']
fps = round(1 / dt)
def gap(v): return '–' if v['max_joint_gap_mm'] is None else '%.1f' % v['max_joint_gap_mm']
p, c = on['plausibility']['sim'], on['plausibility']['capture']
speed = on['frames'] * dt / on['wall_seconds']
first, last = on['run']['frame_range']
total = last - first
if off['diverged']:
    survived = '%d of %d (diverged at %d)' % (off['frames'], total, off['diverged_at_frame'])
elif off['fell_at_frame'] is not None:
    survived = '%d of %d (fell at %d)' % (off['frames'], total, off['fell_at_frame'])
else:
    survived = 'all %d' % off['frames']
div = ' (diverged at %d)' % on['diverged_at_frame'] if on['diverged'] else ''
print('| %s | %d | %.1f / %.1f / %.0f / %s / %.1f (%d) / %.1f/%.1f / %.0f×%s | %s / %.1f |' % (
    name, fps, on['mpjpe_mm'], on['external_wrench']['force_mean_pct_weight'], on['contact']['mean_pct_weight'], gap(on),
    p['penetration_mm'], p['penetration_frames'], p['skate_mm'], c['skate_mm'], speed, div, survived, off['mpjpe_mm']))
PY
done
