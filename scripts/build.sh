#!/usr/bin/env bash
# Configures and builds one preset (release by default, or asan).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
cmake --preset "$preset" ${OBA_WERROR:+-DOBA_WERROR=$OBA_WERROR} >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
