#!/usr/bin/env bash
# From a fresh Debian 12 machine to a rendered image: installs, builds, renders an example.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" "$root/build"
"$root/build/apps/illum/illum" render "$root/examples/lecture/all-three.toml" --aa 3 -o "$root/out/all-three.png"
echo "wrote $root/out/all-three.png"
