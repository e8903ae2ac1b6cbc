#!/bin/sh
# run_scene.sh OBA SCENE DIR
# The viewer tests' fixture: `oba run SCENE --out DIR`, with --contacts when
# the run command offers it, so that the tests see the contacts file too.
set -e
oba=$1
scene=$2
dir=$3
rm -rf "$dir"
contacts=""
if "$oba" run --help 2>/dev/null | grep -q -- "--contacts"; then contacts="--contacts"; fi
exec "$oba" run "$scene" --out "$dir" --quiet $contacts
