"""The oba panel in Properties > Physics."""
import bpy

from . import keyframes


class OBA_PT_panel(bpy.types.Panel):
    bl_label = "oba"
    bl_idname = "OBA_PT_panel"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "physics"

    def draw(self, context):
        layout = self.layout
        scene = context.scene
        if scene.rigidbody_world is None:
            layout.label(text="Add a Rigid Body World (Scene Properties) first", icon='INFO')
        col = layout.column(align=True)
        col.prop(scene, "frame_start", text="Frame Start")
        col.prop(scene, "frame_end", text="End")
        layout.prop(scene.render, "fps", text="Frame Rate")
        settings = scene.oba
        col = layout.column(align=True)
        col.prop(settings, "c_max")
        col.prop(settings, "v_min")
        col.prop(settings, "restitution_threshold")
        layout.prop(settings, "bullet_friction")
        layout.prop(settings, "output_dir")
        layout.operator("oba.simulate", icon='PHYSICS')
        row = layout.row()
        row.enabled = bool(keyframes.keyed_objects(scene))
        row.operator("oba.clear", icon='X')
        layout.label(text="Friction, bounciness, mass: each object's Rigid Body panel")


def register():
    bpy.utils.register_class(OBA_PT_panel)


def unregister():
    bpy.utils.unregister_class(OBA_PT_panel)
