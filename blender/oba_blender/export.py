"""A Blender scene's rigid bodies as an oba scene (docs/scene-format.md).

export_scene() reads the objects of the scene's Rigid Body World at the
first frame of the scene's range and returns an ExportedScene: the bodies
with their shapes, poses, materials and paths, and a report of what could
not be mapped or was approximated. It changes nothing in the .blend (the
current frame is restored). ExportedScene.to_json() writes the scene file;
the densities come from volumes that oba itself computes (runner.volumes),
because only oba knows the exact volume of a union of parts.

Units: oba is SI and z up, like Blender; a Blender unit is
unit_settings.scale_length metres, applied to every length, velocity and
to gravity.
"""
import math

from . import geometry as g
from .geometry import as_typed
from . import shapes

# Custom properties of an object that give its initial velocities, in world
# axes: Blender units per second and radians per second.
VELOCITY_PROPERTY = "oba_velocity"
ANGULAR_VELOCITY_PROPERTY = "oba_angular_velocity"


class Report:
    """What the user is told: errors stop the run, warnings and notes do not."""

    def __init__(self):
        self.errors, self.warnings, self.notes = [], [], []
        self.unmapped = []  # (object name, reason)

    def lines(self):
        return ([("ERROR", m) for m in self.errors] + [("WARNING", m) for m in self.warnings] +
                [("INFO", m) for m in self.notes])


class Body:
    """One oba body: the Blender object it comes from and what oba gets."""

    def __init__(self, obj, kind):
        self.name = obj.name  # the oba body is named after the object
        self.kind = kind      # "dynamic", "static" or "animated"
        self.position = None  # user frame (the object's origin), metres
        self.orientation = None  # (w, x, y, z)
        self.parts = []
        self.friction = as_typed(obj.rigid_body.friction)
        self.restitution = as_typed(obj.rigid_body.restitution)
        self.mass = as_typed(obj.rigid_body.mass)
        self.velocity = None
        self.angular_velocity = None
        self.keyframes = None  # animated: [(time, position, orientation)]
        self.color = _color(obj)


class ExportedScene:
    def __init__(self, scene):
        self.scene_name = scene.name
        self.bodies = []
        self.report = Report()
        self.frame_start = scene.frame_start
        self.frame_end = scene.frame_end
        self.fps = scene.render.fps / scene.render.fps_base
        self.unit = scene.unit_settings.scale_length or 1.0
        self.frame_time = 1.0 / self.fps
        self.gravity = (0.0, 0.0, 0.0)
        self.solver = {}
        self.joints = []  # (body name, body name, point in metres)

    @property
    def frames(self):
        return self.frame_end - self.frame_start

    def body(self, name):
        return next(b for b in self.bodies if b.name == name)

    def to_json(self, volumes=None):
        """The scene as a dict for json.dump. With `volumes` (body name ->
        m^3) each dynamic body's density is its Blender mass over its volume;
        without, every density is 1, so that `oba info --json` gives volumes."""
        materials, shapes_, bodies, paths = [], [], [], []
        material_names = {}
        for b in self.bodies:
            density = 1.0
            if volumes is not None and b.kind == "dynamic":
                density = b.mass / volumes[b.name]
            key = (b.friction, b.restitution, density)
            if key not in material_names:
                material_names[key] = f"material{len(materials)}"
                materials.append({"name": material_names[key], "friction": b.friction,
                                  "restitution": b.restitution, "density": density})
            shape_name = f"shape:{b.name}"
            if len(b.parts) == 1 and "position" not in b.parts[0] and "orientation" not in b.parts[0]:
                shapes_.append({"name": shape_name, **b.parts[0]})
            else:
                shapes_.append({"name": shape_name, "type": "compound", "parts": b.parts})
            body = {"name": b.name, "shape": shape_name, "material": material_names[key], "kind": b.kind,
                    "color": list(b.color)}
            if b.kind == "animated":
                path_name = f"path:{b.name}"
                paths.append({"name": path_name, "interpolation": "linear",
                              "keyframes": [{"time": t, "position": list(p), "orientation": list(q)}
                                            for t, p, q in b.keyframes]})
                body["path"] = path_name
            else:
                body["position"] = list(b.position)
                body["orientation"] = list(b.orientation)
            if b.velocity is not None:
                body["velocity"] = list(b.velocity)
            if b.angular_velocity is not None:
                body["angular_velocity"] = list(b.angular_velocity)
            bodies.append(body)
        return {"name": self.scene_name, "description": "exported from Blender by the oba add-on",
                "gravity": list(self.gravity), "frame_time": self.frame_time, "frames": self.frames,
                "solver": self.solver, "materials": materials, "shapes": shapes_, "paths": paths,
                "bodies": bodies,
                "joints": [{"bodies": [a, b], "point": list(p)} for a, b, p in self.joints]}


def _color(obj):
    material = obj.active_material
    rgba = material.diffuse_color if material is not None else obj.color
    return tuple(min(max(float(c), 0.0), 1.0) for c in rgba[:3])


def _matrix(m):
    """A mathutils 4x4 matrix as 3x4 rows of doubles."""
    return [[float(m[i][j]) for j in range(4)] for i in range(3)]


def _user_frame(m, unit):
    """The pose of an object's user frame (its origin, its rotation without
    scale) from its world matrix rows, in metres."""
    position = (m[0][3] * unit, m[1][3] * unit, m[2][3] * unit)
    cols = [(m[0][k], m[1][k], m[2][k]) for k in range(3)]
    if min(g.norm(c) for c in cols[:2]) == 0.0:
        raise shapes.Unmappable("its scale is zero along an axis")
    axes = [g.scale(c, 1.0 / g.norm(c)) for c in cols]
    # Gram-Schmidt: Blender's float32 matrices are orthogonal only to 1e-7.
    x = axes[0]
    y = g.sub(axes[1], g.scale(x, g.dot(x, axes[1])))
    y = g.scale(y, 1.0 / g.norm(y))
    z = g.cross(x, y)
    return position, shapes.matrix_to_quaternion([x, y, z])


def _to_user(user_position, user_orientation, m, unit):
    """The affine map from an object's local coordinates (world matrix rows
    `m`, Blender units) to a user frame given in metres."""
    inverse = g.quat_conjugate(user_orientation)
    cols = [g.quat_rotate(inverse, (m[0][k] * unit, m[1][k] * unit, m[2][k] * unit)) for k in range(3)]
    t = g.quat_rotate(inverse, g.sub((m[0][3] * unit, m[1][3] * unit, m[2][3] * unit), user_position))
    return [[cols[0][i], cols[1][i], cols[2][i], t[i]] for i in range(3)]


def _own_scale(obj, to_user, unit):
    """An object's map into its own user frame is its scale, up to float32
    noise of about 1e-7: made exact (zeros off the diagonal; the scale the
    user typed when nothing but the object's own transform places it), so
    that a scaled box stays a box and not a compound of one slightly turned
    part. A sheared map (under a non-uniformly scaled parent) is left as it
    is."""
    largest = max(abs(to_user[i][j]) for i in range(3) for j in range(3))
    if any(abs(to_user[i][j]) > 1e-6 * largest for i in range(3) for j in range(3) if i != j):
        return to_user
    if obj.parent is None and not obj.constraints:
        sizes = [as_typed(abs(obj.scale[k] * obj.delta_scale[k])) * unit for k in range(3)]
    else:
        sizes = [abs(to_user[k][k]) for k in range(3)]
    return [[math.copysign(sizes[i], to_user[i][i]) if j == i else 0.0 for j in range(3)] + [0.0] for i in range(3)]


def _vector_property(obj, key, unit, report):
    if key not in obj:
        return None
    try:
        v = tuple(float(c) for c in obj[key])
    except (TypeError, ValueError):
        v = ()
    if len(v) != 3 or not all(math.isfinite(c) for c in v):
        report.warnings.append(f"'{obj.name}': custom property {key} must be 3 numbers; ignored")
        return None
    return g.scale(v, unit)


def _kind(obj, report):
    rb = obj.rigid_body
    if rb.kinematic:
        return "animated"
    if rb.type == 'PASSIVE':
        return "static"
    if not rb.enabled:
        report.notes.append(f"'{obj.name}': Dynamic is off at the first frame: exported as static")
        return "static"
    return "dynamic"


def rigid_body_objects(scene):
    """The objects Blender's rigid body world simulates, in a stable order."""
    world = scene.rigidbody_world
    if world is None or world.collection is None:
        return []
    return sorted((o for o in world.collection.all_objects if o.rigid_body is not None), key=lambda o: o.name)


def export_scene(scene, depsgraph, settings=None, bullet_friction=True):
    """Reads the scene's rigid bodies (see the module's comment). `settings`
    is a dict of oba solver keys for the scene's "solver" object. With
    `bullet_friction`, each friction is squared: oba combines two by the
    geometric mean, so a pair then gets the product of the two objects'
    values, as Blender's Bullet combines them."""
    ex = ExportedScene(scene)
    report = ex.report
    world = scene.rigidbody_world
    if world is None:
        report.errors.append("the scene has no Rigid Body World (Scene Properties > Rigid Body World)")
        return ex
    ex.frame_time = world.time_scale / ex.fps
    if scene.use_gravity:
        weight = world.effector_weights.gravity * world.effector_weights.all
        ex.gravity = g.scale(tuple(as_typed(c) for c in scene.gravity), ex.unit * as_typed(weight))
    ex.solver = dict(settings or {})
    if ex.frames < 1:
        report.errors.append(f"the frame range {ex.frame_start}-{ex.frame_end} has no frame to simulate")
        return ex

    original_frame = scene.frame_current, scene.frame_subframe
    try:
        scene.frame_set(ex.frame_start)
        _read_bodies(scene, depsgraph, ex, bullet_friction)
        _sample_paths(scene, ex)
    finally:
        scene.frame_set(original_frame[0], subframe=original_frame[1])
    _read_joints(world, ex)
    if not ex.bodies:
        report.errors.append("no object of the Rigid Body World can be simulated")
    elif not any(b.kind == "dynamic" for b in ex.bodies):
        report.warnings.append("no Active rigid body: nothing will move but the animated ones")
    return ex


def _read_bodies(scene, depsgraph, ex, bullet_friction):
    report = ex.report
    for obj in rigid_body_objects(scene):
        if shapes.is_compound_child(obj):
            continue  # a part of its parent
        notes, warnings = [], []
        try:
            body = _read_body(obj, depsgraph, ex, notes, warnings)
        except shapes.Unmappable as e:
            report.unmapped.append((obj.name, str(e)))
            report.warnings.append(f"'{obj.name}' is not simulated: {e}")
            continue
        if bullet_friction:
            body.friction = float(f"{body.friction * body.friction:.15g}")
        report.notes.extend(f"'{obj.name}' {n}" for n in notes)
        report.warnings.extend(f"'{obj.name}': {w}" for w in warnings)
        ex.bodies.append(body)


def _read_body(obj, depsgraph, ex, notes, warnings):
    kind = _kind(obj, ex.report)
    if obj.type != 'MESH':
        raise shapes.Unmappable(f"it is a {obj.type.lower()}, not a mesh")
    if kind == "dynamic" and obj.parent is not None:
        raise shapes.Unmappable(f"it is parented to '{obj.parent.name}': oba keys world transforms "
                                "(clear the parent with Alt P > Clear and Keep Transformation)")
    body = Body(obj, kind)
    m = _matrix(obj.matrix_world)
    body.position, body.orientation = _user_frame(m, ex.unit)
    if obj.rigid_body.collision_shape == 'COMPOUND':
        children = shapes.compound_children(obj)
        if not children:
            raise shapes.Unmappable("it is a Compound Parent without rigid body children")
        for child in children:
            if child.rigid_body.collision_shape == 'COMPOUND':
                raise shapes.Unmappable(f"its child '{child.name}' is a Compound Parent itself")
            to_user = _to_user(body.position, body.orientation, _matrix(child.matrix_world), ex.unit)
            child_notes, child_warnings = [], []
            body.parts += shapes.object_parts(child, to_user, depsgraph, child_notes, child_warnings)
            notes.extend(f"(child '{child.name}') {n}" for n in child_notes)
            warnings.extend(f"child '{child.name}': {w}" for w in child_warnings)
    else:
        to_user = _own_scale(obj, _to_user(body.position, body.orientation, m, ex.unit), ex.unit)
        body.parts = shapes.object_parts(obj, to_user, depsgraph, notes, warnings)
    if kind == "dynamic":
        body.velocity = _vector_property(obj, VELOCITY_PROPERTY, ex.unit, ex.report)
        body.angular_velocity = _vector_property(obj, ANGULAR_VELOCITY_PROPERTY, 1.0, ex.report)
        if not body.mass > 0.0:
            raise shapes.Unmappable("its mass is not positive")
    elif VELOCITY_PROPERTY in obj or ANGULAR_VELOCITY_PROPERTY in obj:
        notes.append(f"is {kind}: its initial velocity properties are ignored")
    if body.restitution > 1.0:
        notes.append(f"has bounciness {body.restitution:g}: oba takes at most 1")
        body.restitution = 1.0
    return body


def _read_joints(world, ex):
    """Point constraints become oba's joints (docs/scene-format.md), which
    hold a common point of two bodies together; the other kinds of
    constraint have no oba counterpart and are listed."""
    if world.constraints is None:
        return
    kinds = {b.name: b.kind for b in ex.bodies}
    for obj in sorted(world.constraints.all_objects, key=lambda o: o.name):
        c = obj.rigid_body_constraint
        if c is None:
            continue
        if not c.enabled:
            reason = "it is disabled"
        elif c.type != 'POINT':
            reason = f"oba's joints are Point constraints only, not {c.type.title()}"
        elif c.object1 is None or c.object2 is None or c.object1 == c.object2:
            reason = "it does not link two objects"
        elif c.object1.name not in kinds or c.object2.name not in kinds:
            reason = "it links an object that is not simulated"
        elif "dynamic" not in (kinds[c.object1.name], kinds[c.object2.name]):
            reason = "neither of its objects is Active"
        else:
            if c.use_breaking:
                ex.report.notes.append(f"'{obj.name}': oba's joints do not break")
            point = g.scale(tuple(float(v) for v in obj.matrix_world.translation), ex.unit)
            ex.joints.append((c.object1.name, c.object2.name, point))
            continue
        ex.report.unmapped.append((obj.name, reason))
        ex.report.warnings.append(f"'{obj.name}' is not simulated: {reason}")


def _sample_paths(scene, ex):
    """One keyframe a frame for each animated body, from its world matrix:
    whatever moves the object in Blender (keys, drivers, constraints,
    parents) moves the oba body."""
    animated = [b for b in ex.bodies if b.kind == "animated"]
    if not animated:
        return
    for b in animated:
        b.keyframes = []
    objects = {o.name: o for o in rigid_body_objects(scene)}  # also those outside the view layer
    for frame in range(ex.frame_start, ex.frame_end + 1):
        scene.frame_set(frame)
        time = (frame - ex.frame_start) * ex.frame_time
        for b in animated:
            try:
                position, orientation = _user_frame(_matrix(objects[b.name].matrix_world), ex.unit)
            except shapes.Unmappable as e:
                ex.report.errors.append(f"'{b.name}' at frame {frame}: {e}")
                return
            if b.keyframes and sum(p * q for p, q in zip(orientation, b.keyframes[-1][2])) < 0.0:
                orientation = tuple(-c for c in orientation)  # the same rotation, the short way round
            b.keyframes.append((time, position, orientation))
