#!/usr/bin/env bash
# Installs every Debian 12 package illum needs to build, test and benchmark.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libglm-dev libtbb-dev libfmt-dev libtomlplusplus-dev libcli11-dev libstb-dev libassimp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev  # Mesa's OpenGL (llvmpipe): the independent reference in the tests
  fonts-dejavu-core  # DejaVu Sans: the labels of `illum compare` sheets
  assimp-testmodels  # valid and broken model files: tests/io/assimp_testmodels_test.cpp
  zlib1g-dev  # zlib: the PNG writer in src/io/image_io.cpp
  libembree-dev  # Embree 3: ray intersection for src/trace (Whitted, path tracer)
  libopenexr-dev  # OpenEXR 3.1: linear HDR output of the path tracer, the Cycles reference
  glmark2-data  # the Stanford bunny (bunny.obj): examples/bunny/, bench/raster_bench.cpp
  # the fuzzers (fuzz/, scripts/fuzz.sh): clang 14 with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  clang-format  # scripts/check-format.sh (.clang-format, STYLE.md)
  # illum-view: window and context (GLFW), GL loading (libepoxy), UI (Dear ImGui: the library,
  # and its GLFW / OpenGL 3 backends as sources), Mesa's EGL (surfaceless, no display) and
  # llvmpipe, and Xvfb for the headless screenshot tests (tests/viewer/)
  libglfw3-dev libepoxy-dev libimgui-dev libegl-dev libegl1 libegl-mesa0 libgl1 libglx-mesa0
  libgl1-mesa-dri xvfb xauth
  # the Python module (python/): pybind11, NumPy and pytest for its tests
  python3-dev pybind11-dev python3-numpy python3-pytest
)

sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
