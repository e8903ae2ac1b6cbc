#!/bin/sh
# install_test.sh CMAKE BUILD_DIR
# `cmake --install` into a fresh prefix gives an oba that runs from there and
# finds its own copies of the viewer and of the bundled scenes
# (PREFIX/share/oba, src/cli/data_dir.h); `oba view` serves from the
# installed copy and stops on SIGTERM. The view part needs node (skipped
# without it, as the viewer tests are).
set -eu
cmake=$1
build=$2
prefix=$(mktemp -d "${TMPDIR:-/tmp}/oba-install-test.XXXXXX")
trap 'rm -rf "$prefix"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
unset OBA_VIEWER_DIR

"$cmake" --install "$build" --prefix "$prefix" > /dev/null
oba="$prefix/bin/oba"
[ -x "$oba" ] || fail "no $oba"
"$oba" --help | grep -q "^Usage: oba \[OPTIONS\] SUBCOMMAND" || fail "oba --help"
"$oba" view --help | grep -qF "Viewer files: $prefix/share/oba/viewer (" || fail "the installed oba does not use the installed viewer: $("$oba" view --help | tail -1)"
for f in serve.mjs render.mjs index.html src/main.js; do
  [ -f "$prefix/share/oba/viewer/$f" ] || fail "viewer file $f not installed"
done
# Copies, not links into the source tree.
[ ! -L "$prefix/share/oba/viewer/node_modules" ] || fail "node_modules installed as a link"
"$oba" bench pendulum --frames 1 --out "$prefix/bench" 2>&1 | grep -qF "($prefix/share/oba/scenes/pendulum.json)" \
  || fail "oba bench does not find the installed scenes"
echo "ok   installed into $prefix: oba, the viewer and the scenes"

if ! command -v node > /dev/null 2>&1 || [ ! -d "$prefix/share/oba/viewer/node_modules/three" ]; then
  echo "SKIP: node or the viewer's npm packages are absent: oba view not tried"
  exit 0
fi
mkdir "$prefix/run"
"$oba" view "$prefix/run" --port 0 > "$prefix/view.log" 2>&1 &
pid=$!
url=""
for _ in $(seq 100); do
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$prefix/view.log" || true)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { kill "$pid"; fail "oba view printed no URL: $(cat "$prefix/view.log")"; }
node -e "fetch('$url').then((r) => r.text()).then((t) => process.exit(/oba viewer/.test(t) ? 0 : 1))" \
  || { kill "$pid"; fail "no viewer page at $url"; }
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
[ "$status" -eq 0 ] || fail "oba view exited $status on SIGTERM"
echo "ok   the installed oba view served the viewer at $url and stopped on SIGTERM"
