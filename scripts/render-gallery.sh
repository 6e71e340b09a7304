#!/usr/bin/env bash
# Renders the lecture gallery: one labelled comparison sheet per figure, into out/gallery/
# (or the folder given). ILLUM=path picks the binary; AA=N the anti-aliasing (default 2).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
illum="${ILLUM:-$root/build/apps/illum/illum}"
out="${1:-$root/out/gallery}"
aa="${AA:-2}"
lecture="$root/examples/lecture"
[ -x "$illum" ] || { echo "render-gallery: no illum binary at $illum (build first)" >&2; exit 2; }
mkdir -p "$out"

sheet() {  # sheet NAME SCENE ARGS...
  local name="$1" scene="$2"
  shift 2
  "$illum" compare "$lecture/$scene" --aa "$aa" -o "$out/$name.png" "$@"
}

sheet shading          phong.toml        --vary shading=flat,gouraud,phong --diff
sheet subdivision      gouraud.toml      --vary 'object[0].subdivide=0,1,2,3'
sheet shininess        shininess-10.toml --vary shininess=3,10,30
sheet phong-vs-blinn   phong-lobe.toml   --vary model=phong,blinn-phong --diff
sheet model-x-shininess all-three.toml   --vary model=phong,blinn-phong,lambert --vary shininess=3,10,30
sheet flat-rule        flat.toml         --vary flat_rule=face,provoking
sheet textured         textured.toml     --vary shading=flat,gouraud,phong
sheet texture-filtering texture-filtering.toml \
  --vary material.floor.texture.min_filter=nearest,linear,linear_mipmap_linear
sheet two-sided        two-sided.toml    --vary two_sided=false,true
sheet shadows          shadows.toml      --vary shadows=false,true --vary shading=flat,gouraud,phong \
  --width 320 --height 240
echo "render-gallery: sheets in $out"
