#!/usr/bin/env bash
# glTF fidelity against an independent renderer: each model rendered by illum's path tracer and
# by Blender's own glTF importer + Cycles (../shared/peers/cycles/render_gltf.py), with the same
# camera, under a uniform white sky (the background radiance; no lights), then compared with
# `illum metrics` (PSNR for a peak of 1, relMSE, SSIM, the means). docs/gltf-compare.md has the
# figures and the reasons for the differences.
#
#   bash bench/gltf/compare.sh [OUT_DIR]        (default out/gltf-compare)
#
# SPP (256), W x H (200 x 150) and ILLUM (build/apps/illum/illum) may be set. Needs Blender and
# NumPy (apt-get install -y blender python3-numpy) and, for the textured model, assimp's test
# models (scripts/install-deps.sh installs them).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
illum="${ILLUM:-$root/build/apps/illum/illum}"
peers="${PEERS:-$root/../shared/peers}"
out="${1:-$root/out/gltf-compare}"
spp="${SPP:-256}"
w="${W:-200}"
h="${H:-150}"
[ -x "$illum" ] || { echo "gltf-compare: no illum binary at $illum (build first)" >&2; exit 2; }
command -v blender >/dev/null || { echo "gltf-compare: no blender (apt-get install -y blender python3-numpy)" >&2; exit 2; }
mkdir -p "$out/models"
python3 "$root/bench/gltf/make_models.py" "$out/models"

# name  file  parts  eye  target  fov  background (each part an object with its own material)
models=(
  "metal    $out/models/metal.gltf     2  0,2.2,5.5  0,0.8,0  35  1"
  "rough    $out/models/rough.gltf     2  0,2.2,5.5  0,0.8,0  35  1"
  "glossy   $out/models/glossy.gltf    2  0,2.2,5.5  0,0.8,0  35  1"
  "emissive $out/models/emissive.gltf  2  0,2.2,5.5  0,0.8,0  35  0.05"
  "alpha    $out/models/alpha.gltf     2  0,2.2,5.5  0,0.8,0  35  1"
)
for dir in /usr/share/assimp/models /usr/share/assimp-testmodels; do
  box="$dir/glTF2/BoxTextured-glTF/BoxTextured.gltf"
  if [ -f "$box" ]; then
    models+=("textured $box  1  1.6,1.3,2.2  0,0,0  40  1")
    break
  fi
done

# PSNR: illum against Cycles; noise PSNR: Cycles against Cycles with another seed (what the
# samples alone allow); the means of illum's image and of Cycles'.
printf "%-9s %8s %11s %9s %7s %9s %9s\n" model "PSNR dB" "noise PSNR" relMSE SSIM "mean" "Cycles"
for m in "${models[@]}"; do
  read -r name file parts eye target fov bg <<<"$m"
  cat > "$out/$name.toml" <<TOML
# bench/gltf/compare.sh: $name under a uniform sky of radiance $bg
[camera]
eye = [${eye}]
target = [${target}]
fov = $fov
near = 0.01
[image]
width = $w
height = $h
background = $bg
[render]
max_depth = 64
spp = $spp
TOML
  for ((k = 0; k < parts; k++)); do
    printf '[[object]]\nshape = "mesh"\nfile = "%s"\npart = %d\n' "$file" "$k" >>"$out/$name.toml"
  done
  "$illum" render "$out/$name.toml" --renderer path -o "$out/illum_$name.exr" 2>"$out/illum_$name.log"
  blender -b --factory-startup --python "$peers/cycles/render_gltf.py" -- "$file" \
    --out "$out/cycles_$name" --spp "$spp" --res "$w" "$h" --eye ${eye//,/ } \
    --target ${target//,/ } --fov "$fov" --background "$bg" "$bg" "$bg" \
    >"$out/cycles_$name.log" 2>&1
  # Cycles again with another seed: the PSNR that noise alone leaves at this spp.
  blender -b --factory-startup --python "$peers/cycles/render_gltf.py" -- "$file" \
    --out "$out/cycles_seed1_$name" --spp "$spp" --res "$w" "$h" --eye ${eye//,/ } \
    --target ${target//,/ } --fov "$fov" --background "$bg" "$bg" "$bg" --seed 1 \
    >"$out/cycles_seed1_$name.log" 2>&1
  "$illum" metrics --json "$out/cycles_seed1_$name.exr" "$out/cycles_$name.exr" \
    >"$out/noise_$name.json"
  "$illum" metrics --json "$out/illum_$name.exr" "$out/cycles_$name.exr" >"$out/metrics_$name.json"
  "$illum" metrics "$out/illum_$name.exr" "$out/cycles_$name.exr" --sheet "$out/sheet_$name.png" \
    --label illum --title "$name: illum path tracer vs Blender Cycles" >/dev/null
  python3 - "$out/metrics_$name.json" "$out/noise_$name.json" "$name" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
noise = json.load(open(sys.argv[2]))
print(f"{sys.argv[3]:<9} {m['psnr']:8.2f} {noise['psnr']:11.2f} {m['relmse']:9.5f} {m['ssim']:7.4f} "
      f"{m['mean']:9.4f} {m['reference_mean']:9.4f}")
PY
done
echo "gltf-compare: images, sheets and metrics in $out"
