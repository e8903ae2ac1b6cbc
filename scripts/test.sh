#!/usr/bin/env bash
# The second command of the README, and what CI runs: installs what is
# needed, then builds and runs the test suite twice: a Release build with
# warnings as errors, and an AddressSanitizer + UBSan build; after the release
# tests, scripts/package_test.sh installs and packages the release build and
# builds examples/embed against it.
# Long scene runs carry the CTest label "long" and run only with OBA_TEST_LONG=1.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

label_filter=(-LE long)
[ "${OBA_TEST_LONG:-0}" = 1 ] && label_filter=()

for preset in release asan; do
  echo "== $preset build"
  OBA_WERROR=ON bash scripts/build.sh "$preset"
  echo "== $preset tests"
  ctest --preset "$preset" -j "$(nproc)" "${label_filter[@]}"
  # oba as an installed library and a Debian package (docs/library.md).
  if [ "$preset" = release ]; then
    bash scripts/package_test.sh build/release
  fi
done
