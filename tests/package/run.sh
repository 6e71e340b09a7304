#!/usr/bin/env bash
# Installs the illum build BUILD_DIR into a fresh prefix, builds tests/package against that
# prefix alone (no path into the source tree), and runs it on an example scene.
# Usage: tests/package/run.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$(cd "${1:?usage: run.sh BUILD_DIR}" && pwd)"
work="$build/package-test"
rm -rf "$work"
mkdir -p "$work/out"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
# The consumer sees the prefix, not the sources: copy it out of the tree.
cp "$here/CMakeLists.txt" "$here/main.cpp" "$work/"
mkdir -p "$work/src" && mv "$work/CMakeLists.txt" "$work/main.cpp" "$work/src/"
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer" "$root/examples/lecture/all-three.toml" "$work/out"
