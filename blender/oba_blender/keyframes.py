"""oba's trajectory as keyframes on the original objects, and their removal.

Each dynamic body's object gets one LINEAR key a frame on location and
rotation_quaternion, from the scene's first frame (oba's frame 0) on, at
the pose of its origin: the trajectory gives the centre of mass x and the
rotation q, and the origin is x - R(q) c, with c the centre of mass in the
object's frame, found from frame 0 (where the origin is the exported pose).
A second import replaces the keys. The Rigid Body World is switched off so
that Blender's own simulation does not override them; "Clear oba
keyframes" switches it back on.
"""
import csv

import bpy

from . import geometry as g

# Marks on the objects and the scene, so that clearing restores what was there.
KEYED = "oba_keyed"
ROTATION_MODE = "oba_rotation_mode"
ACTION_CREATED = "oba_action_created"
WORLD_WAS_ENABLED = "oba_rigid_body_world_was_enabled"
CHANNELS = (("location", 3), ("rotation_quaternion", 4))
_LINEAR = 1  # index of 'LINEAR' in Blender's keyframe interpolation enum


def read_trajectory(path):
    """Body name -> [(frame, x, q)] from a trajectory.csv (docs/outputs.md),
    up to its last complete frame. Raises OSError when the file cannot be
    read and ValueError, naming the file, when it is not an oba trajectory."""
    with open(path, newline="") as f:
        text = f.read()
    if not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]  # an unfinished last line
    lines = text.splitlines(True)
    if not lines or not lines[0].startswith("# oba-trajectory"):
        raise ValueError(f"{path} is not an oba trajectory (no '# oba-trajectory' first line)")
    try:
        bodies = int(lines[0].split("bodies=")[1])
        if bodies <= 0:
            raise ValueError(f"bodies={bodies}")
        header, *rows = csv.reader(lines[1:])
        col = {name: i for i, name in enumerate(header)}
        rows = rows[:len(rows) - len(rows) % bodies]  # a last frame cut short
        samples = {}
        for r in rows:
            x = tuple(float(r[col[k]]) for k in ("x", "y", "z"))
            q = tuple(float(r[col[k]]) for k in ("qw", "qx", "qy", "qz"))
            samples.setdefault(r[col["name"]], []).append((int(r[col["frame"]]), x, q))
    except (IndexError, KeyError, ValueError) as e:
        # A missing header, column or field, or one that is not a number.
        raise ValueError(f"{path} is not a readable oba trajectory: {type(e).__name__} {e}") from e
    return samples


def _replace_curves(obj, values_by_channel, first_frame):
    """Replaces the object's location and rotation_quaternion curves by
    LINEAR keys at first_frame, first_frame + 1, ..."""
    if obj.animation_data is None:
        obj.animation_data_create()
    if obj.animation_data.action is None:
        obj.animation_data.action = bpy.data.actions.new(f"{obj.name}Action")
        obj[ACTION_CREATED] = True
    action = obj.animation_data.action
    if action.users > 1:
        # Shared with other objects (linked duplicates): keying it would move
        # them all, so this object gets its own copy.
        action = action.copy()
        obj.animation_data.action = action
    for path, _ in CHANNELS:
        for fc in [fc for fc in action.fcurves if fc.data_path == path]:
            action.fcurves.remove(fc)
    for path, size in CHANNELS:
        for index in range(size):
            values = values_by_channel[path][index]
            fc = action.fcurves.new(path, index=index, action_group="oba")
            fc.keyframe_points.add(len(values))
            co = []
            for k, v in enumerate(values):
                co += (first_frame + k, v)
            fc.keyframe_points.foreach_set("co", co)
            fc.keyframe_points.foreach_set("interpolation", [_LINEAR] * len(values))
            fc.update()


def apply_trajectory(scene, exported, samples):
    """Keys every dynamic body of `exported` (an ExportedScene) from
    `samples` (read_trajectory). Returns the objects keyed and the names of
    those no longer in the scene (deleted or renamed while oba ran)."""
    keyed, missing = 0, []
    unit = exported.unit
    for body in exported.bodies:
        if body.kind != "dynamic":
            continue
        obj = bpy.data.objects.get(body.name)
        if obj is None:
            missing.append(body.name)
            continue
        track = samples[body.name]
        _, x0, q0 = track[0]
        # c, the centre of mass in the user frame: x0 = position + R(q0) c.
        com = g.quat_rotate(g.quat_conjugate(g.quat_normalized(q0)), g.sub(x0, body.position))
        channels = {"location": ([], [], []), "rotation_quaternion": ([], [], [], [])}
        previous = None
        for _, x, q in track:
            q = g.quat_normalized(q)
            if previous is not None and sum(a * b for a, b in zip(q, previous)) < 0.0:
                q = tuple(-c for c in q)  # keys interpolate component-wise: keep them on one side
            previous = q
            origin = g.sub(x, g.quat_rotate(q, com))
            for k in range(3):
                channels["location"][k].append(origin[k] / unit)
            for k in range(4):
                channels["rotation_quaternion"][k].append(q[k])
        if KEYED not in obj:
            obj[ROTATION_MODE] = obj.rotation_mode
        obj.rotation_mode = 'QUATERNION'
        _replace_curves(obj, channels, exported.frame_start)
        obj[KEYED] = True
        keyed += 1
    world = scene.rigidbody_world
    if keyed and world is not None:
        if WORLD_WAS_ENABLED not in scene:
            scene[WORLD_WAS_ENABLED] = world.enabled
        world.enabled = False
    return keyed, missing


def keyed_objects(scene):
    return [o for o in scene.objects if o.get(KEYED)]


def clear_keyframes(scene):
    """Removes oba's keys from every object that has them, leaving each at
    its pose of the first key (where the simulation started), restores its
    rotation mode and the Rigid Body World. Returns the number of objects."""
    objects = keyed_objects(scene)
    for obj in objects:
        action = obj.animation_data.action if obj.animation_data else None
        if action is not None:
            for path, size in CHANNELS:
                curves = [fc for fc in action.fcurves if fc.data_path == path]
                for fc in curves:
                    if len(fc.keyframe_points):
                        getattr(obj, path)[fc.array_index] = fc.keyframe_points[0].co[1]
                    action.fcurves.remove(fc)
            if obj.get(ACTION_CREATED) and not action.fcurves:
                obj.animation_data.action = None
                if action.users == 0:
                    bpy.data.actions.remove(action)
        obj.rotation_mode = obj.get(ROTATION_MODE, obj.rotation_mode)
        for key in (KEYED, ROTATION_MODE, ACTION_CREATED):
            if key in obj:
                del obj[key]
    if WORLD_WAS_ENABLED in scene:
        if scene.rigidbody_world is not None:
            scene.rigidbody_world.enabled = bool(scene[WORLD_WAS_ENABLED])
        del scene[WORLD_WAS_ENABLED]
    return len(objects)
