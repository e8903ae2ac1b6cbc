"""The Simulation's state through NumPy, resets, refused writes, scene errors, Ctrl-C."""

import _thread
import pickle
import threading

import numpy as np
import pytest

import oba
from conftest import SCENES
from random_piles import make_pile


def stack():
    return oba.Scene.load(SCENES / "stack.json")


def test_a_scene_dict_may_hold_numpy_values():
    scene = make_pile(4, bodies=2)
    scene["bodies"][1]["position"] = np.array([0.1, 0.2, 1.0])
    scene["frames"] = np.int64(5)
    sim = oba.Simulation(oba.Scene.from_dict(scene))
    assert np.array_equal(sim.positions[1], [0.1, 0.2, 1.0]) and sim.scene_frames == 5


def test_state_round_trips_through_numpy():
    sim = oba.Simulation(stack())
    sim.step(12)
    x, q, v, w = sim.positions, sim.orientations, sim.velocities, sim.angular_velocities
    assert x.shape == (15, 3) and q.shape == (15, 4)
    assert sim.body_names[sim.body_index("floor")] == "floor"
    sim.positions, sim.orientations, sim.velocities, sim.angular_velocities = x, q, v, w
    assert np.array_equal(sim.positions, x) and np.array_equal(sim.orientations, q)
    # Velocities are kept as momenta (p = m v), so they come back to rounding.
    np.testing.assert_allclose(sim.velocities, v, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(sim.angular_velocities, w, rtol=1e-12, atol=1e-14)


def test_a_scripted_push_moves_the_body():
    sim = oba.Simulation(oba.Scene.from_dict(make_pile(2, bodies=4)))
    sim.step(2)
    box = sim.body_index("box0")  # still falling, clear of the others
    v = sim.velocities
    v[box] = [0.0, 0.0, 3.0]
    sim.velocities = v
    before = sim.positions[box, 2]
    sim.step()
    # 3 m/s up for 1/30 s, less gravity's 10/2 (1/30)^2 m.
    assert sim.positions[box, 2] - before == pytest.approx(3 / 30 - 5 / 900, rel=1e-6)


def test_reset_and_state_reproduce_a_run_bit_for_bit():
    sim = oba.Simulation(stack())

    def run(n):
        rows = []
        for _ in range(n):
            sim.step()
            rows.append(np.hstack([sim.positions, sim.orientations, sim.velocities]))
        return np.array(rows)

    first = run(14)  # the first cube lands at frame 10
    sim.reset()
    assert sim.frame == 0
    assert np.array_equal(run(14), first)

    mid = sim.state
    restored = pickle.loads(pickle.dumps(mid))
    after = run(5)
    sim.state = restored
    assert sim.frame == 14
    again = run(5)
    sim.state = restored
    assert np.array_equal(run(5), again)
    assert np.array_equal(restored.positions, mid.positions)
    # Reading the state dropped the warm starts, as a checkpoint of `oba run`
    # does, so the run that went on and the restored ones agree bit for bit.
    assert np.array_equal(again, after)


def test_write_that_makes_bodies_overlap_is_refused():
    sim = oba.Simulation(oba.Scene.from_dict(make_pile(3, bodies=4)))
    x = sim.positions
    x[2] = x[1] + [0.05, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"positions: body 'box0' would overlap body 'box1'"):
        sim.positions = x
    assert not np.array_equal(sim.positions, x)  # unchanged
    x = sim.positions
    x[0] += 1.0  # the floor is static
    with pytest.raises(ValueError, match="body 'floor' is static"):
        sim.positions = x
    with pytest.raises(ValueError, match=r"shape \(5, 3\)"):
        sim.positions = np.zeros((4, 3))
    q = sim.orientations
    q[1] *= 2
    with pytest.raises(ValueError, match="not a unit quaternion"):
        sim.orientations = q


def test_scene_error_carries_the_json_pointer():
    scene = make_pile(1, bodies=2)
    scene["bodies"][2]["velocity"] = [0, 0, "fast"]
    del scene["bodies"][1]["material"]
    with pytest.raises(oba.SceneError) as e:
        oba.Scene.from_dict(scene, name="pile")
    message = str(e.value)
    assert "pile:/bodies/2/velocity/2:" in message
    assert "pile:/bodies/1" in message and "material" in message
    assert isinstance(e.value, ValueError)
    scene = make_pile(1, bodies=2)
    scene["bodies"][1]["position"] = np.array([0.0, float("nan"), 1.0])
    with pytest.raises(oba.SceneError, match=r"^pile:/bodies/1/position/1: must be finite$"):
        oba.Scene.from_dict(scene, name="pile")
    # A number that is not finite hides none of the dict's other problems.
    scene["bodies"][2]["velocity"] = [0, float("inf"), "fast"]
    del scene["bodies"][2]["material"]
    with pytest.raises(oba.SceneError) as e:
        oba.Scene.from_dict(scene, name="pile")
    lines = str(e.value).splitlines()
    assert "pile:/bodies/1/position/1: must be finite" in lines
    assert "pile:/bodies/2/velocity/1: must be finite" in lines
    assert any(line.startswith("pile:/bodies/2/velocity/2: must be a number") for line in lines)
    assert any("material" in line for line in lines if line.startswith("pile:/bodies/2"))
    with pytest.raises(oba.SceneError, match="no such file"):
        oba.Scene.load(SCENES / "no-such-scene.json")


@pytest.mark.parametrize("overlap", ["1e-05", "0.001", "0.004"])
def test_an_overlap_at_the_start_is_refused_with_the_pair_and_its_depth(overlap):
    cube = {"name": "cube", "type": "box", "half_extents": [0.05, 0.05, 0.05]}
    scene = {"materials": [{"name": "wood"}], "shapes": [cube],
             "bodies": [{"name": "left", "shape": "cube", "material": "wood", "position": [0, 0, 1]},
                        {"name": "right", "shape": "cube", "material": "wood",
                         "position": [0.1 - float(overlap), 0, 1]}]}
    with pytest.raises(oba.SceneError,
                       match=rf"^two:/bodies/0: body 'left' overlaps body 'right' \(/bodies/1\) by {overlap} m at the start"):
        oba.Scene.from_dict(scene, name="two")


def test_contacts_and_stats():
    sim = oba.Simulation(stack())
    stats = sim.step(15)
    c = sim.contacts
    assert stats["frame"] == 15 and stats["contacts"] == len(c["points"]) > 0
    assert c["points"].shape == c["normals"].shape == (len(c["bodies"]), 3)
    np.testing.assert_allclose(np.linalg.norm(c["normals"], axis=1), 1.0)
    assert set(c["bodies"].ravel()) <= set(range(15))
    assert list(sim.stats_history["frame"]) == list(range(1, 16))
    assert tuple(sim.stats) == oba.STATS_COLUMNS


def test_state_hash_is_the_stats_column_and_the_commands():
    # The Stack after 30 frames: tests/scenes/scene_hashes_test.cpp fixes the same number.
    sim = oba.Simulation(stack())
    start = sim.state_hash()
    stats = sim.step(30)
    assert sim.state_hash() == int(stats["state_hash"]) == 4374629192576939 != start
    assert sim.state_hash() == int(sim.stats_history["state_hash"][-1])
    sim.reset()
    assert sim.state_hash() == start


def test_step_releases_the_gil_and_guards_the_state():
    sim = oba.Simulation(stack())
    seen = {"ticks": 0, "error": None}
    stepping, done = threading.Event(), threading.Event()

    def other_thread():
        stepping.wait()
        while not done.is_set():
            seen["ticks"] += 1
            try:
                sim.positions
            except ValueError as e:
                seen["error"] = str(e)

    t = threading.Thread(target=other_thread)
    t.start()
    stepping.set()
    sim.step(40)  # about 0.3 s: the cubes land from frame 10 on
    done.set()
    t.join()
    assert seen["ticks"] > 0  # the thread ran while the frames did
    assert seen["error"] == "the simulation is stepping in another thread"


def test_keyboard_interrupt_leaves_a_state_that_steps_on(tmp_path):
    sim = oba.Simulation(stack(), out=tmp_path)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10000)
    timer.join()
    stopped = sim.frame
    assert 0 < stopped < 10000
    assert len(sim.stats_history["frame"]) == stopped
    # The outputs hold every whole frame: two header lines, then 15 bodies a frame from frame 0.
    assert len((tmp_path / "trajectory.csv").read_text().splitlines()) == 2 + 15 * (stopped + 1)
    assert len((tmp_path / "stats.csv").read_text().splitlines()) == 1 + stopped
    sim.step(2)
    assert sim.frame == stopped + 2
    assert np.isfinite(sim.positions).all()


def test_write_glb_and_close_are_refused_while_stepping(tmp_path):
    sim = oba.Simulation(stack(), out=tmp_path)
    seen = {}
    stepping, done = threading.Event(), threading.Event()

    def other_thread():
        stepping.wait()
        while not done.is_set():
            try:
                sim.write_glb()  # succeeds until step() has started
            except ValueError as e:
                seen["write_glb"] = str(e)
                try:
                    sim.close()
                except ValueError as e2:
                    seen["close"] = str(e2)
                return

    t = threading.Thread(target=other_thread)
    t.start()
    stepping.set()
    sim.step(40)
    done.set()
    t.join()
    refusal = "the simulation is stepping in another thread"
    assert seen == {"write_glb": refusal, "close": refusal}
    sim.step()  # not closed: it steps on
    assert sim.frame == 41
    sim.close()


def test_with_outputs_only_a_state_of_the_current_frame_is_set(tmp_path):
    sim = oba.Simulation(stack(), out=tmp_path)
    sim.step(5)
    later = oba.Simulation(stack())
    later.step(8)
    with pytest.raises(ValueError, match=r"^state: .* cannot go from frame 5 to frame 8; only the state of frame 5 can be restored$"):
        sim.state = later.state
    with pytest.raises(ValueError, match="from frame 5 to frame 0"):
        sim.reset()
    sim.state = sim.state  # the same frame goes on
    sim.step(1)
    sim.close()
    assert len((tmp_path / "stats.csv").read_text().splitlines()) == 1 + 6


def test_stats_follow_reset_and_state():
    sim = oba.Simulation(stack())
    sim.step(10)
    mid = sim.state
    tenth = sim.stats
    sim.step(5)
    sim.state = mid
    assert list(sim.stats_history["frame"]) == list(range(1, 11))
    assert sim.stats == tenth
    later = oba.Simulation(stack())
    later.step(20)
    sim.state = later.state  # a frame this simulation never stepped to
    assert list(sim.stats_history["frame"]) == list(range(1, 11)) and sim.stats is None
    sim.reset()
    assert len(sim.stats_history["frame"]) == 0 and sim.stats is None
    assert sim.step()["frame"] == 1 and list(sim.stats_history["frame"]) == [1]
