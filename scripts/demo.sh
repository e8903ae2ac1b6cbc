#!/usr/bin/env bash
# The first command of the README: installs what oba needs, builds it, and
# simulates the bundled default scene, the paper's stack of ten cubes.
# The animation lands in out/stack/ (animation.glb, trajectory.csv, stats.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
./build/release/src/cli/oba run scenes/stack.json --out out/stack "$@"
echo "demo: open out/stack/animation.glb in Blender or any glTF viewer"
