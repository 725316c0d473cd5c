"""Renders stills of a glTF export with Blender's own glTF importer, one panel per time, side by side.

    python scripts/blender_still.py IN.glb OUT.png --time SECONDS [--time ...] [--size WxH]

Run it with the interpreter of the venv that scripts/install-blender.sh makes (it needs `bpy`):

    target/blender-venv/bin/python scripts/blender_still.py walk.glb walk.png --time 1 --time 2

It imports IN.glb (or .gltf) into an empty scene with bpy.ops.import_scene.gltf (default options),
adds a ground plane under the figure's lowest point, a sun and a camera, and renders each time
with Cycles on the CPU (a few samples: seconds a panel at the default 480x540). `--time` is glTF
animation time, seconds from the first simulated frame (t = 0 there, as `simulate --out x.glb`
writes it), so file frame F of a run whose first simulated frame is F0 is at (F - F0) * frame time.
The camera is placed as in `mocapsim render`: the viewer's default orbit (yaw 0.6, pitch 0.3 rad,
45° vertical field of view) aimed at the centre of the figure's bounding box at that time, at
the distance that fits the box, so the panels compare with `render`'s stills of the same frames.
"""

import argparse
import math
import os
import sys
import tempfile

import bpy
import numpy as np
from mathutils import Vector


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gltf", help="the .glb or .gltf to import")
    parser.add_argument("out", help="the PNG to write")
    parser.add_argument("--time", type=float, action="append", required=True, help="glTF time, s (one panel each)")
    parser.add_argument("--size", default="480x540", help="size of each panel, WxH pixels")
    parser.add_argument("--samples", type=int, default=16, help="Cycles samples per pixel")
    args = parser.parse_args(argv)
    width, height = (int(v) for v in args.size.lower().split("x"))

    bpy.ops.wm.read_factory_settings(use_empty=True)
    if bpy.ops.import_scene.gltf(filepath=args.gltf) != {"FINISHED"}:
        sys.exit(f"blender_still: importing {args.gltf} failed")
    scene = bpy.context.scene
    figure = [o for o in scene.objects if o.type == "MESH"]
    if not figure:
        sys.exit(f"blender_still: {args.gltf} has no meshes")
    # The importer keys glTF time t at (fractional) scene frame t * fps.
    fps = scene.render.fps / scene.render.fps_base
    frames = [t * fps for t in args.time]

    def show(frame):
        scene.frame_set(int(math.floor(frame)), subframe=frame - math.floor(frame))

    def corners():
        return [o.matrix_world @ Vector(c) for o in figure for c in o.bound_box]

    # A fixed ground at the lowest point any shown pose reaches (the support foot), below all panels.
    lowest = math.inf
    for frame in frames:
        show(frame)
        lowest = min(lowest, min(c.z for c in corners()))
    bpy.ops.mesh.primitive_plane_add(size=40, location=(0, 0, lowest))
    ground = bpy.data.materials.new("ground")
    ground.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.25, 0.26, 0.28, 1)
    bpy.context.object.data.materials.append(ground)

    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(40), 0, math.radians(30)))
    bpy.context.object.data.energy = 3.0
    # A dim sky fills the shadowed side, so the figure reads against the ground.
    scene.world = bpy.data.worlds.new("world")
    scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.1, 0.11, 0.13, 1)

    bpy.ops.object.camera_add()
    camera = bpy.context.object
    scene.camera = camera
    camera.data.sensor_fit = "VERTICAL"
    camera.data.angle_y = math.radians(45)

    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = args.samples
    scene.cycles.use_denoising = True  # OpenImageDenoise (in PyPI's bpy): clean at few samples
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"

    panels = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, frame in enumerate(frames):
            show(frame)
            aim(camera, corners(), width / height)
            scene.render.filepath = os.path.join(tmp, f"panel{i}.png")
            bpy.ops.render.render(write_still=True)
            image = bpy.data.images.load(scene.render.filepath)
            pixels = np.empty(width * height * 4, dtype=np.float32)
            image.pixels.foreach_get(pixels)
            panels.append(pixels.reshape(height, width, 4))

    # Side by side, left to right in the order of --time (Blender's pixel rows run bottom-up,
    # which concatenating along the width leaves alone).
    row = np.concatenate(panels, axis=1)
    out = bpy.data.images.new("stills", width * len(panels), height, alpha=True)
    out.pixels.foreach_set(row.ravel())
    out.filepath_raw = os.path.abspath(args.out)
    out.file_format = "PNG"
    out.save()
    print(f"{args.out}: {len(panels)} panel(s) of {width}x{height}, times {args.time} s (scene frames {frames})")


def aim(camera, points, aspect, yaw=0.6, pitch=0.3, fov_y=math.radians(45)):
    """Points `camera` like the viewer's OrbitCamera::frame_scene: at the box centre, box in view."""
    lo = Vector(tuple(min(p[k] for p in points) for k in range(3)))
    hi = Vector(tuple(max(p[k] for p in points) for k in range(3)))
    center = (lo + hi) / 2
    radius = max((hi - lo).length / 2, 0.1)
    half = min(fov_y / 2, math.atan(math.tan(fov_y / 2) * aspect))
    distance = radius / math.sin(half) * 1.05
    # The viewer's eye offset (cos p sin y, sin p, cos p cos y) is in glTF's +Y-up axes; the
    # importer maps glTF (x, y, z) to Blender (x, -z, y).
    direction = Vector((math.cos(pitch) * math.sin(yaw), -math.cos(pitch) * math.cos(yaw), math.sin(pitch)))
    camera.location = center + distance * direction
    camera.rotation_euler = (-direction).to_track_quat("-Z", "Y").to_euler()


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else sys.argv[1:])
