"""oba.batch: a Dask LocalCluster gives the serial results; a bad scene is reported, the others run."""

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
        assert ra.ok and rb.ok
        assert np.array_equal(ra.positions, rb.positions) and np.array_equal(ra.orientations, rb.orientations)
        for column, values in ra.stats.items():
            if not column.endswith("seconds"):  # wall clock
                assert np.array_equal(values, rb.stats[column]), column


def test_batch_on_a_local_dask_cluster_equals_the_serial_batch(tmp_path):
    distributed = pytest.importorskip("distributed")
    serial = oba.batch(pile, seeds=range(8), frames=FRAMES, workers=0, progress=False)
    assert all(r.frames == FRAMES for r in serial)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        on_dask = oba.batch(pile, seeds=range(8), frames=FRAMES, client=client, out=tmp_path, progress=False)
    same_runs(serial, on_dask)
    assert (tmp_path / "run0007" / "trajectory.csv").exists()
    assert on_dask[7].files["animation.glb"].endswith("run0007/animation.glb")


def test_a_bad_scene_is_reported_and_the_others_finish(capsys):
    scenes = [pile(seed) for seed in range(8)]
    scenes[5]["bodies"][1]["velocity"] = [0, 0, "up"]
    results = oba.batch(scenes, frames=FRAMES, workers=2, progress=False)
    bad = results[5]
    assert not bad.ok and bad.scene == "pile5"
    assert "SceneError" in bad.error and "/bodies/1/velocity/2" in bad.error
    assert [r.ok for r in results] == [i != 5 for i in range(8)]
    assert all(r.frames == FRAMES for i, r in enumerate(results) if i != 5)
    assert "run 5 (pile5) failed" in capsys.readouterr().err
    # Local processes give the serial results too.
    same_runs([r for r in results if r.ok], [r for i, r in enumerate(oba.batch(scenes, frames=FRAMES, workers=0,
                                                                                progress=False)) if i != 5])


def test_a_failing_scene_function_is_that_runs_failure():
    def flaky(seed):
        if seed == 1:
            raise RuntimeError("no pile today")
        return pile(seed)

    results = oba.batch(flaky, seeds=[0, 1], frames=2, workers=0, progress=False)
    assert results[0].ok and not results[1].ok
    assert results[1].scene == "flaky(1)" and "no pile today" in results[1].error
