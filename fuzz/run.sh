#!/usr/bin/env bash
# Runs the scene fuzzer for SECONDS (default 60) on a corpus seeded from the
# bundled scenes and the test data. Crashers land in BUILD/artifacts/; keep
# each one as tests/scene/data/crash-<what>.json (SceneFuzz.KeptCrashers
# loads them all) after fixing the loader.
#   fuzz/run.sh BUILD_DIR [SECONDS]
set -euo pipefail
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS]}
seconds=${2:-60}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$build/corpus" "$build/artifacts"
cp "$here"/scenes/*.json "$here"/tests/scene/data/*.json "$build/corpus/" 2>/dev/null || true
# -timeout: an input taking longer than 5 s is a hang; -rss_limit_mb bounds memory.
"$build/scene_fuzzer" "$build/corpus" -dict="$here/fuzz/scene.dict" -max_total_time="$seconds" \
  -timeout=5 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$build/artifacts/" -print_final_stats=1
