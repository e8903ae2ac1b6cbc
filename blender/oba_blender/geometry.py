"""Double-precision geometry for the exporter and the importer.

Blender's mathutils computes in single precision; the poses that go to oba
and come back from its trajectory are kept in Python floats (doubles) here,
so that the only rounding is Blender's own float32 storage. Vectors are
3-tuples, quaternions (w, x, y, z) 4-tuples, affine maps 3x4 row lists.
No bpy import: these functions run anywhere.
"""
import math
import struct


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def quat_conjugate(q):
    return (q[0], -q[1], -q[2], -q[3])


def quat_normalized(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def quat_rotate(q, v):
    """R(q) v for a unit quaternion q."""
    w, x, y, z = q
    u = (x, y, z)
    t = scale(cross(u, v), 2.0)
    return add(add(v, scale(t, w)), cross(u, t))


def affine_apply(m, p):
    """The 3x4 affine map m (rows of [linear | translation]) applied to p."""
    return tuple(m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3] for i in range(3))


def loose_parts(vertex_count, edges):
    """Vertex indices grouped by connectivity through `edges` (pairs of
    indices), as Blender's "Separate by loose parts" groups them; parts are
    ordered by their smallest vertex index."""
    parent = list(range(vertex_count))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in edges:
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    groups = {}
    for i in range(vertex_count):
        groups.setdefault(root(i), []).append(i)
    return [groups[k] for k in sorted(groups)]


def extent(points):
    """The length of the diagonal of the points' bounding box."""
    lo = [min(p[k] for p in points) for k in range(3)]
    hi = [max(p[k] for p in points) for k in range(3)]
    return norm(sub(hi, lo))


def distinct_points(points, relative=1e-7):
    """The points without near-duplicates (closer than `relative` times the
    cloud's extent): meshes repeat corners, and oba refuses a hull with two
    points within 1e-9 of its size."""
    size = extent(points)
    if size == 0.0:
        return points[:1]
    cell = relative * size
    grid = {}
    kept = []
    for p in points:
        key = tuple(math.floor(c / cell) for c in p)
        near = False
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for q in grid.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        if norm(sub(p, q)) <= cell:
                            near = True
        if not near:
            grid.setdefault(key, []).append(p)
            kept.append(p)
    return kept


def flat_normal(points, relative=1e-6):
    """None when the points span a volume; otherwise the unit normal of the
    plane they lie in (within `relative` of their extent), or (0, 0, 0) when
    they lie on a line or a point."""
    size = extent(points)
    if size == 0.0:
        return (0.0, 0.0, 0.0)
    a = points[0]
    b = max(points, key=lambda p: norm(sub(p, a)))
    ab = sub(b, a)
    c = max(points, key=lambda p: norm(cross(ab, sub(p, a))))
    n = cross(ab, sub(c, a))
    if norm(n) <= (relative * size) * norm(ab):
        return (0.0, 0.0, 0.0)
    n = scale(n, 1.0 / norm(n))
    if max(abs(dot(n, sub(p, a))) for p in points) <= relative * size:
        return n
    return None


def face_normal(corners):
    """Newell's normal of a polygon (not normalised; zero when degenerate)."""
    nx = ny = nz = 0.0
    for i, p in enumerate(corners):
        q = corners[(i + 1) % len(corners)]
        nx += (p[1] - q[1]) * (p[2] + q[2])
        ny += (p[2] - q[2]) * (p[0] + q[0])
        nz += (p[0] - q[0]) * (p[1] + q[1])
    return (nx, ny, nz)


def is_convex(points, faces, relative=1e-5):
    """Whether a polyhedral part is convex: the plane of every face has all
    the points on one side, within `relative` of the part's extent. Which
    side does not matter, so flipped normals do not make a cube concave.
    `faces` are lists of indices into `points`."""
    tolerance = relative * extent(points)
    for face in faces:
        corners = [points[i] for i in face]
        n = face_normal(corners)
        length = norm(n)
        if length == 0.0:
            continue
        n = scale(n, 1.0 / length)
        origin = corners[0]
        distances = [dot(n, sub(p, origin)) for p in points]
        if max(distances) > tolerance and min(distances) < -tolerance:
            return False
    return True


def _float32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def as_typed(v):
    """The number the user typed for a Blender (float32) value: the
    shortest decimal with the same float32, so that the scene file says
    friction 0.3 rather than 0.30000001192092896."""
    target = _float32(v)
    for digits in range(1, 10):
        candidate = float(f"{v:.{digits}g}")
        if _float32(candidate) == target:
            return candidate
    return v
