#!/usr/bin/env bash
# scripts/package_test.sh [BUILD_DIR]      (default build/release, already built)
#
# oba as a library that a program installs and links (cmake/oba_package.cmake,
# examples/embed), checked from a built tree:
#   1. `cmake --install` into a temporary prefix, which is then moved: the
#      installed tree must work wherever it is (relocatable);
#   2. <oba/oba.h> compiles against the installed headers alone (and Eigen's)
#      with -Wall -Wextra -Werror -std=c++20, so does each of them on its own,
#      and every installed header is one
#      that it includes;
#   3. examples/embed, built by CMake with find_package(oba), prints the final
#      poses of `oba run examples/embed/pile.json` bit for bit, writes the same
#      trajectory.csv and animation.glb, and its state hash is `oba run --hash`'s;
#   4. the same example built with `pkg-config --cflags --libs oba` does too;
#   5. `cpack -G DEB` makes oba_VERSION_amd64.deb with its Depends; unpacked
#      by `dpkg-deb -x`, its example build, its oba and its Python package
#      give the same again.
# Prints each check; exits non-zero at the first that fails. Run by
# scripts/test.sh after the release tests.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$here/build/release}")
[ -f "$build/CMakeCache.txt" ] || { echo "package_test: $build is not a configured build folder" >&2; exit 2; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/oba-package-test.XXXXXX")
if [ "${OBA_KEEP_PACKAGE_TEST:-0}" = 1 ]; then
  trap 'echo "package_test: kept $tmp"' EXIT
else
  trap 'rm -rf "$tmp"' EXIT
fi
check() { echo "-- $*"; }
ok() { echo "ok   $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
# Runs a command quietly into a log, which is shown when it fails.
logged() {
  local log=$1
  shift
  "$@" > "$log" 2>&1 || { cat "$log" >&2; fail "$* (log above)"; }
}
scene=$here/examples/embed/pile.json
# The Python package is built unless turned off, or left out by a sanitizer build (CMakeLists.txt).
with_python=0
if grep -q '^OBA_BUILD_PYTHON:BOOL=ON' "$build/CMakeCache.txt" && ! grep -q '^OBA_SANITIZE:BOOL=ON' "$build/CMakeCache.txt"; then
  with_python=1
fi
python=/usr/bin/python3  # Debian's, with NumPy (python3-numpy), as the build's

echo "== package tests of $build"

check "cmake --install into a temporary prefix, then moved elsewhere"
logged "$tmp/install.log" cmake --install "$build" --prefix "$tmp/installed"
mv "$tmp/installed" "$tmp/prefix"
prefix=$tmp/prefix
archive=$(find "$prefix" -name liboba.a -print -quit)
[ -n "$archive" ] || fail "no liboba.a in $prefix"
libdir=$(dirname "$archive")
for f in "$libdir/cmake/oba/obaConfig.cmake" "$libdir/cmake/oba/obaConfigVersion.cmake" \
         "$libdir/cmake/oba/obaTargets.cmake" "$libdir/pkgconfig/oba.pc" "$prefix/include/oba/oba.h" \
         "$prefix/include/oba/api/version.h" "$prefix/bin/oba" "$prefix/share/oba/oba_blender.zip"; do
  [ -f "$f" ] || fail "not installed: ${f#"$prefix"/}"
done
version_line=$("$prefix/bin/oba" --version)
[[ $version_line =~ ^oba\ ([0-9]+\.[0-9]+\.[0-9]+)\ \(commit\ [^\ ]+\)$ ]] || fail "oba --version printed '$version_line'"
version=${BASH_REMATCH[1]}
grep -qF "set(PACKAGE_VERSION \"$version\")" "$libdir/cmake/oba/obaConfigVersion.cmake" \
  || fail "obaConfigVersion.cmake is not version $version"
ok "installed: liboba.a, the headers, the CMake package, oba.pc, oba ($version_line), the add-on's zip"

check "oba run of the example's scene, from the moved prefix: the reference"
"$prefix/bin/oba" run "$scene" -q --hash --out "$tmp/reference" > "$tmp/reference.hash" || fail "oba run $scene"
reference_hash=$(cat "$tmp/reference.hash")
ok "oba run $(basename "$scene"): state hash $reference_hash"

# compare LABEL OUTPUT DIR: the example's printed poses (OUTPUT) are the last
# frame of the reference's trajectory.csv to the bit, its hash is the
# reference's, and its recorded files (DIR) are the reference's bytes.
compare() {
  local label=$1 output=$2 dir=$3
  "$python" - "$label" "$output" "$tmp/reference/trajectory.csv" "$reference_hash" <<'EOF' || fail "$label: the example's output differs from oba run's"
import csv, struct, sys

label, output, trajectory, reference_hash = sys.argv[1:]
lines = open(output).read().splitlines()
frame = int(lines[0].rsplit(" ", 1)[1])
poses = [line.split() for line in lines[2:] if not line.startswith("state_hash ")]
hashes = [line.split()[1] for line in lines if line.startswith("state_hash ")]
with open(trajectory, newline="") as f:
    f.readline()  # "# oba-trajectory version=1 bodies=N"
    rows = [r for r in csv.DictReader(f) if int(r["frame"]) == frame]
columns = ["x", "y", "z", "qw", "qx", "qy", "qz"]
bits = lambda text: struct.pack("<d", float(text))
problems = []
if not rows or len(rows) != len(poses):
    problems.append(f"{len(poses)} bodies printed, {len(rows)} in the trajectory's frame {frame}")
for pose, row in zip(poses, rows):
    if pose[0] != row["name"]:
        problems.append(f"body {row['body']}: printed {pose[0]}, the trajectory has {row['name']}")
    for c, text in zip(columns, pose[1:]):
        if bits(text) != bits(row[c]):
            problems.append(f"{row['name']}.{c}: {text} != {row[c]}")
if hashes != [reference_hash]:
    problems.append(f"state hash {hashes} != oba run --hash's {reference_hash}")
if problems:
    print("\n".join(problems[:20]), file=sys.stderr)
    sys.exit(1)
print(f"ok   {label}: {len(poses)} bodies' poses at frame {frame} equal the trajectory's to the bit; state hash {reference_hash}")
EOF
  for f in trajectory.csv animation.glb; do
    cmp -s "$dir/$f" "$tmp/reference/$f" || fail "$label: its $f differs from oba run's"
  done
  ok "$label: trajectory.csv and animation.glb are the bytes of oba run's"
}

# build_example LABEL PREFIX: examples/embed by CMake against the oba in PREFIX, run and compared.
build_example() {
  local label=$1 against=$2 dir=$tmp/embed-$1
  logged "$dir.configure.log" cmake -S "$here/examples/embed" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$against" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  local found
  found=$(sed -n 's/^oba_DIR:PATH=//p' "$dir/CMakeCache.txt")
  [[ $found == "$against"/* ]] || fail "$label: find_package(oba) found $found, not the one in $against"
  logged "$dir.build.log" cmake --build "$dir"
  "$dir/pile" "$dir/out" > "$dir.txt" || fail "$label: the example failed"
  compare "$label" "$dir.txt" "$dir/out"
}

check "<oba/oba.h> against the installed headers alone, -Wall -Wextra -Werror -std=c++20"
echo '#include <oba/oba.h>' > "$tmp/one_line.cpp"
# shellcheck disable=SC2046  # pkg-config's flags are words
g++ -std=c++20 -Wall -Wextra -Werror -I"$prefix/include" $(pkg-config --cflags eigen3) -H -c "$tmp/one_line.cpp" \
  -o "$tmp/one_line.o" 2> "$tmp/one_line.headers" || { cat "$tmp/one_line.headers" >&2; fail "oba/oba.h does not compile"; }
# -H lists every header read, one per line after dots.
sed -n 's/^\.\+ //p' "$tmp/one_line.headers" | { grep '/oba/' || true; } | sort -u > "$tmp/used"
if grep -v "^$prefix/include/oba/" "$tmp/used"; then fail "oba/oba.h read the headers above from outside $prefix/include"; fi
(cd "$prefix/include" && find oba -type f | sed "s|^|$prefix/include/|" | sort) > "$tmp/installed_headers"
unused=$(comm -23 "$tmp/installed_headers" "$tmp/used")
[ -z "$unused" ] || fail "installed headers that oba/oba.h does not include: $unused"
ok "oba/oba.h compiles; it reads all $(wc -l < "$tmp/installed_headers") installed headers and no others of oba"

check "each installed header on its own, -Wall -Wextra -Wpedantic -Werror -std=c++20"
while read -r header; do
  echo "#include <${header#"$prefix/include/"}>" > "$tmp/alone.cpp"
  # shellcheck disable=SC2046  # pkg-config's flags are words
  g++ -std=c++20 -Wall -Wextra -Wpedantic -Werror -I"$prefix/include" $(pkg-config --cflags eigen3) \
    -fsyntax-only "$tmp/alone.cpp" 2> "$tmp/alone.log" || { cat "$tmp/alone.log" >&2; fail "${header#"$prefix/"} does not compile on its own"; }
done < "$tmp/installed_headers"
ok "all $(wc -l < "$tmp/installed_headers") headers compile on their own"

check "examples/embed with find_package(oba) against the moved prefix"
build_example cmake "$prefix"

check "examples/embed/main.cpp with pkg-config --cflags --libs oba"
export PKG_CONFIG_PATH=$libdir/pkgconfig
[ "$(pkg-config --modversion oba)" = "$version" ] || fail "pkg-config --modversion oba: $(pkg-config --modversion oba)"
pc_flags=$(pkg-config --cflags --libs oba) || fail "pkg-config --cflags --libs oba"
echo "     pkg-config --cflags --libs oba: $pc_flags"
# No -std or -ffp-contract of our own: oba.pc must give them.
# shellcheck disable=SC2086  # pkg-config's flags are words
logged "$tmp/pkg-config.log" g++ -O2 "$here/examples/embed/main.cpp" $pc_flags -o "$tmp/pile-pc"
"$tmp/pile-pc" "$tmp/pkg-config-out" > "$tmp/pile-pc.txt" || fail "pkg-config: the example failed"
compare pkg-config "$tmp/pile-pc.txt" "$tmp/pkg-config-out"
unset PKG_CONFIG_PATH

check "cpack -G DEB"
(cd "$build" && logged "$tmp/cpack.log" cpack -G DEB -B "$tmp/cpack")
deb=$tmp/cpack/oba_${version}_amd64.deb
[ -f "$deb" ] || fail "no $(basename "$deb"): $(ls "$tmp/cpack")"
dpkg-deb -I "$deb"
depends=$(dpkg-deb -f "$deb" Depends)
[ -n "$depends" ] || fail "the package declares no Depends"
expected=(libeigen3-dev libqhull-dev coinor-libclp-dev libsuitesparse-dev libtbb-dev libtinygltf-dev pkg-config)
[ $with_python = 0 ] || expected+=(python3 python3-numpy)
for p in "${expected[@]}"; do
  [[ ", $depends," == *", $p"[\ ,]* ]] || fail "Depends lacks $p: $depends"
done
ok "$(basename "$deb"): Depends: $depends"
root=$tmp/root
dpkg-deb -x "$deb" "$root"
python_dir=$root/usr/lib/python3/dist-packages/oba
for f in usr/bin/oba usr/include/oba/oba.h usr/share/oba/oba_blender.zip usr/share/oba/viewer/index.html \
         usr/share/oba/scenes/stack.json; do
  [ -f "$root/$f" ] || fail "not in the package: /$f"
done
[ $with_python = 0 ] || [ -f "$python_dir/__init__.py" ] || fail "no Python package in /usr/lib/python3/dist-packages"
find "$root/usr" -name oba.pc | grep -q . || fail "no oba.pc in the package"
find "$root/usr" -name obaConfig.cmake | grep -q . || fail "no obaConfig.cmake in the package"
ok "unpacked by dpkg-deb -x: the command, the library, the viewer, the scenes, the add-on, the Python package"

check "examples/embed against the unpacked package (CMAKE_PREFIX_PATH=\$root/usr)"
build_example deb "$root/usr"
[ "$("$root/usr/bin/oba" run "$scene" -q --hash --out "$tmp/deb-run")" = "$reference_hash" ] \
  || fail "the package's oba run gives another state hash"
ok "the package's oba run gives state hash $reference_hash"
if [ $with_python = 1 ]; then
  python_version=$(PYTHONPATH=$root/usr/lib/python3/dist-packages "$python" -c 'import oba; print(oba.__version__)') \
    || fail "the package's Python package does not import"
  [ "$python_version" = "$version" ] || fail "the package's oba.__version__ is $python_version, not $version"
  ok "the package's Python package imports from /usr/lib/python3/dist-packages: oba.__version__ $python_version"
fi

echo "== package tests passed"
