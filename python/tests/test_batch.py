"""oba.batch: a Dask LocalCluster gives the serial results, a bad scene is
reported while the others run, local processes give the serial results too."""

import numpy as np
import pytest

import oba
from random_piles import make_pile

FRAMES = 8


def pile(seed):
    return make_pile(seed, bodies=4)


def same_runs(a, b):
    assert [r.scene for r in a] == [r.scene for r in b]
    for ra, rb in zip(a, b):
        assert ra.ok == rb.ok and ra.frames == rb.frames
        if not ra.ok:
            continue
        assert np.array_equal(ra.positions, rb.positions) and np.array_equal(ra.orientations, rb.orientations)
        for column, values in ra.stats.items():
            if not column.endswith("seconds"):  # wall clock
                assert np.array_equal(values, rb.stats[column]), column


def test_batch_on_a_local_dask_cluster_equals_the_serial_batch(tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    scenes = [pile(seed) for seed in range(8)]
    scenes[5]["bodies"][1]["velocity"] = [0, 0, "up"]  # the deliberately bad one
    serial = oba.batch(scenes, frames=FRAMES, workers=0, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        on_dask = oba.batch(scenes, frames=FRAMES, client=client, out=tmp_path, progress=False)
    same_runs(serial, on_dask)
    bad = on_dask[5]
    assert not bad.ok and bad.scene == "pile5"
    assert "SceneError" in bad.error and "/bodies/1/velocity/2" in bad.error
    assert [r.frames for r in on_dask] == [0 if i == 5 else FRAMES for i in range(8)]
    assert "run 5 (pile5) failed: SceneError" in capsys.readouterr().err
    assert (tmp_path / "run0007" / "trajectory.csv").exists()
    assert on_dask[7].files["animation.glb"].endswith("run0007/animation.glb")


def test_batch_on_local_processes_equals_the_serial_batch():
    serial = oba.batch(pile, seeds=range(4), frames=FRAMES, workers=0, progress=False)
    assert all(r.ok and r.frames == FRAMES for r in serial)
    same_runs(serial, oba.batch(pile, seeds=range(4), frames=FRAMES, workers=2, progress=False))


def test_a_failing_scene_function_is_that_runs_failure():
    def flaky(seed):
        if seed == 1:
            raise RuntimeError("no pile today")
        return pile(seed)

    results = oba.batch(flaky, seeds=[0, 1], frames=2, workers=0, progress=False)
    assert results[0].ok and not results[1].ok
    assert results[1].scene == "flaky(1)" and "no pile today" in results[1].error
