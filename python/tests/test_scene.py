"""Scenes: loaded once, pickled to another working folder, and their loader warnings."""

import os
import pickle
import warnings

import numpy as np
import pytest

import oba
from conftest import SCENES, SOURCE_DIR

# The L-block of scenes/meshes/l_block.obj as one object: not convex, so the
# loader warns that it is simulated as its hull (tests/cli/scene_warnings_test.cpp).
L_OBJ = (
    "o l_block\n"
    "v 0 0 0\nv 1 0 0\nv 1 0 0.4\nv 0.4 0 0.4\nv 0.4 0 1.2\nv 0 0 1.2\n"
    "v 0 0.4 0\nv 1 0.4 0\nv 1 0.4 0.4\nv 0.4 0.4 0.4\nv 0.4 0.4 1.2\nv 0 0.4 1.2\n"
    "f 1 2 3 4 5 6\nf 12 11 10 9 8 7\n"
    "f 1 7 8 2\nf 2 8 9 3\nf 3 9 10 4\nf 4 10 11 5\nf 5 11 12 6\nf 6 12 7 1\n"
)
L_SCENE = """{"frames": 2,
  "materials": [{"name": "wood", "density": 700}],
  "shapes": [{"name": "slab", "type": "box", "half_extents": [3, 3, 0.5]},
             {"name": "l", "type": "obj", "file": "l.obj"}],
  "bodies": [{"name": "floor", "kind": "static", "shape": "slab", "material": "wood", "position": [0, 0, -0.5]},
             {"name": "l", "shape": "l", "material": "wood", "position": [0, 0, 0.1]}]}"""


def test_a_pickled_scene_with_a_mesh_loads_in_another_working_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)
    scene = oba.Scene.load("scenes/first/mesh.json")  # a relative path, its mesh relative to it
    data = pickle.dumps(scene)
    monkeypatch.chdir(tmp_path)
    back = pickle.loads(data)
    assert back.body_names == scene.body_names == ["floor", "l_block", "crate"]
    a, b = oba.Simulation(scene), oba.Simulation(back)
    a.step(3)
    b.step(3)
    assert np.array_equal(a.positions, b.positions)


def test_batch_outputs_are_absolute_paths(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    [result] = oba.batch([SCENES / "pendulum.json"], frames=1, out="runs", workers=0, progress=False)
    assert result.ok, result.error
    assert result.files["animation.glb"] == os.path.join(str(tmp_path), "runs", "run0000", "animation.glb")


def test_the_loaders_warnings_are_kept_and_issued(tmp_path):
    (tmp_path / "l.obj").write_text(L_OBJ)
    (tmp_path / "l.json").write_text(L_SCENE)
    hull = str(tmp_path / "l.obj") + ": part 'l_block' (line 1) is not convex: it is simulated as its convex hull"
    with pytest.warns(oba.SceneWarning) as issued:
        scene = oba.Scene.load(tmp_path / "l.json")
    assert [str(w.message) for w in issued] == [str(tmp_path / "l.json") + ":/shapes/1/file: " + scene.warnings[0][1]]
    assert issubclass(oba.SceneWarning, UserWarning)
    [(pointer, message)] = scene.warnings
    assert pointer == "/shapes/1/file" and message.startswith(hull)
    with pytest.warns(oba.SceneWarning, match=r"^l:/shapes/1/file: .*is not convex"):
        oba.Scene.from_json(L_SCENE, base_dir=tmp_path, name="l")
    # A scene without warnings issues none; an unpickled one keeps its list.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert oba.Scene.load(SCENES / "stack.json").warnings == []
        assert pickle.loads(pickle.dumps(scene)).warnings == scene.warnings
