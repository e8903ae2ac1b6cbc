"""The Python layer's cost (docs/benchmarks.md, "Python").

1. Overhead per frame on the Stack: the wall-clock time of stepping from
   Python minus the frames' own time (the stats' `seconds`, measured inside
   the frame loop), per frame: one step() call per frame, with and without
   reading the positions and orientations after each frame, and one
   step(n) call for the whole run.
2. Batch throughput: the same small random piles with 1 and 2 local worker
   processes (process start-up included), runs per second.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python/bench_python.py [--frames 300] [--piles 24] [--pile-frames 60]
"""

import argparse
import pathlib
import sys
import time

import oba

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python" / "examples"))
from random_piles import make_pile  # noqa: E402


def overhead(scene, frames, per_frame, read_state=False):
    sim = oba.Simulation(scene)
    start = time.perf_counter()
    if per_frame:
        for _ in range(frames):
            sim.step()
            if read_state:
                sim.positions, sim.orientations  # noqa: B018 (the read is what is timed)
    else:
        sim.step(frames)
    wall = time.perf_counter() - start
    inside = float(sim.stats_history["seconds"].sum())
    return wall / frames, (wall - inside) / frames


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--piles", type=int, default=24)
    parser.add_argument("--pile-frames", type=int, default=60)
    args = parser.parse_args()

    stack = oba.Scene.load(ROOT / "scenes" / "stack.json")
    print(f"Stack, {args.frames} frames: ms per frame, Python overhead per frame")
    for label, per_frame, read in [("step() per frame", True, False),
                                   ("step() + positions, orientations", True, True),
                                   (f"step({args.frames})", False, False)]:
        frame, extra = overhead(stack, args.frames, per_frame, read)
        print(f"  {label:36s} {frame * 1e3:8.3f} ms  {extra * 1e6:8.1f} µs ({100 * extra / frame:.2f} %)")

    print(f"batch of {args.piles} piles of 8 boxes, {args.pile_frames} frames each")
    for workers in (1, 2):
        start = time.perf_counter()
        results = oba.batch(make_pile, seeds=range(args.piles), frames=args.pile_frames, workers=workers,
                            progress=False)
        wall = time.perf_counter() - start
        assert all(r.ok for r in results)
        inside = sum(r.seconds for r in results)
        print(f"  {workers} worker(s): {wall:6.2f} s, {args.piles / wall:5.2f} runs/s "
              f"(the runs themselves: {inside:.2f} s)")


if __name__ == "__main__":
    main()
