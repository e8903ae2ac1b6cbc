"""oba for Blender: simulate the Rigid Body World's objects with oba
(optimization-based animation, no overlaps) and get keyframes back.
docs/blender.md says how to install it and what maps to what."""

bl_info = {
    "name": "oba rigid bodies",
    "author": "the oba project",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Physics > oba",
    "description": "Simulates the Rigid Body World with oba and keys the objects on every frame",
    "category": "Physics",
}

if "properties" in locals():  # Blender's "Reload Scripts"
    import importlib
    for module in (geometry, shapes, export, runner, keyframes, job, properties, operators, panel, import_glb):  # noqa: F821
        importlib.reload(module)
else:
    from . import geometry, shapes, export, runner, keyframes, job, properties, operators, panel, import_glb

_modules = (properties, operators, panel, import_glb)


def register():
    for m in _modules:
        m.register()


def unregister():
    for m in reversed(_modules):
        m.unregister()
