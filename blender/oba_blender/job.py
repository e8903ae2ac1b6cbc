"""One "Simulate with oba": export, volumes, the background run, the import.

The operator drives a SimulationJob from a timer (operators.py); the tests
drive the same object synchronously. Nothing in the .blend changes before
finish() succeeds: a cancelled or failed job leaves the scene as it was.
"""
import json
import os
import shutil
import tempfile

from . import export, keyframes, runner


class JobError(Exception):
    """The job stopped; the message says why (oba's messages included), and
    `report` is the export's report when the export got that far."""

    def __init__(self, message, report=None):
        super().__init__(message)
        self.report = report


def scene_options(props):
    """The scene's oba settings (properties.ObaSceneSettings) as the
    keyword arguments of SimulationJob."""
    return {"settings": {"hybrid": {"c_max": props.c_max, "v_min": props.v_min},
                         "restitution_threshold": props.restitution_threshold},
            "bullet_friction": props.bullet_friction}


class SimulationJob:
    def __init__(self, scene, depsgraph, oba, settings=None, out_dir="", bullet_friction=True):
        """Exports `scene` (export.export_scene says what `settings` and
        `bullet_friction` do), asks oba for the volumes and starts the run.
        `out_dir` keeps oba's files (scene.json, trajectory.csv,
        animation.glb, stats.csv) there; empty: a temporary folder, removed
        when the job ends. Raises JobError when there is nothing to run."""
        self.scene = scene
        self.keep = bool(out_dir)
        self.dir = os.path.abspath(out_dir) if out_dir else tempfile.mkdtemp(prefix="oba-blender-")
        self.run = None
        self.keyed = 0
        self.missing = []  # objects deleted or renamed while oba ran
        self.exported = export.export_scene(scene, depsgraph, settings, bullet_friction)
        self.report = self.exported.report
        if self.report.errors:
            self.close()
            raise JobError("; ".join(self.report.errors), self.report)
        names = [b.name for b in self.exported.bodies]
        try:
            os.makedirs(self.dir, exist_ok=True)
            self.scene_path = os.path.join(self.dir, "scene.json")
            self._write(self.exported.to_json())
            volumes = runner.volumes(oba, self.scene_path, names)
            self._write(self.exported.to_json(volumes))
            self.run = runner.Run(oba, self.scene_path, self.dir, names)
        except (OSError, runner.ObaError) as e:
            self.close()
            raise JobError(str(e), self.report) from e

    def _write(self, scene_json):
        with open(self.scene_path, "w") as f:
            json.dump(scene_json, f, indent=1)

    def poll(self):
        """None while oba runs, else its exit code."""
        return self.run.poll()

    def progress(self):
        return self.run.progress()

    def cancel(self):
        """Stops oba; the scene stays as it was."""
        self.run.cancel()
        self.close()

    def finish(self):
        """After oba ended: keys the objects (returns how many), or raises
        JobError with oba's messages or what is wrong with its trajectory."""
        try:
            code = self.run.wait()
            if code != 0:
                raise JobError(f"oba run failed (exit code {code}): {self.run.messages()}")
            samples = self._read_samples()
            self.keyed, self.missing = keyframes.apply_trajectory(self.scene, self.exported, samples)
            return self.keyed
        finally:
            self.close()

    def _read_samples(self):
        """oba's trajectory.csv, checked to hold every frame of every dynamic
        body before anything is keyed, so that a bad file leaves the scene
        unchanged; else JobError naming the file."""
        path = os.path.join(self.dir, "trajectory.csv")
        try:
            samples = keyframes.read_trajectory(path)
        except (OSError, ValueError) as e:
            raise JobError(f"oba's trajectory cannot be read: {e}") from e
        if not samples:
            raise JobError(f"oba's trajectory {path} holds no complete frame")
        absent = [b.name for b in self.exported.bodies if b.kind == "dynamic" and b.name not in samples]
        if absent:
            raise JobError(f"oba's trajectory {path} has no rows for {', '.join(absent)}")
        last = min(len(s) for s in samples.values()) - 1
        if last != self.exported.frames:
            raise JobError(f"oba's trajectory {path} ends at frame {last}, not {self.exported.frames}")
        return samples

    def run_to_end(self):
        """The whole job synchronously (scripts and tests)."""
        self.run.wait()
        return self.finish()

    def close(self):
        if not self.keep and os.path.isdir(self.dir):
            shutil.rmtree(self.dir, ignore_errors=True)
