"""The add-on's preferences (where oba is) and the scene's oba settings."""
import bpy

ADDON = __package__


class ObaPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON

    oba_path: bpy.props.StringProperty(
        name="oba executable", subtype='FILE_PATH',
        description="The oba command (build/release/src/cli/oba of a build); empty: oba on the PATH")

    def draw(self, context):
        self.layout.prop(self, "oba_path")


class ObaSceneSettings(bpy.types.PropertyGroup):
    c_max: bpy.props.IntProperty(
        name="Hybrid c_max", default=0, min=0, max=1000000,
        description="Collisions per pair and frame resolved by retroactive detection before OBA takes over "
                    "(0: pure OBA; docs/hybrid.md)")
    v_min: bpy.props.FloatProperty(
        name="Hybrid v_min", default=0.0, min=0.0, unit='VELOCITY',
        description="Collisions slower than this are left to OBA (m/s)")
    restitution_threshold: bpy.props.FloatProperty(
        name="Bounce threshold", default=1.0, min=0.0, unit='VELOCITY',
        description="Contacts approaching slower than this do not bounce, so that resting bodies do not hop (m/s)")
    bullet_friction: bpy.props.BoolProperty(
        name="Friction as in Blender", default=True,
        description="A pair of objects slides with the product of their frictions, as in Blender's own simulation "
                    "(oba's rule alone, the geometric mean, makes friction 0.5 on 0.5 twice as strong)")
    output_dir: bpy.props.StringProperty(
        name="Keep files in", subtype='DIR_PATH', default="",
        description="Folder for oba's scene.json, trajectory.csv, animation.glb and stats.csv; "
                    "empty: a temporary folder, removed after the import")


def oba_path(context):
    prefs = context.preferences.addons.get(ADDON)
    return prefs.preferences.oba_path if prefs is not None else ""


classes = (ObaPreferences, ObaSceneSettings)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.oba = bpy.props.PointerProperty(type=ObaSceneSettings)


def unregister():
    del bpy.types.Scene.oba
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
