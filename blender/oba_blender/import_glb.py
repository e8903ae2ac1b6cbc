"""File > Import > oba animation (.glb): an `oba run` animation.glb through
Blender's own glTF importer, at the right speed and over the right frames.

The .glb says its frame rate and frames in its asset's extras
(docs/outputs.md). Blender's importer places a key at time x the scene's
frame rate and leaves the frame range alone, so this sets both first.
Debian 12's Blender 3.4 importer also needs numpy.bool, which numpy 1.24
removed; it is put back (as Python's bool, what it always was) when missing.
"""
import json
import struct
import warnings

import bpy
from bpy_extras.io_utils import ImportHelper


def glb_extras(path):
    """The asset extras of a .glb file (frame_rate, first_frame, frames, ...)."""
    with open(path, "rb") as f:
        header = f.read(20)
        if len(header) < 20 or header[:4] != b"glTF":
            raise ValueError(f"{path} is not a glTF binary file")
        length, kind = struct.unpack_from("<I4s", header, 12)
        if kind != b"JSON":
            raise ValueError(f"{path} does not start with a JSON chunk")
        document = json.loads(f.read(length))
    extras = document.get("asset", {}).get("extras", {})
    if "frame_rate" not in extras:
        raise ValueError(f"{path} was not written by oba run: its asset has no frame_rate")
    return extras


def patch_numpy():
    """numpy.bool for Blender 3.4's glTF importer under numpy >= 1.24."""
    import numpy
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)  # numpy warns that the name may return
        if not hasattr(numpy, "bool"):
            numpy.bool = bool


def import_glb(scene, path):
    """Sets the scene's frame rate and range from the file and imports it."""
    extras = glb_extras(path)
    rate = float(extras["frame_rate"])
    fps = max(1, round(rate))
    scene.render.fps = fps
    scene.render.fps_base = fps / rate  # 1 for whole rates; 29.97 fps is 30 / 1.001
    first = int(extras.get("first_frame", 0))
    scene.frame_start = first
    scene.frame_end = first + max(int(extras.get("frames", 1)) - 1, 0)
    patch_numpy()
    return bpy.ops.import_scene.gltf(filepath=path)


class OBA_OT_import_glb(bpy.types.Operator, ImportHelper):
    """Import an oba animation.glb at its frame rate and over its frames"""
    bl_idname = "oba.import_glb"
    bl_label = "Import oba animation"
    bl_options = {'REGISTER', 'UNDO'}
    filename_ext = ".glb"
    filter_glob: bpy.props.StringProperty(default="*.glb", options={'HIDDEN'})

    def execute(self, context):
        try:
            result = import_glb(context.scene, self.filepath)
        except (OSError, ValueError, ImportError) as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        scene = context.scene
        self.report({'INFO'}, f"oba: imported at {scene.render.fps / scene.render.fps_base:g} fps, "
                              f"frames {scene.frame_start}-{scene.frame_end}")
        return result


def menu(self, context):
    self.layout.operator(OBA_OT_import_glb.bl_idname, text="oba animation (.glb)")


def register():
    bpy.utils.register_class(OBA_OT_import_glb)
    bpy.types.TOPBAR_MT_file_import.append(menu)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(menu)
    bpy.utils.unregister_class(OBA_OT_import_glb)
