"""The oba command, run from Blender: `oba info --json` for the volumes,
`oba run` in the background with its progress lines. No bpy import.

`oba run` prints a line "frame K/N ..." on standard error after each frame
when standard error is not a terminal and --progress-every is 1
(docs/cli.md); a reader thread collects the lines so that polling never
blocks Blender's interface. Ctrl-C (SIGINT) stops a run cleanly.
"""
import atexit
import json
import os
import re
import shutil
import signal
import subprocess
import threading

_PROGRESS = re.compile(r"^frame (\d+)/(\d+)")


class ObaError(Exception):
    """oba failed; the message is oba's, with JSON pointers named."""


def find_oba(configured=""):
    """The oba executable: the add-on's preference when set, else PATH."""
    if configured:
        path = os.path.abspath(os.path.expanduser(configured))
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise ObaError(f"the oba executable set in the add-on's preferences is not executable: {path}")
        return path
    found = shutil.which("oba")
    if found is None:
        raise ObaError("oba is not on the PATH: set its path in Edit > Preferences > Add-ons > oba")
    return found


def name_pointers(text, names):
    """oba's messages locate problems by JSON pointer (/bodies/3/...): add
    the Blender object each body pointer stands for."""
    def named(match):
        index = int(match.group(1))
        label = f" ('{names[index]}')" if index < len(names) else ""
        return match.group(0) + label
    return re.sub(r"/bodies/(\d+)", named, text)


def volumes(oba, scene_path, names, timeout=600):
    """Body name -> volume (m^3), from `oba info --json` on a scene whose
    densities are all 1 (ExportedScene.to_json()), so that each mass is a
    volume, exact for unions of overlapping parts and to full double
    precision. Raises ObaError with oba's messages when the scene does not
    load."""
    result = subprocess.run([oba, "info", scene_path, "--json"], capture_output=True, text=True, timeout=timeout)
    if result.returncode != 0:
        raise ObaError(name_pointers(result.stderr.strip() or result.stdout.strip(), names))
    try:
        found = {b["name"]: b["mass"] for b in json.loads(result.stdout)["bodies"]}
    except (ValueError, KeyError, TypeError) as e:
        raise ObaError(f"unexpected output of oba info --json ({e!r}): {result.stdout[:200]}") from e
    missing = [name for name in names if name not in found]
    if missing:
        raise ObaError(f"oba info does not list the bodies {missing}")
    return found


_running = set()  # the runs to stop if Blender quits first


@atexit.register
def _stop_all():
    for run in list(_running):
        run.cancel()


class Run:
    """`oba run SCENE --out DIR` in the background."""

    def __init__(self, oba, scene_path, out_dir, names):
        self.names = names
        self.frames_done = 0
        self.frames_total = 0
        self.cancelled = False
        self._lines = []
        self._lock = threading.Lock()
        self.process = subprocess.Popen(
            [oba, "run", scene_path, "--out", out_dir, "--progress-every", "1"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            start_new_session=True)  # Ctrl-C in Blender's terminal is Blender's, not oba's
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        _running.add(self)

    def _read(self):
        for line in self.process.stderr:
            line = line.rstrip("\n")
            m = _PROGRESS.match(line)
            with self._lock:
                if m:
                    self.frames_done, self.frames_total = int(m.group(1)), int(m.group(2))
                else:
                    self._lines.append(line)

    def poll(self):
        """None while oba runs, else its exit code (after its output is read)."""
        code = self.process.poll()
        if code is not None:
            self._reader.join()
            _running.discard(self)
        return code

    def progress(self):
        """The fraction of frames done."""
        with self._lock:
            return self.frames_done / self.frames_total if self.frames_total else 0.0

    def messages(self):
        """What oba printed besides progress, with JSON pointers named."""
        with self._lock:
            return name_pointers("\n".join(self._lines), self.names)

    def cancel(self):
        """Stops the run as Ctrl-C would (exit code 130), killing it if it
        does not stop within 10 s."""
        self.cancelled = True
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._reader.join()
        _running.discard(self)

    def wait(self):
        self.process.wait()
        self._reader.join()
        _running.discard(self)
        return self.process.returncode
