"""Batch runs: many scenes, on this machine's cores or on a Dask cluster.

``batch(scenes)`` runs every scene of a list (Scenes, paths or dicts), or
``batch(make_scene, seeds=range(100))`` the scene ``make_scene(seed)`` of
each seed, and returns one ``RunResult`` per scene in the order given. By
default the runs go to a pool of local processes, one per core; given a
``dask.distributed.Client`` they are submitted to its cluster instead, so the
same script runs on a laptop and on a cluster. A run that fails (a scene the
loader refuses, an output that cannot be written, ...) is reported with its
scene and error and the others go on. The simulation is deterministic, so the
results do not depend on where or how many at a time the runs go.
"""

import concurrent.futures
import dataclasses
import multiprocessing
import os
import sys
import time
import traceback
from typing import Any, Dict, Optional

import numpy as np

__all__ = ["RunResult", "batch"]


@dataclasses.dataclass
class RunResult:
    """What one run of a batch gave.

    index: its place in the batch; scene: its file, its name, or
    "make_scene(seed)"; seed: the seed it was made from, or None; error: why
    it failed, None when it ran (``ok``); frames: frames completed; stats:
    every frame's statistics, a dict of stats.csv's column names to arrays;
    positions (n, 3), orientations (n, 4; w, x, y, z) and body_names: the
    bodies at the end; files: output file name to path, with ``out``;
    seconds: the run's wall-clock time.
    """

    index: int
    scene: str
    seed: Optional[int] = None
    error: Optional[str] = None
    frames: int = 0
    stats: Dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    positions: Optional[np.ndarray] = None
    orientations: Optional[np.ndarray] = None
    body_names: list = dataclasses.field(default_factory=list)
    files: Dict[str, str] = dataclasses.field(default_factory=dict)
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None


@dataclasses.dataclass
class _Task:
    index: int
    label: str
    seed: Optional[int]
    scene: Any                # a Scene, a path or a dict; None when making it failed
    error: Optional[str]      # making the scene failed
    frames: Optional[int]
    out: Optional[str]
    contacts: bool


def _run_task(task: _Task) -> RunResult:
    """Runs one task; never raises for the run's own failures (they go into the result)."""
    from . import as_scene, run  # a worker process imports the package here

    result = RunResult(index=task.index, scene=task.label, seed=task.seed, error=task.error)
    if task.error is not None:
        return result
    start = time.perf_counter()
    try:
        sim = run(as_scene(task.scene), frames=task.frames, out=task.out, contacts=task.contacts)
    except Exception as e:  # noqa: BLE001 (any failure of one run is that run's result)
        result.error = f"{type(e).__name__}: {e}"
        return result
    result.seconds = time.perf_counter() - start
    result.frames = sim.frame
    result.stats = sim.stats_history
    result.positions = sim.positions
    result.orientations = sim.orientations
    result.body_names = sim.body_names
    result.files = {name: os.fspath(path) for name, path in sim.files.items()}
    return result


def _label(scene) -> str:
    if isinstance(scene, dict):
        return str(scene.get("name", "scene"))
    if isinstance(scene, (str, os.PathLike)):
        return os.fspath(scene)
    return getattr(scene, "source", repr(scene))


def _tasks(scenes, seeds, frames, out, contacts):
    # Paths are made absolute here: a worker may run in another folder.
    def task(index, label, seed, scene, error):
        folder = None if out is None else os.path.join(os.path.abspath(out), f"run{index:04d}")
        if isinstance(scene, (str, os.PathLike)):
            scene = os.path.abspath(scene)
        return _Task(index, label, seed, scene, error, frames, folder, contacts)

    if callable(scenes):
        if seeds is None:
            raise TypeError("batch(make_scene, seeds=...): give the seeds to make scenes from")
        tasks = []
        for index, seed in enumerate(seeds):
            label = f"{getattr(scenes, '__name__', 'make_scene')}({seed})"
            try:
                # Made here: a scene is a small dict, and the function need
                # not be picklable (a lambda, a notebook's function).
                tasks.append(task(index, label, seed, scenes(seed), None))
            except Exception:  # noqa: BLE001
                tasks.append(task(index, label, seed, None, traceback.format_exc(limit=1).strip().splitlines()[-1]))
        return tasks
    if seeds is not None:
        raise TypeError("batch: seeds go with a function that makes a scene from one")
    return [task(index, _label(s), None, s, None) for index, s in enumerate(scenes)]


def _progress(total, enabled):
    from tqdm import tqdm

    return tqdm(total=total, desc="oba batch", unit="run", disable=not enabled, file=sys.stderr)


def batch(scenes, seeds=None, *, frames=None, out=None, contacts=False, client=None, workers=None, progress=True):
    """Runs many scenes and returns their ``RunResult``s, in the order given.

    scenes:   a list of Scenes, scene file paths or scene dicts; or a function
              of a seed that returns one, with ``seeds``.
    frames:   frames per run (default: each scene's own).
    out:      a folder; run i writes the outputs of ``oba run`` into
              ``out/run<i:04d>/`` (default: no files, statistics only),
              made absolute here, as scene paths are, for the workers.
    contacts: also contacts.csv, as ``oba run --contacts``.
    client:   a ``dask.distributed.Client``: the runs go to its cluster.
    workers:  without a client, how many local processes (default: one per
              core; 0 runs them one after another in this process).
    progress: show a tqdm progress bar on standard error.

    Local processes are started with the "spawn" method: a script that calls
    batch must do so under ``if __name__ == "__main__":``. Failed runs are
    printed with their scene and error as they come and have ``error`` set.
    """
    tasks = _tasks(scenes, seeds, frames, out, contacts)
    results = [None] * len(tasks)
    bar = _progress(len(tasks), progress)

    def done(result):
        results[result.index] = result
        if not result.ok:
            bar.write(f"oba batch: run {result.index} ({result.scene}) failed: {result.error}", file=sys.stderr)
        bar.update(1)

    try:
        if client is not None:
            _on_dask(client, tasks, done)
        elif workers == 0:
            for t in tasks:
                done(_run_task(t))
        else:
            _on_processes(workers or os.cpu_count() or 1, tasks, done)
    finally:
        bar.close()
    return results


def _on_processes(workers, tasks, done):
    context = multiprocessing.get_context("spawn")
    pool = concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context)
    try:
        futures = {pool.submit(_run_task, t): t for t in tasks}
        for f in concurrent.futures.as_completed(futures):
            done(_collect(f.result, futures[f]))
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _on_dask(client, tasks, done):
    from distributed import as_completed

    futures = {client.submit(_run_task, t, pure=False): t for t in tasks}
    try:
        for f in as_completed(futures):
            done(_collect(f.result, futures[f]))
    except BaseException:
        client.cancel(list(futures))
        raise


def _collect(get, task):
    """The result of a finished future; a worker that died is that run's failure."""
    try:
        return get()
    except Exception as e:  # noqa: BLE001
        return RunResult(index=task.index, scene=task.label, seed=task.seed, error=f"{type(e).__name__}: {e}")
