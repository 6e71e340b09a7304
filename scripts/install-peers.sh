#!/usr/bin/env bash
# Installs the peer renderers that the benchmarks and the comparisons measure illum against
# (../shared/peers/): POV-Ray 3.7 (the Whitted scene) and Blender's Cycles (the Cornell box, and
# glTF models through Blender's importer: bench/gltf/compare.sh).
# Not run by CI: the tests never need them; bench/whitted_bench.cpp skips POV-Ray when absent.
set -euo pipefail

packages=(
  povray   # POV-Ray 3.7: ../shared/peers/povray/run.sh, bench/whitted_bench.cpp
  blender  # Cycles: ../shared/peers/cycles/run.sh
  python3-numpy  # Blender's glTF importer: bench/gltf/compare.sh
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
