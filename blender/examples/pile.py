# The worked example of docs/blender.md: a ground plane, twenty boxes and
# spheres in two layers, a cone with a Convex Hull shape and an L of two
# boxes under a Compound Parent, at 25 fps over frames 1-41. The add-on's
# test (tests/blender/addon_test.py) builds the same scene from here.
#
#   blender -b --factory-startup --python blender/examples/pile.py -- OBA OUT_DIR [FRAME ...]
#
# builds it, simulates it with the add-on (from this repository's blender/
# folder) and the oba executable OBA, saves OUT_DIR/pile.blend and renders
# each FRAME with Cycles to OUT_DIR/pile-FRAME.jpg.
import math
import os
import sys

import bpy


def rigid(obj, kind='ACTIVE', shape='BOX', mass=1.0, friction=0.5, restitution=0.0):
    """Gives `obj` Blender rigid body settings, as Object > Rigid Body > Add does."""
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.rigidbody.object_add()
    rb = obj.rigid_body
    rb.type = kind
    rb.collision_shape = shape
    rb.mass = mass
    rb.friction = friction
    rb.restitution = restitution
    return obj


def cube(name, size, location, scale=(1, 1, 1), rotation=(0, 0, 0)):
    bpy.ops.mesh.primitive_cube_add(size=size, location=location, rotation=rotation)
    obj = bpy.context.object
    obj.name = name
    obj.scale = scale
    return obj


def paint(obj, rgb):
    material = bpy.data.materials.get(f"paint {rgb}") or bpy.data.materials.new(f"paint {rgb}")
    material.diffuse_color = (*rgb, 1.0)
    material.use_nodes = True
    material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*rgb, 1.0)
    obj.data.materials.append(material)


def build_pile(frame_end=41):
    """The scene, in the current (empty) file; returns it."""
    scene = bpy.context.scene
    scene.render.fps = 25
    scene.frame_start, scene.frame_end = 1, frame_end
    bpy.ops.mesh.primitive_plane_add(size=8, location=(0, 0, 0))
    bpy.context.object.name = "Floor"
    rigid(bpy.context.object, 'PASSIVE', 'BOX', friction=0.6)
    paint(bpy.context.object, (0.5, 0.5, 0.5))
    for i in range(20):
        ix, iy, layer = i % 5, (i // 5) % 2, i // 10
        location = (-1.6 + 0.8 * ix + 0.4 * layer, -0.4 + 0.8 * iy + 0.3 * layer, 0.5 + 0.8 * layer + 0.05 * ix)
        if i % 2 == 0:
            obj = cube(f"Box{i:02d}", 0.4, location, scale=(1, 1.4, 0.7) if i % 4 == 0 else (1, 1, 1),
                       rotation=(0.3 * i, 0.2, 0.1 * i))
            rigid(obj, 'ACTIVE', 'BOX', mass=1 + 0.1 * i, friction=0.4 + 0.01 * i, restitution=0.2)
            paint(obj, (0.85, 0.33, 0.1))
        else:
            bpy.ops.mesh.primitive_uv_sphere_add(radius=0.2, segments=16, ring_count=8, location=location)
            obj = bpy.context.object
            obj.name = f"Ball{i:02d}"
            rigid(obj, 'ACTIVE', 'SPHERE', mass=0.5 + 0.05 * i, friction=0.3, restitution=0.5)
            bpy.ops.object.shade_smooth()
            paint(obj, (0.1, 0.4, 0.8))
    bpy.data.objects["Box00"]["oba_velocity"] = (0.5, 0.0, 0.0)
    # The cone and the L have their centres of mass off their origins; tilted
    # or spinning, they topple.
    bpy.ops.mesh.primitive_cone_add(vertices=12, radius1=0.3, depth=0.5, location=(2.6, 0, 0.6), rotation=(0.7, 0, 0))
    bpy.context.object.name = "Cone"
    rigid(bpy.context.object, 'ACTIVE', 'CONVEX_HULL', mass=2.0)
    paint(bpy.context.object, (0.2, 0.7, 0.3))
    parent = cube("L", 0.2, (-2.6, 0, 0.8))
    rigid(parent, 'ACTIVE', 'COMPOUND', mass=3.0)
    parent["oba_angular_velocity"] = (0.0, 0.0, 4.0)
    parent.hide_render = True  # only its children show
    for name, offset, scale in (("L arm", (0.2, 0, 0), (3, 1, 1)), ("L leg", (0, 0, 0.2), (0.9, 0.9, 3))):
        child = cube(name, 0.2, (-2.6 + offset[0], offset[1], 0.8 + offset[2]), scale=scale)
        rigid(child, 'ACTIVE', 'BOX')
        paint(child, (0.9, 0.75, 0.2))
        child.parent = parent
        child.matrix_parent_inverse = parent.matrix_world.inverted()
    return scene


def stage(scene):
    """A camera, a sun and a sky, for the stills."""
    bpy.ops.object.camera_add(location=(6.6, -8.4, 5.6))
    camera = bpy.context.object
    camera.rotation_euler = (math.radians(64), 0, math.radians(38))
    scene.camera = camera
    bpy.ops.object.light_add(type='SUN', location=(0, 0, 10), rotation=(math.radians(35), math.radians(15), 0))
    bpy.context.object.data.energy = 3.0
    world = bpy.data.worlds.new("sky")
    world.color = (0.6, 0.7, 0.85)
    scene.world = world
    scene.render.engine = 'CYCLES'
    scene.cycles.samples = 32
    scene.cycles.device = 'CPU'
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.render.resolution_x, scene.render.resolution_y = 640, 360
    scene.render.image_settings.file_format = 'JPEG'
    scene.render.image_settings.quality = 85


def main():
    import addon_utils
    oba, out_dir, *frames = sys.argv[sys.argv.index("--") + 1:]
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("oba_blender", default_set=True)
    bpy.context.preferences.addons["oba_blender"].preferences.oba_path = oba
    scene = build_pile()
    stage(scene)
    os.makedirs(out_dir, exist_ok=True)
    print(bpy.ops.oba.simulate())
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out_dir, "pile.blend"))
    for frame in frames:
        scene.frame_set(int(frame))
        scene.render.filepath = os.path.join(out_dir, f"pile-{frame}.jpg")
        bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    main()
