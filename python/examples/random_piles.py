"""100 random piles in a batch, and a plot of how they settle (docs/python.md).

Run from a build with PYTHONPATH=build/release/python:

    /usr/bin/python3 python/examples/random_piles.py [--piles 100] [--frames 60] [--out out/piles]
"""

import argparse
import random

import oba


def make_pile(seed, bodies=8):
    """A pile scene: `bodies` boxes of random sizes and orientations dropped on a floor.

    The boxes start on a grid of cells wide enough for any box in any
    orientation, so no two overlap however the dice fall.
    """
    rng = random.Random(seed)
    cell = 0.8  # a box's circumradius is at most 0.2 * sqrt(3) < 0.4
    side = 2  # two by two: the second layer lands on the first
    boxes = []
    for i in range(bodies):
        layer, k = divmod(i, side * side)
        row, col = divmod(k, side)
        boxes.append({
            "name": f"box{i}",
            "shape": f"box{i}",
            "material": "wood",
            "position": [(col - 0.5) * cell + rng.uniform(-0.05, 0.05),
                         (row - 0.5) * cell + rng.uniform(-0.05, 0.05),
                         0.5 + layer * cell + rng.uniform(0.0, 0.2)],
            "orientation": {"axis": [rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0],
                            "degrees": rng.uniform(0, 90)},
            "color": [rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0)],
        })
    shapes = [{"name": b["shape"], "type": "box",
               "half_extents": [rng.uniform(0.1, 0.2) for _ in range(3)]} for b in boxes]
    return {
        "name": f"pile{seed}",
        "frames": 60,
        "materials": [{"name": "wood", "friction": 0.5, "restitution": 0.2, "density": 800}],
        "shapes": [{"name": "floor", "type": "box", "half_extents": [4, 4, 0.25]}] + shapes,
        "bodies": [{"name": "floor", "kind": "static", "shape": "floor", "material": "wood",
                    "position": [0, 0, -0.25]}] + boxes,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--piles", type=int, default=100)
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--out", default=None, help="also write each run's outputs here")
    parser.add_argument("--plot", default="piles.png")
    args = parser.parse_args()

    results = oba.batch(make_pile, seeds=range(args.piles), frames=args.frames, out=args.out)
    ran = [r for r in results if r.ok]
    print(f"{len(ran)} of {len(results)} piles ran")

    import matplotlib
    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt

    fig, (energy, height) = plt.subplots(1, 2, figsize=(10, 4))
    for r in ran:
        energy.plot(r.stats["time"], r.stats["kinetic_energy"], color="tab:blue", alpha=0.15)
    energy.set_xlabel("time [s]")
    energy.set_ylabel("kinetic energy [J]")
    energy.set_title(f"{len(ran)} random piles settling")
    # Every pile's highest box centre at the end: how tall the piles stand.
    height.hist([r.positions[1:, 2].max() for r in ran], bins=20, color="tab:orange")
    height.set_xlabel("highest box centre at the end [m]")
    height.set_ylabel("piles")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
