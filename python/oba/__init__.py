"""oba: optimization-based animation of rigid bodies, from Python.

Scenes are loaded by the library's own loader (``Scene.load``,
``Scene.from_dict``); a ``Simulation`` steps one, with its state as NumPy
arrays and the outputs of ``oba run`` written by the same code; ``run`` does a
whole run in one call and ``batch`` runs many, on local processes or on a
Dask cluster. docs/python.md has the guide and the reference.
"""

import os

from ._oba import STATS_COLUMNS, OutputError, Scene, SceneError, SceneWarning, Simulation, State, __version__

__all__ = [
    "STATS_COLUMNS",
    "OutputError",
    "Scene",
    "SceneError",
    "SceneWarning",
    "Simulation",
    "State",
    "as_scene",
    "run",
    "batch",
    "RunResult",
]


def as_scene(scene, base_dir="."):
    """A Scene from a Scene, a path to a scene file, or a dict in the JSON scene format."""
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, dict):
        return Scene.from_dict(scene, base_dir=base_dir, name=str(scene.get("name", "scene")))
    if isinstance(scene, (str, os.PathLike)):
        return Scene.load(scene)
    raise TypeError(f"a scene is a Scene, a path or a dict, not {type(scene).__name__}")


def run(scene, frames=None, out=None, contacts=False):
    """Runs a scene as ``oba run`` does and returns the closed Simulation.

    ``scene`` is anything ``as_scene`` takes; ``frames`` defaults to the
    scene's own; with ``out`` the outputs go into that folder (the same bytes
    as ``oba run SCENE --frames N --out DIR``, ``contacts`` as ``--contacts``).
    """
    sim = Simulation(as_scene(scene), out=None if out is None else os.fspath(out), contacts=contacts)
    sim.step(sim.scene_frames if frames is None else frames)
    sim.close()
    return sim


from .batch import RunResult, batch  # noqa: E402  (batch uses run above)
