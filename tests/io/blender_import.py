# Imports a .glb written by GltfRecorder into Blender and checks it against the
# trajectory written beside it: one object per body, named after it, without
# a parent; at every frame each object's world pose is the body's pose in the
# scene's own z-up axes; the frame rate is a custom property of the scene.
#
#   blender -b --factory-startup --python blender_import.py -- FILE.glb TRAJECTORY.csv
#
# Exits 0 when everything matches, 1 when something does not, 77 when this
# Blender cannot import glTF at all (so the calling test skips).
import csv
import json
import struct
import sys
import warnings

import bpy

glb_path, trajectory_path = sys.argv[sys.argv.index("--") + 1:]

try:
    import numpy
except ImportError:
    print("blender_import: Blender's glTF importer needs numpy (python3-numpy)")
    sys.exit(77)
# Debian 12's Blender 3.4 importer still uses numpy.bool, which numpy 1.24
# removed (asking for it there warns that it may come back).
with warnings.catch_warnings():
    warnings.simplefilter("ignore", FutureWarning)
    if not hasattr(numpy, "bool"):
        numpy.bool = bool

# The frame rate from the asset's extras, set before importing: Blender puts a
# key at time x scene fps.
with open(glb_path, "rb") as f:
    data = f.read()
json_length = struct.unpack_from("<I", data, 12)[0]
gltf = json.loads(data[20:20 + json_length])
frame_rate = gltf["asset"]["extras"]["frame_rate"]

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = round(frame_rate)
bpy.ops.import_scene.gltf(filepath=glb_path)

failures = []
if abs(scene.get("frame_rate", 0.0) - frame_rate) > 1e-9:
    failures.append(f"scene custom property frame_rate is {scene.get('frame_rate')}, expected {frame_rate}")

with open(trajectory_path, newline="") as f:
    rows = list(csv.reader(f))
rows = rows[2:]  # the format line and the column names
names = list(dict.fromkeys(r[3] for r in rows))
objects = {o.name: o for o in scene.objects}
if sorted(objects) != sorted(names):
    failures.append(f"objects {sorted(objects)}, bodies {sorted(names)}")
for o in scene.objects:
    if o.parent is not None:
        failures.append(f"{o.name} has parent {o.parent.name}")
    if o.type != "MESH":
        failures.append(f"{o.name} is a {o.type}, not a mesh")

worst_x = worst_q = 0.0
for r in rows:
    frame, name = int(r[0]), r[3]
    o = objects.get(name)
    if o is None:
        continue
    scene.frame_set(frame)
    m = o.matrix_world
    x = [float(v) for v in r[4:7]]
    q = [float(v) for v in r[7:11]]
    location, rotation = m.to_translation(), m.to_quaternion()
    worst_x = max(worst_x, max(abs(location[i] - x[i]) for i in range(3)))
    worst_q = max(worst_q, 1.0 - abs(sum(rotation[i] * q[i] for i in range(4))))
print(f"blender_import: {len(rows)} poses, max |location - x| {worst_x:.3g} m, max 1 - |q_blender . q| {worst_q:.3g}")
# Float keyframes: 1e-5 m over a scene of metres, and an angle of about 1e-3 rad.
if worst_x > 1e-5:
    failures.append(f"locations differ from the trajectory by up to {worst_x} m")
if worst_q > 1e-6:
    failures.append(f"orientations differ from the trajectory (1 - |dot| up to {worst_q})")

for message in failures:
    print("blender_import: FAIL:", message)
sys.exit(1 if failures else 0)
