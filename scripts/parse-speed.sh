#!/usr/bin/env bash
# Parse throughput of mocapsim against the bvh_anim crate on the same ~50 MB CMU-style capture,
# interleaved: each round is one criterion run of the pair (ours, then bvh_anim), and the medians
# over the rounds are compared.
#
#   scripts/parse-speed.sh [ROUNDS]
#
# The capture is made by the bench (bvh/benches/big_capture/) from the shared 01_01, or the bundled
# 12_01 without ../shared, and left at target/bench-data/cmu_50mb.bvh. MB here is 10^6 bytes.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-5}
target=${CARGO_TARGET_DIR:-$here/target}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$here"
for r in $(seq "$rounds"); do
  cargo bench -q -p mocapsim-bvh --bench parse_speed -- parse_50mb > "$tmp/bench.$r.txt" 2>&1 \
    || { cat "$tmp/bench.$r.txt" >&2; exit 1; }
  for who in mocapsim bvh_anim; do
    cp "$target/criterion/parse_50mb/$who/new/estimates.json" "$tmp/$who.$r.json"
  done
done
python3 - "$tmp" "$rounds" "$target/bench-data/cmu_50mb.bvh" <<'PY'
import json, os, statistics, sys
tmp, rounds, capture = sys.argv[1], int(sys.argv[2]), sys.argv[3]
size = os.path.getsize(capture)
def mb_s(who):
    # criterion's median time per parse (ns), as MB/s of the capture
    return [size / json.load(open(f"{tmp}/{who}.{r}.json"))["median"]["point_estimate"] * 1e3 for r in range(1, rounds + 1)]
ours, theirs = mb_s("mocapsim"), mb_s("bvh_anim")
ratios = [o / t for o, t in zip(ours, theirs)]
print(f"{capture}: {size / 1e6:.1f} MB, {rounds} rounds (ours then bvh_anim in each)")
for r, (o, t) in enumerate(zip(ours, theirs), 1):
    print(f"round {r}: mocapsim {o:7.1f} MB/s   bvh_anim {t:7.1f} MB/s   ratio {o / t:.2f}")
med = statistics.median
print(f"median:  mocapsim {med(ours):7.1f} MB/s   bvh_anim {med(theirs):7.1f} MB/s   "
      f"ratio of medians {med(ours) / med(theirs):.2f} (per-round ratios {min(ratios):.2}–{max(ratios):.2})")
PY
