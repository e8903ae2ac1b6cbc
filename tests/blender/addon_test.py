# The Blender add-on's tests (docs/blender.md), one scenario a run:
#
#   blender -b --factory-startup --python addon_test.py -- SCENARIO OBA POSE_CHECK OUT ADDON_DIR ZIP
#
# pile     a floor, twenty boxes and spheres, a convex-hull mesh and a compound:
#          export -> oba run -> import; keys on every active object at the
#          scene's fps, poses equal to oba's trajectory and no overlaps
#          (pose_check), masses, the initial-velocity property, a second
#          import replaces the keys, clearing restores the scene
# paddle   an animated passive paddle pushes three boxes along its keyed path
# report   a non-convex mesh is reported, an unmappable object listed, loose
#          parts become parts; the operator runs headless; oba's refusal of
#          overlapping objects, by 0.1 m or by 1e-5 m, comes back naming them
#          and the depth
# cancel   a cancelled run leaves the scene and the saved .blend unchanged
# names    long names, one the prefix of another: the volumes and masses by name
# trajectory  a trajectory.csv empty, cut short or not oba's: the modal
#          operator reports an error naming the file and keys nothing
# install  the zip installs through Blender's add-on installer and simulates
#
# Exits 0 when every check passes, 1 when one fails.
import json
import math
import os
import shutil
import subprocess
import sys
import time

import bpy

scenario, oba, pose_check, out, addon_dir, addon_zip = sys.argv[sys.argv.index("--") + 1:]
failures = []
sys.path.insert(0, os.path.join(addon_dir, "examples"))
import pile  # noqa: E402  (blender/examples/pile.py)
from pile import cube, rigid  # noqa: E402


def check(condition, message):
    if not condition:
        failures.append(message)
        print("addon_test: FAIL:", message)
    return condition


def fresh_out():
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out)


def enable_addon():
    import addon_utils
    if addon_dir not in sys.path:
        sys.path.insert(0, addon_dir)
    addon_utils.enable("oba_blender", default_set=True)
    bpy.context.preferences.addons["oba_blender"].preferences.oba_path = oba
    import oba_blender
    return oba_blender


def new_scene(fps, start, end):
    """An empty scene; the factory settings disable add-ons, so the add-on
    is enabled again (except for the install scenario, which installs it)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    if scenario != "install":
        enable_addon()
    scene = bpy.context.scene
    scene.render.fps = fps
    scene.frame_start, scene.frame_end = start, end
    return scene


def build_pile(frame_end=41):
    """The issue's scene, the worked example of docs/blender.md."""
    new_scene(25, 1, frame_end)
    return pile.build_pile(frame_end)


def fingerprint(scene):
    """Everything a run could change, as comparable values."""
    state = {"frame": scene.frame_current, "range": (scene.frame_start, scene.frame_end),
             "fps": (scene.render.fps, scene.render.fps_base), "scene props": sorted(scene.keys()),
             "world": scene.rigidbody_world.enabled, "actions": sorted(a.name for a in bpy.data.actions),
             "counts": (len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.texts))}
    for o in scene.objects:
        curves = []
        if o.animation_data and o.animation_data.action:
            for fc in o.animation_data.action.fcurves:
                curves.append((fc.data_path, fc.array_index, [tuple(k.co) for k in fc.keyframe_points]))
        state[o.name] = ([tuple(r) for r in o.matrix_world], o.rotation_mode, sorted(o.keys()), curves)
    return state


def run_job(addon, scene, settings=None):
    job = addon.job.SimulationJob(scene, bpy.context.evaluated_depsgraph_get(), oba, settings, out)
    for level, message in job.report.lines():
        print(f"addon_test: report {level}: {message}")
    return job, job.run_to_end()


def judge_poses(scene, exported, name="poses.csv"):
    """Writes what Blender has at every keyed frame, each exported object's
    world pose in metres, and lets pose_check compare it with oba's
    trajectory and look for overlaps. A keyed object's pose is its keyed
    location and quaternion (float32 keys; its world matrix, rebuilt from
    them in float32, must agree within 1e-6), the others' their world
    matrix."""
    path = os.path.join(out, name)
    unit = exported.unit
    with open(path, "w") as f:
        f.write("frame,name,x,y,z,qw,qx,qy,qz\n")
        for frame in range(scene.frame_start, scene.frame_end + 1):
            scene.frame_set(frame)
            for b in exported.bodies:
                obj = scene.objects[b.name]
                location, rotation, _ = obj.matrix_world.decompose()
                if obj.get("oba_keyed"):
                    turn = rotation.rotation_difference(obj.rotation_quaternion.normalized()).angle
                    drift = max((location - obj.location).length, min(turn, 2 * math.pi - turn))  # q ~ -q
                    check(drift < 1e-6, f"{b.name}'s world matrix is {drift} from its keys at frame {frame}")
                    location, rotation = obj.location, obj.rotation_quaternion
                name_field = '"' + b.name.replace('"', '""') + '"'
                values = [c * unit for c in location] + list(rotation)
                f.write(f"{frame - scene.frame_start},{name_field}," + ",".join(repr(v) for v in values) + "\n")
    result = subprocess.run([pose_check, os.path.join(out, "scene.json"), os.path.join(out, "trajectory.csv"), path],
                            capture_output=True, text=True)
    print(result.stdout.strip(), result.stderr.strip())
    check(result.returncode == 0, f"pose_check failed: {result.stdout.strip()} {result.stderr.strip()}")
    return result.stdout


def keyed_frames(obj):
    """data path -> [[frames of the keys] per index], and the interpolations."""
    curves = {}
    interpolations = set()
    for fc in obj.animation_data.action.fcurves:
        curves.setdefault(fc.data_path, {})[fc.array_index] = [k.co[0] for k in fc.keyframe_points]
        interpolations |= {k.interpolation for k in fc.keyframe_points}
    return curves, interpolations


def check_keys(scene, exported):
    frames = list(range(scene.frame_start, scene.frame_end + 1))
    dynamic = [b for b in exported.bodies if b.kind == "dynamic"]
    for b in dynamic:
        obj = scene.objects[b.name]
        if not check(obj.animation_data and obj.animation_data.action, f"{b.name} has no action"):
            continue
        curves, interpolations = keyed_frames(obj)
        check(sorted(curves) == ["location", "rotation_quaternion"], f"{b.name}: curves {sorted(curves)}")
        for path, size in (("location", 3), ("rotation_quaternion", 4)):
            for i in range(size):
                check(curves.get(path, {}).get(i) == frames, f"{b.name} {path}[{i}] keys are not on frames "
                      f"{frames[0]}-{frames[-1]}")
        check(interpolations == {'LINEAR'}, f"{b.name}: interpolations {interpolations}")
        check(obj.rotation_mode == 'QUATERNION', f"{b.name}: rotation mode {obj.rotation_mode}")
    return len(dynamic)


def check_masses(addon, exported):
    """oba's mass of each dynamic body (`oba info --json` on the run's
    scene.json) is the exported mass, the decimal the user typed (0.55), to
    1e-9 relative, so Blender's float32 of it (0.550000011920929) to 1e-7."""
    masses = addon.runner.volumes(oba, os.path.join(out, "scene.json"), [b.name for b in exported.bodies])
    worst = 0.0
    for b in exported.bodies:
        if b.kind == "dynamic":
            error = abs(masses[b.name] - b.mass) / b.mass
            worst = max(worst, error)
            check(error <= 1e-9, f"{b.name}: oba's mass {masses[b.name]} is not the exported {b.mass}")
            blender_mass = bpy.data.objects[b.name].rigid_body.mass
            check(abs(masses[b.name] - blender_mass) <= 1e-7 * blender_mass,
                  f"{b.name}: oba's mass {masses[b.name]} is not Blender's {blender_mass}")
    print(f"addon_test: oba's masses are within {worst:.1e} of the exported ones (relative)")


def scenario_pile(addon):
    fresh_out()
    scene = build_pile()
    original = {o.name: [tuple(r) for r in o.matrix_world] for o in scene.objects}
    job, keyed = run_job(addon, scene)
    ex = job.exported
    kinds = sorted(b.kind for b in ex.bodies)
    check(kinds.count("dynamic") == 22 and kinds.count("static") == 1, f"kinds {kinds}")
    check(not ex.report.unmapped, f"unmapped {ex.report.unmapped}")
    check(keyed == 22, f"{keyed} objects keyed, expected 22")
    with open(os.path.join(out, "scene.json")) as f:
        exported_json = json.load(f)
    check(abs(exported_json["frame_time"] - 1 / 25) < 1e-15 and exported_json["frames"] == 40,
          f"frame_time {exported_json['frame_time']}, frames {exported_json['frames']}: not the scene's 25 fps, 1-41")
    check(scene.render.fps == 25, "the scene's frame rate changed")
    shapes = {s["name"]: s for s in exported_json["shapes"]}
    materials = {m["name"]: m for m in exported_json["materials"]}
    floor = next(b for b in exported_json["bodies"] if b["name"] == "Floor")
    check(materials[floor["material"]]["friction"] == 0.36,
          f"the floor's friction 0.6 is {materials[floor['material']]['friction']} in oba, not 0.6^2 (Bullet's product)")
    check(shapes["shape:Cone"]["type"] == "hull", "the cone is not a hull")
    check(shapes["shape:L"]["type"] == "compound" and len(shapes["shape:L"]["parts"]) == 2,
          "the compound is not two parts")
    check(check_keys(scene, ex) == 22, "not every active object is checked")

    samples = addon.keyframes.read_trajectory(os.path.join(out, "trajectory.csv"))
    first, last = samples["Box00"][0], samples["Box00"][-1]
    check(last[0] == 40, f"the trajectory ends at frame {last[0]}")
    with open(os.path.join(out, "trajectory.csv")) as f:
        rows = f.read().splitlines()
    box0_row0 = next(r for r in rows if r.startswith("0,0,") and ",Box00," in r).split(",")
    check(abs(float(box0_row0[11]) - 0.5) < 1e-12, f"Box00 starts at vx {box0_row0[11]}, not oba_velocity's 0.5")
    l_row0 = next(r for r in rows if r.startswith("0,0,") and ",L," in r).split(",")
    check(abs(float(l_row0[16]) - 4.0) < 1e-12, f"L starts at wz {l_row0[16]}, not oba_angular_velocity's 4")
    check(any(abs(a - b) > 0.05 for a, b in zip(first[1], last[1])), "Box00 did not move")
    check_masses(addon, ex)
    judge_poses(scene, ex)

    # A second import replaces the keys.
    check(addon.keyframes.apply_trajectory(scene, ex, samples) == (22, []), "the second import did not key 22")
    check_keys(scene, ex)
    check(len(bpy.data.actions) == 22, f"{len(bpy.data.actions)} actions after a second import, expected 22")
    # A second run starts from the keyed first frame and replaces the keys.
    job, keyed = run_job(addon, scene)
    check(keyed == 22 and len(bpy.data.actions) == 22, f"a second run keyed {keyed}, {len(bpy.data.actions)} actions")
    check_keys(scene, job.exported)
    judge_poses(scene, job.exported, "poses-second-run.csv")
    # Clearing removes them and puts each object back at its start.
    cleared = addon.keyframes.clear_keyframes(scene)
    check(cleared == 22, f"{cleared} objects cleared")
    check(scene.rigidbody_world.enabled, "the Rigid Body World is still off after clearing")
    scene.frame_set(scene.frame_start)
    for o in scene.objects:
        if o.animation_data and o.animation_data.action and o.animation_data.action.fcurves:
            check(False, f"{o.name} still has curves after clearing")
        error = max(abs(a - b) for ra, rb in zip(original[o.name], [tuple(r) for r in o.matrix_world])
                    for a, b in zip(ra, rb))
        check(error < 1e-6, f"{o.name} is {error} away from its start after clearing")
        check(o.rotation_mode == 'XYZ', f"{o.name}: rotation mode {o.rotation_mode} after clearing")


def scenario_paddle(addon):
    fresh_out()
    scene = new_scene(30, 1, 31)
    rigid(cube("Floor", 2, (0, 0, -0.1), scale=(3, 1.5, 0.1)), 'PASSIVE', 'BOX', friction=0.5)
    paddle = rigid(cube("Paddle", 1, (-1.5, 0, 0.16), scale=(0.1, 1.2, 0.3)), 'PASSIVE', 'BOX')
    paddle.rigid_body.kinematic = True
    paddle.keyframe_insert("location", frame=1)
    paddle.location.x = 1.0
    paddle.keyframe_insert("location", frame=31)  # Bezier keys: the path follows Blender's curve
    boxes = []
    for i, x in enumerate((-0.8, -0.2, 0.4)):
        boxes.append(rigid(cube(f"Box{i}", 0.3, (x, 0.05 * i, 0.151)), 'ACTIVE', 'BOX', mass=0.5, friction=0.4))
    job, keyed = run_job(addon, scene)
    check(keyed == 3, f"{keyed} objects keyed")
    with open(os.path.join(out, "scene.json")) as f:
        exported_json = json.load(f)
    path = exported_json["paths"][0]["keyframes"]
    check(len(path) == 31, f"the paddle's path has {len(path)} keys, expected one a frame (31)")
    check(abs(path[15]["position"][0] - paddle.animation_data.action.fcurves[0].evaluate(16)) < 1e-6,
          "the paddle's path at frame 16 is not its keyed location")
    judge_poses(scene, job.exported)
    scene.frame_set(31)
    for i, box in enumerate(boxes):
        moved = box.matrix_world.translation.x - (-0.8, -0.2, 0.4)[i]
        print(f"addon_test: {box.name} pushed {moved:.3f} m along x")
        check(moved > 0.5, f"{box.name} moved {moved} m along x: the paddle did not push it")
        check(box.matrix_world.translation.x > paddle.matrix_world.translation.x,
              f"{box.name} is behind the paddle at the end")

    # The run's animation.glb through File > Import > oba animation (.glb), into
    # a fresh scene at Blender's default 24 fps: it comes in at the run's
    # 30 fps over frames 0-30, numpy or not.
    samples = addon.keyframes.read_trajectory(os.path.join(out, "trajectory.csv"))
    try:
        import numpy  # noqa: F401  (Blender's glTF importer needs it)
    except ImportError:
        print("addon_test: numpy is missing (python3-numpy): the .glb import is not checked")
        return
    scene = new_scene(24, 1, 250)
    result = bpy.ops.oba.import_glb(filepath=os.path.join(out, "animation.glb"))
    check(result == {'FINISHED'}, f"oba.import_glb returned {result}")
    check((scene.render.fps, scene.render.fps_base) == (30, 1.0), f"imported at {scene.render.fps} fps")
    check((scene.frame_start, scene.frame_end) == (0, 30), f"frame range {scene.frame_start}-{scene.frame_end}")
    for frame in (0, 15, 30):
        scene.frame_set(frame)
        for name in ("Box0", "Box2", "Paddle"):
            x = samples[name][frame][1]
            error = max(abs(a - b) for a, b in zip(bpy.data.objects[name].matrix_world.translation, x))
            check(error < 1e-5, f"{name} in the .glb is {error} m from the trajectory at frame {frame}")


def linked_object(name, mesh, bm):
    """An object of the scene's collection with `bm`'s geometry, written into `mesh` (`bm` is freed)."""
    bm.to_mesh(mesh)
    bm.free()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.collection.objects.link(obj)
    return obj


def l_block(name):
    import bmesh
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    outline = [(0, 0), (0.6, 0), (0.6, 0.2), (0.2, 0.2), (0.2, 0.6), (0, 0.6)]
    bottom = [bm.verts.new((x, y, 0)) for x, y in outline]
    top = [bm.verts.new((x, y, 0.2)) for x, y in outline]
    bm.faces.new(list(reversed(bottom)))
    bm.faces.new(top)
    for i in range(6):
        j = (i + 1) % 6
        bm.faces.new((bottom[i], bottom[j], top[j], top[i]))
    bmesh.ops.recalc_face_normals(bm, faces=bm.faces)
    return linked_object(name, mesh, bm)


def two_cubes(name):
    import bmesh
    from mathutils import Matrix
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    for x in (-0.3, 0.3):
        bmesh.ops.create_cube(bm, size=0.3, matrix=Matrix.Translation((x, 0, 0)))
    bmesh.ops.reverse_faces(bm, faces=bm.faces)  # inward normals: still convex
    return linked_object(name, mesh, bm)


def scenario_report(addon):
    fresh_out()
    scene = new_scene(24, 1, 11)
    scene.oba.output_dir = out
    rigid(cube("Floor", 2, (0, 0, -0.1), scale=(3, 3, 0.1)), 'PASSIVE', 'BOX')
    block = l_block("L block")
    block.location = (-1, -1, 0.3)
    rigid(block, 'ACTIVE', 'MESH')
    pair = two_cubes("Two cubes")
    pair.location = (1, 1, 0.5)
    rigid(pair, 'ACTIVE', 'MESH')
    empty = bpy.data.objects.new("Empty mesh", bpy.data.meshes.new("Empty mesh"))
    scene.collection.objects.link(empty)
    empty.location = (0, 1.5, 1)
    rigid(empty, 'ACTIVE', 'CONVEX_HULL')
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, segments=180, ring_count=120, location=(-1, 1, 1))
    bpy.context.object.name = "Fine ball"  # 21,422 vertices, all on its hull
    rigid(bpy.context.object, 'ACTIVE', 'CONVEX_HULL')
    bpy.ops.mesh.primitive_cylinder_add(radius=0.2, depth=0.5, location=(1, -1, 0.5))
    bpy.context.object.name = "Tube"
    rigid(bpy.context.object, 'ACTIVE', 'CYLINDER')

    # A pendulum: a box hanging from a static anchor by a Point constraint
    # (oba's joint), and a Hinge constraint, which oba has not.
    rigid(cube("Anchor", 0.2, (2, 0, 2.2)), 'PASSIVE', 'BOX')
    rigid(cube("Pendulum", 0.2, (2.6, 0, 2.0), scale=(5, 1, 1)), 'ACTIVE', 'BOX')
    pivot = bpy.data.objects.new("Pivot", None)
    scene.collection.objects.link(pivot)
    pivot.location = (2, 0, 2)
    bpy.context.view_layer.objects.active = pivot
    bpy.ops.rigidbody.constraint_add(type='POINT')
    pivot.rigid_body_constraint.object1 = bpy.data.objects["Anchor"]
    pivot.rigid_body_constraint.object2 = bpy.data.objects["Pendulum"]
    hinge = bpy.data.objects.new("Hinge", None)
    scene.collection.objects.link(hinge)
    bpy.context.view_layer.objects.active = hinge
    bpy.ops.rigidbody.constraint_add(type='HINGE')
    hinge.rigid_body_constraint.object1 = bpy.data.objects["Tube"]
    hinge.rigid_body_constraint.object2 = bpy.data.objects["Floor"]

    # The L block and the tube share one action (as linked duplicates do),
    # keyed on something else: each must get keys of its own.
    shared = bpy.data.actions.new("shared")
    shared.fcurves.new("color", index=0).keyframe_points.insert(1, 0.5)
    for name in ("L block", "Tube"):
        bpy.data.objects[name].animation_data_create().action = shared

    ex = addon.export.export_scene(scene, bpy.context.evaluated_depsgraph_get(), bullet_friction=False)
    for level, message in ex.report.lines():
        print(f"addon_test: report {level}: {message}")
    check(any("'L block'" in w and "not convex" in w for w in ex.report.warnings),
          f"the non-convex L block is not reported: {ex.report.warnings}")
    check(not any("'Two cubes'" in w for w in ex.report.warnings), "the convex parts of 'Two cubes' are reported")
    check([name for name, _ in ex.report.unmapped] == ["Empty mesh", "Fine ball", "Hinge"],
          f"unmapped: {ex.report.unmapped}")
    check(ex.to_json()["joints"] == [{"bodies": ["Anchor", "Pendulum"], "point": [2.0, 0.0, 2.0]}],
          f"the Point constraint is not the joint: {ex.to_json()['joints']}")
    check("oba takes at most 20000" in dict(ex.report.unmapped)["Fine ball"], "the hull's size is not the reason")
    check(ex.body("L block").friction == 0.5, "without bullet_friction the friction is not Blender's value")
    bpy.data.objects.remove(bpy.data.objects["Fine ball"])  # slow to export, and checked

    # Unit Scale: a Blender unit of 0.5 m halves lengths and gravity.
    scene.unit_settings.scale_length = 0.5
    half = addon.export.export_scene(scene, bpy.context.evaluated_depsgraph_get(), bullet_friction=False)
    scene.unit_settings.scale_length = 1.0
    check(half.body("Tube").position == tuple(0.5 * c for c in ex.body("Tube").position)
          and half.gravity[2] == 0.5 * ex.gravity[2], "the Unit Scale is not applied to positions and gravity")
    check(half.body("Tube").parts[0]["radius"] == 0.5 * ex.body("Tube").parts[0]["radius"],
          "the Unit Scale is not applied to the shapes")
    check(any("'Empty mesh' is not simulated" in w for w in ex.report.warnings), "the unmapped object is not listed")
    check(any("'Tube'" in n and "prism" in n for n in ex.report.notes), "the cylinder's approximation is not noted")
    shapes = {s["name"]: s for s in ex.to_json()["shapes"]}
    check(shapes["shape:Two cubes"]["type"] == "compound" and len(shapes["shape:Two cubes"]["parts"]) == 2,
          "the two loose parts are not two parts")
    check(shapes["shape:L block"]["type"] == "hull", "the L block is not hulled")
    check(shapes["shape:Tube"]["type"] == "prism", "the cylinder is not a prism")

    # The operator, headless: the whole job at once, reports included.
    result = bpy.ops.oba.simulate()
    check(result == {'FINISHED'}, f"oba.simulate returned {result}")
    check(addon.keyframes.keyed_objects(scene) and bpy.data.objects["L block"].get("oba_keyed"),
          "the operator keyed nothing")
    check(not bpy.data.objects["Empty mesh"].get("oba_keyed"), "the unmapped object was keyed")
    actions = [bpy.data.objects[name].animation_data.action for name in ("L block", "Tube")]
    check(actions[0] != actions[1], "the L block and the tube still share their action")
    check(all(a.fcurves.find("color", index=0) for a in actions), "the shared action's own curve is lost")
    # The pendulum swings about the pivot: the end at the pivot stays there.
    pendulum = bpy.data.objects["Pendulum"]
    scene.frame_set(1)
    end = pendulum.matrix_world.inverted() @ pivot.matrix_world.translation
    scene.frame_set(11)
    check(pendulum.matrix_world.translation.z < 1.9, "the pendulum did not swing down")
    drift = ((pendulum.matrix_world @ end) - pivot.matrix_world.translation).length
    check(drift < 1e-3, f"the pendulum's end is {drift} m from the pivot at frame 11")
    check(bpy.data.objects["L block"].matrix_world.translation.x < -0.5 < bpy.data.objects["Tube"].matrix_world.translation.x,
          "the L block and the tube are not where their own keys put them")
    check(bpy.ops.oba.clear() == {'FINISHED'} and not addon.keyframes.keyed_objects(scene), "clearing failed")

    # oba refuses bodies that overlap at the start; the message names them.
    rigid(cube("Overlap A", 0.5, (0, -1.5, 1)), 'ACTIVE', 'BOX')
    rigid(cube("Overlap B", 0.5, (0.1, -1.5, 1.1)), 'ACTIVE', 'BOX')
    try:
        addon.job.SimulationJob(scene, bpy.context.evaluated_depsgraph_get(), oba, None, out)
        check(False, "overlapping objects were simulated")
    except addon.job.JobError as e:
        print("addon_test: oba refused:", e)
        check("'Overlap A'" in str(e) and "'Overlap B'" in str(e), f"the error does not name the objects: {e}")
        check(e.report is not None and "Hinge" in dict(e.report.unmapped), "the refused job lost the export's report")
    # So is an overlap far too small to see: any deeper than the overlap
    # tolerance, with its depth.
    for name in ("Overlap A", "Overlap B"):
        bpy.data.objects.remove(bpy.data.objects[name])
    for depth in ("1e-05", "0.001", "0.004"):
        left = rigid(cube("Touch A", 0.1, (0, -3, 1)), 'ACTIVE', 'BOX')
        right = rigid(cube("Touch B", 0.1, (0.1 - float(depth), -3, 1)), 'ACTIVE', 'BOX')
        try:
            addon.job.SimulationJob(scene, bpy.context.evaluated_depsgraph_get(), oba, None, out)
            check(False, f"objects overlapping by {depth} m were simulated")
        except addon.job.JobError as e:
            check("'Touch A'" in str(e) and "'Touch B'" in str(e) and f"by {depth} m" in str(e),
                  f"the error does not name the objects and the depth {depth}: {e}")
        bpy.data.objects.remove(left)
        bpy.data.objects.remove(right)


def scenario_cancel(addon):
    fresh_out()
    scene = build_pile(frame_end=601)
    blend = os.path.join(out, "before.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    before = fingerprint(scene)
    job = addon.job.SimulationJob(scene, bpy.context.evaluated_depsgraph_get(), oba)
    deadline = time.monotonic() + 60
    while job.run.frames_done < 2 and job.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    check(job.run.frames_done >= 2 and job.poll() is None, f"no progress to cancel ({job.run.frames_done} frames)")
    print(f"addon_test: cancelling after {job.run.frames_done} of {job.run.frames_total} frames")
    job.cancel()
    check(job.run.process.returncode == 130, f"oba exited {job.run.process.returncode}, not 130 (Ctrl-C)")
    check(not os.path.exists(job.dir), "the temporary folder is left behind")
    check(fingerprint(scene) == before, "the scene changed")
    check(not bpy.data.is_dirty, "the .blend is marked as modified")
    after = os.path.join(out, "after.blend")
    bpy.ops.wm.save_as_mainfile(filepath=after)
    bpy.ops.wm.open_mainfile(filepath=after)
    scene = bpy.context.scene
    check(fingerprint(scene) == before, "the saved .blend differs")

    # The operator's modal method: timer events show the frames in the status
    # bar, Esc cancels and changes nothing.
    driver = ModalDriver(addon, scene)
    deadline = time.monotonic() + 60
    while driver.operator._job.run.frames_done < 2 and time.monotonic() < deadline:
        check(driver.modal('TIMER') == {'RUNNING_MODAL'}, "the operator stopped while oba ran")
        time.sleep(0.05)
    check(driver.modal('MOUSEMOVE') == {'PASS_THROUGH'}, "the operator swallowed an event it does not use")
    check(driver.modal('TIMER') == {'RUNNING_MODAL'} and "/600 (Esc cancels)" in (driver.status[-1] or ""),
          f"the status bar reads {driver.status[-1:]}")
    check(driver.modal('ESC') == {'CANCELLED'}, "Esc did not cancel")
    check(driver.status[-1] is None and driver.reports[-1][0] == {'WARNING'}, "the cancel was not reported")
    check(fingerprint(scene) == before, "the scene changed after Esc")
    # And to the end: a short range finishes with the keys, on the objects
    # still there (one is deleted while oba runs: the interface is live).
    scene.frame_end = 11
    driver = ModalDriver(addon, scene)
    bpy.data.objects.remove(bpy.data.objects["Ball01"])
    deadline = time.monotonic() + 60
    while (result := driver.modal('TIMER')) == {'RUNNING_MODAL'} and time.monotonic() < deadline:
        time.sleep(0.05)
    check(result == {'FINISHED'}, f"the operator ended with {result}")
    check(len(addon.keyframes.keyed_objects(scene)) == 21, "the operator did not key the 21 active objects left")
    check(({'WARNING'}, "oba: 'Ball01' is gone from the scene: not keyed") in driver.reports,
          f"the deleted object is not reported: {driver.reports}")
    print("addon_test: the operator reported", driver.reports[-1])

    # A run still going when Blender quits is stopped (what atexit calls).
    scene.frame_end = 601
    job = addon.job.SimulationJob(scene, bpy.context.evaluated_depsgraph_get(), oba)
    addon.runner._stop_all()
    # 130 once oba handles Ctrl-C; killed by it (-SIGINT) if still starting.
    check(job.run.process.returncode in (130, -2), f"at exit oba ended with {job.run.process.returncode}")
    job.close()


def scenario_names(addon):
    """Names longer than `oba info`'s table column (18) and one the prefix of
    the other: each body gets its own volume and Blender's mass, to 1e-9."""
    fresh_out()
    scene = new_scene(24, 1, 6)
    rigid(cube("Floor", 2, (0, 0, -0.1), scale=(2, 2, 0.1)), 'PASSIVE', 'BOX')
    sizes = {"A box with a long name": 0.4, "A box with a long name, and a longer one": 0.6}
    for i, (name, size) in enumerate(sizes.items()):
        # Masses of no 6-digit decimal: a mass read to 6 digits fails the check.
        rigid(cube(name, size, (i - 0.5, 0, size / 2 + 0.01)), 'ACTIVE', 'BOX', mass=(7 + 3 * i) / 3)
    job, keyed = run_job(addon, scene)
    check(keyed == 2, f"{keyed} objects keyed, expected 2")
    ex = job.exported
    names = [b.name for b in ex.bodies]
    unit_density = os.path.join(out, "unit-density.json")
    with open(unit_density, "w") as f:
        json.dump(ex.to_json(), f)
    volumes = addon.runner.volumes(oba, unit_density, names)
    for name, size in sizes.items():
        # The cube's float32 vertices put its volume within 1e-6 of size^3.
        check(abs(volumes[name] - size ** 3) <= 1e-6 * size ** 3, f"{name}: volume {volumes[name]}, not {size ** 3}")
    check_masses(addon, ex)


def scenario_trajectory(addon):
    """What oba left in trajectory.csv replaced by a file that is missing,
    empty, cut short or not a trajectory: the modal operator ends with one
    error report naming the file, and the scene is as it was."""
    fresh_out()
    scene = build_pile(frame_end=4)
    before = fingerprint(scene)

    def cut_frames(text, frames):
        lines = text.splitlines(True)
        bodies = int(lines[0].split("bodies=")[1])
        return "".join(lines[:2 + frames * bodies + 1])  # one row of the next frame too

    def word_for_number(text):
        lines = text.splitlines(True)
        header, row = lines[1].rstrip("\n").split(","), lines[2].rstrip("\n").split(",")  # no commas in the names
        row[header.index("x")] = "zero"
        return "".join(lines[:2] + [",".join(row) + "\n"] + lines[3:])

    cases = [("missing", None, "No such file"),
             ("empty", lambda text: "", "is not an oba trajectory"),
             ("first line only", lambda text: text.splitlines(True)[0], "is not a readable oba trajectory"),
             ("header only", lambda text: "".join(text.splitlines(True)[:2]), "holds no complete frame"),
             ("two frames", lambda text: cut_frames(text, 2), "ends at frame 1, not {frames}"),
             ("unfinished last line", lambda text: text[:-10], "ends at frame {last}, not {frames}"),
             ("a word for a number", word_for_number, "is not a readable oba trajectory"),
             ("renamed body", lambda text: text.replace(",Box00,", ",Box99,"), "has no rows for Box00")]
    for case, damage, expected in cases:
        driver = ModalDriver(addon, scene)
        job = driver.operator._job
        frames = job.exported.frames
        check(job.run.wait() == 0, f"{case}: oba failed: {job.run.messages()}")
        path = os.path.join(job.dir, "trajectory.csv")
        with open(path) as f:
            text = f.read()
        if damage is None:
            os.remove(path)
        else:
            with open(path, "w") as f:
                f.write(damage(text))
        expected = expected.format(frames=frames, last=frames - 1)
        result = driver.modal('TIMER')
        check(result == {'CANCELLED'}, f"{case}: the operator ended with {result}")
        level, message = driver.reports[-1] if driver.reports else (None, "")
        print(f"addon_test: {case}: {message}")
        check(level == {'ERROR'} and expected in message and path in message,
              f"{case}: the report {driver.reports[-1:]} does not say '{expected}' naming {path}")
        check(driver.status[-1] is None, f"{case}: the status bar still reads {driver.status[-1]}")
        k = addon.keyframes
        marked = [o.name for o in scene.objects if any(m in o for m in (k.KEYED, k.ROTATION_MODE, k.ACTION_CREATED))]
        check(not marked and k.WORLD_WAS_ENABLED not in scene, f"{case}: the import marked {marked}")
        check(fingerprint(scene) == before, f"{case}: the scene changed")
        check(not os.path.exists(job.dir), f"{case}: the temporary folder is left behind")


class ModalDriver:
    """Drives the modal operator's methods as Blender's event loop would,
    with a stand-in window manager (headless Blender has no window, so no
    timer): the timer's events, Esc, and what the operator shows."""

    def __init__(self, addon, scene):
        from types import SimpleNamespace
        self.status, self.progress, self.reports = [], [], []
        wm = SimpleNamespace(event_timer_remove=lambda timer: None, progress_end=lambda: None,
                             progress_update=self.progress.append)
        self.context = SimpleNamespace(scene=scene, window_manager=wm,
                                       workspace=SimpleNamespace(status_text_set=self.status.append))
        cls = addon.operators.OBA_OT_simulate
        self.operator = SimpleNamespace(_timer=None, report=lambda level, text: self.reports.append((level, text)))
        self.operator._end = lambda context: cls._end(self.operator, context)
        self.operator._job = addon.job.SimulationJob(scene, bpy.context.evaluated_depsgraph_get(), oba)
        self.modal = lambda event_type: cls.modal(self.operator, self.context, SimpleNamespace(type=event_type))


def scenario_install(_):
    fresh_out()
    new_scene(30, 1, 6)
    bpy.ops.preferences.addon_install(filepath=addon_zip)
    bpy.ops.preferences.addon_enable(module="oba_blender")
    installed = os.path.join(bpy.utils.user_resource('SCRIPTS', path="addons"), "oba_blender", "__init__.py")
    check(os.path.isfile(installed), f"the zip did not install {installed}")
    check(hasattr(bpy.types, "OBA_PT_panel"), "the panel is not registered")
    check(hasattr(bpy.types, "OBA_OT_import_glb"), "File > Import > oba animation is not registered")
    bpy.context.preferences.addons["oba_blender"].preferences.oba_path = oba
    rigid(cube("Floor", 2, (0, 0, -0.1), scale=(2, 2, 0.1)), 'PASSIVE', 'BOX')
    rigid(cube("Box", 0.5, (0, 0, 1)), 'ACTIVE', 'BOX')
    check(bpy.ops.oba.simulate() == {'FINISHED'}, "the installed add-on did not simulate")
    box = bpy.data.objects["Box"]
    check(box.animation_data and len(box.animation_data.action.fcurves) == 7, "the box is not keyed")


started = time.monotonic()
addon = None if scenario == "install" else enable_addon()
globals()["scenario_" + scenario](addon)
print(f"addon_test: {scenario}: {len(failures)} failures in {time.monotonic() - started:.1f} s")
sys.exit(1 if failures else 0)
