# Imports a run's animation.glb with Blender's own glTF importer and checks it
# is what an animator needs (issue 9):
#
#   blender -b --factory-startup --python blender_import.py -- FILE.glb trajectory.csv
#
# - every body is one object, named after the body, holding all of its parts
#   (a compound's convex parts in one mesh), with no parent;
# - the Blender scene carries the run's frame rate (custom property
#   frame_rate, from the glTF scene's extras);
# - each moving body has LINEAR keyframes on location and rotation at every
#   frame of the trajectory, on the frame numbers of the run when Blender's
#   frame rate is the scene's (asset.extras.frame_rate);
# - at a few sampled frames, each object's world transform equals the body's
#   pose in trajectory.csv: Blender is z-up like the scene, so with the .glb's
#   y-up axes undone by the importer the numbers must be the simulation's own.
#
# Exits 0 when every check passes, 1 otherwise (with one line per failure).
import csv
import json
import math
import struct
import sys
import warnings

import bpy

# Blender 3.4's importer uses numpy.bool, which numpy 1.24 (Debian 12's
# python3-numpy) removed; Blender's own builds ship an older numpy. The alias
# restores what the importer expects and changes nothing else.
try:
    import numpy
except ImportError:
    print("FAIL: Blender's glTF importer needs numpy: install python3-numpy (scripts/setup.sh does)")
    sys.exit(1)
with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # numpy's FutureWarning about the alias itself
    if not hasattr(numpy, "bool"):
        numpy.bool = bool

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)
    return condition


def read_glb_json(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, _ = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67 or version != 2:
        raise SystemExit(f"FAIL: {path} is not a glTF 2.0 binary")
    length, kind = struct.unpack_from("<II", data, 12)
    return json.loads(data[20:20 + length].decode("utf-8"))


def read_trajectory(path):
    """{frame: {name: (x, q)}} from the trajectory CSV (docs/outputs.md)."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header = rows[0]
    col = {name: i for i, name in enumerate(header)}
    frames = {}
    for r in rows[1:]:
        if len(r) != len(header):
            continue  # an unfinished last line
        x = tuple(float(r[col[c]]) for c in ("x", "y", "z"))
        q = tuple(float(r[col[c]]) for c in ("qw", "qx", "qy", "qz"))
        frames.setdefault(int(r[col["frame"]]), {})[r[col["name"]]] = (x, q)
    return frames


def rotation_angle(a, b):
    """The angle of the rotation from quaternion a to b (w, x, y, z), either sign.

    From the vector part of conj(a) b with atan2, which stays accurate for
    small angles, where 2 acos(a . b) loses half of the digits."""
    w1, v1 = a[0], a[1:]
    w2, v2 = b[0], b[1:]
    w = w1 * w2 + sum(p * r for p, r in zip(v1, v2))
    cross = (v1[1] * v2[2] - v1[2] * v2[1], v1[2] * v2[0] - v1[0] * v2[2], v1[0] * v2[1] - v1[1] * v2[0])
    v = [w1 * v2[i] - w2 * v1[i] - cross[i] for i in range(3)]
    return 2 * math.atan2(math.sqrt(sum(c * c for c in v)), abs(w))


def main(glb_path, trajectory_path):
    gltf = read_glb_json(glb_path)
    trajectory = read_trajectory(trajectory_path)
    frames = sorted(trajectory)
    extras = gltf.get("asset", {}).get("extras", {})
    rate = float(extras.get("frame_rate", 0))
    if not check(rate > 0, "the .glb does not state its frame rate in asset.extras.frame_rate"):
        return

    nodes = gltf.get("nodes", [])
    meshes = gltf.get("meshes", [])
    accessors = gltf.get("accessors", [])
    body_nodes = [n for n in nodes if "mesh" in n]
    animated = {nodes[c["target"]["node"]]["name"] for a in gltf.get("animations", []) for c in a["channels"]}
    names = set(trajectory[frames[0]])
    check({n["name"] for n in body_nodes} == names,
          f"the .glb's mesh nodes {sorted(n['name'] for n in body_nodes)} are not the trajectory's bodies {sorted(names)}")

    # An empty scene at the run's frame rate, then Blender's own importer.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = max(1, round(rate))
    scene.render.fps_base = scene.render.fps / rate
    result = bpy.ops.import_scene.gltf(filepath=glb_path)
    if not check(result == {"FINISHED"}, f"Blender's glTF importer returned {result}"):
        return

    # The frame rate travels with the file: Blender keeps the glTF scene's
    # extras as custom properties of its scene.
    check(abs(float(scene.get("frame_rate", 0)) - rate) < 1e-9 * rate,
          f"the Blender scene has no custom property frame_rate = {rate:g} (glTF scene extras)")

    # One object per body, with all of its parts.
    mesh_objects = [o for o in scene.objects if o.type == "MESH"]
    check(len(mesh_objects) == len(names),
          f"{len(mesh_objects)} mesh objects for {len(names)} bodies: {sorted(o.name for o in mesh_objects)}")
    check(len(scene.objects) == len(names),
          f"objects other than the bodies: {sorted(o.name for o in scene.objects if o.name not in names)}")
    for node in body_nodes:
        name = node["name"]
        obj = bpy.data.objects.get(name)
        if not check(obj is not None and obj.type == "MESH", f"no mesh object named {name!r}"):
            continue
        check(obj.parent is None, f"{name!r} has a parent ({obj.parent.name if obj.parent else ''}): not one object")
        triangles = sum(accessors[p["indices"]]["count"] // 3 for p in meshes[node["mesh"]]["primitives"])
        obj.data.calc_loop_triangles()
        check(len(obj.data.loop_triangles) == triangles,
              f"{name!r} holds {len(obj.data.loop_triangles)} triangles, its {len(meshes[node['mesh']]['primitives'])} "
              f"part(s) have {triangles}")

    # Keyframes on every frame of the run, at the scene's frame rate.
    for name in sorted(animated):
        obj = bpy.data.objects.get(name)
        if obj is None:
            continue
        action = obj.animation_data.action if obj.animation_data else None
        if not check(action is not None, f"{name!r} moves in the .glb but has no action in Blender"):
            continue
        for path, width in (("location", 3), ("rotation_quaternion", 4)):
            for index in range(width):
                fc = action.fcurves.find(path, index=index)
                if not check(fc is not None, f"{name!r} has no {path}[{index}] curve"):
                    continue
                keys = [k.co[0] for k in fc.keyframe_points]
                check(len(keys) == len(frames) and all(abs(k - f) < 1e-3 for k, f in zip(keys, frames)),
                      f"{name!r} {path}[{index}] keys at frames {keys[:3]}...{keys[-1:]} ({len(keys)}), "
                      f"the run has frames {frames[0]}..{frames[-1]} ({len(frames)})")
                check(all(k.interpolation == "LINEAR" for k in fc.keyframe_points),
                      f"{name!r} {path}[{index}] is not LINEAR")
    print(f"blender_import: {len(names)} objects, frames {frames[0]}..{frames[-1]} at {rate:g} fps, "
          f"Blender scene range {scene.frame_start}..{scene.frame_end}")

    # Poses at sampled frames equal the trajectory's (float32 in the file).
    samples = sorted({frames[0], frames[len(frames) // 3], frames[(2 * len(frames)) // 3], frames[-1]})
    worst_x = 0.0
    worst_angle = 0.0
    for f in samples:
        scene.frame_set(f)
        for name, (x, q) in trajectory[f].items():
            obj = bpy.data.objects.get(name)
            if obj is None:
                continue
            loc, rot, scale = obj.matrix_world.decompose()
            dx = max(abs(loc[i] - x[i]) for i in range(3))
            angle = rotation_angle(q, (rot.w, rot.x, rot.y, rot.z))
            worst_x = max(worst_x, dx)
            worst_angle = max(worst_angle, angle)
            check(dx <= 1e-5 + 1e-6 * max(abs(c) for c in x),
                  f"frame {f}: {name!r} at {tuple(loc)}, the trajectory has {x}")
            check(angle <= 1e-5, f"frame {f}: {name!r} rotated by {angle:.3g} rad from the trajectory's {q}")
            check(all(abs(s - 1) < 1e-5 for s in scale), f"frame {f}: {name!r} scaled by {tuple(scale)}")
    print(f"blender_import: poses at frames {samples}: worst position error {worst_x:.3g} m, "
          f"worst rotation error {worst_angle:.3g} rad")


argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) != 2:
    print("usage: blender -b --python blender_import.py -- FILE.glb trajectory.csv")
    sys.exit(2)
try:
    main(*argv)
except SystemExit:
    raise
except Exception as e:  # an importer crash is a failure of the test, not of Blender
    import traceback
    traceback.print_exc()
    failures.append(str(e))
print("blender_import: " + (f"{len(failures)} checks failed" if failures else "all checks passed"))
sys.exit(1 if failures else 0)
