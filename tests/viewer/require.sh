#!/bin/sh
# require.sh PROGRAM -- COMMAND [ARG...]
# Runs COMMAND when PROGRAM is on the PATH; otherwise says so and exits 77,
# which tests/viewer/CMakeLists.txt declares as CTest's SKIP_RETURN_CODE.
# Checked when the test runs, not when CMake configures, so that installing
# the program later (scripts/setup.sh) is enough.
program=$1
shift
[ "$1" = "--" ] && shift
if ! command -v "$program" >/dev/null 2>&1; then
  echo "SKIP: $program is not installed (scripts/setup.sh installs it)"
  exit 77
fi
exec "$@"
