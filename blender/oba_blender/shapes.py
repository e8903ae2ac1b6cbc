"""Blender collision shapes as oba shape parts (docs/blender.md, "What maps
to what").

Each function returns the convex parts of one Blender object in the user
frame of the oba body it belongs to, given `to_user`, the affine map (3x4
rows, doubles, metres) from the object's local coordinates to that frame.
For a body's own object it is the object's scale (times the unit scale);
for a child of a Compound Parent it also carries the child's pose relative
to the parent. A part is a dict in the scene format's part syntax
(docs/scene-format.md): "type" and its keys, and "position"/"orientation"
when it is not at the frame's origin.

Sizes follow Blender's own rigid body code: Box, Sphere, Cylinder, Cone and
Capsule are centred on the object's origin (not on its geometry), sized by
half its bounding box; Sphere takes the largest half-dimension as radius;
the quadrics stand on the local z axis.
"""
import math

from . import geometry as g

# Sides of the polygons that stand in for Blender's round shapes (Cylinder,
# Cone, Capsule); oba has exact boxes, spheres and convex polyhedra only.
ROUND_SIDES = 32
# A flat mesh or box (a ground plane) gets this fraction of its extent as a
# thickness, behind its faces, so that it has a volume.
FLAT_THICKNESS = 0.01
# The most points oba's loader takes for one hull (docs/scene-format.md).
MAX_HULL_POINTS = 20000


class Unmappable(Exception):
    """The object cannot become an oba shape; the message says why."""


def _columns(m):
    return [(m[0][k], m[1][k], m[2][k]) for k in range(3)]


def _rotation_and_scale(m):
    """Splits the linear part of `m` into a rotation (as a quaternion) and
    per-axis scale factors; a mirror is folded into the first axis, which
    the symmetric shapes do not notice."""
    cols = _columns(m)
    sizes = [g.norm(c) for c in cols]
    if min(sizes) == 0.0:
        raise Unmappable("its scale is zero along an axis")
    axes = [g.scale(c, 1.0 / s) for c, s in zip(cols, sizes)]
    if g.dot(g.cross(axes[0], axes[1]), axes[2]) < 0.0:
        axes[0] = g.scale(axes[0], -1.0)
    return matrix_to_quaternion(axes), sizes


def matrix_to_quaternion(axes):
    """The unit quaternion (w, x, y, z) of the rotation whose columns are `axes`."""
    r = [[axes[c][r_] for c in range(3)] for r_ in range(3)]
    trace = r[0][0] + r[1][1] + r[2][2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = (0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s)
    elif r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = 2.0 * math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2])
        q = ((r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s)
    elif r[1][1] > r[2][2]:
        s = 2.0 * math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2])
        q = ((r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1])
        q = ((r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s)
    return g.quat_normalized(q)


def _posed(part, position, orientation):
    if any(abs(c) > 0.0 for c in position):
        part["position"] = list(position)
    if orientation != (1.0, 0.0, 0.0, 0.0):
        part["orientation"] = list(orientation)
    return part


def _half_size(obj):
    """Half the object's bounding box per local axis (unscaled), as
    Blender's rigid body code sizes its primitive shapes."""
    corners = [tuple(c) for c in obj.bound_box]
    return [g.as_typed((max(c[k] for c in corners) - min(c[k] for c in corners)) / 2.0) for k in range(3)]


def _primitive(obj, to_user, notes):
    shape = obj.rigid_body.collision_shape
    orientation, sizes = _rotation_and_scale(to_user)
    origin = (to_user[0][3], to_user[1][3], to_user[2][3])
    half = [h * s for h, s in zip(_half_size(obj), sizes)]
    if shape == 'BOX':
        largest = max(half)
        if largest == 0.0:
            raise Unmappable("its box has no size (an empty mesh?)")
        axes = _columns(to_user)
        centre = origin
        for k in range(3):
            if half[k] <= 1e-9 * largest:
                # A ground plane: oba needs a volume, so the box grows behind
                # the plane (along -axis k), leaving its top face in place.
                thickness = FLAT_THICKNESS * 2.0 * largest
                half[k] = thickness / 2.0
                axis = g.scale(axes[k], 1.0 / g.norm(axes[k]))
                centre = g.sub(centre, g.scale(axis, thickness / 2.0))
                notes.append(f"is flat: its box is given a thickness of {thickness:.3g} m below its local "
                             f"{'xyz'[k]} = 0 plane")
        return [_posed({"type": "box", "half_extents": half}, centre, orientation)]
    if shape == 'SPHERE':
        if max(sizes) - min(sizes) > 1e-6 * max(sizes):
            notes.append("has a non-uniform scale: its sphere takes the largest")
        radius = max(_half_size(obj)) * max(sizes)
        if radius == 0.0:
            raise Unmappable("its sphere has no size (an empty mesh?)")
        return [_posed({"type": "sphere", "radius": radius}, origin, (1.0, 0.0, 0.0, 0.0))]
    radius = max(half[0], half[1])
    half_height = half[2]
    if radius == 0.0 or half_height == 0.0:
        raise Unmappable(f"its {shape.lower()} has no size")
    if shape == 'CYLINDER':
        notes.append(f"is a cylinder: approximated by a {ROUND_SIDES}-sided prism inside it")
        return [_posed({"type": "prism", "sides": ROUND_SIDES, "radius": radius, "half_height": half_height},
                       origin, orientation)]
    ring = [(radius * math.cos(2 * math.pi * i / ROUND_SIDES), radius * math.sin(2 * math.pi * i / ROUND_SIDES))
            for i in range(ROUND_SIDES)]
    if shape == 'CONE':
        notes.append(f"is a cone: approximated by a {ROUND_SIDES}-sided pyramid inside it")
        local = [(0.0, 0.0, half_height)] + [(x, y, -half_height) for x, y in ring]
    else:  # CAPSULE: Bullet's capsule is a cylinder of half-height h - r capped by half-spheres
        notes.append("is a capsule: approximated by a polyhedron inside it")
        core = max(half_height - radius, 0.0)
        local = []
        for j in range(ROUND_SIDES // 4 + 1):
            a = (math.pi / 2) * j / (ROUND_SIDES // 4)
            for x, y in ring:
                for sign in (1.0, -1.0):
                    local.append((x * math.cos(a), y * math.cos(a), sign * (core + radius * math.sin(a))))
        local = g.distinct_points(local)
    return [{"type": "hull", "points": [list(g.add(g.quat_rotate(orientation, p), origin)) for p in local]}]


def _mesh_data(obj, depsgraph):
    """(vertices in local coordinates, edges, faces) of the mesh Blender's
    rigid body would use: the base mesh for Source "Base", else the
    evaluated one (deformations or all modifiers)."""
    if obj.rigid_body.mesh_source == 'BASE':
        mesh = obj.data
        evaluated = None
    else:
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
    try:
        points = [tuple(v.co) for v in mesh.vertices]
        edges = [tuple(e.vertices) for e in mesh.edges]
        faces = [tuple(p.vertices) for p in mesh.polygons]
    finally:
        if evaluated is not None:
            evaluated.to_mesh_clear()
    return points, edges, faces


def _hull_part(points, faces, notes, what):
    """A hull part of `points` (user frame); a flat set gets a thickness
    behind its faces. `faces` (index lists into points) orient it."""
    points = g.distinct_points(points)
    if len(points) < 3:
        raise Unmappable(f"{what} has fewer than 3 distinct vertices")
    normal = g.flat_normal(points)
    if normal == (0.0, 0.0, 0.0):
        raise Unmappable(f"{what} is a line or a point: it has no area")
    if normal is not None:
        side = 0.0
        for face in faces:
            side += g.dot(normal, g.face_normal(face))
        if side < 0.0:
            normal = g.scale(normal, -1.0)
        thickness = FLAT_THICKNESS * g.extent(points)
        notes.append(f"{what} is flat: given a thickness of {thickness:.3g} m behind its faces")
        points = points + [g.sub(p, g.scale(normal, thickness)) for p in points]
    if len(points) > MAX_HULL_POINTS:
        points = _hull_vertices(points)
        if len(points) > MAX_HULL_POINTS:
            raise Unmappable(f"{what} has a hull of {len(points)} vertices, and oba takes at most "
                             f"{MAX_HULL_POINTS}: decimate it (Decimate modifier, Source: Final)")
    return {"type": "hull", "points": [list(p) for p in points]}


def _hull_vertices(points):
    """The vertices of the points' convex hull, by bmesh."""
    import bmesh
    bm = bmesh.new()
    try:
        verts = [bm.verts.new(p) for p in points]
        result = bmesh.ops.convex_hull(bm, input=verts)
        hull = {v for v in result["geom"] if isinstance(v, bmesh.types.BMVert)}
        return [tuple(v.co) for v in verts if v in hull]
    finally:
        bm.free()


def _mesh_parts(obj, to_user, depsgraph, notes, warnings):
    local, edges, faces = _mesh_data(obj, depsgraph)
    if not local:
        raise Unmappable("its mesh has no vertices")
    points = [g.affine_apply(to_user, p) for p in local]
    shape = obj.rigid_body.collision_shape
    if shape == 'CONVEX_HULL':
        return [_hull_part(points, [[points[i] for i in f] for f in faces], notes, "its mesh")]
    # MESH: each loose part is one convex part of a compound.
    parts = []
    groups = g.loose_parts(len(points), edges)
    for index, group in enumerate(groups):
        what = f"loose part {index}" if len(groups) > 1 else "its mesh"
        members = set(group)
        part_faces = [f for f in faces if f[0] in members]
        renumber = {v: i for i, v in enumerate(group)}
        part_points = [points[v] for v in group]
        if len(part_points) < 4 and not part_faces:
            notes.append(f"{what} has {len(part_points)} vertices and no face: left out")
            continue
        local_faces = [[renumber[v] for v in f] for f in part_faces]
        flat = g.flat_normal(g.distinct_points(part_points)) is not None
        if not flat and not g.is_convex(part_points, local_faces):
            warnings.append(f"{what} is not convex: oba uses its convex hull (split it into convex loose parts "
                            "to keep its shape)")
        parts.append(_hull_part(part_points, [[part_points[i] for i in f] for f in local_faces], notes, what))
    if not parts:
        raise Unmappable("its mesh has no loose part with a volume")
    return parts


def object_parts(obj, to_user, depsgraph, notes, warnings):
    """The convex parts of `obj`'s collision shape in the body's user frame
    (Compound Parent excluded: the exporter gathers its children). Appends
    approximations to `notes` and problems to `warnings`; raises
    Unmappable."""
    shape = obj.rigid_body.collision_shape
    if shape in ('BOX', 'SPHERE', 'CYLINDER', 'CONE', 'CAPSULE'):
        return _primitive(obj, to_user, notes)
    if shape in ('CONVEX_HULL', 'MESH'):
        return _mesh_parts(obj, to_user, depsgraph, notes, warnings)
    raise Unmappable(f"its collision shape {shape} has no oba counterpart")


def compound_children(obj):
    """The direct children of a Compound Parent that Blender compounds:
    those with rigid body settings."""
    return [c for c in obj.children if c.rigid_body is not None]


def is_compound_child(obj):
    parent = obj.parent
    return (parent is not None and parent.rigid_body is not None
            and parent.rigid_body.collision_shape == 'COMPOUND' and obj.rigid_body is not None)

