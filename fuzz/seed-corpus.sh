#!/bin/sh
# Seeds fuzz/corpus/parse with a few small real BVH files from the shared data set.
# Usage: fuzz/seed-corpus.sh [DATA_DIR]   (default: /work/shared/data/bvh, or $BVH_DATA)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
data=${1:-${BVH_DATA:-/work/shared/data/bvh}}
out="$here/corpus/parse"
mkdir -p "$out"

for f in \
    other/pybvh_fixture_full_precision_frame_time.bvh \
    other/pybvh_fixture_rotation_first_root.bvh \
    other/pybvh_bvh_test2.bvh \
    malformed/avatar_Sequence_A7_SA02_declares_992_frames_has_1.bvh \
    malformed/bvhio_bar_header_only_no_frames.bvh
do
    cp "$data/$f" "$out/$(basename "$f")"
    chmod u+w "$out/$(basename "$f")"
done

# CMU 141_02: its first 4 kB (cut inside the hierarchy, as a truncated file) ...
head -c 4096 "$data/cmu/141_02.bvh" > "$out/141_02_first4k.bvh"
# ... and a valid two-frame version (hierarchy + first two frames, `Frames:` set to 2), so the
# round-trip check starts from a real CMU skeleton.
awk 'BEGIN { frames = -1 }
     frames < 0 && /^Frames:/ { sub(/[0-9]+/, "2"); print; next }
     /^Frame Time:/ { print; frames = 0; next }
     frames >= 0 { if (frames < 2) print; frames++; next }
     { print }' "$data/cmu/141_02.bvh" > "$out/141_02_two_frames.bvh"

echo "seeded $(ls "$out" | wc -l) files into $out"
