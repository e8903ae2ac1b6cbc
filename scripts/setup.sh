#!/usr/bin/env bash
# Installs the Debian 12 packages that oba needs to build, test and benchmark.
# Idempotent and non-interactive: packages already present are left alone.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  dpkg-dev file          # cpack -G DEB: dpkg-shlibdeps finds the shared libraries' packages (scripts/package_test.sh)
  libeigen3-dev          # linear algebra
  libqhull-dev           # convex hulls (libqhull_r)
  coinor-libclp-dev      # reference QP backend
  libsuitesparse-dev     # sparse Cholesky for the oba QP backend
  nlohmann-json3-dev     # scene files
  libcli11-dev           # the oba command line
  libtinygltf-dev        # glTF 2.0 output
  libtbb-dev             # oneTBB: the islands of a frame on all cores (src/oba/sim)
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium               # headless browser of `oba render` and the viewer tests (tests/viewer)
  blender python3-numpy  # the Blender import test; its glTF importer needs numpy
  gnuplot-nox            # the efficiency plot (Figure 9) of tools/scenes/figure9.gp
  python3-jsonschema     # checks docs/scene.schema.json against the scenes and the loader (tests/scene)
  python3-dev pybind11-dev python3-pybind11  # the Python package (python/, docs/python.md)
  python3-pytest         # its tests
  python3-distributed    # oba.batch on a Dask cluster (and its LocalCluster test)
  python3-tqdm           # oba.batch's progress bar
  python3-matplotlib     # the plot of docs/python.md's example
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: all Debian packages present"
fi

# Node.js with npm runs the glTF validator of the output tests. The machine image
# ships Node.js with its own npm; Debian's nodejs package (which also carries npm's
# dependencies) is the fallback on a machine without it.
if ! command -v npm >/dev/null 2>&1; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq nodejs npm >/dev/null
fi

# The validator itself comes from npm, pinned by the lockfile.
here=$(cd "$(dirname "$0")/.." && pwd)
if [ -f "$here/tools/gltf-validate/package-lock.json" ] && [ ! -d "$here/tools/gltf-validate/node_modules" ]; then
  echo "setup: installing the glTF validator (npm ci)"
  (cd "$here/tools/gltf-validate" && npm ci --silent --no-audit --no-fund)
fi
if [ -f "$here/viewer/package-lock.json" ] && [ ! -d "$here/viewer/node_modules" ]; then
  echo "setup: installing the viewer's npm packages (npm ci)"
  (cd "$here/viewer" && npm ci --silent --no-audit --no-fund)
fi
