"""Reads a BVH or glTF file with Blender's own importer and writes every joint's world position per frame.

    python blender_import.py IN.bvh OUT.csv [--frames FIRST:LAST]
    python blender_import.py IN.glb OUT.csv          (or IN.gltf)
    python blender_import.py --batch JOBS.tsv


Run it with the interpreter of the venv that scripts/install-blender.sh makes (it needs `bpy`).
OUT.csv has the columns `frame,joint,x,y,z`: `frame` is the BVH file's own frame number (from 0),
`joint` the bone's name (the BVH joint's, unless Blender had to rename it), and x, y, z the head
of the pose bone in world space, converted back to the BVH file's own axes and units, so it
compares directly with `mocapsim positions` (which also numbers frames from 0, in BVH units).
`--frames FIRST:LAST` (inclusive, file frame numbers) limits the frames written. `--batch` reads
one job per line, `IN.bvh<TAB>OUT.csv[<TAB>FIRST:LAST]`, and runs them all in this one process
(Blender's start-up costs seconds, an import a fraction of one); each starts from an empty scene.

A `.glb` or `.gltf` input goes through Blender's glTF importer instead (bpy.ops.import_scene.gltf,
default options). Each glTF node becomes an object named after it (a mesh object where the node
has a mesh, an empty otherwise); OUT.csv then has one row per animation key and object: `frame`
is the key's index (0 for the animation's first key, in the order of the keys' times), and x, y,
z the object's world position converted back to glTF's own frame (metres, +Y up): Blender's
importer turns glTF's +Y up into Blender's +Z up, (x, y, z) -> (x, -z, y), which is undone. The
importer keys glTF time t at Blender frame t * fps (the scene's rate, 24 by default), so keys
fall between whole frames; each is evaluated at its own frame and subframe, read from the
animation's curves.

What the BVH import does, and how it is undone:
- Axes: Blender is Z-up, BVH Y-up. The importer's defaults (axis_forward='-Z', axis_up='Y') build
  the rotation G = axis_conversion(from_forward='-Z', from_up='Y') and bake it into the armature
  (transform_apply), so Blender's world position of a joint is G times its BVH position. The
  script applies G's inverse (and the armature object's remaining matrix_world, identity after
  the bake) to get BVH axes back.
- Units: global_scale=1, so a Blender unit is a BVH unit; the positions are divided by the scale
  anyway, should it ever change.
- Frames: the importer keys BVH frame k at Blender frame frame_start + k (with
  use_fps_scale=False; frame_start defaults to 1, so Blender's frame 1 is BVH frame 0). Keys sit
  on whole frames with linear interpolation, so evaluating a whole frame gives the key itself.
- Rotations are imported as quaternions (rotate_mode='QUATERNION'): the same pose as Euler
  angles, without an Euler re-decomposition in the bone's rest frame near gimbal lock.
- Position channels: Blender takes their values in place of the joint's OFFSET (a missing axis
  reads as 0); that is its reading, and what this script reports.
"""

import argparse
import csv
import sys

import bpy
from bpy_extras.io_utils import axis_conversion

FRAME_START = 1
GLOBAL_SCALE = 1.0
AXIS_FORWARD = "-Z"
AXIS_UP = "Y"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bvh", nargs="?", help="the BVH file to import")
    parser.add_argument("out", nargs="?", help="the CSV to write: frame,joint,x,y,z")
    parser.add_argument("--frames", help="FIRST:LAST, inclusive file frame numbers")
    parser.add_argument("--batch", help="a file of jobs: IN.bvh<TAB>OUT.csv[<TAB>FIRST:LAST] per line")
    args = parser.parse_args(argv)
    if args.batch:
        if args.bvh or args.out or args.frames:
            parser.error("--batch takes no other arguments")
        with open(args.batch) as f:
            jobs = [line.rstrip("\n").split("\t") for line in f if line.strip()]
        for job in jobs:
            if len(job) not in (2, 3):
                sys.exit(f"blender_import: bad job line in {args.batch}: {job!r}")
            read_any(job[0], job[1], job[2] if len(job) == 3 else None)
    elif args.bvh and args.out:
        read_any(args.bvh, args.out, args.frames)
    else:
        parser.error("give IN.bvh OUT.csv, or --batch JOBS.tsv")


def read_any(in_path, out_path, frames):
    """Reads `in_path` with the importer its extension names."""
    if in_path.lower().endswith((".glb", ".gltf")):
        if frames:
            sys.exit(f"blender_import: --frames is for BVH input, not {in_path}")
        gltf_positions(in_path, out_path)
    else:
        export_positions(in_path, out_path, frames)


def gltf_positions(gltf_path, out_path):
    """Imports `gltf_path` into an empty scene and writes its nodes' positions per animation key."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.import_scene.gltf(filepath=gltf_path)
    if result != {"FINISHED"}:
        sys.exit(f"blender_import: importing {gltf_path} failed: {result}")
    objects = list(bpy.data.objects)
    keys = sorted({kp.co[0] for o in objects for curve in animation_curves(o) for kp in curve.keyframe_points})
    if not keys:
        sys.exit(f"blender_import: {gltf_path} has no animation keys")
    scene = bpy.context.scene
    with open(out_path, "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["frame", "joint", "x", "y", "z"])
        for index, key in enumerate(keys):
            whole = int(key // 1)
            scene.frame_set(whole, subframe=key - whole)
            depsgraph = bpy.context.evaluated_depsgraph_get()
            for o in objects:
                p = o.evaluated_get(depsgraph).matrix_world.translation
                writer.writerow([index, o.name, repr(p.x), repr(p.z), repr(-p.y)])


def animation_curves(obj):
    """The animation curves of `obj`'s action (Blender 5 keeps them in layered channel bags)."""
    action = obj.animation_data.action if obj.animation_data else None
    if action is None:
        return []
    if hasattr(action, "fcurves"):
        return list(action.fcurves)
    return [c for layer in action.layers for strip in layer.strips for bag in strip.channelbags for c in bag.fcurves]


def export_positions(bvh_path, out_path, frames):
    """Imports `bvh_path` into an empty scene and writes its joints' positions to `out_path`."""
    # An empty scene: no default cube, camera or light, no user preferences.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    before = set(bpy.data.objects)
    result = bpy.ops.import_anim.bvh(
        filepath=bvh_path,
        target="ARMATURE",
        global_scale=GLOBAL_SCALE,
        frame_start=FRAME_START,
        use_fps_scale=False,
        update_scene_fps=False,
        update_scene_duration=True,
        use_cyclic=False,
        rotate_mode="QUATERNION",
        axis_forward=AXIS_FORWARD,
        axis_up=AXIS_UP,
    )
    if result != {"FINISHED"}:
        sys.exit(f"blender_import: importing {bvh_path} failed: {result}")
    armatures = [o for o in bpy.data.objects if o not in before and o.type == "ARMATURE"]
    if len(armatures) != 1:
        sys.exit(f"blender_import: expected one armature from {bvh_path}, got {len(armatures)}")
    armature = armatures[0]

    frame_count = count_frames(bvh_path)
    first, last = 0, frame_count - 1
    if frames:
        a, b = frames.split(":")
        first, last = max(first, int(a)), min(last, int(b))

    # Blender world -> BVH: undo the importer's axis conversion, then its scale.
    to_blender = axis_conversion(from_forward=AXIS_FORWARD, from_up=AXIS_UP).to_4x4()
    to_bvh = to_blender.inverted()

    scene = bpy.context.scene
    with open(out_path, "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["frame", "joint", "x", "y", "z"])
        for frame in range(first, last + 1):
            scene.frame_set(FRAME_START + frame)
            depsgraph = bpy.context.evaluated_depsgraph_get()
            evaluated = armature.evaluated_get(depsgraph)
            world = to_bvh @ evaluated.matrix_world
            for bone in evaluated.pose.bones:
                p = (world @ bone.head) / GLOBAL_SCALE
                writer.writerow([frame, bone.name, repr(p.x), repr(p.y), repr(p.z)])


def count_frames(path):
    """The number of motion lines after `Frame Time:` (as Blender's importer reads them)."""
    with open(path, "r") as f:
        lines = [line.split() for line in f]
    for i, words in enumerate(lines):
        if len(words) >= 2 and words[0].lower() == "frame" and words[1].lower() == "time:":
            return sum(1 for words in lines[i + 1 :] if words)
    return 0


if __name__ == "__main__":
    main(sys.argv[1:])
